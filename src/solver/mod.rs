//! Solution algorithms: Newton's method on an assembled nonlinear problem, and the time
//! loop that drives it.

pub mod newton;
pub mod transient;
