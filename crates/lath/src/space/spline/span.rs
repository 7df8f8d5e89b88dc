//! One span between consecutive pins: the spatial equilibrium in the natural frame marched in
//! `sigma = s / L`, with its derivatives with respect to the span's parameters.
//!
//! Scaled (`beta = 1`), with `s_n = (-1)^n` and `k^(j)` the natural curvature derivatives:
//!
//! ```text
//! X' = L T,  T' = L (k1 M1 + k2 M2),  M1' = -L k1 T,  M2' = -L k2 T,
//! k^(j)' = L k^(j+1)  (j < 2n),
//! k1^(2n)' = L s_n (-F.M1 - k2 M.T),   k2^(2n)' = -L s_n (F.M2 - k1 M.T),
//! M.T = -s_n W_n,  W_n = sum_{j<2n} (-1)^j k1^(j) k2^(2n-1-j),   e' = L |k^(n)|^2 / 2.
//! ```
//!
//! The last pair is `M' = -T x F` for the perpendicular moment `M.M2 = s_n k1^(2n)`,
//! `M.M1 = -s_n k2^(2n)` (docs/mathematics.md §4, [`crate::space::march`]); the tangential moment
//! is the one of zero torque, `C = M.T + s_n W_n = mu = 0` (docs/mathematics.md §4: a pure energy
//! minimisation carries no torque), so the force and the curvature derivatives up to `2n` determine
//! the span.
//!
//! Parameters `p = (omega, k^(0..2n)(0), F, L)`, `4n + 9` of them: `omega` rotates the span's
//! reference start frame (`R(omega)`, Rodrigues); the derivatives are taken for a small
//! rotation applied after `R(omega)` (exact at `omega = 0`, where the solver evaluates them).
//! Fixed steps of the 8th order Dormand-Prince method ([`crate::numerics::rk`]); the derivatives by
//! dual numbers carried through the same steps (forward sensitivities).

use crate::energy::sign;
use crate::numerics::dual::{constant, cross, dot, Dual, Scalar, V3};
use crate::numerics::rk::{A, B, STAGES};
use crate::space::DVec3;
use crate::MAX_ORDER;

/// Largest state: `15 + 4 MAX_ORDER`.
pub(crate) const MAX_NS: usize = 15 + 4 * MAX_ORDER;
/// Largest number of span parameters: `9 + 4 MAX_ORDER`.
pub(crate) const MAX_P: usize = 9 + 4 * MAX_ORDER;
/// First state index of `k^(0)`.
pub(crate) const KS: usize = 12;

/// Sizes at order `n`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Dims {
    pub n: usize,
}

impl Dims {
    /// Curvature derivatives carried: `k^(0..=2n)`.
    pub fn nk(&self) -> usize {
        2 * self.n + 1
    }
    pub fn state(&self) -> usize {
        15 + 4 * self.n
    }
    pub fn energy(&self) -> usize {
        14 + 4 * self.n
    }
    pub fn params(&self) -> usize {
        9 + 4 * self.n
    }
    /// Parameter index of `k^(j)_a`.
    pub fn pk(&self, j: usize, a: usize) -> usize {
        3 + 2 * j + a
    }
    /// Parameter index of the force.
    pub fn pf(&self) -> usize {
        5 + 4 * self.n
    }
    /// Parameter index of the length.
    pub fn pl(&self) -> usize {
        8 + 4 * self.n
    }
}

/// A span's parameters (scaled).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SpanParams {
    /// Reference start frame `T, M1, M2`.
    pub frame: [DVec3; 3],
    /// Rotation applied to the reference frame.
    pub omega: DVec3,
    /// `k^(j)(0)`, `j <= 2n`.
    pub k: [[f64; 2]; 2 * MAX_ORDER + 1],
    /// The force.
    pub f: DVec3,
    /// The length.
    pub l: f64,
}

/// `R(w) v` (Rodrigues).
pub(crate) fn rotate(w: DVec3, v: DVec3) -> DVec3 {
    let th = w.length();
    if th < 1e-300 {
        return v;
    }
    let a = w / th;
    let (s, c) = th.sin_cos();
    v * c + a.cross(v) * s + a * (a.dot(v) * (1.0 - c))
}

impl SpanParams {
    /// The start frame `R(omega) [T, M1, M2]`.
    pub fn start_frame(&self) -> [DVec3; 3] {
        self.frame.map(|v| rotate(self.omega, v))
    }

    /// The start frame with its orientation re-based: `omega` folded into the reference.
    pub fn folded(&self) -> SpanParams {
        let f = self.start_frame();
        // keep the reference orthonormal
        let t = f[0].normalize();
        let m1 = (f[1] - t * f[1].dot(t)).normalize();
        SpanParams {
            frame: [t, m1, t.cross(m1)],
            omega: DVec3::ZERO,
            ..*self
        }
    }
}

/// `M.T` of zero torque: `-s_n W_n` from `y`'s curvature derivatives.
pub(crate) fn axial_moment<S: Scalar>(n: usize, y: &[S]) -> S {
    let mut w = S::c(0.0);
    for j in 0..2 * n {
        let t = y[KS + 2 * j] * y[KS + 2 * (2 * n - 1 - j) + 1];
        w = if j % 2 == 0 { w + t } else { w - t };
    }
    w.s(-sign(n))
}

/// `k^(2n)'` (per unit `s`, scaled) from the state and the force.
pub(crate) fn top_rate<S: Scalar>(n: usize, y: &[S], f: &V3<S>) -> [S; 2] {
    let sn = sign(n);
    let mt = axial_moment(n, y);
    let m1 = [y[6], y[7], y[8]];
    let m2 = [y[9], y[10], y[11]];
    let (k1, k2) = (y[KS], y[KS + 1]);
    [
        (-dot(f, &m1) - k2 * mt).s(sn),
        (dot(f, &m2) - k1 * mt).s(-sn),
    ]
}

fn rhs<S: Scalar>(dims: Dims, y: &[S; MAX_NS], f: &V3<S>, l: S) -> [S; MAX_NS] {
    let n = dims.n;
    let z = S::c(0.0);
    let mut o = [z; MAX_NS];
    let (k1, k2) = (y[KS], y[KS + 1]);
    for c in 0..3 {
        o[c] = l * y[3 + c];
        o[3 + c] = l * (k1 * y[6 + c] + k2 * y[9 + c]);
        o[6 + c] = -(l * k1 * y[3 + c]);
        o[9 + c] = -(l * k2 * y[3 + c]);
    }
    for j in 0..2 * n {
        o[KS + 2 * j] = l * y[KS + 2 * j + 2];
        o[KS + 2 * j + 1] = l * y[KS + 2 * j + 3];
    }
    let g = top_rate(n, y, f);
    o[KS + 4 * n] = l * g[0];
    o[KS + 4 * n + 1] = l * g[1];
    let (a, b) = (y[KS + 2 * n], y[KS + 2 * n + 1]);
    o[dims.energy()] = l * (a * a + b * b).s(0.5);
    o
}

fn step<S: Scalar>(dims: Dims, y: &mut [S; MAX_NS], f: &V3<S>, l: S, h: f64) {
    let ns = dims.state();
    let z = S::c(0.0);
    let mut k = [[z; MAX_NS]; STAGES];
    for i in 0..STAGES {
        let mut yi = *y;
        for (j, kj) in k.iter().enumerate().take(i) {
            let a = A[i][j];
            if a != 0.0 {
                for c in 0..ns {
                    yi[c] = yi[c] + kj[c].s(h * a);
                }
            }
        }
        k[i] = rhs(dims, &yi, f, l);
    }
    for (j, kj) in k.iter().enumerate() {
        let b = B[j];
        if b != 0.0 {
            for c in 0..ns {
                y[c] = y[c] + kj[c].s(h * b);
            }
        }
    }
}

/// The start state at `r0` as scalars, the force and the length; `var(value, param)` makes
/// the scalar of a parameter.
pub(crate) fn start<S: Scalar>(
    dims: Dims,
    p: &SpanParams,
    r0: DVec3,
    var: impl Fn(f64, usize) -> S,
) -> ([S; MAX_NS], V3<S>, S) {
    let z = S::c(0.0);
    let mut y = [z; MAX_NS];
    let fr = p.start_frame();
    let r0 = constant::<S>(r0);
    y[..3].copy_from_slice(&r0);
    // d/domega_q (R v) = e_q x v for the rotation applied after R(omega)
    let w: V3<S> = [var(0.0, 0), var(0.0, 1), var(0.0, 2)];
    for (b, v) in fr.iter().enumerate() {
        let vv = constant::<S>(*v);
        let dv = cross(&w, &vv);
        for c in 0..3 {
            y[3 + 3 * b + c] = vv[c] + dv[c];
        }
    }
    for j in 0..dims.nk() {
        for a in 0..2 {
            y[KS + 2 * j + a] = var(p.k[j][a], dims.pk(j, a));
        }
    }
    let pf = dims.pf();
    let f = [var(p.f.x, pf), var(p.f.y, pf + 1), var(p.f.z, pf + 2)];
    (y, f, var(p.l, dims.pl()))
}

/// The end state (values) after `steps` equal steps from `r0`.
pub(crate) fn march(dims: Dims, p: &SpanParams, r0: DVec3, steps: usize) -> [f64; MAX_NS] {
    let (mut y, f, l) = start::<f64>(dims, p, r0, |v, _| v);
    let h = 1.0 / steps as f64;
    for _ in 0..steps {
        step(dims, &mut y, &f, l, h);
    }
    y
}

/// The states at `sigma = i / steps`, `i = 0..=steps`.
pub(crate) fn nodes(dims: Dims, p: &SpanParams, r0: DVec3, steps: usize) -> Vec<[f64; MAX_NS]> {
    let (mut y, f, l) = start::<f64>(dims, p, r0, |v, _| v);
    let h = 1.0 / steps as f64;
    let mut out = vec![y];
    for _ in 0..steps {
        step(dims, &mut y, &f, l, h);
        out.push(y);
    }
    out
}

/// The state a step of size `h` (in `sigma`) after `y`.
pub(crate) fn advance(dims: Dims, p: &SpanParams, y: &[f64; MAX_NS], h: f64) -> [f64; MAX_NS] {
    let mut y = *y;
    if h > 0.0 {
        let f = [p.f.x, p.f.y, p.f.z];
        step(dims, &mut y, &f, p.l, h);
    }
    y
}

/// Values and derivatives: `out.1[c][q] = d y_c / d p_q` at the span's end.
pub(crate) type Sens = ([f64; MAX_NS], [[f64; MAX_P]; MAX_NS]);

fn march_d<const G: usize>(dims: Dims, p: &SpanParams, r0: DVec3, steps: usize) -> Sens {
    let (mut y, f, l) = start::<Dual<G>>(dims, p, r0, Dual::var);
    let h = 1.0 / steps as f64;
    for _ in 0..steps {
        step(dims, &mut y, &f, l, h);
    }
    let mut val = [0.0; MAX_NS];
    let mut jac = [[0.0; MAX_P]; MAX_NS];
    for c in 0..dims.state() {
        val[c] = y[c].v;
        jac[c][..G].copy_from_slice(&y[c].g);
    }
    (val, jac)
}

/// The end state with its derivatives with respect to the span's parameters.
pub(crate) fn march_sens(dims: Dims, p: &SpanParams, r0: DVec3, steps: usize) -> Sens {
    match dims.n {
        0 => march_d::<9>(dims, p, r0, steps),
        1 => march_d::<13>(dims, p, r0, steps),
        2 => march_d::<17>(dims, p, r0, steps),
        3 => march_d::<21>(dims, p, r0, steps),
        _ => march_d::<25>(dims, p, r0, steps),
    }
}
