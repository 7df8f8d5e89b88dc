//! A quick reader of the common case of a spline problem: a JSON object of plane pins with
//! only valid keys and values, deserialised straight into its types (no `serde_json::Value`
//! tree of the whole text, a map and a boxed value per number). It accepts exactly the texts
//! that `pins::from_object` reads without an error and gives the same
//! [`PinsInput`]; anything else (any error, a duplicate key, 3-vector pins, `null`, TOML) it
//! leaves to that general reader, which also words the messages.

use serde::{Deserialize, Deserializer};

use super::pins::PinsInput;
use super::schema::energy_by_name;
use super::{DEFAULT_SAMPLES, DEFAULT_TOLERANCE, MAX_SAMPLES};
use lath::plane::spline::SplineProblem;

/// The keys of the pins format, each with the JSON type it must have; `null` is
/// refused (the general reader refuses it too, by name).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanePins {
    pins: Vec<[f64; 2]>,
    #[serde(default, deserialize_with = "present")]
    closed: Option<bool>,
    #[serde(default, deserialize_with = "present")]
    corners: Option<Vec<f64>>,
    #[serde(default, deserialize_with = "present")]
    tangents: Option<Vec<(f64, f64)>>,
    #[serde(default, deserialize_with = "present")]
    curvatures: Option<Vec<(f64, f64)>>,
    #[serde(default, deserialize_with = "present")]
    energy: Option<String>,
    #[serde(default, deserialize_with = "present")]
    stiffness: Option<f64>,
    #[serde(default, deserialize_with = "present")]
    tension: Option<f64>,
    #[serde(default, deserialize_with = "present")]
    length: Option<f64>,
    #[serde(default, deserialize_with = "present")]
    samples: Option<f64>,
    #[serde(default, deserialize_with = "present")]
    tolerance: Option<f64>,
    #[serde(default, deserialize_with = "present")]
    order: Option<f64>,
}

/// A key that is present has a value of its type (not `null`).
fn present<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<Option<T>, D::Error> {
    T::deserialize(d).map(Some)
}

/// A pin index as the pins reader reads one: a finite integer `>= 0`.
fn index(x: f64) -> Option<usize> {
    (x.is_finite() && x >= 0.0 && x.fract() == 0.0).then_some(x as usize)
}

fn pairs(list: Option<Vec<(f64, f64)>>) -> Option<Vec<(usize, f64)>> {
    list.unwrap_or_default()
        .into_iter()
        .map(|(pin, v)| Some((index(pin)?, v)))
        .collect()
}

/// The plane spline problem in the JSON `text` when it is one without any fault; `None`
/// otherwise (the general reader then reads it, or says what is wrong).
pub(crate) fn read(text: &str) -> Option<PinsInput> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let p: PlanePins = serde_json::from_str(text).ok()?;
    let corners = p
        .corners
        .unwrap_or_default()
        .into_iter()
        .map(index)
        .collect::<Option<Vec<_>>>()?;
    let energy = match (p.energy, p.order) {
        (Some(_), Some(_)) => return None,
        (Some(e), None) => energy_by_name(&e).ok()?,
        (None, Some(n)) => lath::Energy::Order(index(n)?),
        (None, None) => lath::Energy::DES,
    };
    let samples = match p.samples {
        None => DEFAULT_SAMPLES,
        Some(s) if s.fract() == 0.0 && (2.0..=MAX_SAMPLES as f64).contains(&s) => s as usize,
        Some(_) => return None,
    };
    let problem = SplineProblem {
        pins: p.pins,
        closed: p.closed.unwrap_or(false),
        corners,
        tangents: pairs(p.tangents)?,
        curvatures: pairs(p.curvatures)?,
        energy,
        stiffness: p.stiffness.unwrap_or(1.0),
        tension: p.tension.unwrap_or(0.0),
        length: p.length,
    };
    Some(PinsInput {
        problem,
        samples,
        tolerance: p.tolerance.unwrap_or(DEFAULT_TOLERANCE),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::InputFormat;

    /// The general reader of the same text (`None`: not a spline problem).
    fn general(text: &str) -> Option<Result<PinsInput, crate::Error>> {
        let v = crate::input::pins::to_value(text, InputFormat::Json)?;
        let obj = v.as_object()?;
        obj.get("pins")?;
        Some(crate::input::pins::from_object(obj))
    }

    #[test]
    fn reads_what_the_general_reader_reads_and_leaves_it_the_rest() {
        let p = r#""pins": [[0, 0], [1, 1.5], [2e0, -3]]"#;
        let good = [
            format!("{{{p}}}"),
            format!("\u{feff}{{{p}, \"closed\": true, \"samples\": 7.0}}"),
            format!(
                "{{{p}, \"corners\": [1], \"tangents\": [[0, 0.25]], \"curvatures\": [[2, -1]], \
                 \"energy\": \" Elastica \", \"stiffness\": 2, \"tension\": 0.5, \"length\": 9, \
                 \"tolerance\": 1e-8}}"
            ),
            format!("{{{p}, \"order\": 2}}"),
            format!("{{\"samples\": 3, {p}}}"),
            r#"{"pins": []}"#.to_string(),
        ];
        for text in &good {
            let quick = read(text).unwrap_or_else(|| panic!("quick reader refused {text}"));
            let general = general(text).unwrap().unwrap();
            assert_eq!(quick, general, "{text}");
        }
        let left = [
            format!("{{{p}, \"closed\": null}}"),
            format!("{{{p}, \"tension\": null}}"),
            format!("{{{p}, \"corners\": [1.5]}}"),
            format!("{{{p}, \"corners\": [-1]}}"),
            format!("{{{p}, \"tangents\": [[0, 1, 2]]}}"),
            format!("{{{p}, \"tangents\": [[0.5, 1]]}}"),
            format!("{{{p}, \"order\": 2, \"energy\": \"des\"}}"),
            format!("{{{p}, \"energy\": \"nope\"}}"),
            format!("{{{p}, \"samples\": 1}}"),
            format!("{{{p}, \"samples\": 4.5}}"),
            format!("{{{p}, \"stiffness\": \"1\"}}"),
            format!("{{{p}, \"wobble\": 1}}"),
            format!("{{{p}, {p}}}"),
            format!("{{{p}}} trailing"),
            r#"{"pins": [[0, 0, 0], [1, 0, 0]]}"#.to_string(),
            r#"{"pins": [[0, 0], [1, 0, 0]]}"#.to_string(),
            r#"{"pins": "x"}"#.to_string(),
            r#"{"length": 1}"#.to_string(),
        ];
        for text in &left {
            assert_eq!(read(text), None, "{text}");
        }
        // a duplicate key the general reader takes (the last one) is left to it, which reads it
        assert!(matches!(general(&left[12]), Some(Ok(_))));
    }
}
