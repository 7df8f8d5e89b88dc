//! The one way in: any problem file (plane or spatial; boundary value problem, march or
//! spline through pins; TOML or JSON) read into an [`Input`], a [`lath::Problem`] with its
//! [`lath::Params`] and output `samples`: [`read`] and [`parse`] (the kind decided by the
//! file, as `lath batch` and `lath plot` do), [`read_as`] and [`parse_as`] (a [`Kind`] asked
//! for, as `lath solve` and `lath march` do).
//!
//! ```
//! use lath_io::{parse, InputFormat};
//! let input = parse(
//!     "length = 1\n[start]\npoint = [0, 0]\nangle = 0\n[end]\npoint = [0.5, 0]\nangle = 0\n",
//!     InputFormat::Toml,
//! )
//! .unwrap();
//! let lath::Problem::Plane(problem) = &input.problem else { panic!() };
//! assert_eq!(problem.end.point, Some([0.5, 0.0]));
//! assert_eq!(input.samples, 101);
//!
//! let err = lath_io::parse_as(
//!     "length = 1\n[start]\npoint = [0, 0, 1]\n[load]\nforce = [0, 0, 1]\n",
//!     InputFormat::Toml,
//!     lath_io::Kind::Solve,
//! );
//! assert_eq!(
//!     err.unwrap_err().to_string(),
//!     "load.force: a boundary value problem gives its applied loads as `force` and `moment` in \
//!      [start] or [end]; its [load] takes only `torque`"
//! );
//!
//! let input = parse(
//!     "length = 1\n[start]\ntangent = [0, 0, 2]\n[load]\nforce = [0, 0, 1]\n",
//!     InputFormat::Toml,
//! )
//! .unwrap();
//! let lath::Problem::SpaceMarch(problem) = &input.problem else { panic!() };
//! assert_eq!(problem.tangent, lath::space::DVec3::Z);
//! ```
//!
//! # The schema
//!
//! Spline problems (a file with `pins`) are described in [`mod@pins`]; every other problem:
//!
//! ```toml
//! length = 1.0            # required, > 0
//! stiffness = 1.0         # beta, default 1, > 0
//! energy = "des"          # "des" (default) | "elastica" | "des-alt" | "order-n"; or `order = n`
//! samples = 101           # output samples uniform in arc length, both ends included, >= 2
//! tolerance = 1e-10       # target position accuracy relative to length, in [1e-14, 1)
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
//! The same keys with 3-vectors make a spatial problem: the one reader ([`parse`], or
//! [`parse_as`] with the [`Kind`] asked for) decides the dimension from the keys (below) and
//! reads a [`lath::Problem::SpaceMarch`] or a [`lath::Problem::Space`] as it reads their plane
//! counterparts. A spatial march:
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
//! `[solver] method = "fem"`, by the finite element method (`lath::space::fem`):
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
//! parser's line and column. What the solvers check themselves (positive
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

mod dimension;
pub mod pins;
mod pins_json;
mod plane;
mod schema;
mod space;

use std::io::Read;
use std::path::Path;

use lath::space::{SpaceMarchProblem, SpaceProblem};
use lath::{MarchProblem, PlaneProblem, Problem};

use crate::Error;
use dimension::{dimension, Dimension};
use pins::{parse_any_pins, AnyPins};
use plane::{reject_end, to_march, to_solve};
use schema::{parse_raw, RawProblem, Table};
use space::{to_space_march, to_space_solve};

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
pub(crate) struct SolveInput {
    /// The problem.
    pub problem: PlaneProblem,
    /// Output samples, uniform in arc length, both ends included (`>= 2`).
    pub samples: usize,
    /// Target position accuracy relative to the length, in `(0, 1)`.
    pub tolerance: f64,
}

impl SolveInput {
    /// The solver parameters: the file's tolerance, the solver's defaults otherwise.
    #[cfg(test)]
    pub(crate) fn params(&self) -> lath::plane::bvp::Params {
        lath::plane::bvp::Params::default().with_tolerance(self.tolerance)
    }
}

/// A marching problem read from a file, for `lath::plane::march::march`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct MarchInput {
    /// The start data and loads.
    pub problem: MarchProblem,
    /// Output samples, uniform in arc length, both ends included (`>= 2`).
    pub samples: usize,
    /// Target accuracy relative to the length, in `(0, 1)`.
    pub tolerance: f64,
}

impl MarchInput {
    /// The integrator parameters: the file's tolerance, the integrator's defaults otherwise.
    #[cfg(test)]
    pub(crate) fn params(&self) -> lath::plane::march::Params {
        lath::plane::march::Params::default().with_tolerance(self.tolerance)
    }
}

/// A spatial marching problem read from a file, for `lath::space::march`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SpaceMarchInput {
    /// The start data and loads.
    pub problem: SpaceMarchProblem,
    /// Output samples, uniform in arc length, both ends included (`>= 2`).
    pub samples: usize,
    /// Target accuracy relative to the length, in `(0, 1)`.
    pub tolerance: f64,
}

impl SpaceMarchInput {
    /// The integrator parameters: the file's tolerance, the integrator's defaults otherwise.
    #[cfg(test)]
    pub(crate) fn params(&self) -> lath::plane::march::Params {
        lath::plane::march::Params::default().with_tolerance(self.tolerance)
    }
}

/// The most finite elements a problem may ask for (a guard against exhausting memory and
/// time: the finite element solver factors a dense matrix of about `4 (E + p)` rows).
pub const MAX_ELEMENTS: usize = 1024;

/// The method for a spatial boundary value problem (`solver.method`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SpaceMethod {
    /// The spectral collocation solver, `lath::space::bvp` (the default).
    Spectral,
    /// The finite element solver, `lath::space::fem::solve` (`method = "fem"`).
    Fem,
}

/// A spatial boundary value problem read from a file, for `lath::space::bvp` (the default)
/// or `lath::space::fem::solve` (the file says `[solver] method = "fem"`).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SpaceSolveInput {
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
    #[cfg(test)]
    pub(crate) fn spectral_params(&self) -> lath::space::bvp::Params {
        lath::space::bvp::Params::default().with_tolerance(self.tolerance)
    }

    /// The finite element parameters: the file's degree and elements, the solver's defaults
    /// otherwise (Newton tolerance `1e-12` on the row-scaled residual).
    #[cfg(test)]
    pub(crate) fn params(&self) -> lath::space::fem::Params {
        lath::space::fem::Params::default()
            .with_degree(self.degree)
            .with_elements(self.elements)
    }
}

/// A boundary value problem of either dimension.
#[derive(Clone, Debug, PartialEq)]
// A problem is parsed, solved and dropped: boxing would buy nothing.
#[allow(clippy::large_enum_variant)]
pub(crate) enum AnySolve {
    /// A plane problem, for `lath::plane::bvp::solve`.
    Plane(SolveInput),
    /// A spatial problem, for `lath::space::bvp` (or `lath::space::fem` with `method = "fem"`).
    Space(SpaceSolveInput),
}

/// A marching problem of either dimension.
#[derive(Clone, Debug, PartialEq)]
// A problem is parsed, solved and dropped: boxing would buy nothing.
#[allow(clippy::large_enum_variant)]
pub(crate) enum AnyMarch {
    /// A plane march (2-vectors, or nothing that says 3D).
    Plane(MarchInput),
    /// A spatial march (3-vectors, `frame` or `torque`).
    Space(SpaceMarchInput),
}

/// Any kind of problem.
#[derive(Clone, Debug, PartialEq)]
// A problem is parsed, solved and dropped: boxing would buy nothing.
#[allow(clippy::large_enum_variant)]
#[cfg(test)]
pub(crate) enum ProblemInput {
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

/// A problem read from a file: the problem, the solver options it gives, and the output
/// samples.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Input {
    /// The problem.
    pub problem: Problem,
    /// The solver options (`tolerance`; `[solver]` of a spatial boundary value problem).
    pub params: lath::Params,
    /// Output samples, uniform in arc length, both ends included (`>= 2`).
    pub samples: usize,
}

impl Input {
    fn new(problem: Problem, params: lath::Params, samples: usize) -> Input {
        Input {
            problem,
            params,
            samples,
        }
    }

    /// The method [`lath::solve`] will use ([`lath::Problem::method`]).
    pub fn method(&self) -> Result<lath::Method, lath::Error> {
        self.problem.method(&self.params)
    }

    /// Solves the problem ([`lath::solve`]).
    pub fn solve(&self) -> Result<lath::Solution, lath::Error> {
        lath::solve(&self.problem, &self.params)
    }
}

/// What a reader is asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Whatever the file is (the rule of `lath batch` and `lath plot`): a spline with `pins`;
    /// a march with a `[load]` table; a boundary value problem otherwise, except that a
    /// problem with a `[solver]` table, or with an `[end]` table and a `[load]` holding
    /// `torque` and nothing else, is a (spatial) boundary value problem.
    Any,
    /// A boundary value problem or a spline (`lath solve`): anything else is an error naming
    /// what does not belong to one.
    Solve,
    /// A march (`lath march`): anything else is an error naming what does not belong to one.
    March,
}

/// Reads any problem from `path` (format by extension, `-` for JSON on standard input), its
/// kind decided by the file ([`Kind::Any`]).
///
/// `examples/euler-spiral.toml` is R1 of docs/mathematics.md §9, the Euler spiral clamped to
/// its own end data: a plane boundary value problem, free of force and moment, energy 4.5.
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
/// let input = lath_io::read(&examples.join("euler-spiral.toml"))?;
/// assert!(matches!(input.problem, lath::Problem::Plane(_)));
/// assert_eq!(input.samples, lath_io::DEFAULT_SAMPLES);
/// let solution = input.solve()?;
/// assert!((solution.energy - 4.5).abs() < 1e-10);
/// assert!(solution.force.length() < 1e-10 && solution.moment0.length() < 1e-10);
/// # Ok(())
/// # }
/// ```
pub fn read(path: &Path) -> Result<Input, Error> {
    read_as(path, Kind::Any)
}

/// Reads a problem of the kind `kind` from `path` (format by extension, `-` for JSON on
/// standard input).
///
/// `examples/space-r6.toml` marched is R6 of docs/mathematics.md §9 (energy 2.89 under the
/// torque -0.85); a boundary value problem read as a march is an error naming the key at fault.
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use lath_io::{read_as, Kind};
/// let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
/// let solution = read_as(&examples.join("space-r6.toml"), Kind::March)?.solve()?;
/// assert!((solution.energy - 2.89).abs() < 1e-9 && (solution.torque + 0.85).abs() < 1e-12);
/// let err = read_as(&examples.join("euler-spiral.toml"), Kind::March).unwrap_err();
/// assert!(err.to_string().starts_with("end: a march problem takes start data and [load] only"));
/// # Ok(())
/// # }
/// ```
pub fn read_as(path: &Path, kind: Kind) -> Result<Input, Error> {
    let format = InputFormat::from_path(path)?;
    parse_as(&read_text(path)?, format, kind)
}

/// Parses any problem, its kind decided by the text ([`Kind::Any`]).
///
/// R1 of docs/mathematics.md §9 as a JSON march (its `load` makes it one): with no force and
/// no moment DES gives `kappa'' = 0`, and the Euler spiral ends at the tabulated point with
/// energy 4.5.
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let json = r#"{"length": 1, "start": {"angle": 0.1, "curvature": 0.5, "curvature_rate": 3},
///                "load": {"force": [0, 0], "moment": 0}}"#;
/// let input = lath_io::parse(json, lath_io::InputFormat::Json)?;
/// assert!(matches!(input.problem, lath::Problem::March(_)));
/// let solution = input.solve()?;
/// let end = solution.curve.point(1.0);
/// assert!((end.x - 0.5639404407930605).abs() < 1e-10);
/// assert!((end.y - 0.6183675279793057).abs() < 1e-10);
/// assert!((solution.energy - 4.5).abs() < 1e-10);
/// # Ok(())
/// # }
/// ```
pub fn parse(text: &str, format: InputFormat) -> Result<Input, Error> {
    parse_as(text, format, Kind::Any)
}

/// Parses a problem of the kind `kind`: the one reader of every problem file.
///
/// The same start data without `[load]` is a boundary value problem to [`Kind::Any`], and
/// marched when [`Kind::March`] is asked for: DES from `kappa = 1`, `kappa' = 0` with no load
/// is the unit circle, ending at `(sin 1, 1 - cos 1)` after `L = 1`.
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use lath_io::{parse, parse_as, InputFormat, Kind};
/// let text = "length = 1\n[start]\npoint = [0, 0]\nangle = 0\ncurvature = 1\n";
/// assert!(matches!(parse(text, InputFormat::Toml)?.problem, lath::Problem::Plane(_)));
/// let input = parse_as(text, InputFormat::Toml, Kind::March)?;
/// assert!(matches!(input.problem, lath::Problem::March(_)));
/// let end = input.solve()?.curve.point(1.0);
/// assert!((end.x - 1f64.sin()).abs() < 1e-10 && (end.y - (1.0 - 1f64.cos())).abs() < 1e-10);
/// # Ok(())
/// # }
/// ```
pub fn parse_as(text: &str, format: InputFormat, kind: Kind) -> Result<Input, Error> {
    if kind != Kind::March {
        if let Some(pins) = parse_any_pins(text, format) {
            return Ok(match pins? {
                AnyPins::Plane(p) => Input::new(
                    Problem::Spline(p.problem),
                    lath::Params::default().with_tolerance(p.tolerance),
                    p.samples,
                ),
                AnyPins::Space(p) => Input::new(
                    Problem::SpaceSpline(p.problem),
                    lath::Params::default().with_tolerance(p.tolerance),
                    p.samples,
                ),
            });
        }
    }
    let raw = parse_raw(text, format)?;
    let march = match kind {
        Kind::Any => is_march(&raw),
        Kind::Solve => false,
        Kind::March => true,
    };
    Ok(if march {
        match to_any_march(raw)? {
            AnyMarch::Plane(m) => m.into(),
            AnyMarch::Space(m) => m.into(),
        }
    } else {
        match to_any_solve(raw)? {
            AnySolve::Plane(s) => s.into(),
            AnySolve::Space(s) => s.into(),
        }
    })
}

impl From<SolveInput> for Input {
    fn from(i: SolveInput) -> Input {
        let params = lath::Params::default().with_tolerance(i.tolerance);
        Input::new(Problem::Plane(i.problem), params, i.samples)
    }
}

impl From<MarchInput> for Input {
    fn from(i: MarchInput) -> Input {
        let params = lath::Params::default().with_tolerance(i.tolerance);
        Input::new(Problem::March(i.problem), params, i.samples)
    }
}

impl From<SpaceMarchInput> for Input {
    fn from(i: SpaceMarchInput) -> Input {
        let params = lath::Params::default().with_tolerance(i.tolerance);
        Input::new(Problem::SpaceMarch(i.problem), params, i.samples)
    }
}

impl From<SpaceSolveInput> for Input {
    fn from(i: SpaceSolveInput) -> Input {
        let mut params = lath::Params::default()
            .with_tolerance(i.tolerance)
            .with_degree(i.degree)
            .with_elements(i.elements);
        if i.method == SpaceMethod::Fem {
            params = params.with_method(lath::Method::Fem);
        }
        Input::new(Problem::Space(i.problem), params, i.samples)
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

/// Parses a boundary value problem of either dimension (the module documentation tells how
/// the dimension is decided, and what a spatial one takes; a problem that does not say is
/// plane).
#[cfg(test)]
pub(crate) fn parse_any_solve(text: &str, format: InputFormat) -> Result<AnySolve, Error> {
    to_any_solve(parse_raw(text, format)?)
}

/// Parses a plane boundary value problem. A `load` table is an error (it belongs to march
/// problems); so is a 3D problem: "3D boundary value problems are not supported yet", naming
/// the key that makes it 3D (read it with `parse_any_solve`).
#[cfg(test)]
pub(crate) fn parse_solve(text: &str, format: InputFormat) -> Result<SolveInput, Error> {
    to_solve(parse_raw(text, format)?)
}

/// Parses a plane marching problem. An `end` table is an error, and so are `force` and
/// `moment` in `start` (a march takes its loads from `load`), and a 3D problem (read it with
/// `parse_any_march`).
#[cfg(test)]
pub(crate) fn parse_march(text: &str, format: InputFormat) -> Result<MarchInput, Error> {
    to_march(parse_raw(text, format)?)
}

/// Parses a spatial marching problem (3-vectors; a problem that says nothing about its
/// dimension is taken as 3D with the defaults). A plane key or 2-vector is an error naming it.
#[cfg(test)]
pub(crate) fn parse_space_march(text: &str, format: InputFormat) -> Result<SpaceMarchInput, Error> {
    to_space_march(parse_raw(text, format)?)
}

/// Parses a marching problem of either dimension (the module documentation tells how the
/// dimension is decided; a problem that does not say is plane).
#[cfg(test)]
pub(crate) fn parse_any_march(text: &str, format: InputFormat) -> Result<AnyMarch, Error> {
    to_any_march(parse_raw(text, format)?)
}

/// Parses any kind (the rule of `lath batch`): a problem with a `load` table is a march
/// problem (plane or 3D), any other a solve problem (plane or 3D); except that a problem
/// with a `solver` table, or with an `end` table and a `load` holding `torque` and nothing
/// else, is a (spatial) solve problem.
#[cfg(test)]
pub(crate) fn parse_any(text: &str, format: InputFormat) -> Result<ProblemInput, Error> {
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

/// Whether `lath batch` takes `raw` as a march problem (see `parse_any`).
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

fn to_any_solve(raw: RawProblem) -> Result<AnySolve, Error> {
    match dimension(&raw)? {
        Some((Dimension::Space, _)) => to_space_solve(raw).map(AnySolve::Space),
        _ => to_solve(raw).map(AnySolve::Plane),
    }
}

fn to_any_march(raw: RawProblem) -> Result<AnyMarch, Error> {
    reject_end(&raw)?;
    match dimension(&raw)? {
        Some((Dimension::Space, _)) => to_space_march(raw).map(AnyMarch::Space),
        _ => to_march(raw).map(AnyMarch::Plane),
    }
}
