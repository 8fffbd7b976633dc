//! Reporting: peak detection on time series, declarative trend checks on the per-case
//! summary table of a parameter study, comparison of two summary tables (regression runs),
//! and the results folder as a Markdown page ([`page`]).

pub mod checks;
pub mod compare;
pub mod markdown;
pub mod page;
pub mod peaks;
pub mod table;

pub use table::{read_csv, write_csv_atomic};
