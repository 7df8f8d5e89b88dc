//! Simplified (chord) Newton for a start already close to the solution: one Jacobian and one
//! LU at the start, then `z <- z - J(z_0)^(-1) r(z)` with residual evaluations only, while the
//! steps contract (each at most half the last); else full Newton ([`newton`]) takes over.

use super::newton::{newton, Newton};
use super::system::System;
use crate::numerics::dense::DenseLu;
use crate::numerics::norms::max_abs;
use faer::linalg::solvers::Solve;
use faer::Mat;

/// Chord steps before giving up on the frozen Jacobian.
const MAX_CHORD: usize = 8;

/// Solves `sys` from `z` by chord steps, each counted as an iteration; converged on the same
/// tests as [`newton`] (a step at round-off size with the weighted residual below `1e-9`, or a
/// residual below `1e-13`). Where the steps do not contract, the system is not square (the
/// midpoint gauge) or `max_iter` is reached, damped Newton continues from the best iterate.
pub(super) fn chord(
    sys: &System,
    z0: Vec<f64>,
    max_iter: usize,
    dense: &mut DenseLu,
) -> Result<Newton, (usize, f64)> {
    let (nz, nr) = (sys.len(), sys.rows());
    if nr != nz || max_iter == 0 {
        return newton(sys, z0, max_iter, dense);
    }
    let w = sys.row_scales(&z0);
    let scaled = |mut r: Vec<f64>| {
        for (v, w) in r.iter_mut().zip(&w) {
            *v *= w;
        }
        r
    };
    let mut jac = Vec::new();
    let mut r = scaled(sys.eval(&z0, Some(&mut jac)));
    if !r.iter().all(|v| v.is_finite()) {
        return newton(sys, z0, max_iter, dense);
    }
    let lu = Mat::<f64>::from_fn(nr, nz, |i, j| jac[i * nz + j] * w[i]).partial_piv_lu();
    let mut z = z0.clone();
    let mut iterations = 0;
    let mut last = f64::INFINITY;
    let mut fallback =
        |z: Vec<f64>, iterations: usize| match newton(sys, z, max_iter - iterations, dense) {
            Ok(n) => Ok(Newton {
                iterations: n.iterations + iterations,
                ..n
            }),
            Err((it, res)) => Err((it + iterations, res)),
        };
    while iterations < MAX_CHORD.min(max_iter) {
        let rmax = max_abs(&r);
        let b = Mat::<f64>::from_fn(nr, 1, |i, _| -r[i]);
        let dx = lu.solve(&b);
        let dz: Vec<f64> = (0..nz).map(|i| dx[(i, 0)]).collect();
        let step = max_abs(&dz);
        if !step.is_finite() || step > 0.5 * last {
            // no contraction: the iterate before this step is the best one
            return fallback(z, iterations);
        }
        iterations += 1;
        last = step;
        let znorm = 1.0 + max_abs(&z);
        for (zi, d) in z.iter_mut().zip(&dz) {
            *zi += d;
        }
        r = scaled(sys.eval(&z, None));
        let rn = max_abs(&r);
        if !rn.is_finite() {
            return fallback(z0, iterations);
        }
        if (step <= 1e-12 * znorm && rmax < 1e-9) || rn < 1e-13 {
            return Ok(Newton {
                z,
                iterations,
                residual: rn,
            });
        }
    }
    fallback(z, iterations)
}
