//! Damped Newton iteration with row weighting and a round-off aware stopping rule.

use super::max_abs;
use super::system::{Kind, System};
use crate::numerics::norms::norm;
use faer::linalg::solvers::Solve;
use faer::Mat;

/// Outcome of one Newton solve.
pub(super) struct Newton {
    pub(super) z: Vec<f64>,
    pub(super) iterations: usize,
    pub(super) residual: f64,
}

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
    let w = row_scales(sys, z);
    sys.eval(z, None)
        .iter()
        .zip(&w)
        .fold(0.0f64, |m, (v, w)| m.max((v * w).abs()))
}

/// Damped Newton on `sys` from `z`, with backtracking on the residual norm.
///
/// Rows are weighted by [`row_scales`] (at the current iterate); convergence is a full Newton
/// step at round-off size, or a residual that no step can reduce further while already at
/// round-off.
pub(super) fn newton(sys: &System, z: Vec<f64>, max_iter: usize) -> Result<Newton, (usize, f64)> {
    newton_with(sys, z, max_iter, false)
}

/// [`newton`], with `monotone` also accepting a damped step by Deuflhard's natural monotonicity
/// test (the simplified correction `-J^-1 r(z + alpha dz)` shrinks, in unknowns scaled by their
/// size). It admits full steps far more often where the residual is a poor guide, as for nearly
/// taut curves, but it also reaches far equilibria more easily: the search uses it last.
pub(super) fn newton_with(
    sys: &System,
    mut z: Vec<f64>,
    max_iter: usize,
    monotone: bool,
) -> Result<Newton, (usize, f64)> {
    let lay = sys.layout();
    let nz = lay.len();
    let scaled = |mut r: Vec<f64>, w: &[f64]| {
        for (v, w) in r.iter_mut().zip(w) {
            *v *= w;
        }
        r
    };
    let mut jac = Vec::new();
    let mut iterations = 0;
    loop {
        let w = row_scales(sys, &z);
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
        for (i, wi) in w.iter().enumerate() {
            for v in &mut jac[i * nz..(i + 1) * nz] {
                *v *= wi;
            }
        }
        let a = Mat::<f64>::from_fn(nz, nz, |i, j| jac[i * nz + j]);
        let b = Mat::<f64>::from_fn(nz, 1, |i, _| -r[i]);
        let lu = a.partial_piv_lu();
        let dx = lu.solve(&b);
        let dz: Vec<f64> = (0..nz).map(|i| dx[(i, 0)]).collect();
        let zs: Vec<f64> = z.iter().map(|v| 1.0 / (1.0 + v.abs())).collect();
        let level = |d: &[f64]| norm(&d.iter().zip(&zs).map(|(d, s)| d * s).collect::<Vec<_>>());
        let dn = if monotone { level(&dz) } else { 0.0 };
        let znorm = 1.0 + max_abs(&z);
        if dz.iter().any(|v| !v.is_finite()) || max_abs(&dz) > 1e8 * znorm {
            return Err((iterations, rmax));
        }
        let step = max_abs(&dz);
        if step <= 1e-12 * znorm && rmax < 1e-9 {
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
            let natural = monotone && rt.is_finite() && {
                let b = Mat::<f64>::from_fn(nz, 1, |i, _| -rv[i]);
                let d = lu.solve(&b);
                let bar: Vec<f64> = (0..nz).map(|i| d[(i, 0)]).collect();
                level(&bar) <= (1.0 - 0.25 * alpha) * dn
            };
            if rt.is_finite() && (rt <= (1.0 - 0.25 * alpha) * rn || natural) {
                z = zt;
                // a full step to round-off: quadratic convergence makes another step pointless
                let rmax = max_abs(&rv);
                if alpha == 1.0 && rmax < 1e-13 {
                    return Ok(Newton {
                        z,
                        iterations,
                        residual: rmax,
                    });
                }
                break;
            }
            alpha *= 0.5;
            if alpha < 1.0 / 512.0 {
                // no descent: converged if already at round-off, else stuck
                // the floor: Taylor constants (moments at the start) far above the angle
                // cancel against the integrals, as in boundary layers under high tension
                let floor = 1e-10 + 1e-15 * max_abs(&z[lay.n..lay.n + lay.m]);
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
