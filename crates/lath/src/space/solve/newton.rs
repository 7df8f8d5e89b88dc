//! Damped Newton (Gauss-Newton where the midpoint gauge adds a row) with row weighting.

use super::system::System;
use faer::linalg::solvers::{Solve, SolveLstsq};
use faer::Mat;

/// Outcome of one Newton solve.
pub(super) struct Newton {
    pub z: Vec<f64>,
    pub iterations: usize,
    /// The largest weighted residual at `z`.
    #[allow(dead_code)]
    pub residual: f64,
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The largest weighted residual ([`System::row_scales`]).
pub(super) fn scaled_residual(sys: &System, z: &[f64]) -> f64 {
    let w = sys.row_scales(z);
    sys.eval(z, None)
        .iter()
        .zip(&w)
        .fold(0.0f64, |m, (v, w)| m.max((v * w).abs()))
}

/// Damped Newton from `z` with backtracking on the weighted residual norm; converged on a
/// step at round-off size with the residual below `1e-9`, or a full step to a residual below
/// `1e-13`. `Err((iterations, residual))` when it stalls or diverges.
pub(super) fn newton(
    sys: &System,
    mut z: Vec<f64>,
    max_iter: usize,
) -> Result<Newton, (usize, f64)> {
    let nz = sys.len();
    let nr = sys.rows();
    let mut jac = Vec::new();
    let mut iterations = 0;
    let scaled = |mut r: Vec<f64>, w: &[f64]| {
        for (v, w) in r.iter_mut().zip(w) {
            *v *= w;
        }
        r
    };
    loop {
        let w = sys.row_scales(&z);
        let r = scaled(sys.eval(&z, Some(&mut jac)), &w);
        let rn = norm(&r);
        let rmax = max_abs(&r);
        if !rn.is_finite() {
            return Err((iterations, f64::INFINITY));
        }
        if iterations >= max_iter {
            return Err((iterations, rmax));
        }
        iterations += 1;
        let a = Mat::<f64>::from_fn(nr, nz, |i, j| jac[i * nz + j] * w[i]);
        let b = Mat::<f64>::from_fn(nr, 1, |i, _| -r[i]);
        let dx = if nr == nz {
            a.partial_piv_lu().solve(&b)
        } else {
            a.qr().solve_lstsq(&b)
        };
        let dz: Vec<f64> = (0..nz).map(|i| dx[(i, 0)]).collect();
        let znorm = 1.0 + max_abs(&z);
        if dz.iter().any(|v| !v.is_finite()) || max_abs(&dz) > 1e8 * znorm {
            return Err((iterations, rmax));
        }
        if max_abs(&dz) <= 1e-12 * znorm && rmax < 1e-9 {
            for (zi, d) in z.iter_mut().zip(&dz) {
                *zi += d;
            }
            let residual = scaled_residual(sys, &z);
            return Ok(Newton {
                z,
                iterations,
                residual,
            });
        }
        let mut alpha = 1.0;
        loop {
            let zt: Vec<f64> = z.iter().zip(&dz).map(|(a, b)| a + alpha * b).collect();
            let rv = scaled(sys.eval(&zt, None), &w);
            let rt = norm(&rv);
            if rt.is_finite() && rt <= (1.0 - 0.25 * alpha) * rn {
                z = zt;
                let rm = max_abs(&rv);
                if alpha == 1.0 && rm < 1e-13 {
                    return Ok(Newton {
                        z,
                        iterations,
                        residual: rm,
                    });
                }
                break;
            }
            alpha *= 0.5;
            if alpha < 1.0 / 512.0 {
                let floor = 1e-10 + 1e-15 * max_abs(&z);
                return if rmax < floor {
                    Ok(Newton {
                        z,
                        iterations,
                        residual: rmax,
                    })
                } else {
                    Err((iterations, rmax))
                };
            }
        }
    }
}
