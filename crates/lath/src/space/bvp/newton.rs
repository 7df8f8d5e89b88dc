//! Damped Newton (Gauss-Newton where the midpoint gauge adds a row) with row weighting
//! ([`newton::solve_dense`]).

use super::system::System;
use crate::numerics::dense::{DenseLu, RowMajor};
use crate::numerics::newton::{self, DenseSystem};
use crate::numerics::norms::max_abs;
use std::cell::RefCell;

thread_local! {
    /// The dense LU's buffers, kept between Newton steps and solves (one per thread):
    /// allocating them (`6N + 4n + 12` squared doubles) for every step cost more than the LU.
    static LU: RefCell<DenseLu> = RefCell::new(DenseLu::default());
}

/// Outcome of one Newton solve.
pub(super) use newton::Solved as Newton;

/// The largest weighted residual ([`System::row_scales`]).
pub(super) fn scaled_residual(sys: &System, z: &[f64]) -> f64 {
    newton::weighted_residual(sys, z)
}

impl DenseSystem for System {
    fn eval(&self, z: &[f64], jac: Option<&mut Vec<f64>>) -> Vec<f64> {
        System::eval(self, z, jac)
    }

    fn weights(&self, z: &[f64], _jac: Option<&RowMajor>, w: &mut Vec<f64>) {
        *w = self.row_scales(z);
    }

    /// `1e-10 + 1e-15 |z|_inf`: the round-off of terms of the size of the unknowns.
    fn search_floor(&self, z: &[f64]) -> f64 {
        1e-10 + 1e-15 * max_abs(z)
    }
}

/// Damped Newton from `z` with the spectral solvers' rules ([`newton::SPECTRAL`]): least
/// squares where the gauge adds a row. `Err((iterations, residual))` when it stalls or diverges.
pub(super) fn newton(sys: &System, z: Vec<f64>, max_iter: usize) -> Result<Newton, (usize, f64)> {
    let params = newton::Params {
        max_iterations: max_iter,
        ..newton::SPECTRAL
    };
    LU.with_borrow_mut(|lu| newton::solve_dense(sys, z, lu, &params))
}
