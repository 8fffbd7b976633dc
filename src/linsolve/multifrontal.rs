//! Multifrontal sparse LU with threshold partial pivoting and delayed pivots.
//!
//! faer 0.22's sparse LU orders columns with COLAMD and pivots by plain partial pivoting;
//! given any other column ordering (its public supernodal building blocks accept one), the
//! largest entry of a column is often a row far from the diagonal and the fill explodes:
//! on the HM Jacobian of the paper's mesh, AMD of A + Aᵀ with partial pivoting gave
//! 38 M entries in L + U against 14 M for COLAMD and 3.2 M for the LDLᵀ of the same
//! pattern. This factorisation keeps the structure of that LDLᵀ instead:
//!
//! * Symbolic (once per pattern): AMD of A + Aᵀ and the supernodal elimination tree, both
//!   from faer's supernodal Cholesky analysis, processed in postorder.
//! * Numeric: at each supernode a dense frontal matrix gathers the entries of A whose
//!   smaller index lies in the supernode and the Schur complements of its children. A
//!   column of the supernode is eliminated with the largest entry among the front's
//!   fully-summed rows, provided that entry is at least [`PIVOT_THRESHOLD`] times the
//!   largest of the whole column (threshold partial pivoting, as in MUMPS or UMFPACK);
//!   otherwise the column and one row are passed on to the parent's front (a delayed
//!   pivot), where more rows are fully summed. At a root every row is fully summed, so only
//!   a zero column fails. The flow dofs of the HM Jacobian have a tiny diagonal, but AMD
//!   puts whole nodes (and relaxed supernodes several nodes) into one front, so their
//!   displacement rows serve as pivots: on the paper's mesh no pivot was delayed at
//!   t = 0 and 27 of 27 270 at t = 1000 s (cracked), and L + U have 5.5 M entries, about
//!   twice the LDLᵀ's.
//! * Dense kernels: a right-looking panel of `PANEL` columns, then faer's triangular solve
//!   and matrix product for the rest of the front.

use faer::linalg::matmul::matmul;
use faer::linalg::triangular_solve::solve_unit_lower_triangular_in_place;
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat, SymbolicSparseColMatRef};
use faer::{Accum, MatMut, MatRef, Par, Side};

/// A pivot must be at least this fraction of the largest entry of its column.
pub const PIVOT_THRESHOLD: f64 = 0.1;
/// Columns per panel of the partial factorisation of a front.
const PANEL: usize = 32;
const NONE: usize = usize::MAX;
/// Off-diagonal blocks of at least this many entries are applied by faer's matrix product
/// in a solve, smaller ones by plain loops.
const DENSE_SOLVE: usize = 4096;

/// Why a numeric factorisation failed.
#[derive(Clone, Debug, PartialEq)]
pub enum MultifrontalError {
    /// No acceptable pivot at a root: the matrix is singular (a zero column remains).
    Singular { column: usize },
    /// The matrix's pattern is not the analysed one.
    Pattern,
}

/// Where a front's factors sit in the flat arrays.
#[derive(Clone, Copy, Debug)]
struct FrontFactor {
    /// Front order.
    m: usize,
    /// Pivots eliminated at this front.
    npiv: usize,
    /// Start of the front's row ids, then its column ids (m each), in `ids`.
    ids: usize,
    /// Start of [L₁₁\U₁₁; L₂₁] (m × npiv, column-major), then U₁₂ (npiv × (m − npiv)).
    val: usize,
}

/// A contribution block on the stack: order, delayed pivots among its first rows/columns.
#[derive(Clone, Copy, Debug)]
struct Contribution {
    m: usize,
    delayed: usize,
    ids: usize,
    val: usize,
}

/// Counts of the last numeric factorisation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FactorCounts {
    /// Entries of L and U (unit diagonal of L not counted).
    pub factor_nnz: usize,
    /// Pivots passed from a front to its parent (a pivot delayed twice counts twice).
    pub delayed: usize,
    /// Largest front order.
    pub max_front: usize,
}

/// LU of one pattern: symbolic analysis at construction, then numeric factorisations and
/// solves that reuse all storage.
pub struct MultifrontalLu {
    n: usize,
    a_nnz: usize,
    /// B = Pᵀ A P with B[i, j] = A[perm[i], perm[j]].
    perm: Vec<usize>,
    /// Columns of B (rows as B indices) and, per entry, its slot in A's values.
    b_ptr: Vec<usize>,
    b_row: Vec<usize>,
    b_src: Vec<usize>,
    /// Rows of B likewise (columns of Bᵀ).
    bt_ptr: Vec<usize>,
    bt_col: Vec<usize>,
    bt_src: Vec<usize>,
    /// Supernodes in postorder: columns [begin, end) of B, row pattern below the diagonal
    /// block, number of children.
    sn_begin: Vec<usize>,
    sn_end: Vec<usize>,
    sn_pat_ptr: Vec<usize>,
    sn_pat: Vec<usize>,
    sn_children: Vec<usize>,
    // Numeric storage.
    fronts: Vec<FrontFactor>,
    ids: Vec<usize>,
    val: Vec<f64>,
    front: Vec<f64>,
    front_rows: Vec<usize>,
    front_cols: Vec<usize>,
    stack: Vec<Contribution>,
    stack_ids: Vec<usize>,
    stack_val: Vec<f64>,
    row_local: Vec<usize>,
    col_local: Vec<usize>,
    local: Vec<usize>,
    /// Solve work: B-ordered right-hand side and solution.
    w: Vec<f64>,
    x: Vec<f64>,
    xp: Vec<f64>,
    xt: Vec<f64>,
    factorised: bool,
    pub counts: FactorCounts,
}

/// Pattern of A + Aᵀ (sorted rows) of a square pattern.
fn symmetric_pattern(a: SymbolicSparseColMatRef<'_, usize>) -> SymbolicSparseColMat<usize> {
    let n = a.ncols();
    let mut cols: Vec<Vec<usize>> = (0..n).map(|j| a.row_idx_of_col_raw(j).to_vec()).collect();
    for j in 0..n {
        for &i in a.row_idx_of_col_raw(j) {
            if i != j {
                cols[i].push(j);
            }
        }
    }
    let mut ptr = vec![0usize];
    let mut row = Vec::new();
    for c in &mut cols {
        c.sort_unstable();
        c.dedup();
        row.extend_from_slice(c);
        ptr.push(row.len());
    }
    SymbolicSparseColMat::new_checked(n, n, ptr, None, row)
}

/// AMD ordering of A + Aᵀ (B[i, j] = A[perm[i], perm[j]]) and the supernodes of B's
/// Cholesky factor: columns [begin, end) and the rows below their diagonal block.
struct Supernodes {
    perm: Vec<usize>,
    begin: Vec<usize>,
    end: Vec<usize>,
    pat_ptr: Vec<usize>,
    pat: Vec<usize>,
}

fn supernodes(a: SymbolicSparseColMatRef<'_, usize>) -> Result<Supernodes, String> {
    let n = a.ncols();
    if n == 0 {
        return Ok(Supernodes {
            perm: Vec::new(),
            begin: Vec::new(),
            end: Vec::new(),
            pat_ptr: vec![0],
            pat: Vec::new(),
        });
    }
    // faer picks the simplicial analysis unless flops / nnz(L) exceeds the threshold, also
    // with FORCE_SUPERNODAL (0) when there are no flops (n = 1).
    let params = CholeskySymbolicParams {
        supernodal_flop_ratio_threshold: SupernodalThreshold(-1.0),
        ..Default::default()
    };
    let s = symmetric_pattern(a);
    let chol = factorize_symbolic_cholesky(s.as_ref(), Side::Lower, SymmetricOrdering::Amd, params)
        .map_err(|e| format!("symbolic analysis: {e:?}"))?;
    let perm: Vec<usize> = match chol.perm() {
        Some(p) => p.arrays().0.to_vec(),
        None => (0..n).collect(),
    };
    let SymbolicCholeskyRaw::Supernodal(sn) = chol.raw() else {
        return Err(format!("symbolic analysis of order {n} is not supernodal"));
    };
    let mut pat_ptr = vec![0usize];
    let mut pat = Vec::new();
    for s in 0..sn.n_supernodes() {
        pat.extend_from_slice(sn.supernode(s).pattern());
        pat_ptr.push(pat.len());
    }
    Ok(Supernodes {
        perm,
        begin: sn.supernode_begin().to_vec(),
        end: sn.supernode_end().to_vec(),
        pat_ptr,
        pat,
    })
}

impl MultifrontalLu {
    /// Orders and analyses the square pattern `a`.
    pub fn new(a: SymbolicSparseColMatRef<'_, usize>) -> Result<Self, String> {
        assert_eq!(a.nrows(), a.ncols(), "LU of a non-square matrix");
        let n = a.ncols();
        let a_nnz = a.compute_nnz();
        let Supernodes {
            perm,
            begin,
            end,
            pat_ptr,
            pat,
        } = supernodes(a)?;
        let pattern = |s: usize| &pat[pat_ptr[s]..pat_ptr[s + 1]];
        let mut perm_inv = vec![0usize; n];
        for (i, &p) in perm.iter().enumerate() {
            perm_inv[p] = i;
        }

        // B and Bᵀ with the A slot of each entry.
        let (mut b_ptr, mut b_row, mut b_src) = (vec![0usize], Vec::with_capacity(a_nnz), Vec::with_capacity(a_nnz));
        let a_ptr = a.col_ptr();
        for j in 0..n {
            let c = perm[j];
            let (lo, hi) = (a_ptr[c], a.col_nnz().map_or(a_ptr[c + 1], |nz| a_ptr[c] + nz[c]));
            for k in lo..hi {
                b_row.push(perm_inv[a.row_idx()[k]]);
                b_src.push(k);
            }
            b_ptr.push(b_row.len());
        }
        let mut bt_ptr = vec![0usize; n + 1];
        for &i in &b_row {
            bt_ptr[i + 1] += 1;
        }
        for i in 0..n {
            bt_ptr[i + 1] += bt_ptr[i];
        }
        let mut next = bt_ptr.clone();
        let (mut bt_col, mut bt_src) = (vec![0usize; b_row.len()], vec![0usize; b_row.len()]);
        for j in 0..n {
            for k in b_ptr[j]..b_ptr[j + 1] {
                let i = b_row[k];
                bt_col[next[i]] = j;
                bt_src[next[i]] = b_src[k];
                next[i] += 1;
            }
        }

        // Supernodal tree and its postorder.
        let ns = begin.len();
        let mut snode_of = vec![0usize; n];
        for s in 0..ns {
            snode_of[begin[s]..end[s]].fill(s);
        }
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); ns];
        let mut roots = Vec::new();
        for s in 0..ns {
            match pattern(s).first() {
                Some(&r) => children[snode_of[r]].push(s),
                None => roots.push(s),
            }
        }
        let mut order = Vec::with_capacity(ns);
        let mut todo: Vec<(usize, usize)> = Vec::new();
        for &r in &roots {
            todo.push((r, 0));
            while let Some(&mut (s, ref mut next_child)) = todo.last_mut() {
                if *next_child < children[s].len() {
                    let c = children[s][*next_child];
                    *next_child += 1;
                    todo.push((c, 0));
                } else {
                    order.push(s);
                    todo.pop();
                }
            }
        }
        assert_eq!(order.len(), ns, "supernodal tree is not a forest");

        // Check that each front holds its columns' entries and its children's patterns.
        let mut mark = vec![NONE; n];
        for s in 0..ns {
            for i in begin[s]..end[s] {
                mark[i] = s;
            }
            for &i in pattern(s) {
                mark[i] = s;
            }
            for j in begin[s]..end[s] {
                let below = b_row[b_ptr[j]..b_ptr[j + 1]]
                    .iter()
                    .chain(&bt_col[bt_ptr[j]..bt_ptr[j + 1]]);
                if below.filter(|&&i| i >= begin[s]).any(|&i| mark[i] != s) {
                    return Err("an entry of A lies outside its front".into());
                }
            }
            for &c in &children[s] {
                if pattern(c).iter().any(|&i| mark[i] != s) {
                    return Err("a child's pattern lies outside its parent's front".into());
                }
            }
        }

        let mut sn_pat_ptr = vec![0usize];
        let mut sn_pat = Vec::new();
        for &s in &order {
            sn_pat.extend_from_slice(pattern(s));
            sn_pat_ptr.push(sn_pat.len());
        }
        Ok(Self {
            n,
            a_nnz,
            sn_begin: order.iter().map(|&s| begin[s]).collect(),
            sn_end: order.iter().map(|&s| end[s]).collect(),
            sn_children: order.iter().map(|&s| children[s].len()).collect(),
            sn_pat_ptr,
            sn_pat,
            perm,
            b_ptr,
            b_row,
            b_src,
            bt_ptr,
            bt_col,
            bt_src,
            fronts: Vec::with_capacity(ns),
            ids: Vec::new(),
            val: Vec::new(),
            front: Vec::new(),
            front_rows: Vec::new(),
            front_cols: Vec::new(),
            stack: Vec::new(),
            stack_ids: Vec::new(),
            stack_val: Vec::new(),
            row_local: vec![NONE; n],
            col_local: vec![NONE; n],
            local: Vec::new(),
            w: vec![0.0; n],
            x: vec![0.0; n],
            xp: Vec::new(),
            xt: Vec::new(),
            factorised: false,
            counts: FactorCounts::default(),
        })
    }

    pub fn n(&self) -> usize {
        self.n
    }

    /// Numeric factorisation of `a`, which must have the analysed pattern.
    pub fn factorise(&mut self, a: SparseColMatRef<'_, usize, f64>, par: Par) -> Result<(), MultifrontalError> {
        self.factorised = false;
        if a.ncols() != self.n || a.nrows() != self.n || a.compute_nnz() != self.a_nnz {
            return Err(MultifrontalError::Pattern);
        }
        let av = a.val();
        self.fronts.clear();
        self.ids.clear();
        self.val.clear();
        self.stack.clear();
        self.stack_ids.clear();
        self.stack_val.clear();
        let mut counts = FactorCounts::default();
        for f in 0..self.sn_begin.len() {
            let (b, e) = (self.sn_begin[f], self.sn_end[f]);
            let pattern = &self.sn_pat[self.sn_pat_ptr[f]..self.sn_pat_ptr[f + 1]];
            let nch = self.sn_children[f];
            let first_child = self.stack.len() - nch;

            // Front rows and columns: the block, the children's delayed pivots, the pattern.
            self.front_rows.clear();
            self.front_cols.clear();
            self.front_rows.extend(b..e);
            self.front_cols.extend(b..e);
            for c in &self.stack[first_child..] {
                let ids = &self.stack_ids[c.ids..c.ids + 2 * c.m];
                self.front_rows.extend_from_slice(&ids[..c.delayed]);
                self.front_cols.extend_from_slice(&ids[c.m..c.m + c.delayed]);
            }
            let nfs = self.front_rows.len();
            self.front_rows.extend_from_slice(pattern);
            self.front_cols.extend_from_slice(pattern);
            let m = self.front_rows.len();
            for (k, &i) in self.front_rows.iter().enumerate() {
                self.row_local[i] = k;
            }
            for (k, &j) in self.front_cols.iter().enumerate() {
                self.col_local[j] = k;
            }
            counts.max_front = counts.max_front.max(m);

            // Assemble A's entries whose smaller index is in the block, then the children.
            // (Plain slices, so that the scatter loops keep their bases in registers.)
            self.front.clear();
            self.front.resize(m * m, 0.0);
            let fr = &mut self.front[..];
            let (row_local, col_local) = (&self.row_local[..], &self.col_local[..]);
            let (b_ptr, b_row, b_src) = (&self.b_ptr[..], &self.b_row[..], &self.b_src[..]);
            let (bt_ptr, bt_col, bt_src) = (&self.bt_ptr[..], &self.bt_col[..], &self.bt_src[..]);
            for j in b..e {
                let lj = col_local[j] * m;
                let col = &mut fr[lj..lj + m];
                for k in b_ptr[j]..b_ptr[j + 1] {
                    let i = b_row[k];
                    if i >= b {
                        col[row_local[i]] += av[b_src[k]];
                    }
                }
                let li = row_local[j];
                for k in bt_ptr[j]..bt_ptr[j + 1] {
                    let c = bt_col[k];
                    if c >= e {
                        fr[li + col_local[c] * m] += av[bt_src[k]];
                    }
                }
            }
            for c in &self.stack[first_child..] {
                let ids = &self.stack_ids[c.ids..c.ids + 2 * c.m];
                self.local.clear();
                self.local.extend(ids[..c.m].iter().map(|&i| row_local[i]));
                let cv = &self.stack_val[c.val..c.val + c.m * c.m];
                for (jj, col) in cv.chunks_exact(c.m).enumerate() {
                    let lj = col_local[ids[c.m + jj]] * m;
                    let dst = &mut fr[lj..lj + m];
                    for (&li, &v) in self.local.iter().zip(col) {
                        dst[li] += v;
                    }
                }
            }
            if let Some(c) = self.stack.get(first_child) {
                self.stack_ids.truncate(c.ids);
                self.stack_val.truncate(c.val);
            }
            self.stack.truncate(first_child);
            for &i in &self.front_rows {
                self.row_local[i] = NONE;
            }
            for &j in &self.front_cols {
                self.col_local[j] = NONE;
            }

            let npiv = partial_lu(
                &mut self.front,
                m,
                nfs,
                &mut self.front_rows,
                &mut self.front_cols,
                PIVOT_THRESHOLD,
                par,
            );
            if pattern.is_empty() && npiv < nfs {
                return Err(MultifrontalError::Singular {
                    column: self.perm[self.front_cols[npiv]],
                });
            }
            counts.delayed += nfs - npiv;
            counts.factor_nnz += npiv * m + npiv * (m - npiv);

            // Keep [L₁₁\U₁₁; L₂₁], U₁₂ and the ids; push the Schur complement.
            let fr = &self.front;
            let ff = FrontFactor {
                m,
                npiv,
                ids: self.ids.len(),
                val: self.val.len(),
            };
            self.ids.extend_from_slice(&self.front_rows);
            self.ids.extend_from_slice(&self.front_cols);
            self.val.extend_from_slice(&fr[..npiv * m]);
            for j in npiv..m {
                self.val.extend_from_slice(&fr[j * m..j * m + npiv]);
            }
            self.fronts.push(ff);
            let mc = m - npiv;
            if mc > 0 {
                let c = Contribution {
                    m: mc,
                    delayed: nfs - npiv,
                    ids: self.stack_ids.len(),
                    val: self.stack_val.len(),
                };
                self.stack_ids.extend_from_slice(&self.front_rows[npiv..]);
                self.stack_ids.extend_from_slice(&self.front_cols[npiv..]);
                for j in npiv..m {
                    self.stack_val.extend_from_slice(&fr[j * m + npiv..(j + 1) * m]);
                }
                self.stack.push(c);
            }
        }
        debug_assert!(self.stack.is_empty());
        self.counts = counts;
        self.factorised = true;
        Ok(())
    }

    /// Overwrites `rhs` with A⁻¹ rhs for the last factorised A.
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        assert!(self.factorised, "no factorisation to solve with");
        let n = self.n;
        assert_eq!(rhs.len(), n);
        for i in 0..n {
            self.w[i] = rhs[self.perm[i]];
        }
        // L y = P b, front by front; y stays in w at the pivot rows' ids. Each front's rows
        // are gathered, updated in place and scattered back.
        for f in &self.fronts {
            let (m, np) = (f.m, f.npiv);
            let rows = &self.ids[f.ids..f.ids + m];
            let l = &self.val[f.val..f.val + m * np];
            let t = &mut self.xp;
            t.clear();
            t.extend(rows.iter().map(|&i| self.w[i]));
            let (top, bottom) = t.split_at_mut(np);
            for j in 0..np {
                let y = top[j];
                if y != 0.0 {
                    for (ti, li) in top[j + 1..].iter_mut().zip(&l[j * m + j + 1..j * m + np]) {
                        *ti -= li * y;
                    }
                }
            }
            if np * (m - np) >= DENSE_SOLVE {
                let l21 = MatRef::from_column_major_slice(l, m, np).subrows(np, m - np);
                let bottom = MatMut::from_column_major_slice_mut(bottom, m - np, 1);
                matmul(
                    bottom,
                    Accum::Add,
                    l21,
                    MatRef::from_column_major_slice(top, np, 1),
                    -1.0,
                    Par::Seq,
                );
            } else {
                for (j, &y) in top.iter().enumerate() {
                    if y != 0.0 {
                        for (ti, li) in bottom.iter_mut().zip(&l[j * m + np..(j + 1) * m]) {
                            *ti -= li * y;
                        }
                    }
                }
            }
            for (&i, &ti) in rows.iter().zip(t.iter()) {
                self.w[i] = ti;
            }
        }
        // U x = y, fronts in reverse.
        for f in self.fronts.iter().rev() {
            let (m, np) = (f.m, f.npiv);
            let rows = &self.ids[f.ids..f.ids + m];
            let cols = &self.ids[f.ids + m..f.ids + 2 * m];
            let lu = &self.val[f.val..f.val + m * np];
            let u12 = &self.val[f.val + m * np..f.val + m * np + np * (m - np)];
            let t = &mut self.xp;
            t.clear();
            t.extend(rows[..np].iter().map(|&i| self.w[i]));
            if np * (m - np) >= DENSE_SOLVE {
                let xt = &mut self.xt;
                xt.clear();
                xt.extend(cols[np..].iter().map(|&c| self.x[c]));
                let u12 = MatRef::from_column_major_slice(u12, np, m - np);
                let xt = MatRef::from_column_major_slice(&xt[..], m - np, 1);
                matmul(
                    MatMut::from_column_major_slice_mut(&mut t[..], np, 1),
                    Accum::Add,
                    u12,
                    xt,
                    -1.0,
                    Par::Seq,
                );
            } else {
                for (&c, col) in cols[np..].iter().zip(u12.chunks_exact(np.max(1))) {
                    let xv = self.x[c];
                    if xv != 0.0 {
                        for (ti, u) in t.iter_mut().zip(col) {
                            *ti -= u * xv;
                        }
                    }
                }
            }
            for j in (0..np).rev() {
                let col = &lu[j * m..j * m + j + 1];
                let xj = t[j] / col[j];
                t[j] = xj;
                if xj != 0.0 {
                    for (ti, u) in t[..j].iter_mut().zip(col) {
                        *ti -= u * xj;
                    }
                }
            }
            for (&j, &ti) in cols[..np].iter().zip(t.iter()) {
                self.x[j] = ti;
            }
        }
        for j in 0..n {
            rhs[self.perm[j]] = self.x[j];
        }
    }
}

fn swap_rows(f: &mut [f64], m: usize, a: usize, b: usize) {
    if a != b {
        for j in 0..m {
            f.swap(a + j * m, b + j * m);
        }
    }
}

fn swap_cols(f: &mut [f64], m: usize, a: usize, b: usize) {
    if a != b {
        let (lo, hi) = (a.min(b), a.max(b));
        let (left, right) = f.split_at_mut(hi * m);
        left[lo * m..(lo + 1) * m].swap_with_slice(&mut right[..m]);
    }
}

/// Partial LU of the m × m column-major front `f` whose first `nfs` rows and columns are
/// fully summed: eliminates as many of those columns as threshold partial pivoting among
/// those rows allows, with the pivots moved to the leading rows and columns (`rows`,
/// `cols`: the ids, permuted alike), and leaves the Schur complement in the trailing
/// block. Unpivoted fully-summed rows and columns end at positions [npiv, nfs). Returns
/// npiv.
fn partial_lu(
    f: &mut [f64],
    m: usize,
    nfs: usize,
    rows: &mut [usize],
    cols: &mut [usize],
    threshold: f64,
    par: Par,
) -> usize {
    let mut p = 0;
    // Candidate columns [p, end); [end, nfs) were rejected and have all updates so far.
    let mut end = nfs;
    let mut pivots_since_reject = false;
    loop {
        while p < end {
            let q = (p + PANEL).min(end);
            let mut k = p;
            // Untried columns of the panel: [k, qe); rejected ones: [qe, q).
            let mut qe = q;
            while k < qe {
                let col = &f[k * m..(k + 1) * m];
                let (mut imax, mut vmax) = (k, -1.0f64);
                for (i, v) in col.iter().enumerate().take(nfs).skip(k) {
                    if v.abs() > vmax {
                        (imax, vmax) = (i, v.abs());
                    }
                }
                let vall = col[nfs..].iter().fold(vmax, |a, v| a.max(v.abs()));
                if vmax > 0.0 && vmax >= threshold * vall {
                    swap_rows(f, m, k, imax);
                    rows.swap(k, imax);
                    let inv = 1.0 / f[k + k * m];
                    for v in &mut f[k * m + k + 1..(k + 1) * m] {
                        *v *= inv;
                    }
                    let (left, right) = f.split_at_mut((k + 1) * m);
                    let l = &left[k * m + k + 1..];
                    for j in 0..q - k - 1 {
                        let c = &mut right[j * m..(j + 1) * m];
                        let ukj = c[k];
                        if ukj != 0.0 {
                            for (ci, li) in c[k + 1..].iter_mut().zip(l) {
                                *ci -= li * ukj;
                            }
                        }
                    }
                    k += 1;
                } else {
                    qe -= 1;
                    swap_cols(f, m, k, qe);
                    cols.swap(k, qe);
                }
            }
            // Pivots [p, k); the rest of the front gets their update.
            let np = k - p;
            if np > 0 {
                pivots_since_reject = true;
                if q < m {
                    let mat = MatMut::from_column_major_slice_mut(&mut f[..], m, m);
                    let (left, right) = mat.split_at_col_mut(q);
                    let l11 = left.rb().submatrix(p, p, np, np);
                    let l21 = left.rb().submatrix(k, p, m - k, np);
                    let (top, bottom) = right.split_at_row_mut(k);
                    let mut u12 = top.subrows_mut(p, np);
                    solve_unit_lower_triangular_in_place(l11, u12.rb_mut(), par);
                    matmul(bottom, Accum::Add, l21, u12.rb(), -1.0, par);
                }
            }
            // Rejected columns [k, q) go to the end of the candidates.
            let mut t = end;
            for c in (k..q).rev() {
                t -= 1;
                if c != t {
                    swap_cols(f, m, c, t);
                    cols.swap(c, t);
                }
            }
            end -= q - k;
            p = k;
        }
        if end == nfs || !pivots_since_reject {
            return p;
        }
        // Retry the rejected columns once more pivots have changed them.
        end = nfs;
        pivots_since_reject = false;
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use faer::sparse::SparseColMat;

    /// Tiny xorshift generator: reproducible values without a dependency.
    pub(crate) struct Rng(pub u64);
    impl Rng {
        pub(crate) fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Column-major dense copy of a sparse matrix, for reference products.
    fn apply(a: SparseColMatRef<'_, usize, f64>, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; a.nrows()];
        for j in 0..a.ncols() {
            for (i, v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
                y[i] += v * x[j];
            }
        }
        y
    }

    /// A k × k grid with `fields` interleaved unknowns per node, coupled with the 9-point
    /// neighbours: field 0 a Laplacian with a random skew part, the other fields coupled
    /// to it antisymmetrically with a tiny (but nonzero) diagonal, like a u–p system.
    pub(crate) fn saddle(k: usize, fields: usize, seed: u64) -> SparseColMat<usize, f64> {
        let mut rng = Rng(seed);
        let n = k * k * fields;
        let mut t = Vec::new();
        let id = |x: usize, y: usize, f: usize| (y * k + x) * fields + f;
        for y in 0..k {
            for x in 0..k {
                for dy in -1i64..=1 {
                    for dx in -1i64..=1 {
                        let (x2, y2) = (x as i64 + dx, y as i64 + dy);
                        if x2 < 0 || y2 < 0 || x2 >= k as i64 || y2 >= k as i64 {
                            continue;
                        }
                        let (x2, y2) = (x2 as usize, y2 as usize);
                        let same = dx == 0 && dy == 0;
                        for f in 0..fields {
                            for g in 0..fields {
                                let (i, j) = (id(x, y, f), id(x2, y2, g));
                                let v = match (f, g) {
                                    (0, 0) if same => 8.0 + rng.next(),
                                    (0, 0) => -1.0 + 0.6 * (rng.next() - 0.5),
                                    _ if f == g && same => 1e-9 * (1.0 + rng.next()),
                                    _ if f == g => 0.0,
                                    _ if same => 0.0,
                                    (0, _) => (dx + 2 * dy) as f64 * (1.0 + 0.3 * rng.next()),
                                    (_, 0) => -(dx + 2 * dy) as f64 * (1.0 + 0.3 * rng.next()),
                                    _ => 0.5 * (rng.next() - 0.5),
                                };
                                t.push(faer::sparse::Triplet::new(i, j, v));
                            }
                        }
                    }
                }
            }
        }
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    fn check(a: SparseColMatRef<'_, usize, f64>, lu: &mut MultifrontalLu, seed: u64) -> f64 {
        let mut rng = Rng(seed);
        let n = a.nrows();
        let x0: Vec<f64> = (0..n).map(|_| rng.next() - 0.5).collect();
        let b = apply(a, &x0);
        lu.factorise(a, Par::Seq).unwrap();
        let mut x = b.clone();
        lu.solve_in_place(&mut x);
        let r = apply(a, &x);
        let num: f64 = r.iter().zip(&b).map(|(r, b)| (r - b).powi(2)).sum::<f64>().sqrt();
        num / b.iter().map(|b| b * b).sum::<f64>().sqrt()
    }

    #[test]
    fn solves_saddle_point_systems_with_delayed_pivots() {
        for (k, fields) in [(3, 1), (6, 2), (12, 3), (25, 3)] {
            let a = saddle(k, fields, 7 + k as u64);
            let mut lu = MultifrontalLu::new(a.symbolic()).unwrap();
            for seed in 1..3 {
                let rel = check(a.as_ref(), &mut lu, seed);
                assert!(rel < 1e-12, "k {k}, fields {fields}: residual {rel:e}");
            }
            if fields > 1 {
                assert!(lu.counts.delayed > 0, "no delayed pivots for k {k}");
            }
        }
    }

    #[test]
    fn zero_column_is_singular() {
        let mut a = saddle(5, 2, 3);
        let j = 17;
        let (lo, hi) = (a.symbolic().col_ptr()[j], a.symbolic().col_ptr()[j + 1]);
        a.val_mut()[lo..hi].fill(0.0);
        let mut lu = MultifrontalLu::new(a.symbolic()).unwrap();
        assert_eq!(
            lu.factorise(a.as_ref(), Par::Seq),
            Err(MultifrontalError::Singular { column: j })
        );
    }
}
