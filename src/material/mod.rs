//! Constitutive laws as pure functions: each takes the local state and returns a named
//! struct with the response and its derivatives. They know nothing of elements or meshes.

pub mod elasticity;
pub mod hydraulics;
pub mod relperm;
pub mod retention;
pub mod split;
