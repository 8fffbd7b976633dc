//! Verification problems with closed-form solutions, shared by the tests, the CLI's
//! `verify` command and the benchmarks.

pub mod terzaghi;
pub mod terzaghi_report;
