//! Provenance of a results folder (`provenance.yaml`): the program version and the git
//! commit it was built from, the study file with a stable hash of its bytes, the profile
//! and the command line of the run that wrote the folder's summary and study copy.
//! `compare` prints both sides' and warns when they differ.

use crate::study::sweep::fnv1a;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// File name of a results folder's provenance.
pub const PROVENANCE_FILE: &str = "provenance.yaml";

/// Where a results folder's summary comes from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    pub version: String,
    /// `git rev-parse HEAD` when the program was built, `unknown` outside a checkout.
    pub commit: String,
    /// The study file as named on the command line.
    pub study: String,
    /// [`study_hash`] of the study file's bytes.
    pub study_hash: String,
    pub profile: Option<String>,
    pub command: Vec<String>,
}

/// A stable hash of a study file: `fnv1a64:` and 16 hex digits ([`fnv1a`]; no hash crate
/// is among the dependencies, and this needs to tell files apart, not resist forgery).
pub fn study_hash(bytes: &[u8]) -> String {
    format!("fnv1a64:{:016x}", fnv1a(bytes))
}

impl Provenance {
    /// This program's provenance of a run of the study `path` (whose bytes are `text`).
    pub fn of_run(path: &Path, text: &[u8], profile: Option<&str>) -> Self {
        Self {
            version: env!("CARGO_PKG_VERSION").into(),
            commit: env!("BENTOFRAC_GIT_COMMIT").into(),
            study: path.display().to_string(),
            study_hash: study_hash(text),
            profile: profile.map(str::to_string),
            command: std::env::args().collect(),
        }
    }

    /// How `other` differs in what it was computed from: study, profile, version, commit.
    pub fn differences(&self, other: &Self) -> Vec<String> {
        let mut d = Vec::new();
        if self.study_hash != other.study_hash {
            d.push(format!(
                "different study files ({} {}, {} {})",
                self.study, self.study_hash, other.study, other.study_hash
            ));
        }
        if self.profile != other.profile {
            d.push(format!("different profiles ({:?}, {:?})", self.profile, other.profile));
        }
        if self.version != other.version {
            d.push(format!("different versions ({}, {})", self.version, other.version));
        }
        if self.commit != other.commit {
            d.push(format!("different commits ({}, {})", self.commit, other.commit));
        }
        d
    }
}

impl std::fmt::Display for Provenance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "bentofrac {} (commit {}), study {} ({}), profile {}",
            self.version,
            self.commit,
            self.study,
            self.study_hash,
            self.profile.as_deref().unwrap_or("none")
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn study_hash_is_fnv1a_64() {
        // The published FNV-1a test vectors.
        assert_eq!(study_hash(b""), "fnv1a64:cbf29ce484222325");
        assert_eq!(study_hash(b"a"), "fnv1a64:af63dc4c8601ec8c");
        assert_eq!(study_hash(b"foobar"), "fnv1a64:85944171f73967e8");
    }
}
