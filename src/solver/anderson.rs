//! Anderson acceleration (type II) of a fixed-point iteration x ← G(x), used on the
//! phase field of the staggered scheme: when a crack grows unstably, the plain iteration
//! crawls (each pass adds a little to d); mixing the last few iterates by least squares
//! reaches the fixed point in far fewer passes.

use nalgebra::{DMatrix, DVector};
use std::collections::VecDeque;

pub struct Anderson {
    depth: usize,
    df: VecDeque<Vec<f64>>,
    dg: VecDeque<Vec<f64>>,
    last: Option<(Vec<f64>, Vec<f64>)>,
}

impl Anderson {
    /// Mixes up to `depth` previous iterates (0: plain fixed-point iteration).
    pub fn new(depth: usize) -> Self {
        Self {
            depth,
            df: VecDeque::new(),
            dg: VecDeque::new(),
            last: None,
        }
    }

    /// Forgets the history (at the start of each time step).
    pub fn reset(&mut self) {
        self.df.clear();
        self.dg.clear();
        self.last = None;
    }

    /// The next iterate from the current one `x` and its image `g = G(x)`, into `out`.
    pub fn next(&mut self, x: &[f64], g: &[f64], out: &mut [f64]) {
        let f: Vec<f64> = g.iter().zip(x).map(|(g, x)| g - x).collect();
        if self.depth == 0 {
            out.copy_from_slice(g);
            return;
        }
        if let Some((lf, lg)) = self.last.take() {
            self.df.push_back(f.iter().zip(&lf).map(|(a, b)| a - b).collect());
            self.dg.push_back(g.iter().zip(&lg).map(|(a, b)| a - b).collect());
            if self.df.len() > self.depth {
                self.df.pop_front();
                self.dg.pop_front();
            }
        }
        self.last = Some((f.clone(), g.to_vec()));
        out.copy_from_slice(g);
        let m = self.df.len();
        if m == 0 {
            return;
        }
        // γ = argmin ‖f − ΔF γ‖ through the normal equations, lightly regularised.
        let mut a = DMatrix::<f64>::zeros(m, m);
        let mut b = DVector::<f64>::zeros(m);
        for i in 0..m {
            b[i] = dot(&self.df[i], &f);
            for j in 0..=i {
                let v = dot(&self.df[i], &self.df[j]);
                a[(i, j)] = v;
                a[(j, i)] = v;
            }
        }
        let reg = 1e-10 * (0..m).map(|i| a[(i, i)]).sum::<f64>().max(f64::MIN_POSITIVE);
        for i in 0..m {
            a[(i, i)] += reg;
        }
        let Some(gamma) = a.cholesky().map(|c| c.solve(&b)) else {
            return;
        };
        for (i, dg) in self.dg.iter().enumerate() {
            for (o, d) in out.iter_mut().zip(dg) {
                *o -= gamma[i] * d;
            }
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x ← A x + b with a slow contraction (spectral radius 0.995): Anderson(5) needs at
    /// least five times fewer passes than the plain iteration to reach 1e-8.
    #[test]
    fn accelerates_a_slow_linear_contraction() {
        let n = 50;
        let g = |x: &[f64]| -> Vec<f64> {
            (0..n)
                .map(|i| 0.995 * x[i] * (1.0 - i as f64 / (2.0 * n as f64)) + 0.01 * (i as f64).sin())
                .collect()
        };
        let solve = |depth: usize| -> usize {
            let mut acc = Anderson::new(depth);
            let mut x = vec![0.0; n];
            let mut next = vec![0.0; n];
            for k in 1..10_000 {
                let gx = g(&x);
                let res = gx.iter().zip(&x).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                if res < 1e-8 {
                    return k;
                }
                acc.next(&x, &gx, &mut next);
                std::mem::swap(&mut x, &mut next);
            }
            10_000
        };
        let (plain, fast) = (solve(0), solve(5));
        println!("passes: plain {plain}, Anderson(5) {fast}");
        assert!(plain > 500 && 5 * fast < plain, "plain {plain}, Anderson {fast}");
    }
}
