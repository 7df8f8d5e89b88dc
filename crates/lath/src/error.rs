//! Errors.

/// What went wrong. Bad input and numerical failure are separate variants.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The problem is not well posed; `key` names the value at fault (`start.angle`, `length`).
    #[error("{key}: {reason}")]
    Input {
        /// The key (dotted path) at fault.
        key: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The solver did not meet its conditions; no curve is returned.
    #[error("{reason} (after {iterations} iterations, residual {residual:.3e})")]
    Numerical {
        /// What failed.
        reason: String,
        /// Newton iterations spent, over all attempts.
        iterations: usize,
        /// The smallest residual reached.
        residual: f64,
    },
}

impl Error {
    /// A numerical failure: why, the iterations spent and the smallest residual reached.
    pub(crate) fn numerical(reason: impl Into<String>, iterations: usize, residual: f64) -> Self {
        Error::Numerical {
            reason: reason.into(),
            iterations,
            residual,
        }
    }

    /// An input error for `key`.
    pub fn input(key: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Input {
            key: key.into(),
            reason: reason.into(),
        }
    }
}
