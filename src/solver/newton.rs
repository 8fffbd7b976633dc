//! Newton's method with a consistent tangent and a convergence report per step.
//!
//! A problem supplies its residual R(x) and tangent at a trial state; convergence is
//! judged per field group: ‖R_g‖ ≤ rtol · ‖scale_g‖, where scale_g collects the magnitude of
//! every contribution to those rows, so "small" means small compared with the forces or
//! fluxes actually present.

use crate::fem::{SparsePattern, SparseSystem};
use crate::linsolve::{DirectSolver, SolveError};
use std::fmt;

/// Residual and reference magnitude of one field group (2-norms over its free rows).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GroupNorm {
    pub residual: f64,
    pub scale: f64,
}

impl GroupNorm {
    pub fn relative(&self) -> f64 {
        if self.scale > 0.0 {
            self.residual / self.scale
        } else if self.residual == 0.0 {
            0.0
        } else {
            f64::INFINITY
        }
    }
}

/// Something Newton's method can solve.
pub trait NonlinearProblem {
    fn pattern(&self) -> &SparsePattern;
    /// Names of the field groups whose norms `assemble` returns.
    fn group_names(&self) -> &'static [&'static str];
    /// Imposes Dirichlet values on a trial state.
    fn prepare(&self, x: &mut [f64]);
    /// Fills `sys` with the tangent and −R (constrained rows already replaced by zero
    /// corrections) and returns the residual norms per group.
    fn assemble(&self, x: &[f64], sys: &mut SparseSystem) -> Vec<GroupNorm>;
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonSettings {
    pub rtol: f64,
    pub max_iterations: usize,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            max_iterations: 25,
        }
    }
}

/// What happened in one Newton solve: relative residual of each group per iteration.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NewtonReport {
    pub groups: Vec<&'static str>,
    /// history[i][g]: relative residual of group g before correction i.
    pub history: Vec<Vec<f64>>,
    pub iterations: usize,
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
}

impl fmt::Display for NewtonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NewtonError::NotConverged(r) => write!(f, "Newton did not converge: {r}"),
            NewtonError::NonFinite(r) => write!(f, "Newton produced a non-finite residual: {r}"),
            NewtonError::Linear(e, r) => write!(f, "{e} during Newton: {r}"),
        }
    }
}

impl std::error::Error for NewtonError {}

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
    loop {
        let norms = problem.assemble(x, sys);
        let rel: Vec<f64> = norms.iter().map(GroupNorm::relative).collect();
        let finite = norms.iter().all(|n| n.residual.is_finite() && n.scale.is_finite());
        report.history.push(rel.clone());
        if !finite {
            return Err(NewtonError::NonFinite(report));
        }
        if rel.iter().all(|&r| r <= settings.rtol) {
            return Ok(report);
        }
        if report.iterations == settings.max_iterations {
            return Err(NewtonError::NotConverged(report));
        }
        if let Err(e) = solver.solve(problem.pattern(), sys, dx) {
            return Err(NewtonError::Linear(e, report));
        }
        for (xi, d) in x.iter_mut().zip(dx.iter()) {
            *xi += d;
        }
        report.iterations += 1;
    }
}
