//! Solution algorithms: Newton's method on an assembled nonlinear problem; the time loop
//! of a fracturing run with adaptive steps (`simulation`) and its two schemes side by
//! side, `staggered` and `monolithic`; and a plain time loop for runs without crack
//! growth.

pub mod anderson;
pub mod extrapolate;
pub mod monolithic;
pub mod newton;
pub mod simulation;
pub mod staggered;
pub mod transient;
