//! One span between consecutive pins, by Chebyshev collocation in integral form, and its
//! linearisation condensed to the span's parameters.
//!
//! Scaled (`beta = 1`), in `sigma = s / L in [0, 1]`, the span's parameters are
//! `p = (lambda^(0..d-1)(0), fx, fy, L)` with `d = 2n + 2`, and the unknown is
//! `w = lambda^(d)` at the `N` points of the [`Grid`]. With `u = L sigma`
//!
//! ```text
//! lambda^(k)(sigma) = sum_{m < d-k} lambda^(k+m)(0) u^m / m! + L^(d-k) (J^(d-k) w)(sigma),
//! w_i = G(lambda_i),   G = (-1)^n (fx sin lambda - fy cos lambda)
//! ```
//!
//! (SPEC §3: `M = (-1)^n beta kappa^(2n)` and `M' = Fx sin lambda - Fy cos lambda`), and the
//! end position `r(1) = r(0) + L sum_i W_i (cos, sin) lambda_i` by the Clenshaw-Curtis weights
//! `W` (the integral of the interpolant of the tangent). Newton on the whole spline takes the
//! collocation rows `R = w - G(lambda)` with the pin conditions; the collocation block
//! `A = dR/dw = I - diag(G'(lambda)) L^d S_d` of each span is eliminated first:
//! `dw = -A^(-1) (R + B dp)`, `B = dR/dp`, so the end values `E(w, p)` enter the pin
//! conditions as the condensed `E - E_w A^(-1) R + (E_p - E_w A^(-1) B) dp` ([`linearise`]),
//! exactly the Newton step of the full system.

use super::colloc::Grid;
use super::linear::dense_solve;

/// Largest state: `2 + (2 MAX_ORDER + 2) + 1`.
pub(crate) const MAX_STATE: usize = 2 + 2 * crate::MAX_ORDER + 2 + 1;
/// Largest number of parameters of a span: `(2 MAX_ORDER + 2) + 3`.
pub(crate) const MAX_PARAMS: usize = 2 * crate::MAX_ORDER + 2 + 3;
/// Storage for the end state and its sensitivities to the parameters (`state` values each).
pub(crate) const MAX_AUG: usize = MAX_STATE * (1 + MAX_PARAMS);
/// Largest `d`.
const MAX_D: usize = 2 * crate::MAX_ORDER + 2;

/// The dimensions of a span's equations at order `n`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Dims {
    /// The energy order.
    pub n: usize,
    /// Angle derivatives carried: `d = 2n + 2` (`lambda^(0..d-1)`).
    pub d: usize,
}

impl Dims {
    pub fn new(n: usize) -> Dims {
        Dims { n, d: 2 * n + 2 }
    }
    /// End state size `d + 3` (`x, y, lambda^(0..d-1)` and a spare slot).
    pub fn state(&self) -> usize {
        self.d + 3
    }
    /// Parameters per span `d + 3`.
    pub fn params(&self) -> usize {
        self.d + 3
    }
    pub fn sign(&self) -> f64 {
        crate::energy::sign(self.n)
    }
}

/// A span's parameters: start derivatives `lam[0..d]`, force `f`, length `l`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SpanParams {
    pub lam: [f64; MAX_D],
    pub f: [f64; 2],
    pub l: f64,
}

/// `1 / m!` for `m <= 2 MAX_ORDER + 3`.
const INV_FACT: [f64; MAX_D + 2] = {
    let mut t = [1.0; MAX_D + 2];
    let mut m = 1;
    while m < MAX_D + 2 {
        t[m] = t[m - 1] / m as f64;
        m += 1;
    }
    t
};

/// `1 / m!` (`m <= 2 MAX_ORDER + 3`).
pub(crate) fn inv_fact(m: usize) -> f64 {
    INV_FACT[m]
}

impl SpanParams {
    /// The Taylor part of `lambda^(k)` at `sigma` and its derivative with respect to `L`:
    /// `sum_{m < d-k} lam[k+m] (L sigma)^m / m!`.
    pub fn taylor(&self, d: usize, k: usize, sigma: f64) -> (f64, f64) {
        let u = self.l * sigma;
        let (mut v, mut dv) = (0.0, 0.0);
        for m in (0..d - k).rev() {
            // Horner in u for the value, and for d/du = sum_{m>=1} lam[k+m] u^(m-1)/(m-1)!
            v = v * u + self.lam[k + m] * inv_fact(m);
            if m >= 1 {
                dv = dv * u + self.lam[k + m] * inv_fact(m - 1);
            }
        }
        (v, dv * sigma)
    }

    /// `G(lambda) = (-1)^n (fx sin lambda - fy cos lambda)` and `dG / dlambda` from `sin`, `cos`.
    pub fn g(&self, dims: Dims, sn: f64, cs: f64) -> (f64, f64) {
        let sg = dims.sign();
        (
            sg * (self.f[0] * sn - self.f[1] * cs),
            sg * (self.f[0] * cs + self.f[1] * sn),
        )
    }
}

/// A span evaluated on its grid: the values at the points, the collocation residual and the
/// end values `E = (x, y, lambda^(0..d-1))(sigma = 1)`.
#[derive(Clone, Debug, Default)]
pub(crate) struct Eval {
    /// `lambda_i`.
    pub lam: Vec<f64>,
    pub sn: Vec<f64>,
    pub cs: Vec<f64>,
    /// `(S_d w)_i`.
    pub sw: Vec<f64>,
    /// `R_i = w_i - G(lambda_i)`.
    pub res: Vec<f64>,
    /// End values (the first `d + 2` entries).
    pub end: [f64; MAX_STATE],
}

impl AsRef<[f64]> for Eval {
    fn as_ref(&self) -> &[f64] {
        &self.end
    }
}

/// `sin` and `cos` of every entry of `x`, four lanes at a time.
pub(crate) fn sin_cos(x: &[f64], sn: &mut [f64], cs: &mut [f64]) {
    let (xs, xt) = x.as_chunks::<4>();
    let (ss, st) = sn.as_chunks_mut::<4>();
    let (cc, ct) = cs.as_chunks_mut::<4>();
    for ((v, s), c) in xs.iter().zip(ss.iter_mut()).zip(cc.iter_mut()) {
        let (vs, vc) = wide::f64x4::from(*v).sin_cos();
        *s = vs.to_array();
        *c = vc.to_array();
    }
    if !xt.is_empty() {
        let mut a = [0.0; 4];
        a[..xt.len()].copy_from_slice(xt);
        let (vs, vc) = wide::f64x4::from(a).sin_cos();
        st.copy_from_slice(&vs.to_array()[..xt.len()]);
        ct.copy_from_slice(&vc.to_array()[..xt.len()]);
    }
}

/// Evaluates the span with parameters `p` and collocation values `w` from the start `r0`.
pub(crate) fn eval(
    dims: Dims,
    grid: &Grid,
    p: &SpanParams,
    w: &[f64],
    r0: [f64; 2],
    ev: &mut Eval,
) {
    match dims.d {
        2 => eval_d::<2>(dims, grid, p, w, r0, ev),
        4 => eval_d::<4>(dims, grid, p, w, r0, ev),
        6 => eval_d::<6>(dims, grid, p, w, r0, ev),
        8 => eval_d::<8>(dims, grid, p, w, r0, ev),
        10 => eval_d::<10>(dims, grid, p, w, r0, ev),
        d => unreachable!("d = {d} beyond MAX_ORDER"),
    }
}

/// [`eval`] for `d = D` (loops of known length).
fn eval_d<const D: usize>(
    dims: Dims,
    grid: &Grid,
    p: &SpanParams,
    w: &[f64],
    r0: [f64; 2],
    ev: &mut Eval,
) {
    let n = grid.n;
    let s = grid.int(D);
    let ld = p.l.powi(D as i32);
    for v in [&mut ev.lam, &mut ev.sn, &mut ev.cs, &mut ev.sw, &mut ev.res] {
        v.resize(n, 0.0);
    }
    for (i, row) in s.chunks_exact(n).enumerate() {
        let sw: f64 = row.iter().zip(w).map(|(a, b)| a * b).sum();
        ev.lam[i] = p.taylor(D, 0, grid.sigma[i]).0 + ld * sw;
        ev.sw[i] = sw;
    }
    sin_cos(&ev.lam, &mut ev.sn, &mut ev.cs);
    let (mut x, mut y) = (0.0, 0.0);
    for (i, (r, wi)) in ev.res.iter_mut().zip(w).enumerate() {
        let (sn, cs) = (ev.sn[i], ev.cs[i]);
        *r = wi - p.g(dims, sn, cs).0;
        x += grid.weights[i] * cs;
        y += grid.weights[i] * sn;
    }
    ev.end = [0.0; MAX_STATE];
    ev.end[0] = r0[0] + p.l * x;
    ev.end[1] = r0[1] + p.l * y;
    for k in 0..D {
        let e = &grid.int(D - k)[(n - 1) * n..];
        let ew: f64 = e.iter().zip(w).map(|(a, b)| a * b).sum();
        ev.end[2 + k] = p.taylor(D, k, 1.0).0 + p.l.powi((D - k) as i32) * ew;
    }
}

/// Buffers of [`linearise`].
#[derive(Clone, Debug, Default)]
pub(crate) struct SpanWork {
    a: Vec<f64>,
    /// `A^(-1) [R | B]`, row-major (`N` rows of `1 + params`).
    pub x: Vec<f64>,
    /// `E_w` (row-major, `d + 2` rows of `N`).
    ew: Vec<f64>,
    /// `(L sigma_i)^m / m!` (row-major, `N` rows of `d`).
    pow: Vec<f64>,
    /// `d lambda_i / d L`.
    dl: Vec<f64>,
}

/// The condensed linearisation of the span at `(p, w)` (evaluated in `ev`): writes the
/// condensed end values `E - E_w A^(-1) R` with their sensitivities `E_p - E_w A^(-1) B` to
/// `out` in the [`MAX_AUG`] layout (value `c` at `c`, sensitivity to `p_q` at
/// `state (q + 1) + c`), leaving `A^(-1) [R | B]` in `work.x` for [`step_w`]. `false` if `A`
/// is singular.
pub(crate) fn linearise(
    dims: Dims,
    grid: &Grid,
    p: &SpanParams,
    w: &[f64],
    ev: &Eval,
    work: &mut SpanWork,
    out: &mut [f64; MAX_AUG],
) -> bool {
    // `NC = 1 + params = d + 4` columns `[R | B]`
    match dims.d {
        2 => linearise_d::<2, 6>(dims, grid, p, w, ev, work, out),
        4 => linearise_d::<4, 8>(dims, grid, p, w, ev, work, out),
        6 => linearise_d::<6, 10>(dims, grid, p, w, ev, work, out),
        8 => linearise_d::<8, 12>(dims, grid, p, w, ev, work, out),
        10 => linearise_d::<10, 14>(dims, grid, p, w, ev, work, out),
        d => unreachable!("d = {d} beyond MAX_ORDER"),
    }
}

/// [`linearise`] for `d = D`, `NC = D + 4` (loops of known length).
fn linearise_d<const D: usize, const NC: usize>(
    dims: Dims,
    grid: &Grid,
    p: &SpanParams,
    w: &[f64],
    ev: &Eval,
    work: &mut SpanWork,
    out: &mut [f64; MAX_AUG],
) -> bool {
    debug_assert_eq!(NC, 1 + dims.params());
    let (n, ns) = (grid.n, dims.state());
    let s = grid.int(D);
    let l = p.l;
    let ld = l.powi(D as i32);
    let dld = D as f64 * l.powi(D as i32 - 1);
    let sg = dims.sign();
    // A = I - diag(G') L^d S_d and the right-hand sides [R | B]
    work.a.resize(n * n, 0.0);
    work.x.resize(n * NC, 0.0);
    work.pow.resize(n * D, 0.0);
    work.dl.resize(n, 0.0);
    let (x, _) = work.x.as_chunks_mut::<NC>();
    let (pow, _) = work.pow.as_chunks_mut::<D>();
    for i in 0..n {
        let gp = p.g(dims, ev.sn[i], ev.cs[i]).1;
        let row = &mut work.a[i * n..i * n + n];
        for (a, sv) in row.iter_mut().zip(&s[i * n..i * n + n]) {
            *a = -gp * ld * sv;
        }
        row[i] += 1.0;
        let sig = grid.sigma[i];
        let xr = &mut x[i];
        xr[0] = ev.res[i];
        let u = l * sig;
        let mut um = 1.0;
        for m in 0..D {
            let t = um * INV_FACT[m];
            pow[i][m] = t;
            xr[1 + m] = -gp * t;
            um *= u;
        }
        xr[1 + D] = -sg * ev.sn[i];
        xr[2 + D] = sg * ev.cs[i];
        let dl = p.taylor(D, 0, sig).1 + dld * ev.sw[i];
        work.dl[i] = dl;
        xr[3 + D] = -gp * dl;
    }
    if !dense_solve(&mut work.a, n, x) {
        return false;
    }
    // E_p and E_w
    out[..ns * NC].fill(0.0);
    out[..D + 2].copy_from_slice(&ev.end[..D + 2]);
    work.ew.resize((D + 2) * n, 0.0);
    let ew = &mut work.ew;
    ew[..2 * n].fill(0.0);
    // positions: x(1) = x0 + L sum W_i cos(lambda_i), dlambda_i/dw_j = L^d S_d[i, j]
    let (mut sx, mut sy) = (0.0, 0.0);
    let (ewx, rest) = ew.split_at_mut(n);
    let ewy = &mut rest[..n];
    for i in 0..n {
        let (wsn, wcs) = (grid.weights[i] * ev.sn[i], grid.weights[i] * ev.cs[i]);
        sx += wcs;
        sy += wsn;
        let (ax, ay) = (l * ld * wsn, l * ld * wcs);
        for ((ex, ey), sv) in ewx.iter_mut().zip(ewy.iter_mut()).zip(&s[i * n..i * n + n]) {
            *ex -= ax * sv;
            *ey += ay * sv;
        }
        for m in 0..D {
            let t = pow[i][m];
            out[ns * (1 + m)] -= l * wsn * t;
            out[ns * (1 + m) + 1] += l * wcs * t;
        }
        out[ns * (1 + D + 2)] -= l * wsn * work.dl[i];
        out[ns * (1 + D + 2) + 1] += l * wcs * work.dl[i];
    }
    out[ns * (1 + D + 2)] += sx;
    out[ns * (1 + D + 2) + 1] += sy;
    for k in 0..D {
        let e = &grid.int(D - k)[(n - 1) * n..];
        let lk = l.powi((D - k) as i32);
        let ewv: f64 = e.iter().zip(w).map(|(a, b)| a * b).sum();
        for (v, ej) in ew[(2 + k) * n..(3 + k) * n].iter_mut().zip(e) {
            *v = lk * ej;
        }
        for m in 0..D - k {
            out[ns * (1 + k + m) + 2 + k] += l.powi(m as i32) * inv_fact(m);
        }
        out[ns * (1 + D + 2) + 2 + k] +=
            p.taylor(D, k, 1.0).1 + (D - k) as f64 * l.powi((D - k) as i32 - 1) * ewv;
    }
    // condense: out -= E_w X
    for (c, row) in ew.chunks_exact(n).enumerate() {
        let mut acc = [0.0; NC];
        for (e, xr) in row.iter().zip(x.iter()) {
            for (a, v) in acc.iter_mut().zip(xr) {
                *a += e * v;
            }
        }
        for (q, a) in acc.iter().enumerate() {
            out[ns * q + c] -= a;
        }
    }
    true
}

/// The collocation update `dw = -A^(-1) (R + B dp)` after [`linearise`].
pub(crate) fn step_w(np: usize, work: &SpanWork, dp: &[f64], dw: &mut [f64]) {
    for (d, xr) in dw.iter_mut().zip(work.x.chunks_exact(1 + np)) {
        *d = -(xr[0] + xr[1..].iter().zip(dp).map(|(a, b)| a * b).sum::<f64>());
    }
}

/// The conserved `H / beta` (scaled) from the start derivatives and force, with its gradient
/// with respect to `(lambda^(0..d-1), fx, fy)`:
/// `H = sum_{k=1}^{n+1} (-1)^(n+1-k) lambda^(2n+2-k) lambda^(k) - (lambda^(n+1))^2 / 2 + F.T`,
/// given `(sin, cos)` of the start angle `lambda(0)` (for `T`).
pub(crate) fn hamiltonian(
    dims: Dims,
    p: &SpanParams,
    (sn, cs): (f64, f64),
) -> (f64, [f64; MAX_PARAMS]) {
    let n = dims.n;
    let lam = &p.lam;
    let mut h = 0.0;
    let mut g = [0.0; MAX_PARAMS];
    for k in 1..=n + 1 {
        let s = if (n + 1 - k).is_multiple_of(2) {
            1.0
        } else {
            -1.0
        };
        let j = 2 * n + 2 - k;
        h += s * lam[j] * lam[k];
        g[j] += s * lam[k];
        g[k] += s * lam[j];
    }
    h -= 0.5 * lam[n + 1] * lam[n + 1];
    g[n + 1] -= lam[n + 1];
    h += p.f[0] * cs + p.f[1] * sn;
    g[0] += -p.f[0] * sn + p.f[1] * cs;
    g[dims.d] = cs;
    g[dims.d + 1] = sn;
    (h, g)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spline::shoot;

    /// Newton on the collocation rows alone (the span as an initial value problem).
    fn settle(dims: Dims, grid: &Grid, p: &SpanParams, r0: [f64; 2]) -> (Vec<f64>, Eval) {
        let n = grid.n;
        let mut w = vec![0.0; n];
        let mut ev = Eval::default();
        let mut work = SpanWork::default();
        let mut dw = vec![0.0; n];
        for _ in 0..30 {
            eval(dims, grid, p, &w, r0, &mut ev);
            if ev.res.iter().all(|r| r.abs() < 1e-15) {
                break;
            }
            assert!(linearise(
                dims,
                grid,
                p,
                &w,
                &ev,
                &mut work,
                &mut [0.0; MAX_AUG]
            ));
            step_w(dims.params(), &work, &[0.0; MAX_PARAMS], &mut dw);
            for (a, b) in w.iter_mut().zip(&dw) {
                *a += b;
            }
        }
        eval(dims, grid, p, &w, r0, &mut ev);
        (w, ev)
    }

    fn params(d: usize) -> SpanParams {
        let mut lam = [0.0; MAX_D];
        for (k, v) in lam.iter_mut().enumerate().take(d) {
            *v = 0.4 * (1.3 * k as f64 + 0.2).cos();
        }
        SpanParams {
            lam,
            f: [0.7, -1.1],
            l: 1.3,
        }
    }

    #[test]
    #[allow(clippy::needless_range_loop)]
    fn agrees_with_shooting_and_condenses_to_the_total_derivative() {
        for n in 0..=2 {
            let dims = Dims::new(n);
            let grid = Grid::get(24, dims.d);
            let p = params(dims.d);
            let r0 = [0.3, -0.2];
            let (w, ev) = settle(dims, &grid, &p, r0);
            let shot = shoot::march(dims, &p, r0, 64, false);
            for c in 0..dims.d + 2 {
                assert!(
                    (ev.end[c] - shot[c]).abs() < 1e-12,
                    "n {n} c {c}: {} vs {}",
                    ev.end[c],
                    shot[c]
                );
            }
            let mut work = SpanWork::default();
            let mut lin = [0.0; MAX_AUG];
            assert!(linearise(dims, &grid, &p, &w, &ev, &mut work, &mut lin));
            let ns = dims.state();
            for q in 0..dims.params() {
                let h = 1e-6;
                let mut pp = p;
                let mut pm = p;
                match q {
                    q if q < dims.d => {
                        pp.lam[q] += h;
                        pm.lam[q] -= h;
                    }
                    q if q < dims.d + 2 => {
                        pp.f[q - dims.d] += h;
                        pm.f[q - dims.d] -= h;
                    }
                    _ => {
                        pp.l += h;
                        pm.l -= h;
                    }
                }
                let (ep, em) = (
                    settle(dims, &grid, &pp, r0).1,
                    settle(dims, &grid, &pm, r0).1,
                );
                for c in 0..dims.d + 2 {
                    let fd = (ep.end[c] - em.end[c]) / (2.0 * h);
                    let an = lin[ns * (q + 1) + c];
                    assert!(
                        (fd - an).abs() < 1e-7 * (1.0 + an.abs()),
                        "n {n} q {q} c {c}: fd {fd} vs {an}"
                    );
                }
            }
        }
    }
}
