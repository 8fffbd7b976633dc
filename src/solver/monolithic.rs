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
        Some(Self {
            sys: SparseSystem::new(&problem.pattern),
            problem,
            solver: DirectSolver::new(Method::Lu),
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
