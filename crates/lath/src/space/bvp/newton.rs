//! Damped Newton (Gauss-Newton where the midpoint gauge adds a row) with row weighting
//! ([`newton::solve_dense`]).

use super::chord::chord;
use super::system::System;
use crate::numerics::counter::Counter;
use crate::numerics::dense::{DenseLu, RowMajor};
use crate::numerics::newton::{self, DenseSystem};
use crate::numerics::norms::max_abs;

/// The buffers of spatial collocation solves ([`super::solve_with`]): the dense LU's, kept
/// between Newton steps and solves (allocating them, `6N + 4n + 12` squared doubles, for
/// every step cost more than the LU). No numbers carry over: every step factors its matrix
/// in full, so a result does not depend on what the workspace solved before.
#[derive(Default)]
pub struct Workspace {
    lu: DenseLu,
}

workspace!(Workspace);

/// The Newton solves of one spatial solve: their count and the buffers they run in.
pub(super) struct Solves<'a> {
    /// Iterations and best residuals over the solves.
    pub count: Counter,
    lu: &'a mut DenseLu,
}

impl<'a> Solves<'a> {
    /// No solves yet, in the buffers of `ws`.
    pub fn new(ws: &'a mut Workspace) -> Self {
        Solves {
            count: Counter::default(),
            lu: &mut ws.lu,
        }
    }

    /// Damped Newton ([`newton`]) from `z`, counted.
    pub fn newton(&mut self, sys: &System, z: Vec<f64>, max_iter: usize) -> Option<Vec<f64>> {
        self.count.take(newton(sys, z, max_iter, self.lu))
    }

    /// Chord Newton ([`chord`]) from `z`, counted.
    pub fn chord(&mut self, sys: &System, z: Vec<f64>, max_iter: usize) -> Option<Vec<f64>> {
        self.count.take(chord(sys, z, max_iter, self.lu))
    }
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
pub(super) fn newton(
    sys: &System,
    z: Vec<f64>,
    max_iter: usize,
    lu: &mut DenseLu,
) -> Result<Newton, (usize, f64)> {
    let params = newton::Params {
        max_iterations: max_iter,
        ..newton::SPECTRAL
    };
    newton::solve_dense(sys, z, lu, &params)
}
