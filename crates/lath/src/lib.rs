//! lath: curves that minimise a higher-order strain energy.
//!
//! The deformed Euler spiral (DES) of Adriaenssens, Malek, Miki and Williams, "Generating smooth
//! curves in 3 dimensions by minimizing higher order strain energy measures", *International
//! Journal of Space Structures* 28 (2013) 119-126, minimises
//!
//! ```text
//! U = beta/2 * integral (kappa'^2 + kappa^2 tau^2) ds
//! ```
//!
//! over inextensible curves of given length with given end conditions. In the plane the energy
//! is `beta/2 * integral kappa'^2 ds`; its relatives are the elastica (`kappa^2`), DES-alt
//! (`kappa'^2 + kappa^4`) and order `n` (`(d^n kappa/ds^n)^2`), see [`Energy`].
//!
//! Conventions (binding): `F` and `M` are the force and moment that the part of the curve beyond
//! `s` exerts on the part before it; tension is positive; with no distributed load `F` is constant
//! and `M(s) = M(0) - (r(s) - r(0)) x F`. For order `n`, `M = (-1)^n beta d^(2n) kappa/ds^(2n)`.
//!
//! One door to them all: [`solve`] takes any [`Problem`] (plane or spatial; boundary value
//! problem, march or spline) with one set of options ([`Params`]) and returns one
//! [`Solution`], whose [`Curve`] evaluates in the plane or in space; the [`Method`] is chosen
//! by the problem (the finite elements on request for a spatial boundary value problem).
//!
//! The solvers, by dimension and kind of problem:
//! - [`plane::bvp`]: the plane two-point boundary value problem ([`PlaneProblem`]) by Chebyshev
//!   spectral collocation in integral form, the unknown force and moment found in the same
//!   Newton solve;
//! - [`plane::march`]: integration of the equilibrium equations from complete start data
//!   ([`MarchProblem`]) with an explicit high-order Runge-Kutta method;
//! - [`plane::spline`]: a plane curve through pins in order (open or closed, with corners,
//!   prescribed tangents and curvatures, tension or a given length), each span an equilibrium
//!   and the pins sliding, by Chebyshev collocation on every span and one sparse Newton solve;
//! - [`space::bvp`]: the spatial boundary value problem by Chebyshev collocation in integral
//!   form in the natural (parallel transport) frame, which stays defined where `kappa = 0`
//!   (the default 3D method);
//! - [`space::march`](mod@space::march): the spatial equilibrium equations from complete start data, with the
//!   constant torque `mu`;
//! - [`space::spline`]: splines through pins in space, the natural frame version of
//!   [`plane::spline`];
//! - [`space::fem`]: the paper's finite element method, uniform B-splines of degree 3 to 5 on
//!   the curve, inextensibility by Lagrange multipliers, Newton on the KKT system.
//!
//! [`numerics`] holds what they share: Chebyshev series and grids, Runge-Kutta integrators,
//! the banded and small dense linear solves.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

/// A solver's parameters: the struct (`Clone, Copy, Debug, PartialEq`, `#[non_exhaustive]`:
/// built from `Default` and the setters) with its fields and their docs, `impl Default` with
/// the fields' defaults, and the builder setters `setter(self, field) -> Self`, each
/// documented with its default.
macro_rules! params {
    (
        $(#[$attr:meta])*
        pub struct $ty:ident {
            $($(#[$field_attr:meta])* $field:ident: $t:ty = $default:expr => $setter:ident;)*
        }
    ) => {
        $(#[$attr])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        #[non_exhaustive]
        pub struct $ty {
            $($(#[$field_attr])* pub $field: $t,)*
        }

        impl Default for $ty {
            fn default() -> Self {
                $ty {
                    $($field: $default,)*
                }
            }
        }

        impl $ty {
            $(
                #[doc = concat!(
                    "Sets [`", stringify!($field), "`](Self::", stringify!($field),
                    ") (default `", stringify!($default), "`)."
                )]
                #[must_use]
                pub fn $setter(mut self, $field: $t) -> Self {
                    self.$field = $field;
                    self
                }
            )*
        }
    };
}

#[macro_use]
mod solve_params;
#[macro_use]
mod workspace;

mod curve;
mod door;
mod energy;
mod error;
pub mod numerics;
pub mod plane;
mod problem;
mod solution;
pub mod space;
mod spline_problem;
mod verify;

pub use curve::{PlaneCurve, PlaneState};
pub use door::{
    solve, solve_with, AnyPlaneCurve, AnySpaceCurve, Curve, Dimension, Method, Params, Problem,
    Solution, Workspace,
};
pub use energy::Energy;
pub use error::Error;
pub use problem::{End, MarchProblem, PlaneProblem, MAX_ORDER, MIN_TOLERANCE, N_DERIV};
pub use solution::Report;
pub use solve_params::SolveParams;
pub use spline_problem::SplineProblemOf;
