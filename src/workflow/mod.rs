//! The command line's workflows as library calls: running, collecting, checking, plotting
//! and listing a study ([`study`]), writing a results folder's page ([`report`]), running
//! one case file ([`case`]), comparing two summaries ([`compare`]), the Terzaghi
//! verification and the benchmarks. This module holds
//! the conventions of a results folder (the study copy and profile that `check`, `collect`
//! and `plot` reload, and its [`provenance`]), the calls into the loader and the table I/O
//! they share, and [`say!`](crate::say), their stdout. Each workflow returns `Ok(true)` when
//! all is well, `Ok(false)` when a check or a case failed, and an [`Error`] for bad input or
//! I/O or an interrupted run.

pub mod case;
pub mod compare;
pub mod error;
pub mod provenance;
pub mod report;
pub mod study;

pub use case::run_case;
pub use compare::compare_summaries;
pub use error::{Error, Result};
pub use report::report_dir;
pub use study::{check_dir, collect, list, plot, plot_dir, run_checks, run_study, summarise_and_check};

use crate::report::{read_csv, write_csv_atomic};
use crate::run::{self as runner, LoadedStudy};
use crate::solver::newton::LinearSolver;
use polars::prelude::DataFrame;
use provenance::{Provenance, PROVENANCE_FILE};
use std::path::Path;

/// `println!` that ends the program quietly when stdout is a closed pipe (as in
/// `bentofrac compare a b | head`), with the exit status of a process killed by SIGPIPE.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::workflow::emit(format_args!($($arg)*))
    };
}
pub use crate::say;

/// Writes one line to stdout for [`say!`](crate::say): exits with 141 on a closed pipe,
/// with 2 on any other write error.
pub fn emit(line: std::fmt::Arguments) {
    use std::io::Write;
    if let Err(e) = writeln!(std::io::stdout().lock(), "{line}") {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(141);
        }
        eprintln!("bentofrac: cannot write to stdout: {e}");
        std::process::exit(2);
    }
}

/// Where `run` keeps what `check` and `collect` need to know about the study.
const STUDY_COPY: &str = "study.yaml";
const PROFILE_FILE: &str = "profile.txt";

/// Loads and validates a study file with a profile (the one call of [`runner::load`]).
fn load_study(path: &Path, profile: Option<&str>) -> Result<LoadedStudy> {
    Ok(runner::load(path, profile)?)
}

/// A run's study file as its results folder keeps it: the bytes, the profile and the
/// provenance of the run.
struct StudyCopy {
    text: Vec<u8>,
    profile: String,
    provenance: Provenance,
}

impl StudyCopy {
    fn read(path: &Path, profile: Option<&str>) -> Result<Self> {
        let text = std::fs::read(path).map_err(|e| io_err(path, e))?;
        Ok(Self {
            provenance: Provenance::of_run(path, &text, profile),
            profile: profile.unwrap_or("").to_string(),
            text,
        })
    }

    /// True when `out` already keeps this study file and profile.
    fn is_in(&self, out: &Path) -> bool {
        std::fs::read(out.join(STUDY_COPY)).is_ok_and(|t| t == self.text)
            && std::fs::read_to_string(out.join(PROFILE_FILE)).is_ok_and(|p| p.trim() == self.profile)
    }

    /// Writes the study copy, the profile name and the provenance into `out`.
    fn save(&self, out: &Path) -> Result<()> {
        write_file(&out.join(STUDY_COPY), &self.text)?;
        write_file(&out.join(PROFILE_FILE), self.profile.as_bytes())?;
        let yaml = serde_yaml::to_string(&self.provenance).map_err(|source| Error::Yaml {
            path: out.join(PROVENANCE_FILE),
            source,
        })?;
        write_file(&out.join(PROVENANCE_FILE), yaml.as_bytes())
    }
}

/// The provenance kept in the results folder `dir`, if it has one.
fn read_provenance(dir: &Path) -> Result<Option<Provenance>> {
    let path = dir.join(PROVENANCE_FILE);
    match std::fs::read_to_string(&path) {
        Ok(text) => serde_yaml::from_str(&text)
            .map(Some)
            .map_err(|source| Error::Yaml { path, source }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(io_err(&path, e)),
    }
}

/// Reloads the study of a results folder from the copy `run` left there, with its profile.
pub fn load_copy(dir: &Path) -> Result<LoadedStudy> {
    let profile = std::fs::read_to_string(dir.join(PROFILE_FILE)).unwrap_or_default();
    let profile = Some(profile.trim()).filter(|p| !p.is_empty());
    load_study(&dir.join(STUDY_COPY), profile)
}

/// An I/O error about `path`.
fn io_err(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    crate::output::atomic::write_atomic(path, bytes).map_err(|e| io_err(path, e))
}

fn read_table(path: &Path) -> Result<DataFrame> {
    read_csv(path).map_err(|source| Error::Polars {
        path: path.to_path_buf(),
        source,
    })
}

fn write_table(df: &mut DataFrame, path: &Path) -> Result<()> {
    write_csv_atomic(df, path).map_err(|e| io_err(path, e))
}

/// Runs the Terzaghi verification into `out` (see [`crate::verify::terzaghi_report`]);
/// true when it passes.
pub fn verify_terzaghi(out: &Path, elements: usize) -> Result<bool> {
    crate::verify::terzaghi_report::run(out, elements).map_err(|e| io_err(out, e))
}

/// The benchmarks: `repeats` assemblies and factorisations per mesh, then `steps`
/// staggered steps with the `linear` solver (either skipped when zero), then each whole
/// case of `cases`; the figures go to `out/bench.csv` as well as to stdout.
pub fn bench(
    repeats: usize,
    steps: usize,
    linear: LinearSolver,
    cases: &[crate::bench::CaseSelector],
    variants: &[crate::bench::CaseVariant],
    out: &Path,
) -> Result<()> {
    let mut rows = crate::bench::machine();
    if repeats > 0 {
        rows.extend(crate::bench::run(repeats));
    }
    if steps > 0 {
        rows.extend(crate::bench::staggered(steps, linear));
    }
    for c in cases {
        rows.extend(crate::bench::whole_case_variants(c, variants).map_err(Error::Bench)?);
    }
    create_dir(out)?;
    let path = out.join("bench.csv");
    let table: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            vec![
                r.table.to_string(),
                r.case.clone(),
                r.quantity.clone(),
                format!("{}", r.value),
                r.unit.to_string(),
            ]
        })
        .collect();
    crate::output::write_csv(&path, &["table", "case", "quantity", "value", "unit"], &table)
        .map_err(|e| io_err(&path, e))?;
    say!("figures written to {}", path.display());
    Ok(())
}
