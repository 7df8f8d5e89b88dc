//! The discrete collocation system: the unknowns' layout, the local equations at a node and
//! at an end (with their gradients by dual numbers), residuals and the dense Jacobian.

use super::conditions::{perpendiculars, Axis, Cond, Kind};
use super::quat::{self, Quat};
use crate::energy::sign;
use crate::numerics::dual::{dot, dotc, Dual, Scalar, V3};
use crate::numerics::grid::{taylor, Grid};
use crate::space::DVec3;
use crate::Energy;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};
use std::rc::Rc;

/// Index of `k^(j)_a` (`a = 0, 1`) among the local variables of one collocation node or one
/// end (the natural curvature derivatives `k^(j)`, the quaternion and the force),
/// `j <= 2 MAX_ORDER + 1`.
pub(super) fn kv(j: usize, a: usize) -> usize {
    2 * j + a
}
/// First local quaternion variable.
pub(super) const QV: usize = 2 * (2 * crate::MAX_ORDER + 2);
/// First local force variable.
pub(super) const FV: usize = QV + 4;
/// Number of local variables.
pub(super) const NL: usize = FV + 3;

/// Where local quantities are taken.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum At {
    Start,
    Node(usize),
    End,
}

/// The discrete system on one grid (scaled units, `L = beta = 1`).
///
/// Unknowns `z`: `w_a = k_a^(m)` at the nodes (`m = 2n + 1`, `a = 1, 2`: `2N`), the quaternion
/// at the nodes (`4N`), the Taylor constants `c_{j,a} = k_a^(j)(0)`, `j < m` (`2m`), the force
/// `F` (3), the start point (3) and the start quaternion `q0` (4): `6N + 2m + 10`.
///
/// Rows: the differentiated moment law at the nodes (`2N`), the integral form of the frame
/// kinematics `q_i = q0 + sum_l S_il q_l (x) (0, omega_l) / 2` (`4N`), the end conditions
/// (`4n + 10`), `|q0|^2 = 1`, the frame gauge `M2(0) . g = 0` and, for a problem symmetric
/// under rotations about an axis, the midpoint gauge (then one row more than unknowns).
#[derive(Clone, Debug)]
pub(super) struct System {
    pub grid: Rc<Grid>,
    pub energy: Energy,
    /// The order `n`.
    pub n: usize,
    /// `m = 2n + 1`, the derivative that is the unknown.
    pub m: usize,
    /// The scaled torque `mu L^(2n+1) / beta`.
    pub mu: f64,
    pub conds: Vec<Cond>,
    /// The frame gauge vector `g` (perpendicular to the start tangent of the first guess).
    pub gauge: DVec3,
    pub axis: Option<Axis>,
}

/// Local values at a node or an end: `k[j] = k^(j)`, `j <= m`, the quaternion and the force.
#[derive(Clone, Debug)]
pub(super) struct Local {
    pub k: Vec<[f64; 2]>,
    pub q: Quat,
    pub f: DVec3,
}

/// Local quantities as duals.
pub(super) struct LocalD<const G: usize = NL> {
    pub k: Vec<[Dual<G>; 2]>,
    /// `T, M1, M2`.
    pub fr: [V3<Dual<G>>; 3],
    pub f: V3<Dual<G>>,
}

impl Local {
    pub(super) fn dual(&self) -> LocalD {
        self.dual_n()
    }

    /// Local quantities with gradients of length `G` (`NL` or 0).
    pub(super) fn dual_n<const G: usize>(&self) -> LocalD<G> {
        let k = self
            .k
            .iter()
            .enumerate()
            .map(|(j, v)| [Dual::var(v[0], kv(j, 0)), Dual::var(v[1], kv(j, 1))])
            .collect();
        let fv = quat::frame(&self.q);
        let fg = quat::frame_grad(&self.q);
        let fr = std::array::from_fn(|v| {
            std::array::from_fn(|i| {
                let mut d = Dual::<G>::c(fv[v][i]);
                if let Some(gq) = d.g.get_mut(QV..QV + 4) {
                    for c in 0..4 {
                        gq[c] = fg[v][c][i];
                    }
                }
                d
            })
        });
        let f = std::array::from_fn(|i| Dual::var(self.f[i], FV + i));
        LocalD { k, fr, f }
    }
}

/// The Euler-Lagrange vector `E` (with `M.M2 = E1`, `M.M1 = -E2`), its derivative `E'`, and
/// `M.T` from the torque.
pub(super) fn moment_law<const G: usize>(
    energy: Energy,
    mu: f64,
    k: &[[Dual<G>; 2]],
) -> ([Dual<G>; 2], [Dual<G>; 2], Dual<G>) {
    match energy {
        Energy::Order(n) => {
            let s = sign(n);
            let e = [k[2 * n][0] * s, k[2 * n][1] * s];
            let de = [k[2 * n + 1][0] * s, k[2 * n + 1][1] * s];
            let mut w = Dual::<G>::c(0.0);
            for j in 0..2 * n {
                w = w + k[j][0] * k[2 * n - 1 - j][1] * sign(j);
            }
            (e, de, Dual::<G>::c(mu) - w * s)
        }
        Energy::DesAlt => {
            let kk = k[0][0] * k[0][0] + k[0][1] * k[0][1];
            let kd = k[0][0] * k[1][0] + k[0][1] * k[1][1];
            let e = std::array::from_fn(|a| k[0][a] * kk * 2.0 - k[2][a]);
            let de = std::array::from_fn(|a| k[0][a] * kd * 4.0 + k[1][a] * kk * 2.0 - k[3][a]);
            let w = k[0][0] * k[1][1] - k[0][1] * k[1][0];
            (e, de, Dual::<G>::c(mu) + w)
        }
    }
}

/// The moment vector `M = (M.T) T + E1 M2 - E2 M1`.
pub(super) fn moment<const G: usize>(energy: Energy, mu: f64, l: &LocalD<G>) -> V3<Dual<G>> {
    let (e, _, mt) = moment_law(energy, mu, &l.k);
    let [t, m1, m2] = &l.fr;
    std::array::from_fn(|i| t[i] * mt + m2[i] * e[0] - m1[i] * e[1])
}

/// The collocation residuals `E1' + F.M1 + k2 (M.T)` and `E2' + F.M2 - k1 (M.T)`.
pub(super) fn field<const G: usize>(energy: Energy, mu: f64, l: &LocalD<G>) -> [Dual<G>; 2] {
    let (_, de, mt) = moment_law(energy, mu, &l.k);
    let [_, m1, m2] = &l.fr;
    [
        de[0] + dot(&l.f, m1) + l.k[0][1] * mt,
        de[1] + dot(&l.f, m2) - l.k[0][0] * mt,
    ]
}

/// The highest derivative `w = k^(m)` that makes the collocation residual vanish, given the
/// lower derivatives, frame and force (for building exact starting states).
pub(super) fn solve_top(energy: Energy, mu: f64, mut local: Local) -> [f64; 2] {
    let m = local.k.len() - 1;
    local.k[m] = [0.0, 0.0];
    let r = field(energy, mu, &local.dual());
    // the residual is affine in w with slope (-1)^n (order n) or -1 (DES-alt)
    let slope = match energy {
        Energy::Order(n) => sign(n),
        Energy::DesAlt => -1.0,
    };
    [-r[0].v / slope, -r[1].v / slope]
}

/// Index layout of `z`.
impl System {
    pub(super) fn nodes(&self) -> usize {
        self.grid.n
    }
    pub(super) fn w(&self, a: usize, i: usize) -> usize {
        a * self.grid.n + i
    }
    pub(super) fn q(&self, i: usize, c: usize) -> usize {
        2 * self.grid.n + 4 * i + c
    }
    pub(super) fn c(&self, j: usize, a: usize) -> usize {
        6 * self.grid.n + 2 * j + a
    }
    pub(super) fn f(&self) -> usize {
        6 * self.grid.n + 2 * self.m
    }
    pub(super) fn r0(&self) -> usize {
        self.f() + 3
    }
    pub(super) fn q0(&self) -> usize {
        self.f() + 6
    }
    pub(super) fn len(&self) -> usize {
        self.f() + 10
    }
    /// Number of condition rows (without the gauges).
    fn cond_rows(&self) -> usize {
        self.conds.iter().map(|c| c.kind.rows()).sum()
    }
    pub(super) fn rows(&self) -> usize {
        6 * self.grid.n + self.cond_rows() + 2 + usize::from(self.axis.is_some())
    }

    pub(super) fn force(&self, z: &[f64]) -> DVec3 {
        let o = self.f();
        DVec3::new(z[o], z[o + 1], z[o + 2])
    }

    pub(super) fn start_point(&self, z: &[f64]) -> DVec3 {
        let o = self.r0();
        DVec3::new(z[o], z[o + 1], z[o + 2])
    }

    pub(super) fn quat(&self, z: &[f64], at: At) -> Quat {
        let o = match at {
            At::Start => self.q0(),
            At::Node(i) => self.q(i, 0),
            At::End => self.q(self.grid.n - 1, 0),
        };
        [z[o], z[o + 1], z[o + 2], z[o + 3]]
    }

    /// `k_a^(j)` at `at`.
    pub(super) fn deriv(&self, z: &[f64], j: usize, a: usize, at: At) -> f64 {
        let g = &self.grid;
        let n = g.n;
        if j == self.m {
            return match at {
                At::Start => z[self.w(a, 0)],
                At::Node(i) => z[self.w(a, i)],
                At::End => z[self.w(a, n - 1)],
            };
        }
        let (op, sigma): (&[f64], f64) = match at {
            At::Start => return z[self.c(j, a)],
            At::Node(i) => (&g.ops[j][i * n..(i + 1) * n], g.sigma[i]),
            At::End => (&g.end_ops[j], 1.0),
        };
        let w = &z[a * n..(a + 1) * n];
        let v: f64 = op.iter().zip(w).map(|(o, w)| o * w).sum();
        v + (j..self.m)
            .map(|l| z[self.c(l, a)] * taylor(sigma, l - j))
            .sum::<f64>()
    }

    pub(super) fn local(&self, z: &[f64], at: At) -> Local {
        Local {
            k: (0..=self.m)
                .map(|j| [self.deriv(z, j, 0, at), self.deriv(z, j, 1, at)])
                .collect(),
            q: self.quat(z, at),
            f: self.force(z),
        }
    }

    /// Adds `scale * d(local variables)/dz` weighted by the local gradient `g` to `row`.
    fn scatter(&self, row: &mut [f64], at: At, g: &[f64; NL], scale: f64) {
        let gr = &self.grid;
        let n = gr.n;
        for j in 0..=self.m {
            for a in 0..2 {
                let d = g[kv(j, a)] * scale;
                if d == 0.0 {
                    continue;
                }
                if j == self.m {
                    let i = match at {
                        At::Start => 0,
                        At::Node(i) => i,
                        At::End => n - 1,
                    };
                    row[self.w(a, i)] += d;
                    continue;
                }
                let (op, sigma): (&[f64], f64) = match at {
                    At::Start => {
                        row[self.c(j, a)] += d;
                        continue;
                    }
                    At::Node(i) => (&gr.ops[j][i * n..(i + 1) * n], gr.sigma[i]),
                    At::End => (&gr.end_ops[j], 1.0),
                };
                for (r, o) in row[a * n..(a + 1) * n].iter_mut().zip(op) {
                    *r += d * o;
                }
                for l in j..self.m {
                    row[self.c(l, a)] += d * taylor(sigma, l - j);
                }
            }
        }
        let qo = match at {
            At::Start => self.q0(),
            At::Node(i) => self.q(i, 0),
            At::End => self.q(n - 1, 0),
        };
        for c in 0..4 {
            row[qo + c] += g[QV + c] * scale;
        }
        for i in 0..3 {
            row[self.f() + i] += g[FV + i] * scale;
        }
    }

    /// The end point `r(1) = r0 + sum_i w_i T(q_i)` (Clenshaw-Curtis).
    pub(super) fn end_point(&self, z: &[f64]) -> DVec3 {
        let g = &self.grid;
        let mut r = self.start_point(z);
        for i in 0..g.n {
            r += quat::frame(&self.quat(z, At::Node(i)))[0] * g.weights[i];
        }
        r
    }

    /// Residuals, and the row-major Jacobian (`rows x len`) when asked.
    pub(super) fn eval(&self, z: &[f64], mut jac: Option<&mut Vec<f64>>) -> Vec<f64> {
        let g = &self.grid;
        let n = g.n;
        let nz = self.len();
        let nr = self.rows();
        let mut r = vec![0.0; nr];
        if let Some(j) = jac.as_deref_mut() {
            j.clear();
            j.resize(nr * nz, 0.0);
        }
        // collocation of the differentiated moment law
        let k0: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                [
                    self.deriv(z, 0, 0, At::Node(i)),
                    self.deriv(z, 0, 1, At::Node(i)),
                ]
            })
            .collect();
        for i in 0..n {
            let loc = self.local(z, At::Node(i));
            if let Some(j) = jac.as_deref_mut() {
                let res = field(self.energy, self.mu, &loc.dual());
                for a in 0..2 {
                    let ri = a * n + i;
                    r[ri] = res[a].v;
                    self.scatter(&mut j[ri * nz..(ri + 1) * nz], At::Node(i), &res[a].g, 1.0);
                }
            } else {
                let res = field(self.energy, self.mu, &loc.dual_n::<0>());
                for a in 0..2 {
                    r[a * n + i] = res[a].v;
                }
            }
        }
        // frame kinematics: Q_i = q_i - q0 - sum_l S_il g_l
        let s = &g.ops[self.m - 1];
        let qs: Vec<Quat> = (0..n).map(|i| self.quat(z, At::Node(i))).collect();
        let q0 = self.quat(z, At::Start);
        let rates: Vec<Quat> = (0..n).map(|l| quat::rate(&qs[l], k0[l])).collect();
        for i in 0..n {
            for c in 0..4 {
                let acc: f64 = (0..n).map(|l| s[i * n + l] * rates[l][c]).sum();
                r[2 * n + 4 * i + c] = qs[i][c] - q0[c] - acc;
            }
        }
        if let Some(j) = jac.as_deref_mut() {
            // d/dz of sum_l S_il g_l: through q_l (4 x 4 blocks) and through k_l = k(sigma_l),
            // itself op0 w + Taylor constants; the latter as S diag(dg/dk) (op0 | taylor)
            let dk: Vec<[Quat; 2]> = qs.iter().map(quat::rate_dk).collect();
            let gq: Vec<[[f64; 4]; 4]> = k0.iter().map(|k| quat::rate_dq(*k)).collect();
            let m = self.m;
            let tay: Vec<f64> = (0..n)
                .flat_map(|l| (0..m).map(move |jj| taylor(g.sigma[l], jj)))
                .collect();
            // P = [diag(dg_c/dk_a) (op0 | taylor)] for the 8 pairs (a, c), then S P by faer's
            // matrix product (runtime-dispatched SIMD)
            let op0 = &g.ops[0];
            let wb = n + m;
            let mut p = Mat::<f64>::zeros(n, 8 * wb);
            for a in 0..2 {
                for c in 0..4 {
                    let b = (4 * a + c) * wb;
                    for pp in 0..n {
                        let col = p.col_as_slice_mut(b + pp);
                        for (l, v) in col.iter_mut().enumerate() {
                            *v = dk[l][a][c] * op0[l * n + pp];
                        }
                    }
                    for jj in 0..m {
                        let col = p.col_as_slice_mut(b + n + jj);
                        for (l, v) in col.iter_mut().enumerate() {
                            *v = dk[l][a][c] * tay[l * m + jj];
                        }
                    }
                }
            }
            let mut sp = Mat::<f64>::zeros(n, 8 * wb);
            matmul(
                sp.as_mut(),
                Accum::Replace,
                MatRef::from_row_major_slice(s, n, n),
                p.as_ref(),
                1.0,
                Par::Seq,
            );
            let (q0i, ci) = (self.q0(), self.c(0, 0));
            for i in 0..n {
                let srow = &s[i * n..(i + 1) * n];
                for c in 0..4 {
                    let ri = 2 * n + 4 * i + c;
                    let row = &mut j[ri * nz..(ri + 1) * nz];
                    row[self.q(i, c)] += 1.0;
                    row[q0i + c] -= 1.0;
                    for (l, sil) in srow.iter().enumerate() {
                        let qo = 2 * n + 4 * l;
                        for (r, gv) in row[qo..qo + 4].iter_mut().zip(&gq[l][c]) {
                            *r -= sil * gv;
                        }
                    }
                    for a in 0..2 {
                        let b = (4 * a + c) * wb;
                        for pp in 0..n {
                            row[a * n + pp] -= sp[(i, b + pp)];
                        }
                        for jj in 0..m {
                            row[ci + 2 * jj + a] -= sp[(i, b + n + jj)];
                        }
                    }
                }
            }
        }
        // end conditions
        let mut ri = 6 * n;
        let locs = [self.local(z, At::Start), self.local(z, At::End)];
        let duals = jac.is_some().then(|| [locs[0].dual(), locs[1].dual()]);
        let values = [locs[0].dual_n::<0>(), locs[1].dual_n::<0>()];
        for cond in &self.conds {
            let at = if cond.at_end { At::End } else { At::Start };
            if let Kind::Point(p) = cond.kind {
                let base = if cond.at_end {
                    self.end_point(z)
                } else {
                    self.start_point(z)
                };
                for d in 0..3 {
                    r[ri + d] = base[d] - p[d];
                    if let Some(j) = jac.as_deref_mut() {
                        let row = &mut j[(ri + d) * nz..(ri + d + 1) * nz];
                        row[self.r0() + d] += 1.0;
                        if cond.at_end {
                            for (i, q) in qs.iter().enumerate() {
                                let fg = quat::frame_grad(q);
                                for c in 0..4 {
                                    row[self.q(i, c)] += g.weights[i] * fg[0][c][d];
                                }
                            }
                        }
                    }
                }
                ri += 3;
                continue;
            }
            let e = usize::from(cond.at_end);
            if let (Some(j), Some(duals)) = (jac.as_deref_mut(), &duals) {
                for d in self.cond_local(cond.kind, &duals[e]) {
                    r[ri] = d.v;
                    self.scatter(&mut j[ri * nz..(ri + 1) * nz], at, &d.g, 1.0);
                    ri += 1;
                }
            } else {
                for d in self.cond_local(cond.kind, &values[e]) {
                    r[ri] = d.v;
                    ri += 1;
                }
            }
        }
        // gauges: |q0|^2 = 1 and M2(0) . g = 0
        let norm = q0.iter().map(|v| v * v).sum::<f64>() - 1.0;
        r[ri] = norm;
        if let Some(j) = jac.as_deref_mut() {
            for c in 0..4 {
                j[ri * nz + self.q0() + c] = 2.0 * q0[c];
            }
        }
        ri += 1;
        if let (Some(j), Some(duals)) = (jac.as_deref_mut(), &duals) {
            let gauge = dotc(&duals[0].fr[2], self.gauge);
            r[ri] = gauge.v;
            self.scatter(&mut j[ri * nz..(ri + 1) * nz], At::Start, &gauge.g, 1.0);
        } else {
            r[ri] = dotc(&values[0].fr[2], self.gauge).v;
        }
        ri += 1;
        if let Some(ax) = self.axis {
            // (r(1/2) - center) . n2 = 0, r(1/2) = r0 + sum_i v_i T_i
            let n2 = perpendiculars(ax.axis)[1];
            let v_mid = self.mid_weights();
            let mut v = (self.start_point(z) - ax.center).dot(n2);
            for (i, q) in qs.iter().enumerate() {
                let wt = v_mid[i];
                v += wt * quat::frame(q)[0].dot(n2);
                if let Some(j) = jac.as_deref_mut() {
                    let fg = quat::frame_grad(q);
                    for c in 0..4 {
                        j[ri * nz + self.q(i, c)] += wt * fg[0][c].dot(n2);
                    }
                }
            }
            r[ri] = v;
            if let Some(j) = jac {
                for d in 0..3 {
                    j[ri * nz + self.r0() + d] += n2[d];
                }
            }
            ri += 1;
        }
        debug_assert_eq!(ri, nr);
        r
    }

    /// The local rows of an end condition other than a point (tangent, force, moment,
    /// curvature derivative) from the end's local quantities.
    fn cond_local<const G: usize>(&self, kind: Kind, ld: &LocalD<G>) -> Vec<Dual<G>> {
        let [t, m1, m2] = &ld.fr;
        match kind {
            Kind::Point(_) => unreachable!("point conditions are not local"),
            Kind::Force(f) => (0..3).map(|i| ld.f[i] - Dual::<G>::c(f[i])).collect(),
            Kind::Tangent(tt) => {
                // the stereographic coordinates of T from -t: zero at T = t only (the two
                // rows e_j . T alone also vanish at T = -t, a reversed end)
                let w = (dotc(t, tt) + Dual::c(1.0)).recip() * 2.0;
                perpendiculars(tt).iter().map(|e| dotc(t, *e) * w).collect()
            }
            Kind::Moment(a) => {
                let (e, _, _) = moment_law(self.energy, self.mu, &ld.k);
                vec![e[0] - dotc(m2, a), e[1] + dotc(m1, a)]
            }
            Kind::Deriv(jd, v) => vec![ld.k[jd][0] - dotc(m1, v), ld.k[jd][1] - dotc(m2, v)],
        }
    }

    /// Weights `v_i` with `integral_0^(1/2) f dsigma = sum_i v_i f(sigma_i)` for the interpolant
    /// of nodal values: `v = C^T b`, `b_k = integral_0^(1/2) T_k(2 sigma - 1) dsigma`.
    pub(super) fn mid_weights(&self) -> Vec<f64> {
        let n = self.grid.n;
        // integral_{-1}^{0} T_k dt: T_(k+1)/(2(k+1)) - T_(k-1)/(2(k-1)), T_k(0) = cos(k pi/2)
        let at0 = |k: usize| match k % 4 {
            0 => 1.0,
            2 => -1.0,
            _ => 0.0,
        };
        let atm1 = |k: usize| if k.is_multiple_of(2) { 1.0 } else { -1.0 };
        let prim = |k: usize, f: &dyn Fn(usize) -> f64| match k {
            0 => f(1),
            1 => 0.25 * f(2),
            _ => f(k + 1) / (2.0 * (k + 1) as f64) - f(k - 1) / (2.0 * (k - 1) as f64),
        };
        let b: Vec<f64> = (0..n)
            .map(|k| 0.5 * (prim(k, &at0) - prim(k, &atm1)))
            .collect();
        let c = &self.grid.to_coeffs;
        (0..n)
            .map(|i| (0..n).map(|k| c[k * n + i] * b[k]).sum())
            .collect()
    }

    /// Row weights making each residual relative to the size of its terms.
    pub(super) fn row_scales(&self, z: &[f64]) -> Vec<f64> {
        let n = self.grid.n;
        let wmax = z[..2 * n].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let f = self.force(z).length();
        let mut out = vec![1.0 / (1.0 + wmax + f); 2 * n];
        out.extend(std::iter::repeat_n(1.0, 4 * n));
        let ends = [self.local(z, At::Start), self.local(z, At::End)];
        let size = |j: usize| {
            ends.iter()
                .map(|l| l.k[j][0].hypot(l.k[j][1]))
                .fold(0.0, f64::max)
        };
        for c in &self.conds {
            let (rows, w) = match c.kind {
                Kind::Point(_) | Kind::Tangent(_) => (c.kind.rows(), 1.0),
                Kind::Force(v) => (3, 1.0 / (1.0 + f + v.length())),
                Kind::Moment(a) => (2, 1.0 / (1.0 + size(2 * self.n) + a.length())),
                Kind::Deriv(j, v) => (2, 1.0 / (1.0 + size(j) + v.length())),
            };
            out.extend(std::iter::repeat_n(w, rows));
        }
        out.extend(std::iter::repeat_n(
            1.0,
            2 + usize::from(self.axis.is_some()),
        ));
        out
    }

    /// The current values of the conditions' quantities (same kinds as `conds`), as met by `z`.
    pub(super) fn measure(&self, z: &[f64]) -> Vec<Cond> {
        let locs = [self.local(z, At::Start), self.local(z, At::End)];
        self.conds
            .iter()
            .map(|c| {
                let l = &locs[usize::from(c.at_end)];
                let [t, m1, m2] = quat::frame(&l.q);
                let kind = match c.kind {
                    Kind::Point(_) => Kind::Point(if c.at_end {
                        self.end_point(z)
                    } else {
                        self.start_point(z)
                    }),
                    Kind::Force(_) => Kind::Force(self.force(z)),
                    Kind::Tangent(_) => Kind::Tangent(t),
                    Kind::Moment(_) => {
                        let m = moment(self.energy, self.mu, &l.dual());
                        Kind::Moment(DVec3::new(m[0].v, m[1].v, m[2].v))
                    }
                    Kind::Deriv(j, _) => Kind::Deriv(j, m1 * l.k[j][0] + m2 * l.k[j][1]),
                };
                Cond { kind, ..*c }
            })
            .collect()
    }
}
