//! The phase-field half of the staggered scheme: the crack driving force at each Gauss
//! point (Eqs. 40, 49), and the linear phase-field equation (Eqs. 38, 67)
//! ∫ φ (1 + H) d + l² ∇φ·∇d = ∫ φ H for a given history field H.
//!
//! The discrete maximum principle makes 0 ≤ d ≤ 1 hold by construction (and it is
//! checked after every solve): the reaction term ∫ φ (1 + H) d is row-sum lumped by
//! default, and positive off-diagonal entries of an element's diffusion matrix — which
//! Q4 elements of aspect ratio above √2 have, as in the graded parts of a tensor-product
//! mesh — are moved onto the diagonal (discrete upwinding), keeping row sums. The matrix
//! is then an M-matrix, so H ≥ 0 gives d ≥ 0 and 1 − d ≥ 0. Square elements, where the
//! cracks run, are left unchanged.

use crate::fem::ElementGeometry;
use crate::fem::{DofMap, Field, MeshGeometry, SparsePattern, SparseSystem};
use crate::linsolve::{DirectSolver, SolveError};
use crate::material::elasticity::Elastic;
use crate::material::elasticity::Sym2;
use crate::material::split::{
    degradation, degradation_derivative, degraded_part, griffith_driving_force, heaviside, rankine_driving_force,
    spectral_split, split_stress, stress_zz_gradient, tensile_part_2d, EnergySplit,
};
use crate::mesh::{Mesh, MeshError, Rect};
use crate::model::hm::HmProblem;
use nalgebra::{Matrix3, Vector3};
use std::fmt;

/// Which principal stresses the Rankine criterion looks at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RankineStress {
    /// σ̃ = C : ε̃, the undamaged effective stress (default, as in Miehe et al. 2015).
    Undegraded,
    /// The degraded effective stress σ'(ε̃, d) of Eq. 28.
    Degraded,
}

/// Crack driving force.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Criterion {
    /// GFC, Eq. 40: 2ψ⁺(ε̃)/(Gc/l).
    Griffith { gc: f64 },
    /// RFC, Eq. 49: ζ⟨Σ_a (⟨σ_a⟩₊/σ_cr)² − 1⟩₊ over the three principal stresses.
    Rankine {
        sigma_cr: f64,
        zeta: f64,
        stress: RankineStress,
    },
}

/// A driving force at a Gauss point with its derivatives with respect to the modified
/// strain (Voigt, engineering shear) and to the phase field there (which only the
/// degraded Rankine variant depends on): the monolithic tangent's path from u to H.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceGradient {
    pub value: f64,
    pub d_eps: Vector3<f64>,
    pub d_d: f64,
}

impl Criterion {
    /// The driving force of [`PhaseFieldProblem::driving_force`] at one Gauss point, with
    /// its gradient: ∂ψ⁺/∂ε = σ⁺ (Eq. 40); for Eq. 49, ∂Σ⟨σ_a⟩₊²/∂σ = 2 Σ⟨σ_a⟩₊ n_a⊗n_a
    /// chained with ∂σ/∂ε (and ∂σ/∂g g'(d) for the degraded stress).
    pub fn gradient(
        &self,
        split: EnergySplit,
        elastic: &Elastic,
        k: f64,
        l: f64,
        eps: &Vector3<f64>,
        dq: f64,
    ) -> ForceGradient {
        let (lam, mu) = (elastic.lambda, elastic.mu);
        match *self {
            Criterion::Griffith { gc } => {
                let (psi, sig) = match split {
                    EnergySplit::Spectral => {
                        let sp = spectral_split(lam, mu, eps);
                        (sp.psi_pos, sp.stress_pos)
                    }
                    EnergySplit::Isotropic => {
                        let s = elastic.plane_strain_matrix() * eps;
                        (0.5 * eps.dot(&s), s)
                    }
                };
                ForceGradient {
                    value: griffith_driving_force(psi, gc, l),
                    d_eps: sig * (2.0 * l / gc),
                    d_d: 0.0,
                }
            }
            Criterion::Rankine { sigma_cr, zeta, stress } => {
                let (sig, szz, dsig, dszz, dsig_dd, dszz_dd) = match stress {
                    RankineStress::Undegraded => {
                        let s = elastic.stress(&Sym2::from_strain_voigt(eps));
                        let zz = Vector3::new(lam, lam, 0.0);
                        let dmat = elastic.plane_strain_matrix();
                        (s.s.stress_voigt(), s.zz, dmat, zz, Vector3::zeros(), 0.0)
                    }
                    RankineStress::Degraded => {
                        let g = degradation(dq, k);
                        let s = split_stress(split, lam, mu, eps, g, true);
                        let (pos, pos_zz) = degraded_part(split, lam, mu, eps);
                        let dg = degradation_derivative(dq, k);
                        let zz = stress_zz_gradient(split, lam, eps, g);
                        (s.stress, s.stress_zz, s.tangent, zz, pos * dg, pos_zz * dg)
                    }
                };
                let value = rankine_driving_force(&sig, szz, sigma_cr, zeta);
                let t = tensile_part_2d(&sig);
                let sum: f64 = {
                    let ([s1, s2], _) = crate::material::split::principal_2d(&sig);
                    [s1, s2, szz].iter().map(|&v| (v.max(0.0) / sigma_cr).powi(2)).sum()
                };
                let c = zeta * heaviside(sum - 1.0) / (sigma_cr * sigma_cr);
                // ∂(Σ⟨σ_a⟩₊²)/∂σ_voigt (the shear appears twice in the tensor) and /∂σ_zz.
                let df = Vector3::new(2.0 * t[0], 2.0 * t[1], 4.0 * t[2]) * c;
                let df_zz = 2.0 * szz.max(0.0) * c;
                let dsig_t: Matrix3<f64> = dsig.transpose();
                ForceGradient {
                    value,
                    d_eps: dsig_t * df + dszz * df_zz,
                    d_d: df.dot(&dsig_dd) + df_zz * dszz_dd,
                }
            }
        }
    }
}

/// Treatment of the reaction term ∫ φ (1 + H) d.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReactionMass {
    /// Row-sum lumped: discrete maximum principle, d ∈ [0, 1] by construction.
    Lumped,
    Consistent,
}

#[derive(Clone, Debug, PartialEq)]
pub struct PhaseFieldSetup {
    /// Regularisation length l, m.
    pub length: f64,
    pub criterion: Criterion,
    /// Rectangles held at d = 1 (pre-existing cracks).
    pub initial_damage: Vec<Rect>,
    pub mass: ReactionMass,
    /// Viscosity η of the phase-field equation, s: (1 − d)H − (d − l²∇²d) = η ḋ.
    /// 0 (the default) is the paper's rate-independent Eq. 38; a small η spreads an
    /// unstable crack jump over a time of order η, which the staggered iteration can
    /// follow step by step (Miehe et al. 2010 use the same regularisation).
    pub viscosity: f64,
}

/// What one phase-field solve depends on besides the mesh.
#[derive(Clone, Copy, Debug)]
pub struct PhaseFieldInput<'a> {
    /// History H per element and Gauss point.
    pub history: &'a [[f64; 4]],
    /// (Δt, d at the start of the step), for the viscous term; ignored when η = 0.
    pub previous: Option<(f64, &'a [f64])>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum PhaseFieldError {
    Solve(SolveError),
    /// The solved d left [0, 1] beyond round-off.
    OutOfBounds {
        node: usize,
        value: f64,
    },
}

impl fmt::Display for PhaseFieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PhaseFieldError::Solve(e) => write!(f, "phase-field solve: {e}"),
            PhaseFieldError::OutOfBounds { node, value } => {
                write!(f, "phase field d = {value:.6e} at node {node} is outside [0, 1]")
            }
        }
    }
}

impl std::error::Error for PhaseFieldError {}

/// Round-off allowed outside [0, 1] before a solve counts as out of bounds.
const BOUND_TOL: f64 = 1e-9;

/// Assembled-once structures of the phase-field equation.
pub struct PhaseFieldProblem {
    pub setup: PhaseFieldSetup,
    pub pattern: SparsePattern,
    /// Nodes held at d = 1, sorted.
    damaged: Vec<usize>,
}

impl PhaseFieldProblem {
    pub fn new(mesh: &Mesh, setup: PhaseFieldSetup) -> Result<Self, MeshError> {
        let dofs = DofMap::new(mesh.n_nodes(), &[Field::D]);
        let pattern = SparsePattern::new(dofs.n_dofs(), mesh.elems().iter().map(|e| e.as_slice()));
        let mut damaged = Vec::new();
        for r in &setup.initial_damage {
            damaged.extend(mesh.nodes_in(r)?);
        }
        damaged.sort_unstable();
        damaged.dedup();
        Ok(Self {
            setup,
            pattern,
            damaged,
        })
    }

    /// Initial phase field: 1 on the initial-damage nodes, 0 elsewhere.
    pub fn initial_field(&self, n_nodes: usize) -> Vec<f64> {
        let mut d = vec![0.0; n_nodes];
        for &n in &self.damaged {
            d[n] = 1.0;
        }
        d
    }

    /// Driving force at every Gauss point for displacement state `x` and nodal phase
    /// field `d` (which only the degraded Rankine variant uses).
    pub fn driving_force(&self, hm: &HmProblem, x: &[f64], d: &[f64], out: &mut [[f64; 4]]) {
        let l = self.setup.length;
        let (k, split) = (hm.setup.degradation_k, hm.setup.split);
        let elems = hm.setup.mesh.elems();
        hm.for_each_gauss_point(x, |e, q, eps: &Vector3<f64>, m| {
            let (lam, mu) = (m.elastic.lambda, m.elastic.mu);
            out[e][q] = match self.setup.criterion {
                Criterion::Griffith { gc } => {
                    griffith_driving_force(split_stress(split, lam, mu, eps, 1.0, false).psi_pos, gc, l)
                }
                Criterion::Rankine {
                    sigma_cr,
                    zeta,
                    stress: RankineStress::Undegraded,
                } => {
                    let s = m.elastic.stress(&Sym2::from_strain_voigt(eps));
                    rankine_driving_force(&s.s.stress_voigt(), s.zz, sigma_cr, zeta)
                }
                Criterion::Rankine {
                    sigma_cr,
                    zeta,
                    stress: RankineStress::Degraded,
                } => {
                    let n = &hm.geometry.elems[e].n[q];
                    let dq: f64 = (0..4).map(|a| n[a] * d[elems[e][a]]).sum();
                    let s = split_stress(split, lam, mu, eps, degradation(dq, k), false);
                    rankine_driving_force(&s.stress, s.stress_zz, sigma_cr, zeta)
                }
            };
        });
    }

    /// Element matrix `k` and right-hand side `f` of Eq. 67 for the history `h` at the
    /// element's Gauss points and, with a viscosity, the lumped viscous term for
    /// (η/Δt, the start field at the element's nodes). The reaction is lumped or
    /// consistent as set up, and the diffusion matrix upwinded (module docs).
    pub(crate) fn element_system(
        &self,
        g: &ElementGeometry,
        h: &[f64; 4],
        viscous: Option<(f64, [f64; 4])>,
        k: &mut [f64; 16],
        f: &mut [f64; 4],
    ) {
        let l2 = self.setup.length * self.setup.length;
        let mut kd = [0.0; 16];
        k.fill(0.0);
        f.fill(0.0);
        for q in 0..4 {
            let (w, n, dn, h) = (g.wdet[q], &g.n[q], &g.grad[q], h[q]);
            for a in 0..4 {
                f[a] += w * n[a] * h;
                if let Some((rate, d_n)) = viscous {
                    k[a * 4 + a] += w * rate * n[a];
                    f[a] += w * rate * n[a] * d_n[a];
                }
                for b in 0..4 {
                    let reaction = w * (1.0 + h) * n[a] * n[b];
                    match self.setup.mass {
                        ReactionMass::Lumped => k[a * 4 + a] += reaction,
                        ReactionMass::Consistent => k[a * 4 + b] += reaction,
                    }
                    kd[a * 4 + b] += w * l2 * (dn[a][0] * dn[b][0] + dn[a][1] * dn[b][1]);
                }
            }
        }
        // Discrete upwinding of the diffusion matrix (see the module docs).
        for a in 0..4 {
            for b in a + 1..4 {
                let kab = kd[a * 4 + b];
                if kab > 0.0 {
                    kd[a * 4 + b] = 0.0;
                    kd[b * 4 + a] = 0.0;
                    kd[a * 4 + a] += kab;
                    kd[b * 4 + b] += kab;
                }
            }
        }
        for (ki, di) in k.iter_mut().zip(&kd) {
            *ki += di;
        }
    }

    /// The viscous term's rate η/Δt and start field, when there is one.
    pub(crate) fn viscous_rate<'a>(&self, previous: Option<(f64, &'a [f64])>) -> Option<(f64, &'a [f64])> {
        match previous {
            Some((dt, d_n)) if self.setup.viscosity > 0.0 => Some((self.setup.viscosity / dt, d_n)),
            _ => None,
        }
    }

    /// Nodes held at d = 1, sorted.
    pub fn damaged_nodes(&self) -> &[usize] {
        &self.damaged
    }

    /// Solves Eq. 67 for d given the history field H (per element and Gauss point) and,
    /// with a viscosity, the viscous term (η/Δt) ∫ φ (d − dₙ), lumped (so the maximum
    /// principle still holds).
    pub fn solve(
        &self,
        geometry: &MeshGeometry,
        mesh: &Mesh,
        input: PhaseFieldInput,
        solver: &mut DirectSolver,
        sys: &mut SparseSystem,
        d: &mut [f64],
    ) -> Result<(), PhaseFieldError> {
        let PhaseFieldInput { history, previous } = input;
        let viscous = self.viscous_rate(previous);
        sys.clear();
        let mut k = [0.0; 16];
        let mut r = [0.0; 4];
        for (e, nodes) in mesh.elems().iter().enumerate() {
            let v = viscous.map(|(rate, d_n)| (rate, nodes.map(|n| d_n[n])));
            self.element_system(&geometry.elems[e], &history[e], v, &mut k, &mut r);
            sys.add_element(&self.pattern, e, nodes, &k, &r, &r);
        }
        for &n in &self.damaged {
            sys.constrain_symmetric(&self.pattern, n, 1.0);
        }
        solver.solve(&self.pattern, sys, d).map_err(PhaseFieldError::Solve)?;
        for (node, v) in d.iter_mut().enumerate() {
            if !(-BOUND_TOL..=1.0 + BOUND_TOL).contains(v) {
                return Err(PhaseFieldError::OutOfBounds { node, value: *v });
            }
            // Round-off only (within BOUND_TOL).
            *v = v.clamp(0.0, 1.0);
        }
        Ok(())
    }
}
