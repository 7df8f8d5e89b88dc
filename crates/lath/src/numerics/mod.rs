//! The numerical kernel the solvers share: Chebyshev series and grids ([`cheb`]), the one
//! damped Newton (`newton`, its linear solve behind a small trait) and continuation driver
//! (`continuation`), the forward-mode dual numbers (`dual`), the Runge-Kutta integrators, the
//! banded and small dense linear solves, and vector norms.

pub mod cheb;
pub(crate) mod colloc;
pub(crate) mod continuation;
pub(crate) mod counter;
pub(crate) mod dense;
pub(crate) mod dual;
pub(crate) mod factor_rows;
pub(crate) mod grid;
/// The sparse LU of the spline solvers, public only with the `bench-internals` feature (for the
/// examples that time it; not part of the stable API).
#[cfg(feature = "bench-internals")]
#[doc(hidden)]
pub mod linear;
#[cfg(not(feature = "bench-internals"))]
pub(crate) mod linear;
pub(crate) mod newton;
pub(crate) mod norms;
pub(crate) mod rk;
/// The span systems' matrix (public with `bench-internals`, as `linear::Matrix`).
#[cfg(feature = "bench-internals")]
#[doc(hidden)]
pub mod rows;
#[cfg(not(feature = "bench-internals"))]
pub(crate) mod rows;
