//! One span between consecutive pins, by Chebyshev collocation in integral form, and its
//! linearisation condensed to the span's parameters.
//!
//! Scaled (`beta = 1`), in `sigma = s / L in [0, 1]`, the span's parameters are
//! `p = (lambda^(0..d-1)(0), fx, fy, L)` with `d = 2n + 2`, and the unknown is
//! `w = lambda^(d)` at the `N` points of the [`SpanGrid`]. With `u = L sigma`
//!
//! ```text
//! lambda^(k)(sigma) = sum_{m < d-k} lambda^(k+m)(0) u^m / m! + L^(d-k) (J^(d-k) w)(sigma),
//! w_i = G(lambda_i),   G = (-1)^n (fx sin lambda - fy cos lambda)
//! ```
//!
//! (docs/mathematics.md §4: `M = (-1)^n beta kappa^(2n)` and `M' = Fx sin lambda - Fy cos lambda`),
//! and the end position `r(1) = r(0) + L sum_i W_i (cos, sin) lambda_i` by the Clenshaw-Curtis
//! weights `W` (the integral of the interpolant of the tangent). Newton on the whole spline takes
//! the collocation rows `R = w - G(lambda)` with the pin conditions; the collocation block
//! `A = dR/dw = I - diag(G'(lambda)) L^d S_d` of each span is eliminated first:
//! `dw = -A^(-1) (R + B dp)`, `B = dR/dp`, so the end values `E(w, p)` enter the pin
//! conditions as the condensed `E - E_w A^(-1) R + (E_p - E_w A^(-1) B) dp` ([`linearise`]),
//! exactly the Newton step of the full system.
//!
//! Kernels: [`eval`] and [`linearise`] dispatch on `d` and, for the grids the solver visits
//! (`min_nodes = 6`, then half more each time but at least 12: `N = 6, 12, 18, 27`; `eval`
//! up to 18), on `N`, to code on fixed-size arrays (known loop lengths, no bounds checks, the
//! row updates of the elimination in SSE2 blocks);
//! other `N` take the generic kernels (`eval_generic`, `linearise_generic`). Both do the same
//! floating-point operations in the same order, so they agree bit for bit (tested).

use crate::numerics::colloc::SpanGrid;
use crate::numerics::dense::{dense_solve, solve_blocks};
use wide::f64x4;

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
    grid: &SpanGrid,
    p: &SpanParams,
    w: &[f64],
    r0: [f64; 2],
    ev: &mut Eval,
) {
    match dims.d {
        2 => eval_n::<2>(dims, grid, p, w, r0, ev),
        4 => eval_n::<4>(dims, grid, p, w, r0, ev),
        6 => eval_n::<6>(dims, grid, p, w, r0, ev),
        8 => eval_n::<8>(dims, grid, p, w, r0, ev),
        10 => eval_n::<10>(dims, grid, p, w, r0, ev),
        d => unreachable!("d = {d} beyond MAX_ORDER"),
    }
}

/// [`eval`] without the kernels specialised on `N` (the reference for tests and benches).
#[cfg(any(test, feature = "bench-internals"))]
pub(crate) fn eval_generic(
    dims: Dims,
    grid: &SpanGrid,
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

/// The first grids of the solver (`min_nodes = 6`, then `N = 12, 18`) get
/// kernels for fixed `N`; other `N` take the generic one (at `N = 27` the fixed kernel's `N`
/// row sums no longer fit the registers: measured no faster).
fn eval_n<const D: usize>(
    dims: Dims,
    grid: &SpanGrid,
    p: &SpanParams,
    w: &[f64],
    r0: [f64; 2],
    ev: &mut Eval,
) {
    match grid.n {
        6 => eval_nd::<D, 6>(dims, grid, p, w, r0, ev),
        12 => eval_nd::<D, 12>(dims, grid, p, w, r0, ev),
        18 => eval_nd::<D, 18>(dims, grid, p, w, r0, ev),
        _ => eval_d::<D>(dims, grid, p, w, r0, ev),
    }
}

/// The first `N` values of `v` as an array (`v` holds at least `N`: the grid's size).
fn arr<const N: usize>(v: &[f64]) -> &[f64; N] {
    v.first_chunk().expect("a vector of the grid's size")
}

/// [`arr`], mutable.
fn arr_mut<const N: usize>(v: &mut [f64]) -> &mut [f64; N] {
    v.first_chunk_mut().expect("a vector of the grid's size")
}

/// The first `R` rows of `M` of the row-major `v` as an array of rows.
fn mat<const R: usize, const M: usize>(v: &[f64]) -> &[[f64; M]; R] {
    v.as_chunks()
        .0
        .first_chunk()
        .expect("a matrix of the grid's size")
}

/// [`mat`], mutable.
fn mat_mut<const R: usize, const M: usize>(v: &mut [f64]) -> &mut [[f64; M]; R] {
    v.as_chunks_mut()
        .0
        .first_chunk_mut()
        .expect("a matrix of the grid's size")
}

/// [`eval_d`] for `N` points: the same operations in the same order on fixed-size arrays;
/// `S_d w` column by column from `S_d^T` (each row's sum in the same order, several rows at once).
fn eval_nd<const D: usize, const N: usize>(
    dims: Dims,
    grid: &SpanGrid,
    p: &SpanParams,
    w: &[f64],
    r0: [f64; 2],
    ev: &mut Eval,
) {
    debug_assert_eq!((grid.n, grid.ints.len()), (N, D));
    // S_d column by column
    let st: &[[f64; N]; N] = mat(grid.int_d_t());
    let w: &[f64; N] = arr(w);
    let (sigma, weights): (&[f64; N], &[f64; N]) = (arr(&grid.sigma), arr(&grid.weights));
    let ld = p.l.powi(D as i32);
    for v in [&mut ev.lam, &mut ev.sn, &mut ev.cs, &mut ev.sw, &mut ev.res] {
        v.resize(N, 0.0);
    }
    // -0.0: the start of `Iterator::sum` for f64
    let mut sw = [-0.0f64; N];
    for (col, wj) in st.iter().zip(w) {
        for (a, sv) in sw.iter_mut().zip(col) {
            *a += sv * wj;
        }
    }
    {
        let lam: &mut [f64; N] = arr_mut(&mut ev.lam);
        for i in 0..N {
            lam[i] = p.taylor(D, 0, sigma[i]).0 + ld * sw[i];
        }
    }
    *arr_mut(&mut ev.sw) = sw;
    sin_cos(&ev.lam, &mut ev.sn, &mut ev.cs);
    let (sn, cs): (&[f64; N], &[f64; N]) = (arr(&ev.sn), arr(&ev.cs));
    let res: &mut [f64; N] = arr_mut(&mut ev.res);
    let (mut x, mut y) = (0.0, 0.0);
    for i in 0..N {
        res[i] = w[i] - p.g(dims, sn[i], cs[i]).0;
        x += weights[i] * cs[i];
        y += weights[i] * sn[i];
    }
    ev.end = [0.0; MAX_STATE];
    ev.end[0] = r0[0] + p.l * x;
    ev.end[1] = r0[1] + p.l * y;
    for k in 0..D {
        let e: &[f64; N] = arr(&grid.int(D - k)[(N - 1) * N..]);
        let ew: f64 = e.iter().zip(w).map(|(a, b)| a * b).sum();
        ev.end[2 + k] = p.taylor(D, k, 1.0).0 + p.l.powi((D - k) as i32) * ew;
    }
}

/// [`eval`] for `d = D` (loops of known length).
fn eval_d<const D: usize>(
    dims: Dims,
    grid: &SpanGrid,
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
    /// `A` (row-major), or for the kernels of fixed `N` the augmented rows `[A | R B]`.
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
    grid: &SpanGrid,
    p: &SpanParams,
    w: &[f64],
    ev: &Eval,
    work: &mut SpanWork,
    out: &mut [f64; MAX_AUG],
) -> bool {
    // `d`, `NC = 1 + params = d + 4` columns `[R | B]`, `N` of the solver's grids, and the
    // blocks of 4 of the augmented rows `[A | R B]`: `(N + NC) / 4` rounded up
    macro_rules! kernels {
        ($(($d:literal, $nc:literal, $n:literal, $b:literal)),*) => {
            match (dims.d, grid.n) {
                $(($d, $n) => linearise_nd::<$d, $nc, $n, $b>(dims, grid, p, w, ev, work, out),)*
                _ => linearise_generic(dims, grid, p, w, ev, work, out),
            }
        };
    }
    kernels!(
        (2, 6, 6, 3),
        (2, 6, 12, 5),
        (2, 6, 18, 6),
        (2, 6, 27, 9),
        (4, 8, 6, 4),
        (4, 8, 12, 5),
        (4, 8, 18, 7),
        (4, 8, 27, 9),
        (6, 10, 6, 4),
        (6, 10, 12, 6),
        (6, 10, 18, 7),
        (6, 10, 27, 10),
        (8, 12, 6, 5),
        (8, 12, 12, 6),
        (8, 12, 18, 8),
        (8, 12, 27, 10),
        (10, 14, 6, 5),
        (10, 14, 12, 7),
        (10, 14, 18, 8),
        (10, 14, 27, 11)
    )
}

/// [`linearise`] without the kernels specialised on `N` (the reference for tests and
/// benches).
pub(crate) fn linearise_generic(
    dims: Dims,
    grid: &SpanGrid,
    p: &SpanParams,
    w: &[f64],
    ev: &Eval,
    work: &mut SpanWork,
    out: &mut [f64; MAX_AUG],
) -> bool {
    match dims.d {
        2 => linearise_d::<2, 6>(dims, grid, p, w, ev, work, out),
        4 => linearise_d::<4, 8>(dims, grid, p, w, ev, work, out),
        6 => linearise_d::<6, 10>(dims, grid, p, w, ev, work, out),
        8 => linearise_d::<8, 12>(dims, grid, p, w, ev, work, out),
        10 => linearise_d::<10, 14>(dims, grid, p, w, ev, work, out),
        d => unreachable!("d = {d} beyond MAX_ORDER"),
    }
}

/// [`linearise_d`] for `N` points: the same operations in the same order (the same results
/// bit for bit) on fixed-size arrays, `A` and `[R | B]` side by side in the augmented rows of
/// [`solve_blocks`] (`B` blocks of 4 a row).
fn linearise_nd<const D: usize, const NC: usize, const N: usize, const B: usize>(
    dims: Dims,
    grid: &SpanGrid,
    p: &SpanParams,
    w: &[f64],
    ev: &Eval,
    work: &mut SpanWork,
    out: &mut [f64; MAX_AUG],
) -> bool {
    debug_assert_eq!(NC, 1 + dims.params());
    debug_assert_eq!(grid.n, N);
    // the end state `d + 3` (a constant here)
    let ns = D + 3;
    debug_assert_eq!(ns, dims.state());
    let s: &[[f64; N]; N] = mat(grid.int(D));
    let (sigma, weights): (&[f64; N], &[f64; N]) = (arr(&grid.sigma), arr(&grid.weights));
    let (sn, cs, sw, res): (&[f64; N], &[f64; N], &[f64; N], &[f64; N]) =
        (arr(&ev.sn), arr(&ev.cs), arr(&ev.sw), arr(&ev.res));
    let l = p.l;
    // lp[m] = L^m (the same powi as the generic kernel's, once each)
    let mut lp = [1.0; MAX_D + 1];
    for (m, v) in lp.iter_mut().enumerate().take(D + 1) {
        *v = l.powi(m as i32);
    }
    let ld = lp[D];
    let dld = D as f64 * lp[D - 1];
    let sg = dims.sign();
    // A = I - diag(G') L^d S_d and the right-hand sides [R | B]
    const { assert!(NC == D + 4 && 4 * B >= N + NC) };
    // the buffers at least as long (every entry read is written first; a span's buffers keep
    // the size of its finest grid instead of being zeroed again at each grid change)
    for (v, len) in [
        (&mut work.a, N * 4 * B),
        (&mut work.x, N * NC),
        (&mut work.pow, N * D),
        (&mut work.dl, N),
        (&mut work.ew, (D + 2) * N),
    ] {
        if v.len() < len {
            v.resize(len, 0.0);
        }
    }
    let t: &mut [[[f64; 4]; B]; N] = work
        .a
        .as_chunks_mut()
        .0
        .as_chunks_mut()
        .0
        .first_chunk_mut()
        .expect("N rows of B blocks");
    let x: &mut [[f64; NC]; N] = mat_mut(&mut work.x);
    let pow: &mut [[f64; D]; N] = mat_mut(&mut work.pow);
    let dlv: &mut [f64; N] = arr_mut(&mut work.dl);
    for i in 0..N {
        let gp = p.g(dims, sn[i], cs[i]).1;
        let c = -gp * ld;
        // the augmented row [A_i | R_i B_i | 0...]
        // (the products in blocks of 4: `t[i]` and `s[i]` side by side)
        let (sq, st) = s[i].as_chunks::<4>();
        for (blk, sb) in t[i].iter_mut().zip(sq) {
            *blk = (f64x4::new([c; 4]) * f64x4::new(*sb)).to_array();
        }
        let (a, rest) = t[i].as_flattened_mut().split_at_mut(N);
        for (v, sv) in a[N / 4 * 4..].iter_mut().zip(st) {
            *v = c * sv;
        }
        a[i] += 1.0;
        let sig = sigma[i];
        let (xr, pad) = rest.split_at_mut(NC);
        pad.fill(0.0);
        xr[0] = res[i];
        let u = l * sig;
        let mut um = 1.0;
        for m in 0..D {
            let t = um * INV_FACT[m];
            pow[i][m] = t;
            xr[1 + m] = -gp * t;
            um *= u;
        }
        xr[1 + D] = -sg * sn[i];
        xr[2 + D] = sg * cs[i];
        let dl = p.taylor(D, 0, sig).1 + dld * sw[i];
        dlv[i] = dl;
        xr[3 + D] = -gp * dl;
    }
    if !solve_blocks::<N, NC, B>(t, x) {
        return false;
    }
    // E_p and E_w
    out[..ns * NC].fill(0.0);
    out[..D + 2].copy_from_slice(&ev.end[..D + 2]);
    let ew: &mut [[f64; N]] = &mut work.ew.as_chunks_mut::<N>().0[..D + 2];
    // positions: x(1) = x0 + L sum W_i cos(lambda_i), dlambda_i/dw_j = L^d S_d[i, j]
    // (the sums of out[ns q], out[ns q + 1] in registers, in the same order)
    let (mut sx, mut sy) = (0.0, 0.0);
    let (mut ax, mut ay) = ([0.0; N], [0.0; N]);
    let (mut ox, mut oy) = ([0.0; D], [0.0; D]);
    let (mut olx, mut oly) = (0.0, 0.0);
    for i in 0..N {
        let (wsn, wcs) = (weights[i] * sn[i], weights[i] * cs[i]);
        sx += wcs;
        sy += wsn;
        (ax[i], ay[i]) = (l * ld * wsn, l * ld * wcs);
        for ((x, y), t) in ox.iter_mut().zip(oy.iter_mut()).zip(&pow[i]) {
            *x -= l * wsn * t;
            *y += l * wcs * t;
        }
        olx -= l * wsn * dlv[i];
        oly += l * wcs * dlv[i];
    }
    for m in 0..D {
        out[ns * (1 + m)] = ox[m];
        out[ns * (1 + m) + 1] = oy[m];
    }
    out[ns * (1 + D + 2)] = olx;
    out[ns * (1 + D + 2) + 1] = oly;
    // E_w's position rows `-(a_x^T S)`, `a_y^T S` (each entry's sum over `i` in order), a
    // block of columns at a time in registers
    let [ewx, ewy] = ew.first_chunk_mut().expect("d + 2 rows");
    let (xq, xt) = ewx.as_chunks_mut::<4>();
    let (yq, yt) = ewy.as_chunks_mut::<4>();
    for (b, (xb, yb)) in xq.iter_mut().zip(yq).enumerate() {
        position_cols(s, &ax, &ay, 4 * b, xb, yb);
    }
    position_cols(s, &ax, &ay, N / 4 * 4, xt, yt);
    out[ns * (1 + D + 2)] += sx;
    out[ns * (1 + D + 2) + 1] += sy;
    for k in 0..D {
        let e: &[f64; N] = arr(&grid.int(D - k)[(N - 1) * N..]);
        let lk = lp[D - k];
        let ewv: f64 = e.iter().zip(w).map(|(a, b)| a * b).sum();
        for (v, ej) in ew[2 + k].iter_mut().zip(e) {
            *v = lk * ej;
        }
        for m in 0..D - k {
            out[ns * (1 + k + m) + 2 + k] += lp[m] * inv_fact(m);
        }
        out[ns * (1 + D + 2) + 2 + k] +=
            p.taylor(D, k, 1.0).1 + (D - k) as f64 * lp[D - k - 1] * ewv;
    }
    // condense: out -= E_w X
    for (c, row) in ew.iter().enumerate() {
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

/// Columns `j0..j0 + w` (`w = ex.len() <= 4`) of E_w's position rows `ex_j = -sum_i ax_i S_ij`,
/// `ey_j = sum_i ay_i S_ij`, each sum over `i` in order from zero (the order of
/// [`linearise_d`]).
#[inline(always)]
fn position_cols<const N: usize>(
    s: &[[f64; N]; N],
    ax: &[f64; N],
    ay: &[f64; N],
    j0: usize,
    ex: &mut [f64],
    ey: &mut [f64],
) {
    let w = ex.len();
    let (mut bx, mut by) = ([0.0; 4], [0.0; 4]);
    for ((row, a), b) in s.iter().zip(ax).zip(ay) {
        for ((u, v), sv) in bx.iter_mut().zip(by.iter_mut()).zip(&row[j0..j0 + w]) {
            *u -= a * sv;
            *v += b * sv;
        }
    }
    ex.copy_from_slice(&bx[..w]);
    ey.copy_from_slice(&by[..w]);
}

/// [`linearise`] for `d = D`, `NC = D + 4` (loops of known length).
fn linearise_d<const D: usize, const NC: usize>(
    dims: Dims,
    grid: &SpanGrid,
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
    // lp[m] = L^m (the same powi as the generic kernel's, once each)
    let mut lp = [1.0; MAX_D + 1];
    for (m, v) in lp.iter_mut().enumerate().take(D + 1) {
        *v = l.powi(m as i32);
    }
    let ld = lp[D];
    let dld = D as f64 * lp[D - 1];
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
        let lk = lp[D - k];
        let ewv: f64 = e.iter().zip(w).map(|(a, b)| a * b).sum();
        for (v, ej) in ew[(2 + k) * n..(3 + k) * n].iter_mut().zip(e) {
            *v = lk * ej;
        }
        for m in 0..D - k {
            out[ns * (1 + k + m) + 2 + k] += lp[m] * inv_fact(m);
        }
        out[ns * (1 + D + 2) + 2 + k] +=
            p.taylor(D, k, 1.0).1 + (D - k) as f64 * lp[D - k - 1] * ewv;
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

/// A bench hook (not API): one span of order `order` on `nodes` points with parameters like
/// those of the tests, its collocation values settled (the span as an initial value problem),
/// to time `span::linearise` and `span::eval` against their generic kernels.
#[cfg(feature = "bench-internals")]
#[doc(hidden)]
#[derive(Debug)]
pub struct SpanBench {
    dims: Dims,
    grid: std::rc::Rc<SpanGrid>,
    p: SpanParams,
    w: Vec<f64>,
    ev: Eval,
    work: SpanWork,
    out: Box<[f64; MAX_AUG]>,
}

#[cfg(feature = "bench-internals")]
impl SpanBench {
    /// The span of order `order <= MAX_ORDER` on `nodes >= 2` points.
    pub fn new(order: usize, nodes: usize) -> SpanBench {
        let dims = Dims::new(order.min(crate::MAX_ORDER));
        let grid = SpanGrid::get(nodes.max(2), dims.d);
        let mut lam = [0.0; MAX_D];
        for (k, v) in lam.iter_mut().enumerate().take(dims.d) {
            *v = 0.4 * (1.3 * k as f64 + 0.2).cos();
        }
        let p = SpanParams {
            lam,
            f: [0.7, -1.1],
            l: 1.3,
        };
        let n = grid.n;
        let mut b = SpanBench {
            dims,
            grid,
            p,
            w: vec![0.0; n],
            ev: Eval::default(),
            work: SpanWork::default(),
            out: Box::new([0.0; MAX_AUG]),
        };
        let mut dw = vec![0.0; n];
        for _ in 0..30 {
            b.eval(false);
            if !b.linearise(false) {
                break;
            }
            step_w(dims.params(), &b.work, &[0.0; MAX_PARAMS], &mut dw);
            for (a, d) in b.w.iter_mut().zip(&dw) {
                *a += d;
            }
        }
        b.eval(false);
        b
    }

    /// `span::linearise` (`specialised`) or `linearise_generic` at the settled span; returns
    /// its `false` for a singular block.
    pub fn linearise(&mut self, specialised: bool) -> bool {
        let f = if specialised {
            linearise
        } else {
            linearise_generic
        };
        let b = self;
        f(b.dims, &b.grid, &b.p, &b.w, &b.ev, &mut b.work, &mut b.out)
    }

    /// `span::eval` (`specialised`) or `eval_generic` at the settled span.
    pub fn eval(&mut self, specialised: bool) {
        let f = if specialised { eval } else { eval_generic };
        f(
            self.dims,
            &self.grid,
            &self.p,
            &self.w,
            [0.0; 2],
            &mut self.ev,
        );
    }

    /// The condensed end values and sensitivities of the last [`SpanBench::linearise`] (the
    /// `MAX_AUG` layout), to check that the kernels agree.
    pub fn condensed(&self) -> &[f64] {
        &self.out[..]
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
    use crate::plane::spline::shoot;

    /// Newton on the collocation rows alone (the span as an initial value problem).
    fn settle(dims: Dims, grid: &SpanGrid, p: &SpanParams, r0: [f64; 2]) -> (Vec<f64>, Eval) {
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

    /// The numbers of points with kernels of their own (the grids of `min_nodes = 6`).
    const SPECIALISED: [usize; 4] = [6, 12, 18, 27];

    #[test]
    #[allow(clippy::needless_range_loop)]
    fn agrees_with_shooting_and_condenses_to_the_total_derivative() {
        // every specialised N, an odd and an even generic one, every order
        for nodes in [6, 8, 12, 18, 24, 27, 31] {
            for n in 0..=crate::MAX_ORDER {
                let dims = Dims::new(n);
                let grid = SpanGrid::get(nodes, dims.d);
                let p = params(dims.d);
                let r0 = [0.3, -0.2];
                let (w, ev) = settle(dims, &grid, &p, r0);
                // the collocation error is below 1e-12 from 24 points on (orders <= 2)
                if nodes >= 24 && n <= 2 {
                    let shot = shoot::march(dims, &p, r0, 64, false);
                    for c in 0..dims.d + 2 {
                        assert!(
                            (ev.end[c] - shot[c]).abs() < 1e-12,
                            "N {nodes} n {n} c {c}: {} vs {}",
                            ev.end[c],
                            shot[c]
                        );
                    }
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
                            "N {nodes} n {n} q {q} c {c}: fd {fd} vs {an}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn the_kernels_for_fixed_n_match_the_generic_ones() {
        // the same operations in the same order: the same bits (and a different span
        // evaluated first, so that stale buffers would show)
        for nodes in SPECIALISED.into_iter().chain([10]) {
            for n in 0..=crate::MAX_ORDER {
                let dims = Dims::new(n);
                let grid = SpanGrid::get(nodes, dims.d);
                let mut p = params(dims.d);
                p.f = [1.9, 0.4];
                p.l = 0.8;
                let r0 = [0.3, -0.2];
                let (w, _) = settle(dims, &grid, &p, r0);
                let w: Vec<f64> = w
                    .iter()
                    .enumerate()
                    .map(|(i, v)| v + 0.01 * i as f64)
                    .collect();
                let (mut ef, mut eg) = (Eval::default(), Eval::default());
                eval(dims, &grid, &params(dims.d), &w, r0, &mut ef);
                eval(dims, &grid, &p, &w, r0, &mut ef);
                eval_generic(dims, &grid, &p, &w, r0, &mut eg);
                for (a, b) in [
                    (&ef.lam, &eg.lam),
                    (&ef.sn, &eg.sn),
                    (&ef.cs, &eg.cs),
                    (&ef.sw, &eg.sw),
                    (&ef.res, &eg.res),
                ] {
                    assert_eq!(a, b, "N {nodes} n {n}");
                }
                assert_eq!(ef.end, eg.end, "N {nodes} n {n}");
                assert!(ef.res.iter().any(|r| r.abs() > 1e-6), "an unsettled span");
                let (mut wf, mut wg) = (SpanWork::default(), SpanWork::default());
                let (mut of, mut og) = ([0.0; MAX_AUG], [0.0; MAX_AUG]);
                assert!(linearise(
                    dims,
                    &grid,
                    &params(dims.d),
                    &w,
                    &ef,
                    &mut wf,
                    &mut of
                ));
                assert!(linearise(dims, &grid, &p, &w, &ef, &mut wf, &mut of));
                assert!(linearise_generic(
                    dims, &grid, &p, &w, &eg, &mut wg, &mut og
                ));
                assert_eq!(of, og, "N {nodes} n {n}");
                assert_eq!(wf.x, wg.x, "N {nodes} n {n}");
                let dp: Vec<f64> = (0..dims.params()).map(|q| 0.1 * q as f64 - 0.3).collect();
                let (mut df, mut dg) = (vec![0.0; nodes], vec![0.0; nodes]);
                step_w(dims.params(), &wf, &dp, &mut df);
                step_w(dims.params(), &wg, &dp, &mut dg);
                assert_eq!(df, dg, "N {nodes} n {n}");
            }
        }
    }
}
