//! Damped Newton ([`newton::solve_dense`]) with row weighting.

use super::max_abs;
use super::system::{Kind, System};
use crate::numerics::dense::{DenseLu, RowMajor};
use crate::numerics::newton::{self, DenseSystem};

/// Outcome of one Newton solve.
pub(super) use newton::Solved as Newton;

/// Row weights that make every residual relative to the size of its own terms: collocation
/// rows by `1 / (1 + |u| + |f|)`, a derivative or moment condition by one over one plus the
/// size of that quantity at both ends, a force condition by `1 / (1 + |f|)`; positions are
/// already relative to the length.
pub(super) fn row_scales(sys: &System, z: &[f64]) -> Vec<f64> {
    let lay = sys.layout();
    let n = lay.n;
    let f = z[lay.fx()].abs() + z[lay.fy()].abs();
    let st = sys.state(z);
    let mut w = vec![1.0 / (1.0 + max_abs(&z[..n]) + f); n];
    w.extend(sys.conds.iter().map(|c| match c.kind {
        Kind::X | Kind::Y => 1.0,
        Kind::Fx | Kind::Fy => 1.0 / (1.0 + f),
        Kind::Deriv(k) => 1.0 / (1.0 + st.start[k].abs().max(st.end[k].abs())),
        Kind::Moment => {
            let m = sys.energy.moment(&st.start).abs();
            1.0 / (1.0 + m.max(sys.energy.moment(&st.end).abs()))
        }
    }));
    w
}

/// The largest residual, weighted by [`row_scales`].
pub(super) fn scaled_residual(sys: &System, z: &[f64]) -> f64 {
    newton::weighted_residual(sys, z)
}

impl DenseSystem for System<'_> {
    fn eval(&self, z: &[f64], jac: Option<&mut Vec<f64>>) -> Vec<f64> {
        System::eval(self, z, jac)
    }

    fn weights(&self, z: &[f64], _jac: Option<&RowMajor>, w: &mut Vec<f64>) {
        *w = row_scales(self, z);
    }

    /// Taylor constants (moments at the start) far above the angle cancel against the
    /// integrals, as in boundary layers under high tension: `1e-10 + 1e-15 max |c_l|`.
    fn search_floor(&self, z: &[f64]) -> f64 {
        let lay = self.layout();
        1e-10 + 1e-15 * max_abs(&z[lay.n..lay.n + lay.m])
    }
}

/// Damped Newton on `sys` from `z` ([`newton::solve`]) with the spectral solvers' rules
/// ([`newton::SPECTRAL`]).
pub(super) fn newton(sys: &System, z: Vec<f64>, max_iter: usize) -> Result<Newton, (usize, f64)> {
    newton_with(sys, z, max_iter, false)
}

/// [`newton`], with `monotone` also accepting a damped step by Deuflhard's natural monotonicity
/// test (the simplified correction `-J^-1 r(z + alpha dz)` shrinks, in unknowns scaled by their
/// size). It admits full steps far more often where the residual is a poor guide, as for nearly
/// taut curves, but it also reaches far equilibria more easily: the search uses it last.
pub(super) fn newton_with(
    sys: &System,
    z: Vec<f64>,
    max_iter: usize,
    monotone: bool,
) -> Result<Newton, (usize, f64)> {
    let params = newton::Params {
        max_iterations: max_iter,
        natural: monotone,
        ..newton::SPECTRAL
    };
    newton::solve_dense(sys, z, &mut DenseLu::default(), &params)
}
