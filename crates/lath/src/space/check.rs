//! The checks of a [`SpaceProblem`]'s data that both boundary value solvers (the spectral
//! [`crate::space::bvp`] and the finite elements [`crate::space::fem`]) make before resolving
//! its end conditions in their own terms.

use crate::problem::curvature_key;
use crate::space::{DVec3, SpaceEnd, SpaceProblem};
use crate::Error;

/// Relative size of the tangential part allowed in a prescribed curvature vector `V`:
/// `|V . T| <= PERPENDICULAR (|V| + MIN_POSITIVE)`.
pub(crate) const PERPENDICULAR: f64 = 1e-9;

/// Two unit vectors completing `t` to a right-handed orthonormal basis `(t, e1, e2)`:
/// `e1 = a x t / |a x t|` with `a = z` (or `x` where `t` is near `z`), `e2 = t x e1`.
pub(crate) fn perpendiculars(t: DVec3) -> [DVec3; 2] {
    let t = t.normalize();
    let a = if t.z.abs() < 0.9 { DVec3::Z } else { DVec3::X };
    let e1 = a.cross(t).normalize();
    [e1, t.cross(e1)]
}

/// Checks `problem`: a positive and finite length and stiffness, a finite torque, end points
/// closer than the length (`|r(L) - r(0)| < L (1 - 1e-12)`) and each end ([`check_end`]).
/// Returns the unit tangents prescribed at the start and the end.
pub(crate) fn check(problem: &SpaceProblem) -> Result<[Option<DVec3>; 2], Error> {
    for (k, v) in [("length", problem.length), ("stiffness", problem.stiffness)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::input(
                k,
                format!("must be positive and finite, got {v}"),
            ));
        }
    }
    if !problem.torque.is_finite() {
        return Err(Error::input(
            "torque",
            format!("must be finite, got {}", problem.torque),
        ));
    }
    let l = problem.length;
    if let (Some(a), Some(b)) = (problem.start.point, problem.end.point) {
        if a.is_finite() && b.is_finite() {
            let d = a.distance(b);
            if d >= l * (1.0 - 1e-12) {
                return Err(Error::input(
                    "end.point",
                    format!(
                        "the end points are at least the length apart ({d} >= {l}): only a taut \
                         straight segment (or none) fits; shorten the chord or lengthen the curve"
                    ),
                ));
            }
        }
    }
    Ok([
        check_end(&problem.start, "start")?,
        check_end(&problem.end, "end")?,
    ])
}

/// Checks the end `name`: finite vectors, not both a position and an applied force, a
/// non-zero tangent, and curvature vectors `K`, `X` perpendicular to a prescribed tangent
/// (non-zero ones only with a prescribed tangent). Returns the unit tangent, if prescribed.
pub(crate) fn check_end(e: &SpaceEnd, name: &str) -> Result<Option<DVec3>, Error> {
    for (k, v) in [
        ("point", e.point),
        ("force", e.force),
        ("tangent", e.tangent),
        ("moment", e.moment),
        ("curvature", e.curvature),
        ("curvature_rate", e.curvature_rate),
    ] {
        if let Some(v) = v.filter(|v| !v.is_finite()) {
            return Err(Error::input(
                format!("{name}.{k}"),
                format!("must be finite, got {v}"),
            ));
        }
    }
    if e.point.is_some() && e.force.is_some() {
        return Err(Error::input(
            format!("{name}.force"),
            "an applied force needs a free end: remove `point` or `force`",
        ));
    }
    let tangent = match e.tangent {
        Some(t) => {
            let len = t.length();
            if len.is_nan() || len <= 1e-300 {
                return Err(Error::input(
                    format!("{name}.tangent"),
                    "must be a non-zero vector",
                ));
            }
            Some(t / len)
        }
        None => None,
    };
    for (j, v) in [(0usize, e.curvature), (1, e.curvature_rate)] {
        let Some(v) = v else { continue };
        let key = curvature_key(name, j);
        match tangent {
            Some(t) => {
                let along = v.dot(t);
                if along.abs() > PERPENDICULAR * (v.length() + f64::MIN_POSITIVE) {
                    return Err(Error::input(
                        key,
                        format!(
                            "must be perpendicular to the tangent: its tangential part is \
                             {along:e} of a vector of size {:e}",
                            v.length()
                        ),
                    ));
                }
            }
            None if v != DVec3::ZERO => {
                return Err(Error::input(
                    key,
                    "a non-zero curvature vector needs a prescribed tangent",
                ))
            }
            None => {}
        }
    }
    Ok(tangent)
}
