//! The time loop both schemes share: the settings, the evolving state, the step
//! controller with its acceptance rules, and the parts of an attempt common to both
//! (its start and the HM solve at the trial d). The attempts themselves are the
//! staggered scheme's ([`super::staggered`]) and the monolithic scheme's
//! ([`super::monolithic`]).
//!
//! A step is cut back and retried when its attempt fails (Newton, the iteration cap), or
//! when d changes by more than a set amount (except for crack jumps and crawls, see
//! `TimeStepping::max_dd` and `SolverSettings::stall_factor`); the case fails, keeping
//! its last good state, once the step would fall below the minimum. History, d and the HM
//! state are committed only when a step is accepted.

use crate::fem::SparseSystem;
use crate::linsolve::{DirectSolver, Method, SolveStats};
use crate::model::hm::HmProblem;
use crate::model::phase_field::PhaseFieldProblem;
use crate::solver::anderson::Anderson;
use crate::solver::extrapolate::{ModeExtrapolation, Reach, MONOTONE_REACH};
use crate::solver::monolithic::Monolithic;
use crate::solver::newton::{self, LinearSolver, NewtonSettings};
use std::fmt;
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
    /// Fig. 4's staggered iteration ([`crate::solver::staggered`]).
    #[default]
    Staggered,
    /// Newton on (u, p, d) together ([`crate::solver::monolithic`]); an attempt it does not
    /// converge is solved staggered (`Timings::fallback_steps`).
    Monolithic,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverSettings {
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
    /// Extrapolate the staggered passes of d where they converge linearly with one
    /// dominant mode ([`crate::solver::extrapolate`]): to their limit, or with
    /// `monotone_history` only as far as `MONOTONE_REACH` more passes would go. Not at the
    /// minimum step.
    pub extrapolation: bool,
    pub time: TimeStepping,
}

/// The defaults of a study file's `solver` section and time-step rules (`schema` reads
/// them from here). The steps, a first one of 1 s and 1e-3 to 50 s, are a study's
/// defaults too; `schema` keeps those as quantities with units.
impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            newton: NewtonSettings::default(),
            scheme: Scheme::Staggered,
            max_iterations: 50,
            d_tol: 1e-4,
            stall_factor: 10.0,
            monotone_history: false,
            anderson_depth: 0,
            extrapolation: false,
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
/// accepted (see `SolverSettings::stall_factor`): cutting further only repeats the crawl.
pub const CRAWL_CUTS: usize = 3;

/// At the minimum step the staggered cap is this many times `max_iterations`: there the
/// step cannot be cut further, and a crack that grows unstably at fixed load (such as
/// through the last ligament to a drained boundary) advances about one element per
/// staggered iteration, so it needs more iterations than a rate-limited step.
pub const MIN_STEP_CAP_FACTOR: usize = 6;

/// Largest difference between two nodal fields.
pub(super) fn max_change(a: &[f64], b: &[f64]) -> f64 {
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
    /// Extrapolations of the accepted attempt's staggered passes (`solver.extrapolation`).
    pub extrapolations: usize,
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
    pub settings: SolverSettings,
    pub state: State,
    pub(super) dt: f64,
    pub(super) hm_solver: DirectSolver,
    pub(super) pf_solver: DirectSolver,
    pub(super) hm_sys: SparseSystem,
    pub(super) pf_sys: SparseSystem,
    pub(super) dx: Vec<f64>,
    /// Work buffer: where the current HM solve started (`newton::solve_or_plain`).
    pub(super) x_start: Vec<f64>,
    pub(super) x_trial: Vec<f64>,
    pub(super) d_trial: Vec<f64>,
    /// Rate of change of x over the last accepted step, if any: the first HM iterate of
    /// a step extrapolates it (the predictor). Extrapolating d as well (bounded by the
    /// accepted d and 1) was tried twice: with LDLᵀ and GMRES it more than tripled the LU
    /// fallbacks on the paper's mesh (47 against 13 in 20 steps); with the LU and chord
    /// steps it cut the ci gas case's staggered iterations from 709 to 523 but not its
    /// factorisations (975 against 979; another path, L 11.5 mm at the end against 10.5),
    /// and on the paper gas case to 900 s it took 207 factorisations and 3 rejections
    /// against 151 and 2.
    pub(super) x_rate: Vec<f64>,
    pub(super) have_rate: bool,
    /// Highest water pressure of the accepted state and its rate over the last accepted
    /// step (`TimeStepping::max_pressure_turn`).
    pub(super) pressure_trend: Option<(f64, f64)>,
    pub(super) d_new: Vec<f64>,
    pub(super) d_mixed: Vec<f64>,
    pub(super) anderson: Anderson,
    pub(super) extrapolation: ModeExtrapolation,
    pub(super) force: Vec<[f64; 4]>,
    pub(super) h_trial: Vec<[f64; 4]>,
    pub(super) times: Timings,
    /// Each step starts without a factorisation kept from the previous one
    /// ([`Simulation::set_clean_step_boundaries`]).
    pub(super) clean_step_boundaries: bool,
    /// The monolithic scheme's coupled problem and LU, with `Scheme::Monolithic`.
    pub(super) monolithic: Option<Monolithic>,
    /// The current step's attempts that fell back to the staggered scheme.
    pub(super) fallbacks: Vec<Rejection>,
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
pub(super) struct AttemptError {
    pub(super) reason: String,
    pub(super) stalled: Option<f64>,
    /// Staggered iterations taken.
    pub(super) iterations: usize,
    pub(super) newton_iterations: usize,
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
pub(super) struct Attempt {
    pub(super) iterations: usize,
    pub(super) newton_iterations: usize,
    pub(super) monolithic: bool,
}

impl Simulation {
    /// Starts at t = 0 with u = 0, p = p0, d = 1 on initial damage and H = 0.
    pub fn new(hm: HmProblem, pf: PhaseFieldProblem, settings: SolverSettings, p0: f64) -> Self {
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
            extrapolation: ModeExtrapolation::default(),
            force: vec![[0.0; 4]; n_elems],
            h_trial: vec![[0.0; 4]; n_elems],
            clean_step_boundaries: false,
            monolithic: match settings.scheme {
                Scheme::Monolithic => Some(Monolithic::new(&hm)),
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
            let reason = match self.attempt_scheme(dt, cap, at_min) {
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
            extrapolations: self.extrapolation.taken,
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

    /// An attempt of the configured scheme. The history keeps the largest force of all
    /// the attempt's iterates with `monotone_history`, and in staggered attempts at the
    /// minimum step (`at_min`). Those are solved staggered only: they get more iterations
    /// than any other attempt (`MIN_STEP_CAP_FACTOR`), and are the last resort before a
    /// case fails.
    fn attempt_scheme(&mut self, dt: f64, cap: usize, at_min: bool) -> Result<Attempt, AttemptError> {
        let monotone = self.settings.monotone_history;
        if !at_min && self.monolithic.is_some() {
            match self.attempt_monolithic(dt, monotone) {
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
        // Attempts at the minimum step, the last resort, keep the plain passes.
        let reach =
            (self.settings.extrapolation && !at_min).then_some(if monotone { MONOTONE_REACH } else { Reach::Limit });
        self.attempt(dt, cap, at_min || monotone, reach)
    }

    /// Starts an attempt of `dt`: the trial x extrapolated along the last accepted step's
    /// rate (the accepted x before the first step), d and the history the accepted ones.
    pub(super) fn start_trial(&mut self, dt: f64) {
        self.x_trial.copy_from_slice(&self.state.x);
        self.d_trial.copy_from_slice(&self.state.d);
        if self.have_rate {
            for ((x, r), x0) in self.x_trial.iter_mut().zip(&self.x_rate).zip(&self.state.x) {
                *x = x0 + dt * r;
            }
        }
        self.h_trial.copy_from_slice(&self.state.history);
        self.extrapolation.reset();
    }

    /// Newton on the HM unknowns of the step of `dt` at the trial d, from the trial x. The
    /// extrapolated start of a step's `first` solve can lie where Newton does not converge
    /// (an opening fracture's cubic law); the accepted state is then the safe start. With
    /// `retry`, a solve whose chord steps fail is redone with plain Newton
    /// ([`newton::solve_or_plain`]).
    pub(super) fn solve_hm(
        &mut self,
        dt: f64,
        first: bool,
        retry: bool,
    ) -> Result<newton::NewtonReport, newton::NewtonError> {
        let step = self
            .hm
            .step(&self.state.x, &self.d_trial, self.state.t + dt, dt)
            .with_start_damage(&self.state.d);
        let t = Instant::now();
        let mut safe_start = !(first && self.have_rate);
        let report = loop {
            let (r, redone) = if retry {
                newton::solve_or_plain(
                    &step,
                    &mut self.x_trial,
                    &mut self.x_start,
                    &mut self.hm_solver,
                    &mut self.hm_sys,
                    &mut self.dx,
                    &self.settings.newton,
                )
            } else {
                let r = newton::solve(
                    &step,
                    &mut self.x_trial,
                    &mut self.hm_solver,
                    &mut self.hm_sys,
                    &mut self.dx,
                    &self.settings.newton,
                );
                (r, false)
            };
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

/// The history of one staggered iteration (the maximum over time of the driving force of
/// Eq. 40 or 49): per quadrature point the larger of the driving force `force` and a floor,
/// the history `accepted` at the last accepted step or, with `monotone`, the trial history
/// itself, which then keeps the largest force of all the step's iterations.
pub(super) fn update_history(trial: &mut [[f64; 4]], force: &[[f64; 4]], accepted: &[[f64; 4]], monotone: bool) {
    for ((h, f), hn) in trial.iter_mut().zip(force).zip(accepted) {
        for q in 0..4 {
            let floor = if monotone { h[q] } else { hn[q] };
            h[q] = floor.max(f[q]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{pressure_resolved, update_history};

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
}
