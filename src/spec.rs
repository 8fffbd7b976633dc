//! One case as the simulation needs it: every value of a case file checked and in SI
//! units, every choice an enum. `study::validate` produces it from the case file;
//! `case::build` turns it into a simulation; the runner, the summary and the figures read
//! it (reference pressures, the mesh) without building one.
//!
//! Stresses here are compressive-positive magnitudes, as in the case file; the effective
//! stress of the model is tension positive ([`Initial::sigma0`]).

use crate::material::elasticity::Sym2;
use crate::material::split::EnergySplit;
use crate::mesh::{Mesh, MeshError, MeshSpec, Rect};
use crate::model::boundary::{Boundaries, Fluid as FluidKind};
use crate::model::hm::{Flow, Hydraulics, Stabilisation};
use crate::model::phase_field::{Criterion, ReactionMass};
use crate::model::two_phase::TwoPhaseParams;
use crate::solver::simulation::SolverSettings;

/// A validated case.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseSpec {
    /// The axis segments and the zones' rectangles (whose edges become mesh lines).
    pub mesh: MeshSpec,
    pub fluid: Fluid,
    /// In the order of the case file's `materials` (sorted by name).
    pub materials: Vec<Material>,
    /// Index into `materials` of the elements outside material zones.
    pub default_material: usize,
    pub flow: Flow,
    /// Gas and hydraulic laws of `Flow::TwoPhase` (defaults otherwise).
    pub two_phase: TwoPhaseParams,
    /// In the order of the case file's `zones` (sorted by name); `mesh.zones[i]` is
    /// `zones[i].rect`.
    pub zones: Vec<Zone>,
    pub initial: Initial,
    pub boundaries: Boundaries,
    /// None: no crack growth.
    pub fracture: Option<Fracture>,
    pub hydraulics: Hydraulics,
    pub stabilisation: Stabilisation,
    /// Newton, staggered and time-step settings.
    pub solver: SolverSettings,
    /// End time, s.
    pub end: f64,
    pub outputs: Outputs,
}

/// Pore fluid (water), SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fluid {
    pub bulk_modulus: f64,
    pub density: f64,
    pub viscosity: f64,
}

/// A named solid, SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    pub young: f64,
    pub poisson: f64,
    pub porosity: f64,
    pub permeability: f64,
    /// Biot coefficient of the intact material (blended to 1 through Z(d)).
    pub biot_intact: f64,
    /// Gas entry value of Eq. 58, Pa.
    pub entry_value: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Zone {
    pub name: String,
    pub rect: Rect,
    pub kind: ZoneKind,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ZoneKind {
    /// Mass source of one fluid, kg/(m³ s).
    Injection { rate: f64, fluid: FluidKind },
    /// Index into `CaseSpec::materials`.
    Material(usize),
    /// Initial damage d = 1 on the zone's nodes.
    Damage,
    /// Pore pressure held on the zone's nodes, Pa.
    FixedPressure(f64),
}

/// Initial pore pressure and effective stress (compressive magnitudes), Pa.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Initial {
    pub pw: f64,
    /// Initial gas pressure (two-phase runs; 0 otherwise), Pa.
    pub pg: f64,
    pub sigma_v: f64,
    pub sigma_h: f64,
    pub shear: f64,
}

impl Initial {
    /// The initial effective stress of Eq. 48, tension positive.
    pub fn sigma0(&self) -> Sym2 {
        Sym2::new(-self.sigma_h, -self.sigma_v, -self.shear)
    }

    /// The least compressive principal stress of the two given, Pa.
    pub fn least_stress(&self) -> f64 {
        self.sigma_v.min(self.sigma_h)
    }
}

/// The phase-field model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fracture {
    /// Regularisation length l, m.
    pub length: f64,
    pub criterion: Criterion,
    pub split: EnergySplit,
    pub mass: ReactionMass,
    /// Residual stiffness k of Eq. 26.
    pub degradation_k: f64,
    /// Phase-field viscosity η, s.
    pub viscosity: f64,
}

/// What a run writes besides the time series.
#[derive(Clone, Debug, PartialEq)]
pub struct Outputs {
    /// Times of the VTU fields, sorted, s.
    pub fields_at: Vec<f64>,
    /// Named points [x, y], m.
    pub monitors: Vec<(String, [f64; 2])>,
    /// Named cut lines, as their sample points, m.
    pub profiles: Vec<(String, Vec<[f64; 2]>)>,
    /// Field maps mirrored about x = 0.
    pub mirror: bool,
    /// Wall time between checkpoints, s (0: after every step; None: no checkpoints).
    pub checkpoint_every: Option<f64>,
}

/// The wall time between checkpoints when a case file does not set
/// `outputs.checkpoint_every`, s: a killed case loses at most this much work.
pub const DEFAULT_CHECKPOINT_EVERY_S: f64 = 300.0;

impl CaseSpec {
    pub fn pw0(&self) -> f64 {
        self.initial.pw
    }

    /// pw0 + least σ0, plus σ_cr under the Rankine criterion: the pressure at which the
    /// injection zone is expected to fail, Pa (the figures' reference line).
    pub fn reference_pressure(&self) -> f64 {
        let cr = match self.fracture.map(|f| f.criterion) {
            Some(Criterion::Rankine { sigma_cr, .. }) => sigma_cr,
            _ => 0.0,
        };
        self.initial.pw + self.initial.least_stress() + cr
    }

    /// The mesh (validation has built it once, so this does not fail for a spec from
    /// `study::validate`).
    pub fn build_mesh(&self) -> Result<Mesh, MeshError> {
        Mesh::build(&self.mesh)
    }
}
