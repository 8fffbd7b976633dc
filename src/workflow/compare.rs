//! `compare`: two summaries (files or result folders) case by case, within a relative
//! tolerance, after the provenance of each side and a warning where they come from
//! different study files, profiles or program versions.

use super::{read_provenance, read_table, Result};
use crate::report::compare;
use crate::say;
use polars::prelude::DataFrame;
use std::path::{Path, PathBuf};

/// A result folder's summary.csv, or the file itself.
fn summary_path(p: &Path) -> PathBuf {
    if p.is_dir() {
        p.join("summary.csv")
    } else {
        p.to_path_buf()
    }
}

/// The results folder of a summary given as a folder or a file.
fn folder(p: &Path) -> &Path {
    if p.is_dir() {
        p
    } else {
        p.parent().unwrap_or(Path::new("."))
    }
}

/// Prints both sides' provenance and what differs between them.
fn print_provenance(a: &Path, b: &Path) -> Result<()> {
    let (pa, pb) = (read_provenance(folder(a))?, read_provenance(folder(b))?);
    for (side, p) in [("a", &pa), ("b", &pb)] {
        match p {
            Some(p) => say!("{side}: {p}"),
            None => say!("{side}: no {}", super::PROVENANCE_FILE),
        }
    }
    if let (Some(pa), Some(pb)) = (&pa, &pb) {
        for d in pa.differences(pb) {
            say!("warning: a and b come from {d}");
        }
    }
    Ok(())
}

/// Prints the provenance of `a` and `b` and the differences between their summaries,
/// leaving out the columns `ignore`; true when every value agrees within `rtol`.
pub fn compare_summaries(a: &Path, b: &Path, rtol: f64, ignore: &[String]) -> Result<bool> {
    print_provenance(a, b)?;
    let drop = |df: DataFrame| df.drop_many(ignore.iter().map(|s| s.as_str()));
    let da = drop(read_table(&summary_path(a))?);
    let db = drop(read_table(&summary_path(b))?);
    let report = compare::compare(&da, &db, rtol);
    say!("{report}");
    Ok(report.within())
}
