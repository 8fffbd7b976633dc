//! The `bentofrac` command line: the arguments, one call into [`bentofrac::workflow`] per
//! command, and the exit code.

use bentofrac::run::{interrupt, RunOptions, StopFlag};
use bentofrac::solver::newton::LinearSolver;
use bentofrac::workflow;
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
        /// Run only the cases without a current good result in the output folder: failed,
        /// interrupted, not run, or computed from a case.yaml the study no longer gives.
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
        /// Continue from the folder's checkpoint (of this case file), if it has one.
        #[arg(long)]
        resume: bool,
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
    /// Write DIR/report.md: provenance, cases, summary, checks and figures as one Markdown
    /// page (`run` and `collect` write it too).
    Report { dir: PathBuf },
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
        /// HM linear solver of the staggered steps: `lu` (the default) or `ldlt-gmres`.
        #[arg(long, value_enum, default_value_t = LinearArg::Lu)]
        linear: LinearArg,
        /// A whole case to time, `STUDY.yaml[#CASE][@PROFILE]` (CASE: text its id contains);
        /// repeatable.
        #[arg(long = "case")]
        cases: Vec<bentofrac::bench::CaseSelector>,
        /// Time every `--case` with its element sizes divided by each of these (1: the
        /// study's mesh; `--refine 1 --refine 2` times h and h/2 in one run).
        #[arg(long = "refine", value_parser = clap::value_parser!(u32).range(1..), default_value = "1")]
        refine: Vec<u32>,
        /// End every `--case` at this time if it ends later, e.g. `300 s`.
        #[arg(long, value_parser = parse_time)]
        until: Option<f64>,
        /// Folder of `bench.csv`.
        #[arg(long, default_value = "results/bench")]
        out: PathBuf,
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

/// A positive finite time with its unit (`300 s`, `5 min`), in seconds.
fn parse_time(s: &str) -> Result<f64, String> {
    use bentofrac::units::{parse_quantity, Dimension, Value};
    match parse_quantity(s, Dimension::Time) {
        Ok(Value::Finite(t)) if t > 0.0 => Ok(t),
        Ok(_) => Err(format!("`{s}`: expected a positive finite time")),
        Err(e) => Err(format!("`{s}`: {e}")),
    }
}

/// A flag that the first Ctrl-C or SIGTERM sets (the run stops gracefully, with
/// checkpoints); a second one ends the process at once.
fn stop_on_signals() -> StopFlag {
    interrupt::on_signals().unwrap_or_else(|e| {
        eprintln!("bentofrac: warning: Ctrl-C will end the run at once: {e}");
        StopFlag::default()
    })
}

/// Exit codes: 0 all good, 1 a check or a case failed, 2 bad input or I/O, 130 a run
/// stopped by Ctrl-C (or SIGTERM).
fn main() -> ExitCode {
    let code = |r: workflow::Result<bool>| match r {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("bentofrac: {}", e.chain());
            ExitCode::from(e.exit_code())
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
        } => {
            let stop = stop_on_signals();
            code(workflow::run_study(
                &study,
                profile.as_deref(),
                RunOptions {
                    jobs,
                    out,
                    only,
                    resume,
                    shard,
                    quiet: false,
                    stop,
                },
            ))
        }
        Command::RunCase { case, out, resume } => code(workflow::run_case(&case, &out, resume, &stop_on_signals())),
        Command::List { study, profile } => code(workflow::list(&study, profile.as_deref())),
        Command::Check { dir } => code(workflow::check_dir(&dir)),
        Command::Compare { a, b, rtol, ignore } => code(workflow::compare_summaries(&a, &b, rtol, &ignore)),
        Command::Collect { dir } => code(workflow::collect(&dir)),
        Command::Plot { dir } => code(workflow::plot_dir(&dir)),
        Command::Report { dir } => code(workflow::report_dir(&dir)),
        Command::Verify {
            problem: Problem::Terzaghi,
            out,
            elements,
        } => code(workflow::verify_terzaghi(&out, elements)),
        Command::Bench {
            repeats,
            steps,
            linear,
            cases,
            refine,
            until,
            out,
        } => {
            let linear = match linear {
                LinearArg::Lu => LinearSolver::Lu,
                LinearArg::LdltGmres => LinearSolver::LdltGmres,
            };
            let variants: Vec<_> = refine
                .iter()
                .map(|&k| bentofrac::bench::CaseVariant {
                    refine: k as usize,
                    until,
                })
                .collect();
            code(workflow::bench(repeats, steps, linear, &cases, &variants, &out).map(|()| true))
        }
    }
}
