//! Sparse assembly: the CSC pattern and each element's value slots are computed once per
//! mesh and DOF map; every later assembly only refills values, so no sorting or allocation
//! happens in element loops.

use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use std::sync::atomic::{AtomicU64, Ordering};

static NEXT_PATTERN_ID: AtomicU64 = AtomicU64::new(1);

/// CSC sparsity of a square FE matrix plus element-to-slot maps.
#[derive(Debug)]
pub struct SparsePattern {
    id: u64,
    n: usize,
    symbolic: SymbolicSparseColMat<usize>,
    /// Entries per element (ne²), row-major local (i, j) → CSC value index.
    ne: usize,
    elem_slots: Vec<u32>,
    diag_slots: Vec<usize>,
}

impl SparsePattern {
    /// Pattern of `n` unknowns coupled within each element's dof list (all lists of equal length).
    pub fn new<'a>(n: usize, elements: impl Iterator<Item = &'a [usize]> + Clone) -> Self {
        let ne = elements.clone().next().map_or(0, |d| d.len());
        let mut cols: Vec<Vec<usize>> = vec![Vec::new(); n];
        for dofs in elements.clone() {
            assert_eq!(dofs.len(), ne, "all elements must have the same dof count");
            for &c in dofs {
                cols[c].extend_from_slice(dofs);
            }
        }
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for (c, rows) in cols.iter_mut().enumerate() {
            rows.push(c); // the diagonal always exists (Dirichlet rows need it)
            rows.sort_unstable();
            rows.dedup();
            row_idx.extend_from_slice(rows);
            col_ptr.push(row_idx.len());
        }
        drop(cols);
        assert!(row_idx.len() < u32::MAX as usize, "pattern too large for u32 slots");
        let find = |r: usize, c: usize| -> usize {
            let (a, b) = (col_ptr[c], col_ptr[c + 1]);
            a + row_idx[a..b].binary_search(&r).expect("entry in pattern")
        };
        let mut elem_slots = Vec::new();
        for dofs in elements {
            for &r in dofs {
                for &c in dofs {
                    elem_slots.push(find(r, c) as u32);
                }
            }
        }
        let diag_slots = (0..n).map(|i| find(i, i)).collect();
        let symbolic = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        Self {
            id: NEXT_PATTERN_ID.fetch_add(1, Ordering::Relaxed),
            n,
            symbolic,
            ne,
            elem_slots,
            diag_slots,
        }
    }

    /// Slot of the diagonal entry of row `i`.
    pub fn diag_slot(&self, i: usize) -> usize {
        self.diag_slots[i]
    }

    /// Unique identity, so solvers can tell when their symbolic factorisation is stale.
    pub fn id(&self) -> u64 {
        self.id
    }
    pub fn n(&self) -> usize {
        self.n
    }
    pub fn nnz(&self) -> usize {
        self.symbolic.row_idx().len()
    }
    pub fn symbolic(&self) -> &SymbolicSparseColMat<usize> {
        &self.symbolic
    }

    /// CSC value index of entry (row, col), if it is in the pattern.
    pub fn slot(&self, row: usize, col: usize) -> Option<usize> {
        let cp = self.symbolic.col_ptr();
        let (a, b) = (cp[col], cp[col + 1]);
        self.symbolic.row_idx()[a..b].binary_search(&row).ok().map(|k| a + k)
    }

    #[inline]
    fn element_slots(&self, e: usize) -> &[u32] {
        let m = self.ne * self.ne;
        &self.elem_slots[e * m..(e + 1) * m]
    }
}

/// Matrix values and right-hand side over a shared pattern, plus a per-row magnitude of
/// the assembled contributions, used to judge residuals relative to the forces involved.
#[derive(Debug, Clone)]
pub struct SparseSystem {
    pub values: Vec<f64>,
    pub rhs: Vec<f64>,
    /// Σ |contribution| per row of `rhs`: the scale a residual is compared with.
    pub scale: Vec<f64>,
    /// Unit conversion of each row for a linear solver's grouped equilibration
    /// (`linsolve::DirectSolver::set_row_groups`); empty means 1 for every row.
    pub row_weight: Vec<f64>,
}

impl SparseSystem {
    pub fn new(p: &SparsePattern) -> Self {
        Self {
            values: vec![0.0; p.nnz()],
            rhs: vec![0.0; p.n],
            scale: vec![0.0; p.n],
            row_weight: Vec::new(),
        }
    }

    pub fn clear(&mut self) {
        self.values.fill(0.0);
        self.rhs.fill(0.0);
        self.scale.fill(0.0);
    }

    /// Zeroes the right-hand side and scales, leaving the matrix values (a residual-only
    /// assembly, `NonlinearProblem::assemble_residual`).
    pub fn clear_vectors(&mut self) {
        self.rhs.fill(0.0);
        self.scale.fill(0.0);
    }

    /// The vector half of [`Self::add_element`].
    #[inline]
    pub fn add_element_vectors(&mut self, dofs: &[usize], r: &[f64], rref: &[f64]) {
        for ((&d, &v), &m) in dofs.iter().zip(r).zip(rref) {
            self.rhs[d] += v;
            self.scale[d] += m;
        }
    }

    /// Adds element `e`'s row-major matrix `k` (ne × ne), vector `r` (ne) and the
    /// magnitude `rref` of the terms that make up `r` (the residual's reference scale).
    #[inline]
    pub fn add_element(&mut self, p: &SparsePattern, e: usize, dofs: &[usize], k: &[f64], r: &[f64], rref: &[f64]) {
        for (slot, v) in p.element_slots(e).iter().zip(k) {
            self.values[*slot as usize] += v;
        }
        self.add_element_vectors(dofs, r, rref);
    }

    /// Adds a vector contribution (e.g. a residual part without tangent).
    #[inline]
    pub fn add_vector(&mut self, dofs: &[usize], r: &[f64]) {
        for (&d, &v) in dofs.iter().zip(r) {
            self.rhs[d] += v;
            self.scale[d] += v.abs();
        }
    }

    /// Adds a dense block by searching its slots (boundary terms; not for element loops).
    pub fn add_dense(&mut self, p: &SparsePattern, dofs: &[usize], k: &[f64], r: &[f64]) {
        let m = dofs.len();
        for (i, &ri) in dofs.iter().enumerate() {
            for (j, &cj) in dofs.iter().enumerate() {
                let v = k[i * m + j];
                if v != 0.0 {
                    let s = p.slot(ri, cj).expect("boundary coupling outside the element pattern");
                    self.values[s] += v;
                }
            }
        }
        self.add_vector(dofs, r);
    }

    /// Replaces row `dof` by the identity with right-hand side `value`, so the solve
    /// returns `value` there (a Newton correction). Columns are left as they are.
    pub fn constrain_row(&mut self, p: &SparsePattern, dof: usize, value: f64) {
        let cp = p.symbolic.col_ptr();
        let ri = p.symbolic.row_idx();
        // Structurally symmetric pattern: the columns with an entry in row `dof` are the
        // rows of column `dof`.
        for k in cp[dof]..cp[dof + 1] {
            let c = ri[k];
            if let Some(s) = p.slot(dof, c) {
                self.values[s] = 0.0;
            }
        }
        self.values[p.diag_slots[dof]] = 1.0;
        self.constrain_vector(dof, value);
    }

    /// The vector half of [`Self::constrain_row`]: right-hand side `value`, no scale.
    pub fn constrain_vector(&mut self, dof: usize, value: f64) {
        self.rhs[dof] = value;
        self.scale[dof] = 0.0;
    }

    /// Holds `dof` at `value` keeping the matrix symmetric (for Cholesky): the column's
    /// entries times `value` move to the right-hand side, then the row and column are
    /// cleared and the diagonal set to 1.
    pub fn constrain_symmetric(&mut self, p: &SparsePattern, dof: usize, value: f64) {
        let cp = p.symbolic.col_ptr();
        let ri = p.symbolic.row_idx();
        for k in cp[dof]..cp[dof + 1] {
            let r = ri[k];
            if r != dof {
                self.rhs[r] -= self.values[k] * value;
                self.values[k] = 0.0;
                if let Some(s) = p.slot(dof, r) {
                    self.values[s] = 0.0;
                }
            }
        }
        self.values[p.diag_slots[dof]] = 1.0;
        self.rhs[dof] = value;
        self.scale[dof] = 0.0;
    }

    pub fn matrix<'a>(&'a self, p: &'a SparsePattern) -> SparseColMatRef<'a, usize, f64> {
        SparseColMatRef::new(p.symbolic.as_ref(), &self.values)
    }

    /// y = A x.
    pub fn mul(&self, p: &SparsePattern, x: &[f64], y: &mut [f64]) {
        y.fill(0.0);
        let cp = p.symbolic.col_ptr();
        let ri = p.symbolic.row_idx();
        for c in 0..p.n {
            let xc = x[c];
            for k in cp[c]..cp[c + 1] {
                y[ri[k]] += self.values[k] * xc;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_sum_overlapping_elements() {
        // Two 1-D "elements" sharing dof 1.
        let els: Vec<Vec<usize>> = vec![vec![0, 1], vec![1, 2]];
        let p = SparsePattern::new(3, els.iter().map(|v| v.as_slice()));
        assert_eq!(p.nnz(), 7);
        let mut s = SparseSystem::new(&p);
        let k = [1.0, -1.0, -1.0, 1.0];
        for (e, d) in els.iter().enumerate() {
            s.add_element(&p, e, d, &k, &[0.5, 0.5], &[0.5, 0.5]);
        }
        assert_eq!(s.values[p.slot(1, 1).unwrap()], 2.0);
        assert_eq!(s.values[p.slot(0, 1).unwrap()], -1.0);
        assert_eq!(s.rhs, vec![0.5, 1.0, 0.5]);
        s.constrain_row(&p, 0, 3.0);
        let mut y = vec![0.0; 3];
        s.mul(&p, &[1.0, 1.0, 1.0], &mut y);
        assert_eq!(y, vec![1.0, 0.0, 0.0]);
        assert_eq!(s.rhs[0], 3.0);
    }

    #[test]
    fn symmetric_constraint_moves_column_to_rhs() {
        let els: Vec<Vec<usize>> = vec![vec![0, 1], vec![1, 2]];
        let p = SparsePattern::new(3, els.iter().map(|v| v.as_slice()));
        let mut s = SparseSystem::new(&p);
        for (e, d) in els.iter().enumerate() {
            s.add_element(&p, e, d, &[2.0, -1.0, -1.0, 2.0], &[0.0, 0.0], &[0.0, 0.0]);
        }
        s.constrain_symmetric(&p, 2, 5.0);
        assert_eq!(s.values[p.slot(1, 2).unwrap()], 0.0);
        assert_eq!(s.values[p.slot(2, 1).unwrap()], 0.0);
        assert_eq!(s.rhs, vec![0.0, 5.0, 5.0]);
        assert_eq!(s.values[p.slot(2, 2).unwrap()], 1.0);
    }
}
