//! The `checks:` section as it is read from a study file: the check kinds, their selection
//! keys, the outcome of a check and the configuration errors.

use std::collections::BTreeMap;
use std::fmt;

use serde::de::Error as _;
use serde::{Deserialize, Deserializer};

use crate::report::table::fmt_num;

/// The `checks:` section of a study file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChecksConfig {
    pub checks: Vec<Check>,
}

/// A scalar from the YAML (`where` values and `equals` targets).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Scalar {
    Bool(bool),
    Num(f64),
    Str(String),
}

impl fmt::Display for Scalar {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Scalar::Bool(b) => write!(f, "{b}"),
            Scalar::Num(x) => write!(f, "{}", fmt_num(*x)),
            Scalar::Str(s) => write!(f, "{s}"),
        }
    }
}

/// Direction of a strict monotonic trend.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    Increasing,
    Decreasing,
}

/// One declarative check, tagged by `kind` in the YAML. Every kind also takes the optional selection
/// keys `cases` and `where` (see the module docs) and `known_deviation`, the reason (with the
/// measured value) why a check stating a figure or claim of the paper is known to fail: its
/// failing results are then [`CheckStatus::Deviation`], and if it passes it fails, so that no
/// mark outlives its cause.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Check {
    /// Sorted by `x`, the slope Δy/Δx between every pair of consecutive cases lies in
    /// `expected ± tolerance` (inclusive). Two cases with the same `x` fail (the slope is undefined).
    Slope {
        name: String,
        x: String,
        y: String,
        expected: f64,
        tolerance: f64,
        #[serde(default)]
        cases: Option<Vec<String>>,
        #[serde(default, rename = "where")]
        filter: BTreeMap<String, Scalar>,
        #[serde(default, deserialize_with = "known_deviation")]
        known_deviation: Option<String>,
    },
    /// Sorted by `x`, `y` is strictly increasing/decreasing between consecutive cases (equal `x` fails).
    Monotonic {
        name: String,
        x: String,
        y: String,
        direction: Direction,
        #[serde(default)]
        cases: Option<Vec<String>>,
        #[serde(default, rename = "where")]
        filter: BTreeMap<String, Scalar>,
        #[serde(default, deserialize_with = "known_deviation")]
        known_deviation: Option<String>,
    },
    /// Per case, the arithmetic expression `expr` (column names, numbers, `+ - * /`, unary minus,
    /// parentheses; names that are not identifiers go in backticks) lies in `[min, max]`; at least one
    /// bound is required. One result per case.
    Bounds {
        name: String,
        expr: String,
        #[serde(default)]
        min: Option<f64>,
        #[serde(default)]
        max: Option<f64>,
        #[serde(default)]
        cases: Option<Vec<String>>,
        #[serde(default, rename = "where")]
        filter: BTreeMap<String, Scalar>,
        #[serde(default, deserialize_with = "known_deviation")]
        known_deviation: Option<String>,
    },
    /// Per case, `column` equals `value`. One result per case.
    Equals {
        name: String,
        column: String,
        value: Scalar,
        #[serde(default)]
        cases: Option<Vec<String>>,
        #[serde(default, rename = "where")]
        filter: BTreeMap<String, Scalar>,
        #[serde(default, deserialize_with = "known_deviation")]
        known_deviation: Option<String>,
    },
    /// Time series `series` of case `higher` is `>=` that of case `lower` (minus `tolerance`, default 0)
    /// at every time of `higher` in `[from, to]` (default: all) that lies within the time range of `lower`;
    /// `lower` is interpolated linearly onto those times. `higher`/`lower` are case ids or labels and
    /// must each match exactly one selected case. At least 2 common times are required.
    ///
    /// With `monotone: true` the series must be non-decreasing (as the largest d and the
    /// fracture length are, the phase field being irreversible) and nothing is interpolated:
    /// between two samples such a series is only known to lie between their values, so the
    /// check compares `higher` with the last sample of `lower` at or before each of its
    /// times, and `lower` with the first sample of `higher` at or after each of its times.
    /// It fails where the samples prove `higher` below `lower`, not where a straight line
    /// drawn across an onset in one case happens to pass the other.
    Ordering {
        name: String,
        series: String,
        higher: String,
        lower: String,
        #[serde(default)]
        from: Option<f64>,
        #[serde(default)]
        to: Option<f64>,
        #[serde(default)]
        tolerance: f64,
        #[serde(default)]
        monotone: bool,
        #[serde(default)]
        cases: Option<Vec<String>>,
        #[serde(default, rename = "where")]
        filter: BTreeMap<String, Scalar>,
        #[serde(default, deserialize_with = "known_deviation")]
        known_deviation: Option<String>,
    },
}

impl Check {
    /// The check's name.
    pub fn name(&self) -> &str {
        match self {
            Check::Slope { name, .. }
            | Check::Monotonic { name, .. }
            | Check::Bounds { name, .. }
            | Check::Equals { name, .. }
            | Check::Ordering { name, .. } => name,
        }
    }

    pub(super) fn selection(&self) -> (Option<&[String]>, &BTreeMap<String, Scalar>) {
        match self {
            Check::Slope { cases, filter, .. }
            | Check::Monotonic { cases, filter, .. }
            | Check::Bounds { cases, filter, .. }
            | Check::Equals { cases, filter, .. }
            | Check::Ordering { cases, filter, .. } => (cases.as_deref(), filter),
        }
    }

    /// The reason the check is known to fail, if it is marked.
    pub fn known_deviation(&self) -> Option<&str> {
        match self {
            Check::Slope { known_deviation, .. }
            | Check::Monotonic { known_deviation, .. }
            | Check::Bounds { known_deviation, .. }
            | Check::Equals { known_deviation, .. }
            | Check::Ordering { known_deviation, .. } => known_deviation.as_deref(),
        }
    }
}

/// `known_deviation` as given: non-empty text, since a mark must name its evidence. Anything
/// else is rejected with the key named (serde loses the key path inside a tagged enum).
fn known_deviation<'de, D: Deserializer<'de>>(d: D) -> Result<Option<String>, D::Error> {
    match serde_yaml::Value::deserialize(d)? {
        serde_yaml::Value::String(why) if !why.trim().is_empty() => Ok(Some(why)),
        other => Err(D::Error::custom(format!(
            "known_deviation must give the reason the check fails, with the measured value, as \
             non-empty text; got {}",
            serde_yaml::to_string(&other).map_or_else(|_| "?".into(), |t| format!("`{}`", t.trim_end()))
        ))),
    }
}

/// How a result counts: a known deviation is reported apart and does not fail the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CheckStatus {
    Pass,
    Fail,
    /// A failure the check's `known_deviation` mark explains.
    Deviation,
}

impl CheckStatus {
    /// The word in `checks.csv`'s `status` column.
    pub fn as_str(self) -> &'static str {
        match self {
            CheckStatus::Pass => "pass",
            CheckStatus::Fail => "fail",
            CheckStatus::Deviation => "deviation",
        }
    }

    /// The status of a word of [`CheckStatus::as_str`].
    pub fn from_word(word: &str) -> Option<Self> {
        [CheckStatus::Pass, CheckStatus::Fail, CheckStatus::Deviation]
            .into_iter()
            .find(|s| s.as_str() == word)
    }
}

/// Outcome of one check (or, for per-case kinds, of one case of a check).
#[derive(Debug, Clone, PartialEq)]
pub struct CheckResult {
    /// Check name.
    pub check: String,
    /// Case ids the result is based on (comma separated), `-` if none.
    pub cases: String,
    /// What was observed, plus the reason of a failure.
    pub value: String,
    /// What was required.
    pub expected: String,
    pub status: CheckStatus,
    /// The check's `known_deviation` mark, on every result of a marked check.
    pub known_deviation: Option<String>,
    /// The check could not be evaluated (too few usable cases): such a failure measured
    /// nothing, so a mark neither turns it into a deviation nor is gone because of it.
    pub unmeasured: bool,
}

impl CheckResult {
    /// An unmarked result.
    pub fn new(check: String, cases: String, value: String, expected: String, pass: bool) -> Self {
        CheckResult {
            check,
            cases,
            value,
            expected,
            status: if pass { CheckStatus::Pass } else { CheckStatus::Fail },
            known_deviation: None,
            unmeasured: false,
        }
    }

    /// True for a pass (a known deviation is not one).
    pub fn passed(&self) -> bool {
        self.status == CheckStatus::Pass
    }
}

/// A malformed check configuration (never a violated trend).
#[derive(Debug, Clone, PartialEq)]
pub enum CheckError {
    /// A column named by a check does not exist (in the summary, or in a case's time series).
    UnknownColumn {
        check: String,
        column: String,
        table: String,
        available: Vec<String>,
    },
    /// A column used as a number holds non-numeric values.
    NotNumeric {
        check: String,
        column: String,
        example: String,
    },
    /// A case id/label in `cases`, `higher` or `lower` matches no (selected) case.
    UnknownCase { check: String, case: String },
    /// A label in `higher`/`lower` matches several cases.
    AmbiguousCase {
        check: String,
        case: String,
        matches: Vec<String>,
    },
    /// The expression of a `bounds` check does not parse.
    Expr {
        check: String,
        expr: String,
        message: String,
    },
    /// Contradictory or missing parameters (no bounds, min > max, negative tolerance, ...).
    Invalid { check: String, message: String },
    /// The summary itself is unusable (e.g. no `case` column).
    Summary(String),
}

impl fmt::Display for CheckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CheckError::UnknownColumn {
                check,
                column,
                table,
                available,
            } => {
                let hint = crate::suggest::hint(available.iter().map(String::as_str), column);
                write!(
                    f,
                    "check '{check}': unknown column '{column}' in {table}{hint}; available columns: {}",
                    available.join(", ")
                )
            }
            CheckError::NotNumeric { check, column, example } => {
                write!(
                    f,
                    "check '{check}': column '{column}' is not numeric (value '{example}')"
                )
            }
            CheckError::UnknownCase { check, case } => {
                write!(f, "check '{check}': no selected case has id or label '{case}'")
            }
            CheckError::AmbiguousCase { check, case, matches } => {
                write!(
                    f,
                    "check '{check}': '{case}' matches several cases: {}",
                    matches.join(", ")
                )
            }
            CheckError::Expr { check, expr, message } => {
                write!(f, "check '{check}': bad expression '{expr}': {message}")
            }
            CheckError::Invalid { check, message } => write!(f, "check '{check}': {message}"),
            CheckError::Summary(m) => write!(f, "summary table: {m}"),
        }
    }
}

impl std::error::Error for CheckError {}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{config, one};
    use super::*;

    #[test]
    fn yaml_example_parses() {
        let c = config();
        assert_eq!(c.len(), 5);
        assert_eq!(
            c[0],
            Check::Slope {
                name: "peak steps with sigma0".into(),
                x: "sigma0_mpa".into(),
                y: "peak1_mpa".into(),
                expected: 1.0,
                tolerance: 0.15,
                cases: None,
                filter: BTreeMap::new(),
                known_deviation: None,
            }
        );
        assert!(matches!(
            &c[1],
            Check::Monotonic {
                direction: Direction::Decreasing,
                ..
            }
        ));
        assert!(matches!(
            &c[2],
            Check::Bounds {
                min: Some(0.0),
                max: Some(1.0),
                ..
            }
        ));
        assert!(
            matches!(&c[3], Check::Equals { value: Scalar::Str(v), cases: Some(cs), .. } if v == "vertical" && cs == &["7-5"])
        );
        assert!(
            matches!(&c[4], Check::Ordering { from: Some(f), to: Some(t), tolerance, .. }
            if *f == 5000.0 && *t == 20000.0 && *tolerance == 0.0)
        );
        let w = one("{ name: w, kind: equals, column: c, value: 3, where: { kn: 480, mesh: fine, on: true } }");
        let Check::Equals { filter, value, .. } = w else {
            panic!()
        };
        assert_eq!(value, Scalar::Num(3.0));
        assert_eq!(filter["kn"], Scalar::Num(480.0));
        assert_eq!(filter["mesh"], Scalar::Str("fine".into()));
        assert_eq!(filter["on"], Scalar::Bool(true));
    }

    #[test]
    fn unknown_keys_are_rejected() {
        let typo = "{ name: a, kind: slope, x: a, y: b, expected: 1, tolerence: 0.1 }";
        let e = serde_yaml::from_str::<Check>(typo).unwrap_err().to_string();
        assert!(e.contains("tolerence"), "{e}");
        assert!(serde_yaml::from_str::<Check>("{ name: a, kind: slope_fit, x: a, y: b }").is_err());
        assert!(serde_yaml::from_str::<Check>("{ name: a, kind: monotonic, x: a, y: b, direction: up }").is_err());
        assert!(serde_yaml::from_str::<ChecksConfig>("checks: []\nextra: 1\n").is_err());
    }

    #[test]
    fn a_known_deviation_must_give_its_reason() {
        let check = |mark: &str| format!("{{ name: a, kind: equals, column: c, value: 1, known_deviation: {mark} }}");
        let marked = one(&check("\"c is 2 in run 7\""));
        assert_eq!(marked.known_deviation(), Some("c is 2 in run 7"));
        assert_eq!(
            one("{ name: a, kind: equals, column: c, value: 1 }").known_deviation(),
            None
        );
        for empty in ["''", "\"  \"", "~", "true", "[]"] {
            let e = serde_yaml::from_str::<Check>(&check(empty)).unwrap_err().to_string();
            assert!(e.contains("known_deviation must give the reason"), "{empty}: {e}");
        }
        let e = serde_yaml::from_str::<Check>(&check("").replace("known_deviation", "known_deviaton"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("known_deviaton"), "{e}");
    }
}
