//! [`Solution`]: the one result, and the one place where the solvers' typed results become it.

use super::{AnyPlaneCurve, AnySpaceCurve, Curve, Dimension, Method};
use crate::plane::spline::SplineSolution;
use crate::plane::PlaneSolution;
use crate::space::fem::FemSolution;
use crate::space::spline::SpaceSplineSolution;
use crate::space::{DVec3, SpaceCurve, SpaceProblem, SpaceSolution};
use crate::{Energy, PlaneCurve, Report};

/// A computed curve of any problem ([`crate::solve`]) with its loads, energy and diagnostics.
///
/// Vectors are 3D; a plane curve lies in `z = 0`, its force has `z = 0` and its moment is
/// about `z` (`moment0 = (0, 0, M(0))`).
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct Solution {
    /// The curve.
    pub curve: Curve,
    /// How it was computed.
    pub method: Method,
    /// The energy measure.
    pub energy_kind: Energy,
    /// Bending stiffness `beta`.
    pub stiffness: f64,
    /// The strain energy `beta/2 * integral(density) ds` (a spline's without the tension
    /// term).
    pub energy: f64,
    /// The constant internal force `F` (a spline's: that of its first span).
    pub force: DVec3,
    /// The torque `mu` about the tangent carried by the natural frame (0 in the plane and for
    /// splines).
    pub torque: f64,
    /// The internal moment at the start, `M(0)`.
    pub moment0: DVec3,
    /// Splines only: the arc length at each pin (closed: pin 0 at 0, and the curve ends back
    /// at it at `L`).
    pub pin_s: Option<Vec<f64>>,
    /// Splines only: the constant force of each span (span `j` from pin `j` to pin `j + 1`).
    pub span_forces: Option<Vec<DVec3>>,
    /// Finite elements only: the worst stretch `| |r'(u)|/L - 1 |` of the discrete curve.
    pub max_stretch_error: Option<f64>,
    /// Diagnostics.
    pub report: Report,
}

impl Solution {
    /// Plane or space.
    pub fn dimension(&self) -> Dimension {
        self.curve.dimension()
    }

    /// A solution with nothing but what every solver gives (its method that of the curve).
    fn new(
        curve: Curve,
        energy_kind: Energy,
        stiffness: f64,
        energy: f64,
        force: DVec3,
        torque: f64,
        report: Report,
    ) -> Solution {
        let moment0 = match &curve {
            Curve::Plane(c) => DVec3::new(0.0, 0.0, c.eval(0.0).moment),
            Curve::Space(c) => c.eval(0.0).moment,
        };
        Solution {
            method: curve.method(),
            curve,
            energy_kind,
            stiffness,
            energy,
            force,
            torque,
            moment0,
            pin_s: None,
            span_forces: None,
            max_stretch_error: None,
            report,
        }
    }

    /// A spline's solution: with the arc lengths at its pins and the forces of its spans.
    fn with_pins(mut self, pin_s: Vec<f64>, span_forces: Vec<DVec3>) -> Self {
        self.pin_s = Some(pin_s);
        self.span_forces = Some(span_forces);
        self
    }

    /// A finite element solution of `problem` (its energy measure, stiffness and torque are
    /// the problem's).
    pub fn from_fem(s: FemSolution, problem: &SpaceProblem) -> Self {
        let mut out = Solution::new(
            Curve::Space(s.curve.into()),
            problem.energy,
            problem.stiffness,
            s.energy,
            s.force,
            problem.torque,
            s.report,
        );
        out.max_stretch_error = Some(s.max_stretch_error);
        out
    }
}

/// A plane force as a 3D one (`z = 0`).
fn plane_force([x, y]: [f64; 2]) -> DVec3 {
    DVec3::new(x, y, 0.0)
}

/// The solution of a plane boundary value problem or march.
impl<C: Into<AnyPlaneCurve>> From<PlaneSolution<C>> for Solution {
    fn from(s: PlaneSolution<C>) -> Self {
        Solution::new(
            Curve::Plane(s.curve.into()),
            s.energy_kind,
            s.stiffness,
            s.energy,
            plane_force(s.force),
            0.0,
            s.report,
        )
    }
}

/// The solution of a spatial boundary value problem or march.
impl<C: Into<AnySpaceCurve>> From<SpaceSolution<C>> for Solution {
    fn from(s: SpaceSolution<C>) -> Self {
        Solution::new(
            Curve::Space(s.curve.into()),
            s.energy_kind,
            s.stiffness,
            s.energy,
            s.force,
            s.torque,
            s.report,
        )
    }
}

impl From<SplineSolution> for Solution {
    fn from(s: SplineSolution) -> Self {
        let forces = s.forces.iter().copied().map(plane_force).collect();
        Solution::new(
            Curve::Plane(s.curve.into()),
            s.energy_kind,
            s.stiffness,
            s.energy,
            plane_force(s.forces[0]),
            0.0,
            s.report,
        )
        .with_pins(s.pin_s, forces)
    }
}

impl From<SpaceSplineSolution> for Solution {
    fn from(s: SpaceSplineSolution) -> Self {
        Solution::new(
            Curve::Space(s.curve.into()),
            s.energy_kind,
            s.stiffness,
            s.energy,
            s.forces[0],
            0.0,
            s.report,
        )
        .with_pins(s.pin_s, s.forces)
    }
}
