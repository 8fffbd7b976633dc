//! The staggered scheme of Sect. 5.1 (Fig. 4): one attempted step of the time loop of
//! [`super::simulation`].
//!
//! Each attempt iterates: Newton on the HM unknowns with d frozen → history
//! H = max(Hₙ, driving force) → linear phase-field solve, until the estimated distance of
//! d from the fixed point is below `d_tol`, and then solves the HM state at that d. An
//! attempt that reaches the iteration cap is reported with its last max|Δd|, from which
//! the step controller tells a crawl from a jump (`SolverSettings::stall_factor`).
//!
//! At the minimum step, where the step cannot be cut, a crack that grows unstably at fixed
//! load gets `MIN_STEP_CAP_FACTOR` times the iterations, and the history keeps the largest
//! driving force of all the step's iterations rather than the latest one's, so that d
//! cannot fall back between iterations. Without that, the fracture of
//! `studies/drafts/breakthrough_rfc3.yaml` did not converge through its last ligament to
//! the drained side in 300 iterations (max|Δd| stayed about 0.1).
//!
//! With `solver.extrapolation` (opt-in) the passes of d jump to their limit once they
//! converge linearly with one dominant mode, or with `monotone_history` only as far as a
//! few more passes would go ([`crate::solver::extrapolate`]); the convergence test then
//! assumes at least the ratio that jump used.
//!
//! The first HM iterate of a step extrapolates the last accepted step's rate (from the
//! accepted state when Newton fails from there), and Newton asks GMRES only for the
//! accuracy its next correction needs (`newton::FORCING`); both shorten the path to the
//! same accepted state. Two further shortcuts were measured and dropped, because they
//! changed the path and the results of `water_isotropic_rfc`'s ci profile:
//! - a single Newton correction per staggered iteration far from the fixed point (40 %
//!   fewer HM factorisations through crack onset on the paper's mesh) left the HM state far
//!   enough from equilibrium that converged solves after it failed (σ0 = 3 MPa: two Newton
//!   failures, 38 steps against 31, p_inj at 1000 s 4.410 against 4.414 MPa);
//! - ending a first attempt as soon as d had changed by more than `max_dd` (a third fewer
//!   staggered iterations there) loses the converged Δd that recognises a crack jump, and
//!   σ0 = 5 MPa then crawled through its onset at `dt_min` (125 steps against 30, peak1
//!   6.78 against 6.61 MPa).

use crate::model::phase_field::PhaseFieldInput;
use crate::solver::extrapolate::Reach;
use crate::solver::simulation::{max_change, update_history, Attempt, AttemptError, Simulation, SolverSettings};
use std::time::Instant;

/// Whether a linearly converging fixed-point iteration whose last two increments (max
/// norm) were `dd` and `dd_prev` is within `tol` of its limit. The distance left is about
/// dd·ρ/(1 − ρ) with ρ = dd/dd_prev, so a crawl (ρ near 1) is not mistaken for convergence;
/// increments below tol/100 count as converged whatever ρ (round-off level). A first
/// increment (no `dd_prev`) above that says nothing about ρ, so it is not convergence.
pub fn fixed_point_converged(dd: f64, dd_prev: f64, tol: f64) -> bool {
    if dd > tol {
        return false;
    }
    if dd <= 0.01 * tol {
        return true;
    }
    if !dd_prev.is_finite() {
        return false;
    }
    let rho = dd / dd_prev;
    rho < 1.0 && dd * rho / (1.0 - rho) <= tol
}

impl Simulation {
    /// One staggered solve over `dt` into the trial buffers, of at most `cap` iterations.
    /// With `monotone` the history keeps the largest driving force of all iterations
    /// (otherwise that of the latest one), so that d cannot fall back between iterations.
    /// With `reach` the passes are extrapolated ([`crate::solver::extrapolate`]).
    pub(super) fn attempt(
        &mut self,
        dt: f64,
        mut cap: usize,
        monotone: bool,
        reach: Option<Reach>,
    ) -> Result<Attempt, AttemptError> {
        let s = self.settings;
        self.start_trial(dt);
        self.anderson.reset();
        let mut newton_iterations = 0;
        let mut last_dd = f64::INFINITY;
        let mut prev_dd = f64::INFINITY;
        let mut it = 0;
        while another_pass(
            it,
            cap,
            last_dd,
            self.extrapolation.assumed_prev(last_dd, prev_dd),
            s.d_tol,
        ) {
            it += 1;
            let report = self
                .solve_hm(dt, it == 1, true)
                .map_err(|e| format!("staggered iteration {it}: {e}"))?;
            newton_iterations += report.iterations;
            self.times.staggered_iterations += 1;
            if fixed_point_converged(last_dd, self.extrapolation.assumed_prev(last_dd, prev_dd), s.d_tol) {
                return Ok(Attempt {
                    iterations: it - 1,
                    newton_iterations,
                    monolithic: false,
                });
            }
            let t = Instant::now();
            self.pf
                .driving_force(&self.hm, &self.x_trial, &self.d_trial, &mut self.force);
            update_history(&mut self.h_trial, &self.force, &self.state.history, monotone);
            self.times.driving_force_s += t.elapsed().as_secs_f64();
            let t = Instant::now();
            self.pf
                .solve(
                    &self.hm.geometry,
                    &self.hm.setup.mesh,
                    PhaseFieldInput {
                        history: &self.h_trial,
                        previous: Some((dt, &self.state.d)),
                    },
                    &mut self.pf_solver,
                    &mut self.pf_sys,
                    &mut self.d_new,
                )
                .map_err(|e| format!("staggered iteration {it}: {e}"))?;
            self.times.pf_total_s += t.elapsed().as_secs_f64();
            prev_dd = last_dd;
            last_dd = max_change(&self.d_new, &self.d_trial);
            // The accelerated iterate may leave [0, 1] between passes; the converged one is a
            // phase-field solution, which lies inside by construction.
            self.anderson.next(&self.d_trial, &self.d_new, &mut self.d_mixed);
            for v in self.d_mixed.iter_mut() {
                *v = v.clamp(0.0, 1.0);
            }
            if let Some(reach) = reach {
                self.extrapolation.next(&self.d_trial, &mut self.d_mixed, reach);
            }
            std::mem::swap(&mut self.d_mixed, &mut self.d_trial);
            if crawl_ends(&s, it, cap, last_dd)
                && !fixed_point_converged(last_dd, self.extrapolation.assumed_prev(last_dd, prev_dd), s.d_tol)
            {
                cap = it;
                break;
            }
        }
        Err(AttemptError {
            reason: format!(
                "staggered iterations reached the cap of {cap} (last max|Δd| = {last_dd:.3e}, the one before {prev_dd:.3e})"
            ),
            stalled: Some(last_dd),
            iterations: cap,
            newton_iterations,
        })
    }
}

/// Whether a staggered attempt of at most `cap` passes takes pass `it + 1`: below the
/// cap, and also at it when the phase field of the last pass is already the fixed point
/// (whose HM state that pass then solves), so that a step converged at its last pass is
/// not rejected.
fn another_pass(it: usize, cap: usize, last_dd: f64, prev_dd: f64, d_tol: f64) -> bool {
    it < cap || (it == cap && fixed_point_converged(last_dd, prev_dd, d_tol))
}

/// Whether an attempt given more than the ordinary cap (at the minimum step) ends after
/// iteration `it` of `cap`: past the ordinary cap a crawl (last max|Δd| = `dd` at most
/// `stall_factor · d_tol`) does not change with more iterations.
fn crawl_ends(s: &SolverSettings, it: usize, cap: usize, dd: f64) -> bool {
    it >= s.max_iterations && it < cap && dd <= s.stall_factor * s.d_tol
}

#[cfg(test)]
mod tests {
    use super::{another_pass, crawl_ends, fixed_point_converged};
    use crate::solver::extrapolate::ModeExtrapolation;
    use crate::solver::simulation::SolverSettings;

    #[test]
    fn a_fixed_point_reached_at_the_cap_gets_its_final_solve() {
        let (cap, tol) = (50, 1e-4);
        assert!(another_pass(49, cap, 0.3, 0.4, tol), "below the cap");
        assert!(another_pass(cap, cap, 1e-5, 1e-4, tol), "converged at the cap");
        assert!(!another_pass(cap, cap, 1.1e-5, 1.2e-5, tol), "a crawl at the cap");
        assert!(!another_pass(cap, cap, 0.3, 0.4, tol), "far off at the cap");
        assert!(!another_pass(cap + 1, cap, 1e-5, 1e-4, tol), "one final solve only");
    }

    #[test]
    fn past_the_ordinary_cap_a_crawl_ends_the_attempt() {
        let s = SolverSettings::default();
        let cap = s.max_iterations;
        assert!(crawl_ends(&s, cap + 3, 6 * cap, 5e-4));
        assert!(!crawl_ends(&s, cap + 3, 6 * cap, 2e-3), "not a crawl");
        assert!(!crawl_ends(&s, cap - 1, 6 * cap, 5e-4), "within the ordinary cap");
        assert!(!crawl_ends(&s, cap, cap, 5e-4), "the ordinary cap ends the loop itself");
    }

    #[test]
    fn after_an_extrapolation_convergence_assumes_its_ratio() {
        // A jump to the limit leaves 5e-6 after 1e-3: that ratio is not the iteration's.
        assert!(fixed_point_converged(5e-6, 1e-3, 1e-4));
        let with = |r| {
            let mut ex = ModeExtrapolation::default();
            ex.used_ratio = r;
            ex
        };
        let prev = with(Some(0.98)).assumed_prev(5e-6, 1e-3);
        assert!(!fixed_point_converged(5e-6, prev, 1e-4), "ρ = 0.98 leaves 2.5e-4");
        assert!(fixed_point_converged(
            5e-6,
            with(Some(0.7)).assumed_prev(5e-6, 1e-3),
            1e-4
        ));
        assert_eq!(with(None).assumed_prev(5e-6, 1e-3), 1e-3);
    }

    #[test]
    fn a_crawl_is_not_convergence() {
        // Increments 0.9^k: the distance left after an increment of 5e-5 is 4.5e-4.
        assert!(!fixed_point_converged(5e-5, 5e-5 / 0.9, 1e-4));
        // Fast contraction: ρ = 0.1 leaves 5.6e-6.
        assert!(fixed_point_converged(5e-5, 5e-4, 1e-4));
        // A first increment (nothing before it) shows no rate; round-off-level ones pass.
        assert!(!fixed_point_converged(5e-5, f64::INFINITY, 1e-4));
        assert!(fixed_point_converged(5e-7, f64::INFINITY, 1e-4));
        assert!(fixed_point_converged(1e-7, 1e-7, 1e-4));
        assert!(!fixed_point_converged(2e-4, f64::INFINITY, 1e-4));
    }
}
