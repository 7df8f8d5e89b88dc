//! Problem files: TOML, or the same schema as JSON.
//!
//! ```toml
//! length = 1.0            # required, > 0
//! stiffness = 1.0         # beta, default 1, > 0
//! energy = "des"          # "des" (default) | "elastica" | "des-alt" | "order-n"; or `order = n`
//! samples = 101           # output samples uniform in arc length, both ends included, >= 2
//! tolerance = 1e-10       # target position accuracy relative to length, in (0, 1)
//!
//! [start]                 # and [end]; every key optional
//! point = [0.0, 0.0]
//! angle = 0.1             # radians; or tangent = [tx, ty] (nonzero)
//! curvature = 0.5         # kappa
//! curvature_rate = 3.0    # kappa'
//! curvature_derivatives = [3.0, 0.0]   # [kappa', kappa'', ...]
//! force = [0.0, 0.0]      # applied force where point is omitted
//! moment = 0.0            # applied moment where angle is omitted
//!
//! [load]                  # march problems only
//! force = [0.0, 0.0]      # the constant internal force F
//! moment = 0.0            # the internal moment at the start, M(0)
//! ```
//!
//! Unknown keys are rejected at every level. Every error names the dotted key at fault
//! (`start.point`, `start.curvature_derivatives[1]`, `samples`); malformed files give the
//! parser's line and column. What `lath::solve` and `lath::march` check themselves (positive
//! length and stiffness, consistent end conditions) is left to them: they report
//! `lath::Error::Input` with the same kind of key.
//!
//! # Tangents
//!
//! `tangent = [tx, ty]` gives the angle `atan2(ty, tx)` at the start. At the end the angle is
//! only known up to a multiple of `2 pi`, and the turning between the ends matters, so the
//! branch is chosen to lie nearest (see [`nearest_branch`])
//! - the start angle, if the start has one (`angle` or `tangent`);
//! - else the chord direction from the start point to the end point, if both are given and
//!   distinct;
//! - else `atan2(ty, tx)` is used as it is.
//!
//! A curve that turns by more than `pi` between its ends needs `angle`, not `tangent`, at
//! its end.

use std::io::Read;
use std::path::Path;

use lath::{End, Energy, MarchProblem, PlaneProblem, MAX_ORDER, N_DERIV};
use serde::Deserialize;

use crate::Error;

/// Samples of the output when the file does not say.
pub const DEFAULT_SAMPLES: usize = 101;
/// The most samples a problem may ask for (a guard against exhausting memory).
pub const MAX_SAMPLES: usize = 1_000_000;
/// Target accuracy relative to the length when the file does not say.
pub const DEFAULT_TOLERANCE: f64 = 1e-10;

/// The syntax of a problem file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputFormat {
    /// TOML (`.toml`).
    Toml,
    /// JSON (`.json`, and standard input).
    Json,
}

impl InputFormat {
    /// The format of the file at `path`: by extension, `.toml` or `.json` (any case); `-`
    /// (standard input) is JSON. Another extension is an input error with key `file`.
    pub fn from_path(path: &Path) -> Result<Self, Error> {
        if path.as_os_str() == "-" {
            return Ok(InputFormat::Json);
        }
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("toml") => Ok(InputFormat::Toml),
            Some("json") => Ok(InputFormat::Json),
            _ => Err(Error::input(
                "file",
                "cannot tell the format: name the file *.toml or *.json (or use - for JSON on \
                 standard input)",
            )),
        }
    }
}

/// A boundary value problem read from a file, for `lath::solve`.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveInput {
    /// The problem.
    pub problem: PlaneProblem,
    /// Output samples, uniform in arc length, both ends included (`>= 2`).
    pub samples: usize,
    /// Target position accuracy relative to the length, in `(0, 1)`.
    pub tolerance: f64,
}

impl SolveInput {
    /// The solver parameters: the file's tolerance, the solver's defaults otherwise.
    pub fn params(&self) -> lath::solve::Params {
        lath::solve::Params {
            tolerance: self.tolerance,
            ..lath::solve::Params::default()
        }
    }
}

/// A marching problem read from a file, for `lath::march`.
#[derive(Clone, Debug, PartialEq)]
pub struct MarchInput {
    /// The start data and loads.
    pub problem: MarchProblem,
    /// Output samples, uniform in arc length, both ends included (`>= 2`).
    pub samples: usize,
    /// Target accuracy relative to the length, in `(0, 1)`.
    pub tolerance: f64,
}

impl MarchInput {
    /// The integrator parameters: the file's tolerance, the integrator's defaults otherwise.
    pub fn params(&self) -> lath::march::Params {
        // The update keeps this compiling when the integrator gains parameters.
        #[allow(clippy::needless_update)]
        lath::march::Params {
            tolerance: self.tolerance,
            ..lath::march::Params::default()
        }
    }
}

/// Either kind of problem.
#[derive(Clone, Debug, PartialEq)]
// A problem is parsed, solved and dropped: boxing would buy nothing.
#[allow(clippy::large_enum_variant)]
pub enum ProblemInput {
    /// A boundary value problem (no `load`).
    Solve(SolveInput),
    /// A marching problem (has `load`).
    March(MarchInput),
}

// ---------------------------------------------------------------------------------------------
// The raw schema.

/// A TOML table or JSON object holding `T`. Serde's derived structs also accept a sequence of
/// their fields in order; a problem file must name its keys, so only maps are taken.
struct Table<T>(T);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Table<T> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct MapOnly<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> serde::de::Visitor<'de> for MapOnly<T> {
            type Value = T;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table of named keys")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<T, A::Error> {
                T::deserialize(serde::de::value::MapAccessDeserializer::new(map))
            }
        }
        d.deserialize_map(MapOnly(std::marker::PhantomData))
            .map(Table)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProblem {
    length: Option<f64>,
    stiffness: Option<f64>,
    energy: Option<String>,
    order: Option<f64>,
    samples: Option<f64>,
    tolerance: Option<f64>,
    start: Option<Table<RawEnd>>,
    end: Option<Table<RawEnd>>,
    load: Option<Table<RawLoad>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawEnd {
    point: Option<Vec<f64>>,
    angle: Option<f64>,
    tangent: Option<Vec<f64>>,
    curvature: Option<f64>,
    curvature_rate: Option<f64>,
    curvature_derivatives: Option<Vec<f64>>,
    force: Option<Vec<f64>>,
    moment: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawLoad {
    force: Option<Vec<f64>>,
    moment: Option<f64>,
}

// ---------------------------------------------------------------------------------------------
// Entry points.

/// Reads a file, or standard input for `-`.
pub fn read_text(path: &Path) -> Result<String, Error> {
    if path.as_os_str() == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .map_err(|e| Error::io(path, e))?;
        Ok(s)
    } else {
        std::fs::read_to_string(path).map_err(|e| Error::io(path, e))
    }
}

/// Reads a boundary value problem from `path` (format by extension, `-` for JSON on stdin).
pub fn read_solve(path: &Path) -> Result<SolveInput, Error> {
    let format = InputFormat::from_path(path)?;
    parse_solve(&read_text(path)?, format)
}

/// Reads a marching problem from `path` (format by extension, `-` for JSON on stdin).
pub fn read_march(path: &Path) -> Result<MarchInput, Error> {
    let format = InputFormat::from_path(path)?;
    parse_march(&read_text(path)?, format)
}

/// Parses a boundary value problem. A `load` table is an error (it belongs to march problems).
pub fn parse_solve(text: &str, format: InputFormat) -> Result<SolveInput, Error> {
    to_solve(parse_raw(text, format)?)
}

/// Parses a marching problem. An `end` table is an error, and so are `force` and `moment` in
/// `start` (a march takes its loads from `load`).
pub fn parse_march(text: &str, format: InputFormat) -> Result<MarchInput, Error> {
    to_march(parse_raw(text, format)?)
}

/// Parses either kind: a problem with a `load` table is a march problem, any other a solve
/// problem (the rule of `lath batch`).
pub fn parse_any(text: &str, format: InputFormat) -> Result<ProblemInput, Error> {
    let raw = parse_raw(text, format)?;
    if raw.load.is_some() {
        to_march(raw).map(ProblemInput::March)
    } else {
        to_solve(raw).map(ProblemInput::Solve)
    }
}

/// Shifts `angle` by the multiple of `2 pi` that brings it nearest to `reference`.
pub fn nearest_branch(angle: f64, reference: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    angle + tau * ((reference - angle) / tau).round()
}

// ---------------------------------------------------------------------------------------------
// Parsing.

fn parse_raw(text: &str, format: InputFormat) -> Result<RawProblem, Error> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.trim().is_empty() {
        return Err(Error::input(
            "length",
            "the problem is empty: it needs at least `length`",
        ));
    }
    match format {
        InputFormat::Json => {
            let mut de = serde_json::Deserializer::from_str(text);
            let Table(raw) = serde_path_to_error::deserialize(&mut de).map_err(|e| {
                let path = e.path().to_string();
                json_error(&path, e.into_inner())
            })?;
            de.end().map_err(|e| json_error(".", e))?;
            Ok(raw)
        }
        InputFormat::Toml => {
            let de = toml::Deserializer::parse(text).map_err(|e| toml_syntax(text, &e))?;
            let Table(raw) = serde_path_to_error::deserialize(de).map_err(|e| {
                let path = e.path().to_string();
                data_error(&path, e.into_inner().message())
            })?;
            Ok(raw)
        }
    }
}

fn json_error(path: &str, e: serde_json::Error) -> Error {
    use serde_json::error::Category;
    let full = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    let message = full.strip_suffix(&suffix).unwrap_or(&full).to_string();
    match e.classify() {
        Category::Syntax | Category::Eof | Category::Io => Error::Syntax {
            line: e.line(),
            column: e.column(),
            message,
        },
        Category::Data => data_error(path, &message),
    }
}

fn toml_syntax(text: &str, e: &toml::de::Error) -> Error {
    let (line, column) = match e.span() {
        Some(span) => line_column(text, span.start),
        None => (1, 1),
    };
    Error::Syntax {
        line,
        column,
        message: e.message().trim().to_string(),
    }
}

/// 1-based line and column (in characters) of byte offset `at`.
fn line_column(text: &str, at: usize) -> (usize, usize) {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[start..].chars().count() + 1)
}

/// An error of the data model (wrong type, unknown or duplicate key) at `path`.
fn data_error(path: &str, message: &str) -> Error {
    let message = message.trim();
    let top = path == "." || path.is_empty();
    // serde reports unknown and duplicate keys from the table that holds them (or from the
    // key itself, depending on the format): name the key in both cases.
    for prefix in ["unknown field `", "duplicate field `"] {
        if let Some(field) = message
            .strip_prefix(prefix)
            .and_then(|rest| rest.split('`').next())
        {
            let key = if top {
                field.to_string()
            } else if path == field || path.ends_with(&format!(".{field}")) {
                path.to_string()
            } else {
                format!("{path}.{field}")
            };
            return Error::input(key, message);
        }
    }
    let key = if top { "problem" } else { path };
    Error::input(key, message)
}

// ---------------------------------------------------------------------------------------------
// Checking and conversion.

fn finite(key: &str, v: f64) -> Result<f64, Error> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::input(
            key,
            format!("must be a finite number, got {v}"),
        ))
    }
}

fn vec2(key: &str, v: &[f64]) -> Result<[f64; 2], Error> {
    match v.len() {
        2 => {}
        3 => {
            return Err(Error::input(
                key,
                "3D problems are not supported yet: give [x, y]",
            ))
        }
        n => {
            return Err(Error::input(
                key,
                format!("expected 2 numbers [x, y], got {n}"),
            ))
        }
    }
    Ok([
        finite(&format!("{key}.x"), v[0])?,
        finite(&format!("{key}.y"), v[1])?,
    ])
}

/// The settings shared by both kinds of problem.
struct Common {
    length: f64,
    stiffness: f64,
    energy: Energy,
    samples: usize,
    tolerance: f64,
}

fn common(raw: &RawProblem) -> Result<Common, Error> {
    let length = match raw.length {
        Some(v) => finite("length", v)?,
        None => {
            return Err(Error::input(
                "length",
                "missing: give the arc length of the curve (> 0)",
            ))
        }
    };
    let stiffness = finite("stiffness", raw.stiffness.unwrap_or(1.0))?;
    let energy = energy(raw)?;
    let samples = match raw.samples {
        None => DEFAULT_SAMPLES,
        Some(v) => {
            if !(v.is_finite() && v.fract() == 0.0 && v >= 2.0) {
                return Err(Error::input(
                    "samples",
                    format!("must be an integer >= 2, got {v}"),
                ));
            }
            if v > MAX_SAMPLES as f64 {
                return Err(Error::input(
                    "samples",
                    format!("at most {MAX_SAMPLES} are supported, got {v}"),
                ));
            }
            v as usize
        }
    };
    let tolerance = finite("tolerance", raw.tolerance.unwrap_or(DEFAULT_TOLERANCE))?;
    if !(tolerance > 0.0 && tolerance < 1.0) {
        return Err(Error::input(
            "tolerance",
            format!("must lie in (0, 1), got {tolerance}"),
        ));
    }
    Ok(Common {
        length,
        stiffness,
        energy,
        samples,
        tolerance,
    })
}

fn energy(raw: &RawProblem) -> Result<Energy, Error> {
    match (&raw.energy, raw.order) {
        (Some(_), Some(_)) => Err(Error::input(
            "order",
            "give either `energy` or `order`, not both",
        )),
        (None, None) => Ok(Energy::DES),
        (Some(name), None) => energy_by_name(name),
        (None, Some(n)) => {
            if !(n.is_finite() && n.fract() == 0.0 && n >= 0.0) {
                return Err(Error::input(
                    "order",
                    format!("must be an integer >= 0, got {n}"),
                ));
            }
            if n > MAX_ORDER as f64 {
                return Err(Error::input(
                    "order",
                    format!("at most {MAX_ORDER} is supported, got {n}"),
                ));
            }
            Ok(Energy::Order(n as usize))
        }
    }
}

fn energy_by_name(name: &str) -> Result<Energy, Error> {
    let lower = name.trim().to_ascii_lowercase();
    let bad = || {
        Error::input(
            "energy",
            format!(
                "unknown energy `{name}`: expected \"des\", \"elastica\", \"des-alt\" or \
                 \"order-n\" (n = 0..={MAX_ORDER})"
            ),
        )
    };
    match lower.as_str() {
        "des" => Ok(Energy::DES),
        "elastica" => Ok(Energy::ELASTICA),
        "des-alt" => Ok(Energy::DesAlt),
        other => {
            let n: usize = other
                .strip_prefix("order-")
                .and_then(|n| n.parse().ok())
                .ok_or_else(bad)?;
            if n > MAX_ORDER {
                return Err(bad());
            }
            Ok(Energy::Order(n))
        }
    }
}

/// The curvature derivatives an end gives, `c[j] = kappa^(j)`.
fn curvature(raw: &RawEnd, name: &str) -> Result<[Option<f64>; N_DERIV], Error> {
    let mut c = [None; N_DERIV];
    if let Some(v) = raw.curvature {
        c[0] = Some(finite(&format!("{name}.curvature"), v)?);
    }
    if let Some(v) = raw.curvature_rate {
        c[1] = Some(finite(&format!("{name}.curvature_rate"), v)?);
    }
    if let Some(d) = &raw.curvature_derivatives {
        let key = format!("{name}.curvature_derivatives");
        if d.len() > N_DERIV - 1 {
            return Err(Error::input(
                key,
                format!(
                    "at most {} entries [kappa', ..., d^{}kappa/ds^{}] are supported, got {}",
                    N_DERIV - 1,
                    N_DERIV - 1,
                    N_DERIV - 1,
                    d.len()
                ),
            ));
        }
        for (i, v) in d.iter().enumerate() {
            let key = format!("{key}[{i}]");
            let v = finite(&key, *v)?;
            if i == 0 && raw.curvature_rate.is_some() {
                return Err(Error::input(
                    key,
                    format!("clashes with `{name}.curvature_rate`: both give kappa'"),
                ));
            }
            c[i + 1] = Some(v);
        }
    }
    Ok(c)
}

/// The angle an end gives directly, and its tangent vector if it gives one instead.
fn angle_or_tangent(raw: &RawEnd, name: &str) -> Result<(Option<f64>, Option<[f64; 2]>), Error> {
    let angle = raw
        .angle
        .map(|a| finite(&format!("{name}.angle"), a))
        .transpose()?;
    let tangent = match &raw.tangent {
        None => None,
        Some(t) => {
            let key = format!("{name}.tangent");
            if angle.is_some() {
                return Err(Error::input(
                    key,
                    format!("give either `{name}.angle` or `{name}.tangent`, not both"),
                ));
            }
            let t = vec2(&key, t)?;
            if t == [0.0, 0.0] {
                return Err(Error::input(key, "must be nonzero"));
            }
            Some(t)
        }
    };
    Ok((angle, tangent))
}

fn plane_end(raw: &RawEnd, name: &str) -> Result<(End, Option<[f64; 2]>), Error> {
    let point = raw
        .point
        .as_deref()
        .map(|p| vec2(&format!("{name}.point"), p))
        .transpose()?;
    let force = raw
        .force
        .as_deref()
        .map(|f| vec2(&format!("{name}.force"), f))
        .transpose()?;
    let (angle, tangent) = angle_or_tangent(raw, name)?;
    let moment = raw
        .moment
        .map(|m| finite(&format!("{name}.moment"), m))
        .transpose()?;
    let curvature = curvature(raw, name)?;
    Ok((
        End {
            point,
            force,
            angle,
            moment,
            curvature,
        },
        tangent,
    ))
}

fn atan2(t: [f64; 2]) -> f64 {
    t[1].atan2(t[0])
}

fn to_solve(raw: RawProblem) -> Result<SolveInput, Error> {
    if raw.load.is_some() {
        return Err(Error::input(
            "load",
            "only march problems take [load]: a boundary value problem gives its applied \
             loads as `force` and `moment` in [start] or [end]",
        ));
    }
    let c = common(&raw)?;
    let (mut start, start_tangent) =
        plane_end(&raw.start.map(|t| t.0).unwrap_or_default(), "start")?;
    let (mut end, end_tangent) = plane_end(&raw.end.map(|t| t.0).unwrap_or_default(), "end")?;
    if let Some(t) = start_tangent {
        start.angle = Some(atan2(t));
    }
    if let Some(t) = end_tangent {
        let a = atan2(t);
        let chord = match (start.point, end.point) {
            (Some(p), Some(q)) if p != q => Some((q[1] - p[1]).atan2(q[0] - p[0])),
            _ => None,
        };
        end.angle = Some(match start.angle.or(chord) {
            Some(reference) => nearest_branch(a, reference),
            None => a,
        });
    }
    Ok(SolveInput {
        problem: PlaneProblem {
            length: c.length,
            stiffness: c.stiffness,
            energy: c.energy,
            start,
            end,
        },
        samples: c.samples,
        tolerance: c.tolerance,
    })
}

fn to_march(raw: RawProblem) -> Result<MarchInput, Error> {
    if raw.end.is_some() {
        return Err(Error::input(
            "end",
            "a march problem takes start data and [load] only: remove [end] (or solve the \
             boundary value problem with `lath solve`)",
        ));
    }
    let c = common(&raw)?;
    let n = c.energy.order();
    let s = raw.start.map(|t| t.0).unwrap_or_default();
    if s.force.is_some() {
        return Err(Error::input(
            "start.force",
            "a march problem takes its force from [load]: use `load.force`",
        ));
    }
    if s.moment.is_some() {
        return Err(Error::input(
            "start.moment",
            "a march problem takes its moment from [load]: use `load.moment`",
        ));
    }
    let point = match &s.point {
        Some(p) => vec2("start.point", p)?,
        None => [0.0, 0.0],
    };
    let (angle, tangent) = angle_or_tangent(&s, "start")?;
    let angle = angle.or(tangent.map(atan2)).unwrap_or(0.0);
    let given = curvature(&s, "start")?;
    let mut curvature = [0.0; N_DERIV];
    for (j, v) in given.iter().enumerate() {
        let Some(v) = v else { continue };
        if j + 1 > 2 * n {
            let key = match j {
                0 => "start.curvature".to_string(),
                1 => "start.curvature_rate".to_string(),
                _ => format!("start.curvature_derivatives[{}]", j - 1),
            };
            let reason = if n == 0 {
                "the elastica's start curvature is load.moment / stiffness: give `load.moment`"
                    .to_string()
            } else {
                format!(
                    "a march of order {n} starts from kappa .. d^{m}kappa/ds^{m}; the higher \
                     derivatives follow from `load.moment` and the equilibrium",
                    m = 2 * n - 1
                )
            };
            return Err(Error::input(key, reason));
        }
        curvature[j] = *v;
    }
    let load = raw.load.map(|t| t.0).unwrap_or_default();
    let force = match &load.force {
        Some(f) => vec2("load.force", f)?,
        None => [0.0, 0.0],
    };
    let moment = finite("load.moment", load.moment.unwrap_or(0.0))?;
    Ok(MarchInput {
        problem: MarchProblem {
            length: c.length,
            stiffness: c.stiffness,
            energy: c.energy,
            point,
            angle,
            curvature,
            force,
            moment,
        },
        samples: c.samples,
        tolerance: c.tolerance,
    })
}
