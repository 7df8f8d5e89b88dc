//! A spline's samples through its pins.

use super::PlaneOutput;

/// The arc lengths `s` (increasing) with the pins' arc lengths `pin_s` merged in, in
/// increasing order: every `pin_s[j]` appears exactly; a sample of `s` within `1e-12 * length`
/// of a pin is dropped for it.
pub fn with_pins(s: &[f64], pin_s: &[f64], length: f64) -> Vec<f64> {
    let eps = 1e-12 * length.abs();
    let mut all: Vec<(f64, bool)> = s
        .iter()
        .map(|&v| (v, false))
        .chain(pin_s.iter().map(|&v| (v, true)))
        .collect();
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<(f64, bool)> = Vec::with_capacity(all.len());
    for (v, pin) in all {
        match out.last_mut() {
            Some(last) if (v - last.0).abs() <= eps && !(pin && last.1) => {
                if pin {
                    *last = (v, true);
                }
            }
            _ => out.push((v, pin)),
        }
    }
    out.into_iter().map(|(v, _)| v).collect()
}

/// For each sample of `out`, the pin it is at: `Some(j)` where `s == pin_s[j]` exactly, and
/// for a closed curve (its last pin before the end) `Some(0)` at `s == length`; all `None`
/// without `pin_s`.
pub fn pin_rows(out: &PlaneOutput) -> Vec<Option<usize>> {
    let Some(pin_s) = out.pin_s.as_deref() else {
        return vec![None; out.s.len()];
    };
    let closed = pin_s.last().is_some_and(|&last| last < out.length);
    out.s
        .iter()
        .map(|&s| {
            pin_s
                .iter()
                .position(|&p| p == s)
                .or((closed && s == out.length).then_some(0))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tests::{cubics_deviation, read_dxf, read_obj, svg_cubics, svg_path};
    use crate::{Export, InputFormat, Output, OutputFormat, Sampling};
    use lath::plane::spline::{SplineProblem, SplineSolution};
    use lath::PlaneCurve;

    /// A spline rendered as `lath solve` does, sampled as `sampling` says.
    fn render(
        sol: &SplineSolution,
        sampling: &Sampling,
        format: OutputFormat,
        comb: bool,
    ) -> Result<String, crate::Error> {
        let export = Export {
            comb,
            chord_tolerance: sampling.chord_tolerance,
            ..Export::new(format)
        };
        let bytes = crate::render(&sol.clone().into(), &export, sampling.samples)?;
        Ok(String::from_utf8(bytes).unwrap())
    }

    /// The plane output of a spline, `samples` uniform samples and the pins.
    #[cfg(feature = "plot")]
    fn output(sol: &SplineSolution, samples: usize) -> PlaneOutput {
        match Output::new(&sol.clone().into(), samples) {
            Output::Plane(o) => o,
            Output::Space(_) => panic!("a plane output"),
        }
    }

    const GLYPH: &str = include_str!("../../../../examples/glyph.toml");

    fn glyph(corners: &[usize]) -> (SplineProblem, SplineSolution) {
        let input = crate::input::pins::parse_pins(GLYPH, InputFormat::Toml)
            .unwrap()
            .unwrap();
        let mut problem = input.problem.clone();
        problem.corners = corners.to_vec();
        let sol = lath::plane::spline::solve(&problem, &input.params()).unwrap();
        (problem, sol)
    }

    /// An open spline with a prescribed end tangent and a corner.
    fn open() -> (SplineProblem, SplineSolution) {
        let problem = SplineProblem {
            pins: vec![[0.0, 0.0], [1.0, 0.6], [2.2, 0.5], [3.0, -0.2], [4.1, 0.3]],
            corners: vec![2],
            tangents: vec![(0, 0.4)],
            tension: 0.5,
            ..SplineProblem::default()
        };
        let sol =
            lath::plane::spline::solve(&problem, &lath::plane::spline::Params::default()).unwrap();
        (problem, sol)
    }

    /// The size of the pins (the largest coordinate): "relative" means relative to it.
    fn scale(problem: &SplineProblem) -> f64 {
        problem
            .pins
            .iter()
            .fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()))
    }

    fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
        (a[0] - b[0]).hypot(a[1] - b[1])
    }

    /// Every pin is one of `points` to 1e-9 relative.
    #[track_caller]
    fn pins_among(problem: &SplineProblem, points: &[[f64; 2]], what: &str) {
        let tol = 1e-9 * scale(problem);
        for (j, pin) in problem.pins.iter().enumerate() {
            let d = points
                .iter()
                .map(|&p| dist(p, *pin))
                .fold(f64::INFINITY, f64::min);
            assert!(
                d <= tol,
                "{what}: pin {j} {pin:?} is {d} from the nearest point"
            );
        }
    }

    fn cases() -> Vec<(SplineProblem, SplineSolution)> {
        vec![glyph(&[]), glyph(&[0, 1, 7, 8]), open()]
    }

    #[test]
    fn pins_merge_into_the_samples_exactly() {
        assert_eq!(
            with_pins(&[0.0, 1.0, 2.0, 3.0], &[0.0, 1.5, 3.0], 3.0),
            vec![0.0, 1.0, 1.5, 2.0, 3.0]
        );
        // A sample within 1e-12 L of a pin gives way to it.
        let near = 1.5 + 1e-13;
        assert_eq!(
            with_pins(&[0.0, near, 3.0], &[0.0, 1.5], 3.0),
            vec![0.0, 1.5, 3.0]
        );
        let merged = with_pins(&[0.0, 2.0], &[0.5, 1.0], 2.0);
        assert_eq!(merged, vec![0.0, 0.5, 1.0, 2.0]);
    }

    #[test]
    fn json_samples_hit_every_pin() {
        for (problem, sol) in cases() {
            let text = render(&sol, &Sampling::uniform(7), OutputFormat::Json, false).unwrap();
            let Output::Plane(out) = Output::from_json(&text).unwrap() else {
                panic!("a plane output");
            };
            let pin_s = out.pin_s.clone().unwrap();
            assert_eq!(pin_s, sol.pin_s);
            assert_eq!(out.span_forces.as_ref().unwrap().len(), problem.spans());
            // The 7 uniform samples and the pins (the ends are pins or samples already).
            let extra = if problem.closed { 1 } else { 2 };
            assert_eq!(out.s.len(), 7 + problem.pins.len() - extra);
            assert!(out.s.windows(2).all(|w| w[0] < w[1]));
            let tol = 1e-9 * scale(&problem);
            for (j, s) in pin_s.iter().enumerate() {
                let i = out
                    .s
                    .iter()
                    .position(|v| v == s)
                    .expect("a sample at pin_s");
                assert!(dist(out.point[i], problem.pins[j]) <= tol, "pin {j}");
            }
            if problem.closed {
                let last = out.point[out.s.len() - 1];
                assert!(dist(last, problem.pins[0]) <= tol);
            }
        }
    }

    #[test]
    fn csv_marks_the_pin_rows() {
        for (problem, sol) in cases() {
            // Adaptive samples too: the pins are merged into them as well.
            let sampling = Sampling::adaptive(11, 1e-4);
            let text = render(&sol, &sampling, OutputFormat::Csv, false).unwrap();
            let mut lines = text.lines();
            assert_eq!(
                lines.next(),
                Some("s,x,y,angle,curvature,curvature_rate,moment,pin")
            );
            let tol = 1e-9 * scale(&problem);
            let mut seen = vec![0; problem.pins.len()];
            let mut rows = 0;
            let mut last_pin = None;
            for line in lines {
                let cells: Vec<&str> = line.split(',').collect();
                assert_eq!(cells.len(), 8, "{line}");
                let v: Vec<f64> = cells[..7].iter().map(|c| c.parse().unwrap()).collect();
                rows += 1;
                last_pin = None;
                if !cells[7].is_empty() {
                    let j: usize = cells[7].parse().unwrap();
                    assert!(dist([v[1], v[2]], problem.pins[j]) <= tol, "{line}");
                    seen[j] += 1;
                    last_pin = Some(j);
                }
            }
            assert!(rows > 11);
            // Every pin once; pin 0 of a closed curve at the start and at the end.
            let mut want = vec![1; problem.pins.len()];
            if problem.closed {
                want[0] = 2;
                assert_eq!(last_pin, Some(0));
            }
            assert_eq!(seen, want);
        }
    }

    #[test]
    fn obj_and_dxf_polylines_pass_through_the_pins() {
        for (problem, sol) in cases() {
            let sampling = Sampling::uniform(9);
            let obj = render(&sol, &sampling, OutputFormat::Obj, false).unwrap();
            let vertices: Vec<[f64; 2]> = read_obj(&obj).iter().map(|p| [p[0], p[1]]).collect();
            pins_among(&problem, &vertices, "OBJ");
            // The comment names the pins' vertices (1-based).
            let line = obj
                .lines()
                .find_map(|l| l.strip_prefix("# pins at vertices (pin 0, 1, ...): "))
                .unwrap();
            let tol = 1e-9 * scale(&problem);
            for (j, v) in line.split(' ').enumerate() {
                let v: usize = v.parse().unwrap();
                assert!(dist(vertices[v - 1], problem.pins[j]) <= tol);
            }
            let dxf = render(&sol, &sampling, OutputFormat::Dxf, false).unwrap();
            let vertices: Vec<[f64; 2]> = read_dxf(&dxf).iter().map(|p| [p[0], p[1]]).collect();
            assert_eq!(
                vertices.len(),
                9 + problem.pins.len() - 1 - !problem.closed as usize
            );
            pins_among(&problem, &vertices, "DXF");
        }
    }

    #[test]
    fn svg_path_is_split_at_the_pins_and_marks_them() {
        for (problem, sol) in cases() {
            for comb in [false, true] {
                let text = render(&sol, &Sampling::uniform(40), OutputFormat::Svg, comb).unwrap();
                let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
                assert_eq!(svg_path(&doc, "comb").is_some(), comb);
                let cubics = svg_cubics(&text);
                // The segment ends include every pin.
                let ends: Vec<[f64; 2]> = cubics.iter().flat_map(|c| [c[0], c[3]]).collect();
                pins_among(&problem, &ends, "SVG path");
                // Still within the fit accuracy (1e-4 L) of the curve.
                let length = sol.length;
                let dev = cubics_deviation(&cubics, length, |s| sol.curve.eval(s).point);
                assert!(dev <= 1.5e-4 * length, "{dev} vs {length}");
                // One circle per pin, at the pin.
                let circles: Vec<[f64; 2]> = doc
                    .descendants()
                    .filter(|n| n.has_tag_name("circle"))
                    .map(|n| {
                        let at = |k| n.attribute(k).unwrap().parse::<f64>().unwrap();
                        [at("cx"), at("cy")]
                    })
                    .collect();
                assert_eq!(circles.len(), problem.pins.len());
                let tol = 1e-9 * scale(&problem);
                for (c, pin) in circles.iter().zip(&problem.pins) {
                    assert!(dist(*c, *pin) <= tol);
                }
            }
        }
    }

    #[test]
    fn svg_keeps_the_corners() {
        let (problem, sol) = glyph(&[0, 1, 7, 8]);
        let text = render(&sol, &Sampling::uniform(10), OutputFormat::Svg, false).unwrap();
        let cubics = svg_cubics(&text);
        let dir = |a: [f64; 2], b: [f64; 2]| (b[1] - a[1]).atan2(b[0] - a[0]);
        let turn = |a: f64, b: f64| {
            let d = (b - a).rem_euclid(std::f64::consts::TAU);
            d.min(std::f64::consts::TAU - d)
        };
        let tol = 1e-9 * scale(&problem);
        for &c in &[1, 7, 8] {
            let pin = problem.pins[c];
            let k = cubics
                .iter()
                .position(|q| dist(q[3], pin) <= tol)
                .expect("a segment ending at the corner");
            let (into, out) = (&cubics[k], &cubics[k + 1]);
            let (a_in, a_out) = (dir(into[2], into[3]), dir(out[0], out[1]));
            // The curve's own tangents on either side of the corner.
            let s = sol.pin_s[c];
            let left = sol.curve.eval(s - 1e-9 * sol.length).angle;
            let right = sol.curve.eval(s).angle;
            assert!(turn(left, right) > 0.05, "a real corner at pin {c}");
            assert!(turn(a_in, left) < 1e-6, "pin {c}: {a_in} vs {left}");
            assert!(turn(a_out, right) < 1e-6, "pin {c}: {a_out} vs {right}");
        }
    }

    #[cfg(feature = "plot")]
    #[test]
    fn plot_marks_the_pins() {
        use crate::plot::{curve_figure, Color, PlotOptions};
        let (problem, sol) = glyph(&[0, 1, 7, 8]);
        let out = output(&sol, 50);
        let figure = curve_figure(&out, PlotOptions::default()).unwrap();
        let pins = figure.panels[0]
            .markers
            .iter()
            .find(|m| m.label.as_deref() == Some("pin"))
            .expect("pin markers on the curve");
        assert_eq!(pins.points.len(), problem.pins.len());
        pins_among(&problem, &pins.points, "plot");
        for panel in &figure.panels[1..] {
            let lines = panel
                .segments
                .iter()
                .find(|s| s.color == Color::PURPLE)
                .expect("pin lines in the profile");
            let s: Vec<f64> = lines.segments.iter().map(|l| l[0][0]).collect();
            assert_eq!(s, sol.pin_s);
            assert!(lines
                .segments
                .iter()
                .all(|l| l[0][0] == l[1][0] && l[0][1] < l[1][1]));
        }
        assert!(figure.to_svg().is_ok());
    }
}
