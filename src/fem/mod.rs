//! Finite-element core: Q4 shape functions and quadrature, per-element geometry cached
//! once, DOF maps for any set of nodal fields, and sparse assembly into a pattern that is
//! built once and refilled. Nothing here knows about bentonite.

pub mod assembly;
pub mod dofmap;
pub mod geometry;
pub mod nonlinear;
pub mod shape;

pub use assembly::{SparsePattern, SparseSystem};
pub use dofmap::{DofMap, Field};
pub use geometry::{ElementGeometry, MeshGeometry};
