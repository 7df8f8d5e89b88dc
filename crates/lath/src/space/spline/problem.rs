//! The statement of a spatial spline through pins, and its checks.

use crate::problem::check_finite;
use crate::space::DVec3;
use crate::spline_problem::Prescribed;
use crate::{Error, SplineProblemOf};

/// A spatial curve through `pins` in order (see [`SplineProblemOf`]), the spatial counterpart
/// of [`crate::plane::spline::SplineProblem`]: `DVec3` pins, tangent directions and curvature
/// vectors.
pub type SpaceSplineProblem = SplineProblemOf<DVec3, DVec3>;

/// What holds a pin (resolved from the problem): unit tangent, curvature vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PinKind {
    pub corner: bool,
    pub tangent: Option<DVec3>,
    pub curvature: Option<DVec3>,
}

fn check_vector(key: &str, v: DVec3) -> Result<(), Error> {
    for (c, x) in ["x", "y", "z"].iter().zip(v.to_array()) {
        check_finite(format_args!("{key}.{c}"), x)?;
    }
    Ok(())
}

impl SpaceSplineProblem {
    /// The chord of span `j`.
    pub(crate) fn chord(&self, j: usize) -> f64 {
        let np = self.pins.len();
        (self.pins[(j + 1) % np] - self.pins[j]).length()
    }

    /// Checks the input and resolves what holds each pin (the same rules as the plane's
    /// [`crate::plane::spline::SplineProblem`], written for vectors).
    pub(crate) fn check(&self) -> Result<Vec<PinKind>, Error> {
        for (i, p) in self.pins.iter().enumerate() {
            check_vector(&format!("pins[{i}]"), *p)?;
        }
        let scale = self
            .pins
            .iter()
            .fold(0.0f64, |m, p| m.max(p.abs().max_element()));
        let (n, corner) = self.check_common(|j| self.chord(j), scale)?;
        let mut kinds: Vec<PinKind> = corner
            .iter()
            .map(|&corner| PinKind {
                corner,
                tangent: None,
                curvature: None,
            })
            .collect();
        let tangent = |i: usize, t: DVec3| {
            check_vector(&format!("tangents[{i}]"), t)?;
            let len = t.length();
            if !(len > 0.0 && len.is_finite()) {
                return Err(Error::input(
                    "tangents",
                    format!("the tangent at pin {i} is the zero vector"),
                ));
            }
            Ok(())
        };
        self.check_prescribed(Prescribed::Tangent, n, &corner, tangent, |i, t| {
            kinds[i].tangent = Some(t / t.length());
            Ok(())
        })?;
        let curvature = |i: usize, k: DVec3| check_vector(&format!("curvatures[{i}]"), k);
        self.check_prescribed(Prescribed::Curvature, n, &corner, curvature, |i, k| {
            let Some(t) = kinds[i].tangent else {
                return Err(Error::input(
                    "curvatures",
                    format!(
                        "pin {i} has a curvature vector but no tangent: prescribe its tangent too \
                         (the curvature vector must be perpendicular to it)"
                    ),
                ));
            };
            if k.dot(t).abs() > 1e-9 * k.length() {
                return Err(Error::input(
                    "curvatures",
                    format!(
                        "the curvature vector at pin {i} is not perpendicular to its tangent \
                         (K.T = {:e})",
                        k.dot(t)
                    ),
                ));
            }
            kinds[i].curvature = Some(k - t * k.dot(t));
            Ok(())
        })?;
        Ok(kinds)
    }
}
