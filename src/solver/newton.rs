//! Newton's method with a consistent tangent, a backtracking line search and a
//! convergence report per step.
//!
//! A problem supplies its residual R(x) and tangent at a trial state; convergence is
//! judged per field group: ‖R_g‖ ≤ rtol · ‖scale_g‖, where scale_g collects the magnitude of
//! every contribution to those rows, so "small" means small compared with the forces or
//! fluxes actually present.

pub use crate::fem::nonlinear::{GroupNorm, NonlinearProblem};
use crate::fem::SparseSystem;
use crate::linsolve::{DirectSolver, SolveError};
use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonSettings {
    pub rtol: f64,
    /// Cap on iterations with a fresh factorisation.
    pub max_iterations: usize,
    /// Which factorisations chord steps (modified Newton) may reuse; see [`Chord`].
    pub chord: Chord,
    pub linear: LinearSolver,
}

/// Modified Newton: a correction with a kept factorisation (a chord step) is taken while
/// each such step cuts the largest relative residual by at least `CHORD_RATIO`;
/// otherwise the Jacobian is refactorised. The converged state meets the same `rtol`
/// either way; only the path to it changes. Before a likely chord step only the residual
/// is assembled (`NonlinearProblem::assemble_residual`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Chord {
    /// Every correction with a fresh factorisation (plain Newton).
    Off,
    /// Chord steps with a factorisation of the same solve only: its first correction is
    /// fresh. The default: on the paper mesh's gas case to 900 s it took 151 instead of
    /// 254 factorisations and 78 s instead of 101 s (side by side), with the same steps
    /// and staggered iterations and p_inj within 7e-8 MPa of plain Newton's.
    WithinSolve,
    /// Chord steps with whatever factorisation the solver holds, also one of an earlier
    /// solve (an earlier staggered pass or step).
    AcrossSolves,
}

/// How each Newton correction is solved.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LinearSolver {
    /// Pivoting sparse LU of the Jacobian (`linsolve::multifrontal`): on the paper's mesh
    /// 1.5× the LDLᵀ of the same pattern, and the default since it is exact.
    Lu,
    /// GMRES preconditioned by the LDLᵀ of the Jacobian's symmetric part after the flow
    /// rows change sign (`linsolve::Method::QuasiDefinite`), a factorisation kept while it
    /// serves; LU where GMRES does not converge. It was the default while the LU was faer's
    /// COLAMD-ordered one (5–8× the LDLᵀ); with the multifrontal LU the 20 steps of
    /// `bentofrac bench` took as long with it as with `Lu` (92 s against 95 s, one run on
    /// a shared machine), and the ci cases of `water_isotropic_rfc` 20–30 % longer.
    LdltGmres,
}

/// Chord steps go on while each cuts the largest relative residual by at least this factor
/// (one that makes it grow is undone).
pub const CHORD_RATIO: f64 = 0.5;
/// Cap on chord steps per solve.
pub const MAX_CHORD_STEPS: usize = 60;
/// Halvings of a fresh Newton correction that made the largest relative residual grow
/// (backtracking line search); the last halving is kept whatever it gives, so that a
/// solve never stops for want of descent.
pub const MAX_BACKTRACKS: usize = 4;
/// Fresh corrections taken in full before the line search starts. A converging Newton
/// solve often lets one group's residual grow for a step on its way in; halving those
/// steps doubled the iterations of the Sect. 6.1 cases, so the line search is kept for
/// solves that are still far off after this many (a wandering or cycling iteration).
pub const LINE_SEARCH_AFTER: usize = 5;
/// A solve within this factor of `rtol` whose last fresh correction did not cut the largest
/// relative residual by `CHORD_RATIO` has reached the round-off floor of the assembled
/// residual and is accepted: further corrections only stir the floor. On the paper's
/// anisotropic GFC (3,5) case the water-pressure residual stagnates at 1–4e-8 (rtol 1e-8)
/// once the fracture is long, through 25 fresh corrections, and the step was cut to no end.
pub const ROUND_OFF_FACTOR: f64 = 10.0;

/// An iterative linear solve is asked for the accuracy that would bring the residual to
/// this fraction of `rtol` if the problem were linear (an inexact Newton method)...
pub const FORCING: f64 = 0.1;
/// ...except within this factor of `rtol`, where it is asked for its best. Without this
/// exception the σ0 = 5 MPa case of `water_isotropic_rfc`'s ci profile accepted 461 Newton
/// solves at the round-off floor (`ROUND_OFF_FACTOR`), and its water balance closed to
/// 8e-7 instead of 3e-10.
pub const EXACT_BELOW: f64 = 100.0;

impl Default for NewtonSettings {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            max_iterations: 25,
            chord: Chord::WithinSolve,
            linear: LinearSolver::Lu,
        }
    }
}

/// What happened in one Newton solve: relative residual of each group per iteration.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NewtonReport {
    pub groups: Vec<&'static str>,
    /// history[i][g]: relative residual of group g before correction i.
    pub history: Vec<Vec<f64>>,
    /// Corrections applied (chord steps included).
    pub iterations: usize,
    /// Of those, corrections with a fresh factorisation.
    pub factorisations: usize,
    /// Halvings of corrections by the line search.
    pub backtracks: usize,
    /// Accepted at the round-off floor (within `ROUND_OFF_FACTOR`·rtol, no longer
    /// contracting) rather than below rtol.
    pub at_floor: bool,
}

impl fmt::Display for NewtonReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} iteration(s); relative residuals:", self.iterations)?;
        for (i, h) in self.history.iter().enumerate() {
            write!(f, " [{i}:")?;
            for (g, v) in self.groups.iter().zip(h) {
                write!(f, " {g} {v:.2e}")?;
            }
            write!(f, "]")?;
        }
        Ok(())
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum NewtonError {
    NotConverged(NewtonReport),
    NonFinite(NewtonReport),
    Linear(SolveError, NewtonReport),
    /// Converged to a state the problem rejects (`NonlinearProblem::inadmissible`).
    Inadmissible(String, NewtonReport),
}

impl fmt::Display for NewtonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NewtonError::NotConverged(r) => write!(f, "Newton did not converge: {r}"),
            NewtonError::NonFinite(r) => write!(f, "Newton produced a non-finite residual: {r}"),
            NewtonError::Linear(e, r) => write!(f, "{e} during Newton: {r}"),
            NewtonError::Inadmissible(why, r) => write!(f, "Newton converged to a non-physical state ({why}): {r}"),
        }
    }
}

impl std::error::Error for NewtonError {}

/// [`solve`], and where chord steps did not converge, [`solve`] again from the same
/// start with plain Newton (chord steps only shorten the path, so they must not lose a
/// solve that plain Newton finds: the paper-resolution σ0 = 3 MPa case of
/// `water_isotropic_rfc` failed at its breakthrough without this). `start` is a work
/// buffer for the starting state. Returns the result and whether plain Newton redid it.
pub fn solve_or_plain(
    problem: &impl NonlinearProblem,
    x: &mut [f64],
    start: &mut [f64],
    solver: &mut DirectSolver,
    sys: &mut SparseSystem,
    dx: &mut Vec<f64>,
    settings: &NewtonSettings,
) -> (Result<NewtonReport, NewtonError>, bool) {
    start.copy_from_slice(x);
    let r = solve(problem, x, solver, sys, dx, settings);
    if r.is_ok() || settings.chord == Chord::Off {
        return (r, false);
    }
    x.copy_from_slice(start);
    let plain = NewtonSettings {
        chord: Chord::Off,
        ..*settings
    };
    (solve(problem, x, solver, sys, dx, &plain), true)
}

/// Solves R(x) = 0 starting from `x`, which holds the solution on success. `sys` and
/// `dx` are caller-owned work buffers, reused across steps.
pub fn solve(
    problem: &impl NonlinearProblem,
    x: &mut [f64],
    solver: &mut DirectSolver,
    sys: &mut SparseSystem,
    dx: &mut Vec<f64>,
    settings: &NewtonSettings,
) -> Result<NewtonReport, NewtonError> {
    let mut report = NewtonReport {
        groups: problem.group_names().to_vec(),
        ..Default::default()
    };
    problem.prepare(x);
    dx.resize(x.len(), 0.0);
    let mut chord_steps = 0;
    // Chord steps are tried while the iteration contracts: at the start (with whatever
    // factorisation the solver holds) and after a fresh step that cut the residual by
    // CHORD_RATIO. Once a fresh step fails to, this solve is plain Newton to the end.
    let mut chord_ok = true;
    // Largest relative residual before the last correction, and whether it was a chord step.
    let mut last: Option<(f64, bool)> = None;
    // Halvings of the current fresh correction so far.
    let mut halvings = 0;
    let chord_allowed = |chord_ok: bool, chord_steps: usize, solver: &DirectSolver, fresh: usize| {
        let held = match settings.chord {
            Chord::Off => false,
            Chord::WithinSolve => fresh > 0,
            Chord::AcrossSolves => true,
        };
        held && chord_ok && chord_steps < MAX_CHORD_STEPS && solver.has_factor(problem.pattern())
    };
    loop {
        // Where the next correction is likely a chord step, the tangent is not assembled;
        // should the step turn out fresh after all, it is assembled then at the same x.
        let residual_only = chord_allowed(chord_ok, chord_steps, solver, report.factorisations);
        let norms = if residual_only {
            problem.assemble_residual(x, sys)
        } else {
            problem.assemble(x, sys)
        };
        let rel: Vec<f64> = norms.iter().map(GroupNorm::relative).collect();
        let finite = norms.iter().all(|n| n.residual.is_finite() && n.scale.is_finite());
        let worst = rel.iter().copied().fold(0.0, f64::max);
        let stagnant = matches!(last, Some((prev, false)) if worst > CHORD_RATIO * prev);
        match last.take() {
            Some((prev, true)) if !finite || worst > prev => {
                // The chord step made things worse: undo it and refactorise where it started.
                for (xi, d) in x.iter_mut().zip(dx.iter()) {
                    *xi -= d;
                }
                report.iterations -= 1;
                chord_ok = false;
                continue;
            }
            Some((prev, false))
                if (!finite || worst > prev)
                    && halvings < MAX_BACKTRACKS
                    && report.factorisations > LINE_SEARCH_AFTER =>
            {
                // A fresh correction that overshot: take half of it (x − dx/2 with the
                // halved dx is the start plus the halved correction).
                for (xi, d) in x.iter_mut().zip(dx.iter_mut()) {
                    *d *= 0.5;
                    *xi -= *d;
                }
                halvings += 1;
                report.backtracks += 1;
                last = Some((prev, false));
                continue;
            }
            Some((prev, _)) => chord_ok = worst <= CHORD_RATIO * prev,
            None => {}
        }
        halvings = 0;
        report.history.push(rel);
        if !finite {
            return Err(NewtonError::NonFinite(report));
        }
        let floor = stagnant && worst <= ROUND_OFF_FACTOR * settings.rtol;
        if worst <= settings.rtol || floor {
            report.at_floor = worst > settings.rtol;
            return match problem.inadmissible(x) {
                Some(why) => Err(NewtonError::Inadmissible(why, report)),
                None => Ok(report),
            };
        }
        let chord = chord_allowed(chord_ok, chord_steps, solver, report.factorisations);
        if chord {
            chord_steps += 1;
            if let Err(e) = solver.solve_reusing(problem.pattern(), sys, dx) {
                return Err(NewtonError::Linear(e, report));
            }
        } else {
            if report.factorisations == settings.max_iterations {
                return Err(NewtonError::NotConverged(report));
            }
            if residual_only {
                problem.assemble(x, sys);
            }
            // Near the tolerance the solve is as accurate as the solver allows, so that a
            // correction that fails to contract there is the residual's round-off floor
            // and not the linear solve's slack.
            let accuracy = if worst <= EXACT_BELOW * settings.rtol {
                0.0
            } else {
                FORCING * settings.rtol / worst
            };
            solver.set_accuracy(accuracy);
            if let Err(e) = solver.solve(problem.pattern(), sys, dx) {
                return Err(NewtonError::Linear(e, report));
            }
            report.factorisations += 1;
        }
        problem.limit_correction(x, dx);
        last = Some((worst, chord));
        for (xi, d) in x.iter_mut().zip(dx.iter()) {
            *xi += d;
        }
        report.iterations += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::SparsePattern;
    use crate::linsolve::Method;

    /// One unknown with residual and derivative `f(x, k)` at the k-th assembly; with
    /// `positive` set, only x > 0 is admissible.
    struct Scalar<F> {
        pattern: SparsePattern,
        f: F,
        calls: std::cell::Cell<usize>,
        positive: bool,
    }

    impl<F: Fn(f64, usize) -> (f64, f64)> NonlinearProblem for Scalar<F> {
        fn pattern(&self) -> &SparsePattern {
            &self.pattern
        }
        fn group_names(&self) -> &'static [&'static str] {
            &["x"]
        }
        fn prepare(&self, _: &mut [f64]) {}
        fn assemble(&self, x: &[f64], sys: &mut SparseSystem) -> Vec<GroupNorm> {
            sys.clear();
            let k = self.calls.get();
            self.calls.set(k + 1);
            let (r, dr) = (self.f)(x[0], k);
            sys.values[self.pattern.diag_slot(0)] = dr;
            sys.rhs[0] = -r;
            vec![GroupNorm {
                residual: r.abs(),
                scale: 1.0,
            }]
        }
        fn inadmissible(&self, x: &[f64]) -> Option<String> {
            (self.positive && x[0] <= 0.0).then(|| format!("x = {}", x[0]))
        }
    }

    fn scalar(f: impl Fn(f64, usize) -> (f64, f64), x0: f64) -> (Result<NewtonReport, NewtonError>, f64) {
        scalar_admitting(f, x0, false)
    }

    fn scalar_admitting(
        f: impl Fn(f64, usize) -> (f64, f64),
        x0: f64,
        positive: bool,
    ) -> (Result<NewtonReport, NewtonError>, f64) {
        let dofs = [0usize];
        let problem = Scalar {
            pattern: SparsePattern::new(1, std::iter::once(&dofs[..])),
            f,
            calls: Default::default(),
            positive,
        };
        let mut x = vec![x0];
        let mut sys = SparseSystem::new(&problem.pattern);
        let mut solver = DirectSolver::new(Method::Lu);
        // Plain Newton: these tests are about its line search and floor.
        let settings = NewtonSettings {
            chord: Chord::Off,
            ..NewtonSettings::default()
        };
        let r = solve(&problem, &mut x, &mut solver, &mut sys, &mut Vec::new(), &settings);
        (r, x[0])
    }

    /// R(x) = x − 1 evaluated with an alternating error of size `floor` (round-off in a
    /// residual summed from large, cancelling terms): Newton cannot get below it.
    fn floored(floor: f64) -> Result<NewtonReport, NewtonError> {
        let f = |x: f64, k: usize| {
            let sign = if k.is_multiple_of(2) { 1.0 } else { -1.0 };
            (x - 1.0 + sign * floor, 1.0)
        };
        scalar(f, 0.0).0
    }

    #[test]
    fn a_stagnant_residual_near_rtol_is_accepted_at_the_floor_and_one_far_above_is_not() {
        let rtol = NewtonSettings::default().rtol;
        let r = floored(3.0 * rtol).expect("accepted at the floor");
        assert!(r.at_floor && r.factorisations == 2, "{r:?}");
        let r = floored(0.1 * rtol).expect("converges");
        assert!(!r.at_floor, "{r:?}");
        match floored(30.0 * rtol) {
            Err(NewtonError::NotConverged(r)) => assert!(!r.at_floor),
            other => panic!("a floor at 30 rtol must not be accepted: {other:?}"),
        }
    }

    /// One unknown, R(x) = x³ − 2x + c: from x0 = 0 with c = 2 plain Newton cycles
    /// 0 → 1 → 0 → … for ever; the line search breaks the cycle and finds the root
    /// −1.7693. With c = 0 from x0 = 1.5 it converges at once, in full steps.
    fn cubic(c: f64, x0: f64) -> (Result<NewtonReport, NewtonError>, f64) {
        scalar(|x, _| (x.powi(3) - 2.0 * x + c, 3.0 * x * x - 2.0), x0)
    }

    #[test]
    fn line_search_breaks_a_newton_cycle() {
        let (r, x) = cubic(2.0, 0.0);
        let report = r.expect("converges");
        assert!(
            (x.powi(3) - 2.0 * x + 2.0).abs() < 1e-8 && (x + 1.7693).abs() < 1e-4,
            "x = {x}"
        );
        assert!(report.backtracks > 0, "{report:?}");
        let (r, x) = cubic(0.0, 1.5);
        let report = r.expect("converges");
        assert!((x - 2f64.sqrt()).abs() < 1e-8 && report.backtracks == 0, "{report:?}");
    }

    /// Two unknowns, R = (x₀³ + x₀ − 10, x₁ + x₀²/10 − 1), the tangent scaled by 1.5 so
    /// that a chord step contracts but a fresh one is not exact. With residual-only
    /// assemblies the chord steps' matrix is poison (NaN): the solve must not read it, and
    /// the iterates must equal those of full assemblies bit for bit.
    struct Chorded {
        pattern: SparsePattern,
        residual_only: bool,
        tangents: std::cell::Cell<usize>,
        residuals: std::cell::Cell<usize>,
    }

    impl Chorded {
        fn new(residual_only: bool) -> Self {
            let dofs = [0usize, 1];
            Self {
                pattern: SparsePattern::new(2, std::iter::once(&dofs[..])),
                residual_only,
                tangents: Default::default(),
                residuals: Default::default(),
            }
        }

        fn residual(x: &[f64], sys: &mut SparseSystem) -> Vec<GroupNorm> {
            let r = [x[0].powi(3) + x[0] - 10.0, x[1] + x[0] * x[0] / 10.0 - 1.0];
            sys.rhs.copy_from_slice(&[-r[0], -r[1]]);
            vec![GroupNorm {
                residual: r[0].hypot(r[1]),
                scale: 10.0,
            }]
        }
    }

    impl NonlinearProblem for Chorded {
        fn pattern(&self) -> &SparsePattern {
            &self.pattern
        }
        fn group_names(&self) -> &'static [&'static str] {
            &["x"]
        }
        fn prepare(&self, _: &mut [f64]) {}
        fn assemble(&self, x: &[f64], sys: &mut SparseSystem) -> Vec<GroupNorm> {
            self.tangents.set(self.tangents.get() + 1);
            sys.clear();
            let p = &self.pattern;
            let j = [[3.0 * x[0] * x[0] + 1.0, 0.0], [x[0] / 5.0, 1.0]];
            for (r, row) in j.iter().enumerate() {
                for (c, v) in row.iter().enumerate() {
                    sys.values[p.slot(r, c).unwrap()] = 1.5 * v;
                }
            }
            Self::residual(x, sys)
        }
        fn assemble_residual(&self, x: &[f64], sys: &mut SparseSystem) -> Vec<GroupNorm> {
            if !self.residual_only {
                return self.assemble(x, sys);
            }
            self.residuals.set(self.residuals.get() + 1);
            sys.values.fill(f64::NAN);
            Self::residual(x, sys)
        }
    }

    #[test]
    fn chord_steps_assemble_only_the_residual_and_take_the_same_path() {
        let run = |residual_only: bool| {
            let problem = Chorded::new(residual_only);
            let mut x = vec![2.5, 0.0];
            let mut sys = SparseSystem::new(&problem.pattern);
            let mut solver = DirectSolver::new(Method::Lu);
            let settings = NewtonSettings {
                chord: Chord::AcrossSolves,
                ..NewtonSettings::default()
            };
            let report = solve(&problem, &mut x, &mut solver, &mut sys, &mut Vec::new(), &settings).expect("converges");
            (x, report, problem.tangents.get(), problem.residuals.get())
        };
        let (x_full, r_full, _, _) = run(false);
        let (x, r, tangents, residuals) = run(true);
        assert!((x[0] - 2.0).abs() < 1e-8 && (x[1] - 0.6).abs() < 1e-8, "{x:?}");
        assert_eq!((x.clone(), r.history.clone()), (x_full, r_full.history));
        let chords = r.iterations - r.factorisations;
        assert!(chords >= 3 && r.factorisations >= 1, "{r:?}");
        // Every chord step started from a residual-only assembly; a tangent was assembled
        // once per fresh factorisation, plus where a likely chord step turned out fresh.
        assert!(
            residuals >= chords,
            "{residuals} residual-only assemblies for {chords} chord steps"
        );
        assert!(tangents <= 2 * r.factorisations + 1, "{tangents} tangents for {r:?}");
    }

    /// Two solves of the `Chorded` problem in a row with one solver, so that the second
    /// starts with the first one's LU held: within a solve the first correction is fresh
    /// and chord steps follow; across solves the second takes chord steps from the start;
    /// plain Newton never does. All three reach the root.
    #[test]
    fn chord_scopes_decide_which_factorisations_are_reused() {
        let two_solves = |chord: Chord| {
            let problem = Chorded::new(true);
            let mut sys = SparseSystem::new(&problem.pattern);
            let mut solver = DirectSolver::new(Method::Lu);
            let settings = NewtonSettings {
                chord,
                ..NewtonSettings::default()
            };
            [2.5, 2.2].map(|x0| {
                let mut x = vec![x0, 0.0];
                let r = solve(&problem, &mut x, &mut solver, &mut sys, &mut Vec::new(), &settings).expect("converges");
                // rtol 1e-8 of the scale 10 leaves residuals of 1e-7.
                assert!(
                    (x[0] - 2.0).abs() < 1e-6 && (x[1] - 0.6).abs() < 1e-6,
                    "{chord:?}: {x:?}"
                );
                r
            })
        };
        for r in two_solves(Chord::Off) {
            assert_eq!(r.iterations, r.factorisations, "plain Newton: {r:?}");
        }
        // The second solve holds an LU but must start fresh all the same.
        for r in two_solves(Chord::WithinSolve) {
            assert!(r.factorisations >= 1 && r.iterations > r.factorisations, "{r:?}");
        }
        let [_, second] = two_solves(Chord::AcrossSolves);
        assert_eq!(second.factorisations, 0, "the first solve's LU serves: {second:?}");
    }

    /// `Chorded` whose residual-only assemblies are broken (NaN): every solve that takes
    /// a chord step fails, and plain Newton, which never takes one, does not.
    struct ChordTrap(Chorded);

    impl NonlinearProblem for ChordTrap {
        fn pattern(&self) -> &SparsePattern {
            self.0.pattern()
        }
        fn group_names(&self) -> &'static [&'static str] {
            self.0.group_names()
        }
        fn prepare(&self, _: &mut [f64]) {}
        fn assemble(&self, x: &[f64], sys: &mut SparseSystem) -> Vec<GroupNorm> {
            self.0.assemble(x, sys)
        }
        fn assemble_residual(&self, x: &[f64], sys: &mut SparseSystem) -> Vec<GroupNorm> {
            let norms = self.0.assemble(x, sys);
            sys.rhs.fill(f64::NAN);
            norms
                .into_iter()
                .map(|g| GroupNorm {
                    residual: f64::NAN,
                    ..g
                })
                .collect()
        }
    }

    #[test]
    fn a_solve_that_chord_steps_lose_is_redone_with_plain_newton_from_its_start() {
        let problem = ChordTrap(Chorded::new(true));
        let mut sys = SparseSystem::new(&problem.0.pattern);
        let mut solver = DirectSolver::new(Method::Lu);
        let chorded = NewtonSettings::default();
        assert_eq!(chorded.chord, Chord::WithinSolve);
        let mut x = vec![2.5, 0.0];
        let lost = solve(&problem, &mut x, &mut solver, &mut sys, &mut Vec::new(), &chorded);
        assert!(lost.is_err(), "the trap works: {lost:?}");
        for (settings, redone) in [
            (chorded, true),
            (
                NewtonSettings {
                    chord: Chord::Off,
                    ..chorded
                },
                false,
            ),
        ] {
            let (mut x, mut start) = (vec![2.5, 0.0], vec![0.0; 2]);
            let (r, was_redone) = solve_or_plain(
                &problem,
                &mut x,
                &mut start,
                &mut solver,
                &mut sys,
                &mut Vec::new(),
                &settings,
            );
            let r = r.expect("plain Newton converges");
            assert_eq!(
                (was_redone, r.iterations),
                (redone, r.factorisations),
                "{settings:?}: {r:?}"
            );
            assert!((x[0] - 2.0).abs() < 1e-6 && (x[1] - 0.6).abs() < 1e-6, "{x:?}");
            assert_eq!(start, [2.5, 0.0], "the start it was redone from");
        }
    }

    /// R(x) = x² − 4 has the roots ±2; where only x > 0 is physical, the root −2 that
    /// Newton reaches from x0 = −3 is reported as a failure, and +2 from x0 = 3 is not.
    #[test]
    fn a_converged_but_inadmissible_state_is_a_failure() {
        let f = |x: f64, _| (x * x - 4.0, 2.0 * x);
        match scalar_admitting(f, -3.0, true) {
            (Err(NewtonError::Inadmissible(why, _)), x) => {
                assert!((x + 2.0).abs() < 1e-8 && why.contains("x = -2"), "{why}")
            }
            other => panic!("the root −2 must be rejected: {other:?}"),
        }
        let (r, x) = scalar_admitting(f, 3.0, true);
        assert!(r.is_ok() && (x - 2.0).abs() < 1e-8, "{r:?}, x = {x}");
        let (r, x) = scalar_admitting(f, -3.0, false);
        assert!(r.is_ok() && (x + 2.0).abs() < 1e-8, "{r:?}, x = {x}");
    }
}
