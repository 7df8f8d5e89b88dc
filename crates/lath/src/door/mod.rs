//! The one door: any problem ([`Problem`]) with one set of options ([`Params`]) through one
//! dispatch ([`solve`]) to one result ([`Solution`]).
//!
//! The solvers keep their own entry points and typed results (`plane::bvp::solve`,
//! `space::fem::solve`, ...); [`solve`] is the one place that chooses among them, by the kind
//! of problem, its dimension and the [`Method`], and converts what they return into a
//! [`Solution`] (in `door/solution.rs`, the only such conversion).

mod curve;
mod solution;

pub use curve::{AnyPlaneCurve, AnySpaceCurve, Curve};
pub use solution::Solution;

use crate::plane::spline::SplineProblem;
use crate::space::spline::SpaceSplineProblem;
use crate::space::{SpaceMarchProblem, SpaceProblem};
use crate::{plane, space, Error, MarchProblem, PlaneProblem};

/// A problem of any kind and dimension.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Problem {
    /// A plane two-point boundary value problem (`plane::bvp`).
    Plane(PlaneProblem),
    /// A plane march from complete start data (`plane::march`).
    March(MarchProblem),
    /// A plane spline through pins (`plane::spline`).
    Spline(SplineProblem),
    /// A spatial two-point boundary value problem (`space::bvp`, or `space::fem` with
    /// [`Method::Fem`]).
    Space(SpaceProblem),
    /// A spatial march from complete start data (`space::march`).
    SpaceMarch(SpaceMarchProblem),
    /// A spatial spline through pins (`space::spline`).
    SpaceSpline(SpaceSplineProblem),
}

/// Plane or space.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dimension {
    /// A plane curve (in `z = 0` where a 3D view is wanted).
    Plane,
    /// A spatial curve.
    Space,
}

/// How a problem is solved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Method {
    /// Chebyshev spectral collocation of a boundary value problem (`plane::bvp`,
    /// `space::bvp`): the default for boundary value problems.
    Spectral,
    /// The finite elements of `space::fem` (spatial boundary value problems, on request).
    Fem,
    /// Integration from complete start data (`plane::march`, `space::march`).
    March,
    /// A spline through pins (`plane::spline`, `space::spline`).
    Spline,
}

impl Method {
    /// `"spectral"`, `"fem"`, `"march"` or `"spline"`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Spectral => "spectral",
            Method::Fem => "fem",
            Method::March => "march",
            Method::Spline => "spline",
        }
    }
}

impl Problem {
    /// The dimension of the problem.
    pub fn dimension(&self) -> Dimension {
        match self {
            Problem::Plane(_) | Problem::March(_) | Problem::Spline(_) => Dimension::Plane,
            Problem::Space(_) | Problem::SpaceMarch(_) | Problem::SpaceSpline(_) => {
                Dimension::Space
            }
        }
    }

    /// The method the problem takes by default: spectral for boundary value problems, march
    /// for start data, spline for pins.
    pub fn default_method(&self) -> Method {
        match self {
            Problem::Plane(_) | Problem::Space(_) => Method::Spectral,
            Problem::March(_) | Problem::SpaceMarch(_) => Method::March,
            Problem::Spline(_) | Problem::SpaceSpline(_) => Method::Spline,
        }
    }

    /// The method [`solve`] uses with `params`: [`Params::method`] where it is given and fits
    /// the problem ([`Method::Fem`] only for a spatial boundary value problem), else the
    /// [default](Problem::default_method); a method that does not fit is an input error for
    /// `solver.method`.
    pub fn method(&self, params: &Params) -> Result<Method, Error> {
        let default = self.default_method();
        match params.method {
            None => Ok(default),
            Some(m) if m == default => Ok(m),
            Some(Method::Fem) if matches!(self, Problem::Space(_)) => Ok(Method::Fem),
            Some(m) => Err(Error::input(
                "solver.method",
                format!(
                    "this problem is solved by \"{}\"{}, not \"{}\"",
                    default.name(),
                    if matches!(self, Problem::Space(_)) {
                        " or \"fem\""
                    } else {
                        ""
                    },
                    m.name()
                ),
            )),
        }
    }
}

/// The options of [`solve`], for every solver (each takes what applies to it).
///
/// `#[non_exhaustive]`: build it from [`Params::default`] and the setters.
///
/// ```
/// let params = lath::Params::default().with_tolerance(1e-8).with_method(lath::Method::Fem);
/// assert_eq!(params.tolerance, 1e-8);
/// assert_eq!(params.method, Some(lath::Method::Fem));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct Params {
    /// The method, where the problem leaves a choice (`None`: the problem's default; see
    /// [`Problem::method`]).
    pub method: Option<Method>,
    /// Target accuracy relative to the length (splines: the mean chord) of the spectral,
    /// march and spline solvers (default `1e-10`). The finite elements take none: their
    /// accuracy is set by `degree` and `elements`, their Newton iteration runs to `1e-12`.
    pub tolerance: f64,
    /// Finite elements only: the B-spline degree, 3, 4 or 5 (default 3).
    pub degree: usize,
    /// Finite elements only: the number of elements (spans), at least 1 (default 32).
    pub elements: usize,
    /// Finite elements only: whether to estimate the position error by a second solve on half
    /// the spans (default `true`).
    pub error_estimate: bool,
}

impl Default for Params {
    fn default() -> Self {
        let fem = space::fem::Params::default();
        Params {
            method: None,
            tolerance: 1e-10,
            degree: fem.degree,
            elements: fem.elements,
            error_estimate: fem.error_estimate,
        }
    }
}

impl Params {
    /// With the method `method`.
    pub fn with_method(mut self, method: Method) -> Self {
        self.method = Some(method);
        self
    }

    /// With the tolerance `tolerance`.
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    /// With the finite element degree `degree`.
    pub fn with_degree(mut self, degree: usize) -> Self {
        self.degree = degree;
        self
    }

    /// With `elements` finite elements.
    pub fn with_elements(mut self, elements: usize) -> Self {
        self.elements = elements;
        self
    }

    /// With or without the finite elements' error estimate.
    pub fn with_error_estimate(mut self, error_estimate: bool) -> Self {
        self.error_estimate = error_estimate;
        self
    }
}

/// Solves any problem: the one dispatch on the kind of problem, its dimension and the method
/// ([`Problem::method`]), each solver with its defaults but for what `params` sets.
///
/// ```
/// use lath::{End, PlaneProblem, Problem, Params};
/// let clamped = |x: f64, angle: f64| End {
///     point: Some([x, 0.0]),
///     angle: Some(angle),
///     ..End::default()
/// };
/// let problem = Problem::Plane(PlaneProblem {
///     start: clamped(0.0, 0.0),
///     end: clamped(0.9, 0.3),
///     ..PlaneProblem::default()
/// });
/// let solution = lath::solve(&problem, &Params::default()).unwrap();
/// assert_eq!(solution.method, lath::Method::Spectral);
/// assert!(solution.report.converged);
/// let end = solution.curve.point(solution.curve.length());
/// assert!((end.x - 0.9).abs() < 1e-9 && end.y.abs() < 1e-9 && end.z == 0.0);
/// ```
///
/// # Errors
///
/// [`Error::Input`] for a bad problem, bad parameters or a method that does not fit the
/// problem; [`Error::Numerical`] when the solver found no curve meeting the conditions.
pub fn solve(problem: &Problem, params: &Params) -> Result<Solution, Error> {
    solve_with(problem, params, &mut Workspace::new())
}

/// Buffers a caller lends to [`solve_with`] for many solves (a thread's in `lath batch`): they
/// grow to the largest problem and serve again, and hold no numbers from one solve to the
/// next, so that a result is the same bytes whatever was solved in them before.
#[derive(Debug, Default)]
pub struct Workspace {
    spline: plane::spline::Workspace,
    space_bvp: space::bvp::Workspace,
}

impl Workspace {
    /// A workspace with no buffers yet (they grow on first use).
    pub fn new() -> Workspace {
        Workspace::default()
    }
}

/// [`solve`] in the buffers of `workspace` (those of the plane spline solver,
/// `plane::spline::solve_with`, and of the spatial collocation, `space::bvp::solve_with`).
///
/// ```
/// use lath::{Params, Problem, Workspace};
/// let pins = lath::plane::spline::SplineProblem {
///     pins: vec![[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]],
///     ..Default::default()
/// };
/// let mut workspace = Workspace::new();
/// let a = lath::solve_with(&Problem::Spline(pins.clone()), &Params::default(), &mut workspace);
/// let b = lath::solve(&Problem::Spline(pins), &Params::default());
/// assert_eq!(a.unwrap().energy.to_bits(), b.unwrap().energy.to_bits());
/// ```
///
/// # Errors
///
/// As [`solve`].
pub fn solve_with(
    problem: &Problem,
    params: &Params,
    workspace: &mut Workspace,
) -> Result<Solution, Error> {
    let method = problem.method(params)?;
    let tolerance = params.tolerance;
    Ok(match (problem, method) {
        (Problem::Plane(p), _) => {
            let params = plane::bvp::Params::default().with_tolerance(tolerance);
            plane::bvp::solve(p, &params)?.into()
        }
        (Problem::March(p), _) => plane::march::march(p, &march_params(tolerance))?.into(),
        (Problem::Spline(p), _) => {
            let params = plane::spline::Params::default().with_tolerance(tolerance);
            plane::spline::solve_with(p, &params, &mut workspace.spline)?.into()
        }
        (Problem::Space(p), Method::Fem) => {
            let params = space::fem::Params {
                degree: params.degree,
                elements: params.elements,
                error_estimate: params.error_estimate,
                ..space::fem::Params::default()
            };
            Solution::from_fem(space::fem::solve(p, &params)?, p)
        }
        (Problem::Space(p), _) => {
            let params = space::bvp::Params::default().with_tolerance(tolerance);
            space::bvp::solve_with(p, &params, &mut workspace.space_bvp)?.into()
        }
        (Problem::SpaceMarch(p), _) => space::march::march(p, &march_params(tolerance))?.into(),
        (Problem::SpaceSpline(p), _) => {
            let params = space::spline::Params::default().with_tolerance(tolerance);
            space::spline::solve(p, &params)?.into()
        }
    })
}

/// The integrator's parameters (plane and spatial marches share them).
fn march_params(tolerance: f64) -> plane::march::Params {
    // The update keeps this compiling when the integrator gains parameters.
    #[allow(clippy::needless_update)]
    plane::march::Params {
        tolerance,
        ..plane::march::Params::default()
    }
}
