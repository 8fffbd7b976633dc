//! Reporting: peak detection on time series, declarative trend checks on the
//! per-case summary table of a parameter study, and comparison of two summary tables (regression runs).

pub mod checks;
pub mod compare;
pub mod peaks;
pub mod table;

pub use table::{read_csv, write_csv_atomic};
