//! Extrapolation of a linearly converging fixed-point iteration to its limit, taken only
//! once the iteration shows one dominant mode.
//!
//! Where a crack grows at a rate the step resolves, the staggered passes of d converge
//! linearly with a steady ratio (ρ ≈ 0.67–0.75 on `water_isotropic_rfc`'s ci profile):
//! every increment f_k = D(x_k) − x_k is, to a few per cent, ρ times the one before, over
//! 10–20 passes; where passes crawl into the cap (`water_zeta`'s (5,7) cases) the ratio is
//! 0.9–0.98. For such an iteration the limit is D(x_k) + ρ/(1 − ρ) f_k (Aitken's Δ²
//! applied to the mode). The guard takes it only when two successive ratios agree and the
//! increment is that multiple of the last one node by node, so the stick-slip passes,
//! whose increments change direction from pass to pass, are left alone. The extrapolated
//! iterate is a start for the next pass, not a change of the equations: the attempt still
//! ends on the staggered scheme's convergence test, with the ratio the extrapolation used
//! as the least contraction it may assume.

/// Two successive ratios agree within this.
const RATIO_AGREEMENT: f64 = 0.05;
/// The increment matches ρ times the last one to this fraction of its largest entry.
const MODE_AGREEMENT: f64 = 0.1;
/// Ratios outside this range are not extrapolated: below it the iteration converges fast
/// on its own, above it a crawl's extrapolation would be amplified 1/(1 − ρ) times.
const RATIO_RANGE: (f64, f64) = (0.2, 0.95);

/// How far an extrapolation jumps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reach {
    /// To the mode's limit.
    Limit,
    /// To where this many more passes of the mode would take the iterate. With a monotone
    /// history every iterate's force stays in the history; the plain passes approach the
    /// limit along the mode, so a jump no further than they would go adds no force to the
    /// history that they would not add too (to the accuracy of the one-mode picture).
    Passes(i32),
}

/// The reach of an extrapolation under a monotone history (`solver.monotone_history`).
/// On `water_isotropic_gfc` σ0 = 3 MPa (ci mesh, resolved steps) 5 passes and the limit
/// gave the same peaks to 3e-3 MPa (1 104 and 1 043 passes, against 1 586 plain).
pub const MONOTONE_REACH: Reach = Reach::Passes(5);

/// The state of one attempt's extrapolation.
#[derive(Debug, Default)]
pub struct ModeExtrapolation {
    last: Vec<f64>,
    have_last: bool,
    last_ratio: Option<f64>,
    /// The ratio of the last extrapolation of this attempt.
    pub used_ratio: Option<f64>,
    /// Extrapolations taken in this attempt.
    pub taken: usize,
}

impl ModeExtrapolation {
    /// Forgets the attempt's increments and count (a new attempt).
    pub fn reset(&mut self) {
        self.have_last = false;
        self.last_ratio = None;
        self.used_ratio = None;
        self.taken = 0;
    }

    /// The increment before `dd` that the convergence test assumes: the measured `prev`,
    /// or `dd / ρ` if that is smaller, ρ being the ratio of the attempt's last
    /// extrapolation (a jump to the limit makes the next increment small without the
    /// iteration contracting faster).
    pub fn assumed_prev(&self, dd: f64, prev: f64) -> f64 {
        self.used_ratio.map_or(prev, |r| prev.min(dd / r))
    }

    /// Given the iterate `x` and its image `g` = D(x), replaces `g` by the extrapolated
    /// iterate (its limit, or `n` passes on: [`Reach`]) when the increments show one
    /// dominant mode; returns the ratio used.
    pub fn next(&mut self, x: &[f64], g: &mut [f64], reach: Reach) -> Option<f64> {
        if self.last.len() != x.len() {
            self.last = vec![0.0; x.len()];
            self.have_last = false;
        }
        let mut ratio = None;
        if self.have_last {
            let (mut num, mut den) = (0.0, 0.0);
            for ((gv, xv), lv) in g.iter().zip(x).zip(&self.last) {
                num += (gv - xv) * lv;
                den += lv * lv;
            }
            if den > 0.0 {
                ratio = Some(num / den);
            }
        }
        let taken = match (ratio, self.last_ratio) {
            (Some(r), Some(r0)) if (r - r0).abs() <= RATIO_AGREEMENT && r > RATIO_RANGE.0 && r < RATIO_RANGE.1 => {
                let (mut fmax, mut misfit) = (0.0f64, 0.0f64);
                for ((gv, xv), lv) in g.iter().zip(x).zip(&self.last) {
                    let f = gv - xv;
                    fmax = fmax.max(f.abs());
                    misfit = misfit.max((f - r * lv).abs());
                }
                (misfit <= MODE_AGREEMENT * fmax).then_some(r)
            }
            _ => None,
        };
        for ((lv, gv), xv) in self.last.iter_mut().zip(g.iter()).zip(x) {
            *lv = gv - xv;
        }
        self.have_last = true;
        self.last_ratio = ratio;
        let r = taken?;
        // The increments after g are ρ f, ρ² f, …: their sum to the limit, or of the first n.
        let w = match reach {
            Reach::Limit => r / (1.0 - r),
            Reach::Passes(n) => r * (1.0 - r.powi(n)) / (1.0 - r),
        };
        for (gv, lv) in g.iter_mut().zip(&self.last) {
            *gv = (*gv + w * lv).clamp(0.0, 1.0);
        }
        // The next increments start a new sequence: the jump is not one of them.
        self.have_last = false;
        self.last_ratio = None;
        self.used_ratio = Some(self.used_ratio.map_or(r, |u: f64| u.max(r)));
        self.taken += 1;
        Some(r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A linear iteration x ← x* + ρ (x − x*) reaches its limit in one extrapolation once
    /// two ratios agree.
    #[test]
    fn a_linear_iteration_jumps_to_its_limit() {
        let limit = [0.3, 0.5, 0.1];
        let rho = 0.7;
        let mut x = vec![0.0, 0.0, 0.0];
        let mut ex = ModeExtrapolation::default();
        let mut jumps = Vec::new();
        for k in 0..4 {
            let mut g: Vec<f64> = x.iter().zip(&limit).map(|(x, l)| l + rho * (x - l)).collect();
            if let Some(r) = ex.next(&x, &mut g, Reach::Limit) {
                jumps.push((k, r));
            }
            x = g;
        }
        assert_eq!(jumps.len(), 1, "{jumps:?}");
        assert_eq!(jumps[0].0, 2, "the third increment gives the second ratio");
        assert!((jumps[0].1 - rho).abs() < 1e-12);
        for (a, b) in x.iter().zip(&limit) {
            assert!((a - b).abs() < 1e-12, "{x:?}");
        }
    }

    /// A jump of reach n lands where n more plain passes of a linear iteration would be.
    #[test]
    fn a_bounded_jump_lands_on_a_later_plain_iterate() {
        let (limit, rho, n) = ([0.3, 0.5, 0.1], 0.9, 5);
        let pass = |x: &[f64]| -> Vec<f64> { x.iter().zip(&limit).map(|(x, l)| l + rho * (x - l)).collect() };
        let mut plain = vec![vec![0.0; 3]];
        for _ in 0..3 + n as usize {
            let next = pass(plain.last().unwrap());
            plain.push(next);
        }
        let mut ex = ModeExtrapolation::default();
        let mut x = plain[0].clone();
        for k in 0..3 {
            let mut g = pass(&x);
            let r = ex.next(&x, &mut g, Reach::Passes(n));
            assert_eq!(r.is_some(), k == 2, "pass {k}");
            x = g;
        }
        // The jump came at the third image, plain[3]; it lands on plain[3 + n].
        for (a, b) in x.iter().zip(&plain[3 + n as usize]) {
            assert!((a - b).abs() < 1e-12, "{x:?} against {:?}", plain[3 + n as usize]);
        }
        assert!(x.iter().zip(&limit).all(|(a, l)| a < l), "short of the limit: {x:?}");
    }

    /// Increments that turn from pass to pass (two modes of comparable size) are left alone.
    #[test]
    fn two_modes_are_not_extrapolated() {
        let limit = [0.5, 0.5];
        // Modes (1, 1) with ρ = 0.7 and (1, −1) with ρ = −0.6, of equal size at the start.
        let mut e = [0.2, 0.0];
        let mut ex = ModeExtrapolation::default();
        for _ in 0..6 {
            let x: Vec<f64> = limit.iter().zip(&e).map(|(l, e)| l + e).collect();
            let (a, b) = ((e[0] + e[1]) / 2.0, (e[0] - e[1]) / 2.0);
            e = [0.7 * a - 0.6 * b, 0.7 * a + 0.6 * b];
            let mut g: Vec<f64> = limit.iter().zip(&e).map(|(l, e)| l + e).collect();
            assert_eq!(ex.next(&x, &mut g, Reach::Limit), None);
        }
        assert_eq!(ex.taken, 0);
    }
}
