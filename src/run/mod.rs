//! Running a study: load and validate every case up front, run the case matrix on a rayon
//! pool (one thread per case, the solver single-threaded inside), show progress, write
//! each case's results atomically as it finishes, then collect the summary table.
//! A case's result counts only while its stored `case.yaml` is the case the study now
//! expands to: `--resume` reruns a changed case and the summary leaves it out, and
//! continues an interrupted or killed one from its checkpoint (`case::checkpoint`). A stop
//! asked for (Ctrl-C, SIGTERM, see [`interrupt`]) starts no further case and ends running
//! ones between steps, with a checkpoint. This layer knows cases only through `case::run`.

pub mod figure;
pub mod interrupt;
mod load;
pub mod plots;
pub mod summary;

pub use interrupt::StopFlag;
pub use load::{load, LoadedStudy, MetricsConfig, StudyCase};

use crate::case::{self, CaseOutcome, Progress};
use crate::output::atomic::write_atomic;
use crate::report::checks::{self as checks, CheckError, CheckResult};
use crate::study::schema::CaseConfig;
use crate::study::sweep::SweepError;
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use summary::{CaseRow, Cell};

/// A study that cannot be loaded or run, with the file and what is wrong.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    #[error("{file}: cannot read")]
    Read { file: String, source: std::io::Error },
    /// The file does not have the shape of a study (serde's message with the key path,
    /// line and column, and the nearest valid key or word).
    #[error("{0}")]
    Format(String),
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// Cases whose values cannot be used: each message with the ids of the cases it
    /// applies to.
    #[error("{}", cases_message(file, errors))]
    Cases {
        file: String,
        errors: Vec<(Vec<String>, String)>,
    },
    /// A bad value outside the cases (`metrics`, `checks[i]`).
    #[error("{file}: {key}: {message}")]
    Key { file: String, key: String, message: String },
    /// A check that cannot be evaluated on this study's results.
    #[error("{file}: checks")]
    Checks { file: String, source: CheckError },
    #[error("{}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
    #[error("case {case}: {message}")]
    Case { case: String, message: String },
    #[error("thread pool: {0}")]
    ThreadPool(String),
}

fn cases_message(file: &str, errors: &[(Vec<String>, String)]) -> String {
    let lines: Vec<String> = errors
        .iter()
        .map(|(ids, m)| {
            let which = if ids.len() == 1 { "case" } else { "cases" };
            format!("{file}: {which} {}: {m}", ids.join(", "))
        })
        .collect();
    lines.join("\n")
}

/// How `run` was asked to behave.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    pub jobs: usize,
    pub out: Option<PathBuf>,
    /// Only cases whose id contains this text.
    pub only: Option<String>,
    /// Skip cases that already finished successfully in `out` from the case file the study
    /// now gives.
    pub resume: bool,
    /// (i, n): run only cases with index ≡ i (mod n), 0-based.
    pub shard: Option<(usize, usize)>,
    pub quiet: bool,
    /// Once set, no further case starts and running cases end `interrupted`.
    pub stop: StopFlag,
}

impl LoadedStudy {
    /// Default output folder `results/<study>[-<profile>]`.
    pub fn default_out(&self) -> PathBuf {
        let mut name = self.name.clone();
        if let Some(p) = &self.profile {
            name = format!("{name}-{p}");
        }
        PathBuf::from("results").join(name)
    }

    /// The cases this invocation runs (by `--only` and `--shard`).
    pub fn selected(&self, opts: &RunOptions) -> Vec<usize> {
        (0..self.cases.len())
            .filter(|&i| {
                opts.only
                    .as_ref()
                    .is_none_or(|p| self.cases[i].expanded.id.contains(p.as_str()))
            })
            .filter(|&i| opts.shard.is_none_or(|(k, n)| i % n == k))
            .collect()
    }
}

/// File name of a finished case's summary row.
pub const RESULT_FILE: &str = "result.yaml";

/// File name of a case's fully expanded case file, which its result was computed from.
pub const CASE_FILE: &str = "case.yaml";

/// What a run of the study into a folder will do.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Plan {
    /// Indices of the cases it runs, in case-matrix order.
    pub todo: Vec<usize>,
    /// Ids of the selected cases whose stored result was computed from another case file
    /// than the study now gives (with `--resume` they are among `todo`).
    pub changed: Vec<String>,
}

/// The cases a run with `opts` runs into `out`: the selected ones, and with `--resume`
/// only those without a current `ok` result (failed, interrupted, changed or not run).
pub fn plan(study: &LoadedStudy, opts: &RunOptions, out: &Path) -> Plan {
    let mut plan = Plan::default();
    for i in study.selected(opts) {
        let case = &study.cases[i];
        let done = match stored(&out.join(&case.expanded.id), case) {
            Stored::Result(row) => row.status == "ok",
            Stored::Changed => {
                plan.changed.push(case.expanded.id.clone());
                false
            }
            Stored::NoResult => false,
        };
        if !(opts.resume && done) {
            plan.todo.push(i);
        }
    }
    plan
}

/// Runs the selected cases; returns the rows of every case that has a result in `out`
/// (this run's and, with `--resume` or earlier shards, previous ones).
pub fn run(study: &LoadedStudy, opts: &RunOptions) -> Result<Vec<CaseRow>, StudyError> {
    let out = opts.out.clone().unwrap_or_else(|| study.default_out());
    run_planned(study, opts, &plan(study, opts, &out))
}

/// [`run`] with the plan already made (the command line prints it before running).
pub fn run_planned(study: &LoadedStudy, opts: &RunOptions, plan: &Plan) -> Result<Vec<CaseRow>, StudyError> {
    let out = opts.out.clone().unwrap_or_else(|| study.default_out());
    std::fs::create_dir_all(&out).map_err(|source| StudyError::Io {
        path: out.clone(),
        source,
    })?;
    faer::set_global_parallelism(faer::Par::Seq);
    let todo = &plan.todo;
    let multi = if opts.quiet {
        MultiProgress::with_draw_target(indicatif::ProgressDrawTarget::hidden())
    } else {
        MultiProgress::new()
    };
    let overall = multi.add(ProgressBar::new(todo.len() as u64));
    overall.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} cases, {elapsed}")
            .unwrap()
            .progress_chars("=> "),
    );
    overall.set_prefix(study.name.clone());
    let errors = Mutex::new(Vec::new());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.max(1))
        .build()
        .map_err(|e| StudyError::ThreadPool(e.to_string()))?;
    pool.install(|| {
        todo.par_iter().for_each(|&i| {
            if opts.stop.is_set() {
                return;
            }
            let case = &study.cases[i];
            let bar = multi.insert_before(&overall, ProgressBar::new(1000));
            bar.set_style(
                ProgressStyle::with_template("{prefix:>24} [{bar:30}] t = {msg}")
                    .unwrap()
                    .progress_chars("=> "),
            );
            bar.set_prefix(case.expanded.id.clone());
            let say = |line: String| multi.suspend(|| crate::say!("{line}"));
            if let Err(e) = run_one(study, case, &out, &bar, opts, &say) {
                errors.lock().unwrap().push(e);
            }
            bar.finish_and_clear();
            overall.inc(1);
        })
    });
    overall.finish();
    if let Some(e) = errors.into_inner().unwrap().into_iter().next() {
        return Err(e);
    }
    Ok(collect_rows(study, &out))
}

/// A case's folder against the case as the study now expands it.
enum Stored {
    /// No result: not run yet, or stopped without one (killed).
    NoResult,
    /// A result computed from another case file (or with none beside it).
    Changed,
    /// The result of this very case.
    Result(CaseRow),
}

fn stored(dir: &Path, case: &StudyCase) -> Stored {
    let Some(row) = read_row(&dir.join(RESULT_FILE)) else {
        return Stored::NoResult;
    };
    let same = std::fs::read_to_string(dir.join(CASE_FILE))
        .ok()
        .and_then(|text| serde_yaml::from_str::<CaseConfig>(&text).ok())
        .is_some_and(|config| config == case.config);
    if same {
        Stored::Result(row)
    } else {
        Stored::Changed
    }
}

fn read_row(path: &Path) -> Option<CaseRow> {
    serde_yaml::from_str(&std::fs::read_to_string(path).ok()?).ok()
}

/// Rows of every case of the study with a current result in `out`, in case-matrix order.
/// A result computed from another case file than the study now gives is left out, with
/// a warning on stderr. Each row is rebuilt from the case's `timeseries.csv` with the
/// current metric definitions ([`summary::refresh`]), keeping its status and message. A
/// case without one (it failed at set-up), or whose time series cannot be read, keeps its
/// stored row; the latter with a warning on stderr.
pub fn collect_rows(study: &LoadedStudy, out: &Path) -> Vec<CaseRow> {
    study
        .cases
        .iter()
        .filter_map(|c| {
            let dir = out.join(&c.expanded.id);
            let stored = match stored(&dir, c) {
                Stored::Result(row) => row,
                Stored::NoResult => return None,
                Stored::Changed => {
                    eprintln!(
                        "warning: {}: left out of the summary: its result was computed from another {CASE_FILE} \
                         than the study gives now (`run --resume` runs it again)",
                        c.expanded.id
                    );
                    return None;
                }
            };
            match refreshed(study, c, &stored, &dir) {
                Ok(row) => Some(CaseRow {
                    status: stored.status,
                    message: stored.message,
                    ..row
                }),
                Err(e) => {
                    let e = crate::chain::Chain(&e);
                    eprintln!("warning: {}: summary row kept as stored: {e}", c.expanded.id);
                    Some(stored)
                }
            }
        })
        .collect()
}

fn refreshed(
    study: &LoadedStudy,
    case: &StudyCase,
    stored: &CaseRow,
    dir: &Path,
) -> Result<CaseRow, crate::output::read::ReadError> {
    let series = dir.join("timeseries.csv");
    if !series.exists() {
        return Ok(stored.clone());
    }
    let (names, samples) = case::read_timeseries(&series)?;
    Ok(summary::refresh(
        &case.expanded,
        stored,
        names,
        samples,
        case.spec.pw0(),
        case.spec.initial.least_stress(),
        &study.metrics,
    ))
}

/// Runs one case into `out/<id>/`; a failing or panicking case becomes a failed row, one
/// stopped by `opts.stop` an interrupted row. With `opts.resume` it continues from its
/// checkpoint if it has a usable one, and says (with `say`) from which time, or why not.
fn run_one(
    study: &LoadedStudy,
    case: &StudyCase,
    out: &Path,
    bar: &ProgressBar,
    opts: &RunOptions,
    say: &dyn Fn(String),
) -> Result<(), StudyError> {
    let stop = &opts.stop;
    let expanded = &case.expanded;
    let dir = out.join(&expanded.id);
    let io = |path: PathBuf| move |source| StudyError::Io { path, source };
    let serde = |e: serde_yaml::Error| StudyError::Case {
        case: expanded.id.clone(),
        message: e.to_string(),
    };
    std::fs::create_dir_all(&dir).map_err(io(dir.clone()))?;
    // A stale row must not outlive a rerun; a missing one is what a new case has.
    match std::fs::remove_file(dir.join(RESULT_FILE)) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(io(dir.join(RESULT_FILE))(e)),
        _ => {}
    }
    let yaml = serde_yaml::to_string(&case.config).map_err(serde)?;
    let checkpoints = case::Checkpointing::new(&dir, case::checkpoint::fingerprint(&yaml), opts.resume);
    if let Some(line) = checkpoints
        .describe()
        .filter(|_| case.spec.outputs.checkpoint_every.is_some())
    {
        say(format!("case {}: {line}", expanded.id));
    }
    write_atomic(&dir.join(CASE_FILE), yaml.as_bytes()).map_err(io(dir.join(CASE_FILE)))?;
    let progress = |p: Progress| {
        bar.set_position((1000.0 * p.t / p.end) as u64);
        bar.set_message(format!(
            "{:.4e} / {:.4e} s, dt {:.2e} s, {} it, {} rejected",
            p.t, p.end, p.dt, p.staggered_iterations, p.rejected
        ));
    };
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        case::run(
            &case.spec,
            &dir,
            &study.metric_times,
            Some(checkpoints),
            progress,
            &|| stop.is_set(),
        )
    }))
    .unwrap_or_else(|panic| {
        let msg = panic
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_else(|| "unknown panic".into());
        CaseOutcome::failed_setup(format!("panic: {msg}"), 0.0)
    });
    let row = summary::row(expanded, &outcome, &study.metrics);
    let text = serde_yaml::to_string(&row).map_err(serde)?;
    write_atomic(&dir.join(RESULT_FILE), text.as_bytes()).map_err(io(dir.join(RESULT_FILE)))
}

/// Formats a parameter value for `list`.
pub fn show_value(v: &serde_yaml::Value) -> String {
    match v {
        serde_yaml::Value::String(s) => s.clone(),
        other => serde_yaml::to_string(other).unwrap_or_default().trim().to_string(),
    }
}

/// A summary cell from a swept value: a number in the unit written, or text.
pub fn param_cell(v: &serde_yaml::Value) -> (Cell, Option<String>) {
    match v {
        serde_yaml::Value::Number(n) => (Cell::Num(n.as_f64().unwrap_or(f64::NAN)), None),
        serde_yaml::Value::String(s) => {
            let mut it = s.trim().splitn(2, char::is_whitespace);
            let (num, unit) = (it.next().unwrap_or(""), it.next().map(str::trim));
            match (num.parse::<f64>(), unit) {
                (Ok(x), Some(u)) if !u.is_empty() => (Cell::Num(x), Some(u.to_string())),
                (Ok(x), _) => (Cell::Num(x), None),
                _ => (Cell::Text(s.clone()), None),
            }
        }
        serde_yaml::Value::Bool(b) => (Cell::Text(b.to_string()), None),
        other => (Cell::Text(show_value(other)), None),
    }
}

/// Evaluates the study's checks one at a time, so that a check naming a case of the
/// matrix that has no result (not run yet, or failed) fails on its own and the others
/// are still evaluated; a case the matrix does not have is a configuration error (which
/// `load` has already ruled out for the study file as loaded). A missing result fails even
/// a check marked `known_deviation`: the check was not evaluated, so its mark says nothing.
pub fn evaluate_checks(
    study: &LoadedStudy,
    summary: &polars::prelude::DataFrame,
    series: &std::collections::HashMap<String, polars::prelude::DataFrame>,
) -> Result<Vec<CheckResult>, StudyError> {
    let mut results = Vec::new();
    for c in &study.checks {
        match checks::evaluate(std::slice::from_ref(c), summary, series) {
            Ok(r) => results.extend(r),
            Err(CheckError::UnknownCase { check, case })
                if study
                    .cases
                    .iter()
                    .any(|c| c.expanded.id == case || c.expanded.label.as_deref() == Some(case.as_str())) =>
            {
                results.push(CheckResult::new(
                    check,
                    case.clone(),
                    format!("no result for case '{case}'"),
                    "a result for every case the check names".into(),
                    false,
                ))
            }
            Err(source) => {
                return Err(StudyError::Checks {
                    file: study.file.clone(),
                    source,
                })
            }
        }
    }
    Ok(results)
}
