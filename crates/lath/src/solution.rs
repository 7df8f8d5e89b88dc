//! Solver results.

use crate::{Energy, PlaneCurve};

/// How a solve went. Every solver fills one in; a solution is only returned when
/// `converged` is true and the curve meets its conditions.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// Whether the conditions are met to the requested tolerance.
    pub converged: bool,
    /// Newton iterations (boundary value solve) or integration steps (march).
    pub iterations: usize,
    /// Largest residual of the discrete equations at the end (dimensionless, relative to the
    /// curve's length scale).
    pub residual: f64,
    /// Estimated position error relative to the length (discretisation or integration error).
    pub error_estimate: f64,
    /// Discretisation size: collocation nodes, or integration steps.
    pub nodes: usize,
    /// Choices the solver made where the problem leaves them open (gauge fixing), or how it
    /// found the solution; empty when there is nothing to say.
    pub notes: Vec<String>,
}

impl Report {
    /// The report of a converged solve (before the after-solve check, `crate::verify`).
    pub(crate) fn converged(
        iterations: usize,
        residual: f64,
        error_estimate: f64,
        nodes: usize,
        notes: Vec<String>,
    ) -> Report {
        Report {
            converged: true,
            iterations,
            residual,
            error_estimate,
            nodes,
            notes,
        }
    }
}

/// A computed plane curve with its loads and energy: the typed result of the plane solvers
/// (`lath::plane::bvp::solve`, `lath::plane::march::march`), which [`crate::solve`] turns into
/// a [`crate::Solution`].
#[derive(Clone, Debug)]
pub struct PlaneSolution<C> {
    /// The curve.
    pub curve: C,
    /// The energy measure.
    pub energy_kind: Energy,
    /// Bending stiffness `beta`.
    pub stiffness: f64,
    /// The constant internal force `F = (Fx, Fy)`.
    pub force: [f64; 2],
    /// The strain energy `beta/2 * integral(density) ds`.
    pub energy: f64,
    /// Diagnostics.
    pub report: Report,
}

impl<C: PlaneCurve> PlaneSolution<C> {
    /// The moment at the start, `M(0)`.
    pub fn moment0(&self) -> f64 {
        self.curve.eval(0.0).moment
    }
}
