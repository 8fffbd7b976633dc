//! # bentofrac
//!
//! Coupled hydro-mechanical phase-field simulation of gas and water fracturing in
//! saturated bentonite under initial (swelling) stress, after Guo & Fall's model; equation
//! numbers refer to that paper. Plane strain, SI units internally, tension positive.
//!
//! Layers, from the bottom: [`mesh`] and [`fem`] (geometry, kernels, sparse assembly)
//! know nothing of clay; [`material`] holds pure constitutive laws; [`model`] composes
//! them into element assemblers; [`solver`] runs Newton and the time loop; [`linsolve`]
//! wraps faer's sparse factorisations; [`output`] writes files; [`verify`] holds the
//! closed-form verification problems; [`workflow`] holds what the command line runs.

// Element kernels index several parallel arrays by node and component; index loops say
// that more plainly than zipped iterators.
#![allow(clippy::needless_range_loop)]

pub mod bench;
pub mod case;
pub mod chain;
pub mod fem;
pub mod krylov;
pub mod linsolve;
pub mod material;
pub mod mesh;
pub mod model;
pub mod output;
pub mod plot;
pub mod report;
pub mod run;
pub mod solver;
pub mod spec;
pub mod study;
pub mod suggest;
pub mod units;
pub mod verify;
pub mod workflow;
