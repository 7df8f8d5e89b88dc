//! The statement of a spatial spline through pins, and its checks.

use crate::problem::{check_finite, check_positive};
use crate::space::DVec3;
use crate::{Energy, Error, MAX_ORDER};

/// A spatial curve through `pins` in order, each pin a frictionless sliding ring: the curve
/// passes through it, the solver chooses where along the curve (its `pin_s`). The spatial
/// counterpart of [`crate::spline::SplineProblem`].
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
        check_finite(&format!("{key}.{c}"), x)?;
    }
    Ok(())
}

fn index(key: &str, i: usize, np: usize) -> Result<(), Error> {
    if i >= np {
        return Err(Error::input(
            key,
            format!("pin index {i} is out of range (there are {np} pins, from 0)"),
        ));
    }
    Ok(())
}

impl SpaceSplineProblem {
    /// Number of spans: `pins` for a closed curve, `pins - 1` for an open one.
    pub fn spans(&self) -> usize {
        if self.closed {
            self.pins.len()
        } else {
            self.pins.len().saturating_sub(1)
        }
    }

    /// The chord of span `j`.
    pub(crate) fn chord(&self, j: usize) -> f64 {
        let np = self.pins.len();
        (self.pins[(j + 1) % np] - self.pins[j]).length()
    }

    /// Checks the input and resolves what holds each pin (the same rules as the plane's
    /// [`crate::spline::SplineProblem`], written for vectors).
    pub(crate) fn check(&self) -> Result<Vec<PinKind>, Error> {
        let np = self.pins.len();
        if np < 2 {
            return Err(Error::input(
                "pins",
                format!("at least two pins are needed, got {np}"),
            ));
        }
        if self.closed && np < 3 {
            return Err(Error::input(
                "pins",
                "a closed curve needs at least three pins",
            ));
        }
        for (i, p) in self.pins.iter().enumerate() {
            check_vector(&format!("pins[{i}]"), *p)?;
        }
        let spans = self.spans();
        let scale = self
            .pins
            .iter()
            .fold(0.0f64, |m, p| m.max(p.abs().max_element()))
            .max(f64::MIN_POSITIVE);
        for j in 0..spans {
            if self.chord(j) <= 1e-12 * scale {
                return Err(Error::input(
                    "pins",
                    format!(
                        "pins {j} and {} coincide: consecutive pins must differ",
                        (j + 1) % np
                    ),
                ));
            }
        }
        check_positive("stiffness", self.stiffness)?;
        check_finite("tension", self.tension)?;
        if self.tension < 0.0 {
            return Err(Error::input(
                "tension",
                format!("must be >= 0, got {}", self.tension),
            ));
        }
        let n = match self.energy {
            Energy::Order(n) if n <= MAX_ORDER => n,
            Energy::Order(n) => {
                return Err(Error::input(
                    "order",
                    format!("at most {MAX_ORDER} is supported, got {n}"),
                ))
            }
            Energy::DesAlt => {
                return Err(Error::input(
                    "energy",
                    "des-alt splines are not available: use des, elastica or order-n",
                ))
            }
        };
        let mut kinds = vec![
            PinKind {
                corner: false,
                tangent: None,
                curvature: None,
            };
            np
        ];
        let open_end = |i: usize| !self.closed && (i == 0 || i + 1 == np);
        for &c in &self.corners {
            index("corners", c, np)?;
            if open_end(c) {
                return Err(Error::input(
                    "corners",
                    format!("pin {c} is an end of the open curve, not a corner"),
                ));
            }
            kinds[c].corner = true;
        }
        for &(i, t) in &self.tangents {
            index("tangents", i, np)?;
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
            index("curvatures", i, np)?;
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
        if let Some(l) = self.length {
            check_positive("length", l)?;
            let chords: f64 = (0..spans).map(|j| self.chord(j)).sum();
            if l < chords * (1.0 - 1e-12) {
                return Err(Error::input(
                    "length",
                    format!("must be at least the polygon through the pins, {chords}, got {l}"),
                ));
            }
        }
        Ok(kinds)
    }
}
