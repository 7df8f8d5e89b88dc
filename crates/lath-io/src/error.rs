//! Errors of reading problems and writing results.

use std::path::PathBuf;

/// What went wrong in `lath-io`.
///
/// Bad input ([`Error::Input`], [`Error::Syntax`]) is kept apart from failures of the file
/// system ([`Error::Io`]); [`Error::is_input`] tells them apart.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A problem file is well-formed but says something wrong; `key` is the dotted path of the
    /// value at fault (`start.point`, `start.curvature_derivatives[1]`, `samples`).
    #[error("{key}: {reason}")]
    Input {
        /// The dotted key at fault.
        key: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A problem file is not valid TOML or JSON. `line` and `column` are 1-based, as the
    /// parser reports them.
    #[error("line {line}, column {column}: {message}")]
    Syntax {
        /// 1-based line of the fault.
        line: usize,
        /// 1-based column of the fault.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file (`-` for standard input or output).
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A result cannot be rendered (for example a curve with non-finite coordinates).
    #[error("{0}")]
    Output(String),
}

impl Error {
    /// An input error for `key`.
    pub fn input(key: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Input {
            key: key.into(),
            reason: reason.into(),
        }
    }

    /// Whether this is bad input (an input or syntax error) rather than a failure to read,
    /// write or render.
    pub fn is_input(&self) -> bool {
        matches!(self, Error::Input { .. } | Error::Syntax { .. })
    }

    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}
