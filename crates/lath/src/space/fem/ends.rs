//! End conditions as constraint functions with Lagrange multipliers.
//!
//! Every prescribed quantity at an end becomes scalar constraints `e . Q - target = 0`, with
//! `Q` the position, the unit tangent `T`, the curvature vector `K = T'` or `X` (all exact
//! functions of `r, r', r'', r'''` at the end, see `geometry`), and `e` fixed unit vectors:
//!
//! | prescribed | constraints | multiplier (the reaction) |
//! |---|---|---|
//! | position `p` | `x_i . (r - p) = 0`, 3 | the end force |
//! | tangent `t` | `e_j . T = 0`, `e_1, e_2` perpendicular to `t` | the end moment |
//! | curvature `K` | `e_j . (K - K_given) = 0` | `beta X` |
//!
//! A free quantity takes its natural condition by itself (the variational formulation), with
//! the applied force or moment as a load. The paper's non-variational mix (tangent free,
//! `K = 0` and `X = 0` prescribed, Fig. 7) imposes `e_j . X = 0` with an unknown applied end
//! moment as the multiplier (its load is the virtual work `sum f_j e_j . dT`), so the moment
//! that makes `kappa' = 0` is the reaction, and the natural condition of the free tangent is
//! dropped. Where the tangent is free, `e_j` are perpendicular to a reference tangent taken from
//! the initial guess: `K = 0` (or `X = 0`) follows as long as the tangent does not turn through a
//! right angle from that reference.

use super::geometry::{local, rate};
use crate::numerics::dual::{cross, Dual2, Scalar, V3};
pub(crate) use crate::space::check::perpendiculars;
use crate::space::{DVec3, SpaceEnd};
use crate::Error;

/// Number of local variables at an end: `r, r', r'', r'''`.
pub(crate) const NV: usize = 12;

/// A quantity at an end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Quantity {
    Position,
    Tangent,
    Curvature,
    Rate,
}

/// `e . Q - target`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Fun {
    pub q: Quantity,
    pub e: DVec3,
    pub target: f64,
}

/// One constraint row (`row`) with its multiplier's load column (the gradient of `col`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Item {
    pub row: Fun,
    pub col: Fun,
}

/// The resolved conditions at one end, in scaled units (`L = beta = 1`).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct EndSpec {
    /// Parameter of the end, 0 or 1.
    pub u: f64,
    pub items: Vec<Item>,
    /// Applied force (zero where the position is prescribed).
    pub force: DVec3,
    /// Applied moment (zero where the tangent is prescribed).
    pub moment: DVec3,
    /// Whether the position is prescribed (the first three items).
    pub placed: bool,
}

/// Scales of the dimensional quantities: lengths by `L`, forces by `beta / L^(2n+2)`,
/// moments by `beta / L^(2n+1)` (`n` the energy order).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scales {
    pub length: f64,
    pub force: f64,
    pub moment: f64,
}

/// Resolves one end (`u` = 0 start, 1 end; checked by
/// [`check_end`](crate::space::check::check_end)); `t_ref` is the initial guess's tangent there.
pub(crate) fn resolve(
    end: &SpaceEnd,
    name: &str,
    u: f64,
    sc: Scales,
    t_ref: DVec3,
) -> Result<EndSpec, Error> {
    if end.tangent.is_some() && end.moment.is_some() {
        return Err(Error::input(
            format!("{name}.moment"),
            "an applied moment needs a free tangent: remove `tangent` or `moment`",
        ));
    }
    let mut items = Vec::new();
    let var = |row: Fun| Item { row, col: row };
    if let Some(p) = end.point {
        let p = p / sc.length;
        for (e, v) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().zip(p.to_array()) {
            items.push(var(Fun {
                q: Quantity::Position,
                e,
                target: v,
            }));
        }
    }
    let basis = match end.tangent {
        Some(t) => {
            let b = perpendiculars(t);
            for e in b {
                items.push(var(Fun {
                    q: Quantity::Tangent,
                    e,
                    target: 0.0,
                }));
            }
            b
        }
        None => perpendiculars(t_ref),
    };
    if let Some(k) = end.curvature {
        let k = k * sc.length;
        for e in basis {
            items.push(var(Fun {
                q: Quantity::Curvature,
                e,
                target: e.dot(k),
            }));
        }
    }
    if let Some(x) = end.curvature_rate {
        let mix = end.tangent.is_none()
            && end.moment.is_none()
            && end.curvature == Some(DVec3::ZERO)
            && x == DVec3::ZERO;
        if !mix {
            return Err(Error::input(
                format!("{name}.curvature_rate"),
                "the finite element solver takes a curvature rate only in the paper's Fig. 7 \
                 mix: tangent and moment free, curvature = 0 and curvature_rate = 0",
            ));
        }
        for e in basis {
            items.push(Item {
                row: Fun {
                    q: Quantity::Rate,
                    e,
                    target: 0.0,
                },
                col: Fun {
                    q: Quantity::Tangent,
                    e,
                    target: 0.0,
                },
            });
        }
    }
    Ok(EndSpec {
        u,
        items,
        force: end.force.unwrap_or(DVec3::ZERO) / sc.force,
        moment: end.moment.unwrap_or(DVec3::ZERO) / sc.moment,
        placed: end.point.is_some(),
    })
}

/// The end quantities from the local derivatives `d[k] = d^k r / du^k`, `k <= 3`, as
/// hyper-dual numbers in the variables `3 k + i`.
pub(crate) struct EndGeometry {
    pub r: V3<Dual2<NV>>,
    pub t: V3<Dual2<NV>>,
    pub k: V3<Dual2<NV>>,
    pub x: V3<Dual2<NV>>,
}

impl EndGeometry {
    pub fn new(d: &[DVec3; 4]) -> Self {
        let v = |k: usize| -> V3<Dual2<NV>> {
            let a = d[k].to_array();
            [
                Dual2::var(a[0], 3 * k),
                Dual2::var(a[1], 3 * k + 1),
                Dual2::var(a[2], 3 * k + 2),
            ]
        };
        let l = local(&v(1), &v(2), &v(3));
        let x = rate(&l);
        EndGeometry {
            r: v(0),
            t: l.t,
            k: l.ts,
            x,
        }
    }

    /// `e . Q - target`.
    pub fn eval(&self, f: &Fun) -> Dual2<NV> {
        let q = match f.q {
            Quantity::Position => &self.r,
            Quantity::Tangent => &self.t,
            Quantity::Curvature => &self.k,
            Quantity::Rate => &self.x,
        };
        let e = f.e.to_array();
        q[0] * e[0] + q[1] * e[1] + q[2] * e[2] - Dual2::c(f.target)
    }

    /// `T x K` as plain numbers.
    pub fn t_cross_k(&self) -> DVec3 {
        let c = cross(&self.t, &self.k);
        DVec3::new(c[0].v, c[1].v, c[2].v)
    }
}
