//! Solution algorithms: Newton's method on an assembled nonlinear problem, the staggered
//! HM–phase-field scheme with adaptive time stepping, and a plain time loop for runs
//! without crack growth.

pub mod anderson;
pub mod monolithic;
pub mod newton;
pub mod staggered;
pub mod transient;
