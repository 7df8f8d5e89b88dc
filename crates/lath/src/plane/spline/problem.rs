//! The statement of a spline through pins.

use crate::problem::check_finite;
use crate::spline_problem::Prescribed;
// The guess and the system count spans by it.
pub(crate) use crate::spline_problem::span_count;
use crate::{Error, SplineProblemOf};

/// A plane curve through `pins` in order (see [`SplineProblemOf`]): `[f64; 2]` pins, tangent
/// angles (radians) and signed curvatures.
pub type SplineProblem = SplineProblemOf<[f64; 2], f64>;

/// What holds a pin (resolved from the problem).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PinKind {
    pub corner: bool,
    pub angle: Option<f64>,
    pub curvature: Option<f64>,
}

impl SplineProblem {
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
        let (n, corner) = self.check_common(chord, scale)?;
        let mut kinds: Vec<PinKind> = corner
            .iter()
            .map(|&corner| PinKind {
                corner,
                angle: None,
                curvature: None,
            })
            .collect();
        let finite =
            |key: &'static str| move |i: usize, v: f64| check_finite(format_args!("{key}[{i}]"), v);
        self.check_prescribed(
            Prescribed::Tangent,
            n,
            &corner,
            finite("tangents"),
            |i, a| {
                kinds[i].angle = Some(a);
                Ok(())
            },
        )?;
        self.check_prescribed(
            Prescribed::Curvature,
            n,
            &corner,
            finite("curvatures"),
            |i, k| {
                kinds[i].curvature = Some(k);
                Ok(())
            },
        )?;
        Ok(kinds)
    }
}
