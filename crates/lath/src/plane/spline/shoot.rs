//! An independent discretisation of a span for the tests: the equilibrium marched in
//! `sigma = s / L` with its sensitivities to the span's parameters.
//!
//! State `y = (x, y, lambda, lambda', ..., lambda^(2n+1), e)` (scaled, `beta = 1`) with
//!
//! ```text
//! dr/dsigma = L (cos, sin) lambda,  d lambda^(k)/dsigma = L lambda^(k+1)  (k < 2n+1),
//! d lambda^(2n+1)/dsigma = L (-1)^n (fx sin lambda - fy cos lambda),  de/dsigma = L (lambda^(n+1))^2 / 2
//! ```
//!
//! (docs/mathematics.md §4, `M = (-1)^n beta kappa^(2n)` and `M' = Fx sin lambda - Fy cos lambda`).
//! The span's parameters are `p = (lambda^(0..2n+1)(0), fx, fy, L)`; the tangent equations for
//! `d y / d p_q` are marched alongside (forward sensitivities), all by fixed steps of the
//! 8th order Dormand-Prince method (the coefficients of [`crate::numerics::rk`]).

use super::span::{Dims, SpanParams, MAX_AUG};
use crate::numerics::rk::{A, B, STAGES};

/// The right-hand side of the state (and, for `ndir > 0`, of its `ndir` sensitivities laid out
/// after it, `state` values each).
fn rhs(dims: Dims, p: &SpanParams, ndir: usize, y: &[f64; MAX_AUG], out: &mut [f64; MAX_AUG]) {
    let d = dims.d;
    let ns = dims.state();
    let l = p.l;
    let lam = y[2];
    let (sn, cs) = lam.sin_cos();
    let sg = dims.sign();
    let g = sg * (p.f[0] * sn - p.f[1] * cs);
    let mid = y[2 + dims.n + 1];
    let e = 0.5 * mid * mid;
    out[0] = l * cs;
    out[1] = l * sn;
    for k in 0..d - 1 {
        out[2 + k] = l * y[3 + k];
    }
    out[2 + d - 1] = l * g;
    out[ns - 1] = l * e;
    if ndir == 0 {
        return;
    }
    let dg_dlam = sg * (p.f[0] * cs + p.f[1] * sn);
    for q in 0..ndir {
        let o = ns * (q + 1);
        let dl = if q == d + 2 { 1.0 } else { 0.0 };
        let (dfx, dfy) = if q == d {
            (1.0, 0.0)
        } else if q == d + 1 {
            (0.0, 1.0)
        } else {
            (0.0, 0.0)
        };
        let dlam = y[o + 2];
        out[o] = dl * cs - l * sn * dlam;
        out[o + 1] = dl * sn + l * cs * dlam;
        for k in 0..d - 1 {
            out[o + 2 + k] = dl * y[3 + k] + l * y[o + 3 + k];
        }
        out[o + 2 + d - 1] = dl * g + l * (dg_dlam * dlam + sg * (dfx * sn - dfy * cs));
        out[o + ns - 1] = dl * e + l * mid * y[o + 2 + dims.n + 1];
    }
}

/// One 8th order step of size `h` in `sigma`, over the first `len` components.
fn step(dims: Dims, p: &SpanParams, ndir: usize, y: &mut [f64; MAX_AUG], h: f64) {
    let len = dims.state() * (1 + ndir);
    let mut k = [[0.0; MAX_AUG]; STAGES];
    let mut yi = [0.0; MAX_AUG];
    for i in 0..STAGES {
        yi[..len].copy_from_slice(&y[..len]);
        for (j, kj) in k.iter().enumerate().take(i) {
            let a = A[i][j];
            if a != 0.0 {
                for c in 0..len {
                    yi[c] += h * a * kj[c];
                }
            }
        }
        rhs(dims, p, ndir, &yi, &mut k[i]);
    }
    for (j, kj) in k.iter().enumerate() {
        let b = B[j];
        if b != 0.0 {
            for c in 0..len {
                y[c] += h * b * kj[c];
            }
        }
    }
}

/// The initial state at the span start `r0` (with unit sensitivities to the start derivatives
/// when `ndir > 0`).
pub(crate) fn initial(dims: Dims, p: &SpanParams, r0: [f64; 2], ndir: usize) -> [f64; MAX_AUG] {
    let mut y = [0.0; MAX_AUG];
    y[0] = r0[0];
    y[1] = r0[1];
    y[2..2 + dims.d].copy_from_slice(&p.lam[..dims.d]);
    let ns = dims.state();
    for q in 0..ndir.min(dims.d) {
        y[ns * (q + 1) + 2 + q] = 1.0;
    }
    y
}

/// Marches the span from `r0` over `sigma in [0, 1]` in `steps` equal steps; with `sens`, the
/// sensitivities to all `d + 3` parameters too. Returns the end state (augmented).
pub(crate) fn march(
    dims: Dims,
    p: &SpanParams,
    r0: [f64; 2],
    steps: usize,
    sens: bool,
) -> [f64; MAX_AUG] {
    let ndir = if sens { dims.params() } else { 0 };
    let mut y = initial(dims, p, r0, ndir);
    let h = 1.0 / steps as f64;
    for _ in 0..steps {
        step(dims, p, ndir, &mut y, h);
    }
    y
}
