//! Timings of the factorisations available for one assembled system: the LDLᵀ that
//! `Method::QuasiDefinite` uses, faer's own sparse LU (COLAMD, what `Method::Lu` used
//! before) and the [`MultifrontalLu`] of `Method::Lu`, the LUs on the equilibrated matrix
//! [`DirectSolver`] gives them. For `bentofrac bench`; nothing here is used by a
//! simulation.

use super::multifrontal::MultifrontalLu;
use super::{DirectSolver, Method};
use crate::fem::{SparsePattern, SparseSystem};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, LdltRef, SymmetricOrdering};
use faer::sparse::linalg::lu::{factorize_symbolic_lu, NumericLu};
use faer::sparse::SparseColMatRef;
use faer::{Conj, MatMut, Side};
use std::time::Instant;

/// One factorisation's timings (seconds; numeric factorisation and solve: the fastest of
/// the repeats) and the relative residual ‖A x − b‖/‖b‖ of its solve, for the matrix it
/// factorised.
#[derive(Clone, Debug)]
pub struct FactorTiming {
    pub name: &'static str,
    pub symbolic_s: f64,
    pub numeric_s: f64,
    pub solve_s: f64,
    /// Entries of the factors, where known (faer's supernodal LU does not tell).
    pub factor_nnz: Option<usize>,
    /// Pivots the multifrontal LU delayed to a parent front.
    pub delayed: Option<usize>,
    pub relative_residual: f64,
}

fn residual(a: SparseColMatRef<'_, usize, f64>, x: &[f64], b: &[f64]) -> f64 {
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    let mut r: Vec<f64> = b.iter().map(|bi| -bi).collect();
    for c in 0..a.ncols() {
        for k in cp[c]..cp[c + 1] {
            r[ri[k]] += v[k] * x[c];
        }
    }
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    norm(&r) / norm(b)
}

fn best(repeats: usize, mut f: impl FnMut()) -> f64 {
    (0..repeats.max(1))
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Times the factorisations of `sys` (`signs`: the ±1 row signs of
/// [`DirectSolver::quasi_definite`]) with `repeats` numeric factorisations and solves each.
pub fn factorisations(p: &SparsePattern, sys: &SparseSystem, signs: &[f64], repeats: usize) -> Vec<FactorTiming> {
    let par = faer::get_global_parallelism();
    let n = p.n();
    let sym = p.symbolic();
    let mut out = Vec::new();

    // The LU's matrix: R A C and R b, as `DirectSolver` factorises it.
    let mut ds = DirectSolver::new(Method::Lu);
    ds.equilibrate(p, sys);
    let a = SparseColMatRef::new(sym.as_ref(), &ds.scaled);
    let b: Vec<f64> = sys.rhs.iter().zip(&ds.row_scale).map(|(b, r)| b * r).collect();

    // LDLᵀ of the symmetric part of D S A D, D = |diag A|^(−1/2), rows without
    // off-diagonal entries decoupled (as `Method::QuasiDefinite` builds it).
    {
        let (cp, ri) = (sym.col_ptr(), sym.row_idx());
        let d: Vec<f64> = (0..n)
            .map(|i| {
                let a = sys.values[p.diag_slot(i)].abs();
                if a > 0.0 {
                    1.0 / a.sqrt()
                } else {
                    1.0
                }
            })
            .collect();
        let mut identity_row = vec![true; n];
        for c in 0..n {
            for k in cp[c]..cp[c + 1] {
                if ri[k] != c && sys.values[k] != 0.0 {
                    identity_row[ri[k]] = false;
                }
            }
        }
        let op = |k: usize, r: usize, c: usize| d[r] * signs[r] * sys.values[k] * d[c];
        let mut values = vec![0.0; p.nnz()];
        for c in 0..n {
            for k in cp[c]..cp[c + 1] {
                let r = ri[k];
                values[k] = if r == c {
                    op(k, r, c)
                } else if identity_row[r] || identity_row[c] {
                    0.0
                } else {
                    let kt = p.slot(c, r).expect("structurally symmetric pattern");
                    0.5 * (op(k, r, c) + op(kt, c, r))
                };
            }
        }
        let s = SparseColMatRef::new(sym.as_ref(), &values);
        let t = Instant::now();
        let symbolic =
            factorize_symbolic_cholesky(sym.as_ref(), Side::Lower, SymmetricOrdering::Amd, Default::default())
                .expect("LDLᵀ symbolic");
        let symbolic_s = t.elapsed().as_secs_f64();
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_ldlt_scratch::<f64>(par, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(1, par),
        ]);
        let mut work = MemBuffer::new(req);
        let mut l = vec![0.0; symbolic.len_val()];
        let numeric_s = best(repeats, || {
            symbolic
                .factorize_numeric_ldlt(
                    &mut l,
                    s,
                    Side::Lower,
                    Default::default(),
                    par,
                    MemStack::new(&mut work),
                    Default::default(),
                )
                .expect("LDLᵀ numeric");
        });
        let rhs: Vec<f64> = (0..n).map(|i| 1.0 + (i % 7) as f64).collect();
        let mut x = rhs.clone();
        let solve_s = best(repeats, || {
            x.copy_from_slice(&rhs);
            LdltRef::new(&symbolic, &l).solve_in_place_with_conj(
                Conj::No,
                MatMut::from_column_major_slice_mut(&mut x, n, 1),
                par,
                MemStack::new(&mut work),
            );
        });
        out.push(FactorTiming {
            name: "LDLT (AMD), symmetric part",
            symbolic_s,
            numeric_s,
            solve_s,
            factor_nnz: Some(symbolic.len_val()),
            delayed: None,
            relative_residual: residual(s, &x, &rhs),
        });
    }

    // faer's LU as `factorize_symbolic_lu` sets it up (COLAMD).
    {
        let t = Instant::now();
        let symbolic = factorize_symbolic_lu(sym.as_ref(), Default::default()).expect("LU symbolic");
        let symbolic_s = t.elapsed().as_secs_f64();
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_lu_scratch::<f64>(par, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(1, par),
        ]);
        let mut work = MemBuffer::new(req);
        let mut numeric = NumericLu::new();
        let numeric_s = best(repeats, || {
            symbolic
                .factorize_numeric_lu(&mut numeric, a, par, MemStack::new(&mut work), Default::default())
                .expect("LU numeric");
        });
        let mut x = b.clone();
        let solve_s = best(repeats, || {
            x.copy_from_slice(&b);
            // SAFETY: `numeric` was produced by `symbolic`.
            let lu = unsafe { faer::sparse::linalg::lu::LuRef::new_unchecked(&symbolic, &numeric) };
            lu.solve_in_place_with_conj(
                Conj::No,
                MatMut::from_column_major_slice_mut(&mut x, n, 1),
                par,
                MemStack::new(&mut work),
            );
        });
        out.push(FactorTiming {
            name: "LU faer 0.22 (COLAMD)",
            symbolic_s,
            numeric_s,
            solve_s,
            factor_nnz: None,
            delayed: None,
            relative_residual: residual(a, &x, &b),
        });
    }

    {
        let t = Instant::now();
        let mut lu = MultifrontalLu::new(sym.as_ref()).expect("LU symbolic");
        let symbolic_s = t.elapsed().as_secs_f64();
        let numeric_s = best(repeats, || lu.factorise(a, par).expect("LU numeric"));
        let mut x = b.clone();
        let solve_s = best(repeats, || {
            x.copy_from_slice(&b);
            lu.solve_in_place(&mut x);
        });
        out.push(FactorTiming {
            name: "LU multifrontal (AMD)",
            symbolic_s,
            numeric_s,
            solve_s,
            factor_nnz: Some(lu.counts.factor_nnz),
            delayed: Some(lu.counts.delayed),
            relative_residual: residual(a, &x, &b),
        });
    }
    out
}
