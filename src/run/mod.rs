//! Running a study: load and validate every case up front, run the case matrix on a rayon
//! pool (one thread per case, the solver single-threaded inside), show progress, write
//! each case's results atomically as it finishes, then collect the summary table.
//! This layer knows cases only through `case::run`.

pub mod plots;
pub mod summary;

use crate::case::{self, CaseOutcome, Progress};
use crate::output::vtu::write_atomic;
use crate::report::checks::{self as checks, Check, CheckError, CheckResult};
use crate::study::schema::CaseConfig;
use crate::study::sweep::{self, ExpandedCase};
use crate::units::{Dimension, RawQuantity};
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use summary::{CaseRow, Cell};

/// A study file as a whole, for validation with line and column numbers.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyShape {
    #[allow(dead_code)]
    name: String,
    #[serde(default)]
    #[allow(dead_code)]
    description: String,
    #[allow(dead_code)]
    base: CaseConfig,
    #[serde(default)]
    #[allow(dead_code)]
    sweep: Option<serde_yaml::Value>,
    #[serde(default)]
    #[allow(dead_code)]
    profiles: Option<serde_yaml::Value>,
    #[serde(default)]
    metrics: MetricsConfig,
    /// Checks, each optionally with `profiles: { NAME: { key: value, ... } }`, fields that
    /// replace the check's own under that profile (e.g. a looser bound on a coarse mesh).
    #[serde(default)]
    checks: Vec<serde_yaml::Value>,
}

/// Resolves check `i` for the active profile and parses it.
fn resolve_check(
    file: &str,
    i: usize,
    raw: &serde_yaml::Value,
    profile: Option<&str>,
    known_profiles: &[String],
) -> Result<Resolved, StudyError> {
    let err = |m: String| StudyError(format!("{file}: checks[{i}]: {m}"));
    let mut check = raw.clone();
    let mut skip = None;
    if let Some(map) = check.as_mapping_mut() {
        if let Some(per) = map.remove("profiles") {
            let per = per
                .as_mapping()
                .ok_or_else(|| err("`profiles` must map profile names to field overrides".into()))?;
            for (name, fields) in per {
                let name = name.as_str().unwrap_or_default();
                if !known_profiles.iter().any(|p| p == name) {
                    let hint = sweep::nearest(known_profiles.iter().map(String::as_str), name)
                        .map(|k| format!(" (did you mean `{k}`?)"))
                        .unwrap_or_default();
                    return Err(err(format!("profiles.{name}: the study has no such profile{hint}")));
                }
                if Some(name) != profile {
                    continue;
                }
                let fields = fields
                    .as_mapping()
                    .ok_or_else(|| err(format!("profiles.{name} must be a mapping of check fields")))?;
                for (k, v) in fields {
                    if k.as_str() == Some("skip") {
                        match v.as_str() {
                            Some(why) if !why.trim().is_empty() => skip = Some(why.to_string()),
                            _ => return Err(err(format!("profiles.{name}.skip must give the reason as text"))),
                        }
                    } else {
                        map.insert(k.clone(), v.clone());
                    }
                }
            }
        }
    }
    let check: Check = serde_yaml::from_value(check).map_err(|e| err(e.to_string()))?;
    Ok(match skip {
        Some(why) => Resolved::Skipped(format!("{}: {why}", check.name())),
        None => Resolved::Check(check),
    })
}

/// A check as the selected profile sees it: evaluated, or skipped with its reason
/// (`profiles: { <name>: { skip: "<why>" } }`, e.g. a time the coarse profile does not reach).
enum Resolved {
    Check(Check),
    Skipped(String),
}

/// What the summary extracts beyond the fixed columns.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsConfig {
    /// Least prominence of a pressure peak (default 0.05 MPa).
    #[serde(default)]
    pub prominence: Option<RawQuantity>,
    /// Times at which fracture length and monitor values are reported.
    #[serde(default)]
    pub times: Vec<RawQuantity>,
}

/// A study that failed to load, with the file and what is wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyError(pub String);

impl fmt::Display for StudyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for StudyError {}

/// A loaded, fully validated study.
pub struct LoadedStudy {
    pub name: String,
    pub file: String,
    pub cases: Vec<(ExpandedCase, CaseConfig)>,
    pub metrics: MetricsConfig,
    /// `metrics.times` in seconds: the steps land on them.
    pub metric_times: Vec<f64>,
    pub checks: Vec<Check>,
    /// Checks the selected profile skips, as "name: reason".
    pub skipped_checks: Vec<String>,
    pub profile: Option<String>,
}

/// A serde_yaml error with the file name and, for an unknown key, the nearest valid one
/// (serde_yaml already gives the key path, the expected keys and the line and column).
fn yaml_error(file: &str, e: &serde_yaml::Error) -> String {
    let msg = e.to_string();
    let suggestion = (|| {
        let rest = msg.split_once("unknown field `")?.1;
        let (got, rest) = rest.split_once('`')?;
        let expected = rest.split_once("expected")?.1;
        let keys: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
        sweep::nearest(keys.iter().copied(), got).map(|k| format!(" (did you mean `{k}`?)"))
    })();
    format!("{file}: {msg}{}", suggestion.unwrap_or_default())
}

/// Reads a study, validates its base with locations, expands the case matrix and checks
/// every case's values, so that nothing runs unless every case can.
pub fn load(path: &Path, profile: Option<&str>) -> Result<LoadedStudy, StudyError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| StudyError(format!("{file}: cannot read: {e}")))?;
    let shape: StudyShape = serde_yaml::from_str(&text).map_err(|e| StudyError(yaml_error(&file, &e)))?;
    let study = sweep::parse_study(&file, &text).map_err(|e| StudyError(e.to_string()))?;
    let expanded = sweep::expand(&study, &file, profile).map_err(|e| StudyError(e.to_string()))?;
    let mut cases = Vec::with_capacity(expanded.len());
    for c in expanded {
        let config: CaseConfig =
            serde_yaml::from_value(c.config.clone()).map_err(|e| StudyError(format!("{file}: case {}: {e}", c.id)))?;
        crate::study::build::build(&config).map_err(|e| StudyError(format!("{file}: case {}: {e}", c.id)))?;
        cases.push((c, config));
    }
    let prominence = shape
        .metrics
        .prominence
        .as_ref()
        .map(|q| q.finite_si(Dimension::Pressure))
        .transpose();
    if let Err(e) = prominence {
        return Err(StudyError(format!("{file}: metrics.prominence: {e}")));
    }
    let metric_times = shape
        .metrics
        .times
        .iter()
        .enumerate()
        .map(|(i, q)| {
            q.finite_si(Dimension::Time)
                .map_err(|e| StudyError(format!("{file}: metrics.times[{i}]: {e}")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let known_profiles: Vec<String> = shape
        .profiles
        .as_ref()
        .and_then(|p| p.as_mapping())
        .map(|m| m.keys().filter_map(|k| k.as_str().map(str::to_string)).collect())
        .unwrap_or_default();
    let (mut checks, mut skipped_checks) = (Vec::new(), Vec::new());
    for (i, c) in shape.checks.iter().enumerate() {
        match resolve_check(&file, i, c, profile, &known_profiles)? {
            Resolved::Check(c) => checks.push(c),
            Resolved::Skipped(why) => skipped_checks.push(why),
        }
    }
    Ok(LoadedStudy {
        name: study.name,
        file,
        cases,
        metrics: shape.metrics,
        metric_times,
        checks,
        skipped_checks,
        profile: profile.map(str::to_string),
    })
}

/// How `run` was asked to behave.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    pub jobs: usize,
    pub out: Option<PathBuf>,
    /// Only cases whose id contains this text.
    pub only: Option<String>,
    /// Skip cases that already finished successfully in `out`.
    pub resume: bool,
    /// (i, n): run only cases with index ≡ i (mod n), 0-based.
    pub shard: Option<(usize, usize)>,
    pub quiet: bool,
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
                    .is_none_or(|p| self.cases[i].0.id.contains(p.as_str()))
            })
            .filter(|&i| opts.shard.is_none_or(|(k, n)| i % n == k))
            .collect()
    }
}

/// File name of a finished case's summary row.
pub const RESULT_FILE: &str = "result.yaml";

/// Runs the selected cases; returns the rows of every case that has a result in `out`
/// (this run's and, with `--resume` or earlier shards, previous ones).
pub fn run(study: &LoadedStudy, opts: &RunOptions) -> Result<Vec<CaseRow>, StudyError> {
    let out = opts.out.clone().unwrap_or_else(|| study.default_out());
    std::fs::create_dir_all(&out).map_err(|e| StudyError(format!("{}: {e}", out.display())))?;
    faer::set_global_parallelism(faer::Par::Seq);
    let selected = study.selected(opts);
    let todo: Vec<usize> = selected
        .into_iter()
        .filter(|&i| !(opts.resume && finished_ok(&out.join(&study.cases[i].0.id))))
        .collect();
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
        .map_err(|e| StudyError(format!("thread pool: {e}")))?;
    pool.install(|| {
        todo.par_iter().for_each(|&i| {
            let (expanded, config) = &study.cases[i];
            let bar = multi.insert_before(&overall, ProgressBar::new(1000));
            bar.set_style(
                ProgressStyle::with_template("{prefix:>24} [{bar:30}] t = {msg}")
                    .unwrap()
                    .progress_chars("=> "),
            );
            bar.set_prefix(expanded.id.clone());
            if let Err(e) = run_one(study, expanded, config, &out, &bar) {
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

fn finished_ok(dir: &Path) -> bool {
    read_row(&dir.join(RESULT_FILE)).is_some_and(|r| r.status == "ok")
}

fn read_row(path: &Path) -> Option<CaseRow> {
    serde_yaml::from_str(&std::fs::read_to_string(path).ok()?).ok()
}

/// Rows of every case of the study with a result in `out`, in case-matrix order.
/// Each row is rebuilt from the case's `timeseries.csv` with the current metric definitions
/// ([`summary::refresh`]). A case without one (it failed at set-up), or whose time series
/// cannot be read, keeps its stored row; the latter with a warning on stderr.
pub fn collect_rows(study: &LoadedStudy, out: &Path) -> Vec<CaseRow> {
    study
        .cases
        .iter()
        .filter_map(|(c, config)| {
            let dir = out.join(&c.id);
            let stored = read_row(&dir.join(RESULT_FILE))?;
            match refreshed(study, c, config, &stored, &dir) {
                Ok(row) => Some(row),
                Err(e) => {
                    eprintln!("warning: {}: summary row kept as stored: {e}", c.id);
                    Some(stored)
                }
            }
        })
        .collect()
}

fn refreshed(
    study: &LoadedStudy,
    case: &ExpandedCase,
    config: &CaseConfig,
    stored: &CaseRow,
    dir: &Path,
) -> Result<CaseRow, String> {
    let series = dir.join("timeseries.csv");
    if !series.exists() {
        return Ok(stored.clone());
    }
    let (names, samples) = case::read_timeseries(&series)?;
    let (_, setup) = crate::study::build::build(config).map_err(|e| e.to_string())?;
    Ok(summary::refresh(
        case,
        stored,
        names,
        samples,
        setup.pw0,
        setup.least_stress,
        &study.metrics,
    ))
}

/// Runs one case into `out/<id>/`; a failing or panicking case becomes a failed row.
fn run_one(
    study: &LoadedStudy,
    expanded: &ExpandedCase,
    config: &CaseConfig,
    out: &Path,
    bar: &ProgressBar,
) -> Result<(), StudyError> {
    let dir = out.join(&expanded.id);
    let io = |e: std::io::Error| StudyError(format!("{}: {e}", dir.display()));
    std::fs::create_dir_all(&dir).map_err(io)?;
    let _ = std::fs::remove_file(dir.join(RESULT_FILE));
    let yaml = serde_yaml::to_string(config).map_err(|e| StudyError(format!("{}: {e}", expanded.id)))?;
    write_atomic(&dir.join("case.yaml"), yaml.as_bytes()).map_err(io)?;
    let progress = |p: Progress| {
        bar.set_position((1000.0 * p.t / p.end) as u64);
        bar.set_message(format!(
            "{:.4e} / {:.4e} s, dt {:.2e} s, {} it, {} rejected",
            p.t, p.end, p.dt, p.staggered_iterations, p.rejected
        ));
    };
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        case::run(config, &dir, &study.metric_times, progress)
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
    let text = serde_yaml::to_string(&row).map_err(|e| StudyError(format!("{}: {e}", expanded.id)))?;
    write_atomic(&dir.join(RESULT_FILE), text.as_bytes()).map_err(io)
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
/// are still evaluated; a case the matrix does not have is a configuration error.
pub fn evaluate_checks(
    study: &LoadedStudy,
    summary: &polars::prelude::DataFrame,
    series: &std::collections::HashMap<String, polars::prelude::DataFrame>,
) -> Result<Vec<CheckResult>, String> {
    let mut results = Vec::new();
    for c in &study.checks {
        match checks::evaluate(std::slice::from_ref(c), summary, series) {
            Ok(r) => results.extend(r),
            Err(CheckError::UnknownCase { check, case })
                if study
                    .cases
                    .iter()
                    .any(|(e, _)| e.id == case || e.label.as_deref() == Some(case.as_str())) =>
            {
                results.push(CheckResult {
                    check,
                    cases: case.clone(),
                    value: format!("no result for case '{case}'"),
                    expected: "a result for every case the check names".into(),
                    pass: false,
                })
            }
            Err(e) => return Err(format!("{}: checks: {e}", study.file)),
        }
    }
    Ok(results)
}
