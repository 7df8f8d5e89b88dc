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

/// The spans of a curve through `pins` pins: one per pin when closed, one fewer when open.
pub(crate) fn span_count(pins: usize, closed: bool) -> usize {
    if closed {
        pins
    } else {
        pins.saturating_sub(1)
    }
}

/// What holds a pin (resolved from the problem).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PinKind {
    pub corner: bool,
    pub angle: Option<f64>,
    pub curvature: Option<f64>,
}

/// The most pins a spline (plane or spatial) may have: a bound on the time of a solve, not on
/// its memory, which grows linearly with the pins (the span system is stored by its band:
/// 10^5 plane pins solve in a few hundred MB). More are refused as bad input (key `pins`).
pub const MAX_PINS: usize = 1_000_000;

/// The keys of a spline problem whatever the dimension of its pins.
pub(crate) struct Common<'a> {
    pub closed: bool,
    pub corners: &'a [usize],
    pub energy: Energy,
    pub stiffness: f64,
    pub tension: f64,
    pub length: Option<f64>,
}

/// `i` names a pin (key `key`).
pub(crate) fn check_index(key: &str, i: usize, np: usize) -> Result<(), Error> {
    if i >= np {
        return Err(Error::input(
            key,
            format!("pin index {i} is out of range (there are {np} pins, from 0)"),
        ));
    }
    Ok(())
}

impl Common<'_> {
    /// Checks the rules that do not depend on the dimension, for `np` pins with span chords
    /// `chord(j)` and coordinates up to `scale` in size (after the coordinates were checked
    /// finite): the energy order `n` and the corner flags of the pins.
    pub(crate) fn check(
        &self,
        np: usize,
        chord: impl Fn(usize) -> f64,
        scale: f64,
    ) -> Result<(usize, Vec<bool>), Error> {
        if np < 2 {
            return Err(Error::input(
                "pins",
                format!("at least two pins are needed, got {np}"),
            ));
        }
        if np > MAX_PINS {
            return Err(Error::input(
                "pins",
                format!("at most {MAX_PINS} pins are supported, got {np}"),
            ));
        }
        if self.closed && np < 3 {
            return Err(Error::input(
                "pins",
                "a closed curve needs at least three pins",
            ));
        }
        let spans = if self.closed { np } else { np - 1 };
        let scale = scale.max(f64::MIN_POSITIVE);
        for j in 0..spans {
            if chord(j) <= 1e-12 * scale {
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
        let mut corner = vec![false; np];
        for &c in self.corners {
            check_index("corners", c, np)?;
            if !self.closed && (c == 0 || c + 1 == np) {
                return Err(Error::input(
                    "corners",
                    format!("pin {c} is an end of the open curve, not a corner"),
                ));
            }
            corner[c] = true;
        }
        if let Some(l) = self.length {
            check_positive("length", l)?;
            let chords: f64 = (0..spans).map(&chord).sum();
            if l < chords * (1.0 - 1e-12) {
                return Err(Error::input(
                    "length",
                    format!("must be at least the polygon through the pins, {chords}, got {l}"),
                ));
            }
        }
        Ok((n, corner))
    }
}

impl SplineProblem {
    /// Number of spans: `pins` for a closed curve, `pins - 1` for an open one.
    pub fn spans(&self) -> usize {
        span_count(self.pins.len(), self.closed)
    }

    /// Checks the input and resolves what holds each pin.
    pub(crate) fn check(&self) -> Result<Vec<PinKind>, Error> {
        for (i, p) in self.pins.iter().enumerate() {
            check_finite(format_args!("pins[{i}].x"), p[0])?;
            check_finite(format_args!("pins[{i}].y"), p[1])?;
        }
        let np = self.pins.len();
        let chord = |j: usize| {
            let (a, b) = (self.pins[j], self.pins[(j + 1) % np]);
            (a[0] - b[0]).hypot(a[1] - b[1])
        };
        let scale = self
            .pins
            .iter()
            .fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()));
        let common = Common {
            closed: self.closed,
            corners: &self.corners,
            energy: self.energy,
            stiffness: self.stiffness,
            tension: self.tension,
            length: self.length,
        };
        let (n, corner) = common.check(np, chord, scale)?;
        let mut kinds: Vec<PinKind> = corner
            .into_iter()
            .map(|corner| PinKind {
                corner,
                angle: None,
                curvature: None,
            })
            .collect();
        for &(i, a) in &self.tangents {
            check_index("tangents", i, np)?;
            check_finite(format_args!("tangents[{i}]"), a)?;
            if kinds[i].corner {
                return Err(Error::input(
                    "tangents",
                    format!("pin {i} is a corner: a corner takes no prescribed tangent"),
                ));
            }
            kinds[i].angle = Some(a);
        }
        for &(i, k) in &self.curvatures {
            check_index("curvatures", i, np)?;
            check_finite(format_args!("curvatures[{i}]"), k)?;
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
        Ok(kinds)
    }
}
