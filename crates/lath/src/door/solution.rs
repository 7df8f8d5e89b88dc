//! [`Solution`]: the one result, and the one place where the solvers' typed results become it.

use super::{AnyPlaneCurve, AnySpaceCurve, Curve, Dimension, Method};
use crate::plane::bvp::ChebCurve;
use crate::plane::march::MarchCurve;
use crate::plane::spline::SplineSolution;
use crate::plane::PlaneSolution;
use crate::space::bvp::SpaceChebCurve;
use crate::space::fem::FemSolution;
use crate::space::spline::SpaceSplineSolution;
use crate::space::{DVec3, SpaceCurve, SpaceMarchCurve, SpaceProblem, SpaceSolution};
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

    /// A solution with nothing but what every solver gives.
    #[allow(clippy::too_many_arguments)]
    fn new(
        curve: Curve,
        method: Method,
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
            curve,
            method,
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

    fn plane<C>(s: PlaneSolution<C>, curve: impl FnOnce(C) -> AnyPlaneCurve, m: Method) -> Self {
        let [fx, fy] = s.force;
        Solution::new(
            Curve::Plane(curve(s.curve)),
            m,
            s.energy_kind,
            s.stiffness,
            s.energy,
            DVec3::new(fx, fy, 0.0),
            0.0,
            s.report,
        )
    }

    fn space<C>(s: SpaceSolution<C>, curve: impl FnOnce(C) -> AnySpaceCurve, m: Method) -> Self {
        Solution::new(
            Curve::Space(curve(s.curve)),
            m,
            s.energy_kind,
            s.stiffness,
            s.energy,
            s.force,
            s.torque,
            s.report,
        )
    }

    /// A finite element solution of `problem` (its energy measure, stiffness and torque are
    /// the problem's).
    pub fn from_fem(s: FemSolution, problem: &SpaceProblem) -> Self {
        let mut out = Solution::new(
            Curve::Space(AnySpaceCurve::Fem(s.curve)),
            Method::Fem,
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

impl From<PlaneSolution<ChebCurve>> for Solution {
    fn from(s: PlaneSolution<ChebCurve>) -> Self {
        Solution::plane(s, AnyPlaneCurve::Spectral, Method::Spectral)
    }
}

impl From<PlaneSolution<MarchCurve>> for Solution {
    fn from(s: PlaneSolution<MarchCurve>) -> Self {
        Solution::plane(s, AnyPlaneCurve::March, Method::March)
    }
}

impl From<SpaceSolution<SpaceChebCurve>> for Solution {
    fn from(s: SpaceSolution<SpaceChebCurve>) -> Self {
        Solution::space(s, AnySpaceCurve::Spectral, Method::Spectral)
    }
}

impl From<SpaceSolution<SpaceMarchCurve>> for Solution {
    fn from(s: SpaceSolution<SpaceMarchCurve>) -> Self {
        Solution::space(s, AnySpaceCurve::March, Method::March)
    }
}

impl From<SplineSolution> for Solution {
    fn from(s: SplineSolution) -> Self {
        let [fx, fy] = s.forces[0];
        let mut out = Solution::new(
            Curve::Plane(AnyPlaneCurve::Spline(s.curve)),
            Method::Spline,
            s.energy_kind,
            s.stiffness,
            s.energy,
            DVec3::new(fx, fy, 0.0),
            0.0,
            s.report,
        );
        out.pin_s = Some(s.pin_s);
        out.span_forces = Some(
            s.forces
                .iter()
                .map(|&[x, y]| DVec3::new(x, y, 0.0))
                .collect(),
        );
        out
    }
}

impl From<SpaceSplineSolution> for Solution {
    fn from(s: SpaceSplineSolution) -> Self {
        let mut out = Solution::new(
            Curve::Space(AnySpaceCurve::Spline(s.curve)),
            Method::Spline,
            s.energy_kind,
            s.stiffness,
            s.energy,
            s.forces[0],
            0.0,
            s.report,
        );
        out.pin_s = Some(s.pin_s);
        out.span_forces = Some(s.forces);
        out
    }
}
