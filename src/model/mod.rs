//! Element assemblers and boundary terms of the coupled problem. They compose the pure
//! laws of `material` on the element kernels of `fem`.

pub mod boundary;
pub mod coupled_step;
pub mod coupling;
pub mod hm;
pub mod kernel;
pub mod phase_field;
pub mod two_phase;
pub mod two_phase_coupling;
