//! Study files: one YAML file declaring a base case, sweeps that expand it into a case
//! matrix, profiles (named overrides such as the coarse `ci`), metrics and checks.
//! This layer knows the case file format, not finite elements.

pub mod schema;
pub mod sweep;
pub mod validate;
