//! A time step of the coupled problem as one nonlinear problem, for the monolithic scheme
//! (#34): the HM residual of [`HmStep`] at the trial phase field, Eq. 67's residual with
//! the history H = max(H₀, F) at the trial state, and the exact coupled tangent of
//! [`super::coupling`]. The unknowns are y = [x; d]: the HM dofs, then one d per node.
//! With H₀ the accepted history a converged step solves the same discrete equations as a
//! converged staggered pass; with `monotone_history` the caller's H₀ also holds the
//! forces of the attempt's iterates. The HM residual's d columns are
//! [`super::coupling`]'s for single-phase and purely mechanical runs and
//! [`super::two_phase_coupling`]'s for two-phase ones.

use super::coupling::{hm_damage_columns, phase_field_element};
use super::hm::HmProblem;
use super::phase_field::PhaseFieldProblem;
use super::two_phase_coupling::two_phase_damage_columns;
use crate::fem::nonlinear::{GroupNorm, NonlinearProblem};
use crate::fem::{SparsePattern, SparseSystem};
use std::cell::RefCell;

/// The coupled pattern and the maps into it, built once per problem.
pub struct CoupledProblem {
    pub pattern: SparsePattern,
    n_x: usize,
    /// Per element: its HM dofs, then n_x + its nodes.
    elem_dofs: Vec<usize>,
    /// The slot in `pattern` of each slot of the HM pattern.
    hm_slots: Vec<usize>,
    /// Whether each HM dof is held at an imposed value.
    constrained: Vec<bool>,
    /// The HM block, assembled by [`HmStep`] and copied into the coupled system (kept
    /// here so that no step allocates it).
    hm_sys: RefCell<SparseSystem>,
}

/// Local dofs of an element of the coupled problem: 4 nodes × (4 HM fields + d).
const MAX_LOCAL: usize = 20;

impl CoupledProblem {
    pub fn new(hm: &HmProblem) -> Self {
        let mesh = &hm.setup.mesh;
        let n_x = hm.dofs.n_dofs();
        let ne = hm.element_dofs(0).len() + 4;
        let mut elem_dofs = Vec::with_capacity(mesh.n_elems() * ne);
        for (e, nodes) in mesh.elems().iter().enumerate() {
            elem_dofs.extend_from_slice(hm.element_dofs(e));
            elem_dofs.extend(nodes.iter().map(|&n| n_x + n));
        }
        let pattern = SparsePattern::new(n_x + mesh.n_nodes(), elem_dofs.chunks(ne));
        let sym = hm.pattern.symbolic();
        let (cp, ri) = (sym.col_ptr(), sym.row_idx());
        let mut hm_slots = vec![0; hm.pattern.nnz()];
        for c in 0..n_x {
            for k in cp[c]..cp[c + 1] {
                hm_slots[k] = pattern
                    .slot(ri[k], c)
                    .expect("the coupled pattern holds the HM pattern");
            }
        }
        let mut constrained = vec![false; n_x];
        for dof in hm.constrained_dofs() {
            constrained[dof] = true;
        }
        Self {
            pattern,
            n_x,
            elem_dofs,
            hm_slots,
            constrained,
            hm_sys: RefCell::new(SparseSystem::new(&hm.pattern)),
        }
    }

    /// Number of HM unknowns (the phase field follows them in y).
    pub fn n_x(&self) -> usize {
        self.n_x
    }

    /// One step from (`x_n`, `d_n`) to time `t`, with the history floor `h_n` (the
    /// accepted history, or more with `monotone_history`).
    #[allow(clippy::too_many_arguments)]
    pub fn step<'a>(
        &'a self,
        hm: &'a HmProblem,
        pf: &'a PhaseFieldProblem,
        x_n: &'a [f64],
        d_n: &'a [f64],
        h_n: &'a [[f64; 4]],
        t: f64,
        dt: f64,
    ) -> CoupledStep<'a> {
        CoupledStep {
            cp: self,
            hm,
            pf,
            x_n,
            d_n,
            h_n,
            t,
            dt,
        }
    }
}

/// A coupled step: residual and exact tangent at any trial y = [x; d].
pub struct CoupledStep<'a> {
    cp: &'a CoupledProblem,
    hm: &'a HmProblem,
    pf: &'a PhaseFieldProblem,
    x_n: &'a [f64],
    d_n: &'a [f64],
    h_n: &'a [[f64; 4]],
    t: f64,
    dt: f64,
}

impl NonlinearProblem for CoupledStep<'_> {
    fn pattern(&self) -> &SparsePattern {
        &self.cp.pattern
    }

    fn group_names(&self) -> &'static [&'static str] {
        if self.hm.is_two_phase() {
            &["u", "pw", "pg", "d"]
        } else if self.hm.has_flow() {
            &["u", "pw", "d"]
        } else {
            &["u", "d"]
        }
    }

    fn prepare(&self, y: &mut [f64]) {
        let (x, d) = y.split_at_mut(self.cp.n_x);
        self.hm.step(self.x_n, self.d_n, self.t, self.dt).prepare(x);
        for &n in self.pf.damaged_nodes() {
            d[n] = 1.0;
        }
    }

    fn assemble(&self, y: &[f64], sys: &mut SparseSystem) -> Vec<GroupNorm> {
        let cp = self.cp;
        let (x, d) = y.split_at(cp.n_x);
        let hm = self.hm;
        let step = hm.step(self.x_n, d, self.t, self.dt).with_start_damage(self.d_n);
        let mut hs = cp.hm_sys.borrow_mut();
        let mut norms = step.assemble(x, &mut hs);
        sys.clear();
        for (&slot, v) in cp.hm_slots.iter().zip(&hs.values) {
            sys.values[slot] = *v;
        }
        sys.rhs[..cp.n_x].copy_from_slice(&hs.rhs);
        sys.scale[..cp.n_x].copy_from_slice(&hs.scale);
        drop(hs);
        let nx_e = hm.element_dofs(0).len();
        let nf = nx_e / 4;
        let ne = nx_e + 4;
        let viscous = self.pf.viscous_rate(Some((self.dt, self.d_n)));
        let (mut xe, mut xne) = ([0.0; MAX_LOCAL], [0.0; MAX_LOCAL]);
        let mut kd = [0.0; 4 * MAX_LOCAL];
        let mut k = [0.0; MAX_LOCAL * MAX_LOCAL];
        let (mut r, mut rref) = ([0.0; MAX_LOCAL], [0.0; MAX_LOCAL]);
        for (e, nodes) in hm.setup.mesh.elems().iter().enumerate() {
            let dofs = &cp.elem_dofs[e * ne..(e + 1) * ne];
            for i in 0..nx_e {
                xe[i] = x[dofs[i]];
                xne[i] = self.x_n[dofs[i]];
            }
            let de = nodes.map(|n| d[n]);
            let g = &hm.geometry.elems[e];
            let inp = hm.element_input(e, self.dt);
            if hm.is_two_phase() {
                two_phase_damage_columns(g, &inp, &hm.setup.two_phase, &xe[..nx_e], &xne[..nx_e], &de, &mut kd);
            } else {
                hm_damage_columns(g, &inp, nf, &xe[..nx_e], &xne[..nx_e], &de, &mut kd);
            }
            let v = viscous.map(|(rate, d_n)| (rate, nodes.map(|n| d_n[n])));
            let pe = phase_field_element(self.pf, g, &inp, nf, &xe[..nx_e], &de, &self.h_n[e], v);
            k[..ne * ne].fill(0.0);
            r[..ne].fill(0.0);
            rref[..ne].fill(0.0);
            for i in 0..nx_e {
                if cp.constrained[dofs[i]] {
                    continue;
                }
                for b in 0..4 {
                    k[i * ne + nx_e + b] = kd[i * 4 + b];
                }
            }
            for a in 0..4 {
                let row = nx_e + a;
                k[row * ne..row * ne + nx_e].copy_from_slice(&pe.k_dx[a * nx_e..(a + 1) * nx_e]);
                k[row * ne + nx_e..(row + 1) * ne].copy_from_slice(&pe.k_dd[a * 4..(a + 1) * 4]);
                r[row] = -pe.r[a];
                rref[row] = pe.scale[a];
            }
            sys.add_element(&cp.pattern, e, dofs, &k[..ne * ne], &r[..ne], &rref[..ne]);
        }
        for &n in self.pf.damaged_nodes() {
            sys.constrain_row(&cp.pattern, cp.n_x + n, 0.0);
        }
        let mut pf_norm = GroupNorm::default();
        for (rv, sv) in sys.rhs[cp.n_x..].iter().zip(&sys.scale[cp.n_x..]) {
            pf_norm.residual += rv * rv;
            pf_norm.scale += sv * sv;
        }
        pf_norm.residual = pf_norm.residual.sqrt();
        pf_norm.scale = pf_norm.scale.sqrt();
        norms.push(pf_norm);
        norms
    }

    /// The HM part as [`HmStep`] limits it; a correction of d is cut where it would leave
    /// [0, 1] (the degradation g(d) = (1 − d)² turns back beyond 1). A converged phase
    /// field lies inside by the discrete maximum principle, so this only shapes the path.
    fn limit_correction(&self, y: &[f64], dy: &mut [f64]) {
        let n_x = self.cp.n_x;
        let (x, d) = y.split_at(n_x);
        let (dx, dd) = dy.split_at_mut(n_x);
        self.hm.step(self.x_n, d, self.t, self.dt).limit_correction(x, dx);
        for (v, dv) in d.iter().zip(dd.iter_mut()) {
            *dv = (v + *dv).clamp(0.0, 1.0) - v;
        }
    }

    fn inadmissible(&self, y: &[f64]) -> Option<String> {
        let (x, d) = y.split_at(self.cp.n_x);
        self.hm.step(self.x_n, d, self.t, self.dt).inadmissible(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::elasticity::{Elastic, Sym2};
    use crate::mesh::Mesh;
    use crate::model::boundary::{Boundaries, FlowBc, MechanicalBc, SideBc};
    use crate::model::hm::{Flow, HmSetup};
    use crate::model::kernel::{Hydraulics, PoroMaterial};
    use crate::model::phase_field::{Criterion, PhaseFieldSetup, RankineStress, ReactionMass};
    use crate::model::two_phase::SaturationStorage;

    /// The assembled coupled tangent is the derivative of the assembled residual: central
    /// differences of −rhs in every unknown of a 3 × 2 mesh with a cracking band, for
    /// water flow under both criteria (rows of imposed values excluded).
    #[test]
    fn the_coupled_tangent_is_the_derivative_of_the_coupled_residual() {
        let mesh = Mesh::uniform(3e-3, 2e-3, 3, 2);
        let drained = SideBc::new(MechanicalBc::Symmetry, FlowBc::Pressure(0.0));
        let mat = PoroMaterial::with_water(Elastic::from_young_poisson(307e6, 0.4), 0.044, 3.4e-21);
        let mut setup = HmSetup::uniform(mesh, Flow::Water, mat, Sym2::new(-1e6, -2e6, 0.0), bounded(drained));
        setup.hydraulics = Hydraulics::DEFAULT;
        assert_tangent_is_exact(&HmProblem::new(setup), 1e5, "water");
    }

    /// The same for two-phase flow (water and gas), with both storage forms: the two-phase
    /// element's d columns ([`super::super::two_phase_coupling`]) in the assembled system.
    #[test]
    fn the_two_phase_coupled_tangent_is_the_derivative_of_the_coupled_residual() {
        for storage in [SaturationStorage::Conservative, SaturationStorage::ChainRule] {
            let mesh = Mesh::uniform(3e-3, 2e-3, 3, 2);
            let sealed = SideBc::new(MechanicalBc::Symmetry, FlowBc::NoFlow);
            let mat = PoroMaterial {
                entry_value: 0.3e6,
                ..PoroMaterial::with_water(Elastic::from_young_poisson(307e6, 0.4), 0.044, 3.4e-21)
            };
            let mut setup = HmSetup::uniform(mesh, Flow::TwoPhase, mat, Sym2::new(-1e6, -2e6, 0.0), bounded(sealed));
            setup.hydraulics = Hydraulics::DEFAULT;
            setup.initial_gas_pressure = 1.3e6;
            setup.two_phase.storage = storage;
            assert_tangent_is_exact(&HmProblem::new(setup), 1e6, &format!("two-phase, {storage:?}"));
        }
    }

    /// Sides of the test mesh: `left` as given, symmetry below, free and sealed elsewhere.
    fn bounded(left: SideBc) -> Boundaries {
        let free = SideBc::new(MechanicalBc::Free, FlowBc::NoFlow);
        Boundaries {
            left,
            right: free,
            bottom: SideBc::new(MechanicalBc::Symmetry, FlowBc::NoFlow),
            top: free,
            points: vec![],
        }
    }

    /// Central differences of the coupled residual of `hm` against its assembled tangent,
    /// under both criteria, at a perturbed state from pressures `p0` (and the setup's gas
    /// pressure) with a cracking band and a history active on some points only.
    fn assert_tangent_is_exact(hm: &HmProblem, p0: f64, what: &str) {
        let mesh = &hm.setup.mesh;
        let cp = CoupledProblem::new(hm);
        let nf = hm.element_dofs(0).len() / 4;
        for criterion in [
            Criterion::Griffith { gc: 50.0 },
            Criterion::Rankine {
                sigma_cr: 0.5e6,
                zeta: 1.0,
                stress: RankineStress::Degraded,
            },
        ] {
            let pf = PhaseFieldProblem::new(
                mesh,
                PhaseFieldSetup {
                    length: 1e-3,
                    criterion,
                    initial_damage: vec![],
                    mass: ReactionMass::Lumped,
                    viscosity: 0.0,
                },
            )
            .unwrap();
            let n_x = cp.n_x();
            let nodes = mesh.n_nodes();
            let x_n = hm.initial_state(p0);
            let d_n: Vec<f64> = (0..nodes).map(|n| 0.05 * (n % 4) as f64).collect();
            // A history below the forces on some points and above on others.
            let h_n: Vec<[f64; 4]> = (0..mesh.n_elems())
                .map(|e| [0.0, 1e9, 0.0, 1e9].map(|v| v * (e % 2) as f64))
                .collect();
            let step = cp.step(hm, &pf, &x_n, &d_n, &h_n, 10.0, 10.0);
            let mut y: Vec<f64> = x_n.iter().chain(&d_n).copied().collect();
            let is_pressure = |i: usize| nf > 2 && i % nf >= 2;
            for (i, v) in y.iter_mut().enumerate().take(n_x) {
                let s = (i as f64 * 0.77).sin();
                *v += if is_pressure(i) { 3e5 * s } else { 4e-5 * s + 2e-5 };
            }
            for (n, v) in y[n_x..].iter_mut().enumerate() {
                *v = (0.3 + 0.6 * ((n as f64) * 1.3).sin().abs()).min(0.97);
            }
            step.prepare(&mut y);
            let mut sys = SparseSystem::new(&cp.pattern);
            step.assemble(&y, &mut sys);
            let tangent = sys.clone();
            let rows: Vec<usize> = (0..n_x + nodes).filter(|&i| i >= n_x || !cp.constrained[i]).collect();
            let (mut sp, mut sm) = (SparseSystem::new(&cp.pattern), SparseSystem::new(&cp.pattern));
            let mut col = vec![0.0; n_x + nodes];
            for j in 0..n_x + nodes {
                if j < n_x && cp.constrained[j] {
                    continue;
                }
                let h = if j >= n_x {
                    1e-7
                } else if is_pressure(j) {
                    1.0
                } else {
                    // Small beside displacements of 6e-5 m, large enough that the round-off
                    // of residuals of order 40 stays below 1e-6 of the rows.
                    1e-9
                };
                let (mut yp, mut ym) = (y.clone(), y.clone());
                yp[j] += h;
                ym[j] -= h;
                step.assemble(&yp, &mut sp);
                step.assemble(&ym, &mut sm);
                let mut unit = vec![0.0; n_x + nodes];
                unit[j] = 1.0;
                tangent.mul(&cp.pattern, &unit, &mut col);
                for &i in &rows {
                    // rhs = −R.
                    let fd = -(sp.rhs[i] - sm.rhs[i]) / (2.0 * h);
                    let row_max = (0..n_x + nodes)
                        .filter_map(|c| cp.pattern.slot(i, c))
                        .map(|s| tangent.values[s].abs())
                        .fold(0.0, f64::max);
                    assert!(
                        (fd - col[i]).abs() <= 1e-6 * row_max,
                        "{what}, {criterion:?}: K[{i}][{j}] = {} vs fd {fd} (row max {row_max})",
                        col[i]
                    );
                }
            }
        }
    }
}
