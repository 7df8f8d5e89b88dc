//! The plane boundary value solver: Chebyshev spectral collocation in integral form.
//!
//! Lengths are scaled by `L` (`s = L sigma`), moments by `beta / L^(2n+1)` and forces by
//! `beta / L^(2n+2)`. Differentiating the equilibrium `M' = Fx sin(lambda) - Fy cos(lambda)`
//! (from `M(s) = M(0) - (r(s) - r(0)) x F`) with `M = (-1)^n beta lambda^(2n+1)` removes the
//! position from the field equation:
//!
//! ```text
//! (-1)^n Lambda^(2n+2) = fx sin(Lambda) - fy cos(Lambda)          (order n)
//! -Lambda'''' + 6 Lambda'^2 Lambda'' = fx sin(Lambda) - fy cos(Lambda)   (DES-alt)
//! ```
//!
//! The unknown is the highest derivative `u = Lambda^(m)`, `m = 2n + 2`, at `N`
//! Chebyshev-Lobatto nodes; `Lambda` and its lower derivatives are spectral integrals of `u`
//! plus `m` Taylor constants `c_k = Lambda^(k)(0)` (so `M(0)` is among them), and the end
//! position is the Clenshaw-Curtis quadrature of `(cos, sin) Lambda`. With the force `(fx, fy)`
//! and the start point, the `N + m + 4` unknowns meet `N` collocation equations and the
//! `n + 3` conditions at each end, solved by damped Newton with a dense LU. Integrating rather
//! than differentiating keeps the linear systems well conditioned (NUMERICS.md: a fourth
//! derivative collocation matrix stalls near 1e-8).
//!
//! Globalisation: a direct Newton solve from the force-free curve that meets the angle and
//! curvature conditions; if that fails, continuation from it to the actual end conditions; if
//! the result is not a minimum of the energy (or nothing converged, as at the straight
//! bifurcation point of a pushed column), restarts along the unstable or softest modes of the
//! second variation, keeping the converged stable curve of least potential energy. The node
//! count is raised until the Chebyshev tail of the angle is below the tolerance.

use crate::energy::sign;
use crate::grid::{taylor, Grid};
use crate::problem::Condition;
use crate::{cheb, Energy, Error, PlaneCurve, PlaneProblem, PlaneState, Report, Solution};
use faer::linalg::solvers::Solve;
use faer::Mat;
use std::rc::Rc;

/// Parameters of [`solve`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Target position accuracy relative to the length (default `1e-10`).
    pub tolerance: f64,
    /// Collocation nodes to start with (default 24).
    pub min_nodes: usize,
    /// Most collocation nodes to use (default 400).
    pub max_nodes: usize,
    /// Most Newton iterations per Newton solve (default 40).
    pub max_iterations: usize,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            tolerance: 1e-10,
            min_nodes: 24,
            max_nodes: 400,
            max_iterations: 40,
        }
    }
}

/// What a scaled condition constrains.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    X,
    Y,
    Fx,
    Fy,
    /// `Lambda^(k)`.
    Deriv(usize),
    /// `M / (beta / L^(2n+1))`.
    Moment,
}

/// A scalar condition `quantity(at end) = value` in scaled variables.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Cond {
    at_end: bool,
    kind: Kind,
    value: f64,
}

impl Cond {
    /// A natural (load) condition, as opposed to a geometric one.
    fn is_natural(&self, n: usize) -> bool {
        match self.kind {
            Kind::Fx | Kind::Fy | Kind::Moment => true,
            Kind::Deriv(k) => k > n,
            Kind::X | Kind::Y => false,
        }
    }
}

/// Index helpers for the unknown vector `[u (N), c (m), fx, fy, x0, y0]`.
#[derive(Clone, Copy, Debug)]
struct Layout {
    n: usize,
    m: usize,
}

impl Layout {
    fn c(&self, k: usize) -> usize {
        self.n + k
    }
    fn fx(&self) -> usize {
        self.n + self.m
    }
    fn fy(&self) -> usize {
        self.n + self.m + 1
    }
    fn x0(&self) -> usize {
        self.n + self.m + 2
    }
    fn y0(&self) -> usize {
        self.n + self.m + 3
    }
    fn len(&self) -> usize {
        self.n + self.m + 4
    }
}

/// Scaled angle derivatives of a state: `d[k][i] = Lambda^(k)(sigma_i)` for the `k` the field
/// equations need, and `Lambda^(k)`, `k < m`, at the ends.
struct State {
    d: Vec<Vec<f64>>,
    start: Vec<f64>,
    end: Vec<f64>,
}

/// The discrete system on one grid.
struct System<'a> {
    grid: &'a Grid,
    energy: Energy,
    conds: Vec<Cond>,
}

impl System<'_> {
    fn layout(&self) -> Layout {
        Layout {
            n: self.grid.n,
            m: self.grid.m,
        }
    }

    fn state(&self, z: &[f64]) -> State {
        let g = self.grid;
        let (n, m) = (g.n, g.m);
        let lay = self.layout();
        let u = &z[..n];
        // the field equations need Lambda (and for DES-alt Lambda', Lambda'') at the nodes
        let at_nodes = if self.energy == Energy::DesAlt { 3 } else { 1 };
        let d = (0..at_nodes)
            .map(|k| {
                (0..n)
                    .map(|i| {
                        let row = &g.ops[k][i * n..(i + 1) * n];
                        let v: f64 = row.iter().zip(u).map(|(a, b)| a * b).sum();
                        v + (k..m)
                            .map(|l| z[lay.c(l)] * taylor(g.sigma[i], l - k))
                            .sum::<f64>()
                    })
                    .collect()
            })
            .collect();
        let end = (0..m)
            .map(|k| {
                let v: f64 = g.end_ops[k].iter().zip(u).map(|(a, b)| a * b).sum();
                v + (k..m)
                    .map(|l| z[lay.c(l)] * taylor(1.0, l - k))
                    .sum::<f64>()
            })
            .collect();
        let start = (0..m).map(|k| z[lay.c(k)]).collect();
        State { d, start, end }
    }

    /// Adds `scale * dLambda^(k)(sigma_i)/dz` (node `i`, or the end for `i == None`) to `row`.
    fn add_deriv_row(&self, row: &mut [f64], k: usize, i: Option<usize>, scale: f64) {
        let g = self.grid;
        let (n, m) = (g.n, g.m);
        let lay = self.layout();
        let (op, sigma) = match i {
            Some(i) => (&g.ops[k][i * n..(i + 1) * n], g.sigma[i]),
            None => (&g.end_ops[k][..], 1.0),
        };
        for (r, o) in row[..n].iter_mut().zip(op) {
            *r += scale * o;
        }
        for l in k..m {
            row[lay.c(l)] += scale * taylor(sigma, l - k);
        }
    }

    /// Residuals, and the Jacobian (row-major) when asked.
    fn eval(&self, z: &[f64], jac: Option<&mut Vec<f64>>) -> Vec<f64> {
        let g = self.grid;
        let (n, m) = (g.n, g.m);
        let lay = self.layout();
        let nz = lay.len();
        let st = self.state(z);
        let (fx, fy) = (z[lay.fx()], z[lay.fy()]);
        let mut r = vec![0.0; nz];
        let mut jrows = jac;
        if let Some(j) = jrows.as_deref_mut() {
            j.clear();
            j.resize(nz * nz, 0.0);
        }
        // collocation
        let order = self.energy.order();
        for i in 0..n {
            let lam = st.d[0][i];
            let (s, c) = lam.sin_cos();
            let load = fx * s - fy * c;
            let ft = fx * c + fy * s;
            let (lhs, direct, grads) = match self.energy {
                Energy::Order(_) => (
                    sign(order) * z[i],
                    sign(order),
                    [(0, -ft), (1, 0.0), (2, 0.0)],
                ),
                Energy::DesAlt => {
                    let (k1, k2) = (st.d[1][i], st.d[2][i]);
                    (
                        -z[i] + 6.0 * k1 * k1 * k2,
                        -1.0,
                        [(0, -ft), (1, 12.0 * k1 * k2), (2, 6.0 * k1 * k1)],
                    )
                }
            };
            r[i] = lhs - load;
            if let Some(j) = jrows.as_deref_mut() {
                let row = &mut j[i * nz..(i + 1) * nz];
                row[i] += direct;
                for (k, gk) in grads {
                    if gk != 0.0 {
                        self.add_deriv_row(row, k, Some(i), gk);
                    }
                }
                row[lay.fx()] = -s;
                row[lay.fy()] = c;
            }
        }
        // boundary conditions
        for (q, cond) in self.conds.iter().enumerate() {
            let ri = n + q;
            let d = if cond.at_end { &st.end } else { &st.start };
            let mut row = jrows.as_deref_mut().map(|j| &mut j[ri * nz..(ri + 1) * nz]);
            let value = match cond.kind {
                Kind::X | Kind::Y => {
                    let is_x = cond.kind == Kind::X;
                    let base = if is_x { z[lay.x0()] } else { z[lay.y0()] };
                    if let Some(row) = row.as_deref_mut() {
                        row[if is_x { lay.x0() } else { lay.y0() }] = 1.0;
                    }
                    if cond.at_end {
                        let mut acc = 0.0;
                        for i in 0..n {
                            let (s, c) = st.d[0][i].sin_cos();
                            let w = g.weights[i];
                            acc += w * if is_x { c } else { s };
                            if let Some(row) = row.as_deref_mut() {
                                self.add_deriv_row(row, 0, Some(i), w * if is_x { -s } else { c });
                            }
                        }
                        base + acc
                    } else {
                        base
                    }
                }
                Kind::Fx | Kind::Fy => {
                    let idx = if cond.kind == Kind::Fx {
                        lay.fx()
                    } else {
                        lay.fy()
                    };
                    if let Some(row) = row.as_deref_mut() {
                        row[idx] = 1.0;
                    }
                    z[idx]
                }
                Kind::Deriv(k) => {
                    if let Some(row) = row.as_deref_mut() {
                        if cond.at_end {
                            self.add_deriv_row(row, k, None, 1.0);
                        } else {
                            row[lay.c(k)] = 1.0;
                        }
                    }
                    d[k]
                }
                Kind::Moment => {
                    if let Some(row) = row {
                        for (k, gk) in moment_grad(self.energy, d) {
                            if cond.at_end {
                                self.add_deriv_row(row, k, None, gk);
                            } else {
                                row[lay.c(k)] += gk;
                            }
                        }
                    }
                    self.energy.moment(d)
                }
            };
            r[ri] = value - cond.value;
        }
        let _ = m;
        r
    }

    /// The value each condition's quantity takes at `z` (the residual plus the target).
    fn quantities(&self, z: &[f64]) -> Vec<f64> {
        let n = self.grid.n;
        let r = self.eval(z, None);
        self.conds
            .iter()
            .enumerate()
            .map(|(q, c)| r[n + q] + c.value)
            .collect()
    }
}

/// `dM/dd_k` (scaled) as `(k, value)` pairs.
fn moment_grad(energy: Energy, d: &[f64]) -> Vec<(usize, f64)> {
    match energy {
        Energy::Order(n) => vec![(2 * n + 1, sign(n))],
        Energy::DesAlt => vec![(3, -1.0), (1, 6.0 * d[1] * d[1])],
    }
}

/// Outcome of one Newton solve.
struct Newton {
    z: Vec<f64>,
    iterations: usize,
    residual: f64,
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// Row weights that make every residual relative to the size of its own terms: collocation
/// rows by `1 / (1 + |u| + |f|)`, a derivative or moment condition by one over one plus the
/// size of that quantity at both ends, a force condition by `1 / (1 + |f|)`; positions are
/// already relative to the length.
fn row_scales(sys: &System, z: &[f64]) -> Vec<f64> {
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
fn scaled_residual(sys: &System, z: &[f64]) -> f64 {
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
fn newton(sys: &System, mut z: Vec<f64>, max_iter: usize) -> Result<Newton, (usize, f64)> {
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
        let dx = a.partial_piv_lu().solve(&b);
        let dz: Vec<f64> = (0..nz).map(|i| dx[(i, 0)]).collect();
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
            if rt.is_finite() && rt <= (1.0 - 0.25 * alpha) * rn {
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

/// Chebyshev series (in `t = 2 sigma - 1`) of `Lambda^(k)`, `k <= m` (`k = m` is `u`).
fn series(grid: &Grid, z: &[f64]) -> Vec<Vec<f64>> {
    let m = grid.m;
    let mut out = vec![Vec::new(); m + 1];
    let mut a = grid.coeffs(&z[..grid.n]);
    out[m] = a.clone();
    for k in (0..m).rev() {
        a = cheb::integrate(&a).into_iter().map(|v| 0.5 * v).collect();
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
fn second_variation(sys: &System, z: &[f64], want_modes: bool) -> Option<(bool, Vec<Vec<f64>>)> {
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
fn null_space(rows: &[Vec<f64>], p: usize) -> Option<Mat<f64>> {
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

/// The scaled conditions of a resolved problem.
fn scale_conditions(problem: &PlaneProblem, resolved: &crate::problem::Resolved) -> Vec<Cond> {
    let l = problem.length;
    let beta = problem.stiffness;
    let n = problem.energy.order() as i32;
    let mut out = Vec::new();
    for (at_end, list) in [(false, &resolved.start), (true, &resolved.end)] {
        for c in list.iter() {
            let mut push = |kind, value| {
                out.push(Cond {
                    at_end,
                    kind,
                    value,
                })
            };
            match *c {
                Condition::Point(p) => {
                    push(Kind::X, p[0] / l);
                    push(Kind::Y, p[1] / l);
                }
                Condition::Force(f) => {
                    let s = l.powi(2 * n + 2) / beta;
                    push(Kind::Fx, f[0] * s);
                    push(Kind::Fy, f[1] * s);
                }
                Condition::Deriv(k, v) => push(Kind::Deriv(k), v * l.powi(k as i32)),
                Condition::Moment(v) => push(Kind::Moment, v * l.powi(2 * n + 1) / beta),
            }
        }
    }
    out
}

/// The force-free companion problem: forces zero, the end position released, and the rotation
/// fixed by the chord direction where nothing else fixes it.
fn relaxed_conditions(target: &[Cond]) -> Vec<Cond> {
    let start_placed = target.iter().any(|c| !c.at_end && c.kind == Kind::X);
    let mut out: Vec<Cond> = target
        .iter()
        .map(|c| match c.kind {
            Kind::X if c.at_end && start_placed => Cond {
                kind: Kind::Fx,
                value: 0.0,
                ..*c
            },
            Kind::Y if c.at_end && start_placed => Cond {
                kind: Kind::Fy,
                value: 0.0,
                ..*c
            },
            Kind::Fx | Kind::Fy => Cond { value: 0.0, ..*c },
            _ => *c,
        })
        .collect();
    if !out.iter().any(|c| c.kind == Kind::Deriv(0)) {
        let chord = |k: Kind, at_end: bool| {
            target
                .iter()
                .find(|c| c.kind == k && c.at_end == at_end)
                .map(|c| c.value)
        };
        let phi = match (
            chord(Kind::X, false),
            chord(Kind::Y, false),
            chord(Kind::X, true),
            chord(Kind::Y, true),
        ) {
            (Some(x0), Some(y0), Some(x1), Some(y1))
                if start_placed && (x1 - x0).hypot(y1 - y0) > 0.0 =>
            {
                (y1 - y0).atan2(x1 - x0)
            }
            _ => 0.0,
        };
        // With no force the moment is constant: the end's moment condition (or else its last
        // rotational one) repeats the start's; the chord direction replaces it.
        let rotational = |c: &Cond| matches!(c.kind, Kind::Moment | Kind::Deriv(_));
        let q = out
            .iter()
            .position(|c| c.at_end && c.kind == Kind::Moment)
            .or_else(|| out.iter().rposition(|c| c.at_end && rotational(c)))
            .or_else(|| out.iter().rposition(rotational));
        if let Some(q) = q {
            out[q] = Cond {
                at_end: false,
                kind: Kind::Deriv(0),
                value: phi,
            };
        }
    }
    out
}

/// A converged candidate on the working grid.
struct Candidate {
    z: Vec<f64>,
    potential: f64,
    stable: Option<bool>,
}

/// Strain energy (scaled, `1/2 integral density`) of a state.
fn strain_energy(grid: &Grid, energy: Energy, z: &[f64]) -> f64 {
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
fn potential(sys: &System, z: &[f64]) -> f64 {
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
fn is_variational(conds: &[Cond], n: usize) -> bool {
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

/// Interpolates a state from one grid to another.
fn regrid(from: &Grid, to: &Grid, z: &[f64]) -> Vec<f64> {
    let a = from.coeffs(&z[..from.n]);
    let mut out: Vec<f64> = to
        .sigma
        .iter()
        .map(|s| cheb::eval(&a, 2.0 * s - 1.0))
        .collect();
    out.extend_from_slice(&z[from.n..]);
    out
}

/// Truncation error estimate: the last Chebyshev coefficients of the angle and the position.
fn tail_estimate(grid: &Grid, z: &[f64]) -> f64 {
    let ser = series(grid, z);
    let n = grid.n;
    let lam = &ser[0];
    let t_lam = lam[n.saturating_sub(4)..]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let cs: Vec<f64> = ser_nodes(grid, &ser[0]).iter().map(|l| l.cos()).collect();
    let sn: Vec<f64> = ser_nodes(grid, &ser[0]).iter().map(|l| l.sin()).collect();
    let tc = grid.coeffs(&cs);
    let ts = grid.coeffs(&sn);
    let t_pos = tc[n - 3..]
        .iter()
        .chain(&ts[n - 3..])
        .fold(0.0f64, |m, v| m.max(v.abs()));
    t_lam.max(t_pos / n as f64)
}

fn ser_nodes(grid: &Grid, a: &[f64]) -> Vec<f64> {
    grid.sigma
        .iter()
        .map(|s| cheb::eval(a, 2.0 * s - 1.0))
        .collect()
}

/// The whole search on one grid: the force-free companion, a direct Newton solve, continuation,
/// the stability check and restarts along the unstable or softest modes; the stable curve of
/// least potential energy, with notes on how it was found.
fn attempt(
    grid: &Rc<Grid>,
    energy: Energy,
    target: &[Cond],
    max_it: usize,
    max_nodes: usize,
    count: &mut Counter,
) -> Option<(Rc<Grid>, Vec<f64>, Vec<String>)> {
    let n0 = grid.n;
    let m = grid.m;
    let order = energy.order();
    let lay = Layout { n: n0, m };
    let sys = System {
        grid,
        energy,
        conds: target.to_vec(),
    };
    let mut notes = Vec::new();

    // 1. the force-free companion (linear for order n; DES-alt starts from DES)
    let relaxed = relaxed_conditions(target);
    let zero = vec![0.0; lay.len()];
    let z_relaxed = {
        let rsys = |e| System {
            grid,
            energy: e,
            conds: relaxed.clone(),
        };
        let first = if energy == Energy::DesAlt {
            Energy::DES
        } else {
            energy
        };
        let mut z = count.take(newton(&rsys(first), zero.clone(), max_it));
        if first != energy {
            z = z.and_then(|z| count.take(newton(&rsys(energy), z, max_it)));
        }
        z.unwrap_or(zero)
    };

    // 2. direct, then continuation in the condition values
    let q0 = sys.quantities(&z_relaxed);
    let mut candidates: Vec<Vec<f64>> = Vec::new();
    // A jump to a large force can land on a far branch: follow the path as well.
    let far = target
        .iter()
        .zip(&q0)
        .any(|(c, q)| matches!(c.kind, Kind::Fx | Kind::Fy) && (c.value - q).abs() > 1e3)
        || pulled_taut(target, &q0);
    if let Some(z) = count.take(newton(&sys, z_relaxed.clone(), max_it)) {
        candidates.push(z);
    }
    if candidates.is_empty() || far {
        if let Some((g, z)) =
            continuation(&sys, &q0, z_relaxed.clone(), 0.0, max_it, max_nodes, count)
        {
            notes.push("found by continuation from the force-free curve".into());
            if g.n != grid.n && candidates.is_empty() {
                return Some((g, z, notes));
            }
            // keep the path's curve first: it is compared by potential below
            candidates.insert(0, regrid(&g, grid, &z));
        }
    }

    // 3. stability; restarts along unstable or soft modes of the second variation
    let variational = is_variational(target, order);
    let stable = |z: &[f64], modes: bool| second_variation(&sys, z, modes);
    // (base, its homotopy parameter, modes)
    let mut seeds: Vec<(Vec<f64>, f64, Vec<Vec<f64>>)> = Vec::new();
    let mut first_stable = None;
    match candidates.first() {
        Some(z) if variational => {
            let sv = stable(z, false);
            first_stable = sv.as_ref().map(|s| s.0);
            if let Some((false, modes)) = sv {
                seeds.push((z.clone(), 1.0, modes));
            }
        }
        Some(_) => {}
        // nothing converged: restart along the softest modes (for a non-variational mix they
        // are only directions to search in)
        None => {
            if let Some((_, modes)) = stable(&z_relaxed, true) {
                seeds.push((z_relaxed.clone(), 0.0, modes));
            }
        }
    }
    let end_pos = position_rows(&sys);
    for (base, t_base, modes) in &seeds {
        let base_lam = sys.state(base).d[0].clone();
        for mode in modes {
            let mut dz = vec![0.0; lay.len()];
            dz[..n0 + m].copy_from_slice(mode);
            let scale = max_abs(&sys.state(&dz).d[0]).max(1e-300);
            for v in &mut dz {
                *v /= scale;
            }
            for sgn in [1.0, -1.0] {
                let along = |a: f64| -> Vec<f64> {
                    base.iter().zip(&dz).map(|(b, d)| b + sgn * a * d).collect()
                };
                let found = match (end_pos, *t_base == 0.0) {
                    (Some((ix, iy)), true) => {
                        // a small buckle, placed where the path of the end point passes it
                        let zs = along(0.1);
                        let qs = sys.quantities(&zs);
                        let (px, py) = (sys.conds[ix].value - q0[ix], sys.conds[iy].value - q0[iy]);
                        let t_s = (((qs[ix] - q0[ix]) * px + (qs[iy] - q0[iy]) * py)
                            / (px * px + py * py).max(1e-300))
                        .clamp(1e-6, 1.0);
                        let mut s = System {
                            grid,
                            energy,
                            conds: target.to_vec(),
                        };
                        homotopy(&mut s.conds, &q0, t_s);
                        count
                            .take(newton(&s, zs, max_it))
                            .and_then(|z| continuation(&sys, &q0, z, t_s, max_it, max_nodes, count))
                            .map(|(g, z)| regrid(&g, grid, &z))
                    }
                    _ => [0.05, 0.2, 0.5, 1.0, 1.5].iter().find_map(|&a| {
                        count.take(newton(&sys, along(a), max_it)).filter(|z| {
                            let d = sys.state(z).d[0].clone();
                            max_abs(
                                &d.iter()
                                    .zip(&base_lam)
                                    .map(|(a, b)| a - b)
                                    .collect::<Vec<_>>(),
                            ) > 1e-6
                        })
                    }),
                };
                if let Some(z) = found {
                    candidates.push(z);
                }
            }
        }
    }
    if candidates.is_empty() {
        return None;
    }
    let mut ranked: Vec<Candidate> = if candidates.len() == 1 {
        vec![Candidate {
            potential: 0.0,
            stable: first_stable,
            z: candidates.swap_remove(0),
        }]
    } else {
        candidates
            .into_iter()
            .enumerate()
            .map(|(i, z)| Candidate {
                potential: potential(&sys, &z),
                stable: if i == 0 && first_stable.is_some() {
                    first_stable
                } else if variational {
                    stable(&z, false).map(|s| s.0)
                } else {
                    None
                },
                z,
            })
            .collect()
    };
    let any_stable = ranked.iter().any(|c| c.stable == Some(true));
    ranked.retain(|c| !any_stable || c.stable == Some(true));
    ranked.sort_by(|a, b| a.potential.total_cmp(&b.potential));
    let best = ranked.swap_remove(0);
    if variational && !any_stable {
        notes.push("the equilibrium found is not a minimum of the energy (its second variation is indefinite)".into());
    }
    Some((grid.clone(), best.z, notes))
}

/// Solves a plane boundary value problem ([`PlaneProblem`]) to `params.tolerance`.
///
/// Returns the curve of least potential energy among the stable equilibria found near the
/// natural start (see the module docs), or [`Error::Numerical`] when no equilibrium meeting the
/// conditions was found; never a curve that misses its conditions.
pub fn solve(problem: &PlaneProblem, params: &Params) -> Result<Solution<ChebCurve>, Error> {
    let resolved = problem.resolve()?;
    if !(params.tolerance > 0.0 && params.tolerance < 1.0) {
        return Err(Error::input(
            "tolerance",
            format!("must lie in (0, 1), got {}", params.tolerance),
        ));
    }
    let energy = problem.energy;
    let order = energy.order();
    let m = 2 * order + 2;
    let target = scale_conditions(problem, &resolved);
    let mut notes = resolved.notes.clone();
    let fail = |reason: String, it: usize, res: f64| Error::Numerical {
        reason,
        iterations: it,
        residual: res,
    };
    let n0 = params.min_nodes.clamp(8, params.max_nodes.max(8));
    let mut count = Counter::default();
    let max_it = params.max_iterations;
    let no_equilibrium = |count: &Counter| {
        fail(
            "no equilibrium meets the end conditions (Newton, continuation and restarts along \
             the buckling modes all failed on every grid up to the node limit)"
                .into(),
            count.iterations,
            count.best_residual,
        )
    };
    // the search on grids of growing size until it succeeds (boundary layers need more nodes)
    let mut n = n0;
    let (mut g, mut z) = loop {
        let g = Grid::get(n, m);
        if let Some((g, z, found)) =
            attempt(&g, energy, &target, max_it, params.max_nodes, &mut count)
        {
            notes.extend(found);
            break (g, z);
        }
        if n >= params.max_nodes {
            return Err(no_equilibrium(&count));
        }
        n = (2 * n).min(params.max_nodes);
    };

    // refine the grid until the Chebyshev tail meets the tolerance
    let sys = System {
        grid: &g,
        energy,
        conds: target.clone(),
    };
    let mut residual = scaled_residual(&sys, &z);
    let mut est = tail_estimate(&g, &z);
    while est > 0.1 * params.tolerance {
        let nn = ((g.n as f64 * 1.5).ceil() as usize).min(params.max_nodes);
        if nn <= g.n {
            return Err(fail(
                format!(
                    "the curve needs more than {} collocation nodes for tolerance {:e} (estimated error {:.1e})",
                    params.max_nodes, params.tolerance, est
                ),
                count.iterations,
                est,
            ));
        }
        let g2 = Grid::get(nn, m);
        let s2 = System {
            grid: &g2,
            energy,
            conds: target.clone(),
        };
        // from the coarse curve, else (an unresolved coarse curve) the whole search again
        let found = count
            .take(newton(&s2, regrid(&g, &g2, &z), max_it))
            .map(|z| (g2.clone(), z))
            .or_else(|| {
                attempt(&g2, energy, &target, max_it, params.max_nodes, &mut count)
                    .map(|(g, z, _)| (g, z))
            });
        let Some((g2, z2)) = found else {
            return Err(no_equilibrium(&count));
        };
        let s2 = System {
            grid: &g2,
            energy,
            conds: target.clone(),
        };
        residual = scaled_residual(&s2, &z2);
        est = tail_estimate(&g2, &z2);
        z = z2;
        g = g2;
    }
    let sys = System {
        grid: &g,
        energy,
        conds: target.clone(),
    };
    let curve = ChebCurve::new(problem, &g, &z);
    let l = problem.length;
    let beta = problem.stiffness;
    let fscale = beta / l.powi(m as i32);
    let lay = sys.layout();
    Ok(Solution {
        energy_kind: energy,
        stiffness: beta,
        force: [z[lay.fx()] * fscale, z[lay.fy()] * fscale],
        energy: strain_energy(&g, energy, &z) * beta / l.powi(2 * order as i32 + 1),
        report: Report {
            converged: true,
            iterations: count.iterations,
            residual,
            error_estimate: est,
            nodes: g.n,
            notes,
        },
        curve,
    })
}

/// Newton iterations and the best residual over all attempts.
#[derive(Default)]
struct Counter {
    iterations: usize,
    best_residual: f64,
}

impl Counter {
    fn take(&mut self, r: Result<Newton, (usize, f64)>) -> Option<Vec<f64>> {
        let (it, res, z) = match r {
            Ok(nw) => (nw.iterations, nw.residual, Some(nw.z)),
            Err((it, res)) => (it, res, None),
        };
        self.iterations += it;
        if self.best_residual == 0.0 || res < self.best_residual {
            self.best_residual = res;
        }
        z
    }
}

/// Sets the condition values along the path from `q0` (`t = 0`) to the targets (`t = 1`):
/// linear in `t`, except
/// - large force changes, which grow geometrically, `((1 + |d|)^t - 1) / |d|`, so that the
///   continuation steps are relative steps in the tension;
/// - an end point pulled towards the taut limit (the chord approaching the length), whose gap
///   `1 - |chord|` shrinks geometrically while the chord direction turns linearly: the tension
///   grows like a power of the inverse gap.
fn homotopy(conds: &mut [Cond], q0: &[f64], t: f64) {
    let find = |kind: Kind, at_end: bool| {
        conds
            .iter()
            .position(|c| c.kind == kind && c.at_end == at_end)
    };
    let pull = match (
        find(Kind::X, false),
        find(Kind::Y, false),
        find(Kind::X, true),
        find(Kind::Y, true),
    ) {
        (Some(sx), Some(sy), Some(ex), Some(ey)) => {
            let (x0, y0) = (conds[sx].value, conds[sy].value);
            let c0 = (q0[ex] - x0, q0[ey] - y0);
            let c1 = (conds[ex].value - x0, conds[ey].value - y0);
            let (g0, g1) = (1.0 - c0.0.hypot(c0.1), 1.0 - c1.0.hypot(c1.1));
            (g1 < g0 && g1 > 0.0).then(|| {
                let g = g0.powf(1.0 - t) * g1.powf(t);
                let (a0, a1) = (c0.1.atan2(c0.0), c1.1.atan2(c1.0));
                let mut da = a1 - a0;
                da -= std::f64::consts::TAU * (da / std::f64::consts::TAU).round();
                let a = a0 + t * da;
                (ex, ey, x0 + (1.0 - g) * a.cos(), y0 + (1.0 - g) * a.sin())
            })
        }
        _ => None,
    };
    for (c, q) in conds.iter_mut().zip(q0) {
        let d = c.value - q;
        let w = match c.kind {
            Kind::Fx | Kind::Fy if d.abs() > 1.0 => ((1.0 + d.abs()).powf(t) - 1.0) / d.abs(),
            _ => t,
        };
        c.value = q + w * d;
    }
    if let Some((ex, ey, x, y)) = pull {
        conds[ex].value = x;
        conds[ey].value = y;
    }
}

/// Whether the end point is pulled to within a tenth of the force-free curve's gap to the taut
/// limit (`1 - |chord|`): the tension then grows steeply along the path.
fn pulled_taut(target: &[Cond], q0: &[f64]) -> bool {
    let find = |kind: Kind, at_end: bool| {
        target
            .iter()
            .position(|c| c.kind == kind && c.at_end == at_end)
    };
    let (Some(sx), Some(sy), Some(ex), Some(ey)) = (
        find(Kind::X, false),
        find(Kind::Y, false),
        find(Kind::X, true),
        find(Kind::Y, true),
    ) else {
        return false;
    };
    let (x0, y0) = (target[sx].value, target[sy].value);
    let g0 = 1.0 - (q0[ex] - x0).hypot(q0[ey] - y0);
    let g1 = 1.0 - (target[ex].value - x0).hypot(target[ey].value - y0);
    g1 < 0.1 * g0
}

/// The rows of the end position conditions when the start is placed too.
fn position_rows(sys: &System) -> Option<(usize, usize)> {
    let start_placed = sys.conds.iter().any(|c| !c.at_end && c.kind == Kind::X);
    let ix = sys
        .conds
        .iter()
        .position(|c| c.at_end && c.kind == Kind::X)?;
    let iy = sys
        .conds
        .iter()
        .position(|c| c.at_end && c.kind == Kind::Y)?;
    start_placed.then_some((ix, iy))
}

/// Natural-parameter continuation of `sys` from `t0` (where `z` meets the conditions at
/// [`homotopy`] parameter `t0`) to `t = 1`, with secant prediction and step halving. The grid
/// grows (up to `max_nodes`) where the path develops features it cannot resolve (boundary
/// layers under tension); the grid reached is returned with the curve.
fn continuation(
    sys: &System,
    q0: &[f64],
    mut z: Vec<f64>,
    t0: f64,
    max_it: usize,
    max_nodes: usize,
    count: &mut Counter,
) -> Option<(Rc<Grid>, Vec<f64>)> {
    let mut grid = Grid::get(sys.grid.n, sys.grid.m);
    let mut t = t0;
    let mut dt = (0.25f64).min(1.0 - t0).max(1e-3);
    let mut prev: Option<(Vec<f64>, f64)> = None;
    let mut failures = 0;
    while t < 1.0 {
        if dt < 1.0 / 4096.0 || failures > 24 {
            return None;
        }
        let t1 = (t + dt).min(1.0);
        let mut conds = sys.conds.clone();
        homotopy(&mut conds, q0, t1);
        let s = System {
            grid: &grid,
            energy: sys.energy,
            conds: conds.clone(),
        };
        let guess = match &prev {
            Some((zp, h)) => z
                .iter()
                .zip(zp)
                .map(|(a, b)| a + (t1 - t) / h * (a - b))
                .collect(),
            None => z.clone(),
        };
        let found = count.take(newton(&s, guess, max_it.min(25)));
        drop(s);
        let Some(mut zn) = found else {
            dt *= 0.5;
            failures += 1;
            continue;
        };
        // keep the path resolved
        let mut resolved = true;
        while tail_estimate(&grid, &zn) > 1e-9 && grid.n < max_nodes {
            let finer = Grid::get(((grid.n * 3).div_ceil(2)).min(max_nodes), grid.m);
            let s2 = System {
                grid: &finer,
                energy: sys.energy,
                conds: conds.clone(),
            };
            let zc = regrid(&grid, &finer, &zn);
            // the refined curve must be the coarse one, resolved: not a jump to another branch
            let close = |zf: &Vec<f64>| {
                let (a, b) = (s2.state(zf), s2.state(&zc));
                max_abs(
                    &a.d[0]
                        .iter()
                        .zip(&b.d[0])
                        .map(|(x, y)| x - y)
                        .collect::<Vec<_>>(),
                ) < 1e-2
            };
            match count
                .take(newton(&s2, zc.clone(), max_it.min(25)))
                .filter(close)
            {
                Some(zf) => {
                    z = regrid(&grid, &finer, &z);
                    prev = prev.map(|(zp, h)| (regrid(&grid, &finer, &zp), h));
                    zn = zf;
                    grid = finer;
                }
                None => {
                    resolved = false;
                    break;
                }
            }
        }
        if !resolved {
            dt *= 0.5;
            failures += 1;
            continue;
        }
        prev = Some((std::mem::replace(&mut z, zn), t1 - t));
        t = t1;
        dt = (1.5 * dt).min(0.125);
    }
    Some((grid, z))
}

/// A curve given by Chebyshev series of its tangent angle (and derivatives) and position.
#[derive(Clone, Debug)]
pub struct ChebCurve {
    length: f64,
    stiffness: f64,
    energy: Energy,
    origin: [f64; 2],
    /// `lam[k]`: series of `Lambda^(k)` (scaled) in `t = 2 s/L - 1`, `k <= 2n + 1`.
    lam: Vec<Vec<f64>>,
    /// Series of the scaled position relative to the start.
    x: Vec<f64>,
    y: Vec<f64>,
}

impl ChebCurve {
    fn new(problem: &PlaneProblem, grid: &Grid, z: &[f64]) -> ChebCurve {
        let lay = Layout {
            n: grid.n,
            m: grid.m,
        };
        let mut lam = series(grid, z);
        lam.truncate(grid.m);
        let nodes = ser_nodes(grid, &lam[0]);
        let c: Vec<f64> = nodes.iter().map(|l| l.cos()).collect();
        let s: Vec<f64> = nodes.iter().map(|l| l.sin()).collect();
        let half = |a: Vec<f64>| -> Vec<f64> {
            cheb::integrate(&a).into_iter().map(|v| 0.5 * v).collect()
        };
        let l = problem.length;
        ChebCurve {
            length: l,
            stiffness: problem.stiffness,
            energy: problem.energy,
            origin: [z[lay.x0()] * l, z[lay.y0()] * l],
            lam,
            x: half(grid.coeffs(&c)),
            y: half(grid.coeffs(&s)),
        }
    }
}

impl PlaneCurve for ChebCurve {
    fn length(&self) -> f64 {
        self.length
    }

    fn eval(&self, s: f64) -> PlaneState {
        let l = self.length;
        let sigma = (s / l).clamp(0.0, 1.0);
        let t = 2.0 * sigma - 1.0;
        let d: Vec<f64> = self.lam.iter().map(|a| cheb::eval(a, t)).collect();
        let mut curvature = [0.0; crate::N_DERIV];
        for (j, c) in curvature.iter_mut().enumerate() {
            if j + 1 < d.len() {
                *c = d[j + 1] / l.powi(j as i32 + 1);
            }
        }
        let order = self.energy.order() as i32;
        PlaneState {
            s: sigma * l,
            point: [
                self.origin[0] + l * cheb::eval(&self.x, t),
                self.origin[1] + l * cheb::eval(&self.y, t),
            ],
            angle: d[0],
            curvature,
            moment: self.energy.moment(&d) * self.stiffness / l.powi(2 * order + 1),
        }
    }
}
