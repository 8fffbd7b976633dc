//! Backward-Euler time loop over a prescribed list of step end times.

use crate::fem::SparseSystem;
use crate::linsolve::{DirectSolver, Method};
use crate::model::hm::HmProblem;
use crate::solver::newton::{self, NewtonError, NewtonReport, NewtonSettings};

/// Step end times: a first step of `dt0`, then steps growing by `growth` up to `dt_max`,
/// shortened where needed to land exactly on each of `hit` and on `t_end`.
pub fn step_times(dt0: f64, growth: f64, dt_max: f64, t_end: f64, hit: &[f64]) -> Vec<f64> {
    let mut marks: Vec<f64> = hit.iter().copied().filter(|&t| t > 0.0 && t < t_end).collect();
    marks.push(t_end);
    marks.sort_by(f64::total_cmp);
    let mut times = Vec::new();
    let (mut t, mut dt) = (0.0, dt0);
    for m in marks {
        while t < m * (1.0 - 1e-12) {
            let next = if t + dt >= m * (1.0 - 1e-9) { m } else { t + dt };
            times.push(next);
            t = next;
            dt = (dt * growth).min(dt_max);
        }
    }
    times
}

/// An accepted step.
#[derive(Clone, Debug)]
pub struct StepRecord {
    pub t: f64,
    pub dt: f64,
    pub newton: NewtonReport,
}

/// Runs `problem` with a fixed phase field `d` from state `x` (at t = 0) through `times`,
/// calling `on_step` after every accepted step. On failure returns the time it failed at
/// and why; `x` then holds the last good state.
pub fn run_fixed_damage(
    problem: &HmProblem,
    x: &mut [f64],
    d: &[f64],
    times: &[f64],
    settings: &NewtonSettings,
    mut on_step: impl FnMut(&StepRecord, &[f64]),
) -> Result<Vec<StepRecord>, (f64, NewtonError)> {
    let mut solver = DirectSolver::new(Method::Lu);
    let mut sys = SparseSystem::new(&problem.pattern);
    let mut dx = Vec::new();
    let mut x_n = x.to_vec();
    let mut trial = x.to_vec();
    let mut records = Vec::with_capacity(times.len());
    let mut t = 0.0;
    for &t_next in times {
        let dt = t_next - t;
        trial.copy_from_slice(&x_n);
        let report = newton::solve(
            &problem.step(&x_n, d, t_next, dt),
            &mut trial,
            &mut solver,
            &mut sys,
            &mut dx,
            settings,
        )
        .map_err(|e| (t_next, e))?;
        x_n.copy_from_slice(&trial);
        x.copy_from_slice(&trial);
        let rec = StepRecord {
            t: t_next,
            dt,
            newton: report,
        };
        on_step(&rec, x);
        records.push(rec);
        t = t_next;
    }
    Ok(records)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_times_hit_marks_and_grow() {
        let t = step_times(1e-3, 2.0, 1.0, 5.0, &[0.01, 2.5]);
        assert!(t.contains(&0.01) && t.contains(&2.5));
        assert_eq!(*t.last().unwrap(), 5.0);
        assert!(t.windows(2).all(|w| w[1] > w[0]));
        assert!(t.windows(2).all(|w| w[1] - w[0] <= 1.0 + 1e-12));
        assert!((t[0] - 1e-3).abs() < 1e-15);
    }
}
