//! [`SolveParams`]: the options every solver that refines a grid under Newton's method takes.

/// The target accuracy, the grid refined from and to, and the Newton iterations a solve may
/// take: the options `plane::bvp`, `plane::spline`, `space::bvp` and `space::spline` share.
///
/// Each of those solvers' `Params` holds one as its field `solve` and reads and writes these
/// fields through itself (`params.tolerance`, `params.max_nodes = 64`, by `Deref`), with the
/// setters `with_tolerance`, `with_min_nodes`, `with_max_nodes` and `with_max_iterations`; the
/// defaults are the solver's (its `solve` field says them).
///
/// ```
/// let params = lath::plane::bvp::Params::default().with_max_nodes(200);
/// assert_eq!(params.solve, lath::SolveParams::new(1e-10, 24, 200, 40));
/// assert_eq!(params.max_nodes, 200);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct SolveParams {
    /// Target position accuracy relative to the length (splines: the mean chord).
    pub tolerance: f64,
    /// The grid to start with: collocation nodes (splines: per span; `space::spline`: its
    /// integration steps per span).
    pub min_nodes: usize,
    /// The largest grid (as `min_nodes`).
    pub max_nodes: usize,
    /// Most Newton iterations per Newton solve.
    pub max_iterations: usize,
}

impl SolveParams {
    /// The options `tolerance`, grids from `min_nodes` to `max_nodes`, `max_iterations` Newton
    /// iterations.
    pub const fn new(
        tolerance: f64,
        min_nodes: usize,
        max_nodes: usize,
        max_iterations: usize,
    ) -> SolveParams {
        SolveParams {
            tolerance,
            min_nodes,
            max_nodes,
            max_iterations,
        }
    }
}

/// For a solver's `Params` whose field `solve` is a [`SolveParams`]: its fields read and
/// written through `Params` (`Deref`, `DerefMut`), and their setters.
macro_rules! solve_params {
    ($ty:ident) => {
        impl std::ops::Deref for $ty {
            type Target = $crate::SolveParams;

            fn deref(&self) -> &$crate::SolveParams {
                &self.solve
            }
        }

        impl std::ops::DerefMut for $ty {
            fn deref_mut(&mut self) -> &mut $crate::SolveParams {
                &mut self.solve
            }
        }

        impl $ty {
            /// Sets [`tolerance`]($crate::SolveParams::tolerance).
            #[must_use]
            pub fn with_tolerance(mut self, tolerance: f64) -> Self {
                self.solve.tolerance = tolerance;
                self
            }

            /// Sets [`min_nodes`]($crate::SolveParams::min_nodes).
            #[must_use]
            pub fn with_min_nodes(mut self, min_nodes: usize) -> Self {
                self.solve.min_nodes = min_nodes;
                self
            }

            /// Sets [`max_nodes`]($crate::SolveParams::max_nodes).
            #[must_use]
            pub fn with_max_nodes(mut self, max_nodes: usize) -> Self {
                self.solve.max_nodes = max_nodes;
                self
            }

            /// Sets [`max_iterations`]($crate::SolveParams::max_iterations).
            #[must_use]
            pub fn with_max_iterations(mut self, max_iterations: usize) -> Self {
                self.solve.max_iterations = max_iterations;
                self
            }
        }
    };
}
