//! Energies and the second variation of the potential energy (stability and buckling modes).

use super::system::{Cond, Kind, System};
use crate::energy::sign;
use crate::numerics::cheb;
use crate::numerics::grid::Grid;
use crate::Energy;
use faer::Mat;

/// Chebyshev series (in `t = 2 sigma - 1`) of `Lambda^(k)`, `k <= m` (`k = m` is `u`).
pub(super) fn series(grid: &Grid, z: &[f64]) -> Vec<Vec<f64>> {
    let m = grid.m;
    let mut out = vec![Vec::new(); m + 1];
    let mut a = grid.coeffs(&z[..grid.n]);
    out[m] = a.clone();
    for k in (0..m).rev() {
        a = cheb::integrate_sigma(&a);
        a[0] += z[grid.n + k];
        out[k] = a.clone();
    }
    out
}

/// The second variation of the potential energy at `z`, on the perturbations that keep the
/// geometric conditions:
///
/// ```text
/// delta^2 Pi = integral (eta^(n+1))^2 + (F.T) eta^2 ds      (+ 6 kappa^2 eta'^2 for DES-alt)
/// ```
///
/// Returns whether it is positive definite (a strict local minimum: no eigenvalue against the
/// mass `integral eta^2` below `-1e-8 (1 + |f|)`), and, when asked or when it is not, the softest
/// modes (at least two, every unstable one) as perturbations of `(u, c)`.
pub(super) fn second_variation(
    sys: &System,
    z: &[f64],
    want_modes: bool,
) -> Option<(bool, Vec<Vec<f64>>)> {
    let g = sys.grid;
    let fine = &g.fine;
    let (n, m) = (g.n, g.m);
    let p = n + m;
    let order = sys.energy.order();
    let lay = sys.layout();
    let nf = fine.weights.len();
    let (fx, fy) = (z[lay.fx()], z[lay.fy()]);
    let lam = fine.values(0, z);
    let margin = 1e-8 * (1.0 + fx.abs() + fy.abs());
    // Bending terms are positive semi-definite: with tension (or no force) everywhere the
    // smallest eigenvalue is at least min(F.T).
    let min_ft = lam
        .iter()
        .fold(f64::INFINITY, |m, l| m.min(fx * l.cos() + fy * l.sin()));
    if !want_modes && min_ft > -margin {
        return Some((true, Vec::new()));
    }
    let mut weight: Vec<(usize, Vec<f64>)> = vec![(
        0,
        (0..nf)
            .map(|f| fine.weights[f] * (fx * lam[f].cos() + fy * lam[f].sin()))
            .collect(),
    )];
    if sys.energy == Energy::DesAlt {
        let k1 = fine.values(1, z);
        weight.push((
            1,
            (0..nf)
                .map(|f| fine.weights[f] * 6.0 * k1[f] * k1[f])
                .collect(),
        ));
    }
    let mut h = fine.bend.clone();
    for (k, w) in &weight {
        let e = &fine.e[*k];
        let we = Mat::<f64>::from_fn(nf, p, |f, j| w[f] * e[(f, j)]);
        h += e.transpose() * we;
    }
    // linearised geometric conditions
    let start_placed = sys
        .conds
        .iter()
        .any(|c| !c.at_end && matches!(c.kind, Kind::X));
    let st = sys.state(z);
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for c in &sys.conds {
        let mut row = vec![0.0; lay.len()];
        match c.kind {
            Kind::Deriv(k) if k <= order => {
                if c.at_end {
                    sys.add_deriv_row(&mut row, k, None, 1.0);
                } else {
                    row[lay.c(k)] = 1.0;
                }
            }
            Kind::X | Kind::Y if c.at_end && start_placed => {
                for i in 0..n {
                    let (s, co) = st.d[0][i].sin_cos();
                    let w = g.weights[i] * if c.kind == Kind::X { -s } else { co };
                    sys.add_deriv_row(&mut row, 0, Some(i), w);
                }
            }
            _ => continue,
        }
        rows.push(row[..p].to_vec());
    }
    let zb = null_space(&rows, p)?;
    let q = zb.ncols();
    if q == 0 {
        return Some((true, Vec::new()));
    }
    let hr = zb.transpose() * &h * &zb;
    let mr = zb.transpose() * &fine.mass * &zb;
    let stable = (&hr + &mr * faer::Scale(margin))
        .llt(faer::Side::Lower)
        .is_ok();
    if stable && !want_modes {
        return Some((true, Vec::new()));
    }
    // modes: eigenvectors of M^(-1/2) H M^(-1/2)
    let me = mr.self_adjoint_eigen(faer::Side::Lower).ok()?;
    let d = me.S().column_vector();
    let dmax = (0..q).fold(0.0f64, |a, j| a.max(d[j]));
    // directions of (numerically) zero mass are not perturbations of the curve
    let keep: Vec<usize> = (0..q).filter(|&j| d[j] > 1e-13 * dmax).collect();
    if keep.is_empty() {
        return None;
    }
    let w = Mat::<f64>::from_fn(q, keep.len(), |i, c| {
        me.U()[(i, keep[c])] / d[keep[c]].sqrt()
    });
    let q = keep.len();
    let s = w.transpose() * &hr * &w;
    let se = s.self_adjoint_eigen(faer::Side::Lower).ok()?;
    let vals = se.S().column_vector();
    let unstable = (0..q).filter(|&j| vals[j] < -margin).count();
    let modes_mat = &zb * &w * se.U();
    let modes = (0..q.min(unstable.max(2)))
        .map(|j| (0..p).map(|i| modes_mat[(i, j)]).collect())
        .collect();
    Some((stable, modes))
}

/// An orthonormal basis (columns) of the null space of the `rows`, each of length `p`
/// (Householder QR of their transpose; the rows are independent for a well-posed problem).
pub(super) fn null_space(rows: &[Vec<f64>], p: usize) -> Option<Mat<f64>> {
    if rows.is_empty() {
        return Some(Mat::<f64>::identity(p, p));
    }
    let r = rows.len();
    if r >= p {
        return None;
    }
    let a = Mat::<f64>::from_fn(p, r, |i, j| rows[j][i]);
    let q = a.qr().compute_Q();
    Some(q.subcols(r, p - r).to_owned())
}

/// Strain energy (scaled, `1/2 integral density`) of a state.
pub(super) fn strain_energy(grid: &Grid, energy: Energy, z: &[f64]) -> f64 {
    let fine = &grid.fine;
    let d: Vec<Vec<f64>> = (0..grid.m).map(|k| fine.values(k, z)).collect();
    let mut dk = vec![0.0; grid.m];
    let mut acc = 0.0;
    for (f, w) in fine.weights.iter().enumerate() {
        for (k, v) in dk.iter_mut().enumerate() {
            *v = d[k][f];
        }
        acc += 0.5 * w * energy.density(&dk);
    }
    acc
}

/// Potential energy: strain energy less the work of the prescribed loads (scaled).
pub(super) fn potential(sys: &System, z: &[f64]) -> f64 {
    let n = sys.energy.order();
    let lay = sys.layout();
    let st = sys.state(z);
    let q = sys.quantities(z);
    let mut pi = strain_energy(sys.grid, sys.energy, z);
    // geometric quantity conjugate to each natural condition
    let x1 = z[lay.x0()]
        + sys
            .grid
            .weights
            .iter()
            .zip(&st.d[0])
            .map(|(w, l)| w * l.cos())
            .sum::<f64>();
    let y1 = z[lay.y0()]
        + sys
            .grid
            .weights
            .iter()
            .zip(&st.d[0])
            .map(|(w, l)| w * l.sin())
            .sum::<f64>();
    for (c, _) in sys.conds.iter().zip(&q) {
        if !c.is_natural(n) || c.value == 0.0 {
            continue;
        }
        let sgn = if c.at_end { -1.0 } else { 1.0 };
        let d = if c.at_end { &st.end } else { &st.start };
        let (geo, coef) = match c.kind {
            Kind::Fx => (if c.at_end { x1 } else { z[lay.x0()] }, 1.0),
            Kind::Fy => (if c.at_end { y1 } else { z[lay.y0()] }, 1.0),
            Kind::Moment => (d[0], 1.0),
            Kind::Deriv(k) => {
                let gi = 2 * n + 1 - k;
                (d[gi], sign(n - gi))
            }
            _ => continue,
        };
        pi += sgn * c.value / coef * geo;
    }
    pi
}

/// Whether the problem is variational (every end pairs each geometric quantity with exactly one
/// condition); the paper's mix (angle free, curvature and its rate prescribed) is not.
pub(super) fn is_variational(conds: &[Cond], n: usize) -> bool {
    [false, true].iter().all(|&at_end| {
        (0..=n).all(|i| {
            let has = |k: usize| {
                conds.iter().any(|c| {
                    c.at_end == at_end
                        && match c.kind {
                            Kind::Deriv(j) => j == k,
                            Kind::Moment => k == 2 * n + 1,
                            _ => false,
                        }
                })
            };
            has(i) != has(2 * n + 1 - i)
        })
    })
}
