//! The raw schema of a problem file (TOML, or the same as JSON), its parsing with errors
//! that name the dotted key at fault, and the checks and settings every kind shares.

use lath::space::DVec3;
use lath::{Energy, MAX_ORDER};
use serde::Deserialize;

use super::{InputFormat, DEFAULT_SAMPLES, DEFAULT_TOLERANCE, MAX_SAMPLES};
use crate::Error;

// ---------------------------------------------------------------------------------------------
// The raw schema.

/// A TOML table or JSON object holding `T`. Serde's derived structs also accept a sequence of
/// their fields in order; a problem file must name its keys, so only maps are taken.
pub(super) struct Table<T>(pub(super) T);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Table<T> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct MapOnly<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> serde::de::Visitor<'de> for MapOnly<T> {
            type Value = T;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table of named keys")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<T, A::Error> {
                T::deserialize(serde::de::value::MapAccessDeserializer::new(map))
            }
        }
        d.deserialize_map(MapOnly(std::marker::PhantomData))
            .map(Table)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawProblem {
    pub(super) length: Option<f64>,
    pub(super) stiffness: Option<f64>,
    pub(super) energy: Option<String>,
    pub(super) order: Option<f64>,
    pub(super) samples: Option<f64>,
    pub(super) tolerance: Option<f64>,
    pub(super) start: Option<Table<RawEnd>>,
    pub(super) end: Option<Table<RawEnd>>,
    pub(super) load: Option<Table<RawLoad>>,
    pub(super) solver: Option<Table<RawSolver>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSolver {
    pub(super) method: Option<String>,
    pub(super) degree: Option<f64>,
    pub(super) elements: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct RawEnd {
    pub(super) point: Option<Vec<f64>>,
    pub(super) angle: Option<f64>,
    pub(super) tangent: Option<Vec<f64>>,
    pub(super) frame: Option<Vec<f64>>,
    pub(super) curvature: Option<Num>,
    pub(super) curvature_rate: Option<Num>,
    pub(super) curvature_derivatives: Option<Vec<Num>>,
    pub(super) force: Option<Vec<f64>>,
    pub(super) moment: Option<Num>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLoad {
    pub(super) force: Option<Vec<f64>>,
    pub(super) moment: Option<Num>,
    pub(super) torque: Option<f64>,
}

/// A value that is a number in the plane and a vector in space (`curvature`, `moment`).
#[derive(Clone, Debug)]
pub(super) enum Num {
    Scalar(f64),
    Vector(Vec<f64>),
}

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Num;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number (plane) or a vector of numbers [x, y, z] (3D)")
            }
            fn visit_f64<E>(self, v: f64) -> Result<Num, E> {
                Ok(Num::Scalar(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Num, E> {
                Ok(Num::Scalar(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Num, E> {
                Ok(Num::Scalar(v as f64))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Num, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element::<f64>()? {
                    v.push(x);
                }
                Ok(Num::Vector(v))
            }
        }
        d.deserialize_any(V)
    }
}

// ---------------------------------------------------------------------------------------------
// Parsing.

pub(super) fn parse_raw(text: &str, format: InputFormat) -> Result<RawProblem, Error> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.trim().is_empty() {
        return Err(Error::input(
            "length",
            "the problem is empty: it needs at least `length`",
        ));
    }
    match format {
        InputFormat::Json => {
            let mut de = serde_json::Deserializer::from_str(text);
            let Table(raw) = serde_path_to_error::deserialize(&mut de).map_err(|e| {
                let path = e.path().to_string();
                json_error(&path, e.into_inner())
            })?;
            de.end().map_err(|e| json_error(".", e))?;
            Ok(raw)
        }
        InputFormat::Toml => {
            let de = toml::Deserializer::parse(text).map_err(|e| toml_syntax(text, &e))?;
            let Table(raw) = serde_path_to_error::deserialize(de).map_err(|e| {
                let path = e.path().to_string();
                data_error(&path, e.into_inner().message())
            })?;
            Ok(raw)
        }
    }
}

pub(super) fn json_error(path: &str, e: serde_json::Error) -> Error {
    use serde_json::error::Category;
    let full = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    let message = full.strip_suffix(&suffix).unwrap_or(&full).to_string();
    match e.classify() {
        Category::Syntax | Category::Eof | Category::Io => {
            Error::syntax(e.line(), e.column(), message)
        }
        Category::Data => data_error(path, &message),
    }
}

pub(super) fn toml_syntax(text: &str, e: &toml::de::Error) -> Error {
    let (line, column) = match e.span() {
        Some(span) => line_column(text, span.start),
        None => (1, 1),
    };
    Error::syntax(line, column, e.message().trim())
}

/// 1-based line and column (in characters) of byte offset `at`.
pub(super) fn line_column(text: &str, at: usize) -> (usize, usize) {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[start..].chars().count() + 1)
}

/// An error of the data model (wrong type, unknown or duplicate key) at `path`.
pub(super) fn data_error(path: &str, message: &str) -> Error {
    let message = message.trim();
    let top = path == "." || path.is_empty();
    // serde reports unknown and duplicate keys from the table that holds them (or from the
    // key itself, depending on the format): name the key in both cases.
    for prefix in ["unknown field `", "duplicate field `"] {
        if let Some(field) = message
            .strip_prefix(prefix)
            .and_then(|rest| rest.split('`').next())
        {
            let key = if top {
                field.to_string()
            } else if path == field || path.ends_with(&format!(".{field}")) {
                path.to_string()
            } else {
                format!("{path}.{field}")
            };
            return Error::input(key, message);
        }
    }
    let key = if top { "problem" } else { path };
    Error::input(key, message)
}

// ---------------------------------------------------------------------------------------------
// Checking and conversion.

pub(super) fn finite(key: &str, v: f64) -> Result<f64, Error> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::input(
            key,
            format!("must be a finite number, got {v}"),
        ))
    }
}

pub(super) fn vec2(key: &str, v: &[f64]) -> Result<[f64; 2], Error> {
    match v.len() {
        2 => {}
        3 => return Err(Error::input(key, "a plane problem takes [x, y] here")),
        n => {
            return Err(Error::input(
                key,
                format!("expected 2 numbers [x, y], got {n}"),
            ))
        }
    }
    Ok([
        finite(&format!("{key}.x"), v[0])?,
        finite(&format!("{key}.y"), v[1])?,
    ])
}

pub(super) fn vec3(key: &str, v: &[f64]) -> Result<DVec3, Error> {
    if v.len() != 3 {
        return Err(Error::input(
            key,
            format!(
                "a 3D problem takes 3 numbers [x, y, z] here, got {}",
                v.len()
            ),
        ));
    }
    Ok(DVec3::new(
        finite(&format!("{key}.x"), v[0])?,
        finite(&format!("{key}.y"), v[1])?,
        finite(&format!("{key}.z"), v[2])?,
    ))
}

/// The settings shared by both kinds of problem.
pub(super) struct Common {
    pub(super) length: f64,
    pub(super) stiffness: f64,
    pub(super) energy: Energy,
    pub(super) samples: usize,
    pub(super) tolerance: f64,
}

pub(super) fn common(raw: &RawProblem) -> Result<Common, Error> {
    let length = match raw.length {
        Some(v) => finite("length", v)?,
        None => {
            return Err(Error::input(
                "length",
                "missing: give the arc length of the curve (> 0)",
            ))
        }
    };
    let stiffness = finite("stiffness", raw.stiffness.unwrap_or(1.0))?;
    let energy = energy(raw)?;
    let samples = match raw.samples {
        None => DEFAULT_SAMPLES,
        Some(v) => {
            if !(v.is_finite() && v.fract() == 0.0 && v >= 2.0) {
                return Err(Error::input(
                    "samples",
                    format!("must be an integer >= 2, got {v}"),
                ));
            }
            if v > MAX_SAMPLES as f64 {
                return Err(Error::input(
                    "samples",
                    format!("at most {MAX_SAMPLES} are supported, got {v}"),
                ));
            }
            v as usize
        }
    };
    let tolerance = finite("tolerance", raw.tolerance.unwrap_or(DEFAULT_TOLERANCE))?;
    if !(lath::MIN_TOLERANCE..1.0).contains(&tolerance) {
        return Err(Error::input(
            "tolerance",
            format!(
                "must lie in [{:e}, 1) (below, rounding in double precision dominates), got \
                 {tolerance:e}",
                lath::MIN_TOLERANCE
            ),
        ));
    }
    Ok(Common {
        length,
        stiffness,
        energy,
        samples,
        tolerance,
    })
}

pub(super) fn energy(raw: &RawProblem) -> Result<Energy, Error> {
    match (&raw.energy, raw.order) {
        (Some(_), Some(_)) => Err(Error::input(
            "order",
            "give either `energy` or `order`, not both",
        )),
        (None, None) => Ok(Energy::DES),
        (Some(name), None) => energy_by_name(name),
        (None, Some(n)) => {
            if !(n.is_finite() && n.fract() == 0.0 && n >= 0.0) {
                return Err(Error::input(
                    "order",
                    format!("must be an integer >= 0, got {n}"),
                ));
            }
            if n > MAX_ORDER as f64 {
                return Err(Error::input(
                    "order",
                    format!("at most {MAX_ORDER} is supported, got {n}"),
                ));
            }
            Ok(Energy::Order(n as usize))
        }
    }
}

pub(crate) fn energy_by_name(name: &str) -> Result<Energy, Error> {
    let lower = name.trim().to_ascii_lowercase();
    let bad = || {
        Error::input(
            "energy",
            format!(
                "unknown energy `{name}`: expected \"des\", \"elastica\", \"des-alt\" or \
                 \"order-n\" (n = 0..={MAX_ORDER})"
            ),
        )
    };
    match lower.as_str() {
        "des" => Ok(Energy::DES),
        "elastica" => Ok(Energy::ELASTICA),
        "des-alt" => Ok(Energy::DesAlt),
        other => {
            let n: usize = other
                .strip_prefix("order-")
                .and_then(|n| n.parse().ok())
                .ok_or_else(bad)?;
            if n > MAX_ORDER {
                return Err(bad());
            }
            Ok(Energy::Order(n))
        }
    }
}
