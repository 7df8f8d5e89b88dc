//! The output model: a [`lath::Solution`] as data, sampled ([`Output`]); the JSON contract
//! for other tools, the source of every format ([`crate::render`]) and of the plots, and what
//! a JSON result reads back into ([`Output::from_json`]).
//!
//! Samples are uniform in arc length (the problem file's `samples`), or adaptive where a
//! chord tolerance is given ([`crate::Sampling`]). A plane spline's samples pass through its
//! pins: every `pin_s[j]` is merged in exactly ([`with_pins`]).
//!
//! A plane curve is a [`PlaneOutput`], a spatial one a [`SpaceOutput`]: their JSON differs in
//! the per-sample keys (and `point` has 2 or 3 components), so a reader tells them apart by
//! the presence of `torque`.

mod pins;
mod plane;
mod space;

pub use pins::{pin_rows, with_pins};
pub use plane::PlaneOutput;
pub use space::{SpaceOutput, TORSION_CUTOFF};

use lath::space::DVec3;
use lath::{Curve, Energy, PlaneCurve, Report, Solution};
use serde::{Deserialize, Serialize};

use crate::sampling::Sampling;
use crate::Error;

/// Which computation produced a result, as the JSON names it (`method`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// A spectral boundary value solver (`lath::plane::bvp`, `lath::space::bvp`), or a spline
    /// through pins.
    Solve,
    /// A march from start data (`lath::plane::march`, `lath::space::march`).
    March,
    /// The finite elements of `lath::space::fem`.
    Fem,
}

impl Method {
    /// `"solve"`, `"march"` or `"fem"`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Solve => "solve",
            Method::March => "march",
            Method::Fem => "fem",
        }
    }
}

impl From<lath::Method> for Method {
    fn from(m: lath::Method) -> Self {
        match m {
            lath::Method::March => Method::March,
            lath::Method::Fem => Method::Fem,
            _ => Method::Solve,
        }
    }
}

/// A computed curve as data, plane or spatial.
#[derive(Clone, Debug, PartialEq)]
pub enum Output {
    /// A plane result.
    Plane(PlaneOutput),
    /// A spatial result.
    Space(SpaceOutput),
}

impl Output {
    /// `solution` sampled at `samples` points uniform in arc length (fewer than 2 are taken
    /// as 2; a plane spline's pins merged in).
    pub fn new(solution: &Solution, samples: usize) -> Self {
        let n = samples.max(2);
        let length = solution.curve.length();
        let s: Vec<f64> = (0..n).map(|i| length * i as f64 / (n - 1) as f64).collect();
        Self::at(solution, &s)
    }

    /// `solution` sampled as `sampling` says (an input error for a bad chord tolerance).
    pub fn sampled(solution: &Solution, sampling: &Sampling) -> Result<Self, Error> {
        Ok(Self::at(
            solution,
            &sampling.curve_positions(&solution.curve)?,
        ))
    }

    /// `solution` sampled at the arc lengths `s` (in order); a plane spline's pins are merged
    /// in ([`with_pins`]).
    pub fn at(solution: &Solution, s: &[f64]) -> Self {
        let header = Header::of(solution);
        match &solution.curve {
            Curve::Plane(c) => Output::Plane(match header.pin_s {
                Some(pin_s) => PlaneOutput::at(&header, c, &with_pins(s, pin_s, c.length())),
                None => PlaneOutput::at(&header, c, s),
            }),
            Curve::Space(c) => Output::Space(SpaceOutput::at(&header, c, s)),
        }
    }

    /// Whether every number is finite (an undefined torsion does not count).
    pub fn is_finite(&self) -> bool {
        match self {
            Output::Plane(o) => o.is_finite(),
            Output::Space(o) => o.is_finite(),
        }
    }

    /// Pretty-printed JSON with a final newline. Numbers are written in the shortest form that
    /// reads back to the same `f64`; non-finite ones as `null`.
    pub fn to_json(&self) -> String {
        match self {
            Output::Plane(o) => o.to_json(),
            Output::Space(o) => o.to_json(),
        }
    }

    /// Compact JSON on one line, without a newline (one line of `lath batch`).
    pub fn to_json_line(&self) -> String {
        let mut out = Vec::new();
        self.write_json_line(&mut out);
        String::from_utf8(out).expect("JSON is UTF-8")
    }

    /// [`Output::to_json_line`] appended to `out` (room reserved for it first).
    pub fn write_json_line(&self, out: &mut Vec<u8>) {
        let (numbers, notes) = match self {
            Output::Plane(o) => {
                let pins = o.pin_s.as_ref().map_or(0, Vec::len);
                let forces = o.span_forces.as_ref().map_or(0, Vec::len);
                (9 * o.s.len() + pins + 2 * forces, &o.notes)
            }
            Output::Space(o) => {
                let pins = o.pin_s.as_ref().map_or(0, Vec::len);
                let forces = o.span_forces.as_ref().map_or(0, Vec::len);
                (20 * o.s.len() + pins + 3 * forces, &o.notes)
            }
        };
        // 24 bytes a number (the longest shortest round-trip form and a comma) and a
        // kilobyte for the keys and scalars
        out.reserve(1024 + 24 * numbers + notes.iter().map(|n| n.len() + 8).sum::<usize>());
        match self {
            Output::Plane(o) => serde_json::to_writer(out, o),
            Output::Space(o) => serde_json::to_writer(out, o),
        }
        .expect("an Output always serialises");
    }

    /// CSV, one row per sample (see [`PlaneOutput::to_csv`], [`SpaceOutput::to_csv`]).
    pub fn to_csv(&self) -> String {
        match self {
            Output::Plane(o) => o.to_csv(),
            Output::Space(o) => o.to_csv(),
        }
    }

    /// The sample points `[x, y, z]` (`z = 0` in the plane).
    pub fn points(&self) -> Vec<[f64; 3]> {
        match self {
            Output::Plane(o) => o.point.iter().map(|p| [p[0], p[1], 0.0]).collect(),
            Output::Space(o) => o.point.clone(),
        }
    }

    /// Whether `text` is a JSON object with the per-sample key `s`, as every result has and
    /// no problem file has.
    pub fn looks_like_json(text: &str) -> bool {
        serde_json::from_str::<serde_json::Value>(text)
            .ok()
            .and_then(|v| v.as_object().map(|o| o.contains_key("s")))
            .unwrap_or(false)
    }

    /// Reads the JSON of a result back: a [`SpaceOutput`] if it has the key `torque`, else a
    /// [`PlaneOutput`]. A missing, unknown or mistyped key is an input error naming it
    /// (`s[3]`, `point[0]`); a syntax error is [`Error::Syntax`]. Non-finite numbers (written
    /// `null`) are read as NaN: check [`Output::is_finite`] before use.
    pub fn from_json(text: &str) -> Result<Self, Error> {
        let value: serde_json::Value = serde_json::from_str(text)
            .map_err(|e| Error::syntax(e.line(), e.column(), e.to_string()))?;
        let space = value.as_object().is_some_and(|o| o.contains_key("torque"));
        let err = |e: serde_path_to_error::Error<serde_json::Error>| {
            let path = e.path().to_string();
            let key = if path == "." || path.is_empty() {
                "output".to_string()
            } else {
                path
            };
            Error::input(key, e.into_inner().to_string())
        };
        if space {
            serde_path_to_error::deserialize(value)
                .map(Output::Space)
                .map_err(err)
        } else {
            serde_path_to_error::deserialize(value)
                .map(Output::Plane)
                .map_err(err)
        }
    }
}

/// What an output says besides its samples: the parts of a [`Solution`] but its curve, so
/// that a curve of any type ([`PlaneCurve`], [`lath::space::SpaceCurve`]) can be sampled with
/// them ([`PlaneOutput::at`], [`SpaceOutput::at`], [`crate::format::render_plane`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Header<'a> {
    /// How the curve was computed.
    pub method: Method,
    /// The energy measure.
    pub energy_kind: Energy,
    /// Bending stiffness `beta`.
    pub stiffness: f64,
    /// The strain energy.
    pub energy: f64,
    /// The constant internal force (`z = 0` in the plane).
    pub force: DVec3,
    /// The torque about the tangent (spatial only).
    pub torque: f64,
    /// The internal moment at the start, `M(0)` (about `z` in the plane).
    pub moment0: DVec3,
    /// Splines only: the arc length at each pin.
    pub pin_s: Option<&'a [f64]>,
    /// Splines only: the constant force of each span.
    pub span_forces: Option<&'a [DVec3]>,
    /// Finite elements only: the worst stretch of the discrete curve.
    pub max_stretch_error: Option<f64>,
    /// Diagnostics.
    pub report: &'a Report,
}

impl<'a> Header<'a> {
    /// The header of `solution`.
    pub(crate) fn of(solution: &'a Solution) -> Self {
        Header {
            method: solution.method.into(),
            energy_kind: solution.energy_kind,
            stiffness: solution.stiffness,
            energy: solution.energy,
            force: solution.force,
            torque: solution.torque,
            moment0: solution.moment0,
            pin_s: solution.pin_s.as_deref(),
            span_forces: solution.span_forces.as_deref(),
            max_stretch_error: solution.max_stretch_error,
            report: &solution.report,
        }
    }
}

/// Pretty-printed JSON with a final newline.
pub(crate) fn pretty<T: Serialize>(out: &T) -> String {
    let mut s = serde_json::to_string_pretty(out).expect("an Output always serialises");
    s.push('\n');
    s
}

/// Reads NaN for `null` (how non-finite numbers are written).
pub(crate) fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}
