//! The staggered scheme of Sect. 5.1 (Fig. 4) with adaptive time stepping.
//!
//! Each time step iterates: Newton on the HM unknowns with d frozen → history
//! H = max(Hₙ, driving force) → linear phase-field solve, until the estimated distance of
//! d from the fixed point is below `d_tol`, and then solves the HM state at that d. A
//! step is cut back and retried when Newton fails, when the iteration cap is hit, or when
//! d changes by more than a set amount (except for crack jumps and crawls, see
//! `TimeStepping::max_dd` and `StaggeredSettings::stall_factor`); the case fails, keeping
//! its last good state, once the step would fall below the minimum. History, d and the HM
//! state are committed only when a step is accepted.
//!
//! At the minimum step, where the step cannot be cut, a crack that grows unstably at fixed
//! load gets `MIN_STEP_CAP_FACTOR` times the iterations, and the history keeps the largest
//! driving force of all the step's iterations rather than the latest one's, so that d
//! cannot fall back between iterations. Without that, the fracture of
//! `studies/drafts/breakthrough_rfc3.yaml` did not converge through its last ligament to
//! the drained side in 300 iterations (max|Δd| stayed about 0.1).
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

use crate::fem::SparseSystem;
use crate::linsolve::{DirectSolver, Method, SolveStats};
use crate::model::hm::HmProblem;
use crate::model::phase_field::{PhaseFieldInput, PhaseFieldProblem};
use crate::solver::anderson::Anderson;
use crate::solver::monolithic::{Monolithic, MAX_COUPLED_CORRECTIONS};
use crate::solver::newton::{self, LinearSolver, NewtonSettings};
use std::fmt::{self, Write as _};
use std::time::Instant;

/// Adaptive time-step control, seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeStepping {
    pub dt0: f64,
    pub dt_min: f64,
    pub dt_max: f64,
    /// Factor applied after an easy step.
    pub growth: f64,
    /// Factor applied after a rejected step.
    pub cut: f64,
    /// A step is easy (the next one grows) when it took at most this many staggered
    /// iterations, or at most a third of the cap while changing d by at most `max_dd / 4`.
    pub easy_iterations: usize,
    /// Largest change of d at any node in one step; larger changes are retried with a
    /// smaller step. Brittle crack growth is a jump that no step makes smooth, so a step is
    /// accepted (and logged) despite a large change when cutting the step left the change
    /// nearly as large (above `JUMP_RATIO` of the previous attempt's), and at the minimum
    /// step.
    pub max_dd: f64,
    /// Largest deviation of the highest water pressure at the step's end from its linear
    /// extrapolation over the last accepted step, Pa (∞: no limit). The deviation grows
    /// as dt² times the pressure's curvature, so this shrinks the steps where the
    /// injection pressure turns (at its peaks) and leaves them long where it climbs or
    /// falls steadily; a reported peak then lies within about this much of the sampled
    /// curve's. A deviation that a cut step leaves above `JUMP_RATIO` of the previous
    /// attempt's is a jump (a pressure drop as a crack breaks through) and is accepted.
    /// With a limit, a capped attempt of a step whose pressure change stays within it is
    /// retried as at the minimum step (`pressure_resolved`): the crack jumps there.
    pub max_pressure_turn: f64,
    /// Shortest step the pressure-turn limit asks for, s: a step this short is accepted
    /// whatever its deviation, and the limit neither cuts nor bounds a step below it. A
    /// peak narrower than this is not resolved; without a floor a millisecond transient
    /// (the pressure spike as a crack reaches a drained side) is stepped through at
    /// `dt_min`. 0: the limit acts down to `dt_min`.
    pub min_turn_step: f64,
}

/// How each time step is solved.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Scheme {
    /// Fig. 4's staggered iteration (this module).
    #[default]
    Staggered,
    /// Newton on (u, p, d) together ([`crate::solver::monolithic`]); an attempt it does not
    /// converge is solved staggered (`Timings::fallback_steps`).
    Monolithic,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaggeredSettings {
    pub newton: NewtonSettings,
    pub scheme: Scheme,
    /// Cap on staggered iterations per step.
    pub max_iterations: usize,
    /// Tolerance on max|Δd| between staggered iterations.
    pub d_tol: f64,
    /// A step whose staggered iterations reach the cap while the last max|Δd| is below
    /// `stall_factor · d_tol` (a crawl) is accepted and logged at the minimum step, or once
    /// `CRAWL_CUTS` smaller steps crawled as well: near the onset of crack growth the
    /// fixed-point iteration contracts very slowly, and a smaller step does not help. The
    /// next step carries on from the accepted state. 0 turns this off.
    pub stall_factor: f64,
    /// Every staggered iteration's history keeps the largest driving force of all the
    /// step's iterations, as at the minimum step (otherwise the latest one's over the
    /// accepted history): d then only grows within a step and cannot cycle. The price is
    /// that an overshoot of the force in an early iteration stays in the history.
    pub monotone_history: bool,
    /// Anderson acceleration of the phase-field update: how many previous iterates are
    /// mixed (0: plain staggered iteration).
    pub anderson_depth: usize,
    pub time: TimeStepping,
}

/// The defaults of a study file's `solver` section and time-step rules (`schema` reads
/// them from here). The steps, a first one of 1 s and 1e-3 to 50 s, are a study's
/// defaults too; `schema` keeps those as quantities with units.
impl Default for StaggeredSettings {
    fn default() -> Self {
        Self {
            newton: NewtonSettings::default(),
            scheme: Scheme::Staggered,
            max_iterations: 50,
            d_tol: 1e-4,
            stall_factor: 10.0,
            monotone_history: false,
            anderson_depth: 0,
            time: TimeStepping {
                dt0: 1.0,
                dt_min: 1e-3,
                dt_max: 50.0,
                growth: 1.5,
                cut: 0.5,
                easy_iterations: 4,
                max_dd: 0.5,
                max_pressure_turn: f64::INFINITY,
                min_turn_step: 0.0,
            },
        }
    }
}

/// Everything that evolves: time, HM unknowns, nodal phase field, history per Gauss point.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    pub t: f64,
    pub x: Vec<f64>,
    pub d: Vec<f64>,
    pub history: Vec<[f64; 4]>,
}

/// A retried step whose Δd stays above this fraction of the previous attempt's is a jump
/// at fixed load, not rate-limited growth (which shrinks with the step, by `cut`).
pub const JUMP_RATIO: f64 = 0.75;

/// A step whose staggered iterations still crawl at the cap after this many cuts is
/// accepted (see `StaggeredSettings::stall_factor`): cutting further only repeats the crawl.
pub const CRAWL_CUTS: usize = 3;

/// At the minimum step the staggered cap is this many times `max_iterations`: there the
/// step cannot be cut further, and a crack that grows unstably at fixed load (such as
/// through the last ligament to a drained boundary) advances about one element per
/// staggered iteration, so it needs more iterations than a rate-limited step.
pub const MIN_STEP_CAP_FACTOR: usize = 6;

/// Largest difference between two nodal fields.
fn max_change(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// Steps are sized to this fraction of the one whose pressure deviation would meet
/// `TimeStepping::max_pressure_turn` exactly (the deviation goes as dt²).
pub const TURN_SAFETY: f64 = 0.9;

/// The factor on a step whose highest water pressure deviated by `turn` from its trend
/// that gives the next step a deviation of `TURN_SAFETY²` times `limit`.
fn turn_factor(limit: f64, turn: f64) -> f64 {
    TURN_SAFETY * (limit / turn).sqrt()
}

/// A rejected attempt and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Rejection {
    pub t: f64,
    pub dt: f64,
    pub reason: String,
}

/// An accepted step.
#[derive(Clone, Debug, PartialEq)]
pub struct StepLog {
    pub t: f64,
    pub dt: f64,
    pub staggered_iterations: usize,
    pub newton_iterations: usize,
    /// Largest change of d over the step.
    pub max_dd: f64,
    pub rejections: Vec<Rejection>,
    /// Set when the step was accepted at the minimum step despite a large Δd.
    pub note: Option<String>,
    /// Solved by the monolithic scheme (otherwise staggered).
    pub monolithic: bool,
    /// Attempts whose coupled Newton failed and that were solved staggered instead.
    pub fallbacks: Vec<Rejection>,
}

/// A case that cannot continue; the simulation state is the last accepted one.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    pub t: f64,
    pub dt: f64,
    pub reason: String,
    pub rejections: Vec<Rejection>,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "step from t = {:.6e} s failed at the minimum step {:.3e} s after {} rejection(s): {}",
            self.t,
            self.dt,
            self.rejections.len(),
            self.reason
        )
    }
}

/// Where the time goes, seconds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// Newton on the HM unknowns: assembly plus linear solves.
    pub hm_newton_s: f64,
    /// Phase-field assembly plus its linear solve.
    pub pf_total_s: f64,
    pub driving_force_s: f64,
    pub hm_solver: SolveStats,
    pub pf_solver: SolveStats,
    pub staggered_iterations: usize,
    /// Newton corrections of the HM unknowns (chord steps included).
    pub newton_iterations: usize,
    /// Newton solves accepted at the residual's round-off floor (`newton::ROUND_OFF_FACTOR`).
    pub newton_at_floor: usize,
    /// Solves that chord steps did not converge, redone with plain Newton.
    pub plain_newton_retries: usize,
    pub accepted_steps: usize,
    pub rejected_steps: usize,
    /// Monolithic scheme: Newton on the coupled step (assembly plus linear solves), s.
    pub monolithic_s: f64,
    /// Monolithic scheme: attempts solved staggered because coupled Newton failed.
    pub fallback_steps: usize,
    /// Monolithic scheme: Newton corrections of the coupled step.
    pub monolithic_iterations: usize,
    /// Monolithic scheme: the coupled LU's counters.
    pub monolithic_solver: SolveStats,
}

/// A coupled HM–phase-field simulation.
pub struct Simulation {
    pub hm: HmProblem,
    pub pf: PhaseFieldProblem,
    pub settings: StaggeredSettings,
    pub state: State,
    dt: f64,
    hm_solver: DirectSolver,
    pf_solver: DirectSolver,
    hm_sys: SparseSystem,
    pf_sys: SparseSystem,
    dx: Vec<f64>,
    /// Work buffer: where the current HM solve started (`newton::solve_or_plain`).
    x_start: Vec<f64>,
    x_trial: Vec<f64>,
    d_trial: Vec<f64>,
    /// Rate of change of x over the last accepted step, if any: the first HM iterate of
    /// a step extrapolates it (the predictor). Extrapolating d as well (bounded by the
    /// accepted d and 1) was tried twice: with LDLᵀ and GMRES it more than tripled the LU
    /// fallbacks on the paper's mesh (47 against 13 in 20 steps); with the LU and chord
    /// steps it cut the ci gas case's staggered iterations from 709 to 523 but not its
    /// factorisations (975 against 979; another path, L 11.5 mm at the end against 10.5),
    /// and on the paper gas case to 900 s it took 207 factorisations and 3 rejections
    /// against 151 and 2.
    x_rate: Vec<f64>,
    have_rate: bool,
    /// Highest water pressure of the accepted state and its rate over the last accepted
    /// step (`TimeStepping::max_pressure_turn`).
    pressure_trend: Option<(f64, f64)>,
    d_new: Vec<f64>,
    d_mixed: Vec<f64>,
    anderson: Anderson,
    force: Vec<[f64; 4]>,
    h_trial: Vec<[f64; 4]>,
    times: Timings,
    /// Each step starts without a factorisation kept from the previous one
    /// ([`Simulation::set_clean_step_boundaries`]).
    clean_step_boundaries: bool,
    /// The monolithic scheme's coupled problem and LU, with `Scheme::Monolithic` in a
    /// run it applies to.
    monolithic: Option<Monolithic>,
    /// The current step's attempts that fell back to the staggered scheme.
    fallbacks: Vec<Rejection>,
}

/// Everything an accepted step hands to the next: with it restored, a simulation built
/// from the same case continues bit for bit as if it had not stopped (given clean step
/// boundaries, see [`Simulation::set_clean_step_boundaries`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Carried {
    pub state: State,
    /// The step size of the next attempt, as the step controller left it.
    pub next_dt: f64,
    /// The predictor's rate of x over the last accepted step, and whether there is one.
    pub x_rate: Vec<f64>,
    pub have_rate: bool,
    /// Highest water pressure and its rate (`TimeStepping::max_pressure_turn`).
    pub pressure_trend: Option<(f64, f64)>,
    /// The counters and times so far (the solvers' `SolveStats` included).
    pub timings: Timings,
}

/// Why an attempted step was not converged; `stalled` holds the last max|Δd| when the
/// staggered cap was reached (the trial state is then the last iterate).
struct AttemptError {
    reason: String,
    stalled: Option<f64>,
    /// Staggered iterations taken.
    iterations: usize,
    newton_iterations: usize,
}

impl From<String> for AttemptError {
    fn from(reason: String) -> Self {
        Self {
            reason,
            stalled: None,
            iterations: 0,
            newton_iterations: 0,
        }
    }
}

/// Result of one attempted step.
struct Attempt {
    iterations: usize,
    newton_iterations: usize,
    monolithic: bool,
}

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
    /// Starts at t = 0 with u = 0, p = p0, d = 1 on initial damage and H = 0.
    pub fn new(hm: HmProblem, pf: PhaseFieldProblem, settings: StaggeredSettings, p0: f64) -> Self {
        let n_elems = hm.setup.mesh.n_elems();
        let x = hm.initial_state(p0);
        let d = pf.initial_field(hm.setup.mesh.n_nodes());
        let state = State {
            t: 0.0,
            x: x.clone(),
            d: d.clone(),
            history: vec![[0.0; 4]; n_elems],
        };
        Self {
            hm_sys: SparseSystem::new(&hm.pattern),
            pf_sys: SparseSystem::new(&pf.pattern),
            hm_solver: match settings.newton.linear {
                LinearSolver::Lu => {
                    let mut s = DirectSolver::new(Method::Lu);
                    if let Some(groups) = hm.pressure_row_groups() {
                        s.set_row_groups(groups);
                    }
                    s
                }
                LinearSolver::LdltGmres => DirectSolver::quasi_definite(hm.symmetrising_signs()),
            },
            pf_solver: DirectSolver::new(Method::Cholesky),
            dx: vec![0.0; x.len()],
            x_start: vec![0.0; x.len()],
            x_rate: vec![0.0; x.len()],
            have_rate: false,
            pressure_trend: None,
            x_trial: x,
            d_trial: d.clone(),
            d_new: d.clone(),
            d_mixed: d,
            anderson: Anderson::new(settings.anderson_depth),
            force: vec![[0.0; 4]; n_elems],
            h_trial: vec![[0.0; 4]; n_elems],
            clean_step_boundaries: false,
            monolithic: match settings.scheme {
                Scheme::Monolithic => Monolithic::new(&hm),
                Scheme::Staggered => None,
            },
            fallbacks: Vec::new(),
            dt: settings.time.dt0,
            hm,
            pf,
            settings,
            state,
            times: Timings::default(),
        }
    }

    /// The step size the next attempt will use.
    pub fn next_dt(&self) -> f64 {
        self.dt
    }

    /// Overrides the step size of the next attempt (bounded by the step limits).
    pub fn set_next_dt(&mut self, dt: f64) {
        self.dt = dt.clamp(self.settings.time.dt_min, self.settings.time.dt_max);
    }

    pub fn timings(&self) -> Timings {
        Timings {
            hm_solver: self.hm_solver.stats,
            pf_solver: self.pf_solver.stats,
            monolithic_solver: self
                .monolithic
                .as_ref()
                .map_or_else(Default::default, Monolithic::solver_stats),
            ..self.times
        }
    }

    /// With `clean`, every step starts as the first one does, without a factorisation
    /// kept from the previous step: then nothing outside [`Carried`] reaches across a step
    /// boundary, and a run continued from a checkpoint takes the same path. Only
    /// `Chord::AcrossSolves` and `LinearSolver::LdltGmres` keep a factorisation across
    /// steps (the LU chord steps reuse, the GMRES preconditioner), so only their paths
    /// change; with the default LU and chord steps within a solve this changes nothing.
    pub fn set_clean_step_boundaries(&mut self, clean: bool) {
        self.clean_step_boundaries = clean;
    }

    /// What the next step depends on.
    pub fn carried(&self) -> Carried {
        Carried {
            state: self.state.clone(),
            next_dt: self.dt,
            x_rate: self.x_rate.clone(),
            have_rate: self.have_rate,
            pressure_trend: self.pressure_trend,
            timings: self.timings(),
        }
    }

    /// Continues from `c`, which an earlier run of the same case left; an error names
    /// what does not fit this simulation's mesh.
    pub fn restore(&mut self, c: Carried) -> Result<(), String> {
        let fits = |what: &str, got: usize, want: usize| {
            if got == want {
                Ok(())
            } else {
                Err(format!("{what} has {got} values, the case's mesh {want}"))
            }
        };
        fits("x", c.state.x.len(), self.state.x.len())?;
        fits("the predictor's rate", c.x_rate.len(), self.state.x.len())?;
        fits("d", c.state.d.len(), self.state.d.len())?;
        fits("the history", c.state.history.len(), self.state.history.len())?;
        self.state = c.state;
        self.dt = c.next_dt;
        self.x_rate = c.x_rate;
        self.have_rate = c.have_rate;
        self.pressure_trend = c.pressure_trend;
        self.hm_solver.stats = c.timings.hm_solver;
        self.pf_solver.stats = c.timings.pf_solver;
        if let Some(m) = self.monolithic.as_mut() {
            m.set_solver_stats(c.timings.monolithic_solver);
        }
        self.times = c.timings;
        Ok(())
    }

    /// Takes one accepted step, ending at or before `t_stop`.
    pub fn advance(&mut self, t_stop: f64) -> Result<StepLog, Failure> {
        let ts = self.settings.time;
        if self.clean_step_boundaries {
            self.hm_solver.forget_factorisation();
            if let Some(m) = self.monolithic.as_mut() {
                m.forget_factorisation();
            }
        }
        self.fallbacks.clear();
        let mut rejections = Vec::new();
        let mut rejected_dd: Option<f64> = None;
        let mut rejected_turn: Option<f64> = None;
        let mut capped_crawls = 0;
        // Set when a capped attempt is retried at the same step as a resolved jump.
        let mut jump_retry = false;
        loop {
            let mut cut = ts.cut;
            let mut retry_same_step = false;
            let remaining = t_stop - self.state.t;
            let dt = self.dt.min(remaining);
            let at_min_step = dt <= ts.dt_min * (1.0 + 1e-12);
            // A jump retry is treated as the minimum step: its cap, history and acceptance.
            let at_min = at_min_step || jump_retry;
            let min_why = if at_min_step {
                "the minimum step"
            } else {
                "a jump at a resolved pressure"
            };
            let cap = if at_min {
                self.settings.max_iterations * MIN_STEP_CAP_FACTOR
            } else {
                self.settings.max_iterations
            };
            let reason = match self.attempt_scheme(dt, cap, at_min || self.settings.monotone_history) {
                Ok(a) => {
                    let max_dd = self.trial_change();
                    let jump = rejected_dd.is_some_and(|prev| max_dd > JUMP_RATIO * prev);
                    let turn = self.pressure_turn(dt);
                    let turn_jump = rejected_turn.is_some_and(|prev| turn > JUMP_RATIO * prev);
                    let at_turn_floor = dt <= ts.min_turn_step * (1.0 + 1e-12);
                    let turn_ok = turn <= ts.max_pressure_turn || at_min || turn_jump || at_turn_floor;
                    if !(max_dd <= ts.max_dd || at_min || jump) {
                        rejected_dd = Some(max_dd);
                        format!("max|Δd| = {max_dd:.3} over the step exceeds {}", ts.max_dd)
                    } else if !turn_ok {
                        rejected_turn = Some(turn);
                        // To the step that would have met the limit, but 0.2 to 0.9 of it,
                        // and not below the floor.
                        cut = turn_factor(ts.max_pressure_turn, turn)
                            .clamp(0.2, 0.9)
                            .max(ts.min_turn_step / dt);
                        format!(
                            "the highest water pressure deviates by {:.4} MPa from its trend over the step (limit {:.4} MPa)",
                            1e-6 * turn,
                            1e-6 * ts.max_pressure_turn
                        )
                    } else {
                        let dd_note = (max_dd > ts.max_dd).then(|| {
                            let why = if jump {
                                "a crack jump (a smaller step did not make it smaller)"
                            } else {
                                min_why
                            };
                            format!("accepted with max|Δd| = {max_dd:.3} > {}: {why}", ts.max_dd)
                        });
                        let turn_note = (turn > ts.max_pressure_turn).then(|| {
                            let why = if turn_jump {
                                "a pressure jump (a smaller step did not make it smaller)"
                            } else if at_min {
                                min_why
                            } else {
                                "the shortest step the turn limit asks for (time.min_turn_step)"
                            };
                            format!(
                                "accepted with a pressure deviation of {:.4} MPa > {:.4} MPa: {why}",
                                1e-6 * turn,
                                1e-6 * ts.max_pressure_turn
                            )
                        });
                        let note = match (dd_note, turn_note) {
                            (Some(a), Some(b)) => Some(format!("{a}; {b}")),
                            (a, b) => a.or(b),
                        };
                        // Easy: few iterations, or a moderate count with little change of d
                        // (slow stable growth, where the count does not fall with the step).
                        let easy = a.iterations <= ts.easy_iterations
                            || (3 * a.iterations <= self.settings.max_iterations && 4.0 * max_dd <= ts.max_dd);
                        if easy && dt >= self.dt * (1.0 - 1e-12) {
                            self.dt = (self.dt * ts.growth).min(ts.dt_max);
                        }
                        if turn > 0.0 && !turn_jump {
                            let bound = dt * turn_factor(ts.max_pressure_turn, turn);
                            self.dt = self.dt.min(bound.max(ts.dt_min).max(ts.min_turn_step));
                        }
                        return Ok(self.accept(dt, a, rejections, note));
                    }
                }
                Err(e) => {
                    let crawl = e
                        .stalled
                        .is_some_and(|dd| dd <= self.settings.stall_factor * self.settings.d_tol);
                    if crawl {
                        capped_crawls += 1;
                    }
                    let resolved = pressure_resolved(ts.max_pressure_turn, self.pressure_trend, dt);
                    if e.stalled.is_some() && !crawl && !at_min && resolved {
                        retry_same_step = true;
                        format!("{}; retried as a jump at a resolved pressure", e.reason)
                    } else if crawl && (at_min || capped_crawls > CRAWL_CUTS) {
                        let a = Attempt {
                            iterations: e.iterations,
                            newton_iterations: e.newton_iterations,
                            monolithic: false,
                        };
                        let when = if at_min {
                            format!("at {min_why}")
                        } else {
                            format!("after {CRAWL_CUTS} smaller steps crawled too")
                        };
                        let note = Some(format!("accepted {when}: {}", e.reason));
                        return Ok(self.accept(dt, a, rejections, note));
                    } else {
                        e.reason
                    }
                }
            };
            self.times.rejected_steps += 1;
            rejections.push(Rejection {
                t: self.state.t,
                dt,
                reason: reason.clone(),
            });
            jump_retry = retry_same_step;
            if jump_retry {
                continue;
            }
            if at_min_step {
                return Err(Failure {
                    t: self.state.t,
                    dt,
                    reason,
                    rejections,
                });
            }
            self.dt = (dt * cut).max(ts.dt_min);
        }
    }

    /// Deviation of the trial state's highest water pressure from its linear trend over
    /// the last accepted step, Pa (0 without flow or before the first step).
    fn pressure_turn(&self, dt: f64) -> f64 {
        match (self.pressure_trend, self.hm.max_pressure(&self.x_trial)) {
            (Some((p, rate)), Some(now)) => (now - (p + rate * dt)).abs(),
            _ => 0.0,
        }
    }

    /// Largest change of d between the last accepted state and the trial state.
    fn trial_change(&self) -> f64 {
        max_change(&self.d_trial, &self.state.d)
    }

    /// Commits the trial state as an accepted step of size `dt`.
    fn accept(&mut self, dt: f64, a: Attempt, rejections: Vec<Rejection>, note: Option<String>) -> StepLog {
        let max_dd = self.trial_change();
        self.commit(dt);
        self.times.accepted_steps += 1;
        StepLog {
            t: self.state.t,
            dt,
            staggered_iterations: a.iterations,
            newton_iterations: a.newton_iterations,
            max_dd,
            rejections,
            note,
            monolithic: a.monolithic,
            fallbacks: std::mem::take(&mut self.fallbacks),
        }
    }

    fn commit(&mut self, dt: f64) {
        for ((r, a), b) in self.x_rate.iter_mut().zip(&self.x_trial).zip(&self.state.x) {
            *r = (a - b) / dt;
        }
        self.have_rate = true;
        if let Some(p1) = self.hm.max_pressure(&self.x_trial) {
            // The accepted state's highest pressure is the trend's, once there is one.
            let p0 = match self.pressure_trend {
                Some((p, _)) => p,
                None => self.hm.max_pressure(&self.state.x).unwrap_or(p1),
            };
            self.pressure_trend = Some((p1, (p1 - p0) / dt));
        }
        self.state.t += dt;
        self.state.x.copy_from_slice(&self.x_trial);
        self.state.d.copy_from_slice(&self.d_trial);
        self.state.history.copy_from_slice(&self.h_trial);
    }

    /// An attempt of the configured scheme. The monolithic scheme is not used where the
    /// history must stay monotone over a step's iterations (at the minimum step and with
    /// `monotone_history`): that rule has no single set of equations to solve.
    fn attempt_scheme(&mut self, dt: f64, cap: usize, monotone: bool) -> Result<Attempt, AttemptError> {
        if !monotone && self.monolithic.is_some() {
            match self.attempt_monolithic(dt) {
                Ok(a) => return Ok(a),
                Err(reason) => {
                    self.times.fallback_steps += 1;
                    self.fallbacks.push(Rejection {
                        t: self.state.t,
                        dt,
                        reason,
                    });
                }
            }
        }
        self.attempt(dt, cap, monotone)
    }

    /// The monolithic scheme's attempt over `dt` into the trial buffers: HM solves at the
    /// trial d alternating with reduced Newton corrections of d ([`crate::solver::monolithic`]);
    /// the history then is max(Hₙ, F) of the solution.
    fn attempt_monolithic(&mut self, dt: f64) -> Result<Attempt, String> {
        let s = self.settings;
        self.start_trial(dt);
        let mut newton_iterations = 0;
        let mut last_dd = f64::INFINITY;
        let mut corrections = 0;
        let mut trace = String::new();
        for it in 1.. {
            let report = self
                .solve_hm(dt, it == 1)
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
            let t = Instant::now();
            let mono = self.monolithic.as_mut().ok_or("no coupled problem")?;
            let rel = mono.assemble(&self.hm, &self.pf, &self.state, dt, &self.x_trial, &self.d_trial);
            // A d residual of exactly zero (no Gauss point loading, as before a crack
            // starts) needs no correction. A small one does: its 2-norm relative to the
            // whole field's terms can hide a crack tip's residual that a correction would
            // move by more than `d_tol`, the staggered scheme's test.
            let dd = (rel != 0.0).then(|| {
                mono.correct(
                    &self.hm,
                    &self.pf,
                    &self.state,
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
        update_history(&mut self.h_trial, &self.force, &self.state.history, false);
        self.times.driving_force_s += t.elapsed().as_secs_f64();
        Ok(Attempt {
            iterations: corrections + 1,
            newton_iterations,
            monolithic: true,
        })
    }

    /// Starts an attempt of `dt`: the trial x extrapolated along the last accepted step's
    /// rate (the accepted x before the first step), d and the history the accepted ones.
    fn start_trial(&mut self, dt: f64) {
        self.x_trial.copy_from_slice(&self.state.x);
        self.d_trial.copy_from_slice(&self.state.d);
        if self.have_rate {
            for ((x, r), x0) in self.x_trial.iter_mut().zip(&self.x_rate).zip(&self.state.x) {
                *x = x0 + dt * r;
            }
        }
        self.h_trial.copy_from_slice(&self.state.history);
    }

    /// Newton on the HM unknowns of the step of `dt` at the trial d, from the trial x. The
    /// extrapolated start of a step's `first` solve can lie where Newton does not converge
    /// (an opening fracture's cubic law); the accepted state is then the safe start.
    fn solve_hm(&mut self, dt: f64, first: bool) -> Result<newton::NewtonReport, newton::NewtonError> {
        let step = self
            .hm
            .step(&self.state.x, &self.d_trial, self.state.t + dt, dt)
            .with_start_damage(&self.state.d);
        let t = Instant::now();
        let mut safe_start = !(first && self.have_rate);
        let report = loop {
            let (r, redone) = newton::solve_or_plain(
                &step,
                &mut self.x_trial,
                &mut self.x_start,
                &mut self.hm_solver,
                &mut self.hm_sys,
                &mut self.dx,
                &self.settings.newton,
            );
            self.times.plain_newton_retries += usize::from(redone);
            if r.is_ok() || safe_start {
                break r;
            }
            self.x_trial.copy_from_slice(&self.state.x);
            safe_start = true;
        };
        self.times.hm_newton_s += t.elapsed().as_secs_f64();
        let report = report?;
        self.times.newton_iterations += report.iterations;
        self.times.newton_at_floor += usize::from(report.at_floor);
        Ok(report)
    }

    /// One staggered solve over `dt` into the trial buffers, of at most `cap` iterations.
    /// With `monotone` the history keeps the largest driving force of all iterations
    /// (otherwise that of the latest one), so that d cannot fall back between iterations.
    fn attempt(&mut self, dt: f64, mut cap: usize, monotone: bool) -> Result<Attempt, AttemptError> {
        let s = self.settings;
        self.start_trial(dt);
        self.anderson.reset();
        let mut newton_iterations = 0;
        let mut last_dd = f64::INFINITY;
        let mut prev_dd = f64::INFINITY;
        let mut it = 0;
        while another_pass(it, cap, last_dd, prev_dd, s.d_tol) {
            it += 1;
            let report = self
                .solve_hm(dt, it == 1)
                .map_err(|e| format!("staggered iteration {it}: {e}"))?;
            newton_iterations += report.iterations;
            self.times.staggered_iterations += 1;
            if fixed_point_converged(last_dd, prev_dd, s.d_tol) {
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
            std::mem::swap(&mut self.d_mixed, &mut self.d_trial);
            if crawl_ends(&s, it, cap, last_dd) && !fixed_point_converged(last_dd, prev_dd, s.d_tol) {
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

/// Whether a step of `dt` is short enough for the highest water pressure, whose last
/// accepted value and rate are `trend`: its change along that trend is within `limit`
/// (`TimeStepping::max_pressure_turn`; never without a limit or a trend). A staggered
/// attempt of such a step that reaches the cap without crawling (no fixed point nearby:
/// the crack jumps at a fold of the equilibrium path) is retried at the same step as at
/// the minimum step, instead of being cut down to it, which would locate the fold in
/// time far more closely than the pressure needs.
fn pressure_resolved(limit: f64, trend: Option<(f64, f64)>, dt: f64) -> bool {
    limit.is_finite() && trend.is_some_and(|(_, rate)| rate.abs() * dt <= limit)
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
fn crawl_ends(s: &StaggeredSettings, it: usize, cap: usize, dd: f64) -> bool {
    it >= s.max_iterations && it < cap && dd <= s.stall_factor * s.d_tol
}

/// The history of one staggered iteration (the maximum over time of the driving force of
/// Eq. 40 or 49): per quadrature point the larger of the driving force `force` and a floor,
/// the history `accepted` at the last accepted step or, with `monotone`, the trial history
/// itself, which then keeps the largest force of all the step's iterations.
fn update_history(trial: &mut [[f64; 4]], force: &[[f64; 4]], accepted: &[[f64; 4]], monotone: bool) {
    for ((h, f), hn) in trial.iter_mut().zip(force).zip(accepted) {
        for q in 0..4 {
            let floor = if monotone { h[q] } else { hn[q] };
            h[q] = floor.max(f[q]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{
        another_pass, crawl_ends, fixed_point_converged, pressure_resolved, update_history, StaggeredSettings,
    };

    #[test]
    fn a_step_is_pressure_resolved_when_its_trend_stays_within_the_limit() {
        let trend = Some((6.7e6, 0.01e6)); // 0.01 MPa/s
        assert!(pressure_resolved(0.04e6, trend, 3.9));
        assert!(!pressure_resolved(0.04e6, trend, 4.1));
        assert!(
            pressure_resolved(0.04e6, Some((6.7e6, -0.01e6)), 3.9),
            "a falling pressure too"
        );
        assert!(!pressure_resolved(f64::INFINITY, trend, 1e-3), "no limit: never");
        assert!(!pressure_resolved(0.04e6, None, 1e-3), "no trend yet: never");
    }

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
        let s = StaggeredSettings::default();
        let cap = s.max_iterations;
        assert!(crawl_ends(&s, cap + 3, 6 * cap, 5e-4));
        assert!(!crawl_ends(&s, cap + 3, 6 * cap, 2e-3), "not a crawl");
        assert!(!crawl_ends(&s, cap - 1, 6 * cap, 5e-4), "within the ordinary cap");
        assert!(!crawl_ends(&s, cap, cap, 5e-4), "the ordinary cap ends the loop itself");
    }

    #[test]
    fn history_is_monotone_over_iterations_only_when_asked() {
        let accepted = [[1.0; 4]];
        let (big, small) = ([[5.0, 0.5, 2.0, 1.0]], [[3.0, 0.0, 4.0, 0.5]]);
        let mut h = accepted;
        update_history(&mut h, &big, &accepted, false);
        update_history(&mut h, &small, &accepted, false);
        assert_eq!(h, [[3.0, 1.0, 4.0, 1.0]], "latest force over the accepted history");
        let mut h = accepted;
        update_history(&mut h, &big, &accepted, true);
        update_history(&mut h, &small, &accepted, true);
        assert_eq!(h, [[5.0, 1.0, 4.0, 1.0]], "largest force of all iterations");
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
