//! What a solver's `Workspace` (buffers lent to its `solve_with`) has besides its buffers.

/// For a solver's `Workspace` (`#[derive(Default)]`, buffers only): `Debug` that shows none of
/// the buffers, and `new`.
macro_rules! workspace {
    ($ty:ident) => {
        impl std::fmt::Debug for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.debug_struct(stringify!($ty)).finish_non_exhaustive()
            }
        }

        impl $ty {
            /// A workspace with no buffers yet (they grow on first use).
            pub fn new() -> $ty {
                $ty::default()
            }
        }
    };
}
