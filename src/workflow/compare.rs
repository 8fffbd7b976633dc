//! `compare`: two summaries (files or result folders) case by case, within a relative
//! tolerance.

use super::{read_table, Result};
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

/// Prints the differences between the summaries `a` and `b`, leaving out the columns
/// `ignore`; true when every value agrees within `rtol`.
pub fn compare_summaries(a: &Path, b: &Path, rtol: f64, ignore: &[String]) -> Result<bool> {
    let drop = |df: DataFrame| df.drop_many(ignore.iter().map(|s| s.as_str()));
    let da = drop(read_table(&summary_path(a))?);
    let db = drop(read_table(&summary_path(b))?);
    let report = compare::compare(&da, &db, rtol);
    say!("{report}");
    Ok(report.within())
}
