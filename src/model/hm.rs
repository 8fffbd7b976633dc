//! The coupled hydro-mechanical (HM) problem of the staggered scheme's first half:
//! displacement and, unless the flow model is `None`, the water pressure (and the gas
//! pressure of a two-phase run) on a mesh, with the phase field d frozen. It holds the
//! setup (materials, zones, boundary conditions), the dofs, the sparsity pattern and the
//! constraints, and reads states (pressures, saturations, stresses, fluid contents); the
//! element kernels are `kernel` and `two_phase`, a time step as a nonlinear problem
//! is [`HmStep`] (`step`).

mod step;

pub use crate::model::kernel::{
    hm_element, ElementInput, FracturePermeability, Hydraulics, PoroMaterial, Stabilisation,
};
pub use step::{Balances, FluidBalance, HmStep};

use crate::fem::{DofMap, Field, MeshGeometry, SparsePattern};
use crate::linsolve::NO_GROUP;
use crate::material::elasticity::Sym2;
use crate::material::hydraulics::transition;
use crate::material::retention::Saturation;
use crate::material::split::{degradation, split_stress, EnergySplit};
use crate::mesh::{Mesh, Rect, Side};
use crate::model::boundary::{normal_component, Boundaries, FlowBc, Fluid, MechanicalBc, Outflow, Stiffness};
use crate::model::kernel::{hydraulic_point, modified_strain, OFF_P};
use crate::model::two_phase::{self, ElementContent, Stored, TwoPhaseParams, OFF_PG};
use nalgebra::Vector3;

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

    /// The dofs held at imposed values, sorted.
    pub fn constrained_dofs(&self) -> impl Iterator<Item = usize> + '_ {
        self.constraints.iter().map(|c| c.dof)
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

    /// Element `e`'s dofs, node by node.
    pub fn element_dofs(&self, e: usize) -> &[usize] {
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
    pub(crate) fn element_input(&self, e: usize, dt: f64) -> ElementInput<'_> {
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
}
