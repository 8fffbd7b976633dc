//! Element assemblers and boundary terms of the coupled problem. They compose the pure
//! laws of `material` on the element kernels of `fem`.

pub mod biot;
pub mod boundary;
