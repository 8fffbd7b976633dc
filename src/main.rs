//! The `bentofrac` command line.

use bentofrac::output::{fields::FieldWriter, write_csv};
use bentofrac::verify::terzaghi::Terzaghi;
use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "bentofrac",
    version,
    about = "Hydro-mechanical phase-field fracturing of saturated bentonite"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a verification problem against its closed-form solution and write its results.
    Verify {
        #[arg(value_enum)]
        problem: Problem,
        /// Output folder.
        #[arg(long, default_value = "results/verify-terzaghi")]
        out: PathBuf,
        /// Elements over the column height.
        #[arg(long, default_value_t = 40)]
        elements: usize,
    },
    /// Time assembly, symbolic and numeric factorisation and solve on growing meshes.
    Bench {
        /// Assemblies and factorisations averaged per mesh.
        #[arg(long, default_value_t = 3)]
        repeats: usize,
        /// Accepted staggered steps timed on the paper's mesh.
        #[arg(long, default_value_t = 20)]
        steps: usize,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum Problem {
    /// Terzaghi one-dimensional consolidation.
    Terzaghi,
}

fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Verify {
            problem: Problem::Terzaghi,
            out,
            elements,
        } => match verify_terzaghi(out, elements) {
            Ok(true) => ExitCode::SUCCESS,
            Ok(false) => ExitCode::from(1),
            Err(e) => {
                eprintln!("bentofrac: {e}");
                ExitCode::from(2)
            }
        },
        Command::Bench { repeats, steps } => {
            bentofrac::bench::run(repeats);
            bentofrac::bench::staggered(steps);
            ExitCode::SUCCESS
        }
    }
}

/// Runs Terzaghi, writes `profiles.csv` and `fields/`, prints the error table; true when
/// every sampled pressure is within 1 % of the load.
fn verify_terzaghi(out: PathBuf, elements: usize) -> std::io::Result<bool> {
    const TIMES: [f64; 5] = [0.001, 0.01, 0.05, 0.2, 0.5];
    let k = (elements as f64 / 10.0).log2().max(0.0);
    let case = Terzaghi {
        n_elems: elements,
        dt0: 1e-5,
        growth: 1.0 + 0.3 / 2f64.powf(k),
        dt_max: 0.02 / 2f64.powf(k),
        ..Default::default()
    };
    std::fs::create_dir_all(&out)?;
    let mut fields = FieldWriter::new(&out)?;
    let mut io_error = None;
    let (profiles, steps) = case.run_observed(&TIMES, |problem, rec, x| {
        let d = vec![0.0; problem.setup.mesh.n_nodes()];
        if let Err(e) = fields.write(problem, x, &d, rec.t) {
            io_error.get_or_insert(e);
        }
    });
    if let Some(e) = io_error {
        return Err(e);
    }
    println!(
        "Terzaghi consolidation: H = {} m, {} elements, {} steps, c = {:.4e} m²/s, p0 = {:.6} × load",
        case.height,
        elements,
        steps.len(),
        case.consolidation_coefficient(),
        case.undrained_pressure() / case.load
    );
    println!(
        "{:>8} {:>8} {:>12} {:>12} {:>10}",
        "T", "z/H", "p/load", "exact", "error"
    );
    let mut rows = Vec::new();
    let mut worst = 0.0_f64;
    for pr in &profiles {
        for (z, p) in pr.depth.iter().zip(&pr.pressure) {
            let exact = case.exact(*z, pr.time_factor);
            let err = (p - exact).abs() / case.load;
            rows.push(vec![
                format!("{}", pr.time_factor),
                format!("{}", z),
                format!("{}", p),
                format!("{}", exact),
                format!("{:e}", err),
            ]);
            let zf = z / case.height;
            if [0.1, 0.25, 0.5, 1.0].iter().any(|f| (f - zf).abs() < 1e-9) {
                println!(
                    "{:>8.3} {:>8.2} {:>12.6} {:>12.6} {:>10.2e}",
                    pr.time_factor,
                    zf,
                    p / case.load,
                    exact / case.load,
                    err
                );
                worst = worst.max(err);
            }
        }
    }
    write_csv(
        &out.join("profiles.csv"),
        &["time_factor", "depth_m", "p_pa", "p_exact_pa", "error_over_load"],
        &rows,
    )?;
    let pass = worst < 0.01;
    println!(
        "max error {worst:.3e} of the load: {} (limit 1 %); results in {}",
        if pass { "pass" } else { "FAIL" },
        out.display()
    );
    Ok(pass)
}
