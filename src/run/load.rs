//! Loading a study file: its shape checked with line and column numbers, the case matrix
//! expanded, every case validated into a [`CaseSpec`] (all errors of all cases at once),
//! and every check resolved for the selected profile and tried on the matrix.

use super::summary;
use super::StudyError;
use crate::case::{cut::CutMetrics, series::series_columns, CaseOutcome, InventoryOutcome, Status};
use crate::report::checks::{self as checks, Check, CheckError};
use crate::spec::CaseSpec;
use crate::study::schema::CaseConfig;
use crate::study::sweep::{self, ExpandedCase};
use crate::study::validate::{validate, CaseErrors};
use crate::units::{Dimension, RawQuantity};
use polars::prelude::{Column, DataFrame};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::path::Path;

/// A study file as a whole, for validation with line and column numbers.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyShape {
    #[allow(dead_code)]
    name: String,
    #[serde(default)]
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
    /// replace the check's own under that profile (e.g. a looser bound on a coarse mesh;
    /// `known_deviation: ~` removes the check's mark there).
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
    let err = |message: String| StudyError::Key {
        file: file.to_string(),
        key: format!("checks[{i}]"),
        message,
    };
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
                    let hint = crate::suggest::hint(known_profiles.iter().map(String::as_str), name);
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
                    } else if k.as_str() == Some("known_deviation") && v.is_null() {
                        // The check's mark does not hold under this profile (a deviation of one
                        // resolution only).
                        map.remove(k);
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

/// One case of the matrix: where it came from, its case file and its validated spec.
#[derive(Clone, Debug)]
pub struct StudyCase {
    pub expanded: ExpandedCase,
    pub config: CaseConfig,
    pub spec: CaseSpec,
}

/// A loaded, fully validated study.
pub struct LoadedStudy {
    pub name: String,
    /// The study's one-line `description`, empty if it has none.
    pub description: String,
    pub file: String,
    pub cases: Vec<StudyCase>,
    pub metrics: MetricsConfig,
    /// `metrics.times` in seconds: the steps land on them.
    pub metric_times: Vec<f64>,
    pub checks: Vec<Check>,
    /// Checks the selected profile skips, as "name: reason".
    pub skipped_checks: Vec<String>,
    pub profile: Option<String>,
}

/// A serde error with, for an unknown key or word, the nearest valid one appended
/// (serde already gives the key path, the expected keys or words and, from the YAML
/// parser, the line and column).
fn with_suggestion(msg: String) -> String {
    let suggestion = ["unknown field `", "unknown variant `"].iter().find_map(|lead| {
        let rest = msg.split_once(lead)?.1;
        let (got, rest) = rest.split_once('`')?;
        let expected = rest.split_once("expected")?.1;
        let words: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
        Some(crate::suggest::hint(words.iter().copied(), got))
    });
    format!("{msg}{}", suggestion.unwrap_or_default())
}

/// Reads a study, validates its base with locations, expands the case matrix, validates
/// every case and resolves every check against the matrix, so that nothing runs unless
/// every case can and every check can be evaluated.
pub fn load(path: &Path, profile: Option<&str>) -> Result<LoadedStudy, StudyError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| StudyError::Read {
        file: file.clone(),
        source,
    })?;
    let shape: StudyShape = serde_yaml::from_str(&text)
        .map_err(|e| StudyError::Format(format!("{file}: {}", with_suggestion(e.to_string()))))?;
    let study = sweep::parse_study(&file, &text)?;
    let expanded = sweep::expand(&study, &file, profile)?;
    let mut cases = Vec::with_capacity(expanded.len());
    let mut errors: Vec<(Vec<String>, String)> = Vec::new();
    let mut report = |id: &str, e: String| match errors.iter_mut().find(|(_, m)| *m == e) {
        Some((ids, _)) => ids.push(id.to_string()),
        None => errors.push((vec![id.to_string()], e)),
    };
    for c in expanded {
        let config: CaseConfig = match serde_yaml::from_value(c.config.clone()) {
            Ok(config) => config,
            Err(e) => {
                report(&c.id, with_suggestion(e.to_string()));
                continue;
            }
        };
        match validate(&config) {
            Ok(spec) => cases.push(StudyCase {
                expanded: c,
                config,
                spec,
            }),
            Err(CaseErrors(list)) => list.iter().for_each(|e| report(&c.id, e.to_string())),
        }
    }
    if !errors.is_empty() {
        return Err(StudyError::Cases { file, errors });
    }
    let metric = |key: String, message: String| StudyError::Key {
        file: file.clone(),
        key,
        message,
    };
    if let Some(q) = &shape.metrics.prominence {
        q.finite_si(Dimension::Pressure)
            .map_err(|e| metric("metrics.prominence".into(), e.to_string()))?;
    }
    let metric_times = shape
        .metrics
        .times
        .iter()
        .enumerate()
        .map(|(i, q)| {
            q.finite_si(Dimension::Time)
                .map_err(|e| metric(format!("metrics.times[{i}]"), e.to_string()))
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
    let study = LoadedStudy {
        name: study.name,
        description: shape.description.trim().to_string(),
        file,
        cases,
        metrics: shape.metrics,
        metric_times,
        checks,
        skipped_checks,
        profile: profile.map(str::to_string),
    };
    dry_run_checks(&study)?;
    Ok(study)
}

/// Evaluates every check on a summary with the columns and cases the study's results
/// will have but no values yet, and on empty time series with the columns each case will
/// write: an unknown column, case or label, a bad expression or contradictory bounds is
/// then an error before the first case starts instead of after the last.
/// An inventory column's placeholder in the dry run's rows (a number, as the real one).
const NAN_INVENTORY: InventoryOutcome = InventoryOutcome {
    max_relative_error: f64::NAN,
    gap: f64::NAN,
};

fn dry_run_checks(study: &LoadedStudy) -> Result<(), StudyError> {
    let at_file = |source: CheckError| StudyError::Checks {
        file: study.file.clone(),
        source,
    };
    let mut rows = Vec::new();
    let mut series = HashMap::new();
    for c in &study.cases {
        let monitor_names: Vec<String> = c.spec.outputs.monitors.iter().map(|m| m.0.clone()).collect();
        let two_phase = c.spec.flow == crate::model::hm::Flow::TwoPhase;
        let empty: Vec<Column> = series_columns(&monitor_names, two_phase)
            .into_iter()
            .map(|n| Column::new(n.into(), Vec::<f64>::new()))
            .collect();
        let frame = DataFrame::new(empty).map_err(|e| at_file(CheckError::Summary(e.to_string())))?;
        series.insert(c.expanded.id.clone(), frame);
        let outcome = CaseOutcome {
            status: Status::Ok,
            monitor_names,
            two_phase,
            mass_error_max_gas: two_phase.then_some(f64::NAN),
            inventory_water: two_phase.then_some(NAN_INVENTORY),
            inventory_gas: two_phase.then_some(NAN_INVENTORY),
            pg_min: two_phase.then_some(f64::NAN),
            pg_max: two_phase.then_some(f64::NAN),
            cuts: c
                .spec
                .outputs
                .profiles
                .iter()
                .map(|(n, _)| (n.clone(), CutMetrics::default()))
                .collect(),
            ..CaseOutcome::failed_setup(String::new(), f64::NAN)
        };
        rows.push(summary::row(&c.expanded, &outcome, &study.metrics));
    }
    let frame = summary::frame(&rows).map_err(|e| at_file(CheckError::Summary(e.to_string())))?;
    checks::evaluate(&study.checks, &frame, &series).map_err(at_file)?;
    Ok(())
}
