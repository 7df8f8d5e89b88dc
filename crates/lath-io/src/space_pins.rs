//! Spatial spline problems through pins (`lath::space::spline`), read from TOML or JSON: a
//! pins file ([`crate::pins`]) whose pins are 3-vectors.
//!
//! ```toml
//! pins = [[1, 0, 0], [0, 1, 0.3], [-1, 0, 0], [0, -1, 0.3]]   # [x, y, z], at least two
//! closed = true
//! corners = []                    # pins where the tangent may break
//! tangents = [[0, [0, 1, 0]]]     # [pin, [x, y, z]]: prescribed tangents (normalised)
//! curvatures = [[0, [-1, 0, 0]]]  # [pin, [x, y, z]]: curvature vectors, with a tangent
//! energy = "des"                  # "des", "elastica", "order-n"
//! stiffness = 1.0
//! tension = 0.0
//! length = 7.0                    # free if omitted
//! samples = 101
//! tolerance = 1e-10
//! ```
//!
//! The result is the spatial output ([`SpaceOutput`]) with `pin_s` (arc length at each pin) and
//! `span_forces` (the constant force `[Fx, Fy, Fz]` of each span).

use crate::output::{Method, SpaceOutput};
use crate::pins::{check_keys, num, pairs, to_value, Common};
use crate::problem::InputFormat;
use crate::write::{render_space_sampled, OutputFormat};
use crate::{Error, Sampling};
use lath::space::spline::{Params, SpaceSplineProblem, SpaceSplineSolution};
use lath::space::DVec3;
use serde_json::{Map, Value};

/// A spatial spline problem read from a file.
#[derive(Clone, Debug, PartialEq)]
pub struct SpacePinsInput {
    /// The problem.
    pub problem: SpaceSplineProblem,
    /// Output samples, uniform in arc length (`>= 2`).
    pub samples: usize,
    /// Target accuracy relative to the mean chord, in `(0, 1)`.
    pub tolerance: f64,
}

impl SpacePinsInput {
    /// The solver parameters: the file's tolerance, the solver's defaults otherwise.
    pub fn params(&self) -> Params {
        Params::default().with_tolerance(self.tolerance)
    }
}

/// The spatial spline problem in `text`, if it is one (has `pins` whose first entry has three
/// coordinates); `None` otherwise (a plane pins file is [`crate::parse_pins`]'s).
pub fn parse_space_pins(text: &str, format: InputFormat) -> Option<Result<SpacePinsInput, Error>> {
    let v = to_value(text, format)?;
    let obj = v.as_object()?;
    first_pin_in_space(obj).then(|| from_object(obj))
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

pub(crate) fn from_object(obj: &Map<String, Value>) -> Result<SpacePinsInput, Error> {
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

/// The spatial output of a spline (sampled at `s`, or uniformly when `s` is `None`), with
/// `pin_s` and `span_forces`.
pub fn output(solution: &SpaceSplineSolution, s: Option<&[f64]>, samples: usize) -> SpaceOutput {
    let space = solution.as_space_solution();
    let mut out = match s {
        Some(s) => SpaceOutput::at(&space, Method::Solve, s),
        None => SpaceOutput::new(&space, Method::Solve, samples),
    };
    out.pin_s = Some(solution.pin_s.clone());
    out.span_forces = Some(solution.forces.iter().map(|f| f.to_array()).collect());
    out
}

/// Renders a spatial spline as `lath solve` does a spatial curve; JSON carries `pin_s` and
/// `span_forces`, the other formats are those of a spatial curve (CSV, OBJ, DXF, the SVG plan
/// view).
pub fn render(
    solution: &SpaceSplineSolution,
    sampling: &Sampling,
    format: OutputFormat,
    comb: bool,
) -> Result<String, Error> {
    if format == OutputFormat::Json {
        let s = sampling.space_positions(&solution.curve)?;
        let out = output(solution, Some(&s), sampling.samples);
        if !out.is_finite() {
            return Err(Error::Output(
                "the result has non-finite numbers; nothing written".into(),
            ));
        }
        Ok(out.to_json())
    } else {
        render_space_sampled(
            &solution.as_space_solution(),
            Method::Solve,
            sampling,
            format,
            comb,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let sol = lath::space::spline::solve(&p.problem, &p.params()).unwrap();
        let out = output(&sol, None, p.samples);
        assert_eq!(out.pin_s.as_ref().map(|v| v.len()), Some(4));
        assert_eq!(out.span_forces.as_ref().map(|v| v.len()), Some(4));
        let back: SpaceOutput = serde_json::from_str(&out.to_json()).unwrap();
        assert_eq!(back, out);
        for format in [
            OutputFormat::Csv,
            OutputFormat::Obj,
            OutputFormat::Dxf,
            OutputFormat::Svg,
        ] {
            let text = render(&sol, &Sampling::uniform(9), format, false).unwrap();
            assert!(!text.is_empty());
        }
    }
}
