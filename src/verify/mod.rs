//! Verification problems with closed-form or fine-grid reference solutions, shared by the
//! tests, the CLI's `verify` command and the benchmarks.

pub mod terzaghi;
pub mod terzaghi_report;
pub mod two_phase_1d;
