//! Each fluid's inventory: the mass the domain holds, computed from the state alone, held
//! against what the cumulated step balances say entered and left. The step balance takes
//! its "stored" from the residual's own storage and so cannot see a storage that is not
//! the change of any content; the inventory can.

use crate::model::hm::FluidBalance;
use crate::model::two_phase::Stored;

/// One fluid's inventory over a run, kg per metre of thickness.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Inventory {
    /// Each element's content at t = 0.
    pub(super) initial: Vec<f64>,
    pub(super) initial_mass: f64,
    /// mass(t) − mass(0) − (injected − outflow) at the last check; negative where fluid
    /// vanished.
    pub gap: f64,
    /// The largest |gap| over its scale (see [`Inventory::check`]); None before a check.
    pub max_relative_error: Option<f64>,
}

/// Which fluid of an element's [`Stored`] content an inventory counts, and its density
/// (water contents are volumes at the reference density; gas contents are masses).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Counted {
    Water { density: f64 },
    Gas,
}

impl Counted {
    fn mass(self, s: &Stored) -> f64 {
        match self {
            Counted::Water { density } => density * s.water,
            Counted::Gas => s.gas,
        }
    }
}

impl Inventory {
    /// The inventory of the state whose element contents are `content`.
    pub fn new(content: &[Stored], fluid: Counted) -> Self {
        let initial: Vec<f64> = content.iter().map(|c| fluid.mass(c)).collect();
        Self {
            initial_mass: initial.iter().sum(),
            initial,
            ..Self::default()
        }
    }

    /// Checks the state whose element contents are `content` against the balance summed
    /// over the steps to it, `total`. The gap is judged against the largest of what
    /// entered, what left and what moved within the mesh since t = 0 (Σ over the elements
    /// of |content − content at t = 0|), so that a phase that only redistributes is held
    /// to its own scale.
    pub fn check(&mut self, content: &[Stored], fluid: Counted, total: &FluidBalance) {
        let (mut mass, mut moved) = (0.0, 0.0);
        for (c, m0) in content.iter().zip(&self.initial) {
            let m = fluid.mass(c);
            mass += m;
            moved += (m - m0).abs();
        }
        self.gap = mass - self.initial_mass - (total.injected - total.outflow);
        let scale = total.injected.abs().max(total.outflow.abs()).max(moved);
        let e = if scale > 0.0 { self.gap.abs() / scale } else { 0.0 };
        self.max_relative_error = Some(self.max_relative_error.map_or(e, |m| m.max(e)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stored(water: f64, gas: f64) -> Stored {
        Stored { water, gas }
    }

    /// Water counted at its density: a domain that lost what flowed out closes; one that
    /// lost more shows the difference as a negative gap, relative to the largest scale.
    #[test]
    fn the_gap_is_the_mass_not_accounted_for() {
        let fluid = Counted::Water { density: 1000.0 };
        let mut inv = Inventory::new(&[stored(1e-3, 0.0), stored(2e-3, 0.0)], fluid);
        let out = FluidBalance {
            outflow: 0.2,
            ..FluidBalance::default()
        };
        inv.check(&[stored(0.9e-3, 0.0), stored(1.9e-3, 0.0)], fluid, &out);
        assert!(inv.gap.abs() < 1e-15, "{}", inv.gap);
        inv.check(&[stored(0.8e-3, 0.0), stored(1.9e-3, 0.0)], fluid, &out);
        assert!((inv.gap + 0.1).abs() < 1e-12, "{}", inv.gap);
        // Moved: |−0.2| + |−0.1| = 0.3 kg/m, above the outflow 0.2.
        assert!((inv.max_relative_error.unwrap() - 0.1 / 0.3).abs() < 1e-12);
    }

    /// Gas counted as mass; injected gas that is held closes, and nothing moving is no
    /// error.
    #[test]
    fn gas_injected_and_held_closes() {
        let mut inv = Inventory::new(&[stored(0.0, 1.0)], Counted::Gas);
        inv.check(&[stored(0.0, 1.0)], Counted::Gas, &FluidBalance::default());
        assert_eq!(inv.max_relative_error, Some(0.0));
        let b = FluidBalance {
            injected: 0.5,
            outflow: 0.1,
            ..FluidBalance::default()
        };
        inv.check(&[stored(0.0, 1.4)], Counted::Gas, &b);
        assert!(inv.gap.abs() < 1e-15 && inv.max_relative_error.unwrap() < 1e-15);
    }
}
