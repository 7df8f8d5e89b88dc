//! Reading a result back: the JSON of [`Output`] or [`SpaceOutput`] (`lath plot` of a
//! `lath solve --format json` output).

use crate::output::{Output, SpaceOutput};
use crate::Error;

/// A result of either dimension.
#[derive(Clone, Debug, PartialEq)]
pub enum AnyOutput {
    /// A plane result.
    Plane(Output),
    /// A spatial result.
    Space(SpaceOutput),
}

/// Whether `text` is a JSON object with the per-sample key `s`, as every result has and no
/// problem file has.
pub fn looks_like_output(text: &str) -> bool {
    serde_json::from_str::<serde_json::Value>(text)
        .ok()
        .and_then(|v| v.as_object().map(|o| o.contains_key("s")))
        .unwrap_or(false)
}

/// Parses the JSON of a result: a [`SpaceOutput`] if it has the key `torque`, else an
/// [`Output`]. A missing, unknown or mistyped key is an input error naming it (`s[3]`,
/// `point[0]`); a syntax error is [`Error::Syntax`]. Non-finite numbers (written `null`) are
/// read as NaN: check `is_finite` before use.
pub fn parse_output(text: &str) -> Result<AnyOutput, Error> {
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| Error::Syntax {
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    })?;
    let space = value.as_object().is_some_and(|o| o.contains_key("torque"));
    let err = |e: serde_path_to_error::Error<serde_json::Error>| {
        let path = e.path().to_string();
        let key = if path == "." || path.is_empty() {
            "output".to_string()
        } else {
            path
        };
        Error::input(key, e.into_inner().to_string())
    };
    if space {
        serde_path_to_error::deserialize(value)
            .map(AnyOutput::Space)
            .map_err(err)
    } else {
        serde_path_to_error::deserialize(value)
            .map(AnyOutput::Plane)
            .map_err(err)
    }
}

impl AnyOutput {
    /// Whether every number is finite (an undefined torsion does not count).
    pub fn is_finite(&self) -> bool {
        match self {
            AnyOutput::Plane(o) => o.is_finite(),
            AnyOutput::Space(o) => o.is_finite(),
        }
    }
}
