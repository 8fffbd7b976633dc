//! Parameter-study expansion: a study file holds one complete `base` case, optional named
//! `profiles` (override sets such as a cheap CI variant) and a `sweep` (`cases` × `grid` × `zip`).
//! [`expand`] turns it into the list of concrete cases, each with a stable filesystem-safe id.
//!
//! The module knows nothing about the simulator: it works on [`serde_yaml::Value`] trees and
//! addresses them with dotted paths (`loading.sigma_v`, `layers[2].k`). Overriding a path that
//! does not exist in the base is an error, so typos in a study are caught before anything runs;
//! the schema of each expanded case is checked elsewhere.

mod expand;
mod ids;
mod paths;

pub use expand::{
    expand, parse_study, CaseOverride, ExpandedCase, Study, Sweep, SweepError, SweepErrorKind, MAX_CASES,
};
pub use ids::{fnv1a, MAX_ID_LEN};
pub use paths::{all_paths, column_key, get_path, set_path, PathError};

/// A base case and helpers to parse and expand sweeps over it, shared by the tests of the submodules.
#[cfg(test)]
mod fixtures {
    use serde_yaml::Value;

    use super::{expand, parse_study, ExpandedCase, Study, SweepError};

    pub const FILE: &str = "study.yaml";

    pub const BASE: &str = r#"
name: water_anisotropic_rfc
description: keep me
base:
  loading: { sigma_v: "5 MPa", sigma_h: "5 MPa", k_n: "0 GPa/m" }
  fracture: { zeta: 1.0, mode: rfc }
  mesh: { fine_size: "0.25 mm", layers: [1, 2, 3] }
  time: { end: "4000 s" }
"#;

    pub fn study(sweep: &str) -> Result<Study, SweepError> {
        parse_study(FILE, &format!("{BASE}{sweep}"))
    }

    pub fn ok(sweep: &str) -> Vec<ExpandedCase> {
        expand(&study(sweep).unwrap(), FILE, None).unwrap()
    }

    pub fn expand_err(sweep: &str) -> String {
        let s = study(sweep).unwrap();
        expand(&s, FILE, None).unwrap_err().to_string()
    }

    pub fn parse_err(text: &str) -> SweepError {
        parse_study(FILE, text).unwrap_err()
    }

    pub fn ids(cases: &[ExpandedCase]) -> Vec<&str> {
        cases.iter().map(|c| c.id.as_str()).collect()
    }

    pub fn s(v: &str) -> Value {
        Value::String(v.into())
    }

    pub fn y(text: &str) -> Value {
        serde_yaml::from_str(text).unwrap()
    }
}
