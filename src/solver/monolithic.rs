//! The monolithic scheme (#34): each attempted step solves the coupled residual of
//! (u, p, d) by Newton's method on d with the HM unknowns eliminated nonlinearly.
//!
//! - *The iteration.* The HM equations are solved at the trial d (as a staggered pass
//!   does); then the exact coupled tangent of [`CoupledStep`], with the HM rows' residual
//!   taken as zero, gives δd of Newton on the reduced residual R_d(x(d), d) and δx its
//!   linear prediction, the next HM solve's start. The step is solved once a correction,
//!   measured before its cut at [0, 1], moved d by at most `d_tol` and the HM equations
//!   are solved at the corrected d, or once the d rows' residual is exactly zero at an HM
//!   solution (no Gauss point loading, as before a crack starts).
//! - *Why not Newton on (x, d) at once.* That was the first form of this scheme. Where the
//!   transition Z(d) of a crack tip switches (θ_t = 50) the cubic-law conductance is
//!   1e8–1e10 times the matrix's and changes by 2θ_t δd, so the linear model of the water
//!   rows fails for corrections of d as small as 2e-3; it fell back on 17 of 30 ci steps.
//!   Solving the HM rows to convergence at each d keeps that nonlinearity out of the
//!   linearisation (docs/performance.md, "Reduced Newton").
//! - *Irreversibility* is the history H = max(Hₙ, F) at the trial state, as in a
//!   converged staggered pass: a Gauss point is active where F > Hₙ and its history then
//!   moves with the state; the tangent is the max's semi-smooth derivative (a
//!   primal-dual active set that every correction updates).
//! - *Non-convexity*: a correction of d is cut at [0, 1]. Where a crack jumps at fixed
//!   load the reduced problem has no nearby solution and the iteration cycles; after
//!   [`MAX_COUPLED_CORRECTIONS`] corrections the step is solved with the staggered
//!   scheme instead (`Timings::fallback_steps`), whose acceptance rules are the same; the
//!   step controller of [`super::staggered`] is shared.
//! - The first HM solve starts from x extrapolated as in the staggered scheme and from
//!   the accepted d (a predictor only: the equations are unchanged).

use crate::fem::nonlinear::NonlinearProblem;
use crate::fem::SparseSystem;
use crate::linsolve::{DirectSolver, Method, SolveError, NO_GROUP};
use crate::model::coupled_step::{CoupledProblem, CoupledStep};
use crate::model::hm::HmProblem;
use crate::model::phase_field::PhaseFieldProblem;
use crate::solver::simulation::{update_history, Attempt, Simulation, State};
use std::fmt::Write as _;
use std::time::Instant;

/// Cap on coupled corrections (each a fresh coupled factorisation) of one attempt before
/// it falls back to the staggered scheme: on `water_isotropic_rfc`'s ci profile every
/// attempt that converged took at most 7, a failing one cycles.
pub const MAX_COUPLED_CORRECTIONS: usize = 8;

/// A coupled LU that delays more than this fraction of its pivots ends the attempt
/// (the step is then solved staggered). `water_isotropic_rfc` σ0 = 5 MPa to 300 s: every
/// coupled solve that converged delayed at most 0.4 % of its pivots on the paper mesh
/// (133 of 36 360) and 1 % on the ci mesh (30 of 3 120); failing ones delayed up to twice
/// the unknowns (a pivot delayed twice counts twice), at 3–10 s an LU against 0.5 s. The
/// run to 300 s took 1 002 s without this limit and 367 s with it, against 248 s
/// staggered in the same bench run (`results/bench-mono`; that was the first form of this
/// scheme, Newton on (x, d) at once).
pub const MAX_DELAYED_FRACTION: f64 = 0.02;

/// What the monolithic scheme keeps across steps: the coupled pattern, its LU (whose
/// symbolic factorisation is reused by every solve) and work buffers.
pub struct Monolithic {
    problem: CoupledProblem,
    solver: DirectSolver,
    sys: SparseSystem,
    y: Vec<f64>,
    dy: Vec<f64>,
}

impl Monolithic {
    pub fn new(hm: &HmProblem) -> Self {
        let problem = CoupledProblem::new(hm);
        let n = problem.pattern.n();
        let mut solver = DirectSolver::new(Method::Lu);
        solver.set_max_delayed(Some((MAX_DELAYED_FRACTION * n as f64) as usize));
        // A two-phase node's pressure rows are equilibrated together, as in the HM LU
        // (`DirectSolver::set_row_groups`); the d rows on their own.
        if let Some(mut groups) = hm.pressure_row_groups() {
            groups.resize(n, NO_GROUP);
            solver.set_row_groups(groups);
        }
        Self {
            sys: SparseSystem::new(&problem.pattern),
            problem,
            solver,
            y: vec![0.0; n],
            dy: vec![0.0; n],
        }
    }

    /// Assembles the coupled tangent at (x, d), where x solves the HM equations at d, and
    /// returns the d rows' relative residual there (the reduced problem's). The history is
    /// max(`floor`, F) at (x, d): `floor` is the accepted history, or with
    /// `monotone_history` the largest force of the attempt's HM solutions so far (the
    /// current one's included, a tie then counting as loading).
    #[allow(clippy::too_many_arguments)]
    pub fn assemble(
        &mut self,
        hm: &HmProblem,
        pf: &PhaseFieldProblem,
        state: &State,
        floor: &[[f64; 4]],
        dt: f64,
        x: &[f64],
        d: &[f64],
    ) -> f64 {
        let n_x = self.problem.n_x();
        self.y[..n_x].copy_from_slice(x);
        self.y[n_x..].copy_from_slice(d);
        let norms = step(&self.problem, hm, pf, state, floor, dt).assemble(&self.y, &mut self.sys);
        norms.last().map_or(0.0, |n| n.relative())
    }

    /// Applies the reduced Newton correction of the last [`Self::assemble`] to `x` and `d`
    /// (d cut at [0, 1]); returns the largest |δd| before the cut. That, not the cut
    /// correction, measures the distance to the solution: where the reduced problem is not
    /// convex (a crack growing unstably), δd can point out of [0, 1] at a node whose
    /// residual is large, and the cut correction is then zero.
    #[allow(clippy::too_many_arguments)]
    pub fn correct(
        &mut self,
        hm: &HmProblem,
        pf: &PhaseFieldProblem,
        state: &State,
        floor: &[[f64; 4]],
        dt: f64,
        x: &mut [f64],
        d: &mut [f64],
    ) -> Result<f64, SolveError> {
        let n_x = self.problem.n_x();
        self.sys.rhs[..n_x].fill(0.0);
        self.solver.solve(&self.problem.pattern, &self.sys, &mut self.dy)?;
        let max_dd = self.dy[n_x..].iter().fold(0.0, |m: f64, v| m.max(v.abs()));
        step(&self.problem, hm, pf, state, floor, dt).limit_correction(&self.y, &mut self.dy);
        let (dx, dd) = self.dy.split_at(n_x);
        for (v, dv) in x.iter_mut().zip(dx) {
            *v += dv;
        }
        for (v, dv) in d.iter_mut().zip(dd) {
            *v += dv;
        }
        Ok(max_dd)
    }

    pub fn solver_stats(&self) -> crate::linsolve::SolveStats {
        self.solver.stats
    }

    pub fn set_solver_stats(&mut self, stats: crate::linsolve::SolveStats) {
        self.solver.stats = stats;
    }

    /// Drops the kept numeric factorisation (clean step boundaries).
    pub fn forget_factorisation(&mut self) {
        self.solver.forget_factorisation();
    }
}

/// The coupled step of `dt` from the accepted `state`, with the history floor `floor`.
fn step<'a>(
    cp: &'a CoupledProblem,
    hm: &'a HmProblem,
    pf: &'a PhaseFieldProblem,
    state: &'a State,
    floor: &'a [[f64; 4]],
    dt: f64,
) -> CoupledStep<'a> {
    cp.step(hm, pf, &state.x, &state.d, floor, state.t + dt, dt)
}

impl Simulation {
    /// The monolithic scheme's attempt over `dt` into the trial buffers: HM solves at the
    /// trial d alternating with reduced Newton corrections of d ([`crate::solver::monolithic`]);
    /// the history then is max(Hₙ, F) of the solution. With `monotone` it is the largest
    /// force of all the attempt's HM solutions instead, as in the staggered scheme's
    /// `monotone_history`: before each correction the trial history takes the current
    /// force, and the tangent is the max's there too (a tie counts as loading).
    pub(super) fn attempt_monolithic(&mut self, dt: f64, monotone: bool) -> Result<Attempt, String> {
        let s = self.settings;
        self.start_trial(dt);
        let mut newton_iterations = 0;
        let mut last_dd = f64::INFINITY;
        let mut corrections = 0;
        let mut trace = String::new();
        for it in 1.. {
            // After a correction the solve is not redone with plain Newton: on the ci
            // profiles of `water_isotropic_rfc` and `water_75_rate_x10` no such redo
            // converged (13 of 13 failed, 50 factorisations each), and the step is then
            // solved staggered anyway.
            let report = self
                .solve_hm(dt, it == 1, it == 1)
                .map_err(|e| format!("coupled iteration {it}: HM solve: {e}; {trace}"))?;
            newton_iterations += report.iterations;
            if last_dd <= s.d_tol {
                break;
            }
            if corrections == MAX_COUPLED_CORRECTIONS {
                return Err(format!(
                    "coupled Newton did not converge in {corrections} corrections: {trace}"
                ));
            }
            if monotone {
                let t = Instant::now();
                self.pf
                    .driving_force(&self.hm, &self.x_trial, &self.d_trial, &mut self.force);
                update_history(&mut self.h_trial, &self.force, &self.state.history, true);
                self.times.driving_force_s += t.elapsed().as_secs_f64();
            }
            let t = Instant::now();
            let mono = self.monolithic.as_mut().ok_or("no coupled problem")?;
            let floor = if monotone { &self.h_trial } else { &self.state.history };
            let rel = mono.assemble(&self.hm, &self.pf, &self.state, floor, dt, &self.x_trial, &self.d_trial);
            // A d residual of exactly zero (no Gauss point loading, as before a crack
            // starts) needs no correction. A small one does: its 2-norm relative to the
            // whole field's terms can hide a crack tip's residual that a correction would
            // move by more than `d_tol`, the staggered scheme's test.
            let dd = (rel != 0.0).then(|| {
                mono.correct(
                    &self.hm,
                    &self.pf,
                    &self.state,
                    floor,
                    dt,
                    &mut self.x_trial,
                    &mut self.d_trial,
                )
            });
            self.times.monolithic_s += t.elapsed().as_secs_f64();
            let Some(dd) = dd else { break };
            let dd = dd.map_err(|e| format!("coupled iteration {it}: {e}; {trace}"))?;
            corrections += 1;
            self.times.monolithic_iterations += 1;
            let _ = write!(trace, "[{it}: d rows {rel:.2e}, max|δd| {dd:.2e}]");
            last_dd = dd;
        }
        let t = Instant::now();
        self.pf
            .driving_force(&self.hm, &self.x_trial, &self.d_trial, &mut self.force);
        update_history(&mut self.h_trial, &self.force, &self.state.history, monotone);
        self.times.driving_force_s += t.elapsed().as_secs_f64();
        Ok(Attempt {
            iterations: corrections + 1,
            newton_iterations,
            monolithic: true,
        })
    }
}
