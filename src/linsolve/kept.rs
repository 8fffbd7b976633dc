//! `Method::QuasiDefinite`: Newton corrections by GMRES with a factorisation that is kept
//! across solves while it serves as a preconditioner.
//!
//! Two factorisations are tried, cheapest first. The LDLᵀ of the symmetric part of S A
//! (S: the caller's ±1 row signs) costs a sixth of a pivoting LU on the paper's mesh and
//! is an exact inverse for a symmetric S A; but where A is far from symmetric (the cubic
//! law's strain derivative in an open fracture) GMRES does not converge with it, and an LU
//! of A is computed and kept instead. Either kept factorisation precondition the next
//! matrices until GMRES needs too many iterations with it.

use super::{DirectSolver, Method, SolveError, SolveStats};
use crate::fem::{SparsePattern, SparseSystem};
use crate::krylov::{Gmres, GmresOutcome};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, LdltRef, SymbolicCholesky, SymmetricOrdering};
use faer::sparse::SparseColMatRef;
use faer::{Conj, MatMut, Side};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

/// Strictest relative residual (of the scaled system) GMRES is asked for: far below
/// Newton's tolerances, so that the Newton iteration is that of a direct solve.
pub(super) const KRYLOV_TOL: f64 = 1e-10;
const KRYLOV_RESTART: usize = 40;
/// GMRES iterations allowed with a fresh LDLᵀ before LU takes over.
const FRESH_LDLT_ITERATIONS: usize = 30;
/// Fresh factorisations that skip the LDLᵀ after it failed (the matrix stays far from
/// symmetric for a while once a fracture carries flow).
const LDLT_RETRY: usize = 20;

/// Which factorisation preconditions the next solve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kept {
    None,
    Ldlt,
    Lu,
}

impl Kept {
    /// Iterations allowed with a kept factorisation before a fresh one is computed, and
    /// the count above which it is replaced next time: about the cost of one
    /// factorisation in GMRES iterations (LDLᵀ: ≈ 50 ms vs ≈ 9 ms per iteration; LU:
    /// ≈ 400 ms vs ≈ 33 ms). On the paper's mesh, replacing the LDLᵀ only when it needs
    /// 5 iterations more than it did when fresh took 8 % longer than this.
    fn budgets(self) -> (usize, usize) {
        match self {
            Kept::None => (0, 0),
            Kept::Ldlt => (15, 5),
            Kept::Lu => (12, 6),
        }
    }
}

struct Ldlt {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    work: MemBuffer,
}

pub(super) struct KeptSolver {
    signs: Vec<f64>,
    pattern_id: Option<u64>,
    /// Slot of entry (j, i) for the slot of entry (i, j) (the pattern is symmetric).
    transpose: Vec<usize>,
    ldlt: Option<Ldlt>,
    lu: DirectSolver,
    kept: Kept,
    /// The last solve with the kept factorisation needed many iterations.
    stale: bool,
    ldlt_skip: usize,
    /// GMRES runs on W A V y = W b, x = V y, with W, V fixed while a factorisation is kept
    /// (LDLᵀ: W = D S, V = D with D = |diag A|^(−1/2); LU: W = its row scales, V = 1).
    w: Vec<f64>,
    v: Vec<f64>,
    op_values: Vec<f64>,
    sym_values: Vec<f64>,
    /// Rows without off-diagonal entries (constrained dofs).
    identity_row: Vec<bool>,
    rhs: Vec<f64>,
    y: Vec<f64>,
    gmres: Gmres,
    /// Relative residual at which GMRES stops (`DirectSolver::set_accuracy`).
    pub(super) tol: f64,
}

impl KeptSolver {
    pub(super) fn new(signs: Vec<f64>) -> Self {
        assert!(signs.iter().all(|s| s.abs() == 1.0), "row signs must be ±1");
        Self {
            signs,
            pattern_id: None,
            transpose: Vec::new(),
            ldlt: None,
            lu: DirectSolver::new(Method::Lu),
            kept: Kept::None,
            stale: false,
            ldlt_skip: 0,
            w: Vec::new(),
            v: Vec::new(),
            op_values: Vec::new(),
            sym_values: Vec::new(),
            identity_row: Vec::new(),
            rhs: Vec::new(),
            y: Vec::new(),
            gmres: Gmres::default(),
            tol: KRYLOV_TOL,
        }
    }

    /// Forgets the kept factorisation and the LDLᵀ skip count, as a new solver has them.
    pub(super) fn forget(&mut self) {
        self.kept = Kept::None;
        self.stale = false;
        self.ldlt_skip = 0;
        self.lu.forget_factorisation();
    }

    fn bind(&mut self, p: &SparsePattern) -> Result<(), SolveError> {
        let n = p.n();
        assert_eq!(self.signs.len(), n, "row signs for a different system size");
        let sym = p.symbolic();
        let (cp, ri) = (sym.col_ptr(), sym.row_idx());
        self.transpose.resize(p.nnz(), 0);
        for c in 0..n {
            for k in cp[c]..cp[c + 1] {
                self.transpose[k] = p
                    .slot(c, ri[k])
                    .ok_or_else(|| SolveError::Factorisation("pattern is not structurally symmetric".into()))?;
            }
        }
        let symbolic =
            factorize_symbolic_cholesky(sym.as_ref(), Side::Lower, SymmetricOrdering::Amd, Default::default())
                .map_err(|e| SolveError::Factorisation(format!("{e:?}")))?;
        let par = faer::get_global_parallelism();
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_ldlt_scratch::<f64>(par, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(1, par),
        ]);
        let work = MemBuffer::try_new(req).map_err(|_| SolveError::Factorisation("out of memory".into()))?;
        self.ldlt = Some(Ldlt {
            values: vec![0.0; symbolic.len_val()],
            symbolic,
            work,
        });
        for v in [&mut self.w, &mut self.v, &mut self.rhs, &mut self.y] {
            v.resize(n, 0.0);
        }
        self.op_values.resize(p.nnz(), 0.0);
        self.sym_values.resize(p.nnz(), 0.0);
        self.identity_row.resize(n, false);
        self.gmres = Gmres::new(n, KRYLOV_RESTART);
        self.kept = Kept::None;
        self.pattern_id = Some(p.id());
        Ok(())
    }

    pub(super) fn solve(
        &mut self,
        p: &SparsePattern,
        sys: &SparseSystem,
        x: &mut [f64],
        stats: &mut SolveStats,
    ) -> Result<(), SolveError> {
        if self.pattern_id != Some(p.id()) {
            let t = Instant::now();
            self.bind(p)?;
            stats.symbolic_s += t.elapsed().as_secs_f64();
            stats.n_symbolic += 1;
        }
        if self.kept != Kept::None && !self.stale {
            let (budget, refresh) = self.kept.budgets();
            let t = Instant::now();
            let out = self.iterate(p, sys, budget);
            stats.solve_s += t.elapsed().as_secs_f64();
            stats.krylov_iterations += out.iterations;
            stats.n_reused += 1;
            self.stale = out.iterations > refresh;
            if out.converged {
                return self.finish(x);
            }
        }
        if self.ldlt_skip == 0 {
            let t = Instant::now();
            self.factorise_ldlt(p, sys)?;
            stats.numeric_s += t.elapsed().as_secs_f64();
            stats.n_numeric += 1;
            let t = Instant::now();
            let out = self.iterate(p, sys, FRESH_LDLT_ITERATIONS);
            stats.solve_s += t.elapsed().as_secs_f64();
            stats.krylov_iterations += out.iterations;
            if out.converged {
                return self.finish(x);
            }
            self.ldlt_skip = LDLT_RETRY;
        } else {
            self.ldlt_skip -= 1;
        }
        let before = self.lu.stats;
        self.kept = Kept::None;
        self.lu.solve(p, sys, x)?;
        let after = self.lu.stats;
        stats.symbolic_s += after.symbolic_s - before.symbolic_s;
        stats.numeric_s += after.numeric_s - before.numeric_s;
        stats.solve_s += after.solve_s - before.solve_s;
        stats.n_fallback += 1;
        self.kept = Kept::Lu;
        self.stale = false;
        self.w.copy_from_slice(&self.lu.row_scale);
        self.v.fill(1.0);
        Ok(())
    }

    fn finish(&self, x: &mut [f64]) -> Result<(), SolveError> {
        for ((xi, v), y) in x.iter_mut().zip(&self.v).zip(&self.y) {
            *xi = v * y;
        }
        if x.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(SolveError::BadSolution {
                relative_residual: f64::INFINITY,
            })
        }
    }

    /// W A V and W b with the kept scalings.
    fn prepare(&mut self, p: &SparsePattern, sys: &SparseSystem) {
        let sym = p.symbolic();
        let (cp, ri) = (sym.col_ptr(), sym.row_idx());
        for c in 0..p.n() {
            for k in cp[c]..cp[c + 1] {
                self.op_values[k] = self.w[ri[k]] * sys.values[k] * self.v[c];
            }
        }
        for ((r, w), b) in self.rhs.iter_mut().zip(&self.w).zip(&sys.rhs) {
            *r = w * b;
        }
    }

    /// New scalings D = |diag A|^(−1/2), W = D S, V = D, and the LDLᵀ of the symmetric
    /// part of W A V with constrained rows and columns decoupled: quasi-definite when the
    /// +1 rows form a positive and the −1 rows a negative definite block, so that it
    /// exists for AMD's ordering without pivoting.
    fn factorise_ldlt(&mut self, p: &SparsePattern, sys: &SparseSystem) -> Result<(), SolveError> {
        self.kept = Kept::None;
        self.stale = false;
        let n = p.n();
        for i in 0..n {
            let a = sys.values[p.diag_slot(i)].abs();
            self.v[i] = if a > 0.0 { 1.0 / a.sqrt() } else { 1.0 };
            self.w[i] = self.signs[i] * self.v[i];
        }
        self.prepare(p, sys);
        let sym = p.symbolic();
        let (cp, ri) = (sym.col_ptr(), sym.row_idx());
        self.identity_row.fill(true);
        for c in 0..n {
            for k in cp[c]..cp[c + 1] {
                if ri[k] != c && sys.values[k] != 0.0 {
                    self.identity_row[ri[k]] = false;
                }
            }
        }
        for c in 0..n {
            for k in cp[c]..cp[c + 1] {
                let r = ri[k];
                self.sym_values[k] = if r == c {
                    self.op_values[k]
                } else if self.identity_row[r] || self.identity_row[c] {
                    0.0
                } else {
                    0.5 * (self.op_values[k] + self.op_values[self.transpose[k]])
                };
            }
        }
        let a = SparseColMatRef::new(sym.as_ref(), &self.sym_values);
        let par = faer::get_global_parallelism();
        let ldlt = self.ldlt.as_mut().expect("bound to the pattern");
        let (symbolic, values, work) = (&ldlt.symbolic, &mut ldlt.values, &mut ldlt.work);
        catch_unwind(AssertUnwindSafe(|| {
            symbolic
                .factorize_numeric_ldlt(
                    values,
                    a,
                    Side::Lower,
                    Default::default(),
                    par,
                    MemStack::new(work),
                    Default::default(),
                )
                .map(|_| ())
        }))
        .map_err(|_| SolveError::Factorisation("LDLᵀ failed (zero pivot)".into()))?
        .map_err(|e| SolveError::Factorisation(format!("LDLᵀ: {e:?}")))?;
        self.kept = Kept::Ldlt;
        Ok(())
    }

    /// GMRES from y = 0 on the current matrix with the kept factorisation.
    fn iterate(&mut self, p: &SparsePattern, sys: &SparseSystem, max_iterations: usize) -> GmresOutcome {
        self.prepare(p, sys);
        self.y.fill(0.0);
        let sym = p.symbolic();
        let (cp, ri) = (sym.col_ptr(), sym.row_idx());
        let n = p.n();
        let op = &self.op_values;
        let mut matvec = |v: &[f64], out: &mut [f64]| {
            out.fill(0.0);
            for c in 0..n {
                let vc = v[c];
                for k in cp[c]..cp[c + 1] {
                    out[ri[k]] += op[k] * vc;
                }
            }
        };
        let par = faer::get_global_parallelism();
        match self.kept {
            Kept::Ldlt => {
                let ldlt = self.ldlt.as_mut().expect("bound to the pattern");
                let factor = LdltRef::new(&ldlt.symbolic, &ldlt.values);
                let work = &mut ldlt.work;
                let mut precond = |v: &mut [f64]| {
                    factor.solve_in_place_with_conj(
                        Conj::No,
                        MatMut::from_column_major_slice_mut(v, n, 1),
                        par,
                        MemStack::new(work),
                    )
                };
                self.gmres.solve(
                    &mut matvec,
                    &mut precond,
                    &self.rhs,
                    &mut self.y,
                    self.tol,
                    max_iterations,
                )
            }
            Kept::Lu => {
                let lu = &mut self.lu;
                let mut precond = |v: &mut [f64]| lu.precondition(v);
                self.gmres.solve(
                    &mut matvec,
                    &mut precond,
                    &self.rhs,
                    &mut self.y,
                    self.tol,
                    max_iterations,
                )
            }
            Kept::None => unreachable!("GMRES without a factorisation"),
        }
    }
}
