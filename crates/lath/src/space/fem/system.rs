//! The discrete KKT system and its Newton solution.
//!
//! Unknowns, in scaled units (`L = beta = 1`): the control points `P_i` (`3 (E + p)`), the
//! stretch multipliers `lambda_j` (`E + p - 1`, coefficients of the tension field in the
//! degree `p - 1` B-spline basis `psi_j`) and the end multipliers `nu_m`. The residual is
//!
//! ```text
//! R_P      = dU/dP - Q - sum_j lambda_j dc_j/dP - sum_m nu_m dg_m/dP - (applied end loads)
//! R_lambda = c_j = E * integral psi_j (|r'|^2 - 1) du
//! R_nu     = h_m (end constraints)
//! ```
//!
//! with `U = 1/2 integral density |r'| du` and `Q` the virtual work of the torque load
//! `p = mu T x T_ss` per unit arc length, `Q_i = integral p B_i |r'| du`. All integrals use
//! `p + 3` Gauss-Legendre points per span (exact for the polynomial stretch terms). The
//! Jacobian is exact (hyper-dual numbers); the torque load is not conservative, so the matrix is
//! not symmetric, and it is factored by a dense LU with partial pivoting (faer).

// Index loops over basis functions, components and local variables read most clearly here.
#![allow(clippy::needless_range_loop)]

use super::bspline::{gauss_legendre, Basis};
use super::ends::{EndGeometry, EndSpec, NV};
use super::geometry::{density, local};
use crate::numerics::dense::{DenseLu, RowMajor};
use crate::numerics::dual::{cross, Dual2, V3};
use crate::numerics::newton::{self, DenseSystem};
use crate::space::DVec3;
use crate::Energy;

/// The assembled discrete problem.
pub(crate) struct System {
    pub basis: Basis,
    mult: Basis,
    pub energy: Energy,
    /// Scaled torque.
    pub mu: f64,
    quad: (Vec<f64>, Vec<f64>),
    pub ends: [EndSpec; 2],
}

/// One evaluation: residual, energy and optionally the Jacobian (row-major).
pub(crate) struct Eval {
    pub r: Vec<f64>,
    pub energy: f64,
}

impl System {
    pub fn new(basis: Basis, energy: Energy, mu: f64, ends: [EndSpec; 2]) -> Self {
        let mult = Basis::new(basis.degree - 1, basis.elements);
        let quad = gauss_legendre(basis.degree + 3);
        System {
            basis,
            mult,
            energy,
            mu,
            quad,
            ends,
        }
    }

    /// Number of control points.
    pub fn n_ctrl(&self) -> usize {
        self.basis.count()
    }

    fn n_mult(&self) -> usize {
        self.mult.count()
    }

    /// Offset of the end multipliers of end `k`.
    pub fn end_offset(&self, k: usize) -> usize {
        3 * self.n_ctrl() + self.n_mult() + if k == 0 { 0 } else { self.ends[0].items.len() }
    }

    /// Total number of unknowns.
    pub fn size(&self) -> usize {
        self.end_offset(1) + self.ends[1].items.len()
    }

    /// Control point `i` from the unknowns.
    pub fn point(x: &[f64], i: usize) -> DVec3 {
        DVec3::new(x[3 * i], x[3 * i + 1], x[3 * i + 2])
    }

    /// Derivatives `d^k r/du^k`, `k <= 3`, at `u` in span `e` with basis derivatives `ders`.
    fn derivs(x: &[f64], e: usize, ders: &[Vec<f64>]) -> [DVec3; 4] {
        let mut d = [DVec3::ZERO; 4];
        for (dk, row) in d.iter_mut().zip(ders) {
            for (j, b) in row.iter().enumerate() {
                *dk += Self::point(x, e + j) * *b;
            }
        }
        d
    }

    /// Residual and energy; the Jacobian too when `jac` is given (`size^2`, row-major).
    pub fn eval(&self, x: &[f64], mut jac: Option<&mut [f64]>) -> Eval {
        let n = self.size();
        let p = self.basis.degree;
        let ne = self.basis.elements;
        let off_l = 3 * self.n_ctrl();
        let mut r = vec![0.0; n];
        if let Some(j) = jac.as_deref_mut() {
            j.iter_mut().for_each(|v| *v = 0.0);
        }
        let mut energy = 0.0;
        let h = 1.0 / ne as f64;
        for e in 0..ne {
            for (&xi, &wq) in self.quad.0.iter().zip(&self.quad.1) {
                let u = (e as f64 + xi) * h;
                let w = wq * h;
                let ders = self.basis.ders(e, u, 3);
                let d = Self::derivs(x, e, &ders);
                let v = |k: usize| -> V3<Dual2<9>> {
                    let a = d[k].to_array();
                    [
                        Dual2::var(a[0], 3 * (k - 1)),
                        Dual2::var(a[1], 3 * (k - 1) + 1),
                        Dual2::var(a[2], 3 * (k - 1) + 2),
                    ]
                };
                let loc = local(&v(1), &v(2), &v(3));
                let f = density(self.energy, &loc);
                energy += 0.5 * w * f.v;
                let q: Option<V3<Dual2<9>>> = (self.mu != 0.0).then(|| {
                    let c = cross(&loc.t, &loc.tss);
                    [
                        c[0] * loc.speed * self.mu,
                        c[1] * loc.speed * self.mu,
                        c[2] * loc.speed * self.mu,
                    ]
                });
                // energy gradient and torque load
                for j in 0..=p {
                    for dd in 0..3 {
                        let mut g = 0.0;
                        for k in 1..=3 {
                            g += f.g[3 * (k - 1) + dd] * ders[k][j];
                        }
                        let mut val = 0.5 * w * g;
                        if let Some(q) = &q {
                            val -= w * q[dd].v * ders[0][j];
                        }
                        r[3 * (e + j) + dd] += val;
                    }
                }
                // stretch constraints
                let psi = &self.mult.ders(e, u, 0)[0];
                let a = d[1];
                let sres = a.length_squared() - 1.0;
                let lam: f64 = psi
                    .iter()
                    .enumerate()
                    .map(|(jj, s)| x[off_l + e + jj] * s)
                    .sum();
                let ew = ne as f64 * w;
                for (jj, s) in psi.iter().enumerate() {
                    r[off_l + e + jj] += ew * s * sres;
                    for j in 0..=p {
                        for dd in 0..3 {
                            let gc = ew * s * 2.0 * a[dd] * ders[1][j];
                            r[3 * (e + j) + dd] -= x[off_l + e + jj] * gc;
                        }
                    }
                }
                let Some(jm) = jac.as_deref_mut() else {
                    continue;
                };
                for (jj, s) in psi.iter().enumerate() {
                    for j in 0..=p {
                        for dd in 0..3 {
                            let gc = ew * s * 2.0 * a[dd] * ders[1][j];
                            let pi = 3 * (e + j) + dd;
                            let li = off_l + e + jj;
                            jm[li * n + pi] += gc;
                            jm[pi * n + li] -= gc;
                        }
                    }
                }
                // G[j1][d1][var] = sum_k f.h[3(k-1)+d1][var] ders[k][j1]
                let mut gmat = vec![[[0.0f64; 9]; 3]; p + 1];
                for (j1, gj) in gmat.iter_mut().enumerate() {
                    for (d1, gd) in gj.iter_mut().enumerate() {
                        for (vv, g) in gd.iter_mut().enumerate() {
                            let mut s = 0.0;
                            for k in 1..=3 {
                                s += f.h[3 * (k - 1) + d1][vv] * ders[k][j1];
                            }
                            *g = 0.5 * w * s;
                            if let Some(q) = &q {
                                *g -= w * q[d1].g[vv] * ders[0][j1];
                            }
                        }
                    }
                }
                for j1 in 0..=p {
                    for d1 in 0..3 {
                        let row = (3 * (e + j1) + d1) * n;
                        for j2 in 0..=p {
                            for d2 in 0..3 {
                                let mut s = 0.0;
                                for l in 1..=3 {
                                    s += gmat[j1][d1][3 * (l - 1) + d2] * ders[l][j2];
                                }
                                if d1 == d2 {
                                    s -= ew * lam * 2.0 * ders[1][j1] * ders[1][j2];
                                }
                                jm[row + 3 * (e + j2) + d2] += s;
                            }
                        }
                    }
                }
            }
        }
        for (k, end) in self.ends.iter().enumerate() {
            self.end_terms(k, end, x, &mut r, jac.as_deref_mut());
        }
        Eval { r, energy }
    }

    fn end_terms(
        &self,
        k: usize,
        end: &EndSpec,
        x: &[f64],
        r: &mut [f64],
        mut jac: Option<&mut [f64]>,
    ) {
        let n = self.size();
        let p = self.basis.degree;
        let e = self.basis.span(end.u);
        let ders = self.basis.ders(e, end.u, 3);
        let d = Self::derivs(x, e, &ders);
        let geo = EndGeometry::new(&d);
        let off = self.end_offset(k);
        // gradient of a local function with respect to control point (j, dd)
        let grad = |f: &Dual2<NV>, j: usize, dd: usize| -> f64 {
            (0..4).map(|kk| f.g[3 * kk + dd] * ders[kk][j]).sum()
        };
        let hess = |f: &Dual2<NV>, j1: usize, d1: usize, j2: usize, d2: usize| -> f64 {
            let mut s = 0.0;
            for k1 in 0..4 {
                for k2 in 0..4 {
                    s += f.h[3 * k1 + d1][3 * k2 + d2] * ders[k1][j1] * ders[k2][j2];
                }
            }
            s
        };
        for (m, item) in end.items.iter().enumerate() {
            let row = geo.eval(&item.row);
            let col = geo.eval(&item.col);
            let nu = x[off + m];
            r[off + m] += row.v;
            for j in 0..=p {
                for dd in 0..3 {
                    r[3 * (e + j) + dd] -= nu * grad(&col, j, dd);
                }
            }
            if let Some(jm) = jac.as_deref_mut() {
                for j in 0..=p {
                    for dd in 0..3 {
                        let pi = 3 * (e + j) + dd;
                        jm[(off + m) * n + pi] += grad(&row, j, dd);
                        jm[pi * n + off + m] -= grad(&col, j, dd);
                        if nu != 0.0 {
                            for j2 in 0..=p {
                                for d2 in 0..3 {
                                    jm[pi * n + 3 * (e + j2) + d2] -=
                                        nu * hess(&col, j, dd, j2, d2);
                                }
                            }
                        }
                    }
                }
            }
        }
        // applied force at a free end: virtual work f . r(u_end)
        for j in 0..=p {
            for dd in 0..3 {
                r[3 * (e + j) + dd] -= end.force[dd] * ders[0][j];
            }
        }
        // applied moment at a free tangent: virtual work m . (T x dT) = (m x T) . dT
        if end.moment != DVec3::ZERO {
            let t = DVec3::new(geo.t[0].v, geo.t[1].v, geo.t[2].v);
            let b = end.moment.cross(t).to_array();
            let phi = geo.t[0] * b[0] + geo.t[1] * b[1] + geo.t[2] * b[2];
            // dT/dP(j, dd)
            let dt = |j: usize, dd: usize| -> DVec3 {
                DVec3::new(
                    grad(&geo.t[0], j, dd),
                    grad(&geo.t[1], j, dd),
                    grad(&geo.t[2], j, dd),
                )
            };
            for j in 0..=p {
                for dd in 0..3 {
                    r[3 * (e + j) + dd] -= grad(&phi, j, dd);
                }
            }
            if let Some(jm) = jac {
                for j1 in 0..=p {
                    for d1 in 0..3 {
                        let t1 = dt(j1, d1);
                        for j2 in 0..=p {
                            for d2 in 0..3 {
                                let v = hess(&phi, j1, d1, j2, d2)
                                    + t1.dot(end.moment.cross(dt(j2, d2)));
                                jm[(3 * (e + j1) + d1) * n + 3 * (e + j2) + d2] -= v;
                            }
                        }
                    }
                }
            }
        }
    }

    /// The largest `| |r'| - 1 |` over `per_span` points per span.
    pub fn stretch_error(&self, x: &[f64], per_span: usize) -> f64 {
        let ne = self.basis.elements;
        let mut worst = 0.0f64;
        for e in 0..ne {
            for i in 0..=per_span {
                let u = (e as f64 + i as f64 / per_span as f64) / ne as f64;
                let ders = self.basis.ders(e, u, 1);
                let d = Self::derivs(x, e, &ders);
                worst = worst.max((d[1].length() - 1.0).abs());
            }
        }
        worst
    }

    /// `T x K` at end `k` (for the force of the torque picture).
    pub fn end_t_cross_k(&self, x: &[f64], k: usize) -> DVec3 {
        let u = self.ends[k].u;
        let e = self.basis.span(u);
        let ders = self.basis.ders(e, u, 3);
        EndGeometry::new(&Self::derivs(x, e, &ders)).t_cross_k()
    }
}

impl DenseSystem for System {
    fn eval(&self, x: &[f64], jac: Option<&mut Vec<f64>>) -> Vec<f64> {
        let n = self.size();
        let jac = jac.map(|j| {
            j.resize(n * n, 0.0);
            &mut j[..]
        });
        System::eval(self, x, jac).r
    }

    /// Rows divided by `max_j |J_ij| + sum_j |J_ij x_j|` (the size of the terms that make up
    /// the row, so the weighted residual is a backward error).
    const DIVIDE: bool = true;

    /// Without `jac` (the residual at the end of a run), the Jacobian at `x` is evaluated.
    fn weights(&self, x: &[f64], jac: Option<&RowMajor>, w: &mut Vec<f64>) {
        let own;
        let jac = match jac {
            Some(j) => j,
            None => {
                let n = self.size();
                let mut data = vec![0.0; n * n];
                System::eval(self, x, Some(&mut data));
                own = RowMajor {
                    rows: n,
                    cols: n,
                    data,
                };
                &own
            }
        };
        w.clear();
        w.extend(jac.data.chunks_exact(jac.cols).map(|row| {
            let big = row.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let sum: f64 = row.iter().zip(x).map(|(j, x)| (j * x).abs()).sum();
            (big + sum).max(1e-300)
        }));
    }
}

/// Outcome of a Newton solve.
pub(crate) struct Outcome {
    pub converged: bool,
    pub iterations: usize,
    pub residual: f64,
    pub energy: f64,
}

/// Damped Newton on the KKT system from `x` (updated in place; [`newton::solve_dense`]), rows
/// weighted by [`DenseSystem::weights`]. Converged when the weighted residual is at most
/// `tol`, or when it is at most `1e3 tol` and a step no longer halves its norm (the round-off
/// floor of the `h^-6`-conditioned matrix), or when a step changes the unknowns by less than
/// `1e3 eps` relative with the residual at most `1e3 tol`. The line search halves the step
/// while the residual norm does not decrease, and takes the step of `1/64` regardless: the
/// KKT residual is a poor merit far from the solution, where the short step still progresses.
pub(crate) fn newton(sys: &System, x: &mut [f64], tol: f64, max_it: usize) -> Outcome {
    let params = newton::Params {
        max_iterations: max_it,
        min_iterations: 0,
        target: tol,
        full_target: f64::NEG_INFINITY,
        max_step: f64::INFINITY,
        step_tol: 1e3 * f64::EPSILON,
        step_floor: 1e3 * tol,
        round_off: newton::RoundOff::Late,
        decrease: 0.0,
        or_equal: false,
        forced: 1.0 / 64.0,
        min_step: 1.0 / 64.0,
        natural: false,
        stall: Some(newton::Stall {
            window: 1,
            floor: 1e3 * tol,
            by_max: true,
            fails: false,
            after_solve: false,
        }),
    };
    let out = newton::solve_dense(sys, x.to_vec(), &mut DenseLu::default(), &params);
    match out {
        Ok(s) => {
            x.copy_from_slice(&s.z);
            Outcome {
                converged: true,
                iterations: s.iterations,
                residual: s.residual,
                energy: System::eval(sys, x, None).energy,
            }
        }
        Err((iterations, residual)) => Outcome {
            converged: false,
            iterations,
            residual,
            energy: f64::NAN,
        },
    }
}
