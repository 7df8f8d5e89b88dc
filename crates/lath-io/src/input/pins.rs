//! Spline problems through pins (`lath::plane::spline`, `lath::space::spline`), read from
//! TOML or JSON. Plane pins:
//!
//! ```toml
//! pins = [[0, 0], [1, 0.5], [2, 0.7]]   # at least two; [x, y]
//! closed = false                        # close the curve back to the first pin
//! corners = [1]                         # pins where the tangent may break
//! tangents = [[0, 0.3]]                 # [pin, angle in radians]: prescribed tangents
//! curvatures = [[2, 0.0]]               # [pin, kappa]: prescribed curvatures
//! energy = "des"                        # as elsewhere ("des", "elastica", "order-n")
//! stiffness = 1.0
//! tension = 0.0                         # adds tension * length to the energy
//! length = 3.0                          # the total length (free if omitted)
//! samples = 101
//! tolerance = 1e-10
//! ```
//!
//! Spatial pins: the same keys with 3-vectors (the first pin decides):
//!
//! ```toml
//! pins = [[1, 0, 0], [0, 1, 0.3], [-1, 0, 0], [0, -1, 0.3]]   # [x, y, z], at least two
//! closed = true
//! tangents = [[0, [0, 1, 0]]]     # [pin, [x, y, z]]: prescribed tangents (normalised)
//! curvatures = [[0, [-1, 0, 0]]]  # [pin, [x, y, z]]: curvature vectors, with a tangent
//! ```
//!
//! A file is a spline problem when it has the key `pins`; its result carries `pin_s` (arc
//! length at each pin) and `span_forces` (the constant force of each span), and a plane
//! spline's samples and drawings pass through the pins ([`crate::model`], [`crate::render`]).

use super::schema::energy_by_name;
use super::{InputFormat, DEFAULT_SAMPLES, DEFAULT_TOLERANCE, MAX_SAMPLES};
use crate::Error;
use lath::plane::spline::SplineProblem;
use lath::space::spline::SpaceSplineProblem;
use lath::space::DVec3;
use serde_json::{Map, Value};

/// A spline problem read from a file.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PinsInput {
    /// The problem.
    pub problem: SplineProblem,
    /// Output samples, uniform in arc length (`>= 2`).
    pub samples: usize,
    /// Target accuracy relative to the mean chord, in `(0, 1)`.
    pub tolerance: f64,
}

impl PinsInput {
    /// The solver parameters: the file's tolerance, the solver's defaults otherwise.
    #[cfg(test)]
    pub(crate) fn params(&self) -> lath::plane::spline::Params {
        lath::plane::spline::Params::default().with_tolerance(self.tolerance)
    }
}

pub(crate) fn to_value(text: &str, format: InputFormat) -> Option<Value> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    match format {
        InputFormat::Json => serde_json::from_str(text).ok(),
        InputFormat::Toml => toml::from_str::<toml::Value>(text)
            .ok()
            .and_then(|v| serde_json::to_value(v).ok()),
    }
}

/// The spline problem in `text`, if it is one (has `pins`); `None` for any other problem (or
/// text that does not parse: the other readers report that).
#[cfg(test)]
pub(crate) fn parse_pins(text: &str, format: InputFormat) -> Option<Result<PinsInput, Error>> {
    if format == InputFormat::Json {
        if let Some(input) = super::pins_json::read(text) {
            return Some(Ok(input));
        }
    }
    let v = to_value(text, format)?;
    let obj = v.as_object()?;
    obj.get("pins")?;
    Some(from_object(obj))
}

/// A spline problem through pins, plane or spatial.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum AnyPins {
    /// Pins `[x, y]`: [`lath::plane::spline`].
    Plane(PinsInput),
    /// Pins `[x, y, z]`: [`lath::space::spline`].
    Space(SpacePinsInput),
}

/// The spline problem in `text` (has `pins`), plane or spatial by the coordinates of its first
/// pin, from one reading of the text; `None` for any other problem (or text that does not
/// parse: the other readers report that).
pub(crate) fn parse_any_pins(text: &str, format: InputFormat) -> Option<Result<AnyPins, Error>> {
    // the common case (plane pins, no fault) read straight into its types
    if format == InputFormat::Json {
        if let Some(input) = super::pins_json::read(text) {
            return Some(Ok(AnyPins::Plane(input)));
        }
    }
    let v = to_value(text, format)?;
    let obj = v.as_object()?;
    obj.get("pins")?;
    if first_pin_in_space(obj) {
        Some(space_from_object(obj).map(AnyPins::Space))
    } else {
        Some(from_object(obj).map(AnyPins::Plane))
    }
}

pub(crate) fn num(v: &Value, key: &str) -> Result<f64, Error> {
    v.as_f64()
        .ok_or_else(|| Error::input(key, format!("must be a number, got {v}")))
}

pub(crate) fn index(v: &Value, key: &str) -> Result<usize, Error> {
    let x = num(v, key)?;
    if x.is_finite() && x >= 0.0 && x.fract() == 0.0 {
        Ok(x as usize)
    } else {
        Err(Error::input(
            key,
            format!("must be a pin index (integer >= 0), got {x}"),
        ))
    }
}

/// The list of `[pin, value]` pairs under `key` (empty if absent), each value read by `value`;
/// `what` names the value in messages (`value`, `[x, y, z]`).
pub(crate) fn pairs<T>(
    obj: &Map<String, Value>,
    key: &str,
    what: &str,
    value: impl Fn(&Value, &str) -> Result<T, Error>,
) -> Result<Vec<(usize, T)>, Error> {
    let Some(v) = obj.get(key) else {
        return Ok(Vec::new());
    };
    let arr = v
        .as_array()
        .ok_or_else(|| Error::input(key, format!("must be a list of [pin, {what}] pairs")))?;
    arr.iter()
        .enumerate()
        .map(|(i, p)| {
            let k = format!("{key}[{i}]");
            match p.as_array().map(|a| a.as_slice()) {
                Some([a, b]) => Ok((index(a, &k)?, value(b, &k)?)),
                _ => Err(Error::input(k, format!("must be a pair [pin, {what}]"))),
            }
        })
        .collect()
}

/// Refuses a key that no spline problem has.
pub(crate) fn check_keys(obj: &Map<String, Value>) -> Result<(), Error> {
    for k in obj.keys() {
        if !KEYS.contains(&k.as_str()) {
            return Err(Error::input(
                k.clone(),
                format!("unknown key in a spline (pins) problem; expected one of {KEYS:?}"),
            ));
        }
    }
    Ok(())
}

const KEYS: [&str; 12] = [
    "pins",
    "closed",
    "corners",
    "tangents",
    "curvatures",
    "energy",
    "stiffness",
    "tension",
    "length",
    "samples",
    "tolerance",
    "order",
];

pub(crate) fn from_object(obj: &Map<String, Value>) -> Result<PinsInput, Error> {
    check_keys(obj)?;
    let list = obj["pins"]
        .as_array()
        .ok_or_else(|| Error::input("pins", "must be a list of points [x, y]"))?;
    let mut dims = None;
    let mut pins = Vec::with_capacity(list.len());
    for (i, p) in list.iter().enumerate() {
        let key = format!("pins[{i}]");
        let a = p
            .as_array()
            .ok_or_else(|| Error::input(&key, "must be a point [x, y]"))?;
        if a.len() != 2 && a.len() != 3 {
            return Err(Error::input(
                &key,
                format!("must have 2 (or 3) coordinates, got {}", a.len()),
            ));
        }
        match dims {
            None => dims = Some(a.len()),
            Some(d) if d != a.len() => {
                return Err(Error::input(
                    "pins",
                    format!(
                        "mixed dimensions: pin 0 has {d} coordinates, pin {i} has {}",
                        a.len()
                    ),
                ))
            }
            _ => {}
        }
        let x = num(&a[0], &key)?;
        let y = num(&a[1], &key)?;
        pins.push([x, y]);
    }
    if dims == Some(3) {
        return Err(Error::input(
            "pins",
            "3-vector pins are a spatial spline, not a plane one",
        ));
    }
    let c = Common::read(obj)?;
    let problem = SplineProblem {
        pins,
        closed: c.closed,
        corners: c.corners,
        tangents: pairs(obj, "tangents", "value", num)?,
        curvatures: pairs(obj, "curvatures", "value", num)?,
        energy: c.energy,
        stiffness: c.stiffness,
        tension: c.tension,
        length: c.length,
    };
    Ok(PinsInput {
        problem,
        samples: c.samples,
        tolerance: c.tolerance,
    })
}

/// The keys a spline problem has whatever the dimension of its pins.
pub(crate) struct Common {
    pub closed: bool,
    pub corners: Vec<usize>,
    pub energy: lath::Energy,
    pub stiffness: f64,
    pub tension: f64,
    pub length: Option<f64>,
    pub samples: usize,
    pub tolerance: f64,
}

impl Common {
    /// Reads them from the problem's object (defaults where absent).
    pub(crate) fn read(obj: &Map<String, Value>) -> Result<Common, Error> {
        let closed = match obj.get("closed") {
            None => false,
            Some(v) => v
                .as_bool()
                .ok_or_else(|| Error::input("closed", "must be true or false"))?,
        };
        let corners = match obj.get("corners") {
            None => Vec::new(),
            Some(v) => v
                .as_array()
                .ok_or_else(|| Error::input("corners", "must be a list of pin indices"))?
                .iter()
                .map(|c| index(c, "corners"))
                .collect::<Result<_, _>>()?,
        };
        let energy = match (obj.get("energy"), obj.get("order")) {
            (Some(_), Some(_)) => {
                return Err(Error::input(
                    "order",
                    "give either `energy` or `order`, not both",
                ))
            }
            (Some(e), None) => energy_by_name(
                e.as_str()
                    .ok_or_else(|| Error::input("energy", "must be a name such as \"des\""))?,
            )?,
            (None, Some(n)) => lath::Energy::Order(index(n, "order")?),
            (None, None) => lath::Energy::DES,
        };
        let opt = |k: &str| obj.get(k).map(|v| num(v, k)).transpose();
        let samples = match opt("samples")? {
            None => DEFAULT_SAMPLES,
            Some(s) if s.fract() == 0.0 && (2.0..=MAX_SAMPLES as f64).contains(&s) => s as usize,
            Some(s) => {
                return Err(Error::input(
                    "samples",
                    format!("must be an integer in 2..={MAX_SAMPLES}, got {s}"),
                ))
            }
        };
        Ok(Common {
            closed,
            corners,
            energy,
            stiffness: opt("stiffness")?.unwrap_or(1.0),
            tension: opt("tension")?.unwrap_or(0.0),
            length: opt("length")?,
            samples,
            tolerance: opt("tolerance")?.unwrap_or(DEFAULT_TOLERANCE),
        })
    }
}

/// A spatial spline problem read from a file.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SpacePinsInput {
    /// The problem.
    pub problem: SpaceSplineProblem,
    /// Output samples, uniform in arc length (`>= 2`).
    pub samples: usize,
    /// Target accuracy relative to the mean chord, in `(0, 1)`.
    pub tolerance: f64,
}

impl SpacePinsInput {
    /// The solver parameters: the file's tolerance, the solver's defaults otherwise.
    #[cfg(test)]
    pub(crate) fn params(&self) -> lath::space::spline::Params {
        lath::space::spline::Params::default().with_tolerance(self.tolerance)
    }
}

/// The spatial spline problem in `text`, if it is one (has `pins` whose first entry has three
/// coordinates); `None` otherwise.
#[cfg(test)]
pub(crate) fn parse_space_pins(
    text: &str,
    format: InputFormat,
) -> Option<Result<SpacePinsInput, Error>> {
    let v = to_value(text, format)?;
    let obj = v.as_object()?;
    first_pin_in_space(obj).then(|| space_from_object(obj))
}

/// Whether the first of `pins` has three coordinates (a spatial spline).
pub(crate) fn first_pin_in_space(obj: &Map<String, Value>) -> bool {
    let first = obj
        .get("pins")
        .and_then(|p| p.as_array()?.first()?.as_array());
    first.is_some_and(|p| p.len() == 3)
}

fn vector(v: &Value, key: &str) -> Result<DVec3, Error> {
    match v.as_array().map(|a| a.as_slice()) {
        Some([x, y, z]) => Ok(DVec3::new(num(x, key)?, num(y, key)?, num(z, key)?)),
        _ => Err(Error::input(
            key,
            format!("must be a vector [x, y, z], got {v}"),
        )),
    }
}

pub(crate) fn space_from_object(obj: &Map<String, Value>) -> Result<SpacePinsInput, Error> {
    check_keys(obj)?;
    let list = obj["pins"]
        .as_array()
        .ok_or_else(|| Error::input("pins", "must be a list of points [x, y, z]"))?;
    let mut pins = Vec::with_capacity(list.len());
    for (i, p) in list.iter().enumerate() {
        let key = format!("pins[{i}]");
        let len = p.as_array().map(|a| a.len());
        if len != Some(3) {
            return Err(Error::input(
                "pins",
                match len {
                    Some(n @ 2) => {
                        format!("mixed dimensions: pin 0 has 3 coordinates, pin {i} has {n}")
                    }
                    Some(n) => format!("{key} must have 3 (or 2) coordinates, got {n}"),
                    None => format!("{key} must be a point [x, y, z]"),
                },
            ));
        }
        pins.push(vector(p, &key)?);
    }
    let c = Common::read(obj)?;
    let problem = SpaceSplineProblem {
        pins,
        closed: c.closed,
        corners: c.corners,
        tangents: pairs(obj, "tangents", "[x, y, z]", vector)?,
        curvatures: pairs(obj, "curvatures", "[x, y, z]", vector)?,
        energy: c.energy,
        stiffness: c.stiffness,
        tension: c.tension,
        length: c.length,
    };
    Ok(SpacePinsInput {
        problem,
        samples: c.samples,
        tolerance: c.tolerance,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::PlaneOutput;

    fn key(text: &str, format: InputFormat) -> String {
        match parse_pins(text, format) {
            Some(Err(Error::Input { key, .. })) => key,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn reads_a_pins_problem_and_only_that() {
        let t = "pins = [[0, 0], [1, 0.5], [2, 0]]\ncorners = [1]\ntangents = [[0, 0.25]]\n\
                 tension = 2\n";
        let p = parse_pins(t, InputFormat::Toml).unwrap().unwrap();
        assert_eq!(p.problem.pins, vec![[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]]);
        assert_eq!(p.problem.corners, vec![1]);
        assert_eq!(p.problem.tangents, vec![(0, 0.25)]);
        assert_eq!(p.problem.tension, 2.0);
        assert!(!p.problem.closed);
        assert!(parse_pins("length = 1\n", InputFormat::Toml).is_none());
        let j = r#"{"pins": [[0, 0], [1, 1], [2, 0]], "closed": true, "energy": "elastica"}"#;
        let p = parse_pins(j, InputFormat::Json).unwrap().unwrap();
        assert!(p.problem.closed);
        assert_eq!(p.problem.energy, lath::Energy::ELASTICA);
    }

    #[test]
    fn bad_pins_files_name_the_key() {
        let toml = InputFormat::Toml;
        assert_eq!(key("pins = [[0, 0, 1], [1, 0, 0]]\n", toml), "pins");
        assert_eq!(key("pins = [[0, 0], [1, 0, 0]]\n", toml), "pins");
        assert_eq!(key("pins = [[0, 0], [1, 0]]\nwobble = 1\n", toml), "wobble");
        assert_eq!(
            key("pins = [[0, 0], [1, 0]]\ncorners = [0.5]\n", toml),
            "corners"
        );
        let e = parse_pins("pins = [[0, 0, 1], [1, 0, 0]]\n", toml)
            .unwrap()
            .unwrap_err();
        assert!(e.to_string().contains("spatial spline"), "{e}");
    }

    #[test]
    fn output_carries_pin_s_and_span_forces() {
        let t = "pins = [[0, 0], [1, 0.5], [2, 0.7], [3, 0.6]]\nsamples = 5\n";
        let p = parse_pins(t, InputFormat::Toml).unwrap().unwrap();
        let sol = lath::plane::spline::solve(&p.problem, &p.params()).unwrap();
        let crate::Output::Plane(out) = crate::Output::new(&sol.into(), p.samples) else {
            panic!("a plane output")
        };
        assert_eq!(out.pin_s.as_ref().map(|v| v.len()), Some(4));
        assert_eq!(out.span_forces.as_ref().map(|v| v.len()), Some(3));
        let json = crate::Output::Plane(out.clone()).to_json();
        let back: PlaneOutput = serde_json::from_str(&json).unwrap();
        assert_eq!(back.pin_s, out.pin_s);
    }
}

#[cfg(test)]
mod space_tests {
    use super::*;
    use crate::model::SpaceOutput;
    use crate::{render, Export, OutputFormat};

    fn key(text: &str) -> String {
        match parse_space_pins(text, InputFormat::Toml) {
            Some(Err(Error::Input { key, .. })) => key,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn reads_a_space_pins_problem_and_only_that() {
        let t = "pins = [[0, 0, 0], [1, 0.5, 0.2], [2, 0, -0.1]]\ntangents = [[0, [0, 2, 0]]]\n\
                 curvatures = [[0, [1, 0, 0]]]\ntension = 2\n";
        let p = parse_space_pins(t, InputFormat::Toml).unwrap().unwrap();
        assert_eq!(p.problem.pins[1], DVec3::new(1.0, 0.5, 0.2));
        assert_eq!(p.problem.tangents, vec![(0, DVec3::new(0.0, 2.0, 0.0))]);
        assert_eq!(p.problem.curvatures, vec![(0, DVec3::X)]);
        assert_eq!(p.problem.tension, 2.0);
        assert!(parse_space_pins("pins = [[0, 0], [1, 0]]\n", InputFormat::Toml).is_none());
        assert!(parse_space_pins("length = 1\n", InputFormat::Toml).is_none());
        let j = r#"{"pins": [[0, 0, 0], [1, 1, 1], [2, 0, 1]], "closed": true}"#;
        assert!(
            parse_space_pins(j, InputFormat::Json)
                .unwrap()
                .unwrap()
                .problem
                .closed
        );
    }

    #[test]
    fn bad_space_pins_files_name_the_key() {
        assert_eq!(key("pins = [[0, 0, 1], [1, 0]]\n"), "pins");
        let e = parse_space_pins("pins = [[0, 0, 1], [1, 0, 2], [1, 0]]\n", InputFormat::Toml)
            .unwrap()
            .unwrap_err();
        assert!(e.to_string().contains("pin 2 has 2"), "{e}");
        assert_eq!(key("pins = [[0, 0, 1], [1, 0, 0]]\nwobble = 1\n"), "wobble");
        assert_eq!(
            key("pins = [[0, 0, 1], [1, 0, 0]]\ntangents = [[0, [1, 0]]]\n"),
            "tangents[0]"
        );
        assert_eq!(
            key("pins = [[0, 0, 1], [1, 0, 0]]\ncorners = [0.5]\n"),
            "corners"
        );
    }

    #[test]
    fn output_carries_pin_s_and_span_forces_and_reads_back() {
        let t = "pins = [[1, 0, 0], [0, 1, 0.3], [-1, 0, 0], [0, -1, 0.3]]\nclosed = true\n\
                 samples = 9\n";
        let p = parse_space_pins(t, InputFormat::Toml).unwrap().unwrap();
        let sol: lath::Solution = lath::space::spline::solve(&p.problem, &p.params())
            .unwrap()
            .into();
        let output = crate::Output::new(&sol, p.samples);
        let crate::Output::Space(out) = &output else {
            panic!("a spatial output")
        };
        assert_eq!(out.pin_s.as_ref().map(|v| v.len()), Some(4));
        assert_eq!(out.span_forces.as_ref().map(|v| v.len()), Some(4));
        let back: SpaceOutput = serde_json::from_str(&output.to_json()).unwrap();
        assert_eq!(&back, out);
        for format in [
            OutputFormat::Csv,
            OutputFormat::Obj,
            OutputFormat::Dxf,
            OutputFormat::Svg,
        ] {
            let text = render(&sol, &Export::new(format), 9).unwrap();
            assert!(!text.is_empty());
        }
    }
}
