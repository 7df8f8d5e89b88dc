//! Unit tests of parsing and the output formats.

use std::f64::consts::{PI, TAU};
use std::path::Path;

use lath::plane::PlaneSolution;
use lath::space::{DVec3, SpaceCurve};
use lath::{AnySpaceCurve, Energy, PlaneCurve, PlaneState, Report, Solution, N_DERIV};

use crate::format::svg::{self, fit_curve, fit_curve_to, to_svg, to_svg_space, SvgOptions};
use crate::input::{
    parse_any, parse_any_march, parse_any_solve, parse_march, parse_solve, parse_space_march,
    AnyMarch, AnySolve, ProblemInput, SpaceMarchInput, SpaceMethod,
};
use crate::model::Header;
use crate::*;

// ---------------------------------------------------------------------------------------------
// Helpers.

const R1_TOML: &str = r#"
length = 1.0
energy = "des"
[start]
point = [0.0, 0.0]
angle = 0.1
curvature = 0.5
curvature_rate = 3.0
[end]
point = [0.5639404407930605, 0.6183675279793057]
angle = 2.1
curvature = 3.5
curvature_rate = 3.0
"#;

const R1_JSON: &str = r#"{
  "length": 1.0, "energy": "des",
  "start": {"point": [0.0, 0.0], "angle": 0.1, "curvature": 0.5, "curvature_rate": 3.0},
  "end": {"point": [0.5639404407930605, 0.6183675279793057], "angle": 2.1,
          "curvature": 3.5, "curvature_rate": 3.0}
}"#;

fn toml_err(text: &str) -> Error {
    parse_solve(text, InputFormat::Toml).expect_err(text)
}

fn json_err(text: &str) -> Error {
    parse_solve(text, InputFormat::Json).expect_err(text)
}

fn march_err(text: &str) -> Error {
    parse_march(text, InputFormat::Toml).expect_err(text)
}

#[track_caller]
fn assert_key(e: &Error, key: &str) {
    match e {
        Error::Input { key: k, reason } => {
            assert_eq!(k, key, "reason: {reason}");
            assert!(!reason.is_empty());
        }
        other => panic!("expected an input error for `{key}`, got {other:?}"),
    }
}

fn reason(e: &Error) -> &str {
    match e {
        Error::Input { reason, .. } => reason,
        other => panic!("not an input error: {other:?}"),
    }
}

/// The clothoid `lambda = a + k0 s + k1 s^2 / 2` from the origin (R1 with a = 0.1, k0 = 0.5,
/// k1 = 3), positions by composite 8-point Gauss-Legendre quadrature.
#[derive(Clone, Debug)]
struct Clothoid {
    a: f64,
    k0: f64,
    k1: f64,
    length: f64,
}

const GL8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

impl Clothoid {
    fn r1() -> Self {
        Clothoid {
            a: 0.1,
            k0: 0.5,
            k1: 3.0,
            length: 1.0,
        }
    }
    fn angle(&self, s: f64) -> f64 {
        self.a + self.k0 * s + 0.5 * self.k1 * s * s
    }
}

impl PlaneCurve for Clothoid {
    fn length(&self) -> f64 {
        self.length
    }
    fn eval(&self, s: f64) -> PlaneState {
        let s = s.clamp(0.0, self.length);
        let panels = 32;
        let h = s / panels as f64;
        let (mut x, mut y) = (0.0, 0.0);
        for p in 0..panels {
            let mid = (p as f64 + 0.5) * h;
            for (xi, w) in GL8 {
                let a = self.angle(mid + 0.5 * h * xi);
                x += 0.5 * h * w * a.cos();
                y += 0.5 * h * w * a.sin();
            }
        }
        let mut curvature = [0.0; N_DERIV];
        curvature[0] = self.k0 + self.k1 * s;
        curvature[1] = self.k1;
        PlaneState {
            s,
            point: [x, y],
            angle: self.angle(s),
            curvature,
            moment: 0.0,
        }
    }
}

fn solution<C: PlaneCurve>(curve: C) -> PlaneSolution<C> {
    PlaneSolution {
        curve,
        energy_kind: Energy::DES,
        stiffness: 1.0,
        force: [0.0, 0.0],
        energy: 4.5,
        report: Report {
            converged: true,
            iterations: 5,
            residual: 1.25e-15,
            error_estimate: 3e-14,
            nodes: 24,
            notes: vec!["a note".into()],
        },
    }
}

/// The parts of `sol` but its curve, computed by `method`, as a [`lath::Solution`] of it has
/// them.
fn header<C: PlaneCurve>(sol: &PlaneSolution<C>, method: Method) -> Header<'_> {
    Header {
        method,
        energy_kind: sol.energy_kind,
        stiffness: sol.stiffness,
        energy: sol.energy,
        force: DVec3::new(sol.force[0], sol.force[1], 0.0),
        torque: 0.0,
        moment0: DVec3::new(0.0, 0.0, sol.moment0()),
        pin_s: None,
        span_forces: None,
        max_stretch_error: None,
        report: &sol.report,
    }
}

/// [`Output::new`] of a plane solution whose curve is of any type.
fn plane_output<C: PlaneCurve>(
    sol: &PlaneSolution<C>,
    method: Method,
    samples: usize,
) -> PlaneOutput {
    let s = Sampling::uniform(samples)
        .plane_positions(&sol.curve)
        .unwrap();
    PlaneOutput::at(&header(sol, method), &sol.curve, &s)
}

/// The [`Export`] of `format` sampled as `sampling` says (its fit accuracy for SVG only).
fn export(sampling: &Sampling, format: OutputFormat, comb: bool) -> Export {
    let svg = format == OutputFormat::Svg;
    Export {
        comb,
        chord_tolerance: sampling.chord_tolerance,
        accuracy: svg.then_some(sampling.accuracy),
        ..Export::new(format)
    }
}

/// [`render`] of a plane solution whose curve is of any type, sampled as `sampling` says.
fn render_plane<C: PlaneCurve>(
    sol: &PlaneSolution<C>,
    method: Method,
    sampling: &Sampling,
    format: OutputFormat,
    comb: bool,
) -> Result<String, Error> {
    let export = export(sampling, format, comb);
    let bytes = format::render_plane(&header(sol, method), &sol.curve, &export, sampling.samples)?;
    Ok(String::from_utf8(bytes).unwrap())
}

/// [`render`] of `sol`, sampled as `sampling` says.
fn render_sampled(
    sol: &Solution,
    sampling: &Sampling,
    format: OutputFormat,
    comb: bool,
) -> Result<String, Error> {
    let bytes = render(sol, &export(sampling, format, comb), sampling.samples)?;
    Ok(String::from_utf8(bytes).unwrap())
}

/// The spatial output of `sol` ([`Output::new`]).
fn space_output(sol: &Solution, samples: usize) -> SpaceOutput {
    match Output::new(sol, samples) {
        Output::Space(o) => o,
        Output::Plane(_) => panic!("a spatial output"),
    }
}

/// The spatial curve of `sol`.
fn space_curve(sol: &Solution) -> &AnySpaceCurve {
    sol.curve.as_space().expect("a spatial curve")
}

// ---------------------------------------------------------------------------------------------
// Parsing: the good cases.

#[test]
fn r1_toml_maps_to_the_core_problem() {
    let input = parse_solve(R1_TOML, InputFormat::Toml).unwrap();
    let p = input.problem;
    assert_eq!(p.length, 1.0);
    assert_eq!(p.stiffness, 1.0);
    assert_eq!(p.energy, Energy::DES);
    assert_eq!(p.start.point, Some([0.0, 0.0]));
    assert_eq!(p.start.angle, Some(0.1));
    assert_eq!(p.start.curvature[0], Some(0.5));
    assert_eq!(p.start.curvature[1], Some(3.0));
    assert!(p.start.curvature[2..].iter().all(Option::is_none));
    assert_eq!(p.start.force, None);
    assert_eq!(p.start.moment, None);
    assert_eq!(p.end.point, Some([0.5639404407930605, 0.6183675279793057]));
    assert_eq!(p.end.angle, Some(2.1));
    assert_eq!(p.end.curvature[0], Some(3.5));
    assert_eq!(p.end.curvature[1], Some(3.0));
    assert_eq!(input.samples, DEFAULT_SAMPLES);
    assert_eq!(input.tolerance, DEFAULT_TOLERANCE);
    assert_eq!(input.params().tolerance, 1e-10);
}

#[test]
fn json_reads_the_same_schema() {
    let t = parse_solve(R1_TOML, InputFormat::Toml).unwrap();
    let j = parse_solve(R1_JSON, InputFormat::Json).unwrap();
    assert_eq!(t, j);
    // null is an absent value in JSON.
    let j = parse_solve(r#"{"length": 2, "stiffness": null}"#, InputFormat::Json).unwrap();
    assert_eq!(j.problem.stiffness, 1.0);
}

#[test]
fn settings_and_energies() {
    let p = |t: &str| parse_solve(t, InputFormat::Toml).unwrap();
    let i = p("length = 2\nstiffness = 3\nsamples = 7\ntolerance = 1e-6\n");
    assert_eq!(
        (
            i.problem.length,
            i.problem.stiffness,
            i.samples,
            i.tolerance
        ),
        (2.0, 3.0, 7, 1e-6)
    );
    assert_eq!(
        p("length = 1\nenergy = \"elastica\"").problem.energy,
        Energy::ELASTICA
    );
    assert_eq!(
        p("length = 1\nenergy = \"des-alt\"").problem.energy,
        Energy::DesAlt
    );
    assert_eq!(
        p("length = 1\nenergy = \"des\"").problem.energy,
        Energy::DES
    );
    assert_eq!(
        p("length = 1\nenergy = \"order-3\"").problem.energy,
        Energy::Order(3)
    );
    assert_eq!(p("length = 1\norder = 0").problem.energy, Energy::ELASTICA);
    assert_eq!(p("length = 1\norder = 1").problem.energy, Energy::DES);
    assert_eq!(p("length = 1\norder = 2").problem.energy, Energy::Order(2));
    assert_eq!(p("length = 1").problem.energy, Energy::DES);
}

#[test]
fn curvature_derivatives_map_to_j_plus_one() {
    let i = parse_solve(
        "length = 1\norder = 3\n[start]\ncurvature = 1\ncurvature_derivatives = [2, 3, 4]\n\
         [end]\ncurvature_rate = 5\ncurvature_derivatives = []\nforce = [1, 2]\nmoment = 0.5",
        InputFormat::Toml,
    )
    .unwrap();
    let c = i.problem.start.curvature;
    assert_eq!(&c[..5], &[Some(1.0), Some(2.0), Some(3.0), Some(4.0), None]);
    assert_eq!(i.problem.end.curvature[1], Some(5.0));
    assert_eq!(i.problem.end.force, Some([1.0, 2.0]));
    assert_eq!(i.problem.end.moment, Some(0.5));
}

#[test]
fn march_problem_defaults_and_loads() {
    let m = parse_march("length = 1", InputFormat::Toml).unwrap();
    assert_eq!(m.problem.point, [0.0, 0.0]);
    assert_eq!(m.problem.angle, 0.0);
    assert_eq!(m.problem.curvature, [0.0; N_DERIV]);
    assert_eq!(m.problem.force, [0.0, 0.0]);
    assert_eq!(m.problem.moment, 0.0);
    assert_eq!(m.params().tolerance, 1e-10);

    let m = parse_march(
        "length = 2\nstiffness = 4\n[start]\npoint = [1, 2]\nangle = 0.1\ncurvature = 0.5\n\
         curvature_rate = 3\n[load]\nforce = [-1.5, 0.25]\nmoment = 0.75",
        InputFormat::Toml,
    )
    .unwrap();
    let p = m.problem;
    assert_eq!((p.length, p.stiffness, p.energy), (2.0, 4.0, Energy::DES));
    assert_eq!((p.point, p.angle), ([1.0, 2.0], 0.1));
    assert_eq!(&p.curvature[..3], &[0.5, 3.0, 0.0]);
    assert_eq!((p.force, p.moment), ([-1.5, 0.25], 0.75));

    // Order 2 marches from kappa .. kappa'''.
    let m = parse_march(
        "length = 1\norder = 2\n[start]\ntangent = [0, 2]\ncurvature_derivatives = [1, 2, 3]",
        InputFormat::Toml,
    )
    .unwrap();
    assert_eq!(m.problem.angle, PI / 2.0);
    assert_eq!(&m.problem.curvature[..5], &[0.0, 1.0, 2.0, 3.0, 0.0]);
}

#[test]
fn parse_any_tells_march_by_load() {
    let j = r#"{"length": 1, "load": {}}"#;
    assert!(matches!(
        parse_any(j, InputFormat::Json),
        Ok(ProblemInput::March(_))
    ));
    let j = r#"{"length": 1, "end": {"point": [0.5, 0]}}"#;
    assert!(matches!(
        parse_any(j, InputFormat::Json),
        Ok(ProblemInput::Solve(_))
    ));
    let j = r#"{"length": 1, "end": {}, "load": {}}"#;
    assert_key(&parse_any(j, InputFormat::Json).unwrap_err(), "end");
}

#[test]
fn input_format_by_extension() {
    let f = |p: &str| InputFormat::from_path(Path::new(p));
    assert_eq!(f("a/b.toml").unwrap(), InputFormat::Toml);
    assert_eq!(f("b.TOML").unwrap(), InputFormat::Toml);
    assert_eq!(f("b.json").unwrap(), InputFormat::Json);
    assert_eq!(f("-").unwrap(), InputFormat::Json);
    assert_key(&f("b.txt").unwrap_err(), "file");
    assert_key(&f("b").unwrap_err(), "file");
}

// ---------------------------------------------------------------------------------------------
// Parsing: every error names its key.

#[test]
fn non_finite_numbers_name_their_key() {
    assert_key(&toml_err("length = nan"), "length");
    assert_key(&toml_err("length = inf"), "length");
    assert_key(&toml_err("length = 1\nstiffness = -inf"), "stiffness");
    assert_key(&toml_err("length = 1\ntolerance = nan"), "tolerance");
    assert_key(
        &toml_err("length = 1\n[start]\npoint = [0, nan]"),
        "start.point.y",
    );
    assert_key(
        &toml_err("length = 1\n[end]\npoint = [inf, 0]"),
        "end.point.x",
    );
    assert_key(&toml_err("length = 1\n[start]\nangle = nan"), "start.angle");
    assert_key(
        &toml_err("length = 1\n[end]\ntangent = [nan, 1]"),
        "end.tangent.x",
    );
    assert_key(
        &toml_err("length = 1\n[end]\ncurvature = -inf"),
        "end.curvature",
    );
    assert_key(
        &toml_err("length = 1\n[end]\ncurvature_rate = nan"),
        "end.curvature_rate",
    );
    assert_key(
        &toml_err("length = 1\n[end]\ncurvature_derivatives = [1, nan]"),
        "end.curvature_derivatives[1]",
    );
    assert_key(
        &toml_err("length = 1\n[end]\nforce = [0, inf]"),
        "end.force.y",
    );
    assert_key(&toml_err("length = 1\n[end]\nmoment = nan"), "end.moment");
    assert_key(
        &march_err("length = 1\n[load]\nmoment = nan"),
        "load.moment",
    );
    assert_key(
        &march_err("length = 1\n[load]\nforce = [nan, 0]"),
        "load.force.x",
    );
    assert_key(
        &march_err("length = 1\n[start]\npoint = [0, inf]"),
        "start.point.y",
    );
    assert_key(&toml_err("length = 1\norder = nan"), "order");
    assert_key(&toml_err("length = 1\nsamples = inf"), "samples");
    assert!(reason(&toml_err("length = nan")).contains("finite"));
}

#[test]
fn vectors_must_have_two_or_three_components() {
    let e = toml_err("length = 1\n[start]\npoint = [0, 0, 0]");
    assert_key(&e, "start.point");
    assert_eq!(
        reason(&e),
        "3D boundary value problems are not supported yet"
    );
    let e = json_err(r#"{"length": 1, "end": {"tangent": [1, 0, 0]}}"#);
    assert_key(&e, "end.tangent");
    assert!(reason(&e).contains("3D"));
    assert_key(&toml_err("length = 1\n[end]\nforce = [1]"), "end.force");
    assert_key(&toml_err("length = 1\n[end]\npoint = []"), "end.point");
    assert_key(
        &toml_err("length = 1\n[end]\npoint = [1, 2, 3, 4]"),
        "end.point",
    );
    // A plane march refuses a 3D problem (parse_any_march takes it).
    assert_key(
        &march_err("length = 1\n[load]\nforce = [1, 2, 3]"),
        "load.force",
    );
    assert_key(
        &march_err("length = 1\n[load]\nforce = [1, 2, 3, 4]"),
        "load.force",
    );
    assert_key(&toml_err("length = 1\n[end]\npoint = 3"), "end.point");
    assert_key(
        &toml_err("length = 1\n[end]\npoint = [1, \"a\"]"),
        "end.point[1]",
    );
}

#[test]
fn tangent_errors() {
    assert_key(
        &toml_err("length = 1\n[start]\ntangent = [0, 0]"),
        "start.tangent",
    );
    assert_key(
        &toml_err("length = 1\n[end]\ntangent = [0.0, -0.0]"),
        "end.tangent",
    );
    let e = toml_err("length = 1\n[end]\nangle = 1\ntangent = [1, 0]");
    assert_key(&e, "end.tangent");
    assert!(reason(&e).contains("not both"));
    assert_key(
        &march_err("length = 1\n[start]\ntangent = [0, 0]"),
        "start.tangent",
    );
}

#[test]
fn curvature_clashes_and_limits() {
    let e = toml_err("length = 1\n[start]\ncurvature_rate = 1\ncurvature_derivatives = [1]");
    assert_key(&e, "start.curvature_derivatives[0]");
    assert!(reason(&e).contains("curvature_rate"));
    assert_key(
        &toml_err("length = 1\n[start]\ncurvature_derivatives = [1, 2, 3, 4, 5, 6, 7, 8, 9]"),
        "start.curvature_derivatives",
    );
}

#[test]
fn settings_errors() {
    assert_key(&toml_err("length = 1\nsamples = 1"), "samples");
    assert_key(&toml_err("length = 1\nsamples = 0"), "samples");
    assert_key(&toml_err("length = 1\nsamples = -5"), "samples");
    assert_key(&toml_err("length = 1\nsamples = 2.5"), "samples");
    assert_key(&toml_err("length = 1\nsamples = 1e12"), "samples");
    assert_key(&toml_err("length = 1\nsamples = \"10\""), "samples");
    assert_key(&toml_err("length = 1\ntolerance = 0"), "tolerance");
    assert_key(&toml_err("length = 1\ntolerance = 1"), "tolerance");
    assert_key(&toml_err("length = 1\ntolerance = -1e-3"), "tolerance");
    assert_key(&toml_err("length = 1\norder = -1"), "order");
    assert_key(&toml_err("length = 1\norder = 1.5"), "order");
    assert_key(&toml_err("length = 1\norder = 99"), "order");
    assert_key(&json_err(r#"{"length": 1, "order": 0.5}"#), "order");
    assert_key(
        &toml_err("length = 1\norder = 1\nenergy = \"des\""),
        "order",
    );
    assert_key(&toml_err("length = 1\nenergy = \"spline\""), "energy");
    assert_key(&toml_err("length = 1\nenergy = \"order-9\""), "energy");
    assert_key(&toml_err("length = 1\nenergy = 1"), "energy");
    assert_key(&toml_err("length = \"1\""), "length");
    assert_key(&toml_err("stiffness = 1"), "length");
}

#[test]
fn unknown_keys_are_named() {
    let e = toml_err("length = 1\nlenght = 2");
    assert_key(&e, "lenght");
    assert!(reason(&e).contains("unknown field"));
    assert_key(
        &toml_err("length = 1\n[start]\npoints = [0, 0]"),
        "start.points",
    );
    assert_key(&toml_err("length = 1\n[end]\nkappa = 1"), "end.kappa");
    assert_key(&toml_err("length = 1\n[middle]\npoint = [0, 0]"), "middle");
    assert_key(&march_err("length = 1\n[load]\ntorque = 1"), "load.torque");
    assert_key(
        &json_err(r#"{"length": 1, "start": {"angel": 1}}"#),
        "start.angel",
    );
    assert_key(&json_err(r#"{"length": 1, "x": 1}"#), "x");
}

#[test]
fn wrong_shapes_are_named() {
    assert_key(&toml_err("length = 1\nstart = 3"), "start");
    assert_key(&json_err(r#"{"length": 1, "start": [0, 0]}"#), "start");
    assert_key(&json_err("[1, 1]"), "problem");
    assert_key(&json_err("3"), "problem");
    assert_key(&json_err(r#"{"length": 1, "length": 2}"#), "length");
}

#[test]
fn empty_files() {
    for format in [InputFormat::Toml, InputFormat::Json] {
        for text in ["", "  \n\t\n", "\u{feff}"] {
            let e = parse_solve(text, format).unwrap_err();
            assert_key(&e, "length");
            assert!(reason(&e).contains("empty"));
        }
    }
    // An empty JSON object, or a TOML file of comments only, lacks `length`.
    assert_key(&json_err("{}"), "length");
    assert_key(&toml_err("# nothing\n"), "length");
}

#[test]
fn malformed_files_give_line_and_column() {
    match toml_err("length = 1\n[start]\npoint = [0, 0\n") {
        Error::Syntax { line, message, .. } => {
            assert_eq!(line, 3);
            assert!(!message.is_empty());
        }
        e => panic!("{e:?}"),
    }
    match toml_err("length = 1\nlength = 2\n") {
        Error::Syntax { line, column, .. } => assert_eq!((line, column), (2, 1)),
        e => panic!("{e:?}"),
    }
    match json_err("{\n  \"length\": 1,\n  \"start\": {\"point\": [0, 0}\n}") {
        Error::Syntax { line, column, .. } => assert_eq!((line, column), (3, 27)),
        e => panic!("{e:?}"),
    }
    match json_err(r#"{"length": 1} trailing"#) {
        Error::Syntax { line, .. } => assert_eq!(line, 1),
        e => panic!("{e:?}"),
    }
    match json_err(r#"{"length": 1"#) {
        Error::Syntax { line, .. } => assert_eq!(line, 1),
        e => panic!("{e:?}"),
    }
    // JSON has no infinity: a huge number is a syntax error.
    assert!(json_err(r#"{"length": 1e999}"#).is_input());
    let e = toml_err("length = = 1");
    assert!(e.is_input());
    assert!(e.to_string().starts_with("line 1, column "), "{e}");
}

#[test]
fn solve_and_march_tables_do_not_mix() {
    let e = toml_err("length = 1\n[load]\nforce = [0, 0]");
    assert_key(&e, "load");
    assert_key(&march_err("length = 1\n[end]\npoint = [1, 0]"), "end");
    assert_key(
        &march_err("length = 1\n[start]\nforce = [1, 0]"),
        "start.force",
    );
    assert_key(
        &march_err("length = 1\n[start]\nmoment = 1"),
        "start.moment",
    );
    // DES marches from kappa and kappa'; kappa'' is the moment's.
    assert_key(
        &march_err("length = 1\n[start]\ncurvature_derivatives = [1, 2]"),
        "start.curvature_derivatives[1]",
    );
    // The elastica's curvature is its moment.
    let e = march_err("length = 1\nenergy = \"elastica\"\n[start]\ncurvature = 1");
    assert_key(&e, "start.curvature");
    assert!(reason(&e).contains("load.moment"));
    assert_key(
        &march_err("length = 1\nenergy = \"elastica\"\n[start]\ncurvature_rate = 1"),
        "start.curvature_rate",
    );
}

#[test]
fn core_checks_are_left_to_the_core() {
    // Positivity and consistency are lath's to check; lath-io passes the values through.
    let i = parse_solve("length = -1\nstiffness = 0", InputFormat::Toml).unwrap();
    assert_eq!((i.problem.length, i.problem.stiffness), (-1.0, 0.0));
    let i = parse_solve(
        "length = 1\n[end]\nangle = 1\nmoment = 2",
        InputFormat::Toml,
    )
    .unwrap();
    assert_eq!(
        (i.problem.end.angle, i.problem.end.moment),
        (Some(1.0), Some(2.0))
    );
}

// ---------------------------------------------------------------------------------------------
// Tangents.

#[test]
fn nearest_branch_picks_the_nearest_multiple() {
    assert_eq!(nearest_branch(0.5, 0.0), 0.5);
    assert!((nearest_branch(0.2, 6.0) - (0.2 + TAU)).abs() < 1e-15);
    assert!((nearest_branch(-3.0, 3.0) - (-3.0 + TAU)).abs() < 1e-15);
    assert!((nearest_branch(3.0, -20.0) - (3.0 - 4.0 * TAU)).abs() < 1e-13);
}

#[test]
fn tangents_become_angles() {
    let angle_of = |text: &str| {
        let p = parse_solve(text, InputFormat::Toml).unwrap().problem;
        (p.start.angle, p.end.angle)
    };
    // The start takes atan2 as it is.
    let (a, _) = angle_of("length = 1\n[start]\ntangent = [-1, -1e-9]");
    assert!((a.unwrap() + PI).abs() < 1e-8);
    let (a, _) = angle_of("length = 1\n[start]\ntangent = [0, 3]");
    assert_eq!(a, Some(PI / 2.0));

    // The end: nearest the start angle.
    let r1 = [2.1f64.cos(), 2.1f64.sin()];
    let (_, b) = angle_of(&format!(
        "length = 1\n[start]\nangle = 0.1\n[end]\ntangent = [{}, {}]",
        r1[0], r1[1]
    ));
    assert!((b.unwrap() - 2.1).abs() < 1e-15);
    let (_, b) = angle_of("length = 1\n[start]\nangle = 6.0\n[end]\ntangent = [1, 0.2]");
    assert!((b.unwrap() - (0.2f64.atan() + TAU)).abs() < 1e-14);
    // ... also when the start gives a tangent.
    let (a, b) =
        angle_of("length = 1\n[start]\ntangent = [-1, 0.01]\n[end]\ntangent = [-1, -0.01]");
    assert!((a.unwrap() - (PI - 0.01f64.atan())).abs() < 1e-14);
    assert!((b.unwrap() - (PI + 0.01f64.atan())).abs() < 1e-14);

    // No start angle, both points: nearest the chord.
    let (a, b) = angle_of(
        "length = 2\n[start]\npoint = [0, 0]\n[end]\npoint = [-1, 0.01]\ntangent = [-1, -0.1]",
    );
    assert_eq!(a, None);
    assert!((b.unwrap() - (PI + 0.1f64.atan())).abs() < 1e-14);

    // Coincident points or one point only: atan2 as it is.
    let (_, b) = angle_of(
        "length = 2\n[start]\npoint = [1, 1]\n[end]\npoint = [1, 1]\ntangent = [-1, -0.1]",
    );
    assert!((b.unwrap() - (-PI + 0.1f64.atan())).abs() < 1e-14);
    let (_, b) = angle_of("length = 2\n[end]\npoint = [-1, 0]\ntangent = [-1, -0.1]");
    assert!((b.unwrap() - (-PI + 0.1f64.atan())).abs() < 1e-14);
}

// ---------------------------------------------------------------------------------------------
// Output.

const JSON_KEYS: [&str; 20] = [
    "length",
    "stiffness",
    "energy_kind",
    "method",
    "converged",
    "iterations",
    "residual",
    "error_estimate",
    "nodes",
    "notes",
    "energy",
    "force",
    "moment0",
    "s",
    "point",
    "tangent",
    "angle",
    "curvature",
    "curvature_rate",
    "moment",
];

#[test]
fn output_samples_the_curve() {
    let sol = solution(Clothoid::r1());
    let out = plane_output(&sol, Method::Solve, 11);
    assert_eq!(out.s.len(), 11);
    assert_eq!(out.s[0], 0.0);
    assert_eq!(out.s[10], 1.0);
    assert!((out.point[10][0] - 0.5639404407930605).abs() < 1e-14);
    assert!((out.point[10][1] - 0.6183675279793057).abs() < 1e-14);
    assert!((out.angle[10] - 2.1).abs() < 1e-15);
    assert_eq!(out.curvature[10], 3.5);
    assert_eq!(out.curvature_rate[3], 3.0);
    assert_eq!(out.tangent[0], [0.1f64.cos(), 0.1f64.sin()]);
    assert_eq!(out.energy_kind, "des");
    assert_eq!(out.method, Method::Solve);
    assert_eq!(out.moment0, 0.0);
    assert!(out.is_finite());
}

#[test]
fn json_round_trip_with_exact_keys() {
    let sol = solution(Clothoid::r1());
    let out = plane_output(&sol, Method::March, 21);
    let text = out.to_json();
    assert!(text.ends_with('\n'));
    let back: PlaneOutput = serde_json::from_str(&text).unwrap();
    assert_eq!(back, out, "full precision round trip");

    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let obj = v.as_object().unwrap();
    let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
    let mut want = JSON_KEYS.to_vec();
    keys.sort_unstable();
    want.sort_unstable();
    assert_eq!(keys, want);
    assert_eq!(obj["method"], "march");
    assert_eq!(obj["energy_kind"], "des");
    assert_eq!(obj["converged"], true);
    assert_eq!(obj["notes"][0], "a note");
    assert_eq!(obj["force"].as_array().unwrap().len(), 2);
    assert_eq!(obj["point"][20].as_array().unwrap().len(), 2);
    assert_eq!(obj["residual"].as_f64(), Some(1.25e-15));

    let line = Output::Plane(out.clone()).to_json_line();
    assert!(!line.contains('\n'));
    assert_eq!(serde_json::from_str::<PlaneOutput>(&line).unwrap(), out);
}

#[test]
fn json_writes_non_finite_as_null() {
    let mut sol = solution(Clothoid::r1());
    sol.report.residual = f64::NAN;
    let out = plane_output(&sol, Method::Solve, 2);
    let v: serde_json::Value = serde_json::from_str(&out.to_json()).unwrap();
    assert!(v["residual"].is_null());
    let back: PlaneOutput = serde_json::from_str(&out.to_json()).unwrap();
    assert!(back.residual.is_nan());
}

#[test]
fn csv_round_trip() {
    let sol = solution(Clothoid::r1());
    let out = plane_output(&sol, Method::Solve, 17);
    let text = out.to_csv();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("s,x,y,angle,curvature,curvature_rate,moment")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 17);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(
            r,
            &vec![
                out.s[i],
                out.point[i][0],
                out.point[i][1],
                out.angle[i],
                out.curvature[i],
                out.curvature_rate[i],
                out.moment[i]
            ]
        );
    }
}

pub(crate) fn svg_path<'a>(doc: &'a roxmltree::Document, id: &str) -> Option<&'a str> {
    doc.descendants()
        .find(|n| n.has_tag_name("path") && n.attribute("id") == Some(id))
        .and_then(|n| n.attribute("d"))
}

#[test]
fn svg_is_xml_and_its_path_follows_the_curve() {
    let curve = Clothoid::r1();
    let text = to_svg(&curve, &SvgOptions::default()).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
    let root = doc.root_element();
    assert!(root.has_tag_name("svg"));
    assert!(root.attribute("viewBox").is_some());
    assert!(svg_path(&doc, "comb").is_none());

    let d = svg_path(&doc, "curve").unwrap();
    let path = kurbo::BezPath::from_svg(d).unwrap();
    let segs: Vec<kurbo::PathSeg> = path.segments().collect();
    assert!(!segs.is_empty());
    assert!(segs.iter().all(|s| matches!(s, kurbo::PathSeg::Cubic(_))));
    let first = kurbo::ParamCurve::start(&segs[0]);
    let last = kurbo::ParamCurve::end(segs.last().unwrap());
    let (a, b) = (curve.eval(0.0).point, curve.eval(1.0).point);
    assert!((first.x - a[0]).abs() < 1e-12 && (first.y - a[1]).abs() < 1e-12);
    assert!((last.x - b[0]).abs() < 1e-12 && (last.y - b[1]).abs() < 1e-12);

    // The Beziers stay within the fit accuracy of the curve.
    let dense = curve.samples(4001);
    for seg in &segs {
        for k in 0..=8 {
            let p = kurbo::ParamCurve::eval(seg, k as f64 / 8.0);
            let d = dense
                .iter()
                .map(|st| (st.point[0] - p.x).hypot(st.point[1] - p.y))
                .fold(f64::INFINITY, f64::min);
            assert!(d < 2e-4, "{d}");
        }
    }

    // The view box holds the curve, the y axis flipped: svg y = -y.
    let vb: Vec<f64> = root
        .attribute("viewBox")
        .unwrap()
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    for st in &dense {
        let (x, y) = (st.point[0], -st.point[1]);
        assert!(x > vb[0] && x < vb[0] + vb[2] && y > vb[1] && y < vb[1] + vb[3]);
    }
    assert!(text.contains("scale(1,-1)"));
}

#[test]
fn svg_comb() {
    let curve = Clothoid::r1();
    let options = SvgOptions::default().with_comb(true).with_comb_teeth(31);
    let text = to_svg(&curve, &options).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let outline = kurbo::BezPath::from_svg(svg_path(&doc, "comb").unwrap()).unwrap();
    assert_eq!(outline.elements().len(), 31);
    let teeth = kurbo::BezPath::from_svg(svg_path(&doc, "comb-teeth").unwrap()).unwrap();
    assert_eq!(teeth.elements().len(), 62);
    // Positive curvature: the teeth point away from the centre of curvature (to the right of
    // the tangent).
    let st = curve.eval(0.0);
    let [tx, ty] = st.tangent();
    if let kurbo::PathEl::LineTo(tip) = teeth.elements()[1] {
        let (dx, dy) = (tip.x - st.point[0], tip.y - st.point[1]);
        assert!(tx * dy - ty * dx < 0.0);
    } else {
        panic!("teeth are line segments");
    }
    // A straight line has no comb to draw.
    let line = Clothoid {
        a: 0.3,
        k0: 0.0,
        k1: 0.0,
        length: 2.0,
    };
    let text = to_svg(&line, &options).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    assert!(svg_path(&doc, "comb").is_none());
    assert!(svg_path(&doc, "curve").is_some());
}

/// A curve whose points are NaN.
struct Broken;
impl PlaneCurve for Broken {
    fn length(&self) -> f64 {
        1.0
    }
    fn eval(&self, s: f64) -> PlaneState {
        PlaneState {
            s,
            point: [f64::NAN, 0.0],
            angle: f64::NAN,
            curvature: [0.0; N_DERIV],
            moment: 0.0,
        }
    }
}

#[test]
fn non_finite_results_are_refused() {
    assert!(matches!(fit_curve(&Broken), Err(Error::Output(_))));
    for format in [OutputFormat::Json, OutputFormat::Csv, OutputFormat::Svg] {
        // (a comb is for SVG only: an input error elsewhere)
        let comb = format == OutputFormat::Svg;
        let e =
            render_plane(&solution(Broken), Method::March, &uniform(5), format, comb).unwrap_err();
        assert!(!e.is_input());
    }
}

#[test]
fn render_formats() {
    let sol = solution(Clothoid::r1());
    let json = render_plane(&sol, Method::Solve, &uniform(5), OutputFormat::Json, false).unwrap();
    assert_eq!(
        serde_json::from_str::<PlaneOutput>(&json).unwrap().s.len(),
        5
    );
    let csv = render_plane(&sol, Method::Solve, &uniform(5), OutputFormat::Csv, false).unwrap();
    assert_eq!(csv.lines().count(), 6);
    let svg = render_plane(&sol, Method::Solve, &uniform(5), OutputFormat::Svg, true).unwrap();
    assert!(roxmltree::Document::parse(&svg).is_ok());
}

#[test]
fn output_format_names() {
    let f = |p: &str| OutputFormat::from_path(Path::new(p));
    assert_eq!(f("x.json"), Some(OutputFormat::Json));
    assert_eq!(f("dir/x.CSV"), Some(OutputFormat::Csv));
    assert_eq!(f("x.svg"), Some(OutputFormat::Svg));
    assert_eq!(f("x.txt"), None);
    assert_eq!(f("x"), None);
    assert_eq!(f("x.obj"), Some(OutputFormat::Obj));
    assert_eq!(f("dir/x.DXF"), Some(OutputFormat::Dxf));
    assert_eq!("SVG".parse::<OutputFormat>().unwrap(), OutputFormat::Svg);
    assert_eq!("obj".parse::<OutputFormat>().unwrap(), OutputFormat::Obj);
    assert_eq!("Dxf".parse::<OutputFormat>().unwrap(), OutputFormat::Dxf);
    assert_key(&"png".parse::<OutputFormat>().unwrap_err(), "format");
}

// ---------------------------------------------------------------------------------------------
// Atomic writes.

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn atomic_writes_leave_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out.json");
    write_atomic(&target, b"first").unwrap();
    write_atomic(&target, b"second").unwrap();
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "second");
    assert_eq!(entries(dir.path()), vec!["out.json".to_string()]);

    // Into a missing directory: an I/O error, nothing written.
    let e = write_atomic(&dir.path().join("missing/out.json"), b"x").unwrap_err();
    assert!(matches!(e, Error::Io { .. }) && !e.is_input());
    // Over a directory: the rename fails and the temporary file is removed.
    std::fs::create_dir(dir.path().join("sub")).unwrap();
    assert!(write_atomic(&dir.path().join("sub"), b"x").is_err());
    assert_eq!(
        entries(dir.path()),
        vec!["out.json".to_string(), "sub".to_string()]
    );
    assert!(entries(&dir.path().join("sub")).is_empty());
}

#[cfg(unix)]
#[test]
fn atomic_writes_go_through_symbolic_links() {
    let dir = tempfile::tempdir().unwrap();
    let real = dir.path().join("real");
    std::fs::create_dir(&real).unwrap();
    let file = real.join("out.json");
    std::fs::write(&file, "old").unwrap();
    // A relative link in another directory, and a link to that link.
    let link = dir.path().join("link.json");
    std::os::unix::fs::symlink("real/out.json", &link).unwrap();
    let link2 = dir.path().join("link2.json");
    std::os::unix::fs::symlink(&link, &link2).unwrap();
    write_atomic(&link, b"new").unwrap();
    write_atomic(&link2, b"newer").unwrap();
    for l in [&link, &link2] {
        assert!(std::fs::symlink_metadata(l)
            .unwrap()
            .file_type()
            .is_symlink());
    }
    assert_eq!(
        std::fs::read_link(&link).unwrap(),
        Path::new("real/out.json")
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "newer");
    // The temporary files were in the file's directory, and are gone.
    assert_eq!(entries(dir.path()), ["link.json", "link2.json", "real"]);
    assert_eq!(entries(&real), ["out.json"]);

    // A dangling link creates the file it points to.
    let dangling = dir.path().join("dangling.json");
    std::os::unix::fs::symlink("real/new.json", &dangling).unwrap();
    write_atomic(&dangling, b"created").unwrap();
    assert!(std::fs::symlink_metadata(&dangling)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(
        std::fs::read_to_string(real.join("new.json")).unwrap(),
        "created"
    );

    // A loop of links is an error naming the path, and nothing is written.
    let a = dir.path().join("a");
    std::os::unix::fs::symlink("b", &a).unwrap();
    std::os::unix::fs::symlink("a", dir.path().join("b")).unwrap();
    let e = write_atomic(&a, b"x").unwrap_err();
    assert!(e.to_string().starts_with(&a.display().to_string()), "{e}");
    assert_eq!(
        entries(dir.path()),
        ["a", "b", "dangling.json", "link.json", "link2.json", "real"]
    );
}

#[cfg(unix)]
#[test]
fn atomic_writes_keep_the_permissions() {
    use std::os::unix::fs::PermissionsExt;
    // (in octal, as the messages show them)
    let mode = |p: &Path| {
        format!(
            "{:o}",
            std::fs::metadata(p).unwrap().permissions().mode() & 0o7777
        )
    };
    let dir = tempfile::tempdir().unwrap();
    for m in [0o600, 0o640, 0o755, 0o444] {
        let path = dir.path().join(format!("out-{m:o}.json"));
        std::fs::write(&path, "old").unwrap();
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(m)).unwrap();
        write_atomic(&path, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        assert_eq!(mode(&path), format!("{m:o}"), "{}", path.display());
        // And in parts, through a link.
        let link = dir.path().join(format!("link-{m:o}"));
        std::os::unix::fs::symlink(&path, &link).unwrap();
        let mut file = AtomicFile::create(&link).unwrap();
        file.write_all(b"newer").unwrap();
        file.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "newer");
        assert_eq!(mode(&path), format!("{m:o}"), "{}", path.display());
    }
    // Set-id bits are not carried over to the replacement.
    let path = dir.path().join("setuid");
    std::fs::write(&path, "old").unwrap();
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o4750)).unwrap();
    write_atomic(&path, b"new").unwrap();
    assert_eq!(mode(&path), "750");
}

#[cfg(unix)]
#[test]
fn atomic_writes_go_into_a_fifo() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: mkfifo failed");
        return;
    }
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(&fifo).unwrap())
    };
    let contents: Vec<u8> = (0..200_000u32).flat_map(|i| i.to_le_bytes()).collect();
    write_atomic(&fifo, &contents).unwrap();
    // (checked before waiting for the reader, which a replaced FIFO would leave waiting)
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
    assert_eq!(reader.join().unwrap(), contents);
    assert_eq!(entries(dir.path()), ["fifo"]);
}

#[cfg(unix)]
#[test]
fn atomic_writes_to_dev_null_leave_the_device() {
    use std::os::unix::fs::FileTypeExt;
    let null = Path::new("/dev/null");
    let is_device =
        || std::fs::symlink_metadata(null).is_ok_and(|m| m.file_type().is_char_device());
    if !is_device() || std::fs::OpenOptions::new().write(true).open(null).is_err() {
        eprintln!("skipped: /dev/null is not a writable character device here");
        return;
    }
    // (checked first: a write that replaced the device would break the machine's /dev/null)
    assert!(matches!(
        crate::write::resolve(null),
        Ok(crate::write::Target::InPlace)
    ));
    write_atomic(null, b"nothing").unwrap();
    let mut file = AtomicFile::create(null).unwrap();
    file.write_all(b"nothing").unwrap();
    file.commit().unwrap();
    assert!(is_device(), "/dev/null was replaced");
}

// ---------------------------------------------------------------------------------------------
// 3D problems and output.

const R6_TOML: &str = "length = 2\n[start]\npoint = [0, 0, 0]\ntangent = [1, 0, 0]\n\
    frame = [0, 1, 0]\ncurvature = [0, 0.5, -0.3]\ncurvature_rate = [0, 1.5, 0.8]\n\
    [load]\nforce = [0, 0, 0]\nmoment = [0, 0, 0]\ntorque = -0.85\n";

fn space_err(text: &str) -> Error {
    parse_any_march(text, InputFormat::Toml).expect_err(text)
}

fn space(text: &str) -> SpaceMarchInput {
    match parse_any_march(text, InputFormat::Toml).unwrap() {
        AnyMarch::Space(i) => i,
        AnyMarch::Plane(_) => panic!("a plane problem: {text}"),
    }
}

#[test]
fn space_march_problem_maps_to_the_core() {
    use lath::space::DVec3;
    let i = space(R6_TOML);
    let p = i.problem;
    assert_eq!((p.length, p.stiffness, p.energy), (2.0, 1.0, Energy::DES));
    assert_eq!(p.point, DVec3::ZERO);
    assert_eq!(p.tangent, DVec3::X);
    assert_eq!(p.frame, Some(DVec3::Y));
    assert_eq!(p.curvature[0], DVec3::new(0.0, 0.5, -0.3));
    assert_eq!(p.curvature[1], DVec3::new(0.0, 1.5, 0.8));
    assert!(p.curvature[2..].iter().all(|c| *c == DVec3::ZERO));
    assert_eq!(
        (p.force, p.moment, p.torque),
        (DVec3::ZERO, DVec3::ZERO, Some(-0.85))
    );
    assert_eq!(i.samples, DEFAULT_SAMPLES);
    assert_eq!(i.params().tolerance, DEFAULT_TOLERANCE);
    assert_eq!(parse_space_march(R6_TOML, InputFormat::Toml).unwrap(), i);

    // The tangent is normalised; the defaults are the origin, +x, no frame, no load.
    let p = space("length = 1\n[start]\ntangent = [0, 3, 4]").problem;
    assert_eq!(p.tangent, DVec3::new(0.0, 0.6, 0.8));
    let p = parse_space_march("length = 1", InputFormat::Toml)
        .unwrap()
        .problem;
    assert_eq!((p.point, p.tangent, p.frame), (DVec3::ZERO, DVec3::X, None));
    assert_eq!(
        (p.force, p.moment, p.torque),
        (DVec3::ZERO, DVec3::ZERO, None)
    );

    // Order 2 takes [X, K_nat'', K_nat'''] as curvature_derivatives.
    let p = space(
        "length = 1\norder = 2\n[start]\ncurvature = [0, 1, 0]\n\
         curvature_derivatives = [[0, 2, 0], [0, 0, 3], [0, 4, 4]]",
    )
    .problem;
    assert_eq!(p.curvature[1], DVec3::new(0.0, 2.0, 0.0));
    assert_eq!(p.curvature[3], DVec3::new(0.0, 4.0, 4.0));

    // JSON reads the same schema.
    let j = r#"{"length": 2, "start": {"point": [0, 0, 0], "tangent": [1, 0, 0],
        "frame": [0, 1, 0], "curvature": [0, 0.5, -0.3], "curvature_rate": [0, 1.5, 0.8]},
        "load": {"force": [0, 0, 0], "moment": [0, 0, 0], "torque": -0.85}}"#;
    assert_eq!(
        parse_any_march(j, InputFormat::Json).unwrap(),
        AnyMarch::Space(i.clone())
    );
    assert_eq!(
        parse_any(j, InputFormat::Json).unwrap(),
        ProblemInput::SpaceMarch(i)
    );
}

#[test]
fn the_dimension_is_decided_by_the_keys() {
    let plane = |t: &str| {
        matches!(
            parse_any_march(t, InputFormat::Toml).unwrap(),
            AnyMarch::Plane(_)
        )
    };
    assert!(plane("length = 1"));
    assert!(plane("length = 1\n[start]\nangle = 1\ncurvature = 2"));
    assert!(plane("length = 1\n[load]\nforce = [1, 0]"));
    assert!(!plane("length = 1\n[load]\nforce = [1, 0, 0]"));
    assert!(!plane("length = 1\n[load]\ntorque = 0"));
    assert!(!plane("length = 1\n[start]\nframe = [0, 1, 0]"));
    assert!(!plane("length = 1\n[start]\ncurvature = [0, 1, 0]"));
    assert!(!plane("length = 1\n[load]\nmoment = [0, 0, 1]"));
    // The plane-only and space-only entry points name the key that decides.
    assert_key(
        &march_err("length = 1\n[start]\nframe = [0, 1, 0]"),
        "start.frame",
    );
    assert_key(
        &parse_space_march("length = 1\n[start]\npoint = [0, 0]", InputFormat::Toml).unwrap_err(),
        "start.point",
    );
}

#[test]
fn space_errors_name_their_key() {
    // Mixed dimensions: the key that disagrees with the first vector.
    let e = space_err("length = 1\n[start]\npoint = [0, 0, 0]\ntangent = [1, 0]");
    assert_key(&e, "start.tangent");
    assert!(reason(&e).contains("mixed dimensions"), "{e}");
    assert!(reason(&e).contains("start.point"), "{e}");
    assert_key(
        &space_err("length = 1\n[start]\npoint = [0, 0]\n[load]\nforce = [0, 0, 1]"),
        "load.force",
    );
    assert_key(
        &space_err("length = 1\n[start]\ntangent = [1, 0]\ncurvature = [0, 1, 0]"),
        "start.curvature",
    );
    assert_key(
        &space_err("length = 1\norder = 2\n[start]\ncurvature_derivatives = [[0, 1, 0], 2]"),
        "start.curvature_derivatives[1]",
    );
    // Keys of the other dimension.
    let e = space_err("length = 1\n[start]\nangle = 0.5\n[load]\nforce = [0, 0, 1]");
    assert_key(&e, "start.angle");
    assert!(reason(&e).contains("tangent = [tx, ty, tz]"), "{e}");
    assert_key(
        &space_err("length = 1\n[start]\ntangent = [1, 0, 0]\ncurvature = 1"),
        "start.curvature",
    );
    assert_key(
        &space_err("length = 1\n[start]\ntangent = [1, 0, 0]\ncurvature_rate = 1"),
        "start.curvature_rate",
    );
    assert_key(
        &space_err("length = 1\n[load]\nforce = [0, 0, 1]\nmoment = 1"),
        "load.moment",
    );
    assert_key(
        &space_err("length = 1\n[start]\ntangent = [1, 0]\nframe = [0, 1, 0]"),
        "start.frame",
    );
    let e = space_err("length = 1\n[start]\nangle = 0\n[load]\ntorque = 1");
    assert_key(&e, "load.torque");
    assert!(reason(&e).contains("3D key"), "{e}");
    // Shapes and values.
    assert_key(
        &space_err("length = 1\n[start]\ntangent = [0, 0, 0]"),
        "start.tangent",
    );
    assert_key(
        &space_err("length = 1\n[start]\ntangent = [0.0, -0.0, 0.0]\n[load]\ntorque = 0"),
        "start.tangent",
    );
    assert_key(
        &space_err("length = 1\n[start]\ncurvature = [0, 1, nan]"),
        "start.curvature.z",
    );
    assert_key(
        &space_err("length = 1\n[load]\nmoment = [0, 1, inf]"),
        "load.moment.z",
    );
    assert_key(
        &space_err("length = 1\n[load]\ntorque = nan"),
        "load.torque",
    );
    assert_key(
        &space_err("length = 1\n[start]\nframe = [0, 1]\ntangent = [1, 0, 0]"),
        "start.frame",
    );
    assert_key(
        &space_err("length = 1\n[start]\ncurvature = [0, 1]"),
        "start.curvature",
    );
    assert_key(
        &space_err("length = 1\n[start]\npoint = [0, 0, 0, 0]"),
        "start.point",
    );
    assert_key(
        &space_err("length = 1\n[start]\ncurvature = \"x\""),
        "start.curvature",
    );
    // Derivatives a march of the order does not take, and clashes.
    assert_key(
        &space_err("length = 1\n[start]\ncurvature_derivatives = [[0, 1, 0], [0, 0, 1]]"),
        "start.curvature_derivatives[1]",
    );
    let e = space_err("length = 1\nenergy = \"elastica\"\n[start]\ncurvature = [0, 1, 0]");
    assert_key(&e, "start.curvature");
    assert!(reason(&e).contains("load.moment"));
    assert_key(
        &space_err(
            "length = 1\n[start]\ncurvature_rate = [0, 1, 0]\n\
             curvature_derivatives = [[0, 1, 0]]",
        ),
        "start.curvature_derivatives[0]",
    );
    // Start loads and end tables belong elsewhere.
    assert_key(
        &space_err("length = 1\n[start]\nforce = [0, 0, 1]"),
        "start.force",
    );
    assert_key(&space_err("length = 1\n[end]\npoint = [0, 0, 1]"), "end");
}

#[test]
fn a_3d_boundary_value_problem_is_not_supported_yet() {
    for (text, key) in [
        (
            "length = 1\n[start]\npoint = [0, 0, 0]\nangle = 0",
            "start.point",
        ),
        (
            "length = 1\n[start]\nangle = 0\n[end]\ntangent = [0, 0, 1]",
            "end.tangent",
        ),
        ("length = 1\n[end]\nmoment = [0, 0, 1]", "end.moment"),
        ("length = 1\n[start]\nframe = [0, 1, 0]", "start.frame"),
    ] {
        let e = toml_err(text);
        assert_key(&e, key);
        assert_eq!(
            reason(&e),
            "3D boundary value problems are not supported yet"
        );
    }
}

fn march_space(text: &str) -> Solution {
    let i = space(text);
    lath::space::march::march(&i.problem, &i.params())
        .unwrap()
        .into()
}

fn uniform(samples: usize) -> Sampling {
    Sampling::uniform(samples)
}

const SPACE_KEYS: [&str; 23] = [
    "length",
    "stiffness",
    "energy_kind",
    "method",
    "converged",
    "iterations",
    "residual",
    "error_estimate",
    "nodes",
    "notes",
    "energy",
    "force",
    "torque",
    "moment0",
    "s",
    "point",
    "tangent",
    "curvature",
    "curvature_vector",
    "curvature_rate",
    "torsion",
    "curvature_torsion",
    "moment",
];

#[test]
fn space_output_json_has_the_contract_keys_in_order() {
    let sol = march_space(R6_TOML);
    let out = space_output(&sol, 21);
    assert!(out.is_finite());
    let text = out.to_json();
    let back: SpaceOutput = serde_json::from_str(&text).unwrap();
    assert_eq!(back, out, "full precision round trip");
    let line = Output::Space(out.clone()).to_json_line();
    assert!(!line.contains('\n'));
    assert_eq!(serde_json::from_str::<SpaceOutput>(&line).unwrap(), out);
    // Keys in the documented order (serde_json's Value would sort them: find them in the text).
    let mut at = 0;
    for key in SPACE_KEYS {
        let pos = line[at..]
            .find(&format!("\"{key}\":"))
            .unwrap_or_else(|| panic!("{key} missing or out of order"));
        at += pos + 1;
    }
    let v: serde_json::Value = serde_json::from_str(&line).unwrap();
    assert_eq!(v.as_object().unwrap().len(), SPACE_KEYS.len());
    assert_eq!(v["force"].as_array().unwrap().len(), 3);
    assert_eq!(v["point"][20].as_array().unwrap().len(), 3);
    assert_eq!(v["torque"].as_f64(), Some(-0.85));

    // R6: the end point, kappa = |k|, kappa tau = (k1 k2' - k2 k1') / kappa.
    let end = out.point[20];
    let want = [0.28111919, 0.80339854, 0.21063946];
    for c in 0..3 {
        assert!((end[c] - want[c]).abs() < 1e-7, "{end:?}");
    }
    let (k1, k2) = (0.5 + 1.5 * 2.0, -0.3 + 0.8 * 2.0);
    let kappa = f64::hypot(k1, k2);
    assert!((out.curvature[20] - kappa).abs() < 1e-9);
    assert!((out.curvature_rate[20] - (k1 * 1.5 + k2 * 0.8) / kappa).abs() < 1e-9);
    assert!((out.curvature_torsion[20] - (k1 * 0.8 - k2 * 1.5) / kappa).abs() < 1e-9);
    let tau = out.torsion[20].unwrap();
    assert!((tau - (k1 * 0.8 - k2 * 1.5) / (kappa * kappa)).abs() < 1e-9);
    let kv = out.curvature_vector[20];
    assert!((f64::hypot(f64::hypot(kv[0], kv[1]), kv[2]) - kappa).abs() < 1e-9);
}

#[test]
fn torsion_is_null_where_the_curvature_vanishes() {
    // k = (s - 1, 0) on [0, 2]: kappa = 0 at the middle sample, a straight line nowhere else.
    let sol = march_space(
        "length = 2\nsamples = 5\n[start]\nframe = [0, 1, 0]\ncurvature = [0, -1, 0]\n\
         curvature_rate = [0, 1, 0]\n[load]",
    );
    let out = space_output(&sol, 5);
    assert!(
        out.curvature[2] < 1e-8 * out.curvature[0],
        "{:?}",
        out.curvature
    );
    assert_eq!(out.torsion[2], None);
    assert!(out.torsion[0].unwrap().abs() < 1e-9);
    assert!(out.is_finite());
    let v: serde_json::Value = serde_json::from_str(&out.to_json()).unwrap();
    assert!(v["torsion"][2].is_null());
    let csv = out.to_csv();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("s,x,y,z,tx,ty,tz,curvature,curvature_rate,torsion,curvature_torsion,mx,my,mz")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 5);
    assert!(rows.iter().all(|r| r.len() == 14));
    assert_eq!(rows[2][9], "");
    assert!(rows[0][9].parse::<f64>().is_ok());

    // A straight line has no torsion anywhere.
    let out = space_output(&march_space("length = 1\n[load]\ntorque = 0"), 3);
    assert_eq!(out.torsion, vec![None; 3]);
    assert_eq!(out.curvature_torsion, vec![0.0; 3]);
}

#[test]
fn space_csv_round_trip() {
    let sol = march_space(R6_TOML);
    let out = space_output(&sol, 9);
    let text = out.to_csv();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    for (i, r) in rows.iter().enumerate() {
        let mut want = vec![out.s[i]];
        want.extend(out.point[i]);
        want.extend(out.tangent[i]);
        want.extend([
            out.curvature[i],
            out.curvature_rate[i],
            out.torsion[i].unwrap(),
            out.curvature_torsion[i],
        ]);
        want.extend(out.moment[i]);
        assert_eq!(r, &want);
    }
}

#[test]
fn space_svg_is_the_plan_view() {
    let sol = march_space(R6_TOML);
    let curve = space_curve(&sol);
    for comb in [false, true] {
        let options = SvgOptions::default().with_comb(comb);
        let text = to_svg_space(curve, &options).unwrap();
        let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
        assert_eq!(svg_path(&doc, "comb").is_some(), comb);
        let path = kurbo::BezPath::from_svg(svg_path(&doc, "curve").unwrap()).unwrap();
        let segs: Vec<kurbo::PathSeg> = path.segments().collect();
        assert!(segs.iter().all(|s| matches!(s, kurbo::PathSeg::Cubic(_))));
        // The Beziers follow the projection (x, y) within the fit accuracy.
        let dense = curve.samples(4001);
        for seg in &segs {
            for k in 0..=8 {
                let p = kurbo::ParamCurve::eval(seg, k as f64 / 8.0);
                let d = dense
                    .iter()
                    .map(|st| (st.point.x - p.x).hypot(st.point.y - p.y))
                    .fold(f64::INFINITY, f64::min);
                assert!(d < 2.0 * svg::FIT_ACCURACY * 2.0, "{d}");
            }
        }
        let end = kurbo::ParamCurve::end(segs.last().unwrap());
        assert!((end.x - 0.28111919).abs() < 1e-7 && (end.y - 0.80339854).abs() < 1e-7);
    }

    // A curve that stands up out of the plane (here: straight up the z axis) is a polyline.
    let sol = march_space("length = 1\n[start]\ntangent = [0, 0, 1]\n[load]\ntorque = 0");
    let text = to_svg_space(space_curve(&sol), &SvgOptions::default()).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let d = svg_path(&doc, "curve").unwrap();
    let path = kurbo::BezPath::from_svg(d).unwrap();
    assert!(path
        .segments()
        .all(|s| matches!(s, kurbo::PathSeg::Line(_))));

    let json = render_sampled(&sol, &uniform(5), OutputFormat::Json, false).unwrap();
    assert!(json.contains("\"torque\""));
    let csv = render_sampled(&sol, &uniform(5), OutputFormat::Csv, false).unwrap();
    assert_eq!(csv.lines().count(), 6);
    let svg = render_sampled(&sol, &uniform(5), OutputFormat::Svg, true).unwrap();
    assert!(svg.contains("id=\"curve\""));
}

// ---------------------------------------------------------------------------------------------
// Spatial boundary value problems (finite elements).

fn any_solve(text: &str) -> Result<AnySolve, Error> {
    parse_any_solve(text, InputFormat::Toml)
}

#[test]
fn a_3d_solve_maps_to_the_space_problem() {
    let text = "length = 2\nsamples = 7\nenergy = \"des-alt\"\n[solver]\nmethod = \"fem\"\n\
                degree = 4\nelements = 10\n[start]\npoint = [0, 0, 0]\ntangent = [0, 0, 2]\n\
                curvature = [1, 0, 0]\n[end]\nforce = [0, 1, 0]\nmoment = [0, 0, 1]\n\
                curvature_rate = [0, 1, 0]\n[load]\ntorque = 0.5\n";
    let Ok(AnySolve::Space(i)) = any_solve(text) else {
        panic!("a 3D solve")
    };
    use lath::space::DVec3;
    assert_eq!(i.samples, 7);
    assert_eq!((i.degree, i.elements), (4, 10));
    let p = i.params();
    assert_eq!((p.degree, p.elements), (4, 10));
    assert_eq!(p.tolerance, lath::space::fem::Params::default().tolerance);
    let pr = i.problem;
    assert_eq!((pr.length, pr.stiffness, pr.torque), (2.0, 1.0, 0.5));
    assert_eq!(pr.energy, Energy::DesAlt);
    assert_eq!(pr.start.point, Some(DVec3::ZERO));
    assert_eq!(pr.start.tangent, Some(DVec3::Z));
    assert_eq!(pr.start.curvature, Some(DVec3::X));
    assert_eq!(pr.end.force, Some(DVec3::Y));
    assert_eq!(pr.end.moment, Some(DVec3::Z));
    assert_eq!(pr.end.curvature_rate, Some(DVec3::Y));
    assert_eq!(pr.end.point, None);
    // the defaults
    let Ok(AnySolve::Space(i)) =
        any_solve("length = 1\n[solver]\nmethod = \"FEM\"\n[start]\npoint = [0, 0, 0]\n")
    else {
        panic!("a 3D solve")
    };
    assert_eq!((i.degree, i.elements, i.problem.torque), (3, 32, 0.0));
    // a plane problem, with or without the spectral method named
    for text in [
        "length = 1\n[start]\npoint = [0, 0]\n",
        "length = 1\n[solver]\nmethod = \"spectral\"\n[start]\npoint = [0, 0]\n",
    ] {
        assert!(matches!(any_solve(text), Ok(AnySolve::Plane(_))));
    }
}

#[test]
fn a_3d_solve_is_spectral_by_default() {
    let text = "length = 2\ntolerance = 1e-8\n[start]\npoint = [0, 0, 0]\n\
                [end]\npoint = [1, 0, 0]\n[load]\ntorque = 3\n";
    let Ok(AnySolve::Space(i)) = any_solve(text) else {
        panic!("a 3D solve")
    };
    assert_eq!(i.method, SpaceMethod::Spectral);
    assert_eq!(i.spectral_params().tolerance, 1e-8);
    assert_eq!(i.problem.torque, 3.0);
    let Ok(AnySolve::Space(i)) = any_solve(&format!("{text}[solver]\nmethod = \"spectral\"\n"))
    else {
        panic!("a 3D solve")
    };
    assert_eq!(i.method, SpaceMethod::Spectral);
    // and it solves (the spectral solver, lath::space::bvp)
    let sol = lath::space::bvp::solve(&i.problem, &i.spectral_params()).unwrap();
    let out = space_output(&sol.into(), 5);
    assert_eq!(out.method, Method::Solve);
    assert!((out.point[4][0] - 1.0).abs() < 1e-8);
}

#[test]
fn a_3d_solve_names_its_faults() {
    let fem = "[solver]\nmethod = \"fem\"\n";
    for (text, key, start) in [
        (
            "length = 1\n[solver]\nelements = 4\n[start]\npoint = [0, 0, 0]\n".to_string(),
            "solver.elements",
            "only method = \"fem\"",
        ),
        (
            format!("length = 1\n{fem}degree = 7\n[start]\npoint = [0, 0, 0]\n"),
            "solver.degree",
            "must be 3, 4 or 5, got 7",
        ),
        (
            format!("length = 1\n{fem}degree = 3.5\n[start]\npoint = [0, 0, 0]\n"),
            "solver.degree",
            "must be 3, 4 or 5",
        ),
        (
            format!("length = 1\n{fem}elements = 5000\n[start]\npoint = [0, 0, 0]\n"),
            "solver.elements",
            "must be an integer in 1..=1024",
        ),
        (
            format!("length = 1\n{fem}order = 1\n"),
            "solver.order",
            "unknown field",
        ),
        (
            format!("length = 1\ntolerance = 1e-6\n{fem}[start]\npoint = [0, 0, 0]\n"),
            "tolerance",
            "the finite element method takes no `tolerance`",
        ),
        (
            format!("length = 1\n{fem}[start]\npoint = [0, 0, 0]\ntangent = [0, 0, 0]\n"),
            "start.tangent",
            "must be nonzero",
        ),
        (
            format!("length = 1\n{fem}[start]\npoint = [0, 0, 0]\nframe = [0, 1, 0]\n"),
            "start.frame",
            "a boundary value problem takes no frame",
        ),
        (
            format!(
                "length = 1\n{fem}[start]\npoint = [0, 0, 0]\n\
                 curvature_derivatives = [[0, 1, 0]]\n"
            ),
            "start.curvature_derivatives",
            "a spatial boundary value problem takes",
        ),
        (
            format!("length = 1\n{fem}[end]\npoint = [0, 0, 0]\n[load]\nmoment = [0, 0, 1]\n"),
            "load.moment",
            "a boundary value problem gives its applied loads",
        ),
        (
            format!("length = 1\n{fem}[start]\npoint = [0, 0]\n"),
            "solver.method",
            "the finite element method is spatial",
        ),
        (
            "length = 1\n[solver]\nmethod = \"shooting\"\n".to_string(),
            "solver.method",
            "unknown method `shooting`",
        ),
        (
            "length = 1\n[solver]\nelements = 4\n[start]\npoint = [0, 0]\n".to_string(),
            "solver.elements",
            "only method = \"fem\"",
        ),
    ] {
        let e = any_solve(&text).unwrap_err();
        assert_key(&e, key);
        assert!(reason(&e).starts_with(start), "{text:?}: {e}");
    }
    // a march takes no [solver]
    let e = parse_any_march(
        "length = 1\n[solver]\nmethod = \"fem\"\n[load]\nforce = [0, 0, 1]\n",
        InputFormat::Toml,
    )
    .unwrap_err();
    assert_key(&e, "solver");
}

#[test]
fn parse_any_tells_a_3d_solve_by_solver_or_end() {
    let json = |t: &str| parse_any(t, InputFormat::Json);
    let solve = r#"{"length": 1, "solver": {"method": "fem"}, "start": {"point": [0, 0, 0]}, "load": {"torque": 1}}"#;
    assert!(matches!(json(solve), Ok(ProblemInput::SpaceSolve(_))));
    let solve = r#"{"length": 1, "solver": {"method": "fem"}, "start": {"point": [0, 0, 0]}, "end": {"point": [0.5, 0, 0]}}"#;
    assert!(matches!(json(solve), Ok(ProblemInput::SpaceSolve(_))));
    // [end] beside a [load] of only a torque: a solve, by the spectral solver (the default)
    let solve = json(r#"{"length": 1, "end": {"point": [0.5, 0, 0]}, "load": {"torque": 1}}"#);
    assert!(
        matches!(&solve, Ok(ProblemInput::SpaceSolve(i)) if i.method == SpaceMethod::Spectral),
        "{solve:?}"
    );
    // still a march: [load] with a force
    let e = json(r#"{"length": 1, "end": {"point": [0.5, 0, 0]}, "load": {"force": [0, 0, 1]}}"#)
        .unwrap_err();
    assert_key(&e, "end");
    let m = r#"{"length": 1, "load": {"torque": 1}}"#;
    assert!(matches!(json(m), Ok(ProblemInput::SpaceMarch(_))));
}

#[test]
fn fem_output_has_the_space_keys_and_the_stretch() {
    let text = "length = 1\nsamples = 5\n[solver]\nmethod = \"fem\"\nelements = 4\n\
                [start]\npoint = [0, 0, 0]\ntangent = [1, 0, 0]\n\
                [end]\npoint = [0.9, 0, 0]\ntangent = [1, 0, 0]\n";
    let Ok(AnySolve::Space(i)) = any_solve(text) else {
        panic!("a 3D solve")
    };
    let sol = lath::space::fem::solve(&i.problem, &i.params()).unwrap();
    let fem = Solution::from_fem(sol.clone(), &i.problem);
    let out = space_output(&fem, i.samples);
    assert_eq!(out.method, Method::Fem);
    // the Richardson estimate of lath::space::fem
    assert_eq!(out.error_estimate, sol.report.error_estimate);
    assert!(out.error_estimate > 0.0 && out.error_estimate < 1e-2);
    assert_eq!(out.max_stretch_error, Some(sol.max_stretch_error));
    assert!(out.is_finite());
    let json = render_sampled(&fem, &uniform(5), OutputFormat::Json, false).unwrap();
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["method"], "fem");
    assert!(v["error_estimate"].is_number());
    assert!(v["max_stretch_error"].is_number());
    let back: SpaceOutput = serde_json::from_str(&json).unwrap();
    assert_eq!(back.max_stretch_error, out.max_stretch_error);
    // a march's output has no `max_stretch_error` key
    let m = parse_space_march("length = 1\n", InputFormat::Toml).unwrap();
    let msol = lath::space::march::march(&m.problem, &m.params()).unwrap();
    let json = render_sampled(&msol.into(), &uniform(3), OutputFormat::Json, false).unwrap();
    assert!(!json.contains("max_stretch_error"));
    assert!(render_sampled(&fem, &uniform(5), OutputFormat::Svg, false)
        .unwrap()
        .contains("<path"));
}

// ---------------------------------------------------------------------------------------------
// OBJ and DXF polylines, adaptive sampling.

/// The vertices of an OBJ polyline, read back: every `v` line, and the `l` line's indices.
pub(crate) fn read_obj(text: &str) -> Vec<[f64; 3]> {
    let mut vertices = Vec::new();
    let mut line = None;
    for l in text.lines() {
        let mut words = l.split_whitespace();
        match words.next() {
            Some("v") => {
                let v: Vec<f64> = words.map(|w| w.parse().unwrap()).collect();
                assert_eq!(v.len(), 3, "{l}");
                vertices.push([v[0], v[1], v[2]]);
            }
            Some("l") => {
                assert!(line.is_none(), "one polyline");
                line = Some(
                    words
                        .map(|w| w.parse::<usize>().unwrap())
                        .collect::<Vec<_>>(),
                );
            }
            Some(w) if w.starts_with('#') => {}
            None => {}
            Some(other) => panic!("unexpected OBJ line `{other}`"),
        }
    }
    let line = line.expect("an l line");
    assert_eq!(line, (1..=vertices.len()).collect::<Vec<_>>());
    line.iter().map(|&i| vertices[i - 1]).collect()
}

/// The vertices of the one 3D polyline of a DXF file, read back by the `dxf` crate.
pub(crate) fn read_dxf(text: &str) -> Vec<[f64; 3]> {
    let drawing = dxf::Drawing::load(&mut text.as_bytes()).expect("a readable DXF");
    assert_eq!(drawing.header.version, dxf::enums::AcadVersion::R12);
    let entities: Vec<&dxf::entities::Entity> = drawing.entities().collect();
    assert_eq!(entities.len(), 1);
    assert_eq!(entities[0].common.layer, "0");
    let dxf::entities::EntityType::Polyline(poly) = &entities[0].specific else {
        panic!("not a POLYLINE: {:?}", entities[0].specific);
    };
    assert!(poly.is_3d_polyline());
    poly.vertices()
        .map(|v| {
            assert!(v.is_3d_polyline_vertex());
            [v.location.x, v.location.y, v.location.z]
        })
        .collect()
}

#[track_caller]
fn assert_same_points(got: &[[f64; 3]], want: &[[f64; 3]], scale: f64) {
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(want) {
        for k in 0..3 {
            assert!(
                (g[k] - w[k]).abs() <= 1e-12 * scale,
                "{g:?} vs {w:?} (scale {scale})"
            );
        }
    }
}

fn plane_points(out: &PlaneOutput) -> Vec<[f64; 3]> {
    out.point.iter().map(|p| [p[0], p[1], 0.0]).collect()
}

#[test]
fn obj_and_dxf_read_back_to_the_plane_samples() {
    let sol = solution(Clothoid::r1());
    let want = plane_points(&plane_output(&sol, Method::Solve, 21));
    let obj = render_plane(&sol, Method::Solve, &uniform(21), OutputFormat::Obj, false).unwrap();
    assert!(obj.starts_with("# lath curve: energy des, length 1.0, 21 samples\n"));
    assert_same_points(&read_obj(&obj), &want, 1.0);
    let dxf = render_plane(&sol, Method::Solve, &uniform(21), OutputFormat::Dxf, false).unwrap();
    assert!(dxf.contains("$ACADVER\n  1\nAC1009\n") && dxf.ends_with("  0\nEOF\n"));
    assert!(dxf.contains("  0\nSEQEND\n"));
    assert_same_points(&read_dxf(&dxf), &want, 1.0);
}

#[test]
fn obj_and_dxf_read_back_to_the_space_samples() {
    let sol = march_space(R6_TOML);
    let want = space_output(&sol, 33).point;
    let obj = render_sampled(&sol, &uniform(33), OutputFormat::Obj, false).unwrap();
    assert!(obj.starts_with("# lath curve: energy des, length 2.0, 33 samples\n"));
    assert_same_points(&read_obj(&obj), &want, 2.0);
    let dxf = render_sampled(&sol, &uniform(33), OutputFormat::Dxf, false).unwrap();
    assert_same_points(&read_dxf(&dxf), &want, 2.0);
    assert!(render_sampled(&sol, &uniform(33), OutputFormat::Obj, false).is_ok());
}

#[test]
fn obj_and_dxf_refuse_non_finite_results() {
    for format in [OutputFormat::Obj, OutputFormat::Dxf] {
        let e =
            render_plane(&solution(Broken), Method::March, &uniform(5), format, false).unwrap_err();
        assert!(!e.is_input());
    }
}

/// The largest distance of the curve (`dense` points at arc lengths `s`) from the polyline
/// through `points` at the arc lengths `at`, each point measured against the chord over it.
fn polyline_deviation(at: &[f64], points: &[[f64; 3]], dense: &[(f64, [f64; 3])]) -> f64 {
    let mut worst: f64 = 0.0;
    for &(s, p) in dense {
        let i = at.partition_point(|&a| a <= s).clamp(1, at.len() - 1);
        worst = worst.max(sampling::chord_distance(p, points[i - 1], points[i]));
    }
    worst
}

#[test]
fn adaptive_sampling_meets_the_chord_tolerance_in_the_plane() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/euler-spiral.toml"),
    )
    .unwrap();
    let input = parse_solve(&text, InputFormat::Toml).unwrap();
    let sol = lath::plane::bvp::solve(&input.problem, &input.params()).unwrap();
    let length = sol.curve.length();
    let tol = 1e-5;
    let sampling = Sampling::adaptive(input.samples, tol);
    let solution: Solution = sol.clone().into();
    let json = render_sampled(&solution, &sampling, OutputFormat::Json, false).unwrap();
    let out: PlaneOutput = serde_json::from_str(&json).unwrap();
    assert!(out.s.len() > input.samples, "refined: {}", out.s.len());
    assert!(out.s.windows(2).all(|w| w[0] < w[1]));
    assert_eq!((out.s[0], *out.s.last().unwrap()), (0.0, length));
    let points = plane_points(&out);
    let dense: Vec<(f64, [f64; 3])> = (0..=20_000)
        .map(|i| {
            let s = length * i as f64 / 20_000.0;
            let p = sol.curve.eval(s).point;
            (s, [p[0], p[1], 0.0])
        })
        .collect();
    let worst = polyline_deviation(&out.s, &points, &dense);
    assert!(worst < 1.5 * tol * length, "{worst:e}");
    // Every sampled format takes the same vertices.
    let obj = render_sampled(&solution, &sampling, OutputFormat::Obj, false).unwrap();
    assert_same_points(&read_obj(&obj), &points, length);
    let dxf = render_sampled(&solution, &sampling, OutputFormat::Dxf, false).unwrap();
    assert_same_points(&read_dxf(&dxf), &points, length);
    let csv = render_sampled(&solution, &sampling, OutputFormat::Csv, false).unwrap();
    assert_eq!(csv.lines().count(), out.s.len() + 1);
}

#[test]
fn adaptive_sampling_meets_the_chord_tolerance_in_space() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/space-r6.toml"),
    )
    .unwrap();
    let sol = march_space(&text);
    let curve = space_curve(&sol);
    let length = curve.length();
    let tol = 1e-6;
    let sampling = Sampling::adaptive(11, tol);
    let json = render_sampled(&sol, &sampling, OutputFormat::Json, false).unwrap();
    let out: SpaceOutput = serde_json::from_str(&json).unwrap();
    assert!(out.s.len() > 11, "refined: {}", out.s.len());
    assert!(out.s.windows(2).all(|w| w[0] < w[1]));
    let dense: Vec<(f64, [f64; 3])> = (0..=20_000)
        .map(|i| {
            let s = length * i as f64 / 20_000.0;
            (s, curve.eval(s).point.to_array())
        })
        .collect();
    let worst = polyline_deviation(&out.s, &out.point, &dense);
    assert!(worst < 1.5 * tol * length, "{worst:e}");
    let dxf = render_sampled(&sol, &sampling, OutputFormat::Dxf, false).unwrap();
    assert_same_points(&read_dxf(&dxf), &out.point, length);
    let obj = render_sampled(&sol, &sampling, OutputFormat::Obj, false).unwrap();
    assert_same_points(&read_obj(&obj), &out.point, length);
}

#[test]
fn adaptive_sampling_keeps_the_uniform_samples_and_its_limits() {
    let curve = Clothoid::r1();
    // A loose tolerance keeps the uniform samples exactly.
    let s = Sampling::adaptive(11, 0.5).plane_positions(&curve).unwrap();
    assert_eq!(s, Sampling::uniform(11).plane_positions(&curve).unwrap());
    // A tight one keeps them among its own.
    let fine = Sampling::adaptive(11, 1e-4)
        .plane_positions(&curve)
        .unwrap();
    assert!(fine.len() > 11 && s.iter().all(|v| fine.contains(v)));
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = Sampling::adaptive(11, bad)
            .plane_positions(&curve)
            .unwrap_err();
        assert_key(&e, "chord_tolerance");
    }
    // Too fine for the vertex cap.
    let e = Sampling::adaptive(11, 1e-14)
        .plane_positions(&curve)
        .unwrap_err();
    assert_key(&e, "chord_tolerance");
    let e = Sampling::adaptive(MAX_ADAPTIVE_VERTICES + 1, 0.1)
        .positions(1.0, |s| [s, 0.0, 0.0])
        .unwrap_err();
    assert_key(&e, "chord_tolerance");
}

// ---------------------------------------------------------------------------------------------
// The SVG's Bezier fit against the curve, at a given accuracy.

/// The cubic segments `[p0, p1, p2, p3]` of the SVG path `id="curve"`, read with roxmltree and
/// a plain parse of the path data (`M x,y` then `C x,y x,y x,y` ...; no other commands).
pub(crate) fn svg_cubics(text: &str) -> Vec<[[f64; 2]; 4]> {
    let doc = roxmltree::Document::parse(text).expect("well-formed XML");
    let d = svg_path(&doc, "curve").expect("a curve path");
    let pt = |w: &str| -> [f64; 2] {
        let (x, y) = w.split_once(',').expect("x,y");
        [x.parse().unwrap(), y.parse().unwrap()]
    };
    let mut words = d.split_whitespace();
    let first = words.next().unwrap();
    let mut at = pt(first.strip_prefix('M').expect("starts with M"));
    let mut cubics = Vec::new();
    while let Some(w) = words.next() {
        let p1 = pt(w.strip_prefix('C').expect("only cubics"));
        let p2 = pt(words.next().unwrap());
        let p3 = pt(words.next().unwrap());
        cubics.push([at, p1, p2, p3]);
        at = p3;
    }
    cubics
}

/// The point of a cubic at `t`, in Bernstein form.
fn cubic_at(c: &[[f64; 2]; 4], t: f64) -> [f64; 2] {
    let u = 1.0 - t;
    let w = [u * u * u, 3.0 * u * u * t, 3.0 * u * t * t, t * t * t];
    let mut p = [0.0; 2];
    for k in 0..4 {
        p[0] += w[k] * c[k][0];
        p[1] += w[k] * c[k][1];
    }
    p
}

/// The largest distance from the points of the cubics (33 on each) to the curve `point(s)` on
/// `[0, length]`: the nearest of 2001 samples, refined by golden-section search on `s` between
/// its neighbours.
pub(crate) fn cubics_deviation(
    cubics: &[[[f64; 2]; 4]],
    length: f64,
    point: impl Fn(f64) -> [f64; 2],
) -> f64 {
    let n = 2000;
    let h = length / n as f64;
    let samples: Vec<[f64; 2]> = (0..=n).map(|i| point(i as f64 * h)).collect();
    let dist = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]);
    let mut worst: f64 = 0.0;
    for c in cubics {
        for k in 0..=32 {
            let p = cubic_at(c, k as f64 / 32.0);
            let i = (0..=n)
                .min_by(|&a, &b| dist(p, samples[a]).total_cmp(&dist(p, samples[b])))
                .unwrap();
            let (mut a, mut b) = (
                (i as f64 - 1.0).max(0.0) * h,
                ((i + 1) as f64 * h).min(length),
            );
            let g = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..60 {
                let (x1, x2) = (b - g * (b - a), a + g * (b - a));
                if dist(p, point(x1)) < dist(p, point(x2)) {
                    b = x2;
                } else {
                    a = x1;
                }
            }
            worst = worst.max(dist(p, point(0.5 * (a + b))));
        }
    }
    worst
}

#[test]
fn svg_beziers_meet_the_stated_accuracy_in_the_plane() {
    let curve = Clothoid::r1();
    let sol = solution(Clothoid::r1());
    let mut counts = Vec::new();
    for accuracy in [1e-3, 1e-4, 1e-6, 1e-8] {
        let mut sampling = Sampling::uniform(11);
        sampling.accuracy = accuracy;
        let text = render_plane(&sol, Method::Solve, &sampling, OutputFormat::Svg, false).unwrap();
        let cubics = svg_cubics(&text);
        let (a, b) = (curve.eval(0.0).point, curve.eval(1.0).point);
        let (p, q) = (cubics[0][0], cubics.last().unwrap()[3]);
        assert!((p[0] - a[0]).abs() < 1e-12 && (p[1] - a[1]).abs() < 1e-12);
        assert!((q[0] - b[0]).abs() < 1e-12 && (q[1] - b[1]).abs() < 1e-12);
        let dev = cubics_deviation(&cubics, 1.0, |s| curve.eval(s).point);
        assert!(dev <= accuracy, "accuracy {accuracy}: deviation {dev}");
        counts.push(cubics.len());
    }
    // A few segments at the default, more as the accuracy tightens.
    assert!(counts[1] <= 4, "{counts:?}");
    assert!(
        counts.windows(2).all(|w| w[0] <= w[1]) && counts[3] > counts[0],
        "{counts:?}"
    );
    // The default is 1e-4 of the length.
    let default = to_svg(&curve, &SvgOptions::default()).unwrap();
    let options = SvgOptions::default().with_accuracy(1e-4);
    assert_eq!(default, to_svg(&curve, &options).unwrap());
}

#[test]
fn svg_plan_view_beziers_meet_the_stated_accuracy() {
    let sol = march_space(R6_TOML);
    let curve = space_curve(&sol);
    let length = curve.length();
    let plan = |s: f64| {
        let p = curve.eval(s).point;
        [p.x, p.y]
    };
    for accuracy in [1e-3, 1e-5, 1e-7] {
        let mut sampling = Sampling::uniform(11);
        sampling.accuracy = accuracy;
        let text = render_sampled(&sol, &sampling, OutputFormat::Svg, false).unwrap();
        let cubics = svg_cubics(&text);
        let dev = cubics_deviation(&cubics, length, plan);
        assert!(
            dev <= accuracy * length,
            "accuracy {accuracy}: deviation {dev}"
        );
        let end = plan(length);
        let q = cubics.last().unwrap()[3];
        assert!((q[0] - end[0]).abs() < 1e-12 && (q[1] - end[1]).abs() < 1e-12);
    }
}

#[test]
fn svg_accuracy_out_of_range_is_an_input_error() {
    let curve = Clothoid::r1();
    let sol = march_space(R6_TOML);
    for bad in [0.0, -1e-4, 1.0, f64::NAN, f64::INFINITY, 1e-12] {
        let options = SvgOptions::default().with_accuracy(bad);
        assert_key(&to_svg(&curve, &options).unwrap_err(), "accuracy");
        assert_key(
            &to_svg_space(space_curve(&sol), &options).unwrap_err(),
            "accuracy",
        );
        assert_key(&fit_curve_to(&curve, bad).unwrap_err(), "accuracy");
    }
    assert!(check_accuracy(1e-10).is_ok() && check_accuracy(0.5).is_ok());
}

// ---------------------------------------------------------------------------------------------
// Found by fuzzing (fuzz/fuzz_targets/read_solve.rs, issue #18 §4).

/// Every error of reading `text` as `format`, for each kind (none may read).
fn read_errors(text: &str, format: InputFormat) -> Vec<String> {
    [Kind::Any, Kind::Solve, Kind::March]
        .into_iter()
        .map(|kind| parse_as(text, format, kind).unwrap_err().to_string())
        .collect()
}

#[test]
fn fuzz_a_key_with_a_control_character_is_named_on_one_line() {
    // The fuzzer's input (crash-49b64343): an R1-like JSON problem whose `start` key holds an
    // escaped carriage return; the message quoted the key raw, on two lines.
    let crash = "{\"length\": 1.2, \"energy\": \"order-2\", \"samples\": 15,\n \"st\\rt\": \
                 {\"point\": [0.0, 0.0], \"angle\": 0.2}}\n";
    for e in read_errors(crash, InputFormat::Json) {
        assert!(
            e.starts_with("st\\rt: unknown field `st\\rt`, expected one of"),
            "{e}"
        );
        assert!(!e.contains('\r') && !e.contains('\n'), "{e:?}");
    }
    // Minimised, and the same in TOML, in a table, and in a spline (pins) problem.
    let cases = [
        (
            "{\"st\\rt\": 1}",
            InputFormat::Json,
            "st\\rt: unknown field",
        ),
        ("\"st\\rt\" = 1", InputFormat::Toml, "st\\rt: unknown field"),
        (
            "length = 1\n[start]\n\"a\\nb\" = 1",
            InputFormat::Toml,
            "start.a\\nb: unknown field",
        ),
        (
            "{\"length\": 1, \"end\": {\"\\u0000\": 1}}",
            InputFormat::Json,
            "end.\\u{0}: unknown",
        ),
        (
            "{\"pins\": [[0, 0], [1, 0]], \"a\\nb\": 1}",
            InputFormat::Json,
            "a\\nb: unknown key",
        ),
        (
            "pins = [[0, 0], [1, 0]]\n\"a\\u2028\\r\" = 1",
            InputFormat::Toml,
            "a\u{2028}\\r: ",
        ),
    ];
    for (text, format, start) in cases {
        let e = parse(text, format).unwrap_err().to_string();
        assert!(e.starts_with(start), "{text:?}: {e}");
        assert!(!e.contains(['\r', '\n', '\0']), "{text:?}: {e:?}");
    }
}
