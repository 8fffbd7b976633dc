//! Sparse direct solves: faer's Cholesky and LDLᵀ, and the multifrontal LU of
//! [`multifrontal`] (faer's own sparse LU orders columns by COLAMD only, 5× slower on the
//! HM Jacobian). The symbolic factorisation (ordering and elimination structure) depends
//! only on the pattern, so it is computed once per pattern and reused by every numeric
//! factorisation; each solve is checked for a finite, small residual because faer
//! reports no error for a zero numeric pivot and a small pivot goes unnoticed.

use crate::fem::{SparsePattern, SparseSystem};
use faer::linalg::solvers::Solve;
pub mod compare;
mod kept;
pub mod multifrontal;

use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::SparseColMatRef;
use faer::{ColMut, Side};
use kept::KeptSolver;
use multifrontal::{MultifrontalError, MultifrontalLu};
use std::fmt;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

/// Seconds spent in each phase, and how often each ran.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolveStats {
    pub symbolic_s: f64,
    pub numeric_s: f64,
    pub solve_s: f64,
    pub n_symbolic: usize,
    pub n_numeric: usize,
    /// Solves with a factorisation of an earlier matrix (`solve_reusing`, or a kept
    /// preconditioner of `QuasiDefinite`).
    pub n_reused: usize,
    /// GMRES iterations (`QuasiDefinite`).
    pub krylov_iterations: usize,
    /// `QuasiDefinite` solves by a fresh LU (GMRES did not converge with the LDLᵀ).
    pub n_fallback: usize,
}

#[derive(Clone, Debug, PartialEq)]
pub enum SolveError {
    Factorisation(String),
    /// The solution has non-finite entries or does not satisfy the system.
    BadSolution {
        relative_residual: f64,
    },
    /// The LU delayed more pivots than the solver allows (`DirectSolver::set_max_delayed`).
    Delayed {
        delayed: usize,
        limit: usize,
    },
}

impl fmt::Display for SolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolveError::Factorisation(m) => write!(f, "sparse factorisation failed: {m}"),
            SolveError::BadSolution { relative_residual } => {
                write!(
                    f,
                    "linear solve is singular or ill-conditioned (relative residual {relative_residual:.3e})"
                )
            }
            SolveError::Delayed { delayed, limit } => {
                write!(f, "the LU delayed {delayed} pivots, more than the {limit} allowed")
            }
        }
    }
}

impl std::error::Error for SolveError {}

/// Which factorisation a solver uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// General sparse LU with threshold partial pivoting (the coupled HM system):
    /// [`multifrontal::MultifrontalLu`].
    Lu,
    /// Sparse Cholesky for symmetric positive definite systems (the phase field).
    Cholesky,
    /// GMRES preconditioned by the LDLᵀ factorisation of the symmetric part of S A, where
    /// S changes the sign of chosen rows (see [`DirectSolver::quasi_definite`]); the
    /// factorisation is kept for later matrices while GMRES converges quickly with it.
    QuasiDefinite,
}

enum Symbolic {
    /// The multifrontal LU keeps its numeric storage between factorisations, so repeated
    /// factorisations of one pattern do not reallocate (and page-fault) every time.
    Lu(Box<MultifrontalLu>),
    Llt(SymbolicLlt<usize>),
}

/// A direct solver bound to whatever pattern it last saw.
pub struct DirectSolver {
    method: Method,
    symbolic: Option<(u64, Symbolic)>,
    pub stats: SolveStats,
    residual: Vec<f64>,
    row_scale: Vec<f64>,
    col_scale: Vec<f64>,
    scaled: Vec<f64>,
    scaled_rhs: Vec<f64>,
    /// Work vectors of the LU's iterative refinement.
    refine_b: Vec<f64>,
    refine_r: Vec<f64>,
    /// Whether `symbolic` holds a valid LU of the last factorised matrix (with its scales).
    has_factor: bool,
    /// The solver of `Method::QuasiDefinite`.
    kept: Option<Box<KeptSolver>>,
    /// Delayed pivots an LU may have before its solve is refused (`set_max_delayed`).
    max_delayed: Option<usize>,
    /// Rows equilibrated together (`set_row_groups`), or empty.
    row_group: Vec<usize>,
    group_max: Vec<f64>,
}

/// The group of a row equilibrated on its own.
pub const NO_GROUP: usize = usize::MAX;

/// Largest accepted ‖A x − b‖ / ‖b‖.
const MAX_RELATIVE_RESIDUAL: f64 = 1e-6;

impl DirectSolver {
    pub fn new(method: Method) -> Self {
        Self {
            method,
            symbolic: None,
            stats: SolveStats::default(),
            residual: Vec::new(),
            row_scale: Vec::new(),
            col_scale: Vec::new(),
            scaled: Vec::new(),
            scaled_rhs: Vec::new(),
            refine_b: Vec::new(),
            refine_r: Vec::new(),
            has_factor: false,
            kept: None,
            row_group: Vec::new(),
            group_max: Vec::new(),
            max_delayed: None,
        }
    }

    /// Refuses the solve of an LU that delays more than `limit` pivots (a pivot delayed
    /// twice counts twice) with [`SolveError::Delayed`]. Such a factorisation is a sign of
    /// a Jacobian far from any solution, and costs many times a regular one: on the paper
    /// mesh's coupled (u, p, d) Jacobian, 3–10 s against 0.5 s.
    pub fn set_max_delayed(&mut self, limit: Option<usize>) {
        self.max_delayed = limit;
    }

    /// Rows with the same `group[i]` (other than [`NO_GROUP`]) are equilibrated together:
    /// row i is multiplied by w_i / max_k∈group (w_k max_j |a_kj|), with w the system's
    /// `row_weight` (1 if empty), which converts the rows to common units. For the two
    /// pressure rows of a two-phase node (largest entries S_w ∇·u and ρ_g S_g ∇·u; w = 1
    /// and 1/ρ_g) separate scales would tilt the LU's threshold pivoting towards the row
    /// with the smaller coupling and delay most pivots.
    pub fn set_row_groups(&mut self, group: Vec<usize>) {
        let n = group
            .iter()
            .filter(|&&g| g != NO_GROUP)
            .map(|&g| g + 1)
            .max()
            .unwrap_or(0);
        self.group_max = vec![0.0; n];
        self.row_group = group;
        self.has_factor = false;
    }

    /// A `QuasiDefinite` solver for matrices A such that S A, with S = diag(`signs`)
    /// (each ±1), is nearly symmetric with a positive definite block (rows +1) and a
    /// negative definite block (rows −1). The symmetric part of such a matrix is
    /// quasi-definite, so its LDLᵀ exists for any ordering without pivoting, at a fraction
    /// of the cost of a pivoting LU; GMRES then removes the difference between A and it.
    pub fn quasi_definite(signs: Vec<f64>) -> Self {
        Self {
            kept: Some(Box::new(KeptSolver::new(signs))),
            ..Self::new(Method::QuasiDefinite)
        }
    }

    /// The relative residual the next solves need: GMRES (`QuasiDefinite`) stops there,
    /// but never asks for less than 1e-2 or more than `kept::KRYLOV_TOL`; direct solves
    /// are exact whatever is asked.
    pub fn set_accuracy(&mut self, relative: f64) {
        if let Some(k) = self.kept.as_mut() {
            k.tol = relative.clamp(kept::KRYLOV_TOL, 1e-2);
        }
    }

    /// Drops every numeric factorisation kept for later solves (the LU that chord steps
    /// reuse, `QuasiDefinite`'s kept preconditioner and its heuristics), keeping the
    /// symbolic factorisation, which depends on the pattern alone. The next solve then
    /// depends only on its own matrix, as the first solve of a run does.
    pub fn forget_factorisation(&mut self) {
        self.has_factor = false;
        if let Some(k) = self.kept.as_mut() {
            k.forget();
        }
    }

    /// Whether `solve_reusing` can run for pattern `p`.
    pub fn has_factor(&self, p: &SparsePattern) -> bool {
        self.has_factor
            && self
                .symbolic
                .as_ref()
                .is_some_and(|(id, s)| *id == p.id() && matches!(s, Symbolic::Lu(_)))
    }

    /// Solves Ã x = b with the LU of the last factorised matrix Ã (and its scales), not of
    /// the matrix in `sys`: a chord step of modified Newton, about as cheap as one
    /// substitution. Only the right-hand side of `sys` is used; the result is checked for
    /// finiteness only, since it does not solve the current matrix.
    pub fn solve_reusing(&mut self, p: &SparsePattern, sys: &SparseSystem, x: &mut [f64]) -> Result<(), SolveError> {
        if !self.has_factor(p) {
            return Err(SolveError::Factorisation("no factorisation to reuse".into()));
        }
        let n = p.n();
        let t = Instant::now();
        let rhs = &mut self.scaled_rhs;
        rhs.clear();
        rhs.extend(sys.rhs.iter().zip(&self.row_scale).map(|(b, r)| b * r));
        if let Some((_, Symbolic::Lu(lu))) = self.symbolic.as_mut() {
            lu.solve_in_place(rhs);
        } else {
            return Err(SolveError::Factorisation("factorisation reuse needs LU".into()));
        }
        for i in 0..n {
            x[i] = self.col_scale[i] * rhs[i];
        }
        self.stats.solve_s += t.elapsed().as_secs_f64();
        self.stats.n_reused += 1;
        if x.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(SolveError::BadSolution {
                relative_residual: f64::INFINITY,
            })
        }
    }

    /// Overwrites v with C (R Ã C)⁻¹ v = (R Ã)⁻¹ v for the last factorised matrix Ã:
    /// the preconditioner of GMRES on R A (with R the kept row scales).
    fn precondition(&mut self, v: &mut [f64]) {
        assert!(self.has_factor, "no LU to precondition with");
        if let Some((_, Symbolic::Lu(lu))) = self.symbolic.as_mut() {
            lu.solve_in_place(v);
        }
        for (vi, c) in v.iter_mut().zip(&self.col_scale) {
            *vi *= c;
        }
    }

    /// Solves A x = b for the assembled system, writing x into `x`.
    ///
    /// LU factorises the equilibrated matrix R A C (rows, then columns scaled to unit
    /// largest entry): displacement and pressure rows differ by many orders of magnitude
    /// in SI units, and pivoting on the raw values loses accuracy. Cholesky keeps the
    /// matrix as it is, since a symmetric matrix must stay symmetric.
    pub fn solve(&mut self, p: &SparsePattern, sys: &SparseSystem, x: &mut [f64]) -> Result<(), SolveError> {
        if let Some(kept) = self.kept.as_mut() {
            return kept.solve(p, sys, x, &mut self.stats);
        }
        let n = p.n();
        if self.symbolic.as_ref().map(|(id, _)| *id) != Some(p.id()) {
            let t = Instant::now();
            let a = sys.matrix(p);
            let factorisation_error = |e: faer::sparse::FaerError| SolveError::Factorisation(format!("{e:?}"));
            let sym = match self.method {
                Method::Lu => Symbolic::Lu(Box::new(
                    MultifrontalLu::new(a.symbolic()).map_err(SolveError::Factorisation)?,
                )),
                Method::Cholesky => {
                    Symbolic::Llt(SymbolicLlt::try_new(a.symbolic(), Side::Lower).map_err(factorisation_error)?)
                }
                Method::QuasiDefinite => unreachable!("solved by the kept solver"),
            };
            self.symbolic = Some((p.id(), sym));
            self.stats.symbolic_s += t.elapsed().as_secs_f64();
            self.stats.n_symbolic += 1;
        }
        let t = Instant::now();
        self.has_factor = false;
        self.equilibrate(p, sys);
        let a = SparseColMatRef::new(p.symbolic().as_ref(), &self.scaled);
        let rhs = &mut self.scaled_rhs;
        rhs.clear();
        rhs.extend(sys.rhs.iter().zip(&self.row_scale).map(|(b, r)| b * r));
        let sym = &mut self.symbolic.as_mut().expect("symbolic factorisation").1;
        match sym {
            Symbolic::Lu(lu) => {
                lu.factorise(a, faer::get_global_parallelism()).map_err(|e| match e {
                    MultifrontalError::Singular { column } => {
                        SolveError::Factorisation(format!("zero pivot (singular matrix) at column {column}"))
                    }
                    MultifrontalError::Pattern => SolveError::Factorisation("matrix of another pattern".into()),
                })?;
                self.stats.numeric_s += t.elapsed().as_secs_f64();
                self.stats.n_numeric += 1;
                if let Some(limit) = self.max_delayed.filter(|&l| lu.counts.delayed > l) {
                    return Err(SolveError::Delayed {
                        delayed: lu.counts.delayed,
                        limit,
                    });
                }
                self.has_factor = true;
                let t = Instant::now();
                self.refine_b.clone_from(rhs);
                lu.solve_in_place(rhs);
                refine(a, lu, &self.refine_b, rhs, &mut self.refine_r);
                self.stats.solve_s += t.elapsed().as_secs_f64();
            }
            Symbolic::Llt(s) => {
                let llt = catch_unwind(AssertUnwindSafe(|| {
                    Llt::try_new_with_symbolic(s.clone(), a, Side::Lower)
                }))
                .map_err(|_| SolveError::Factorisation("Cholesky failed (matrix not positive definite)".into()))?
                .map_err(|e| SolveError::Factorisation(format!("{e:?}")))?;
                self.stats.numeric_s += t.elapsed().as_secs_f64();
                self.stats.n_numeric += 1;
                let t = Instant::now();
                llt.solve_in_place(ColMut::from_slice_mut(rhs));
                self.stats.solve_s += t.elapsed().as_secs_f64();
            }
        }
        for i in 0..n {
            x[i] = self.col_scale[i] * rhs[i];
        }
        let checked = self.check(p, sys, x);
        self.has_factor = checked.is_ok();
        checked
    }

    /// Fills `scaled` with R A C and the scale vectors (identity for Cholesky).
    fn equilibrate(&mut self, p: &SparsePattern, sys: &SparseSystem) {
        let n = p.n();
        let (cp, ri) = (p.symbolic().col_ptr(), p.symbolic().row_idx());
        self.row_scale.clear();
        self.col_scale.clear();
        self.scaled.clear();
        if self.method == Method::Cholesky {
            self.row_scale.resize(n, 1.0);
            self.col_scale.resize(n, 1.0);
            self.scaled.extend_from_slice(&sys.values);
            return;
        }
        self.row_scale.resize(n, 0.0);
        for c in 0..n {
            for k in cp[c]..cp[c + 1] {
                let r = &mut self.row_scale[ri[k]];
                *r = r.max(sys.values[k].abs());
            }
        }
        if !self.row_group.is_empty() {
            let weight = |i: usize| sys.row_weight.get(i).copied().unwrap_or(1.0);
            self.group_max.fill(0.0);
            for (i, (r, &g)) in self.row_scale.iter().zip(&self.row_group).enumerate() {
                if g != NO_GROUP {
                    self.group_max[g] = self.group_max[g].max(weight(i) * r);
                }
            }
            for (i, (r, &g)) in self.row_scale.iter_mut().zip(&self.row_group).enumerate() {
                if g != NO_GROUP && self.group_max[g] > 0.0 {
                    *r = self.group_max[g] / weight(i);
                }
            }
        }
        for r in &mut self.row_scale {
            *r = if *r > 0.0 { 1.0 / *r } else { 1.0 };
        }
        self.col_scale.resize(n, 0.0);
        for c in 0..n {
            let m = (cp[c]..cp[c + 1])
                .map(|k| (sys.values[k] * self.row_scale[ri[k]]).abs())
                .fold(0.0, f64::max);
            self.col_scale[c] = if m > 0.0 { 1.0 / m } else { 1.0 };
        }
        for c in 0..n {
            for k in cp[c]..cp[c + 1] {
                self.scaled
                    .push(self.row_scale[ri[k]] * sys.values[k] * self.col_scale[c]);
            }
        }
    }

    /// Accepts x when it is finite and ‖R (A x − b)‖ ≤ tol ‖R b‖ (the equilibrated system).
    fn check(&mut self, p: &SparsePattern, sys: &SparseSystem, x: &[f64]) -> Result<(), SolveError> {
        if !x.iter().all(|v| v.is_finite()) {
            return Err(SolveError::BadSolution {
                relative_residual: f64::INFINITY,
            });
        }
        let bnorm = sys
            .rhs
            .iter()
            .zip(&self.row_scale)
            .map(|(b, r)| (b * r).powi(2))
            .sum::<f64>()
            .sqrt();
        if bnorm == 0.0 {
            return Ok(());
        }
        self.residual.resize(x.len(), 0.0);
        sys.mul(p, x, &mut self.residual);
        let rel = self
            .residual
            .iter()
            .zip(&sys.rhs)
            .zip(&self.row_scale)
            .map(|((ax, b), r)| ((ax - b) * r).powi(2))
            .sum::<f64>()
            .sqrt()
            / bnorm;
        if rel.is_finite() && rel <= MAX_RELATIVE_RESIDUAL {
            Ok(())
        } else {
            Err(SolveError::BadSolution { relative_residual: rel })
        }
    }
}

/// Steps of iterative refinement after an LU solve, at most.
const LU_REFINEMENT_STEPS: usize = 2;

/// Iterative refinement of an LU solution `x` of A x = b: x += A⁻¹ (b − A x) while that
/// shrinks the residual. Threshold pivoting (and the delayed pivots of a cracked Jacobian
/// with the nearly empty gas rows of a water-filled matrix) can leave a relative residual
/// of 1e-7 in a single solve, which a Newton iteration with rtol 1e-8 then cannot get
/// below; one or two refinement steps restore the working precision.
fn refine(a: SparseColMatRef<'_, usize, f64>, lu: &mut MultifrontalLu, b: &[f64], x: &mut [f64], r: &mut Vec<f64>) {
    let inf = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let b_norm = inf(b);
    let mut last = f64::INFINITY;
    for _ in 0..LU_REFINEMENT_STEPS {
        r.clear();
        r.extend_from_slice(b);
        let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
        for j in 0..x.len() {
            for k in cp[j]..cp[j + 1] {
                r[ri[k]] -= v[k] * x[j];
            }
        }
        let norm = inf(r);
        if norm <= 1e-15 * b_norm || norm >= 0.5 * last {
            return;
        }
        last = norm;
        lu.solve_in_place(r);
        for (xi, ri) in x.iter_mut().zip(r.iter()) {
            *xi += ri;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn laplacian(n: usize) -> (SparsePattern, SparseSystem) {
        let els: Vec<Vec<usize>> = (0..n - 1).map(|i| vec![i, i + 1]).collect();
        let p = SparsePattern::new(n, els.iter().map(|v| v.as_slice()));
        let mut s = SparseSystem::new(&p);
        for (e, d) in els.iter().enumerate() {
            s.add_element(&p, e, d, &[1.0, -1.0, -1.0, 1.0], &[0.5, 0.5], &[0.5, 0.5]);
        }
        s.constrain_row(&p, 0, 0.0);
        (p, s)
    }

    #[test]
    fn symbolic_reused_and_solution_checked() {
        for method in [Method::Lu, Method::Cholesky] {
            let (p, mut s) = laplacian(50);
            if method == Method::Cholesky {
                // Symmetric elimination of the constrained dof for Cholesky.
                let k = p.slot(1, 0).unwrap();
                s.values[k] = 0.0;
            }
            let mut solver = DirectSolver::new(method);
            let mut x = vec![0.0; 50];
            solver.solve(&p, &s, &mut x).unwrap();
            solver.solve(&p, &s, &mut x).unwrap();
            assert_eq!(solver.stats.n_symbolic, 1);
            assert_eq!(solver.stats.n_numeric, 2);
            // Chain pinned at 0: each spring carries the load beyond it (1 per node, ½ at the end).
            assert!(x[0].abs() < 1e-12);
            for i in 0..49 {
                let beyond = (48 - i) as f64 + 0.5;
                assert!((x[i + 1] - x[i] - beyond).abs() < 1e-9, "{method:?} spring {i}");
            }
            assert!(x.iter().all(|v| v.is_finite()));
        }
    }

    /// A u–p-like system (9-point grid, interleaved fields, tiny diagonal in the second
    /// and third fields, random skew couplings) with rows of very different magnitude: the
    /// LU must pivot away from the diagonal and still solve it to round-off.
    #[test]
    fn lu_solves_a_nonsymmetric_saddle_point_system() {
        use multifrontal::tests::{saddle, Rng};
        let a = saddle(20, 3, 11);
        let n = a.nrows();
        let pairs: Vec<[usize; 2]> = (0..n)
            .flat_map(|j| a.symbolic().row_idx_of_col(j).map(move |i| [i, j]))
            .collect();
        let p = SparsePattern::new(n, pairs.iter().map(|e| e.as_slice()));
        assert_eq!(p.nnz(), a.compute_nnz());
        let mut s = SparseSystem::new(&p);
        let mut rng = Rng(5);
        let row_scale: Vec<f64> = (0..n).map(|i| if i % 3 == 0 { 1e8 } else { 1e-4 }).collect();
        for j in 0..n {
            for (i, v) in a.symbolic().row_idx_of_col(j).zip(a.val_of_col(j)) {
                s.values[p.slot(i, j).unwrap()] = row_scale[i] * v;
            }
        }
        let x0: Vec<f64> = (0..n).map(|_| rng.next() - 0.5).collect();
        let mut b = vec![0.0; n];
        s.mul(&p, &x0, &mut b);
        s.rhs.copy_from_slice(&b);
        let mut solver = DirectSolver::new(Method::Lu);
        let mut x = vec![0.0; n];
        for _ in 0..2 {
            solver.solve(&p, &s, &mut x).unwrap();
        }
        assert_eq!((solver.stats.n_symbolic, solver.stats.n_numeric), (1, 2));
        let err = x.iter().zip(&x0).map(|(x, x0)| (x - x0).abs()).fold(0.0, f64::max);
        assert!(err < 1e-8, "max error {err:e}");
        let mut r = vec![0.0; n];
        s.mul(&p, &x, &mut r);
        let rel = r
            .iter()
            .zip(&b)
            .zip(&row_scale)
            .map(|((r, b), w)| ((r - b) / w).powi(2))
            .sum::<f64>()
            .sqrt()
            / b.iter()
                .zip(&row_scale)
                .map(|(b, w)| (b / w).powi(2))
                .sum::<f64>()
                .sqrt();
        assert!(rel < 1e-13, "scaled residual {rel:e}");
        let Some((_, Symbolic::Lu(lu))) = solver.symbolic.as_ref() else {
            panic!("LU expected")
        };
        assert!(
            lu.counts.delayed > 0,
            "the tiny diagonal must delay pivots: {:?}",
            lu.counts
        );
        let delayed = lu.counts.delayed;
        // A limit below that count refuses the solve and keeps no factorisation for
        // chord steps; the count itself is allowed.
        solver.set_max_delayed(Some(delayed - 1));
        assert_eq!(
            solver.solve(&p, &s, &mut x),
            Err(SolveError::Delayed {
                delayed,
                limit: delayed - 1
            })
        );
        assert!(!solver.has_factor(&p));
        assert_eq!(solver.stats.n_numeric, 3);
        solver.set_max_delayed(Some(delayed));
        solver.solve(&p, &s, &mut x).unwrap();
        assert!(solver.has_factor(&p));
    }

    /// Grouped rows share the scale of the group's largest (weighted) entry; the solution
    /// is the same as with rows scaled one by one.
    #[test]
    fn grouped_rows_share_one_scale() {
        let n = 8;
        let (p, mut s) = laplacian(n);
        // Rows 2 and 3 of very different magnitude, one group; row 5 on its own.
        for j in 0..n {
            for (i, w) in [(2, 1e-6), (3, 1e3)] {
                if let Some(k) = p.slot(i, j) {
                    s.values[k] *= w;
                }
            }
        }
        s.rhs[2] *= 1e-6;
        s.rhs[3] *= 1e3;
        let mut plain = DirectSolver::new(Method::Lu);
        let mut x_plain = vec![0.0; n];
        plain.solve(&p, &s, &mut x_plain).unwrap();
        let mut grouped = DirectSolver::new(Method::Lu);
        let mut group = vec![NO_GROUP; n];
        (group[2], group[3]) = (0, 0);
        grouped.set_row_groups(group);
        let mut x = vec![0.0; n];
        grouped.solve(&p, &s, &mut x).unwrap();
        // Row 3's largest entry is 2e3 (diagonal 2, scaled by 1e3).
        assert_eq!(grouped.row_scale[2], grouped.row_scale[3]);
        assert!((grouped.row_scale[3] - 1.0 / 2e3).abs() < 1e-18);
        assert_eq!(grouped.row_scale[5], plain.row_scale[5]);
        assert!(grouped.row_scale[2] < 1e-6 * plain.row_scale[2]);
        for (a, b) in x.iter().zip(&x_plain) {
            assert!((a - b).abs() < 1e-9 * b.abs().max(1.0), "{a} against {b}");
        }
        // Weights convert row 3 back to row 2's units: both then scale like the others.
        s.row_weight = vec![1.0; n];
        s.row_weight[3] = 1e-3;
        grouped.solve(&p, &s, &mut x).unwrap();
        assert!((grouped.row_scale[2] - 0.5).abs() < 1e-15);
        assert!((grouped.row_scale[3] - 0.5e-3).abs() < 1e-18);
        for (a, b) in x.iter().zip(&x_plain) {
            assert!((a - b).abs() < 1e-9 * b.abs().max(1.0), "{a} against {b}");
        }
    }

    #[test]
    fn singular_system_is_reported() {
        let (p, mut s) = laplacian(10);
        // Remove the constraint: a floating bar with net load is singular.
        s.values.fill(0.0);
        let mut x = vec![0.0; 10];
        let err = DirectSolver::new(Method::Lu).solve(&p, &s, &mut x);
        assert!(err.is_err(), "{err:?}");
    }
}
