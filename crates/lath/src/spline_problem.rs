//! The statement of a spline through pins in either dimension ([`SplineProblemOf`]), and the
//! checks that do not depend on the dimension.

use crate::problem::{check_finite, check_positive};
use crate::{Energy, Error, MAX_ORDER};

/// The most pins a spline (plane or spatial) may have: a bound on the time of a solve, not on
/// its memory, which grows linearly with the pins (the span system is stored by its band:
/// 10^5 plane pins solve in under 2 GB). More are refused as bad input (key `pins`).
pub const MAX_PINS: usize = 1_000_000;

/// A curve through `pins` in order, each pin a frictionless sliding ring: the curve passes
/// through it, the solver chooses where along the curve (its `pin_s`).
///
/// One statement for both dimensions: `P` is a pin's point and `V` what is prescribed at a pin
/// (a tangent, a curvature). The plane spline is
/// [`SplineProblem`](crate::plane::spline::SplineProblem) (`[f64; 2]` points, tangent angles
/// and signed curvatures), the spatial one
/// [`SpaceSplineProblem`](crate::space::spline::SpaceSplineProblem) (`DVec3` points, tangent
/// directions and curvature vectors).
///
/// ```
/// use lath::plane::spline::SplineProblem;
/// let problem = SplineProblem {
///     pins: vec![[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]],
///     tangents: vec![(0, 0.3)],
///     ..SplineProblem::default()
/// };
/// assert_eq!(problem.spans(), 2);
/// assert_eq!((problem.stiffness, problem.tension, problem.length), (1.0, 0.0, None));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SplineProblemOf<P, V> {
    /// The points the curve passes through, in order (at least two).
    pub pins: Vec<P>,
    /// Whether the curve closes (from the last pin back to the first).
    pub closed: bool,
    /// Pins where the tangent may break (indices into `pins`; interior pins of an open curve,
    /// any pin when closed).
    pub corners: Vec<usize>,
    /// Prescribed tangents `(pin, tangent)`, the pin carrying the moment reaction: in the plane
    /// the tangent angle in radians; in space a direction (normalised; the zero vector is
    /// refused).
    pub tangents: Vec<(usize, V)>,
    /// Prescribed curvatures `(pin, curvature)` (order >= 1): in the plane the signed `kappa`;
    /// in space the curvature vector `K = T'`, only at a pin whose tangent is prescribed too
    /// and perpendicular to it (to `1e-9` relative): the curvature vector fixes both the
    /// curvature and the osculating plane, which has no meaning while the tangent is free.
    pub curvatures: Vec<(usize, V)>,
    /// Energy measure (elastica and order `n`; DES-alt is not available for splines).
    pub energy: Energy,
    /// Bending stiffness `beta > 0`.
    pub stiffness: f64,
    /// `tension >= 0` adds `tension * length` to the energy.
    pub tension: f64,
    /// The total length, if given (else free).
    pub length: Option<f64>,
}

impl<P, V> Default for SplineProblemOf<P, V> {
    fn default() -> Self {
        SplineProblemOf {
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

/// Whether pin `i` of `np` leaves its side of a span free: a corner (`corner`), or an end of an
/// open curve where nothing is prescribed (`held`: a tangent or a curvature).
pub(crate) fn free_side(corner: bool, held: bool, closed: bool, i: usize, np: usize) -> bool {
    corner || (!closed && (i == 0 || i + 1 == np) && !held)
}

/// `i` names a pin (key `key`) of `np`.
pub(crate) fn check_index(key: &str, i: usize, np: usize) -> Result<(), Error> {
    if i >= np {
        return Err(Error::input(
            key,
            format!("pin index {i} is out of range (there are {np} pins, from 0)"),
        ));
    }
    Ok(())
}

/// What a spline problem prescribes at its pins.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Prescribed {
    /// [`SplineProblemOf::tangents`].
    Tangent,
    /// [`SplineProblemOf::curvatures`].
    Curvature,
}

impl<P, V: Copy> SplineProblemOf<P, V> {
    /// Checks the prescribed `(pin, value)`s of `what` in order, each: the pin index, then
    /// `value(i, v)` (the dimension's checks of the value), for a curvature that the energy
    /// has one (order `n > 0`), that the pin is no corner (`corner[i]`), and last `set(i, v)`
    /// (which records it, after checks of its own).
    pub(crate) fn check_prescribed(
        &self,
        what: Prescribed,
        n: usize,
        corner: &[bool],
        value: impl Fn(usize, V) -> Result<(), Error>,
        mut set: impl FnMut(usize, V) -> Result<(), Error>,
    ) -> Result<(), Error> {
        let (key, items, noun) = match what {
            Prescribed::Tangent => ("tangents", &self.tangents, "tangent"),
            Prescribed::Curvature => ("curvatures", &self.curvatures, "curvature"),
        };
        for &(i, v) in items {
            check_index(key, i, self.pins.len())?;
            value(i, v)?;
            if what == Prescribed::Curvature && n == 0 {
                return Err(Error::input(
                    key,
                    "the elastica takes no prescribed curvature (its free end has kappa = 0)",
                ));
            }
            if corner[i] {
                return Err(Error::input(
                    key,
                    format!("pin {i} is a corner: a corner takes no prescribed {noun}"),
                ));
            }
            set(i, v)?;
        }
        Ok(())
    }
}

impl<P, V> SplineProblemOf<P, V> {
    /// Number of spans: `pins` for a closed curve, `pins - 1` for an open one.
    pub fn spans(&self) -> usize {
        span_count(self.pins.len(), self.closed)
    }

    /// Checks the rules that do not depend on the dimension, with span chords `chord(j)` and
    /// coordinates up to `scale` in size (after the coordinates were checked finite): the
    /// energy order `n` and the corner flags of the pins.
    pub(crate) fn check_common(
        &self,
        chord: impl Fn(usize) -> f64,
        scale: f64,
    ) -> Result<(usize, Vec<bool>), Error> {
        let np = self.pins.len();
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
        let spans = self.spans();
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
        for &c in &self.corners {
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
