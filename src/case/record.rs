//! What a running case has recorded besides the simulation state: its time series,
//! profile rows, step counts and tallies. [`super::run`] keeps one, and a checkpoint holds
//! it with the state, so that a continued case writes what an uninterrupted one would.

use super::inventory::Inventory;
use super::series::Sample;
use crate::model::hm::FluidBalance;

/// The case loop's record so far.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Record {
    /// One per accepted step, and the initial state's first.
    pub samples: Vec<Sample>,
    /// Rows of `profiles.csv` sampled at the `fields_at` times passed.
    pub profile_rows: Vec<Vec<String>>,
    /// Index into `outputs.fields_at` of the next field time.
    pub next_field: usize,
    pub steps: usize,
    pub rejected: usize,
    pub water: MassTally,
    pub gas: MassTally,
    /// Two-phase runs: each fluid's inventory (water, gas).
    pub inventories: Option<(Inventory, Inventory)>,
    /// Smallest and largest nodal gas pressure of any accepted step (two-phase runs), Pa.
    pub pg_min: Option<f64>,
    pub pg_max: Option<f64>,
    /// First time d ≥ 0.9 touched the right, top or bottom side, s.
    pub boundary_reached: Option<f64>,
}

/// A fluid's balance summed over a run's steps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MassTally {
    pub total: FluidBalance,
    /// The largest relative error of a step (None before a step with flow).
    pub max_relative_error: Option<f64>,
}

impl MassTally {
    pub(super) fn add(&mut self, b: &FluidBalance) {
        self.total.injected += b.injected;
        self.total.stored += b.stored;
        self.total.outflow += b.outflow;
        self.total.moved += b.moved;
        let e = b.relative_error();
        self.max_relative_error = Some(self.max_relative_error.map_or(e, |m| m.max(e)));
    }
}
