//! The numerical kernel the solvers share: Chebyshev series and grids ([`cheb`]), the
//! Runge-Kutta integrators, the banded and small dense linear solves, and vector norms.

pub mod cheb;
pub(crate) mod dense;
pub(crate) mod grid;
#[doc(hidden)]
pub mod linear;
pub(crate) mod norms;
pub(crate) mod rk;
