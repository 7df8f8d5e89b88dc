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
//! [solver]                # boundary value problems only
//! method = "spectral"     # the default (and the only method in the plane)
//!
//! [load]                  # march problems only
//! force = [0.0, 0.0]      # the constant internal force F
//! moment = 0.0            # the internal moment at the start, M(0)
//! ```
//!
//! # 3D problems
//!
//! The same keys with 3-vectors make a spatial problem. A march (read by
//! [`parse_space_march`] or [`parse_any_march`]; [`parse_solve`] reads plane problems only,
//! with the error "3D boundary value problems are not supported yet" naming the key that makes
//! it 3D):
//!
//! ```toml
//! length = 2.0
//! [start]
//! point = [0.0, 0.0, 0.0]        # default the origin
//! tangent = [1.0, 0.0, 0.0]      # T(0), normalised, nonzero; default [1, 0, 0]
//! frame = [0.0, 1.0, 0.0]        # the natural frame vector M1(0) (projected normal to T and
//!                                # normalised); default a perpendicular of T, noted in the output
//! curvature = [0.0, 0.5, -0.3]   # the curvature vector K = T', perpendicular to T
//! curvature_rate = [0.0, 1.5, 0.8]        # X = T'' - (T''.T) T, perpendicular to T
//! curvature_derivatives = [[0, 1.5, 0.8]] # [X, d^2 K_nat/ds^2, ...] (orders n >= 2), each
//!                                         # k1^(j) M1 + k2^(j) M2, perpendicular to T
//! [load]
//! force = [0.0, 0.0, 0.0]        # the constant internal force F
//! moment = [0.0, 0.0, 0.0]       # the internal moment vector M(0)
//! torque = -0.85                 # optional: the torque mu about the tangent; must agree with
//!                                # moment and curvature (lath checks, naming `load.torque`)
//! ```
//!
//! # 3D boundary value problems
//!
//! A spatial problem with `[start]` and `[end]` is solved by the spatial spectral solver
//! (`lath::space::bvp`, the default, taking `tolerance` like the plane) or, with
//! `[solver] method = "fem"`, by the finite element method (`lath::space::fem`); read it with
//! [`parse_any_solve`]:
//!
//! ```toml
//! length = 2.0
//! energy = "des"                 # "des", "des-alt" or "elastica" (the spectral solver also
//!                                # takes order = n)
//! samples = 101
//! tolerance = 1e-10              # spectral only (default 1e-10)
//! [solver]
//! method = "fem"                 # optional: "spectral" (the default) or "fem"
//! degree = 5                     # fem only: B-spline degree 3 (default), 4 or 5
//! elements = 24                  # fem only: spans, 1..=1024 (default 32)
//! [start]                        # and [end]; every key optional
//! point = [-0.6, 0.0, 0.0]       # or force = [fx, fy, fz], applied where point is omitted
//! tangent = [1.0, 0.0, 0.0]      # normalised, nonzero; or moment = [mx, my, mz] where free
//! curvature = [0.0, 0.0, 0.0]    # the curvature vector K = T'
//! curvature_rate = [0.0, 0.0, 0.0]   # X = T'' - (T''.T) T
//! [load]
//! torque = 30.0                  # the constant torque mu about the tangent (default 0)
//! ```
//!
//! `[load]` takes only `torque` here (applied forces and moments belong to the ends); the
//! plane's `angle`, `frame` and `curvature_derivatives` are errors. With `method = "fem"`,
//! `tolerance` is an error: the finite element accuracy is set by `degree` and `elements`
//! (compare two element counts), and its Newton iteration always runs to `1e-12` on the
//! row-scaled residual; `degree` and `elements` are errors with the spectral solver. In a
//! plane problem `[solver]` takes only `method = "spectral"`. A march problem takes no
//! `[solver]`.
//!
//! The dimension is decided by the vectors (`point`, `tangent`, `force`, and `curvature`,
//! `curvature_rate`, `curvature_derivatives`, `moment` when they are vectors): 2 components
//! are the plane, 3 are space. Where no vector says, keys of one dimension decide: `angle` and
//! scalar `curvature`, `curvature_rate`, `moment` are the plane's, `frame` and `torque` are
//! space's; a problem with none of these is plane. A key that disagrees (a 2-vector beside a
//! 3-vector, `angle` or a scalar curvature in 3D, `torque` in the plane) is an error naming
//! it. Perpendicularity of the curvature vectors (to `1e-9` of their size), the frame and the
//! torque are checked by `lath::space::march`, with the same keys.
//!
//! Unknown keys are rejected at every level. Every error names the dotted key at fault
//! (`start.point`, `start.curvature_derivatives[1]`, `samples`); malformed files give the
//! parser's line and column. What `lath::plane::bvp::solve` and `lath::plane::march::march` check themselves (positive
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

use lath::space::{DVec3, SpaceEnd, SpaceMarchProblem, SpaceProblem};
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

/// A boundary value problem read from a file, for `lath::plane::bvp::solve`.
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
    pub fn params(&self) -> lath::plane::bvp::Params {
        lath::plane::bvp::Params::default().with_tolerance(self.tolerance)
    }
}

/// A marching problem read from a file, for `lath::plane::march::march`.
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
    pub fn params(&self) -> lath::plane::march::Params {
        lath::plane::march::Params::default().with_tolerance(self.tolerance)
    }
}

/// A spatial marching problem read from a file, for `lath::space::march`.
#[derive(Clone, Debug, PartialEq)]
pub struct SpaceMarchInput {
    /// The start data and loads.
    pub problem: SpaceMarchProblem,
    /// Output samples, uniform in arc length, both ends included (`>= 2`).
    pub samples: usize,
    /// Target accuracy relative to the length, in `(0, 1)`.
    pub tolerance: f64,
}

impl SpaceMarchInput {
    /// The integrator parameters: the file's tolerance, the integrator's defaults otherwise.
    pub fn params(&self) -> lath::plane::march::Params {
        lath::plane::march::Params::default().with_tolerance(self.tolerance)
    }
}

/// The most finite elements a problem may ask for (a guard against exhausting memory and
/// time: the finite element solver factors a dense matrix of about `4 (E + p)` rows).
pub const MAX_ELEMENTS: usize = 1024;

/// The method for a spatial boundary value problem (`solver.method`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpaceMethod {
    /// The spectral collocation solver, `lath::space::bvp` (the default).
    Spectral,
    /// The finite element solver, `lath::space::fem::solve` (`method = "fem"`).
    Fem,
}

/// A spatial boundary value problem read from a file, for `lath::space::bvp` (the default)
/// or `lath::space::fem::solve` (the file says `[solver] method = "fem"`).
#[derive(Clone, Debug, PartialEq)]
pub struct SpaceSolveInput {
    /// The method (`solver.method`: `"spectral"`, the default, or `"fem"`).
    pub method: SpaceMethod,
    /// Target position accuracy relative to the length for the spectral solver (`tolerance`,
    /// default `1e-10`; the finite element method takes none).
    pub tolerance: f64,
    /// The problem.
    pub problem: SpaceProblem,
    /// Output samples, uniform in arc length, both ends included (`>= 2`).
    pub samples: usize,
    /// B-spline degree (`solver.degree`: 3, 4 or 5; default 3).
    pub degree: usize,
    /// Number of elements (spans) (`solver.elements`, default 32).
    pub elements: usize,
}

impl SpaceSolveInput {
    /// The spectral solver's parameters: the file's tolerance, the solver's defaults otherwise.
    pub fn spectral_params(&self) -> lath::space::bvp::Params {
        lath::space::bvp::Params::default().with_tolerance(self.tolerance)
    }

    /// The finite element parameters: the file's degree and elements, the solver's defaults
    /// otherwise (Newton tolerance `1e-12` on the row-scaled residual).
    pub fn params(&self) -> lath::space::fem::Params {
        lath::space::fem::Params::default()
            .with_degree(self.degree)
            .with_elements(self.elements)
    }
}

/// A boundary value problem of either dimension.
#[derive(Clone, Debug, PartialEq)]
// A problem is parsed, solved and dropped: boxing would buy nothing.
#[allow(clippy::large_enum_variant)]
pub enum AnySolve {
    /// A plane problem, for `lath::plane::bvp::solve`.
    Plane(SolveInput),
    /// A spatial problem, for `lath::space::fem::solve`.
    Space(SpaceSolveInput),
}

/// A marching problem of either dimension.
#[derive(Clone, Debug, PartialEq)]
// A problem is parsed, solved and dropped: boxing would buy nothing.
#[allow(clippy::large_enum_variant)]
pub enum AnyMarch {
    /// A plane march (2-vectors, or nothing that says 3D).
    Plane(MarchInput),
    /// A spatial march (3-vectors, `frame` or `torque`).
    Space(SpaceMarchInput),
}

/// Any kind of problem.
#[derive(Clone, Debug, PartialEq)]
// A problem is parsed, solved and dropped: boxing would buy nothing.
#[allow(clippy::large_enum_variant)]
pub enum ProblemInput {
    /// A plane boundary value problem (no `load`).
    Solve(SolveInput),
    /// A plane marching problem (has `load`).
    March(MarchInput),
    /// A spatial marching problem (has `load`, and 3-vectors).
    SpaceMarch(SpaceMarchInput),
    /// A spatial boundary value problem (3-vectors; `[solver]`, or `[end]` and no `load`
    /// beyond `torque`).
    SpaceSolve(SpaceSolveInput),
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
    solver: Option<Table<RawSolver>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawSolver {
    method: Option<String>,
    degree: Option<f64>,
    elements: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawEnd {
    point: Option<Vec<f64>>,
    angle: Option<f64>,
    tangent: Option<Vec<f64>>,
    frame: Option<Vec<f64>>,
    curvature: Option<Num>,
    curvature_rate: Option<Num>,
    curvature_derivatives: Option<Vec<Num>>,
    force: Option<Vec<f64>>,
    moment: Option<Num>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawLoad {
    force: Option<Vec<f64>>,
    moment: Option<Num>,
    torque: Option<f64>,
}

/// A value that is a number in the plane and a vector in space (`curvature`, `moment`).
#[derive(Clone, Debug)]
enum Num {
    Scalar(f64),
    Vector(Vec<f64>),
}

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Num;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number (plane) or a vector of numbers [x, y, z] (3D)")
            }
            fn visit_f64<E>(self, v: f64) -> Result<Num, E> {
                Ok(Num::Scalar(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Num, E> {
                Ok(Num::Scalar(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Num, E> {
                Ok(Num::Scalar(v as f64))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Num, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element::<f64>()? {
                    v.push(x);
                }
                Ok(Num::Vector(v))
            }
        }
        d.deserialize_any(V)
    }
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

/// Reads a marching problem of either dimension from `path` (format by extension, `-` for
/// JSON on stdin).
pub fn read_any_march(path: &Path) -> Result<AnyMarch, Error> {
    let format = InputFormat::from_path(path)?;
    parse_any_march(&read_text(path)?, format)
}

/// Reads a boundary value problem of either dimension from `path` (format by extension, `-`
/// for JSON on stdin).
pub fn read_any_solve(path: &Path) -> Result<AnySolve, Error> {
    let format = InputFormat::from_path(path)?;
    parse_any_solve(&read_text(path)?, format)
}

/// Parses a boundary value problem of either dimension (the module documentation tells how
/// the dimension is decided, and what a spatial one takes; a problem that does not say is
/// plane).
pub fn parse_any_solve(text: &str, format: InputFormat) -> Result<AnySolve, Error> {
    to_any_solve(parse_raw(text, format)?)
}

/// Parses a plane boundary value problem. A `load` table is an error (it belongs to march
/// problems); so is a 3D problem: "3D boundary value problems are not supported yet", naming
/// the key that makes it 3D (read it with [`parse_any_solve`]).
pub fn parse_solve(text: &str, format: InputFormat) -> Result<SolveInput, Error> {
    to_solve(parse_raw(text, format)?)
}

/// Parses a plane marching problem. An `end` table is an error, and so are `force` and
/// `moment` in `start` (a march takes its loads from `load`), and a 3D problem (read it with
/// [`parse_space_march`] or [`parse_any_march`]).
pub fn parse_march(text: &str, format: InputFormat) -> Result<MarchInput, Error> {
    to_march(parse_raw(text, format)?)
}

/// Parses a spatial marching problem (3-vectors; a problem that says nothing about its
/// dimension is taken as 3D with the defaults). A plane key or 2-vector is an error naming it.
pub fn parse_space_march(text: &str, format: InputFormat) -> Result<SpaceMarchInput, Error> {
    to_space_march(parse_raw(text, format)?)
}

/// Parses a marching problem of either dimension (the module documentation tells how the
/// dimension is decided; a problem that does not say is plane).
pub fn parse_any_march(text: &str, format: InputFormat) -> Result<AnyMarch, Error> {
    to_any_march(parse_raw(text, format)?)
}

/// Parses any kind (the rule of `lath batch`): a problem with a `load` table is a march
/// problem (plane or 3D), any other a solve problem (plane or 3D); except that a problem
/// with a `solver` table, or with an `end` table and a `load` holding `torque` and nothing
/// else, is a (spatial) solve problem.
pub fn parse_any(text: &str, format: InputFormat) -> Result<ProblemInput, Error> {
    let raw = parse_raw(text, format)?;
    if is_march(&raw) {
        to_any_march(raw).map(|m| match m {
            AnyMarch::Plane(m) => ProblemInput::March(m),
            AnyMarch::Space(m) => ProblemInput::SpaceMarch(m),
        })
    } else {
        to_any_solve(raw).map(|s| match s {
            AnySolve::Plane(s) => ProblemInput::Solve(s),
            AnySolve::Space(s) => ProblemInput::SpaceSolve(s),
        })
    }
}

/// Whether `lath batch` takes `raw` as a march problem (see [`parse_any`]).
fn is_march(raw: &RawProblem) -> bool {
    let Some(Table(load)) = &raw.load else {
        return false;
    };
    if raw.solver.is_some() {
        return false;
    }
    // `[load] torque` beside `[end]`: the torque of a spatial boundary value problem
    !(raw.end.is_some() && load.torque.is_some() && load.force.is_none() && load.moment.is_none())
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
        3 => return Err(Error::input(key, "a plane problem takes [x, y] here")),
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

fn vec3(key: &str, v: &[f64]) -> Result<DVec3, Error> {
    if v.len() != 3 {
        return Err(Error::input(
            key,
            format!(
                "a 3D problem takes 3 numbers [x, y, z] here, got {}",
                v.len()
            ),
        ));
    }
    Ok(DVec3::new(
        finite(&format!("{key}.x"), v[0])?,
        finite(&format!("{key}.y"), v[1])?,
        finite(&format!("{key}.z"), v[2])?,
    ))
}

// ---------------------------------------------------------------------------------------------
// Plane or space.

/// Whether a problem is a plane or a spatial one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Dimension {
    /// 2-vectors, an `angle`, scalar `curvature` and `moment`.
    Plane,
    /// 3-vectors, a `frame`, a `torque`.
    Space,
}

impl Dimension {
    fn name(self) -> &'static str {
        match self {
            Dimension::Plane => "plane",
            Dimension::Space => "3D",
        }
    }
}

/// What a key says about the dimension: a vector's length decides it (strong); a plane-only
/// or space-only key (`angle`, a scalar `curvature`, `frame`, `torque`) only leans (weak).
struct Clue {
    key: String,
    dim: Dimension,
    strong: bool,
}

/// The dimension of a vector of `len` components at `key`.
fn vector_clue(key: String, len: usize) -> Result<Clue, Error> {
    let dim = match len {
        2 => Dimension::Plane,
        3 => Dimension::Space,
        n => {
            return Err(Error::input(
                key,
                format!("expected 2 numbers [x, y] (plane) or 3 numbers [x, y, z] (3D), got {n}"),
            ))
        }
    };
    Ok(Clue {
        key,
        dim,
        strong: true,
    })
}

/// The dimension of a number-or-vector at `key`: a number is the plane's, a 3-vector space's.
fn num_clue(key: String, v: &Num) -> Result<Clue, Error> {
    match v {
        Num::Scalar(_) => Ok(Clue {
            key,
            dim: Dimension::Plane,
            strong: false,
        }),
        Num::Vector(v) if v.len() == 3 => Ok(Clue {
            key,
            dim: Dimension::Space,
            strong: true,
        }),
        Num::Vector(v) => Err(Error::input(
            key,
            format!(
                "expected a number (plane) or 3 numbers [x, y, z] (3D), got {} numbers",
                v.len()
            ),
        )),
    }
}

fn end_clues(raw: &RawEnd, name: &str, clues: &mut Vec<Clue>) -> Result<(), Error> {
    let key = |k: &str| format!("{name}.{k}");
    if let Some(p) = &raw.point {
        clues.push(vector_clue(key("point"), p.len())?);
    }
    if raw.angle.is_some() {
        clues.push(Clue {
            key: key("angle"),
            dim: Dimension::Plane,
            strong: false,
        });
    }
    if let Some(t) = &raw.tangent {
        clues.push(vector_clue(key("tangent"), t.len())?);
    }
    if raw.frame.is_some() {
        clues.push(Clue {
            key: key("frame"),
            dim: Dimension::Space,
            strong: false,
        });
    }
    if let Some(c) = &raw.curvature {
        clues.push(num_clue(key("curvature"), c)?);
    }
    if let Some(c) = &raw.curvature_rate {
        clues.push(num_clue(key("curvature_rate"), c)?);
    }
    for (i, c) in raw.curvature_derivatives.iter().flatten().enumerate() {
        clues.push(num_clue(format!("{name}.curvature_derivatives[{i}]"), c)?);
    }
    if let Some(f) = &raw.force {
        clues.push(vector_clue(key("force"), f.len())?);
    }
    if let Some(m) = &raw.moment {
        clues.push(num_clue(key("moment"), m)?);
    }
    Ok(())
}

/// Why a key does not fit a problem of dimension `dim`, decided by the key `by`.
fn misfit(clue: &Clue, dim: Dimension, by: &str) -> Error {
    let what = format!("this is a {} problem (see `{by}`)", dim.name());
    let field = clue.key.rsplit('.').next().unwrap_or(&clue.key);
    let field = field.split('[').next().unwrap_or(field);
    let reason = match (clue.strong, dim, field) {
        (true, _, _) => format!(
            "mixed dimensions: a {}-vector, but {what}; give every vector 2 components (plane) \
             or 3 (3D)",
            if dim == Dimension::Plane { 3 } else { 2 }
        ),
        (false, Dimension::Space, "angle") => {
            format!("`angle` is a plane key and {what}: give `tangent = [tx, ty, tz]`")
        }
        (false, Dimension::Space, "moment") => {
            format!("a number is a plane moment and {what}: give the vector [mx, my, mz]")
        }
        (false, Dimension::Space, _) => format!(
            "a number is a plane (signed) curvature and {what}: give the vector [x, y, z], \
             perpendicular to the tangent"
        ),
        (false, Dimension::Plane, _) => {
            format!("`{field}` is a 3D key and {what}: remove it, or give 3-vectors")
        }
    };
    Error::input(clue.key.clone(), reason)
}

/// The dimension of a problem and the key that decides it (`None`: nothing says, which is
/// taken as the plane). Vectors decide; keys of one dimension only (`angle`, a scalar
/// `curvature` or `moment`; `frame`, `torque`) decide only where no vector does. A key that
/// disagrees is an error naming it.
fn dimension(raw: &RawProblem) -> Result<Option<(Dimension, String)>, Error> {
    let clues = clues(raw)?;
    let decider = clues.iter().find(|c| c.strong).or_else(|| clues.first());
    let Some(decider) = decider else {
        return Ok(None);
    };
    if let Some(bad) = clues.iter().find(|c| c.dim != decider.dim) {
        return Err(misfit(bad, decider.dim, &decider.key));
    }
    Ok(Some((decider.dim, decider.key.clone())))
}

/// What the keys of a problem say about its dimension, in the order of the schema.
fn clues(raw: &RawProblem) -> Result<Vec<Clue>, Error> {
    let mut clues = Vec::new();
    for (name, end) in [("start", &raw.start), ("end", &raw.end)] {
        if let Some(Table(end)) = end {
            end_clues(end, name, &mut clues)?;
        }
    }
    if let Some(Table(load)) = &raw.load {
        if let Some(f) = &load.force {
            clues.push(vector_clue("load.force".into(), f.len())?);
        }
        if let Some(m) = &load.moment {
            clues.push(num_clue("load.moment".into(), m)?);
        }
        if load.torque.is_some() {
            clues.push(Clue {
                key: "load.torque".into(),
                dim: Dimension::Space,
                strong: false,
            });
        }
    }
    Ok(clues)
}

/// A scalar of a problem known to be plane (a vector here was caught by [`dimension`]).
fn plane_scalar(key: &str, v: &Option<Num>) -> Result<Option<f64>, Error> {
    match v {
        None => Ok(None),
        Some(Num::Scalar(x)) => finite(key, *x).map(Some),
        Some(Num::Vector(_)) => Err(Error::input(key, "a plane problem takes a number here")),
    }
}

/// A vector of a problem known to be spatial.
fn space_vector(key: &str, v: &Num) -> Result<DVec3, Error> {
    match v {
        Num::Vector(v) => vec3(key, v),
        Num::Scalar(_) => Err(Error::input(
            key,
            "a 3D problem takes a vector [x, y, z] here",
        )),
    }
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

pub(crate) fn energy_by_name(name: &str) -> Result<Energy, Error> {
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
    c[0] = plane_scalar(&format!("{name}.curvature"), &raw.curvature)?;
    c[1] = plane_scalar(&format!("{name}.curvature_rate"), &raw.curvature_rate)?;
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
            let v = plane_scalar(&key, &Some(v.clone()))?.unwrap_or_default();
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
    let moment = plane_scalar(&format!("{name}.moment"), &raw.moment)?;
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
    // A 3-vector anywhere makes this a 3D problem, whatever else disagrees.
    let three_d = clues(&raw)?
        .into_iter()
        .find(|c| c.strong && c.dim == Dimension::Space);
    if let Some(Clue { key, .. }) = three_d {
        return Err(Error::input(
            key,
            "3D boundary value problems are not supported yet",
        ));
    }
    if let Some((Dimension::Space, key)) = dimension(&raw)? {
        return Err(Error::input(
            key,
            "3D boundary value problems are not supported yet",
        ));
    }
    plane_solver(&raw)?;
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

/// The solver method of a boundary value problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum SolverMethod {
    /// The spectral collocation solver, `lath::plane::bvp::solve` (the plane; the default).
    Spectral,
    /// The finite element solver, `lath::space::fem::solve` (space).
    Fem,
}

/// `solver.method`, if given.
fn solver_method(raw: &RawProblem) -> Result<Option<SolverMethod>, Error> {
    let Some(Table(solver)) = &raw.solver else {
        return Ok(None);
    };
    let Some(name) = &solver.method else {
        return Ok(None);
    };
    match name.trim().to_ascii_lowercase().as_str() {
        "spectral" => Ok(Some(SolverMethod::Spectral)),
        "fem" => Ok(Some(SolverMethod::Fem)),
        _ => Err(Error::input(
            "solver.method",
            format!(
                "unknown method `{name}`: expected \"spectral\" (plane problems, the default) \
                 or \"fem\" (3D problems)"
            ),
        )),
    }
}

/// A plane boundary value problem's `[solver]`: only `method = "spectral"`.
fn plane_solver(raw: &RawProblem) -> Result<(), Error> {
    if solver_method(raw)? == Some(SolverMethod::Fem) {
        return Err(Error::input(
            "solver.method",
            "the finite element method is spatial: a plane problem is solved by \"spectral\" \
             (the default), or give 3-vectors (z = 0) to solve it by \"fem\"",
        ));
    }
    if let Some(Table(solver)) = &raw.solver {
        for (key, given) in [
            ("solver.degree", solver.degree.is_some()),
            ("solver.elements", solver.elements.is_some()),
        ] {
            if given {
                return Err(Error::input(
                    key,
                    "only method = \"fem\" (3D problems) takes this: the spectral solver \
                     chooses its own discretisation",
                ));
            }
        }
    }
    Ok(())
}

/// An integer setting of `[solver]` in `lo..=hi`.
fn solver_integer(
    key: &str,
    v: Option<f64>,
    default: usize,
    lo: usize,
    hi: usize,
    expected: &str,
) -> Result<usize, Error> {
    let Some(v) = v else {
        return Ok(default);
    };
    if v.is_finite() && v.fract() == 0.0 && v >= lo as f64 && v <= hi as f64 {
        Ok(v as usize)
    } else {
        Err(Error::input(key, format!("must be {expected}, got {v}")))
    }
}

fn space_solve_end(raw: &RawEnd, name: &str) -> Result<SpaceEnd, Error> {
    let key = |k: &str| format!("{name}.{k}");
    if raw.angle.is_some() {
        return Err(Error::input(
            key("angle"),
            "`angle` is a plane key: a 3D problem gives `tangent = [tx, ty, tz]`",
        ));
    }
    if raw.frame.is_some() {
        return Err(Error::input(
            key("frame"),
            "a boundary value problem takes no frame (only a march starts from one): remove it",
        ));
    }
    if raw.curvature_derivatives.is_some() {
        return Err(Error::input(
            key("curvature_derivatives"),
            "a spatial boundary value problem takes `curvature` (K) and `curvature_rate` (X) only",
        ));
    }
    let v3 = |k: &str, v: &Option<Vec<f64>>| v.as_deref().map(|v| vec3(&key(k), v)).transpose();
    let num = |k: &str, v: &Option<Num>| v.as_ref().map(|v| space_vector(&key(k), v)).transpose();
    let tangent = match v3("tangent", &raw.tangent)? {
        Some(t) if t == DVec3::ZERO => {
            return Err(Error::input(key("tangent"), "must be nonzero"));
        }
        Some(t) => {
            let n = t / t.length();
            if !n.is_finite() {
                return Err(Error::input(key("tangent"), "cannot be normalised"));
            }
            Some(n)
        }
        None => None,
    };
    Ok(SpaceEnd {
        point: v3("point", &raw.point)?,
        force: v3("force", &raw.force)?,
        tangent,
        moment: num("moment", &raw.moment)?,
        curvature: num("curvature", &raw.curvature)?,
        curvature_rate: num("curvature_rate", &raw.curvature_rate)?,
    })
}

fn to_any_solve(raw: RawProblem) -> Result<AnySolve, Error> {
    match dimension(&raw)? {
        Some((Dimension::Space, _)) => to_space_solve(raw).map(AnySolve::Space),
        _ => to_solve(raw).map(AnySolve::Plane),
    }
}

fn to_space_solve(raw: RawProblem) -> Result<SpaceSolveInput, Error> {
    if let Some((Dimension::Plane, key)) = dimension(&raw)? {
        return Err(Error::input(
            key,
            "this is a plane problem: a 3D boundary value problem takes 3-vectors",
        ));
    }
    let load = raw.load.as_ref().map(|t| &t.0);
    if let Some(load) = load {
        for (key, given) in [
            ("load.force", load.force.is_some()),
            ("load.moment", load.moment.is_some()),
        ] {
            if given {
                return Err(Error::input(
                    key,
                    "a boundary value problem gives its applied loads as `force` and `moment` \
                     in [start] or [end]; its [load] takes only `torque`",
                ));
            }
        }
    }
    let method = match solver_method(&raw)? {
        Some(SolverMethod::Fem) => SpaceMethod::Fem,
        _ => SpaceMethod::Spectral,
    };
    let solver = raw.solver.as_ref().map(|t| &t.0);
    if method == SpaceMethod::Spectral {
        if let Some(solver) = solver {
            for (key, given) in [
                ("solver.degree", solver.degree.is_some()),
                ("solver.elements", solver.elements.is_some()),
            ] {
                if given {
                    return Err(Error::input(
                        key,
                        "only method = \"fem\" takes this: the spectral solver (the default) \
                         chooses its own discretisation",
                    ));
                }
            }
        }
    }
    let defaults = lath::space::fem::Params::default();
    let degree = solver_integer(
        "solver.degree",
        solver.and_then(|s| s.degree),
        defaults.degree,
        3,
        5,
        "3, 4 or 5",
    )?;
    let elements = solver_integer(
        "solver.elements",
        solver.and_then(|s| s.elements),
        defaults.elements,
        1,
        MAX_ELEMENTS,
        &format!("an integer in 1..={MAX_ELEMENTS}"),
    )?;
    if method == SpaceMethod::Fem && raw.tolerance.is_some() {
        return Err(Error::input(
            "tolerance",
            "the finite element method takes no `tolerance`: its accuracy is set by \
             `solver.degree` and `solver.elements` (compare two element counts), and its Newton \
             iteration always converges to 1e-12 on the row-scaled residual; remove `tolerance`",
        ));
    }
    let c = common(&raw)?;
    let torque = load
        .and_then(|l| l.torque)
        .map(|t| finite("load.torque", t))
        .transpose()?
        .unwrap_or(0.0);
    let start = space_solve_end(
        raw.start
            .as_ref()
            .map(|t| &t.0)
            .unwrap_or(&RawEnd::default()),
        "start",
    )?;
    let end = space_solve_end(
        raw.end.as_ref().map(|t| &t.0).unwrap_or(&RawEnd::default()),
        "end",
    )?;
    Ok(SpaceSolveInput {
        method,
        tolerance: c.tolerance,
        problem: SpaceProblem {
            length: c.length,
            stiffness: c.stiffness,
            energy: c.energy,
            start,
            end,
            torque,
        },
        samples: c.samples,
        degree,
        elements,
    })
}

/// A march problem has no `solver` table.
fn reject_solver(raw: &RawProblem) -> Result<(), Error> {
    if raw.solver.is_some() {
        return Err(Error::input(
            "solver",
            "a march problem has no solver settings: remove [solver] (or solve the boundary \
             value problem with `lath solve`)",
        ));
    }
    Ok(())
}

/// A march problem has no `end` table.
fn reject_end(raw: &RawProblem) -> Result<(), Error> {
    reject_solver(raw)?;
    if raw.end.is_some() {
        return Err(Error::input(
            "end",
            "a march problem takes start data and [load] only: remove [end] (or solve the \
             boundary value problem with `lath solve`)",
        ));
    }
    Ok(())
}

/// A march problem's start gives neither `force` nor `moment`.
fn reject_start_loads(s: &RawEnd) -> Result<(), Error> {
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
    Ok(())
}

/// Why `curvature[j]` cannot be given to a march of order `n` (`j + 1 > 2 n`).
fn too_many_derivatives(j: usize, n: usize) -> Error {
    let key = match j {
        0 => "start.curvature".to_string(),
        1 => "start.curvature_rate".to_string(),
        _ => format!("start.curvature_derivatives[{}]", j - 1),
    };
    let reason = if n == 0 {
        "the elastica's start curvature is load.moment / stiffness: give `load.moment`".to_string()
    } else {
        format!(
            "a march of order {n} starts from kappa .. d^{m}kappa/ds^{m}; the higher \
             derivatives follow from `load.moment` and the equilibrium",
            m = 2 * n - 1
        )
    };
    Error::input(key, reason)
}

fn to_any_march(raw: RawProblem) -> Result<AnyMarch, Error> {
    reject_end(&raw)?;
    match dimension(&raw)? {
        Some((Dimension::Space, _)) => to_space_march(raw).map(AnyMarch::Space),
        _ => to_march(raw).map(AnyMarch::Plane),
    }
}

fn to_march(raw: RawProblem) -> Result<MarchInput, Error> {
    reject_end(&raw)?;
    if let Some((Dimension::Space, key)) = dimension(&raw)? {
        return Err(Error::input(
            key,
            "this is a 3D problem: read it as one (parse_space_march, parse_any_march)",
        ));
    }
    let c = common(&raw)?;
    let n = c.energy.order();
    let s = raw.start.map(|t| t.0).unwrap_or_default();
    reject_start_loads(&s)?;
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
            return Err(too_many_derivatives(j, n));
        }
        curvature[j] = *v;
    }
    let load = raw.load.map(|t| t.0).unwrap_or_default();
    let force = match &load.force {
        Some(f) => vec2("load.force", f)?,
        None => [0.0, 0.0],
    };
    let moment = plane_scalar("load.moment", &load.moment)?.unwrap_or(0.0);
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

fn to_space_march(raw: RawProblem) -> Result<SpaceMarchInput, Error> {
    reject_end(&raw)?;
    if let Some((Dimension::Plane, key)) = dimension(&raw)? {
        return Err(Error::input(
            key,
            "this is a plane problem: a 3D march takes 3-vectors",
        ));
    }
    let c = common(&raw)?;
    let n = c.energy.order();
    let s = raw.start.map(|t| t.0).unwrap_or_default();
    reject_start_loads(&s)?;
    let point = match &s.point {
        Some(p) => vec3("start.point", p)?,
        None => DVec3::ZERO,
    };
    if s.angle.is_some() {
        return Err(Error::input(
            "start.angle",
            "`angle` is a plane key: a 3D problem gives `tangent = [tx, ty, tz]`",
        ));
    }
    let tangent = match &s.tangent {
        Some(t) => vec3("start.tangent", t)?,
        None => DVec3::X,
    };
    if tangent == DVec3::ZERO {
        return Err(Error::input("start.tangent", "must be nonzero"));
    }
    let tangent = tangent / tangent.length();
    let frame = s
        .frame
        .as_deref()
        .map(|f| vec3("start.frame", f))
        .transpose()?;
    let mut given: Vec<(usize, String, &Num)> = Vec::new();
    if let Some(v) = &s.curvature {
        given.push((0, "start.curvature".into(), v));
    }
    if let Some(v) = &s.curvature_rate {
        given.push((1, "start.curvature_rate".into(), v));
    }
    if let Some(d) = &s.curvature_derivatives {
        if d.len() > N_DERIV - 1 {
            return Err(Error::input(
                "start.curvature_derivatives",
                format!(
                    "at most {} vectors [X, ..., d^{}K/ds^{}] are supported, got {}",
                    N_DERIV - 1,
                    N_DERIV - 1,
                    N_DERIV - 1,
                    d.len()
                ),
            ));
        }
        for (i, v) in d.iter().enumerate() {
            let key = format!("start.curvature_derivatives[{i}]");
            if i == 0 && s.curvature_rate.is_some() {
                return Err(Error::input(
                    key,
                    "clashes with `start.curvature_rate`: both give X = T'' - (T''.T) T",
                ));
            }
            given.push((i + 1, key, v));
        }
    }
    let mut curvature = [DVec3::ZERO; N_DERIV];
    for (j, key, v) in given {
        let v = space_vector(&key, v)?;
        if j + 1 > 2 * n {
            return Err(too_many_derivatives(j, n));
        }
        curvature[j] = v;
    }
    let load = raw.load.map(|t| t.0).unwrap_or_default();
    let force = match &load.force {
        Some(f) => vec3("load.force", f)?,
        None => DVec3::ZERO,
    };
    let moment = match &load.moment {
        Some(m) => space_vector("load.moment", m)?,
        None => DVec3::ZERO,
    };
    let torque = load.torque.map(|t| finite("load.torque", t)).transpose()?;
    Ok(SpaceMarchInput {
        problem: SpaceMarchProblem {
            length: c.length,
            stiffness: c.stiffness,
            energy: c.energy,
            point,
            tangent,
            frame,
            curvature,
            force,
            moment,
            torque,
        },
        samples: c.samples,
        tolerance: c.tolerance,
    })
}
