//! The interface between a discretised problem and the nonlinear solver: residual and
//! tangent assembled into a sparse system, with residual norms per field group. It sits
//! here, below both, so that the element assemblers of `model` implement it and the
//! solvers of `solver` drive it without either importing the other.

use super::{SparsePattern, SparseSystem};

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
    /// As `assemble` for `sys.rhs`, `sys.scale` and the norms, to the bit, but the matrix
    /// values may be left as they were: the residual of a modified-Newton (chord) step,
    /// which solves with an earlier factorisation. The default assembles everything.
    fn assemble_residual(&self, x: &[f64], sys: &mut SparseSystem) -> Vec<GroupNorm> {
        self.assemble(x, sys)
    }
    /// Shortens a Newton correction `dx` from `x` where the full step would carry an
    /// unknown far beyond the range its tangent describes; the default keeps it whole.
    fn limit_correction(&self, _x: &[f64], _dx: &mut [f64]) {}
    /// Why a converged state is not physical (for example a negative absolute pressure),
    /// or `None`; Newton then reports the solve as failed, so that the step is retried
    /// shorter. The default admits every state.
    fn inadmissible(&self, _x: &[f64]) -> Option<String> {
        None
    }
}
