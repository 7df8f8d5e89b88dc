//! The curve of a [`crate::Solution`]: one of the solvers' concrete curves.

use super::{Dimension, Method};
use crate::plane::bvp::ChebCurve;
use crate::plane::march::MarchCurve;
use crate::plane::spline::SplineCurve;
use crate::space::bvp::SpaceChebCurve;
use crate::space::fem::FemCurve;
use crate::space::spline::SpaceSplineCurve;
use crate::space::{DVec3, SpaceCurve, SpaceMarchCurve, SpaceState};
use crate::{PlaneCurve, PlaneState};

/// A computed curve, plane or spatial.
#[derive(Clone, Debug)]
pub enum Curve {
    /// A plane curve.
    Plane(AnyPlaneCurve),
    /// A spatial curve.
    Space(AnySpaceCurve),
}

/// A plane curve of any plane solver.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub enum AnyPlaneCurve {
    /// Of the spectral boundary value solver.
    Spectral(ChebCurve),
    /// Of the march.
    March(MarchCurve),
    /// A spline through pins.
    Spline(SplineCurve),
}

/// A spatial curve of any spatial solver.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub enum AnySpaceCurve {
    /// Of the spectral boundary value solver.
    Spectral(SpaceChebCurve),
    /// Of the march.
    March(SpaceMarchCurve),
    /// Of the finite elements.
    Fem(FemCurve),
    /// A spline through pins.
    Spline(SpaceSplineCurve),
}

/// `From` each solver's curve into its variant of `$any`, and `$any::method`, the method that
/// made a variant's curve.
macro_rules! variants {
    ($any:ident { $($variant:ident($curve:ty)),* $(,)? }) => {
        $(
            impl From<$curve> for $any {
                fn from(curve: $curve) -> Self {
                    $any::$variant(curve)
                }
            }
        )*

        impl $any {
            /// The method that computed the curve.
            pub(super) fn method(&self) -> Method {
                match self {
                    $($any::$variant(_) => Method::$variant,)*
                }
            }
        }
    };
}

variants!(AnyPlaneCurve {
    Spectral(ChebCurve),
    March(MarchCurve),
    Spline(SplineCurve),
});

variants!(AnySpaceCurve {
    Spectral(SpaceChebCurve),
    March(SpaceMarchCurve),
    Fem(FemCurve),
    Spline(SpaceSplineCurve),
});

impl PlaneCurve for AnyPlaneCurve {
    fn length(&self) -> f64 {
        match self {
            AnyPlaneCurve::Spectral(c) => c.length(),
            AnyPlaneCurve::March(c) => c.length(),
            AnyPlaneCurve::Spline(c) => c.length(),
        }
    }

    fn eval(&self, s: f64) -> PlaneState {
        match self {
            AnyPlaneCurve::Spectral(c) => c.eval(s),
            AnyPlaneCurve::March(c) => c.eval(s),
            AnyPlaneCurve::Spline(c) => c.eval(s),
        }
    }
}

impl SpaceCurve for AnySpaceCurve {
    fn length(&self) -> f64 {
        match self {
            AnySpaceCurve::Spectral(c) => c.length(),
            AnySpaceCurve::March(c) => c.length(),
            AnySpaceCurve::Fem(c) => c.length(),
            AnySpaceCurve::Spline(c) => c.length(),
        }
    }

    fn eval(&self, s: f64) -> SpaceState {
        match self {
            AnySpaceCurve::Spectral(c) => c.eval(s),
            AnySpaceCurve::March(c) => c.eval(s),
            AnySpaceCurve::Fem(c) => c.eval(s),
            AnySpaceCurve::Spline(c) => c.eval(s),
        }
    }
}

impl Curve {
    /// Plane or space.
    pub fn dimension(&self) -> Dimension {
        match self {
            Curve::Plane(_) => Dimension::Plane,
            Curve::Space(_) => Dimension::Space,
        }
    }

    /// The arc length `L`.
    pub fn length(&self) -> f64 {
        match self {
            Curve::Plane(c) => c.length(),
            Curve::Space(c) => c.length(),
        }
    }

    /// The position at arc length `s` (clamped to `[0, L]`); a plane curve lies in `z = 0`.
    pub fn point(&self, s: f64) -> DVec3 {
        match self {
            Curve::Plane(c) => {
                let [x, y] = c.eval(s).point;
                DVec3::new(x, y, 0.0)
            }
            Curve::Space(c) => c.eval(s).point,
        }
    }

    /// The method that computed the curve.
    pub(super) fn method(&self) -> Method {
        match self {
            Curve::Plane(c) => c.method(),
            Curve::Space(c) => c.method(),
        }
    }

    /// The plane curve, if it is one.
    pub fn as_plane(&self) -> Option<&AnyPlaneCurve> {
        match self {
            Curve::Plane(c) => Some(c),
            Curve::Space(_) => None,
        }
    }

    /// The spatial curve, if it is one.
    pub fn as_space(&self) -> Option<&AnySpaceCurve> {
        match self {
            Curve::Space(c) => Some(c),
            Curve::Plane(_) => None,
        }
    }
}
