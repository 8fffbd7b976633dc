//! Restarted GMRES with right preconditioning, for a matrix close to one whose
//! factorisation is at hand: the coupled HM Jacobian preconditioned by the LDLᵀ of its
//! symmetric part (`linsolve`). Right preconditioning keeps the monitored residual the
//! true ‖b − A x‖, so convergence means the same as for a direct solve.

/// Workspace for one system size; reused across solves so that no call allocates.
#[derive(Default)]
pub struct Gmres {
    n: usize,
    restart: usize,
    /// Krylov basis, `restart + 1` vectors of length `n`, one after the other.
    basis: Vec<f64>,
    /// Hessenberg matrix, column-major (restart + 1) × restart.
    hess: Vec<f64>,
    cs: Vec<f64>,
    sn: Vec<f64>,
    g: Vec<f64>,
    w: Vec<f64>,
    z: Vec<f64>,
}

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GmresOutcome {
    pub iterations: usize,
    /// ‖b − A x‖ / ‖b‖ at the end.
    pub relative_residual: f64,
    pub converged: bool,
}

impl Gmres {
    pub fn new(n: usize, restart: usize) -> Self {
        let mut g = Gmres::default();
        g.resize(n, restart);
        g
    }

    fn resize(&mut self, n: usize, restart: usize) {
        if self.n == n && self.restart == restart {
            return;
        }
        self.n = n;
        self.restart = restart;
        self.basis = vec![0.0; (restart + 1) * n];
        self.hess = vec![0.0; (restart + 1) * restart];
        self.cs = vec![0.0; restart];
        self.sn = vec![0.0; restart];
        self.g = vec![0.0; restart + 1];
        self.w = vec![0.0; n];
        self.z = vec![0.0; n];
    }

    /// Solves A x = b from the initial guess in `x`, stopping at ‖b − A x‖ ≤ tol ‖b‖ or
    /// after `max_iterations` (counting across restarts). `matvec(v, y)` sets y = A v and
    /// `precond(v)` overwrites v with M⁻¹ v.
    pub fn solve(
        &mut self,
        matvec: &mut impl FnMut(&[f64], &mut [f64]),
        precond: &mut impl FnMut(&mut [f64]),
        b: &[f64],
        x: &mut [f64],
        tol: f64,
        max_iterations: usize,
    ) -> GmresOutcome {
        let n = b.len();
        let m = self.restart;
        self.resize(n, m);
        let bnorm = norm(b);
        if bnorm == 0.0 {
            x.fill(0.0);
            return GmresOutcome {
                iterations: 0,
                relative_residual: 0.0,
                converged: true,
            };
        }
        let mut iterations = 0;
        loop {
            // r = b − A x into basis vector 0.
            matvec(x, &mut self.w);
            let (v0, _) = self.basis.split_at_mut(n);
            for i in 0..n {
                v0[i] = b[i] - self.w[i];
            }
            let beta = norm(v0);
            let rel = beta / bnorm;
            if rel <= tol || iterations >= max_iterations || !rel.is_finite() {
                return GmresOutcome {
                    iterations,
                    relative_residual: rel,
                    converged: rel <= tol,
                };
            }
            v0.iter_mut().for_each(|v| *v /= beta);
            self.g.fill(0.0);
            self.g[0] = beta;
            let mut k = 0;
            while k < m && iterations < max_iterations {
                // w = A M⁻¹ v_k, orthogonalised against v_0..v_k (modified Gram–Schmidt).
                self.z.copy_from_slice(&self.basis[k * n..(k + 1) * n]);
                precond(&mut self.z);
                matvec(&self.z, &mut self.w);
                let col = &mut self.hess[k * (m + 1)..(k + 1) * (m + 1)];
                for j in 0..=k {
                    let vj = &self.basis[j * n..(j + 1) * n];
                    let h = dot(&self.w, vj);
                    col[j] = h;
                    for (wi, vi) in self.w.iter_mut().zip(vj) {
                        *wi -= h * vi;
                    }
                }
                let hn = norm(&self.w);
                col[k + 1] = hn;
                if hn > 0.0 {
                    let next = &mut self.basis[(k + 1) * n..(k + 2) * n];
                    for (vi, wi) in next.iter_mut().zip(&self.w) {
                        *vi = wi / hn;
                    }
                }
                // Earlier rotations, then a new one that zeroes col[k + 1].
                for j in 0..k {
                    let (a, c) = (col[j], col[j + 1]);
                    col[j] = self.cs[j] * a + self.sn[j] * c;
                    col[j + 1] = -self.sn[j] * a + self.cs[j] * c;
                }
                let r = col[k].hypot(col[k + 1]);
                let (c, s) = if r == 0.0 {
                    (1.0, 0.0)
                } else {
                    (col[k] / r, col[k + 1] / r)
                };
                self.cs[k] = c;
                self.sn[k] = s;
                col[k] = r;
                col[k + 1] = 0.0;
                self.g[k + 1] = -s * self.g[k];
                self.g[k] *= c;
                k += 1;
                iterations += 1;
                if self.g[k].abs() / bnorm <= tol || hn == 0.0 {
                    break;
                }
            }
            // y = H⁻¹ g (upper triangular), x += M⁻¹ V y.
            for i in (0..k).rev() {
                let mut s = self.g[i];
                for j in i + 1..k {
                    s -= self.hess[j * (m + 1) + i] * self.g[j];
                }
                self.g[i] = s / self.hess[i * (m + 1) + i];
            }
            self.z.fill(0.0);
            for j in 0..k {
                let y = self.g[j];
                for (zi, vi) in self.z.iter_mut().zip(&self.basis[j * n..(j + 1) * n]) {
                    *zi += y * vi;
                }
            }
            precond(&mut self.z);
            for (xi, zi) in x.iter_mut().zip(&self.z) {
                *xi += zi;
            }
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A nonsymmetric tridiagonal (convection–diffusion) matrix.
    fn apply(n: usize, v: &[f64], y: &mut [f64]) {
        for i in 0..n {
            let mut s = 4.0 * v[i];
            if i > 0 {
                s -= 1.5 * v[i - 1];
            }
            if i + 1 < n {
                s -= 0.5 * v[i + 1];
            }
            y[i] = s;
        }
    }

    #[test]
    fn solves_a_nonsymmetric_system_with_and_without_restarts() {
        let n = 60;
        let x_true: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut b = vec![0.0; n];
        apply(n, &x_true, &mut b);
        for restart in [5, 80] {
            let mut g = Gmres::new(n, restart);
            let mut x = vec![0.0; n];
            let out = g.solve(&mut |v, y| apply(n, v, y), &mut |_| {}, &b, &mut x, 1e-12, 500);
            assert!(out.converged, "{out:?}");
            let mut r = vec![0.0; n];
            apply(n, &x, &mut r);
            let res = r.iter().zip(&b).map(|(a, c)| (a - c).powi(2)).sum::<f64>().sqrt() / norm(&b);
            assert!(res <= 1e-12 * 1.01, "restart {restart}: true residual {res}");
            assert!(x.iter().zip(&x_true).all(|(a, c)| (a - c).abs() < 1e-9));
        }
    }

    #[test]
    fn an_exact_preconditioner_converges_in_one_iteration() {
        // M = A's diagonal part for a diagonal A: M⁻¹ A = I.
        let n = 20;
        let diag: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
        let b: Vec<f64> = (0..n).map(|i| (i as f64).cos()).collect();
        let mut x = vec![0.0; n];
        let out = Gmres::new(n, 10).solve(
            &mut |v, y| y.iter_mut().zip(v).zip(&diag).for_each(|((y, v), d)| *y = d * v),
            &mut |v| v.iter_mut().zip(&diag).for_each(|(v, d)| *v /= d),
            &b,
            &mut x,
            1e-14,
            10,
        );
        assert_eq!(out.iterations, 1, "{out:?}");
        assert!(x.iter().zip(&b).zip(&diag).all(|((x, b), d)| (x - b / d).abs() < 1e-14));
    }

    #[test]
    fn reports_no_convergence_within_the_budget() {
        let n = 60;
        let b = vec![1.0; n];
        let mut x = vec![0.0; n];
        let out = Gmres::new(n, 3).solve(&mut |v, y| apply(n, v, y), &mut |_| {}, &b, &mut x, 1e-14, 4);
        assert!(!out.converged && out.iterations == 4, "{out:?}");
        assert!(out.relative_residual > 1e-14 && out.relative_residual < 1.0);
    }
}
