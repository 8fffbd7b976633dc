//! The monolithic scheme (#34): each attempted step solves the coupled residual of
//! (u, p, d) with Newton's method on [`CoupledStep`], whose tangent is exact.
//!
//! - *Irreversibility* is the history H = max(Hₙ, F) at the trial state, as in a
//!   converged staggered pass: a Gauss point is active where F > Hₙ and its history then
//!   moves with the state; the tangent is the max's semi-smooth derivative (a
//!   primal-dual active set that Newton updates at every iterate).
//! - *Non-convexity*: the shared Newton solver halves a correction that makes the
//!   largest relative residual grow (backtracking on that merit), and a correction of d
//!   is cut at [0, 1]. Where that is not enough, as when a crack jumps at fixed load and
//!   the coupled problem has no nearby solution, the attempt fails and the step is solved
//!   with the staggered scheme instead (`Timings::fallback_steps`), whose acceptance rules
//!   are the same; the step controller of [`super::staggered`] is shared.
//! - The first iterate extrapolates x as the staggered scheme does and starts d from the
//!   accepted field (a predictor only: the equations are unchanged).

use crate::fem::SparseSystem;
use crate::linsolve::{DirectSolver, Method};
use crate::model::coupled_step::CoupledProblem;
use crate::model::hm::HmProblem;
use crate::model::phase_field::PhaseFieldProblem;
use crate::solver::newton::{self, NewtonReport, NewtonSettings};
use crate::solver::staggered::State;

/// Cap on fresh factorisations of one coupled Newton solve before the attempt falls back
/// to the staggered scheme: a solve that converges takes 2–3 corrections before a crack
/// grows and up to 10 (chord steps included) where one grows (`water_isotropic_rfc`,
/// paper mesh), and a failing one is thrown away.
pub const MAX_COUPLED_FACTORISATIONS: usize = 8;

/// A coupled LU that delays more than this fraction of its pivots ends the attempt
/// (the step is then solved staggered). `water_isotropic_rfc` σ0 = 5 MPa to 300 s: every
/// coupled solve that converged delayed at most 0.4 % of its pivots on the paper mesh
/// (133 of 36 360) and 1 % on the ci mesh (30 of 3 120); failing ones delayed up to twice
/// the unknowns (a pivot delayed twice counts twice), at 3–10 s an LU against 0.5 s. The
/// run to 300 s took 1 002 s without this limit and 367 s with it, against 248 s
/// staggered in the same bench run (`results/bench-mono`).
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
    /// `None` where the scheme does not apply (two-phase flow).
    pub fn new(hm: &HmProblem) -> Option<Self> {
        let problem = CoupledProblem::new(hm)?;
        let n = problem.pattern.n();
        let mut solver = DirectSolver::new(Method::Lu);
        solver.set_max_delayed(Some((MAX_DELAYED_FRACTION * n as f64) as usize));
        Some(Self {
            sys: SparseSystem::new(&problem.pattern),
            problem,
            solver,
            y: vec![0.0; n],
            dy: vec![0.0; n],
        })
    }

    /// Solves the step of `dt` from the accepted `state`, starting from `x` (the
    /// predicted HM state) and `d`; on success both hold the solution.
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        hm: &HmProblem,
        pf: &PhaseFieldProblem,
        state: &State,
        dt: f64,
        settings: &NewtonSettings,
        x: &mut [f64],
        d: &mut [f64],
    ) -> Result<NewtonReport, newton::NewtonError> {
        let n_x = self.problem.n_x();
        self.y[..n_x].copy_from_slice(x);
        self.y[n_x..].copy_from_slice(d);
        let step = self
            .problem
            .step(hm, pf, &state.x, &state.d, &state.history, state.t + dt, dt);
        let report = newton::solve(
            &step,
            &mut self.y,
            &mut self.solver,
            &mut self.sys,
            &mut self.dy,
            settings,
        )?;
        x.copy_from_slice(&self.y[..n_x]);
        d.copy_from_slice(&self.y[n_x..]);
        Ok(report)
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
