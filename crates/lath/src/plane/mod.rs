//! Plane curves: the boundary value problem ([`mod@bvp`]), the march from complete start data
//! ([`mod@march`]) and splines through pins ([`mod@spline`]).

pub mod bvp;
pub mod march;
pub mod spline;

pub use crate::solution::PlaneSolution;
