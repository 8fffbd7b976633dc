//! The `bentofrac` command line.

use bentofrac::output::{fields::FieldWriter, write_csv};
use bentofrac::report::{checks, compare, read_csv, write_csv_atomic};
use bentofrac::run::{self as runner, summary, LoadedStudy, RunOptions};
use bentofrac::solver::newton::LinearSolver;
use bentofrac::verify::terzaghi::Terzaghi;
use clap::{Parser, Subcommand, ValueEnum};
use polars::prelude::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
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
    /// Run every case of a study, write per-case results and summary.csv, check the trends.
    Run {
        study: PathBuf,
        /// Named override set of the study (e.g. `ci`).
        #[arg(long)]
        profile: Option<String>,
        /// Cases run at once (each single-threaded).
        #[arg(long, default_value_t = 2)]
        jobs: usize,
        /// Output folder [default: results/<study>[-<profile>]].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Only cases whose id contains this text.
        #[arg(long)]
        only: Option<String>,
        /// Skip cases that already finished successfully in the output folder.
        #[arg(long)]
        resume: bool,
        /// Run shard I of N (0-based, cases with index ≡ I mod N); merge with `collect`.
        #[arg(long, value_parser = parse_shard)]
        shard: Option<(usize, usize)>,
    },
    /// Run one case file (such as a case's case.yaml) into a folder.
    RunCase {
        case: PathBuf,
        #[arg(long, default_value = "results/case")]
        out: PathBuf,
    },
    /// Print a study's expanded case matrix without running it.
    List {
        study: PathBuf,
        #[arg(long)]
        profile: Option<String>,
    },
    /// Re-evaluate a study's checks on the results in a folder.
    Check { dir: PathBuf },
    /// Compare two summaries (files or result folders) case by case.
    Compare {
        a: PathBuf,
        b: PathBuf,
        /// Largest accepted relative difference.
        #[arg(long, default_value_t = 1e-6)]
        rtol: f64,
        /// Columns left out of the comparison (repeatable); wall time by default.
        #[arg(long, default_values_t = ["wall_s".to_string()])]
        ignore: Vec<String>,
    },
    /// Merge the per-case results of sharded runs in a folder, write summary.csv, check.
    Collect { dir: PathBuf },
    /// (Re)draw a study's figures into DIR/plots/ (PNG and SVG).
    Plot { dir: PathBuf },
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
        /// Assemblies and factorisations averaged per mesh (0 skips the u–p table).
        #[arg(long, default_value_t = 3)]
        repeats: usize,
        /// Accepted staggered steps timed on the paper's mesh (0 skips them).
        #[arg(long, default_value_t = 20)]
        steps: usize,
        /// HM linear solver of the staggered steps: `ldlt-gmres` (the default) or `lu`.
        #[arg(long, value_enum, default_value_t = LinearArg::LdltGmres)]
        linear: LinearArg,
    },
}

/// HM linear solver of `bench`.
#[derive(Clone, Copy, ValueEnum)]
enum LinearArg {
    Lu,
    LdltGmres,
}

#[derive(Clone, Copy, ValueEnum)]
enum Problem {
    /// Terzaghi one-dimensional consolidation.
    Terzaghi,
}

/// `println!` that ends the program quietly when stdout is a closed pipe (as in
/// `bentofrac compare a b | head`), with the exit status of a process killed by SIGPIPE.
macro_rules! say {
    ($($arg:tt)*) => {
        emit(format_args!($($arg)*))
    };
}

fn emit(line: std::fmt::Arguments) {
    use std::io::Write;
    if let Err(e) = writeln!(std::io::stdout().lock(), "{line}") {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(141);
        }
        eprintln!("bentofrac: cannot write to stdout: {e}");
        std::process::exit(2);
    }
}

fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (i, n) = s
        .split_once('/')
        .ok_or_else(|| format!("`{s}`: expected I/N, e.g. 0/4"))?;
    let (i, n): (usize, usize) = (
        i.parse().map_err(|_| format!("`{i}` is not a number"))?,
        n.parse().map_err(|_| format!("`{n}` is not a number"))?,
    );
    if n == 0 || i >= n {
        return Err(format!("`{s}`: need 0 ≤ I < N"));
    }
    Ok((i, n))
}

/// Exit codes: 0 all good, 1 a check or a case failed, 2 bad input or I/O.
fn main() -> ExitCode {
    let code = |r: Result<bool, String>| match r {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("bentofrac: {e}");
            ExitCode::from(2)
        }
    };
    match Cli::parse().command {
        Command::Run {
            study,
            profile,
            jobs,
            out,
            only,
            resume,
            shard,
        } => code(run_study(
            &study,
            profile.as_deref(),
            RunOptions {
                jobs,
                out,
                only,
                resume,
                shard,
                quiet: false,
            },
        )),
        Command::RunCase { case, out } => code(run_case(&case, &out)),
        Command::List { study, profile } => code(list(&study, profile.as_deref())),
        Command::Check { dir } => code(check_dir(&dir)),
        Command::Compare { a, b, rtol, ignore } => code(compare_summaries(&a, &b, rtol, &ignore)),
        Command::Collect { dir } => code(collect(&dir)),
        Command::Plot { dir } => code(load_copy(&dir).and_then(|s| plot(&s, &dir)).map(|_| true)),
        Command::Verify {
            problem: Problem::Terzaghi,
            out,
            elements,
        } => code(verify_terzaghi(out, elements).map_err(|e| e.to_string())),
        Command::Bench { repeats, steps, linear } => {
            if repeats > 0 {
                bentofrac::bench::run(repeats);
            }
            if steps > 0 {
                bentofrac::bench::staggered(
                    steps,
                    match linear {
                        LinearArg::Lu => LinearSolver::Lu,
                        LinearArg::LdltGmres => LinearSolver::LdltGmres,
                    },
                );
            }
            ExitCode::SUCCESS
        }
    }
}

/// Where `run` keeps what `check` and `collect` need to know about the study.
const STUDY_COPY: &str = "study.yaml";
const PROFILE_FILE: &str = "profile.txt";

fn run_study(path: &Path, profile: Option<&str>, opts: RunOptions) -> Result<bool, String> {
    let study = runner::load(path, profile).map_err(|e| e.to_string())?;
    let out = opts.out.clone().unwrap_or_else(|| study.default_out());
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let text = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    bentofrac::output::vtu::write_atomic(&out.join(STUDY_COPY), &text).map_err(|e| e.to_string())?;
    bentofrac::output::vtu::write_atomic(&out.join(PROFILE_FILE), profile.unwrap_or("").as_bytes())
        .map_err(|e| e.to_string())?;
    let n = study.selected(&opts).len();
    say!(
        "{}: {} of {} cases, {} jobs, results in {}",
        study.file,
        n,
        study.cases.len(),
        opts.jobs,
        out.display()
    );
    let sharded = opts.shard.is_some();
    let opts = RunOptions {
        out: Some(out.clone()),
        ..opts
    };
    runner::run(&study, &opts).map_err(|e| e.to_string())?;
    if sharded {
        say!(
            "shard done; merge the shards with `bentofrac collect {}`",
            out.display()
        );
        return Ok(true);
    }
    summarise_and_check(&study, &out)
}

/// Writes summary.csv from every case result in `out`, prints it, evaluates the checks.
fn summarise_and_check(study: &LoadedStudy, out: &Path) -> Result<bool, String> {
    let rows = runner::collect_rows(study, out);
    let missing: Vec<&str> = study
        .cases
        .iter()
        .map(|c| c.expanded.id.as_str())
        .filter(|id| !rows.iter().any(|r| r.case == *id))
        .collect();
    let mut df = summary::frame(&rows).map_err(|e| e.to_string())?;
    write_csv_atomic(&mut df, &out.join("summary.csv")).map_err(|e| e.to_string())?;
    say!("{}", summary::brief(&rows));
    let failed: Vec<&summary::CaseRow> = rows.iter().filter(|r| r.status != "ok").collect();
    for r in &failed {
        say!("case {} FAILED: {}", r.case, r.message);
    }
    if !missing.is_empty() {
        say!("no result yet for: {}", missing.join(", "));
    }
    let ok_checks = run_checks(study, out, &df)?;
    plot(study, out)?;
    Ok(ok_checks && failed.is_empty() && missing.is_empty())
}

fn run_checks(study: &LoadedStudy, out: &Path, df: &DataFrame) -> Result<bool, String> {
    for why in &study.skipped_checks {
        say!("skipped in this profile: {why}");
    }
    if study.checks.is_empty() {
        say!("no checks declared");
        return Ok(true);
    }
    let mut series = HashMap::new();
    for c in &study.cases {
        let p = out.join(&c.expanded.id).join("timeseries.csv");
        if p.exists() {
            series.insert(
                c.expanded.id.clone(),
                read_csv(&p).map_err(|e| format!("{}: {e}", p.display()))?,
            );
        }
    }
    let results = runner::evaluate_checks(study, df, &series).map_err(|e| e.to_string())?;
    say!("{}", checks::print_table(&results));
    let mut table = checks::results_frame(&results);
    write_csv_atomic(&mut table, &out.join("checks.csv")).map_err(|e| e.to_string())?;
    Ok(results.iter().all(|r| r.pass))
}

fn plot(study: &LoadedStudy, out: &Path) -> Result<(), String> {
    let written = runner::plots::study_plots(out, &study.cases).map_err(|e| e.to_string())?;
    say!(
        "figures: {}",
        if written.is_empty() {
            "none".into()
        } else {
            written.join(", ")
        }
    );
    Ok(())
}

fn load_copy(dir: &Path) -> Result<LoadedStudy, String> {
    let profile = std::fs::read_to_string(dir.join(PROFILE_FILE)).unwrap_or_default();
    let profile = Some(profile.trim()).filter(|p| !p.is_empty());
    runner::load(&dir.join(STUDY_COPY), profile).map_err(|e| e.to_string())
}

fn check_dir(dir: &Path) -> Result<bool, String> {
    let study = load_copy(dir)?;
    let p = dir.join("summary.csv");
    let df = read_csv(&p).map_err(|e| format!("{}: {e}", p.display()))?;
    run_checks(&study, dir, &df)
}

fn collect(dir: &Path) -> Result<bool, String> {
    let study = load_copy(dir)?;
    summarise_and_check(&study, dir)
}

fn summary_path(p: &Path) -> PathBuf {
    if p.is_dir() {
        p.join("summary.csv")
    } else {
        p.to_path_buf()
    }
}

fn compare_summaries(a: &Path, b: &Path, rtol: f64, ignore: &[String]) -> Result<bool, String> {
    let (pa, pb) = (summary_path(a), summary_path(b));
    let drop = |df: DataFrame| df.drop_many(ignore.iter().map(|s| s.as_str()));
    let da = drop(read_csv(&pa).map_err(|e| format!("{}: {e}", pa.display()))?);
    let db = drop(read_csv(&pb).map_err(|e| format!("{}: {e}", pb.display()))?);
    let report = compare::compare(&da, &db, rtol);
    say!("{report}");
    Ok(report.within())
}

fn list(path: &Path, profile: Option<&str>) -> Result<bool, String> {
    let study = runner::load(path, profile).map_err(|e| e.to_string())?;
    say!(
        "{}: {} cases{}",
        study.file,
        study.cases.len(),
        profile.map(|p| format!(" (profile {p})")).unwrap_or_default()
    );
    for c in study.cases.iter().map(|c| &c.expanded) {
        let params: Vec<String> = c
            .parameters
            .iter()
            .map(|(k, v)| format!("{k} = {}", runner::show_value(v)))
            .collect();
        say!("  {:<32} {}", c.id, params.join(", "));
    }
    Ok(true)
}

fn run_case(path: &Path, out: &Path) -> Result<bool, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let config: bentofrac::study::schema::CaseConfig =
        serde_yaml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let spec = bentofrac::study::validate::validate(&config).map_err(|e| format!("{}: {e}", path.display()))?;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    faer::set_global_parallelism(faer::Par::Seq);
    let o = bentofrac::case::run(&spec, out, &[], |p| {
        eprint!("\rt = {:.4e} / {:.4e} s, dt {:.2e} s   ", p.t, p.end, p.dt);
    });
    eprintln!();
    match o.status {
        bentofrac::case::Status::Ok => {
            say!(
                "{}: {} steps ({} rejected) in {:.1} s; results in {}",
                path.display(),
                o.steps,
                o.rejected_steps,
                o.wall_s,
                out.display()
            );
            Ok(true)
        }
        bentofrac::case::Status::Failed(m) => {
            say!("{}: FAILED: {m}", path.display());
            Ok(false)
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
    say!(
        "Terzaghi consolidation: H = {} m, {} elements, {} steps, c = {:.4e} m²/s, p0 = {:.6} × load",
        case.height,
        elements,
        steps.len(),
        case.consolidation_coefficient(),
        case.undrained_pressure() / case.load
    );
    say!(
        "{:>8} {:>8} {:>12} {:>12} {:>10}",
        "T",
        "z/H",
        "p/load",
        "exact",
        "error"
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
                say!(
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
    say!(
        "max error {worst:.3e} of the load: {} (limit 1 %); results in {}",
        if pass { "pass" } else { "FAIL" },
        out.display()
    );
    Ok(pass)
}
