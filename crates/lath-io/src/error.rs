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
    ///
    /// Control characters (a key of the file may hold any: `"st\rt"` in JSON) are written
    /// escaped, as `\r`, so that the message is one line.
    pub fn input(key: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Input {
            key: printable(key.into()),
            reason: printable(reason.into()),
        }
    }

    /// A syntax error at `line`, `column`: the parser's `message`, its control characters
    /// escaped as [`Error::input`] does.
    pub(crate) fn syntax(line: usize, column: usize, message: impl Into<String>) -> Self {
        Error::Syntax {
            line,
            column,
            message: printable(message.into()),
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

/// `s` with its control characters escaped (`\r`, `\n`, `\u{0}`): text from a file, or a
/// parser's message quoting it, on one line.
pub(crate) fn printable(s: String) -> String {
    if !s.chars().any(char::is_control) {
        return s;
    }
    s.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}
