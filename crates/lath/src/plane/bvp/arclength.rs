//! Pseudo-arclength continuation: follows the solution path of the homotopy where it turns
//! steeply in the condition values, as for nearly taut curves, whose chord responds to the
//! force only at second order (a tiny move of the end point needs a large change of tension).

use super::max_abs;
use super::newton::row_scales;
use super::search::homotopy;
use super::system::{Cond, System};
use crate::numerics::counter::Counter;
use faer::linalg::solvers::Solve;
use faer::Mat;

/// The system at homotopy parameter `t`, with `d residual / dt`.
fn at(sys: &System, q0: &[f64], t: f64) -> (Vec<Cond>, Vec<f64>) {
    let mut conds = sys.conds.clone();
    homotopy(&mut conds, q0, t);
    let h = 1e-6;
    let (ta, tb) = ((t - h).max(0.0), (t + h).min(1.0));
    let (mut ca, mut cb) = (sys.conds.clone(), sys.conds.clone());
    homotopy(&mut ca, q0, ta);
    homotopy(&mut cb, q0, tb);
    let mut drdt = vec![0.0; sys.grid.n];
    drdt.extend(
        ca.iter()
            .zip(&cb)
            .map(|(a, b)| -(b.value - a.value) / (tb - ta)),
    );
    (conds, drdt)
}

/// Follows the path from `(z0, t = 0)` to `t = 1` by pseudo-arclength steps, the unknowns
/// scaled by `1 / (1 + |z|)` at the current point (so that steps grow with the tension); the
/// last step is interpolated back to `t = 1` and finished by Newton there.
pub(super) fn arclength(
    sys: &System,
    q0: &[f64],
    z0: Vec<f64>,
    max_it: usize,
    count: &mut Counter,
) -> Option<Vec<f64>> {
    let lay = sys.layout();
    let nz = lay.len();
    let scales = |z: &[f64]| -> Vec<f64> { z.iter().map(|v| 1.0 / (1.0 + v.abs())).collect() };
    let mut zs = scales(&z0);
    // residual rows (weighted), Jacobian, and d/dt at (z, t)
    let eval = |z: &[f64], t: f64| {
        let (conds, drdt) = at(sys, q0, t);
        let s = System {
            grid: sys.grid,
            energy: sys.energy,
            conds,
        };
        let w = row_scales(&s, z);
        let mut jac = Vec::new();
        let r = s.eval(z, Some(&mut jac));
        (r, jac, drdt, w)
    };
    // the tangent (dz/dt, 1), scaled and normalised
    let tangent = |dz: &[f64], dt: f64, zs: &[f64]| -> (Vec<f64>, f64) {
        let mut v: Vec<f64> = dz.iter().zip(zs).map(|(d, s)| d * s).collect();
        let norm = (v.iter().map(|x| x * x).sum::<f64>() + dt * dt).sqrt();
        v.iter_mut().for_each(|x| *x /= norm);
        (v, dt / norm)
    };
    let (mut z, mut t) = (z0, 0.0f64);
    let (_, jac, drdt, _) = eval(&z, t);
    let a = Mat::<f64>::from_fn(nz, nz, |i, j| jac[i * nz + j]);
    let b = Mat::<f64>::from_fn(nz, 1, |i, _| -drdt[i]);
    let dz = a.partial_piv_lu().solve(&b);
    let dz: Vec<f64> = (0..nz).map(|i| dz[(i, 0)]).collect();
    if dz.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let (mut v, mut vt) = tangent(&dz, 1.0, &zs);
    let mut ds = 0.05;
    for _ in 0..400 {
        if ds < 1e-7 {
            return None;
        }
        let zp: Vec<f64> = (0..nz).map(|i| z[i] + ds * v[i] / zs[i]).collect();
        let tp = t + ds * vt;
        // Newton on [R(z, t) = 0, v.(y - y_pred) + vt (t - t_pred) = 0]
        let (mut zn, mut tn) = (zp.clone(), tp);
        let mut ok = false;
        for _ in 0..12 {
            count.iterations += 1;
            let (r, jac, drdt, w) = eval(&zn, tn);
            let arc: f64 =
                (0..nz).map(|i| v[i] * zs[i] * (zn[i] - zp[i])).sum::<f64>() + vt * (tn - tp);
            let m = nz + 1;
            let a = Mat::<f64>::from_fn(m, m, |i, j| match (i < nz, j < nz) {
                (true, true) => w[i] * jac[i * nz + j],
                (true, false) => w[i] * drdt[i],
                (false, true) => v[j] * zs[j],
                (false, false) => vt,
            });
            let b = Mat::<f64>::from_fn(m, 1, |i, _| if i < nz { -w[i] * r[i] } else { -arc });
            let d = a.partial_piv_lu().solve(&b);
            let step: Vec<f64> = (0..m).map(|i| d[(i, 0)]).collect();
            if step.iter().any(|x| !x.is_finite()) {
                break;
            }
            for i in 0..nz {
                zn[i] += step[i];
            }
            tn += step[nz];
            let rmax = max_abs(&r.iter().zip(&w).map(|(r, w)| r * w).collect::<Vec<_>>());
            if max_abs(&step[..nz]) <= 1e-10 * (1.0 + max_abs(&zn)) && rmax < 1e-8 {
                ok = true;
                break;
            }
        }
        if !ok || !(0.0..=2.0).contains(&tn) {
            ds *= 0.5;
            continue;
        }
        if tn >= 1.0 {
            // interpolate back to t = 1 and finish there
            let f = (1.0 - t) / (tn - t);
            let guess: Vec<f64> = (0..nz).map(|i| z[i] + f * (zn[i] - z[i])).collect();
            let mut conds = sys.conds.clone();
            homotopy(&mut conds, q0, 1.0);
            let s = System {
                grid: sys.grid,
                energy: sys.energy,
                conds,
            };
            return count.take(super::newton::newton(&s, guess, max_it));
        }
        // secant tangent, kept pointing forward
        let dz: Vec<f64> = (0..nz).map(|i| zn[i] - z[i]).collect();
        let (ov, ovt) = tangent(&dz, tn - t, &zs);
        // rescale to the new point: steps grow with the unknowns (the tension)
        zs = scales(&zn);
        let (nv, nvt) = tangent(&dz, tn - t, &zs);
        let dot: f64 = ov.iter().zip(&v).map(|(a, b)| a * b).sum::<f64>() + ovt * vt;
        let sgn = if dot < 0.0 { -1.0 } else { 1.0 };
        v = nv.into_iter().map(|x| sgn * x).collect();
        vt = sgn * nvt;
        z = zn;
        t = tn;
        ds = (ds * 1.5).min(1.0);
    }
    None
}
