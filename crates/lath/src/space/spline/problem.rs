//! The statement of a spatial spline through pins, and its checks.

use crate::plane::spline::problem::{check_index, Common};
use crate::problem::check_finite;
use crate::space::DVec3;
use crate::{Energy, Error};

/// A spatial curve through `pins` in order, each pin a frictionless sliding ring: the curve
/// passes through it, the solver chooses where along the curve (its `pin_s`). The spatial
/// counterpart of [`crate::plane::spline::SplineProblem`].
#[derive(Clone, Debug, PartialEq)]
pub struct SpaceSplineProblem {
    /// The points the curve passes through, in order (at least two).
    pub pins: Vec<DVec3>,
    /// Whether the curve closes (from the last pin back to the first).
    pub closed: bool,
    /// Pins where the tangent may break (interior pins of an open curve; any pin when closed).
    pub corners: Vec<usize>,
    /// Prescribed tangents `(pin, direction)` (normalised; the zero vector is refused); the pin
    /// carries the moment reaction.
    pub tangents: Vec<(usize, DVec3)>,
    /// Prescribed curvature vectors `K = T'` `(pin, K)` (order >= 1). Only at a pin whose
    /// tangent is prescribed too, and perpendicular to it (to `1e-9` relative): the curvature
    /// vector fixes both the curvature and the osculating plane, which has no meaning while the
    /// tangent is free.
    pub curvatures: Vec<(usize, DVec3)>,
    /// Energy measure (elastica and order `n`; DES-alt is not available for splines).
    pub energy: Energy,
    /// Bending stiffness `beta > 0`.
    pub stiffness: f64,
    /// `tension >= 0` adds `tension * length` to the energy.
    pub tension: f64,
    /// The total length, if given (else free).
    pub length: Option<f64>,
}

impl Default for SpaceSplineProblem {
    fn default() -> Self {
        SpaceSplineProblem {
            pins: Vec::new(),
            closed: false,
            corners: Vec::new(),
            tangents: Vec::new(),
            curvatures: Vec::new(),
            energy: Energy::DES,
            stiffness: 1.0,
            tension: 0.0,
            length: None,
        }
    }
}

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
    /// Number of spans: `pins` for a closed curve, `pins - 1` for an open one.
    pub fn spans(&self) -> usize {
        crate::plane::spline::problem::span_count(self.pins.len(), self.closed)
    }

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
        let np = self.pins.len();
        let scale = self
            .pins
            .iter()
            .fold(0.0f64, |m, p| m.max(p.abs().max_element()));
        let common = Common {
            closed: self.closed,
            corners: &self.corners,
            energy: self.energy,
            stiffness: self.stiffness,
            tension: self.tension,
            length: self.length,
        };
        let (n, corner) = common.check(np, |j| self.chord(j), scale)?;
        let mut kinds: Vec<PinKind> = corner
            .into_iter()
            .map(|corner| PinKind {
                corner,
                tangent: None,
                curvature: None,
            })
            .collect();
        for &(i, t) in &self.tangents {
            check_index("tangents", i, np)?;
            check_vector(&format!("tangents[{i}]"), t)?;
            let len = t.length();
            if !(len > 0.0 && len.is_finite()) {
                return Err(Error::input(
                    "tangents",
                    format!("the tangent at pin {i} is the zero vector"),
                ));
            }
            if kinds[i].corner {
                return Err(Error::input(
                    "tangents",
                    format!("pin {i} is a corner: a corner takes no prescribed tangent"),
                ));
            }
            kinds[i].tangent = Some(t / len);
        }
        for &(i, k) in &self.curvatures {
            check_index("curvatures", i, np)?;
            check_vector(&format!("curvatures[{i}]"), k)?;
            if n == 0 {
                return Err(Error::input(
                    "curvatures",
                    "the elastica takes no prescribed curvature (its free end has kappa = 0)",
                ));
            }
            if kinds[i].corner {
                return Err(Error::input(
                    "curvatures",
                    format!("pin {i} is a corner: a corner takes no prescribed curvature"),
                ));
            }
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
        }
        Ok(kinds)
    }
}
