//! Terzaghi's one-dimensional consolidation, the classic check of a u–p formulation.
//!
//! A column of height H under a sudden load P on its drained top (p = 0 there); the
//! bottom is fixed and impermeable, the sides are rollers. With this model's storage
//! (incompressible grains, fluid storage φ/K_w) and constrained modulus M = λ + 2μ the
//! consolidation coefficient is c = (k/μ_w) / (φ/K_w + 1/M), the undrained pressure
//! p0 = P (1/M) / (φ/K_w + 1/M), and with z measured down from the drained face
//! p(z, t)/p0 = Σ_m 4/((2m+1)π) sin((2m+1)π z/(2H)) exp(−(2m+1)² π² c t/(4H²)).

use crate::material::elasticity::{Elastic, Sym2};
use crate::mesh::{Mesh, Side};
use crate::model::boundary::{Boundaries, FlowBc, MechanicalBc, SideBc};
use crate::model::hm::{Flow, HmProblem, HmSetup, PoroMaterial, Stabilisation};
use crate::solver::newton::NewtonSettings;
use crate::solver::transient::{run_fixed_damage, step_times, StepRecord};

/// The column and its discretisation.
#[derive(Clone, Debug)]
pub struct Terzaghi {
    pub height: f64,
    pub width: f64,
    pub load: f64,
    pub material: PoroMaterial,
    /// Elements over the height (the width has two).
    pub n_elems: usize,
    /// First (undrained) step, then growth factor and cap, in units of H²/c.
    pub dt0: f64,
    pub growth: f64,
    pub dt_max: f64,
    pub stabilisation: Stabilisation,
    pub newton: NewtonSettings,
}

impl Default for Terzaghi {
    fn default() -> Self {
        Self {
            height: 1.0,
            width: 0.1,
            load: 1e5,
            material: PoroMaterial::with_water(Elastic::from_young_poisson(1e7, 0.25), 0.3, 1e-12),
            n_elems: 20,
            dt0: 1e-6,
            growth: 1.2,
            dt_max: 0.01,
            stabilisation: Stabilisation::Ppp,
            newton: NewtonSettings::default(),
        }
    }
}

/// A computed profile: pressure at each node of the left edge at one time.
#[derive(Clone, Debug)]
pub struct Profile {
    /// Dimensionless time T = c t / H².
    pub time_factor: f64,
    /// Depth below the drained face, m, and pressure, Pa.
    pub depth: Vec<f64>,
    pub pressure: Vec<f64>,
}

impl Terzaghi {
    fn inverse_modulus(&self) -> f64 {
        1.0 / self.material.elastic.constrained()
    }
    /// Consolidation coefficient c, m²/s.
    pub fn consolidation_coefficient(&self) -> f64 {
        self.material.mobility() / (self.material.storage() + self.inverse_modulus())
    }
    /// Undrained initial pressure p0, Pa.
    pub fn undrained_pressure(&self) -> f64 {
        self.load * self.inverse_modulus() / (self.material.storage() + self.inverse_modulus())
    }
    /// Seconds per unit of T.
    pub fn time_scale(&self) -> f64 {
        self.height * self.height / self.consolidation_coefficient()
    }

    /// Closed-form pressure at depth z below the drained face and time factor T.
    pub fn exact(&self, z: f64, time_factor: f64) -> f64 {
        let p0 = self.undrained_pressure();
        if time_factor <= 0.0 {
            return p0;
        }
        let mut sum = 0.0;
        for m in 0..10_000 {
            let k = (2 * m + 1) as f64 * std::f64::consts::PI;
            let decay = (-k * k * time_factor / 4.0).exp();
            sum += 4.0 / k * (k * z / (2.0 * self.height)).sin() * decay;
            if decay < 1e-18 {
                break;
            }
        }
        p0 * sum
    }

    pub fn setup(&self) -> HmSetup {
        let mesh = Mesh::uniform(self.width, self.height, 2, self.n_elems);
        let roller = SideBc::new(MechanicalBc::Symmetry, FlowBc::NoFlow);
        let bcs = Boundaries {
            left: roller,
            right: roller,
            bottom: roller,
            top: SideBc::new(MechanicalBc::Pressure(self.load), FlowBc::Pressure(0.0)),
            points: vec![],
        };
        HmSetup {
            stabilisation: self.stabilisation,
            ..HmSetup::uniform(mesh, Flow::Water, self.material, Sym2::default(), bcs)
        }
    }

    /// Runs to each requested time factor and returns the pressure profiles there, plus
    /// the accepted steps.
    pub fn run(&self, time_factors: &[f64]) -> (Vec<Profile>, Vec<StepRecord>) {
        self.run_observed(time_factors, |_, _, _| {})
    }

    /// As [`Terzaghi::run`], calling `observe` with the state at each requested time.
    pub fn run_observed(
        &self,
        time_factors: &[f64],
        mut observe: impl FnMut(&HmProblem, &StepRecord, &[f64]),
    ) -> (Vec<Profile>, Vec<StepRecord>) {
        let problem = HmProblem::new(self.setup());
        let d = vec![0.0; problem.setup.mesh.n_nodes()];
        let ts = self.time_scale();
        let hits: Vec<f64> = time_factors.iter().map(|t| t * ts).collect();
        let t_end = hits.iter().copied().fold(0.0, f64::max);
        let times = step_times(self.dt0 * ts, self.growth, self.dt_max * ts, t_end, &hits);
        let mut x = problem.initial_state(0.0);
        let left = problem.setup.mesh.side_nodes(Side::Left);
        let nodes = problem.setup.mesh.nodes().to_vec();
        let mut profiles = Vec::new();
        let records = run_fixed_damage(&problem, &mut x, &d, &times, &self.newton, |rec, x| {
            if hits.iter().any(|h| (h - rec.t).abs() <= 1e-9 * h) {
                observe(&problem, rec, x);
                let (_, p) = problem.split_state(x);
                profiles.push(Profile {
                    time_factor: rec.t / ts,
                    depth: left.iter().map(|&n| self.height - nodes[n][1]).collect(),
                    pressure: left.iter().map(|&n| p[n]).collect(),
                });
            }
        })
        .unwrap_or_else(|(t, e)| panic!("Terzaghi run failed at t = {t} s: {e}"));
        (profiles, records)
    }

    /// Largest |p − p_exact| / P over the nodes of `profiles` at the given depths (as
    /// fractions of H; they must be nodes).
    pub fn max_error(&self, profiles: &[Profile], depth_fractions: &[f64]) -> f64 {
        let mut worst = 0.0_f64;
        for pr in profiles {
            for &f in depth_fractions {
                let z = f * self.height;
                let k = pr
                    .depth
                    .iter()
                    .position(|&d| (d - z).abs() < 1e-9 * self.height)
                    .unwrap_or_else(|| panic!("depth {z} is not a node"));
                let err = (pr.pressure[k] - self.exact(z, pr.time_factor)).abs() / self.load;
                worst = worst.max(err);
            }
        }
        worst
    }
}
