//! A time step of an [`HmProblem`] as a nonlinear problem: the residual and tangent of the
//! coupled element kernels and boundary terms at a trial state, and the fluids' balances
//! over the step.

use super::{HmProblem, OutflowNode, MAX_SATURATION_CHANGE, MIN_WEIGHT_PRESSURE, OFF_P};
use crate::fem::nonlinear::{GroupNorm, NonlinearProblem};
use crate::fem::{SparsePattern, SparseSystem};
use crate::material::hydraulics::{blend, transition};
use crate::material::retention::Saturation;
use crate::model::boundary::{spring_edge, Fluid};
use crate::model::kernel::{hm_element, FracturePermeability};
use crate::model::two_phase::{self, two_phase_element, ElementContent, SaturationStorage, Stored, OFF_PG};
use std::cell::OnceCell;

impl HmProblem {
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
