//! The hydro-mechanical (HM) half of the staggered scheme: displacement and, unless the
//! flow model is `None`, a single-phase water pressure, with the phase field d frozen.
//! Q4P4 elements with the polynomial-pressure-projection stabilisation of Eq. 68,
//! backward Euler in time.
//!
//! Momentum (Eqs. 30, 64 with S_w = 1, gravity off): ∫ ∇ˢη : σ' − ∫ p ∇·η − ∫ η·t̄ = 0, with
//! the degraded split stress σ' = g(d) σ'⁺(ε̃) + σ'⁻(ε̃) of the modified strain ε̃ = ε + ε0
//! (Eqs. 28, 47–48); σ' = σ0 at u = 0, d = 0.
//!
//! Mass (Eq. 65 in volume form, multiplied by Δt):
//! ∫ θ [∇·(u − uₙ) + (φ/K_w)(p − pₙ)] + Δt ∫ ∇θ·(k/μ_w)∇p − Δt ∫ θ s/ρ_w
//! + (1/2G) ∫ (θ − Πθ)((p − pₙ) − Π(p − pₙ)) = 0.
//!
//! Grains are incompressible and the Biot coefficient is 1. For verification against
//! Sneddon's solution a crack pressure p_c can load the phase-field crack directly: it
//! adds p_c ∫ η·∇d, the variation of the work p_c V with V = −∫ u·∇d.

use crate::fem::nonlinear::{GroupNorm, NonlinearProblem};
use crate::fem::{DofMap, ElementGeometry, Field, MeshGeometry, SparsePattern, SparseSystem};
use crate::linsolve::NO_GROUP;
use crate::material::elasticity::{Elastic, Sym2};
use crate::material::hydraulics::{blend, crack_normal, cubic_law, kozeny_carman, porosity, transition};
use crate::material::retention::Saturation;
use crate::material::retention::PE_MATRIX;
use crate::material::split::{degradation, split_stress, DegradedStress, EnergySplit};
use crate::mesh::{Mesh, Rect, Side};
use crate::model::boundary::{
    normal_component, spring_edge, Boundaries, FlowBc, Fluid, MechanicalBc, Outflow, Stiffness,
};
use crate::model::two_phase::{
    self, two_phase_element, ElementContent, SaturationStorage, Stored, TwoPhaseParams, OFF_PG,
};
use nalgebra::{Matrix3, Vector3};
use std::cell::OnceCell;

/// Pressure stabilisation of the equal-order Q4P4 element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stabilisation {
    None,
    /// Polynomial pressure projection, Eq. 68.
    Ppp,
}

/// Which fluid unknowns are solved for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    /// Pure mechanics: no pressure unknown (p ≡ 0 in the effective-stress law).
    None,
    /// Single-phase water (Sect. 6.1): S_w = 1, unknown p_w.
    Water,
    /// Water and gas (Sects. 4, 6.2): unknowns p_w and p_g ([`super::two_phase`]).
    TwoPhase,
}

/// Material of a zone (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoroMaterial {
    pub elastic: Elastic,
    pub porosity: f64,
    /// Intrinsic permeability, m².
    pub permeability: f64,
    /// Water viscosity, Pa s.
    pub viscosity: f64,
    /// Water bulk modulus, Pa.
    pub fluid_bulk: f64,
    /// Water density, kg/m³ (turns mass sources into volume sources).
    pub fluid_density: f64,
    /// Biot coefficient of the intact material, α_m ∈ [0, 1]; the fractured material's is
    /// 1, and α(d) = α_m + (1 − α_m) Z(d) with the transition function of Eq. 55. The
    /// paper's model is α = 1 everywhere (the default). α_m = 0 makes the intact material
    /// purely elastic, as the closed forms of a fluid-driven crack in an impermeable
    /// elastic solid assume (`studies/verify_kregime.yaml`): with α = 1 the pore fluid of
    /// an impermeable matrix stiffens it to its undrained moduli, and that of the
    /// not yet permeable elements at a crack tip resists their opening. The porosity
    /// still follows ε_v (incompressible grains, MODEL.md), which is exact only at α = 1;
    /// the K-regime study, the one user of α_m < 1, holds the porosity fixed.
    pub biot_intact: f64,
    /// Gas entry value P_e of the intact material, Pa (two-phase runs; Eq. 58).
    pub entry_value: f64,
}

impl PoroMaterial {
    /// A material saturated with water at MODEL.md's constants: K_w = 2.2 GPa,
    /// ρ_w = 1000 kg/m³, μ_w = 1e-3 Pa s.
    pub fn with_water(elastic: Elastic, porosity: f64, permeability: f64) -> Self {
        Self {
            elastic,
            porosity,
            permeability,
            viscosity: 1e-3,
            fluid_bulk: 2.2e9,
            fluid_density: 1000.0,
            biot_intact: 1.0,
            entry_value: PE_MATRIX,
        }
    }

    /// Storage coefficient φ/K_w of this model (incompressible grains).
    pub fn storage(&self) -> f64 {
        self.porosity / self.fluid_bulk
    }
    pub fn mobility(&self) -> f64 {
        self.permeability / self.viscosity
    }
}

/// A prescribed value of one field at one node: value + rate · t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodalValue {
    pub node: usize,
    pub field: Field,
    pub value: f64,
    pub rate: f64,
}

/// Complete description of an HM problem on a mesh.
#[derive(Clone, Debug)]
pub struct HmSetup {
    pub mesh: Mesh,
    pub flow: Flow,
    pub materials: Vec<PoroMaterial>,
    /// Material index of each element.
    pub elem_material: Vec<usize>,
    /// Initial effective stress (tension positive).
    pub sigma0: Sym2,
    /// Water mass source per element, kg/(m³ s).
    pub elem_source: Vec<f64>,
    /// Gas mass source per element, kg/(m³ s) (two-phase runs).
    pub elem_gas_source: Vec<f64>,
    /// Initial gas pressure p_g0, Pa (two-phase runs).
    pub initial_gas_pressure: f64,
    pub two_phase: TwoPhaseParams,
    pub boundaries: Boundaries,
    /// Rectangles whose nodes hold a fixed pore pressure, Pa.
    pub fixed_pressure: Vec<(Rect, f64)>,
    /// Any further nodal Dirichlet values.
    pub nodal: Vec<NodalValue>,
    pub stabilisation: Stabilisation,
    /// Residual stiffness k of the degradation function, Eq. 26.
    pub degradation_k: f64,
    /// Which energy is degraded (spectral by default, Eqs. 27–29).
    pub split: EnergySplit,
    /// Pressure acting on the phase-field crack faces (verification only), Pa.
    pub crack_pressure: f64,
    pub hydraulics: Hydraulics,
}

impl HmSetup {
    /// One material everywhere, no sources, zones or extra nodal values; PPP, k = 1e-6,
    /// spectral split, no crack pressure, constant hydraulics. Fields are public, so a
    /// caller changes what differs.
    pub fn uniform(mesh: Mesh, flow: Flow, material: PoroMaterial, sigma0: Sym2, boundaries: Boundaries) -> Self {
        Self {
            flow,
            elem_material: vec![0; mesh.n_elems()],
            elem_source: vec![0.0; mesh.n_elems()],
            elem_gas_source: vec![0.0; mesh.n_elems()],
            initial_gas_pressure: 0.0,
            two_phase: TwoPhaseParams::default(),
            mesh,
            materials: vec![material],
            sigma0,
            boundaries,
            fixed_pressure: vec![],
            nodal: vec![],
            stabilisation: Stabilisation::Ppp,
            degradation_k: 1e-6,
            split: EnergySplit::Spectral,
            crack_pressure: 0.0,
            hydraulics: Hydraulics::CONSTANT,
        }
    }
}

/// A Dirichlet constraint: dof = value + rate · t.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Constraint {
    dof: usize,
    value: f64,
    rate: f64,
}

/// Assembled-once structures of an HM problem: geometry, dofs, pattern, constraints.
pub struct HmProblem {
    pub setup: HmSetup,
    pub geometry: MeshGeometry,
    pub dofs: DofMap,
    pub pattern: SparsePattern,
    /// Fields per node (2 without flow, 3 with).
    nf: usize,
    elem_dofs: Vec<usize>,
    eps0: Vec<Sym2>,
    constraints: Vec<Constraint>,
    edges: Vec<LoadedEdge>,
    outflow: Vec<OutflowNode>,
    /// An element at each node (the first in element order): the material a nodal
    /// quantity such as the saturation is evaluated with.
    node_elem: Vec<usize>,
}

/// A boundary node of an Eq. 69 outflow side, with its share of the side's length.
#[derive(Clone, Copy, Debug)]
struct OutflowNode {
    node: usize,
    fluid: Fluid,
    /// Length of boundary the node represents (half of each adjacent edge), m.
    weight: f64,
    condition: Outflow,
    /// Material of an element at the node (its permeability and entry value).
    material: usize,
}

#[derive(Clone, Copy, Debug)]
struct LoadedEdge {
    nodes: [usize; 2],
    length: f64,
    normal: [f64; 2],
    pressure: f64,
    kn: f64,
}

/// A node's water pressure follows its two displacements in both flows.
const OFF_P: usize = two_phase::OFF_PW;
/// Gas pressure below which a gas row's equilibration weight 1/ρ_g stops growing (a
/// Newton iterate may pass through p_g ≤ 0), Pa.
const MIN_WEIGHT_PRESSURE: f64 = 1e3;

/// Largest change of a node's water saturation one Newton correction may make
/// (`HmStep::limit_correction`).
pub const MAX_SATURATION_CHANGE: f64 = 0.2;

impl HmProblem {
    /// Panics on set-ups the study layer must have rejected: a fixed-pressure zone not
    /// aligned with the mesh, or pressure conditions without a flow model.
    pub fn new(setup: HmSetup) -> Self {
        let mesh = &setup.mesh;
        assert_eq!(setup.elem_material.len(), mesh.n_elems());
        assert_eq!(setup.elem_source.len(), mesh.n_elems());
        assert_eq!(setup.elem_gas_source.len(), mesh.n_elems());
        let fields: &[Field] = match setup.flow {
            Flow::None => &[Field::Ux, Field::Uy],
            Flow::Water => &[Field::Ux, Field::Uy, Field::Pw],
            Flow::TwoPhase => &[Field::Ux, Field::Uy, Field::Pw, Field::Pg],
        };
        let nf = fields.len();
        let geometry = MeshGeometry::new(mesh);
        let dofs = DofMap::new(mesh.n_nodes(), fields);
        let ne = 4 * nf;
        let mut elem_dofs = vec![0; mesh.n_elems() * ne];
        for (e, nodes) in mesh.elems().iter().enumerate() {
            dofs.element_dofs(nodes, &mut elem_dofs[e * ne..(e + 1) * ne]);
        }
        let pattern = SparsePattern::new(dofs.n_dofs(), elem_dofs.chunks(ne));
        let eps0 = setup
            .materials
            .iter()
            .map(|m| m.elastic.fictitious_strain(&setup.sigma0))
            .collect();

        let fixed = |dof, value| Constraint { dof, value, rate: 0.0 };
        let mut constraints = Vec::new();
        let mut edges = Vec::new();
        let mut outflow: Vec<OutflowNode> = Vec::new();
        let mut node_elem = vec![usize::MAX; mesh.n_nodes()];
        for (e, nodes) in mesh.elems().iter().enumerate() {
            for &n in nodes {
                if node_elem[n] == usize::MAX {
                    node_elem[n] = e;
                }
            }
        }
        for side in Side::ALL {
            let bc = setup.boundaries.side(side);
            let nodes = mesh.side_nodes(side);
            let c = normal_component(side);
            let sign = side.normal()[c];
            let (pressure, kn) = match bc.mechanical {
                MechanicalBc::Free => (0.0, 0.0),
                MechanicalBc::Symmetry
                | MechanicalBc::Spring {
                    stiffness: Stiffness::Infinite,
                    ..
                } => {
                    constraints.extend(nodes.iter().map(|&n| fixed(dofs.dof(n, c), 0.0)));
                    match bc.mechanical {
                        MechanicalBc::Spring { pressure, .. } => (pressure, 0.0),
                        _ => (0.0, 0.0),
                    }
                }
                MechanicalBc::Pressure(p) => (p, 0.0),
                MechanicalBc::Spring {
                    pressure,
                    stiffness: Stiffness::Finite(k),
                } => (pressure, k),
                MechanicalBc::Displacement { value, rate } => {
                    constraints.extend(nodes.iter().map(|&n| Constraint {
                        dof: dofs.dof(n, c),
                        value: sign * value,
                        rate: sign * rate,
                    }));
                    (0.0, 0.0)
                }
            };
            if pressure != 0.0 || kn != 0.0 {
                edges.extend(mesh.side_edges(side).iter().map(|e| LoadedEdge {
                    nodes: e.nodes,
                    length: e.length,
                    normal: e.normal,
                    pressure,
                    kn,
                }));
            }
            let fluids: &[(Fluid, usize)] = match setup.flow {
                Flow::None => &[],
                Flow::Water => &[(Fluid::Water, OFF_P)],
                Flow::TwoPhase => &[(Fluid::Water, OFF_P), (Fluid::Gas, OFF_PG)],
            };
            for fluid in [Fluid::Water, Fluid::Gas] {
                let off = fluids.iter().find(|f| f.0 == fluid).map(|f| f.1);
                match (bc.fluid(fluid), off) {
                    (FlowBc::NoFlow, _) => {}
                    (FlowBc::Pressure(p), Some(off)) => {
                        constraints.extend(nodes.iter().map(|&n| fixed(dofs.dof(n, off), p)));
                    }
                    (FlowBc::Outflow(condition), Some(_)) => {
                        for e in mesh.side_edges(side) {
                            for node in e.nodes {
                                match outflow.iter_mut().find(|o| o.node == node && o.fluid == fluid) {
                                    Some(o) => o.weight += 0.5 * e.length,
                                    None => outflow.push(OutflowNode {
                                        node,
                                        fluid,
                                        weight: 0.5 * e.length,
                                        condition,
                                        material: setup.elem_material[node_elem[node]],
                                    }),
                                }
                            }
                        }
                    }
                    (_, None) => panic!(
                        "{} side: a {fluid:?} condition needs that fluid's flow model",
                        side.name()
                    ),
                }
            }
        }
        for fp in &setup.boundaries.points {
            constraints.push(fixed(dofs.dof(mesh.corner(fp.corner), fp.component), fp.value));
        }
        for (rect, p) in &setup.fixed_pressure {
            assert!(setup.flow != Flow::None, "a fixed-pressure zone needs a flow model");
            let nodes = mesh
                .nodes_in(rect)
                .unwrap_or_else(|e| panic!("fixed-pressure zone: {e}"));
            constraints.extend(nodes.iter().map(|&n| fixed(dofs.dof(n, OFF_P), *p)));
        }
        for nv in &setup.nodal {
            let off = dofs
                .offset(nv.field)
                .unwrap_or_else(|| panic!("field {} is not solved for", nv.field.name()));
            constraints.push(Constraint {
                dof: dofs.dof(nv.node, off),
                value: nv.value,
                rate: nv.rate,
            });
        }
        // Where two conditions hold the same dof, the one declared first wins.
        constraints.sort_by_key(|c| c.dof);
        constraints.dedup_by_key(|c| c.dof);
        Self {
            setup,
            geometry,
            dofs,
            pattern,
            nf,
            elem_dofs,
            eps0,
            constraints,
            edges,
            outflow,
            node_elem,
        }
    }

    pub fn has_flow(&self) -> bool {
        self.nf >= 3
    }

    pub fn is_two_phase(&self) -> bool {
        self.nf == 4
    }

    /// Equilibration groups of the Jacobian's rows for the LU
    /// (`linsolve::DirectSolver::set_row_groups`): in two-phase flow a node's water and gas
    /// rows share one scale, none otherwise.
    pub fn pressure_row_groups(&self) -> Option<Vec<usize>> {
        self.is_two_phase().then(|| {
            (0..self.dofs.n_dofs())
                .map(|i| if i % self.nf >= OFF_P { i / self.nf } else { NO_GROUP })
                .collect()
        })
    }

    /// Row signs S that make the Jacobian's Biot coupling symmetric: the mass-balance rows
    /// change sign, so S J has the (positive definite) mechanical block, the negative
    /// definite flow block and, but for the permeability's and storage's strain
    /// derivatives, transposed coupling blocks (`linsolve::DirectSolver::quasi_definite`).
    pub fn symmetrising_signs(&self) -> Vec<f64> {
        (0..self.dofs.n_dofs())
            .map(|i| {
                if self.has_flow() && i % self.nf >= OFF_P {
                    -1.0
                } else {
                    1.0
                }
            })
            .collect()
    }

    /// The largest nodal water pressure of a state (the injection pressure of an
    /// injection case); `None` without flow.
    pub fn max_pressure(&self, x: &[f64]) -> Option<f64> {
        self.has_flow().then(|| {
            (0..self.dofs.n_nodes())
                .map(|n| x[self.dofs.dof(n, OFF_P)])
                .fold(f64::NEG_INFINITY, f64::max)
        })
    }

    /// The largest nodal gas pressure of a state; `None` unless two-phase.
    pub fn max_gas_pressure(&self, x: &[f64]) -> Option<f64> {
        self.gas_pressure_range(x).map(|(_, high)| high)
    }

    /// Smallest and largest nodal gas pressure of a state; `None` unless two-phase.
    pub fn gas_pressure_range(&self, x: &[f64]) -> Option<(f64, f64)> {
        self.is_two_phase().then(|| {
            (0..self.dofs.n_nodes())
                .map(|n| x[self.dofs.dof(n, OFF_PG)])
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| (l.min(p), h.max(p)))
        })
    }

    /// Nodal water saturation of a state with phase field `d` (Eq. 58 at the nodal p_c and
    /// Z(d), with the entry value of an element at the node); `None` unless two-phase.
    pub fn saturation(&self, x: &[f64], d: &[f64]) -> Option<Vec<f64>> {
        self.is_two_phase().then(|| {
            (0..self.dofs.n_nodes())
                .map(|n| self.node_saturation(n, self.node_pc(n, x), d[n]).s_w)
                .collect()
        })
    }

    /// Capillary pressure p_g − p_w at node `n` of state `x`.
    fn node_pc(&self, n: usize, x: &[f64]) -> f64 {
        x[self.dofs.dof(n, OFF_PG)] - x[self.dofs.dof(n, OFF_P)]
    }

    /// S_w and its slope at node `n` for capillary pressure `pc` and phase field `d`, with
    /// the material of the node's first element.
    fn node_saturation(&self, n: usize, pc: f64, d: f64) -> Saturation {
        let s = &self.setup;
        let h = &s.hydraulics;
        let z = transition(d, h.theta_t, h.d_cr);
        two_phase::pore_saturation(&s.two_phase, self.node_entry_value(n), pc, z)
    }

    /// The entry value of node `n`'s first element.
    fn node_entry_value(&self, n: usize) -> f64 {
        let s = &self.setup;
        s.materials[s.elem_material[self.node_elem[n]]].entry_value
    }

    /// S_w and its slope at every node of state `x` with phase field `d`, for the entry
    /// value of the node's first element (empty unless two-phase): the lumped storage's,
    /// once per node.
    fn nodal_saturations(&self, x: &[f64], d: &[f64]) -> Vec<Saturation> {
        if !self.is_two_phase() {
            return Vec::new();
        }
        (0..self.dofs.n_nodes())
            .map(|n| self.node_saturation(n, self.node_pc(n, x), d[n]))
            .collect()
    }

    /// The nodal saturations of element `e` for its own entry value: `per_node`'s
    /// ([`Self::nodal_saturations`] of the same `x` and `d`) where the node's first element
    /// has that entry value, evaluated afresh at a material interface.
    fn element_saturations(&self, e: usize, x: &[f64], d: &[f64], per_node: &[Saturation]) -> [Saturation; 4] {
        let s = &self.setup;
        let pe = s.materials[s.elem_material[e]].entry_value;
        s.mesh.elems()[e].map(|n| {
            if self.node_entry_value(n) == pe {
                per_node[n]
            } else {
                let z = transition(d[n], s.hydraulics.theta_t, s.hydraulics.d_cr);
                two_phase::pore_saturation(&s.two_phase, pe, self.node_pc(n, x), z)
            }
        })
    }

    /// The water and gas element `e` holds at state `x` with phase field `d`
    /// (`per_node` as for [`Self::element_saturations`]).
    fn element_content(&self, e: usize, x: &[f64], d: &[f64], per_node: &[Saturation]) -> ElementContent {
        let s = &self.setup;
        let mut xe = [0.0; 16];
        for (v, &dof) in xe.iter_mut().zip(self.element_dofs(e)) {
            *v = x[dof];
        }
        let nodes = s.mesh.elems()[e];
        let sat = self.element_saturations(e, x, d, per_node).map(|p| p.s_w);
        two_phase::element_content(
            &self.geometry.elems[e],
            &self.element_input(e, 0.0),
            &s.two_phase,
            &xe,
            &nodes.map(|n| d[n]),
            &sat,
        )
    }

    /// Each element's water (volume at the reference density, m²/m) and gas (kg/m) at
    /// state `x` with phase field `d`, from the state alone: the inventory that the
    /// two-phase storage changes by ([`two_phase::element_content`]); `None` unless
    /// two-phase.
    pub fn fluid_content(&self, x: &[f64], d: &[f64]) -> Option<Vec<Stored>> {
        self.is_two_phase().then(|| {
            let per_node = self.nodal_saturations(x, d);
            (0..self.setup.mesh.n_elems())
                .map(|e| self.element_content(e, x, d, &per_node).total())
                .collect()
        })
    }

    /// Nodal gas pressures of a state; `None` unless two-phase.
    pub fn gas_pressure(&self, x: &[f64]) -> Option<Vec<f64>> {
        self.is_two_phase()
            .then(|| (0..self.dofs.n_nodes()).map(|n| x[self.dofs.dof(n, OFF_PG)]).collect())
    }

    /// Initial state at t = 0: u = 0, p_w = p0, p_g = the setup's p_g0, with the
    /// Dirichlet values imposed.
    pub fn initial_state(&self, p0: f64) -> Vec<f64> {
        let mut x = vec![0.0; self.dofs.n_dofs()];
        if self.has_flow() {
            for n in 0..self.dofs.n_nodes() {
                x[self.dofs.dof(n, OFF_P)] = p0;
                if self.is_two_phase() {
                    x[self.dofs.dof(n, OFF_PG)] = self.setup.initial_gas_pressure;
                }
            }
        }
        self.impose(&mut x, 0.0);
        x
    }

    fn impose(&self, x: &mut [f64], t: f64) {
        for c in &self.constraints {
            x[c.dof] = c.value + c.rate * t;
        }
    }

    /// Nodal displacement and pressure (zero without flow) of a state vector.
    pub fn split_state(&self, x: &[f64]) -> (Vec<[f64; 2]>, Vec<f64>) {
        let (n, nf) = (self.dofs.n_nodes(), self.nf);
        let u = (0..n).map(|i| [x[nf * i], x[nf * i + 1]]).collect();
        let p = (0..n).map(|i| if nf >= 3 { x[nf * i + OFF_P] } else { 0.0 }).collect();
        (u, p)
    }

    fn element_dofs(&self, e: usize) -> &[usize] {
        let ne = 4 * self.nf;
        &self.elem_dofs[e * ne..(e + 1) * ne]
    }

    /// Calls `f(e, q, ε̃, material)` with the modified strain ε̃ = ε + ε0 (Voigt,
    /// engineering shear) at every Gauss point.
    pub fn for_each_gauss_point(&self, x: &[f64], mut f: impl FnMut(usize, usize, &Vector3<f64>, &PoroMaterial)) {
        for e in 0..self.setup.mesh.n_elems() {
            let mi = self.setup.elem_material[e];
            let (m, e0) = (&self.setup.materials[mi], self.eps0[mi]);
            let g = &self.geometry.elems[e];
            let d = self.element_dofs(e);
            for q in 0..4 {
                let eps = modified_strain(&g.grad[q], self.nf, |i| x[d[i]], &e0);
                f(e, q, &eps, m);
            }
        }
    }

    /// Element-mean degraded effective stress σ' for nodal phase field `d`.
    pub fn element_stress(&self, x: &[f64], d: &[f64]) -> Vec<Sym2> {
        let (k, split) = (self.setup.degradation_k, self.setup.split);
        let mut out = vec![Sym2::default(); self.setup.mesh.n_elems()];
        self.for_each_gauss_point(x, |e, q, eps, m| {
            let g = &self.geometry.elems[e];
            let nodes = self.setup.mesh.elems()[e];
            let dq: f64 = (0..4).map(|a| g.n[q][a] * d[nodes[a]]).sum();
            let s = split_stress(split, m.elastic.lambda, m.elastic.mu, eps, degradation(dq, k), false).stress;
            let w = g.wdet[q] / g.area();
            out[e].xx += w * s[0];
            out[e].yy += w * s[1];
            out[e].xy += w * s[2];
        });
        out
    }

    /// What element `e`'s kernel needs besides the state, for a step of `dt`.
    fn element_input(&self, e: usize, dt: f64) -> ElementInput<'_> {
        let s = &self.setup;
        let mi = s.elem_material[e];
        let m = &s.materials[mi];
        ElementInput {
            mat: m,
            eps0: self.eps0[mi],
            source: s.elem_source[e] / m.fluid_density,
            gas_source: s.elem_gas_source[e],
            dt,
            stabilisation: s.stabilisation,
            degradation_k: s.degradation_k,
            split: s.split,
            crack_pressure: s.crack_pressure,
            hydraulics: s.hydraulics,
            h_e: s.mesh.elem_size(e),
        }
    }

    /// Element-mean volumetric gas flux q_g = −(k_rg/μ_g) K ∇p_g (Darcy, Eq. 51's flux
    /// over ρ_g; K the blended permeability of Eq. 54 at the Gauss point), m/s; `None`
    /// unless two-phase.
    pub fn element_gas_flux(&self, x: &[f64], d: &[f64]) -> Option<Vec<[f64; 2]>> {
        if !self.is_two_phase() {
            return None;
        }
        let s = &self.setup;
        let flux = |e: usize| {
            let input = self.element_input(e, 0.0);
            let g = &self.geometry.elems[e];
            let dofs = self.element_dofs(e);
            let nodes = s.mesh.elems()[e];
            let mut q = [0.0; 2];
            for k in 0..4 {
                let (n, dn) = (&g.n[k], &g.grad[k]);
                let eps = modified_strain(dn, self.nf, |i| x[dofs[i]], &input.eps0);
                let dq: f64 = (0..4).map(|a| n[a] * d[nodes[a]]).sum();
                let grad = |f: &dyn Fn(usize) -> f64| {
                    (0..4).fold([0.0, 0.0], |acc, a| {
                        [acc[0] + dn[a][0] * f(a), acc[1] + dn[a][1] * f(a)]
                    })
                };
                let grad_d = grad(&|a| d[nodes[a]]);
                let grad_pg = grad(&|a| x[dofs[self.nf * a + OFF_PG]]);
                let pc: f64 = (0..4)
                    .map(|a| n[a] * (x[dofs[self.nf * a + OFF_PG]] - x[dofs[self.nf * a + OFF_P]]))
                    .sum();
                let h = &s.hydraulics;
                let z = transition(dq, h.theta_t, h.d_cr);
                let krg = two_phase::pore_point(&s.two_phase, input.mat.entry_value, input.mat.viscosity, pc, z).krg;
                let kt = hydraulic_point(&input, &eps, dq, grad_d).k;
                let c = -krg / s.two_phase.gas.viscosity * g.wdet[k] / g.area();
                q[0] += c * (kt[0] * grad_pg[0] + kt[2] * grad_pg[1]);
                q[1] += c * (kt[2] * grad_pg[0] + kt[1] * grad_pg[1]);
            }
            q
        };
        Some((0..s.mesh.n_elems()).map(flux).collect())
    }

    /// Element-mean volumetric strain ε_v = ∇·u (of the displacement, without the
    /// fictitious strain; positive in dilation).
    pub fn element_volumetric_strain(&self, x: &[f64]) -> Vec<f64> {
        (0..self.setup.mesh.n_elems())
            .map(|e| {
                let g = &self.geometry.elems[e];
                let d = self.element_dofs(e);
                (0..4)
                    .map(|q| {
                        let div: f64 = (0..4)
                            .map(|a| g.grad[q][a][0] * x[d[self.nf * a]] + g.grad[q][a][1] * x[d[self.nf * a + 1]])
                            .sum();
                        g.wdet[q] / g.area() * div
                    })
                    .sum()
            })
            .collect()
    }

    /// Element-mean total stress σ = σ' − α π I (tension positive; Eq. 18 with U = 0, and
    /// σ' of the fictitious strain, so it holds the initial stress), with `pore` the α π
    /// of [`Self::element_pore_pressure`] (`None` without flow).
    pub fn element_total_stress(&self, x: &[f64], d: &[f64], pore: Option<&[f64]>) -> Vec<Sym2> {
        let mut out = self.element_stress(x, d);
        if let Some(pi) = pore {
            for (sigma, &p) in out.iter_mut().zip(pi) {
                sigma.xx -= p;
                sigma.yy -= p;
            }
        }
        out
    }

    /// Element-mean α π, the pore pressure the solid carries: π = p_w with α of the
    /// material (single phase), π = S_w p_w + (1 − S_w) p_g = p_g − S_w p_c with α = 1
    /// (two-phase: the average pore pressure of Eq. 14, S_w of Eq. 58 at the Gauss point);
    /// `None` without flow.
    pub fn element_pore_pressure(&self, x: &[f64], d: &[f64]) -> Option<Vec<f64>> {
        if !self.has_flow() {
            return None;
        }
        let s = &self.setup;
        let h = &s.hydraulics;
        let pore = |e: usize| {
            let m = &s.materials[s.elem_material[e]];
            let g = &self.geometry.elems[e];
            let nodes = s.mesh.elems()[e];
            let mut pi = 0.0;
            for q in 0..4 {
                let at = |f: &dyn Fn(usize) -> f64| -> f64 { (0..4).map(|a| g.n[q][a] * f(nodes[a])).sum() };
                let dq = at(&|n| d[n]);
                let pw = at(&|n| x[self.dofs.dof(n, OFF_P)]);
                let (alpha, p) = if self.is_two_phase() {
                    let pg = at(&|n| x[self.dofs.dof(n, OFF_PG)]);
                    let z = transition(dq, h.theta_t, h.d_cr);
                    let s_w = two_phase::pore_saturation(&s.two_phase, m.entry_value, pg - pw, z).s_w;
                    (1.0, pg - s_w * (pg - pw))
                } else if m.biot_intact != 1.0 {
                    (
                        m.biot_intact + (1.0 - m.biot_intact) * transition(dq, h.theta_t, h.d_cr),
                        pw,
                    )
                } else {
                    (1.0, pw)
                };
                pi += g.wdet[q] / g.area() * alpha * p;
            }
            pi
        };
        Some((0..s.mesh.n_elems()).map(pore).collect())
    }

    /// One backward-Euler step from `x_n` to time `t` over `dt`, with nodal phase field
    /// `d` frozen, as a nonlinear problem.
    pub fn step<'a>(&'a self, x_n: &'a [f64], d: &'a [f64], t: f64, dt: f64) -> HmStep<'a> {
        HmStep {
            problem: self,
            x_n,
            d,
            d_n: d,
            t,
            dt,
            start_content: OnceCell::new(),
        }
    }
}

/// ε̃ = ε(u) + ε0 at a Gauss point, from a dof accessor over the element's local dofs.
pub(super) fn modified_strain(grad: &[[f64; 2]; 4], nf: usize, u: impl Fn(usize) -> f64, e0: &Sym2) -> Vector3<f64> {
    let mut e = Vector3::new(e0.xx, e0.yy, 2.0 * e0.xy);
    for a in 0..4 {
        let (ux, uy) = (u(nf * a), u(nf * a + 1));
        e[0] += grad[a][0] * ux;
        e[1] += grad[a][1] * uy;
        e[2] += grad[a][1] * ux + grad[a][0] * uy;
    }
    e
}

/// Adds one Gauss point's momentum terms (Eq. 64) to an element with `nf` fields per node
/// and `ne` local dofs: the residual ∫ Bᵀσ' − π ∇·η + p_c N ∇d (weight `w`), its
/// magnitudes, and with `tangent` the displacement tangent ∫ Bᵀ D B. The pore pressure's
/// own derivative is the caller's (it differs between the flow models).
#[allow(clippy::too_many_arguments)]
pub(super) fn add_momentum(
    w: f64,
    n: &[f64; 4],
    dn: &[[f64; 2]; 4],
    nf: usize,
    sig: &Vector3<f64>,
    dmat: &Matrix3<f64>,
    pi: f64,
    crack_pressure: f64,
    grad_d: [f64; 2],
    ne: usize,
    tangent: bool,
    k: &mut [f64],
    r: &mut [f64],
    rref: &mut [f64],
) {
    let [ddx, ddy] = grad_d;
    for a in 0..4 {
        let (ax, ay) = (dn[a][0], dn[a][1]);
        let (ia, ja) = (nf * a, nf * a + 1);
        // Bᵀσ with B_a = [[ax, 0], [0, ay], [ay, ax]].
        let pcn = crack_pressure * n[a];
        r[ia] += w * (ax * sig[0] + ay * sig[2] - pi * ax + pcn * ddx);
        r[ja] += w * (ay * sig[1] + ax * sig[2] - pi * ay + pcn * ddy);
        rref[ia] += w * ((ax * sig[0]).abs() + (ay * sig[2]).abs() + (pi * ax).abs() + (pcn * ddx).abs());
        rref[ja] += w * ((ay * sig[1]).abs() + (ax * sig[2]).abs() + (pi * ay).abs() + (pcn * ddy).abs());
        if !tangent {
            continue;
        }
        for b in 0..4 {
            let (bx, by) = (dn[b][0], dn[b][1]);
            let (ib, jb) = (nf * b, nf * b + 1);
            // D B_b, columns for u_x and u_y of node b.
            let cx = [
                dmat[(0, 0)] * bx + dmat[(0, 2)] * by,
                dmat[(1, 0)] * bx + dmat[(1, 2)] * by,
                dmat[(2, 0)] * bx + dmat[(2, 2)] * by,
            ];
            let cy = [
                dmat[(0, 1)] * by + dmat[(0, 2)] * bx,
                dmat[(1, 1)] * by + dmat[(1, 2)] * bx,
                dmat[(2, 1)] * by + dmat[(2, 2)] * bx,
            ];
            k[ia * ne + ib] += w * (ax * cx[0] + ay * cx[2]);
            k[ia * ne + jb] += w * (ax * cy[0] + ay * cy[2]);
            k[ja * ne + ib] += w * (ay * cx[1] + ax * cx[2]);
            k[ja * ne + jb] += w * (ay * cy[1] + ax * cy[2]);
        }
    }
}

/// Eq. 68 on one element: (1/2G) ∫ (θ − Πθ)(δp − Πδp) = (1/2G) (M − m mᵀ/V) δp, from the
/// consistent mass matrix M and its row sums m (V = Σ m).
pub(super) fn ppp_matrix(mass: &[[f64; 4]; 4], mvec: &[f64; 4], mu: f64) -> [[f64; 4]; 4] {
    let vol: f64 = mvec.iter().sum();
    let tau = 1.0 / (2.0 * mu);
    let mut s = [[0.0; 4]; 4];
    for a in 0..4 {
        for b in 0..4 {
            s[a][b] = tau * (mass[a][b] - mvec[a] * mvec[b] / vol);
        }
    }
    s
}

/// A time step of an [`HmProblem`]: the residual and tangent at any trial state.
pub struct HmStep<'a> {
    problem: &'a HmProblem,
    x_n: &'a [f64],
    d: &'a [f64],
    /// Phase field at the step's start (the old saturation of a two-phase step).
    d_n: &'a [f64],
    t: f64,
    dt: f64,
    /// Each element's content at the step's start (two-phase), evaluated at the first
    /// assembly.
    start_content: OnceCell<Vec<ElementContent>>,
}

impl<'a> HmStep<'a> {
    /// The same step with the phase field at its start given (it is `d` otherwise). Only
    /// the two-phase storage uses it.
    pub fn with_start_damage(mut self, d_n: &'a [f64]) -> Self {
        self.d_n = d_n;
        self.start_content = OnceCell::new();
        self
    }

    /// Each element's content at the step's start: at the start's phase field, or with
    /// [`SaturationStorage::ChainRule`] at the current one (the saturation's change through
    /// d then goes unstored).
    fn start_contents(&self) -> &[ElementContent] {
        self.start_content.get_or_init(|| {
            let pb = self.problem;
            let d = match pb.setup.two_phase.storage {
                SaturationStorage::Conservative => self.d_n,
                SaturationStorage::ChainRule => self.d,
            };
            let per_node = pb.nodal_saturations(self.x_n, d);
            (0..pb.setup.mesh.n_elems())
                .map(|e| pb.element_content(e, self.x_n, d, &per_node))
                .collect()
        })
    }
}

/// Work buffers of one element (local dofs at the trial state and at the step's start,
/// tangent, residual, reference magnitudes, stored volume), filled by [`HmStep::element`].
struct ElementWork {
    xe: [f64; 16],
    xn: [f64; 16],
    k: [f64; 256],
    r: [f64; 16],
    rref: [f64; 16],
    stored: Stored,
}

impl Default for ElementWork {
    fn default() -> Self {
        Self {
            xe: [0.0; 16],
            xn: [0.0; 16],
            k: [0.0; 256],
            r: [0.0; 16],
            rref: [0.0; 16],
            stored: Stored::default(),
        }
    }
}

impl HmStep<'_> {
    /// Element `e`'s residual, reference magnitudes, stored volume and, with `tangent`,
    /// tangent at state `x`; `now` holds the nodal saturations of `x`
    /// ([`HmProblem::nodal_saturations`]).
    fn element(&self, e: usize, x: &[f64], now: &[Saturation], tangent: bool, w: &mut ElementWork) {
        let pb = self.problem;
        let s = &pb.setup;
        let ne = 4 * pb.nf;
        let d = pb.element_dofs(e);
        let nodes = s.mesh.elems()[e];
        let input = pb.element_input(e, self.dt);
        for i in 0..ne {
            w.xe[i] = x[d[i]];
            w.xn[i] = self.x_n[d[i]];
        }
        let de = nodes.map(|n| self.d[n]);
        let g = &pb.geometry.elems[e];
        if pb.is_two_phase() {
            let nodal = pb.element_saturations(e, x, self.d, now);
            w.stored = two_phase_element(
                g,
                &input,
                &s.two_phase,
                &w.xe,
                &w.xn,
                &de,
                &nodal,
                &self.start_contents()[e],
                tangent,
                &mut w.k,
                &mut w.r,
                &mut w.rref,
            );
        } else {
            hm_element(
                g,
                &input,
                pb.nf,
                &w.xe[..ne],
                &w.xn[..ne],
                &de,
                tangent,
                &mut w.k[..ne * ne],
                &mut w.r[..ne],
                &mut w.rref[..ne],
                &mut w.stored.water,
            );
        }
    }

    /// Eq. 69 at one outflow node at state `x`: the dofs of its pressures, the rows'
    /// residual (the mass or, for water, volume leaving over the step) and tangent.
    /// Lumped at the node: k is the material's intrinsic permeability, times the fracture
    /// multiplier blended through Z(d) of the nodal phase field where the fracture
    /// permeability is a multiplier (the cubic law needs a strain, which a node lacks);
    /// k_r and ρ_g are taken at the nodal pressures.
    fn outflow_node(&self, o: &OutflowNode, x: &[f64]) -> OutflowTerm {
        let pb = self.problem;
        let s = &pb.setup;
        let m = &s.materials[o.material];
        let h = &s.hydraulics;
        let z = transition(self.d[o.node], h.theta_t, h.d_cr);
        let k_in = match h.fracture {
            FracturePermeability::Multiplier(f) => blend(z, f * m.permeability, m.permeability),
            _ => m.permeability,
        };
        let pw_dof = pb.dofs.dof(o.node, OFF_P);
        let pw = x[pw_dof];
        let (pc, pg_dof) = if pb.is_two_phase() {
            let dof = pb.dofs.dof(o.node, OFF_PG);
            (x[dof] - pw, Some(dof))
        } else {
            (0.0, None)
        };
        let pp = two_phase::pore_point(&s.two_phase, m.entry_value, m.viscosity, pc, z);
        let c = o.condition;
        let dt_w = self.dt * o.weight;
        let p = match o.fluid {
            Fluid::Water => pw,
            Fluid::Gas => pw + pc,
        };
        let excess = (p - c.critical).max(0.0);
        let open = if excess > 0.0 { 1.0 } else { 0.0 };
        let mut t = OutflowTerm {
            dofs: [pw_dof, pg_dof.unwrap_or(pw_dof)],
            n: if pg_dof.is_some() { 2 } else { 1 },
            ..OutflowTerm::default()
        };
        // q and its derivatives in p (the fluid's own pressure, direct) and p_c.
        let (q, dq_dp, dq_dpc) = match o.fluid {
            Fluid::Water => {
                let a = k_in / (m.viscosity * c.length);
                (a * pp.krw * excess, a * pp.krw * open, a * pp.dkrw_dpc * excess)
            }
            Fluid::Gas => {
                let a = k_in / (s.two_phase.gas.viscosity * c.length);
                let cg = s.two_phase.gas.density_slope();
                let rho = cg * p;
                (
                    a * rho * pp.krg * excess,
                    a * pp.krg * (cg * excess + rho * open),
                    a * rho * pp.dkrg_dpc * excess,
                )
            }
        };
        let row = usize::from(o.fluid == Fluid::Gas);
        t.r[row] = dt_w * q;
        // Columns: p_w, p_g; p_c = p_g − p_w.
        let (dpw, dpg) = match o.fluid {
            Fluid::Water => (dq_dp - dq_dpc, dq_dpc),
            Fluid::Gas => (-dq_dpc, dq_dp + dq_dpc),
        };
        t.k[row * t.n] = dt_w * dpw;
        if t.n == 2 {
            t.k[row * 2 + 1] = dt_w * dpg;
        }
        t
    }

    /// The mass balance of each fluid over the step ending at state `x` (see
    /// [`FluidBalance`]): water without a gas, both in a two-phase run, none without flow.
    pub fn balances(&self, x: &[f64]) -> Balances {
        let pb = self.problem;
        let mut out = Balances::default();
        if !pb.has_flow() {
            return out;
        }
        let s = &pb.setup;
        let nf = pb.nf;
        let mut w = ElementWork::default();
        let now = pb.nodal_saturations(x, self.d);
        // Mass-balance rows of the whole mesh, before any is replaced by a constraint;
        // every material holds the same water, so one density turns volumes into mass.
        let mut rows = vec![0.0; pb.dofs.n_dofs()];
        let density = s.materials[0].fluid_density;
        let (mut water, mut gas) = (FluidBalance::default(), FluidBalance::default());
        for e in 0..s.mesh.n_elems() {
            self.element(e, x, &now, false, &mut w);
            water.stored += density * w.stored.water;
            gas.stored += w.stored.gas;
            water.moved += density * w.stored.water.abs();
            gas.moved += w.stored.gas.abs();
            let area: f64 = pb.geometry.elems[e].wdet.iter().sum();
            water.injected += self.dt * s.elem_source[e] * area;
            gas.injected += self.dt * s.elem_gas_source[e] * area;
            for (a, &dof) in pb.element_dofs(e).iter().enumerate() {
                if a % nf >= OFF_P {
                    rows[dof] += w.r[a];
                }
            }
        }
        for o in &pb.outflow {
            let t = self.outflow_node(o, x);
            match o.fluid {
                Fluid::Water => water.outflow += density * t.r[0],
                Fluid::Gas => gas.outflow += t.r[1],
            }
        }
        // The flux into a node held at a pressure is the reaction of its row: what the
        // row lacks to balance is what the condition supplies.
        for c in &pb.constraints {
            match c.dof % nf {
                OFF_P => water.outflow -= density * rows[c.dof],
                OFF_PG => gas.outflow -= rows[c.dof],
                _ => {}
            }
        }
        out.water = Some(water);
        out.gas = pb.is_two_phase().then_some(gas);
        out
    }

    /// −R (constrained rows zero), its reference magnitudes and, with `tangent`, the
    /// tangent (constrained rows the identity); without, the matrix values stay as they
    /// were. Returns the residual norms per field group.
    fn assemble_into(&self, x: &[f64], sys: &mut SparseSystem, tangent: bool) -> Vec<GroupNorm> {
        let pb = self.problem;
        let s = &pb.setup;
        let nf = pb.nf;
        let ne = 4 * nf;
        if tangent {
            sys.clear();
        } else {
            sys.clear_vectors();
        }
        if tangent && pb.is_two_phase() {
            // A gas row in volume units (÷ ρ_g), as the water row, for the LU's
            // equilibration of the node's pressure rows (`pressure_row_groups`).
            let cg = s.two_phase.gas.density_slope();
            sys.row_weight.resize(x.len(), 1.0);
            for n in 0..pb.dofs.n_nodes() {
                let g = pb.dofs.dof(n, OFF_PG);
                sys.row_weight[g] = 1.0 / (cg * x[g].abs().max(MIN_WEIGHT_PRESSURE));
            }
        }
        let mut w = ElementWork::default();
        let now = pb.nodal_saturations(x, self.d);
        for e in 0..s.mesh.n_elems() {
            self.element(e, x, &now, tangent, &mut w);
            let d = pb.element_dofs(e);
            if tangent {
                sys.add_element(&pb.pattern, e, d, &w.k[..ne * ne], &w.r[..ne], &w.rref[..ne]);
            } else {
                sys.add_element_vectors(d, &w.r[..ne], &w.rref[..ne]);
            }
        }
        let (mut re, mut ke) = ([0.0; 4], [0.0; 16]);
        for edge in &pb.edges {
            let [a, b] = edge.nodes;
            let dofs = [nf * a, nf * a + 1, nf * b, nf * b + 1];
            let u = [x[dofs[0]], x[dofs[1]], x[dofs[2]], x[dofs[3]]];
            spring_edge(edge.length, edge.normal, edge.pressure, edge.kn, &u, &mut re, &mut ke);
            if tangent {
                sys.add_dense(&pb.pattern, &dofs, &ke, &re);
            } else {
                sys.add_vector(&dofs, &re);
            }
        }
        for o in &pb.outflow {
            let t = self.outflow_node(o, x);
            let n = t.n;
            if tangent {
                sys.add_dense(&pb.pattern, &t.dofs[..n], &t.k[..n * n], &t.r[..n]);
            } else {
                sys.add_vector(&t.dofs[..n], &t.r[..n]);
            }
        }
        // Residual norms per field group before the constrained rows are replaced.
        let mut norms = vec![GroupNorm::default(); nf - 1];
        let mut constrained = pb.constraints.iter().peekable();
        for (i, (rv, sv)) in sys.rhs.iter().zip(&sys.scale).enumerate() {
            if constrained.peek().is_some_and(|c| c.dof == i) {
                constrained.next();
                continue;
            }
            let g = (i % nf).saturating_sub(1);
            norms[g].residual += rv * rv;
            norms[g].scale += sv * sv;
        }
        for n in &mut norms {
            n.residual = n.residual.sqrt();
            n.scale = n.scale.sqrt();
        }
        // Newton: K Δx = −R, with zero corrections where values are imposed.
        for v in sys.rhs.iter_mut() {
            *v = -*v;
        }
        for c in &pb.constraints {
            if tangent {
                sys.constrain_row(&pb.pattern, c.dof, 0.0);
            } else {
                sys.constrain_vector(c.dof, 0.0);
            }
        }
        norms
    }
}

/// The balances of the fluids a run solves for.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Balances {
    pub water: Option<FluidBalance>,
    pub gas: Option<FluidBalance>,
}

/// One Eq. 69 node's contribution: its pressure dofs (p_w, and p_g in a two-phase run),
/// the rows' residual (the water volume or gas mass leaving over the step) and the n × n
/// row-major tangent.
#[derive(Clone, Copy, Debug, Default)]
struct OutflowTerm {
    dofs: [usize; 2],
    n: usize,
    r: [f64; 2],
    k: [f64; 4],
}

/// The mass of one fluid over one step, kg per metre of thickness, as the discretised
/// mass balance counts it: injected by the sources, stored in the pores (water:
/// α Δε_v + S Δp single-phase, the terms of Eq. 65 two-phase; gas: the terms of Eq. 66 in
/// mass form), and leaving through the nodes held at a pressure (drained sides,
/// fixed-pressure zones), taken as the reactions of their mass-balance rows, and through
/// Eq. 69 outflow sides. The residual of the converged free rows is what remains,
/// `injected − stored − outflow`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FluidBalance {
    pub injected: f64,
    pub stored: f64,
    pub outflow: f64,
    /// Σ over the elements of |stored|: the fluid moved within the mesh, the scale of a
    /// step that only redistributes it (a closed water phase in a gas run).
    pub moved: f64,
}

impl FluidBalance {
    pub fn error(&self) -> f64 {
        self.injected - self.stored - self.outflow
    }

    /// |error| over the largest of the terms, the fluid moved within the mesh included (0
    /// when nothing moves).
    pub fn relative_error(&self) -> f64 {
        let scale = self.injected.abs().max(self.moved).max(self.outflow.abs());
        if scale > 0.0 {
            self.error().abs() / scale
        } else {
            0.0
        }
    }
}

impl NonlinearProblem for HmStep<'_> {
    fn pattern(&self) -> &SparsePattern {
        &self.problem.pattern
    }

    fn group_names(&self) -> &'static [&'static str] {
        match self.problem.nf {
            4 => &["u", "pw", "pg"],
            3 => &["u", "pw"],
            _ => &["u"],
        }
    }

    fn prepare(&self, x: &mut [f64]) {
        self.problem.impose(x, self.t);
    }

    /// Two-phase runs: the pressure corrections of a node whose saturation the full step
    /// would change by more than [`MAX_SATURATION_CHANGE`] are shortened (both by the same
    /// factor) to that change, as saturation chopping does in reservoir simulators
    /// (Appleyard). Where a fracture opens, the entry value falls from megapascals to
    /// kilopascals within a staggered iteration; the first correction then carries p_c
    /// across the whole curve (S_w from 0 to 1, onto the flat saturated branch where the
    /// tangent sees no retention), and on the Sect. 6.2 case unlimited Newton diverged.
    fn limit_correction(&self, x: &[f64], dx: &mut [f64]) {
        let pb = self.problem;
        if pb.nf != 4 {
            return;
        }
        for n in 0..pb.dofs.n_nodes() {
            let (w, g) = (pb.dofs.dof(n, OFF_P), pb.dofs.dof(n, OFF_PG));
            let (pc, dpc) = (x[g] - x[w], dx[g] - dx[w]);
            let s = |pc: f64| pb.node_saturation(n, pc, self.d[n]).s_w;
            let s0 = s(pc);
            if (s(pc + dpc) - s0).abs() <= MAX_SATURATION_CHANGE {
                continue;
            }
            // |S(p_c + λ Δp_c) − S(p_c)| grows with λ: bisect for the largest admissible λ.
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if (s(pc + mid * dpc) - s0).abs() <= MAX_SATURATION_CHANGE {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            dx[w] *= lo;
            dx[g] *= lo;
        }
    }

    /// Two-phase runs: the gas pressure is absolute (ρ_g = p_g M/(R T)), so a state with
    /// p_g ≤ 0 at a node has negative gas density and mobility and is no solution. The
    /// discrete equations can have one: a water-filled node's gas row holds no gas of its
    /// own. On the coarse Sect. 6.2 case the step 846 → 946 s converged from its
    /// extrapolated start to p_g = −58 MPa at the slot's edge and, accepted, the field ran
    /// to −127 MPa; rejected, the step restarts from the accepted state and stays physical.
    fn inadmissible(&self, x: &[f64]) -> Option<String> {
        let pb = self.problem;
        if pb.nf != 4 {
            return None;
        }
        let (n, pg) = (0..pb.dofs.n_nodes())
            .map(|n| (n, x[pb.dofs.dof(n, OFF_PG)]))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        (pg <= 0.0).then(|| {
            let [px, py] = pb.setup.mesh.nodes()[n];
            format!("gas pressure {pg:.4e} Pa at node {n} ({px:.4e}, {py:.4e}) m")
        })
    }

    fn assemble(&self, x: &[f64], sys: &mut SparseSystem) -> Vec<GroupNorm> {
        self.assemble_into(x, sys, true)
    }

    fn assemble_residual(&self, x: &[f64], sys: &mut SparseSystem) -> Vec<GroupNorm> {
        self.assemble_into(x, sys, false)
    }
}

/// How the hydraulic properties follow deformation and damage (Sect. 4.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hydraulics {
    /// φ = φ0 + ε_v in storage and permeability (otherwise φ = φ0).
    pub porosity_update: bool,
    /// Kozeny–Carman matrix permeability, Eq. 56 (otherwise k = k0).
    pub kozeny_carman: bool,
    pub fracture: FracturePermeability,
    /// Transition function Z(d), Eq. 55.
    pub theta_t: f64,
    pub d_cr: f64,
}

impl Hydraulics {
    /// Constant porosity and permeability, no fracture flow (classical Biot).
    pub const CONSTANT: Hydraulics = Hydraulics {
        porosity_update: false,
        kozeny_carman: false,
        fracture: FracturePermeability::None,
        theta_t: 50.0,
        d_cr: 0.9,
    };
    /// MODEL.md defaults: deforming porosity, Kozeny–Carman, cubic law, θ_t = 50, d_cr = 0.9.
    pub const DEFAULT: Hydraulics = Hydraulics {
        porosity_update: true,
        kozeny_carman: true,
        fracture: FracturePermeability::CubicLaw { residual_aperture: 0.0 },
        theta_t: 50.0,
        d_cr: 0.9,
    };
}

/// Permeability of the fractured material, blended with the matrix's through Z(d), Eq. 54.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FracturePermeability {
    /// No fracture flow: the matrix permeability everywhere.
    None,
    /// Eq. 57 with the aperture from the strain, plus a residual hydraulic aperture, m,
    /// with which a shut crack still conducts along itself (0 in the paper).
    CubicLaw { residual_aperture: f64 },
    /// k_f = f k_p I (Sect. 6.2 uses f = 10).
    Multiplier(f64),
}

/// Storage and permeability at a Gauss point, with their strain derivatives.
pub(super) struct HydraulicPoint {
    pub porosity: f64,
    pub dporosity_dev: f64,
    pub storage: f64,
    pub dstorage_dev: f64,
    /// Permeability tensor (xx, yy, xy), m².
    pub k: [f64; 3],
    /// ∂k_i/∂ε_j (Voigt, engineering shear).
    pub dk: [[f64; 3]; 3],
}

/// The real strain ε = ε̃ − ε0 (Voigt ε̃ with engineering shear): porosity and aperture
/// follow deformation, not the fictitious ε0.
pub(super) fn real_strain(inp: &ElementInput, eps_tilde: &Vector3<f64>) -> Sym2 {
    Sym2::new(
        eps_tilde[0] - inp.eps0.xx,
        eps_tilde[1] - inp.eps0.yy,
        0.5 * eps_tilde[2] - inp.eps0.xy,
    )
}

/// Porosity at real strain `eps` and its derivative in ε_v (φ0 without the update).
pub(super) fn point_porosity(inp: &ElementInput, eps: &Sym2) -> (f64, f64) {
    if inp.hydraulics.porosity_update {
        porosity(inp.mat.porosity, eps.trace())
    } else {
        (inp.mat.porosity, 0.0)
    }
}

pub(super) fn hydraulic_point(
    inp: &ElementInput,
    eps_tilde: &Vector3<f64>,
    d: f64,
    grad_d: [f64; 2],
) -> HydraulicPoint {
    let m = inp.mat;
    let h = &inp.hydraulics;
    let eps = real_strain(inp, eps_tilde);
    let (phi, dphi) = point_porosity(inp, &eps);
    let (kp, dkp) = if h.kozeny_carman {
        let (k, dk) = kozeny_carman(m.permeability, m.porosity, phi);
        (k, dk * dphi)
    } else {
        (m.permeability, 0.0)
    };
    let iso = [1.0, 1.0, 0.0];
    let z = if h.fracture == FracturePermeability::None {
        0.0
    } else {
        transition(d, h.theta_t, h.d_cr)
    };
    let mut k = [0.0; 3];
    let mut dk = [[0.0; 3]; 3];
    for i in 0..3 {
        k[i] = (1.0 - z) * kp * iso[i];
        for j in 0..2 {
            dk[i][j] = (1.0 - z) * dkp * iso[i];
        }
    }
    // Where Z is exactly 0 (with the default θ_t = 50 and d_cr = 0.9, below d ≈ 0.52,
    // where tanh rounds to −1) the fracture term would add zeros: skipping it leaves k and
    // dk as they are, and spares the crack normal and the cubic law at nearly every Gauss
    // point.
    match h.fracture {
        _ if z == 0.0 => {}
        FracturePermeability::None => {}
        FracturePermeability::Multiplier(f) => {
            for i in 0..3 {
                k[i] += z * f * kp * iso[i];
                for j in 0..2 {
                    dk[i][j] += z * f * dkp * iso[i];
                }
            }
        }
        FracturePermeability::CubicLaw { residual_aperture } => {
            let c = cubic_law(inp.h_e, crack_normal(grad_d, inp.h_e, &eps), &eps, residual_aperture);
            for i in 0..3 {
                k[i] += z * c.k[i];
                for j in 0..3 {
                    dk[i][j] += z * c.dk[i][j];
                }
            }
        }
    }
    HydraulicPoint {
        porosity: phi,
        dporosity_dev: dphi,
        storage: phi / m.fluid_bulk,
        dstorage_dev: dphi / m.fluid_bulk,
        k,
        dk,
    }
}

/// Per-element inputs of the HM kernel.
pub struct ElementInput<'a> {
    pub mat: &'a PoroMaterial,
    pub eps0: Sym2,
    /// Volumetric water source s_w/ρ_w, 1/s.
    pub source: f64,
    /// Gas mass source s_g, kg/(m³ s) (two-phase only).
    pub gas_source: f64,
    pub dt: f64,
    pub stabilisation: Stabilisation,
    pub degradation_k: f64,
    pub split: EnergySplit,
    pub crack_pressure: f64,
    pub hydraulics: Hydraulics,
    /// Element size h_e of the cubic-law aperture, m.
    pub h_e: f64,
}

/// Residual `r` and row-major tangent `k` of one element with `nf` fields per node
/// (u_x, u_y[, p]); `d` holds the frozen nodal phase field. `rref` receives, per row, the
/// sum of the magnitudes of the terms of the residual (including the stored fluid S·p),
/// so that "converged" means small compared with the stresses and fluid volumes present
/// even when they balance exactly. `stored` receives the water volume the element stores
/// over the step, ∫ (α Δε_v + S Δp) (Eq. 50 in volume form; 0 without flow). Without
/// `tangent`, `k` is left untouched (the residual of a chord step).
#[allow(clippy::too_many_arguments)]
pub fn hm_element(
    g: &ElementGeometry,
    inp: &ElementInput,
    nf: usize,
    x: &[f64],
    xn: &[f64],
    d: &[f64; 4],
    tangent: bool,
    k: &mut [f64],
    r: &mut [f64],
    rref: &mut [f64],
    stored: &mut f64,
) {
    let ne = 4 * nf;
    let flow = nf == 3;
    if tangent {
        k.fill(0.0);
    }
    r.fill(0.0);
    rref.fill(0.0);
    *stored = 0.0;
    let m = inp.mat;
    let (lam, mu) = (m.elastic.lambda, m.elastic.mu);
    let dt = inp.dt;
    let mut mass = [[0.0; 4]; 4];
    let mut mvec = [0.0; 4];
    for q in 0..4 {
        let w = g.wdet[q];
        let n = &g.n[q];
        let dn = &g.grad[q];
        let eps = modified_strain(dn, nf, |i| x[i], &inp.eps0);
        let dq: f64 = (0..4).map(|a| n[a] * d[a]).sum();
        let (ddx, ddy) = (0..4).fold((0.0, 0.0), |acc, a| (acc.0 + dn[a][0] * d[a], acc.1 + dn[a][1] * d[a]));
        let DegradedStress {
            stress: sig,
            tangent: dmat,
            ..
        } = split_stress(inp.split, lam, mu, &eps, degradation(dq, inp.degradation_k), tangent);
        let (mut div_inc, mut p, mut dp, mut gpx, mut gpy) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let alpha = if flow && m.biot_intact != 1.0 {
            let h = &inp.hydraulics;
            m.biot_intact + (1.0 - m.biot_intact) * transition(dq, h.theta_t, h.d_cr)
        } else {
            1.0
        };
        if flow {
            for a in 0..4 {
                let pa = x[nf * a + OFF_P];
                div_inc += dn[a][0] * (x[nf * a] - xn[nf * a]) + dn[a][1] * (x[nf * a + 1] - xn[nf * a + 1]);
                p += n[a] * pa;
                dp += n[a] * (pa - xn[nf * a + OFF_P]);
                gpx += dn[a][0] * pa;
                gpy += dn[a][1] * pa;
            }
        }
        add_momentum(
            w,
            n,
            dn,
            nf,
            &sig,
            &dmat,
            alpha * p,
            inp.crack_pressure,
            [ddx, ddy],
            ne,
            tangent,
            k,
            r,
            rref,
        );
        if !flow {
            continue;
        }
        let hp = hydraulic_point(inp, &eps, dq, [ddx, ddy]);
        let (kxx, kyy, kxy) = (hp.k[0], hp.k[1], hp.k[2]);
        let visc = m.viscosity;
        // Darcy: q = −(K/μ_w)∇p; here the mobility flux (K/μ_w)∇p and its strain derivative.
        let (qx, qy) = ((kxx * gpx + kxy * gpy) / visc, (kxy * gpx + kyy * gpy) / visc);
        let mut dq_de = [[0.0; 3]; 2];
        if tangent {
            for j in 0..3 {
                dq_de[0][j] = (hp.dk[0][j] * gpx + hp.dk[2][j] * gpy) / visc;
                dq_de[1][j] = (hp.dk[2][j] * gpx + hp.dk[1][j] * gpy) / visc;
            }
        }
        let storage = hp.storage;
        *stored += w * (alpha * div_inc + storage * dp);
        for a in 0..4 {
            let (ax, ay) = (dn[a][0], dn[a][1]);
            let (ia, ja, pa) = (nf * a, nf * a + 1, nf * a + OFF_P);
            let flux = dt * (ax * qx + ay * qy);
            r[pa] += w * (n[a] * (alpha * div_inc + storage * dp - dt * inp.source) + flux);
            rref[pa] += w
                * (n[a] * ((alpha * div_inc).abs() + storage * (dp.abs() + p.abs()) + (dt * inp.source).abs())
                    + flux.abs());
            mvec[a] += w * n[a];
            for b in 0..4 {
                mass[a][b] += w * n[a] * n[b];
                if !tangent {
                    continue;
                }
                let (bx, by) = (dn[b][0], dn[b][1]);
                let (ib, jb, pb) = (nf * b, nf * b + 1, nf * b + OFF_P);
                // Coupling −∫ α p ∇·η and ∫ θ α ∇·u.
                k[ia * ne + pb] -= w * alpha * ax * n[b];
                k[ja * ne + pb] -= w * alpha * ay * n[b];
                // dε/du_bx = (bx, 0, by), dε/du_by = (0, by, bx) in Voigt form.
                let dflux_x = ax * (dq_de[0][0] * bx + dq_de[0][2] * by) + ay * (dq_de[1][0] * bx + dq_de[1][2] * by);
                let dflux_y = ax * (dq_de[0][1] * by + dq_de[0][2] * bx) + ay * (dq_de[1][1] * by + dq_de[1][2] * bx);
                let dstore = n[a] * hp.dstorage_dev * dp;
                k[pa * ne + ib] += w * (alpha * n[a] * bx + dstore * bx + dt * dflux_x);
                k[pa * ne + jb] += w * (alpha * n[a] * by + dstore * by + dt * dflux_y);
                let kgrad = ax * (kxx * bx + kxy * by) + ay * (kxy * bx + kyy * by);
                k[pa * ne + pb] += w * (storage * n[a] * n[b] + dt * kgrad / visc);
            }
        }
    }
    if flow && inp.stabilisation == Stabilisation::Ppp {
        let st = ppp_matrix(&mass, &mvec, mu);
        for a in 0..4 {
            for b in 0..4 {
                let s = st[a][b];
                let (pa, pb) = (nf * a + OFF_P, nf * b + OFF_P);
                if tangent {
                    k[pa * ne + pb] += s;
                }
                r[pa] += s * (x[pb] - xn[pb]);
                rref[pa] += (s * (x[pb] - xn[pb])).abs();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn clay() -> PoroMaterial {
        PoroMaterial::with_water(Elastic::from_young_poisson(307e6, 0.4), 0.044, 3.4e-21)
    }

    /// Below d ≈ 0.5 the transition Z(d) rounds to exactly 0, and a cracked material's
    /// permeability and its strain derivative are the matrix's to the bit; near d = 1 the
    /// cubic law adds to them.
    #[test]
    fn the_fracture_term_adds_nothing_where_the_transition_is_zero() {
        let mat = clay();
        let input = |fracture| ElementInput {
            mat: &mat,
            eps0: Sym2::new(-1e-2, 2e-3, 3e-3),
            source: 0.0,
            gas_source: 0.0,
            dt: 10.0,
            stabilisation: Stabilisation::Ppp,
            degradation_k: 1e-6,
            split: EnergySplit::Spectral,
            crack_pressure: 0.0,
            hydraulics: Hydraulics {
                fracture,
                ..Hydraulics::DEFAULT
            },
            h_e: 1e-3,
        };
        let cubic = input(FracturePermeability::CubicLaw {
            residual_aperture: 1e-6,
        });
        let matrix = input(FracturePermeability::None);
        let eps = Vector3::new(-8e-3, 4e-3, 5e-3);
        for (d, grad) in [(0.0, [0.0, 0.0]), (0.3, [0.0, 400.0]), (0.5, [200.0, 0.0])] {
            assert_eq!(transition(d, 50.0, 0.9), 0.0);
            let (c, m) = (
                hydraulic_point(&cubic, &eps, d, grad),
                hydraulic_point(&matrix, &eps, d, grad),
            );
            assert_eq!((c.k, c.dk), (m.k, m.dk), "d = {d}");
        }
        let (c, m) = (
            hydraulic_point(&cubic, &eps, 0.95, [0.0, 400.0]),
            hydraulic_point(&matrix, &eps, 0.95, [0.0, 400.0]),
        );
        assert!(c.k[0] > 1e3 * m.k[0], "{:?} vs {:?}", c.k, m.k);
    }

    /// The tangent is the exact derivative of the residual (central differences of the
    /// residual-only kernel, that of chord steps), with and without flow, for a damaged
    /// element whose strain has mixed-sign principal values.
    #[test]
    fn element_tangent_matches_finite_differences() {
        let g = ElementGeometry::new(&[[0.0, 0.0], [1.1e-3, 0.1e-3], [1.2e-3, 0.9e-3], [-0.1e-3, 1.0e-3]]);
        for (nf, biot_intact) in [(2, 1.0), (3, 1.0), (3, 0.3)] {
            let mat = PoroMaterial { biot_intact, ..clay() };
            let ne = 4 * nf;
            let inp = ElementInput {
                mat: &mat,
                eps0: Sym2::new(-1e-2, 2e-3, 3e-3),
                source: 3e-4,
                gas_source: 0.0,
                dt: 10.0,
                stabilisation: Stabilisation::Ppp,
                degradation_k: 1e-6,
                split: EnergySplit::Spectral,
                crack_pressure: 1e6,
                hydraulics: Hydraulics::DEFAULT,
                h_e: 1e-3,
            };
            let d = [0.1, 0.7, 0.95, 0.3];
            let mut x = vec![0.0; ne];
            let mut xn = vec![0.0; ne];
            for i in 0..ne {
                let s = (i as f64 * 0.37).sin();
                if nf == 3 && i % 3 == 2 {
                    x[i] = 1e6 * (1.0 + s);
                    xn[i] = 1e6;
                } else {
                    x[i] = 1e-5 * s;
                    xn[i] = 0.5e-5 * s;
                }
            }
            let (mut k, mut r, mut rref) = (vec![0.0; ne * ne], vec![0.0; ne], vec![0.0; ne]);
            let mut stored = 0.0;
            hm_element(&g, &inp, nf, &x, &xn, &d, true, &mut k, &mut r, &mut rref, &mut stored);
            let (mut kp, mut rp, mut rm) = (vec![0.0; ne * ne], vec![0.0; ne], vec![0.0; ne]);
            for j in 0..ne {
                let h = if nf == 3 && j % 3 == 2 { 1.0 } else { 1e-11 };
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[j] += h;
                xm[j] -= h;
                hm_element(
                    &g,
                    &inp,
                    nf,
                    &xp,
                    &xn,
                    &d,
                    false,
                    &mut kp,
                    &mut rp,
                    &mut rref,
                    &mut stored,
                );
                hm_element(
                    &g,
                    &inp,
                    nf,
                    &xm,
                    &xn,
                    &d,
                    false,
                    &mut kp,
                    &mut rm,
                    &mut rref,
                    &mut stored,
                );
                for i in 0..ne {
                    let fd = (rp[i] - rm[i]) / (2.0 * h);
                    let row_max = (0..ne).map(|c| k[i * ne + c].abs()).fold(0.0, f64::max);
                    assert!(
                        (fd - k[i * ne + j]).abs() <= 1e-6 * row_max,
                        "nf {nf}, α_m {biot_intact}: K[{i}][{j}] = {} vs fd {fd}",
                        k[i * ne + j]
                    );
                }
            }
        }
    }
}
