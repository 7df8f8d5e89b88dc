//! The statement of a spline through pins.

use crate::problem::{check_finite, check_positive};
use crate::{Energy, Error, MAX_ORDER};

/// A plane curve through `pins` in order, each pin a frictionless sliding ring: the curve
/// passes through it, the solver chooses where along the curve (its `pin_s`).
#[derive(Clone, Debug, PartialEq)]
pub struct SplineProblem {
    /// The points the curve passes through, in order (at least two).
    pub pins: Vec<[f64; 2]>,
    /// Whether the curve closes (from the last pin back to the first).
    pub closed: bool,
    /// Pins where the tangent may break (indices into `pins`; interior pins of an open curve).
    pub corners: Vec<usize>,
    /// Prescribed tangent angles `(pin, radians)`; the pin carries the moment reaction.
    pub tangents: Vec<(usize, f64)>,
    /// Prescribed curvatures `(pin, kappa)` (order >= 1).
    pub curvatures: Vec<(usize, f64)>,
    /// Energy measure (elastica and order `n`; DES-alt is not available for splines).
    pub energy: Energy,
    /// Bending stiffness `beta > 0`.
    pub stiffness: f64,
    /// `tension >= 0` adds `tension * length` to the energy.
    pub tension: f64,
    /// The total length, if given (else free).
    pub length: Option<f64>,
}

impl Default for SplineProblem {
    fn default() -> Self {
        SplineProblem {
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

/// What holds a pin (resolved from the problem).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PinKind {
    pub corner: bool,
    pub angle: Option<f64>,
    pub curvature: Option<f64>,
}

impl SplineProblem {
    /// Number of spans: `pins` for a closed curve, `pins - 1` for an open one.
    pub fn spans(&self) -> usize {
        if self.closed {
            self.pins.len()
        } else {
            self.pins.len().saturating_sub(1)
        }
    }

    /// Checks the input and resolves what holds each pin.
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
            check_finite(&format!("pins[{i}].x"), p[0])?;
            check_finite(&format!("pins[{i}].y"), p[1])?;
        }
        let spans = self.spans();
        let scale = self
            .pins
            .iter()
            .fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()))
            .max(f64::MIN_POSITIVE);
        for j in 0..spans {
            let (a, b) = (self.pins[j], self.pins[(j + 1) % np]);
            if (a[0] - b[0]).hypot(a[1] - b[1]) <= 1e-12 * scale {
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
                angle: None,
                curvature: None,
            };
            np
        ];
        let open_end = |i: usize| !self.closed && (i == 0 || i + 1 == np);
        for &c in &self.corners {
            if c >= np {
                return Err(Error::input(
                    "corners",
                    format!("pin index {c} is out of range (there are {np} pins, from 0)"),
                ));
            }
            if open_end(c) {
                return Err(Error::input(
                    "corners",
                    format!("pin {c} is an end of the open curve, not a corner"),
                ));
            }
            kinds[c].corner = true;
        }
        for &(i, a) in &self.tangents {
            if i >= np {
                return Err(Error::input(
                    "tangents",
                    format!("pin index {i} is out of range (there are {np} pins, from 0)"),
                ));
            }
            check_finite(&format!("tangents[{i}]"), a)?;
            if kinds[i].corner {
                return Err(Error::input(
                    "tangents",
                    format!("pin {i} is a corner: a corner takes no prescribed tangent"),
                ));
            }
            kinds[i].angle = Some(a);
        }
        for &(i, k) in &self.curvatures {
            if i >= np {
                return Err(Error::input(
                    "curvatures",
                    format!("pin index {i} is out of range (there are {np} pins, from 0)"),
                ));
            }
            check_finite(&format!("curvatures[{i}]"), k)?;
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
            kinds[i].curvature = Some(k);
        }
        if let Some(l) = self.length {
            check_positive("length", l)?;
            let chords: f64 = (0..spans)
                .map(|j| {
                    let (a, b) = (self.pins[j], self.pins[(j + 1) % np]);
                    (a[0] - b[0]).hypot(a[1] - b[1])
                })
                .sum();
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
