//! The end conditions of a [`SpaceProblem`] resolved to scaled vector conditions, mirroring the
//! plane's `PlaneProblem::resolve` (docs/mathematics.md §5), and the gauges.
//!
//! At each end the rotational quantities form a chain of slots: slot 0 the tangent, slot
//! `j + 1` the curvature derivative `k^(j)` (`j < 2n`; `K = k^(0)`, `X = k^(1)` as vectors
//! `k1^(j) M1 + k2^(j) M2`), slot `2n + 1` the moment perpendicular to the tangent (for the
//! elastica the curvature is the moment, `M_perp = beta T x K`, and takes that slot). Slot `i`
//! and slot `2n + 1 - i` are conjugate (`i <= n`). A free pair takes its natural condition:
//! the moment equals the applied one (default 0), or the conjugate derivative
//! `k^(2n - 1 - j)` vanishes. Where both members of a pair are prescribed (the paper's
//! non-variational mix of Fig. 7: tangent free, `K` and `X` prescribed), the first free pair is
//! released instead, so the end moment is the reaction that makes `X` take its value.
//!
//! Each end therefore carries one vector condition of three rows (position or force) and
//! `n + 1` of two rows; with the frame gauge and the quaternion norm this closes the count.

use crate::problem::{curvature_key, Slots};
use crate::space::check::check;
pub(super) use crate::space::check::perpendiculars;
use crate::space::{DVec3, SpaceEnd, SpaceProblem};
use crate::{Energy, Error};

/// What a condition fixes, in scaled units (`L = beta = 1`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Kind {
    /// `r = p` (3 rows).
    Point(DVec3),
    /// The internal force `F = f` (3 rows).
    Force(DVec3),
    /// `2 e_j . T / (1 + t . T) = 0` for the two `e_j` perpendicular to `t` (2 rows): the
    /// stereographic coordinates of `T` seen from `-t`, which vanish at `T = t` alone.
    Tangent(DVec3),
    /// The internal moment's part perpendicular to `T` equals that of `A` (2 rows).
    Moment(DVec3),
    /// `k^(j)_a = V . M_a`, `a = 1, 2`: the vector `k1^(j) M1 + k2^(j) M2` is the part of `V`
    /// perpendicular to `T` (2 rows).
    Deriv(usize, DVec3),
}

impl Kind {
    pub(super) fn rows(&self) -> usize {
        match self {
            Kind::Point(_) | Kind::Force(_) => 3,
            _ => 2,
        }
    }
}

/// A condition at one end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Cond {
    pub at_end: bool,
    pub kind: Kind,
}

/// A rotation of the whole problem that leaves every datum unchanged: the axis through
/// `center`, fixed by a gauge on the midpoint `r(L/2)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Axis {
    pub center: DVec3,
    pub axis: DVec3,
}

/// The resolved problem.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Resolved {
    pub conds: Vec<Cond>,
    /// A rotation symmetry to fix (scaled centre).
    pub axis: Option<Axis>,
    pub notes: Vec<String>,
}

/// Resolves one end (checked by [`check_end`](crate::space::check::check_end), with the unit
/// `tangent` it returned); `side` is -1 at the start (internal load = -applied) and +1 at the
/// end.
#[allow(clippy::too_many_arguments)]
fn resolve_end(
    e: &SpaceEnd,
    name: &str,
    tangent: Option<DVec3>,
    energy: Energy,
    l: f64,
    beta: f64,
    side: f64,
    at_end: bool,
) -> Result<Vec<Cond>, Error> {
    let n = energy.order();
    let fscale = l.powi(2 * n as i32 + 2) / beta;
    let mscale = l.powi(2 * n as i32 + 1) / beta;
    let mut out = Vec::with_capacity(n + 2);
    let c = |kind| Cond { at_end, kind };
    out.push(match e.point {
        Some(p) => c(Kind::Point(p / l)),
        None => c(Kind::Force(
            e.force.unwrap_or(DVec3::ZERO) * (side * fscale),
        )),
    });
    let mut slots = Slots::new(n);
    let top = slots.top();
    if let Some(t) = tangent {
        slots.put(0, Kind::Tangent(t), format!("{name}.tangent"))?;
    }
    if let Some(m) = e.moment {
        slots.put(
            top,
            Kind::Moment(m * (side * mscale)),
            format!("{name}.moment"),
        )?;
    }
    for (j, v) in [(0usize, e.curvature), (1, e.curvature_rate)] {
        let Some(v) = v else { continue };
        let key = curvature_key(name, j);
        let v = v * l.powi(j as i32 + 1);
        slots.put(j + 1, Kind::Deriv(j, v), key)?;
    }
    let natural = |i| {
        if i == 0 {
            Kind::Moment(DVec3::ZERO)
        } else {
            Kind::Deriv(top - i - 1, DVec3::ZERO)
        }
    };
    out.extend(slots.complete(name, "tangent", natural)?.map(c));
    debug_assert_eq!(out.len(), n + 2);
    Ok(out)
}

/// Checks ([`check`]) and resolves `problem` (scaled units).
pub(super) fn resolve(problem: &SpaceProblem) -> Result<Resolved, Error> {
    let [t0, t1] = check(problem)?;
    let n = problem.energy.order();
    if n > crate::MAX_ORDER {
        return Err(Error::input(
            "order",
            format!("at most {} is supported, got {n}", crate::MAX_ORDER),
        ));
    }
    let (l, beta) = (problem.length, problem.stiffness);
    let e = problem.energy;
    let mut start = resolve_end(&problem.start, "start", t0, e, l, beta, -1.0, false)?;
    let end = resolve_end(&problem.end, "end", t1, e, l, beta, 1.0, true)?;
    let mut notes = Vec::new();
    // translation gauge
    let placed = [problem.start.point.is_some(), problem.end.point.is_some()];
    if !placed[0] && !placed[1] {
        let (Kind::Force(f0), Kind::Force(f1)) = (start[0].kind, end[0].kind) else {
            unreachable!("free ends resolve to force conditions first")
        };
        if (f0 - f1).length() > 1e-12 * (1.0 + f0.length() + f1.length()) {
            return Err(Error::input(
                "end.force",
                "with both ends free in position the applied forces must balance \
                 (start.force = -end.force)",
            ));
        }
        start[0].kind = Kind::Point(DVec3::ZERO);
        notes.push("gauge: neither end is placed; the start is put at the origin".into());
    }
    // rotation symmetries of the data: rotations about `center` leaving every datum unchanged
    let center = match (start[0].kind, end[0].kind) {
        (Kind::Point(p), _) | (_, Kind::Point(p)) => p,
        _ => DVec3::ZERO,
    };
    let mut dirs = Vec::new();
    for c in start.iter().chain(&end) {
        let v = match c.kind {
            Kind::Point(p) => p - center,
            Kind::Force(v) | Kind::Tangent(v) | Kind::Moment(v) | Kind::Deriv(_, v) => v,
        };
        if v.length() > 1e-14 * (1.0 + center.length()) {
            dirs.push(v.normalize());
        }
    }
    let axis = match dirs.first() {
        None => {
            return Err(Error::input(
                "start.tangent",
                "the orientation is undetermined (no tangent, curvature, force or moment \
                 prescribed and at most one end placed): prescribe a tangent",
            ))
        }
        Some(&a) if dirs.iter().all(|d| d.cross(a).length() < 1e-12) => {
            let [n1, _] = perpendiculars(a);
            notes.push(format!(
                "gauge: the data are unchanged by rotations about the axis {a} through {}; the \
                 rotation is fixed by putting the midpoint r(L/2) in the plane through that axis \
                 spanned by {n1}",
                center * l
            ));
            Some(Axis { center, axis: a })
        }
        Some(_) => None,
    };
    let mut conds = start;
    conds.extend(end);
    Ok(Resolved { conds, axis, notes })
}

/// The conditions of the homotopy at `t`: `from` (met by a known curve) blended into `to`
/// (same kinds): positions, forces, moments and curvature vectors linearly, tangents along the
/// great circle.
pub(super) fn blend(from: &[Cond], to: &[Cond], t: f64) -> Vec<Cond> {
    let lerp = |a: DVec3, b: DVec3| a + (b - a) * t;
    from.iter()
        .zip(to)
        .map(|(a, b)| {
            let kind = match (a.kind, b.kind) {
                (Kind::Point(p), Kind::Point(q)) => Kind::Point(lerp(p, q)),
                (Kind::Force(p), Kind::Force(q)) => Kind::Force(lerp(p, q)),
                (Kind::Moment(p), Kind::Moment(q)) => Kind::Moment(lerp(p, q)),
                (Kind::Deriv(j, p), Kind::Deriv(_, q)) => Kind::Deriv(j, lerp(p, q)),
                (Kind::Tangent(p), Kind::Tangent(q)) => Kind::Tangent(slerp(p, q, t)),
                _ => b.kind,
            };
            Cond { kind, ..*b }
        })
        .collect()
}

/// The unit vector a fraction `t` along the great circle from `a` to `b`.
fn slerp(a: DVec3, b: DVec3, t: f64) -> DVec3 {
    let c = a.dot(b).clamp(-1.0, 1.0);
    let angle = c.acos();
    if angle < 1e-9 {
        return (a + (b - a) * t).normalize();
    }
    let mut axis = a.cross(b);
    if axis.length() < 1e-12 {
        axis = perpendiculars(a)[0];
    }
    let axis = axis.normalize();
    let (s, co) = (angle * t).sin_cos();
    a * co + axis.cross(a) * s + axis * (axis.dot(a) * (1.0 - co))
}
