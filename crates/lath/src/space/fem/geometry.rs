//! The differential geometry of a curve in a general parameter `u`, in hyper-dual numbers.
//!
//! With `a = r'`, `b = r''`, `c = r'''` (derivatives in `u`), the speed `v = |a|` and
//! `w = 1/v`, so that `d/ds = w d/du`:
//!
//! ```text
//! w_u  = -w^3 (a.b),   w_uu = 3 w^5 (a.b)^2 - w^3 (b.b + a.c)
//! T    = w a,          T_u  = w_u a + w b,    T_uu = w_uu a + 2 w_u b + w c
//! T_s  = w T_u  (= K), T_ss = w^2 T_uu + w w_u T_u
//! X    = T_ss - (T_ss.T) T
//! ```
//!
//! These hold for any parametrisation, so the discrete energy is the exact energy of the
//! discrete curve (not an approximation that assumes `|r'| = L`).

use crate::numerics::dual::{add, dot, scale, Dual2, V3};
use crate::Energy;

/// Tangent, its arc-length derivatives and the speed at a point.
pub(crate) struct Local<const N: usize> {
    /// `|r'|`.
    pub speed: Dual2<N>,
    /// `T`.
    pub t: V3<Dual2<N>>,
    /// `T_s = K`.
    pub ts: V3<Dual2<N>>,
    /// `T_ss`.
    pub tss: V3<Dual2<N>>,
}

/// The local geometry from `a = r'`, `b = r''`, `c = r'''`.
pub(crate) fn local<const N: usize>(
    a: &V3<Dual2<N>>,
    b: &V3<Dual2<N>>,
    c: &V3<Dual2<N>>,
) -> Local<N> {
    let v = dot(a, a).sqrt();
    let w = v.recip();
    let w2 = w * w;
    let w3 = w2 * w;
    let ab = dot(a, b);
    let wu = -(w3 * ab);
    let wuu = w3 * w2 * ab * ab * 3.0 - w3 * (dot(b, b) + dot(a, c));
    let t = scale(w, a);
    let tu = add(&scale(wu, a), &scale(w, b));
    let tuu = add(&add(&scale(wuu, a), &scale(wu * 2.0, b)), &scale(w, c));
    let ts = scale(w, &tu);
    let tss = add(&scale(w2, &tuu), &scale(w * wu, &tu));
    Local {
        speed: v,
        t,
        ts,
        tss,
    }
}

/// `X = T_ss - (T_ss.T) T`.
pub(crate) fn rate<const N: usize>(l: &Local<N>) -> V3<Dual2<N>> {
    let p = dot(&l.tss, &l.t);
    [
        l.tss[0] - p * l.t[0],
        l.tss[1] - p * l.t[1],
        l.tss[2] - p * l.t[2],
    ]
}

/// The energy density per unit parameter, `density * |r'|` (without the factor `beta/2`):
/// elastica `|T_s|^2`, DES `|X|^2 = |T_ss|^2 - (T_ss.T)^2`, DES-alt `|T_ss|^2`.
pub(crate) fn density<const N: usize>(energy: Energy, l: &Local<N>) -> Dual2<N> {
    let d = match energy {
        Energy::Order(0) => dot(&l.ts, &l.ts),
        Energy::DesAlt => dot(&l.tss, &l.tss),
        _ => {
            let p = dot(&l.tss, &l.t);
            dot(&l.tss, &l.tss) - p * p
        }
    };
    d * l.speed
}
