//! Tests of the figures: SVG read back with an XML parser, PNG with a decoder.

use super::*;
use crate::model::{Output, PlaneOutput, SpaceOutput};

/// The output of the problem file `text` as `lath solve` or `lath march` gives it.
fn output(text: &str, kind: crate::Kind) -> Output {
    let input = crate::parse_as(text, crate::InputFormat::Toml, kind).unwrap();
    Output::new(&input.solve().unwrap(), input.samples)
}

fn buckled() -> PlaneOutput {
    let text = include_str!("../../../../examples/buckled.toml");
    let Output::Plane(out) = output(text, crate::Kind::Solve) else {
        panic!("a plane problem")
    };
    out
}

fn helix() -> SpaceOutput {
    let text = include_str!("../../../../examples/space-helix.toml");
    let Output::Space(out) = output(text, crate::Kind::March) else {
        panic!("a spatial march")
    };
    out
}

fn comb() -> PlotOptions {
    PlotOptions::default().with_comb(true)
}

/// The text of every `<text>` element.
fn texts(doc: &roxmltree::Document) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect()
}

/// The vertices of every `<polyline>` drawn in `stroke` (as `#RRGGBB`).
fn polylines(doc: &roxmltree::Document, stroke: &str) -> Vec<Vec<[f64; 2]>> {
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(stroke))
        .map(|n| {
            n.attribute("points")
                .unwrap()
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    [x.parse().unwrap(), y.parse().unwrap()]
                })
                .collect()
        })
        .collect()
}

fn hex(c: Color) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

#[test]
fn plane_figure_svg_has_the_panels_the_curve_and_the_comb() {
    let out = buckled();
    let figure = curve_figure(&out, comb()).unwrap();
    let svg = figure.to_svg().unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let root = doc.root_element();
    let (w, h) = figure.size().unwrap();
    assert_eq!(root.attribute("width"), Some(w.to_string().as_str()));
    assert_eq!(root.attribute("height"), Some(h.to_string().as_str()));
    // User units are pixels.
    assert_eq!(
        root.attribute("viewBox"),
        Some(format!("0 0 {w} {h}").as_str())
    );
    let texts = texts(&doc);
    for title in ["curve", "curvature κ", "curvature rate κ′", "moment M"] {
        assert!(texts.iter().any(|t| t == title), "no panel `{title}`");
    }
    for label in ["x", "y", "arc length s", "κ′ = dκ/ds"] {
        assert!(texts.iter().any(|t| t == label), "no axis label `{label}`");
    }
    assert!(texts.iter().any(|t| t.starts_with("converged: yes")));
    // The curve: one black polyline through every sample.
    let black = polylines(&doc, &hex(Color::BLACK));
    assert!(black.iter().any(|l| l.len() == out.s.len()));
    // The comb: 101 two-point teeth, and the legend's swatch.
    let red = polylines(&doc, &hex(Color::RED));
    assert_eq!(red.iter().filter(|l| l.len() == 2).count(), 101 + 1);
    // Without the comb, none.
    let plain = curve_figure(&out, PlotOptions::default()).unwrap();
    let doc2 = roxmltree::Document::parse(&plain.to_svg().unwrap())
        .unwrap()
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter(|n| n.attribute("stroke") == Some(hex(Color::RED).as_str()))
        .filter(|n| n.attribute("points").unwrap().split_whitespace().count() == 2)
        .count();
    assert_eq!(doc2, 0);
}

#[test]
fn comb_teeth_point_away_from_the_centre_with_the_largest_at_15_percent() {
    let out = buckled();
    let figure = curve_figure(&out, comb()).unwrap();
    let teeth = &figure.panels[0].segments[0].segments;
    assert_eq!(teeth.len(), 101);
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &out.point {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let longest = teeth
        .iter()
        .map(|[a, b]| (b[0] - a[0]).hypot(b[1] - a[1]))
        .fold(0.0, f64::max);
    assert!((longest - 0.15 * extent).abs() < 1e-12 * extent);
    // Samples 0, 2, 4, ... of 201: a tooth at every other sample, along the normal, on the
    // side away from the centre of curvature (the left normal points to it where kappa > 0).
    assert_eq!(out.s.len(), 201);
    for (k, [a, b]) in teeth.iter().enumerate() {
        let i = 2 * k;
        assert_eq!(*a, out.point[i]);
        let [tx, ty] = out.tangent[i];
        let d = [b[0] - a[0], b[1] - a[1]];
        assert!((d[0] * tx + d[1] * ty).abs() < 1e-12);
        let along_left_normal = -d[0] * ty + d[1] * tx;
        assert!(along_left_normal * out.curvature[i] <= 0.0);
    }
}

#[test]
fn space_figure_has_three_views_and_the_profiles() {
    let out = helix();
    let figure = space_figure(&out, comb()).unwrap();
    let svg = figure.to_svg().unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let texts = texts(&doc);
    for title in [
        "plan (from +z)",
        "elevation (from −y)",
        "isometric (from (1, −1, 1))",
        "curvature κ",
        "curvature rate κ′",
        "torsion τ (none where κ = 0)",
        "κτ",
        "moment M",
    ] {
        assert!(texts.iter().any(|t| t == title), "no panel `{title}`");
    }
    for label in ["Mx", "My", "Mz", "|M|", "x", "y", "z"] {
        assert!(
            texts.iter().any(|t| t == label),
            "no legend entry `{label}`"
        );
    }
    // Three views of the curve, each through every sample.
    let black = polylines(&doc, &hex(Color::BLACK));
    assert_eq!(black.iter().filter(|l| l.len() == out.s.len()).count(), 3);
    // The helix's plan is a circle of radius R = 0.4454...: equal scales make it round.
    let plan = black.iter().find(|l| l.len() == out.s.len()).unwrap();
    let (w, h) = pixel_extent(plan);
    assert!((w / h - 1.0).abs() < 0.01, "plan {w} x {h}");
}

fn pixel_extent(points: &[[f64; 2]]) -> (f64, f64) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (hi[0] - lo[0], hi[1] - lo[1])
}

#[test]
fn equal_aspect_gives_a_unit_the_same_length_on_both_axes() {
    // An ellipse twice as wide as high, in a panel 480 by 360, and in a tall one.
    for panel_size in [(480, 360), (300, 700)] {
        let mut panel = Panel::new("ellipse", "x", "y");
        panel.equal_aspect = true;
        let points = (0..=400)
            .map(|i| {
                let t = i as f64 / 400.0 * std::f64::consts::TAU;
                [5.0 + 2.0 * t.cos(), -3.0 + t.sin()]
            })
            .collect();
        panel.lines.push(Line::new(points, Color::BLUE));
        let figure = Figure {
            panels: vec![panel.clone()],
            columns: 1,
            panel_size,
            ..Figure::default()
        };
        let doc_text = figure.to_svg().unwrap();
        let doc = roxmltree::Document::parse(&doc_text).unwrap();
        let lines = polylines(&doc, &hex(Color::BLUE));
        let (w, h) = pixel_extent(&lines[0]);
        assert!((w / h - 2.0).abs() < 0.02, "{panel_size:?}: {w} x {h}");
        // Without equal aspect the ellipse fills the plot area instead.
        panel.equal_aspect = false;
        let figure = Figure {
            panels: vec![panel],
            ..figure
        };
        let doc_text = figure.to_svg().unwrap();
        let doc = roxmltree::Document::parse(&doc_text).unwrap();
        let (w2, h2) = pixel_extent(&polylines(&doc, &hex(Color::BLUE))[0]);
        assert!((w2 / h2 - 2.0).abs() > 0.1, "{panel_size:?}: {w2} x {h2}");
    }
}

#[test]
fn png_decodes_to_the_figure_size_with_text_drawn() {
    let figure = curve_figure(&buckled(), comb()).unwrap();
    let (w, h) = figure.size().unwrap();
    let bytes = figure.to_png().unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (w, h));
    assert_eq!(info.color_type, png::ColorType::Rgb);
    let pixel = |x: u32, y: u32| {
        let i = ((y * w + x) * 3) as usize;
        [buf[i], buf[i + 1], buf[i + 2]]
    };
    // The title band (34 pixels) holds dark text pixels, the corner is white.
    let dark = (0..34)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| pixel(x, y).iter().all(|&c| c < 100))
        .count();
    assert!(dark > 100, "{dark} dark pixels in the title");
    assert_eq!(pixel(0, 0), [255, 255, 255]);
    // Anti-aliased: grey levels between black and white occur.
    let greys = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let p = pixel(x, y);
            p[0] == p[1] && p[1] == p[2] && p[0] > 40 && p[0] < 215
        })
        .count();
    assert!(greys > 100);
}

#[test]
fn non_finite_data_is_an_error_not_a_panic() {
    let mut panel = Panel::new("bad", "x", "y");
    panel
        .lines
        .push(Line::new(vec![[0.0, 0.0], [1.0, f64::NAN]], Color::BLACK));
    let figure = Figure {
        panels: vec![panel],
        ..Figure::default()
    };
    let expected = PlotError::NonFinite {
        panel: "bad".into(),
        what: "line 0, point 1".into(),
    };
    assert_eq!(figure.to_svg().unwrap_err(), expected);
    assert_eq!(figure.to_png().unwrap_err(), expected);

    let mut panel = Panel::new("bad markers", "x", "y");
    panel
        .markers
        .push(Markers::new(vec![[f64::INFINITY, 0.0]], Color::RED));
    let figure = Figure {
        panels: vec![panel],
        ..Figure::default()
    };
    assert!(matches!(figure.to_svg(), Err(PlotError::NonFinite { .. })));
    let mut panel = Panel::new("huge markers", "x", "y");
    let mut markers = Markers::new(vec![[0.0, 0.0]], Color::RED);
    markers.size = 1e12;
    panel.markers.push(markers);
    let figure = Figure {
        panels: vec![panel],
        ..Figure::default()
    };
    assert!(matches!(figure.to_png(), Err(PlotError::NonFinite { .. })));

    let mut out = buckled();
    out.curvature[3] = f64::NAN;
    let err = curve_figure(&out, comb()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "panel `data`: non-finite data in curvature[3]"
    );
    let mut out = helix();
    out.moment[7][2] = f64::INFINITY;
    assert!(matches!(
        space_figure(&out, comb()),
        Err(PlotError::NonFinite { .. })
    ));
}

#[test]
fn inconsistent_data_and_layouts_are_errors() {
    let mut out = buckled();
    out.moment.pop();
    assert_eq!(
        curve_figure(&out, comb()).unwrap_err().to_string(),
        "moment: 200 values for 201 samples of s"
    );
    let empty = Figure::default();
    assert!(matches!(empty.to_svg(), Err(PlotError::Invalid(_))));
    let figure = Figure {
        panels: vec![Panel::new("", "", "")],
        columns: 0,
        ..Figure::default()
    };
    assert!(matches!(figure.to_png(), Err(PlotError::Invalid(_))));
    let figure = Figure {
        panels: vec![Panel::new("", "", "")],
        panel_size: (10, 10),
        ..Figure::default()
    };
    assert!(matches!(figure.to_svg(), Err(PlotError::Invalid(_))));
    // An empty panel has axes over [0, 1] and draws.
    let figure = Figure {
        panels: vec![Panel::new("empty", "x", "y")],
        ..Figure::default()
    };
    figure.to_svg().unwrap();
    figure.to_png().unwrap();
}

#[test]
fn torsion_breaks_where_it_is_undefined() {
    let mut out = helix();
    for t in &mut out.torsion[40..50] {
        *t = None;
    }
    let figure = space_figure(&out, PlotOptions::default()).unwrap();
    let torsion = &figure.panels[5];
    // The zero line, then the runs before and after the gap.
    assert_eq!(torsion.lines.len(), 3);
    assert_eq!(torsion.lines[1].points.len(), 40);
    assert_eq!(torsion.lines[2].points.len(), out.s.len() - 50);
    assert_eq!(torsion.lines[2].points[0][0], out.s[50]);
    figure.to_svg().unwrap();
}

#[test]
fn results_read_back_from_json_plot_alike() {
    let out = buckled();
    let back = Output::from_json(&out.to_json()).unwrap();
    assert_eq!(back, Output::Plane(out.clone()));
    let space = helix();
    let back = Output::from_json(&space.to_json()).unwrap();
    assert_eq!(back, Output::Space(space));
    assert!(Output::looks_like_json(&out.to_json()));
    assert!(!Output::looks_like_json("{\"length\": 1, \"start\": {}}"));
    let bad = out
        .to_json()
        .replacen("\"s\": [\n    0.0", "\"s\": [\n    \"zero\"", 1);
    let err = Output::from_json(&bad).unwrap_err();
    assert!(err.is_input());
    assert!(err.to_string().starts_with("s[0]: invalid type"), "{err}");
}

#[test]
fn extreme_ranges_draw_or_fail_cleanly() {
    // Spans too large or too small for plotters' ticks are refused (they did not finish).
    let cases: &[&[[f64; 2]]] = &[
        &[[-1e308, 0.0], [1e308, 1.0]],
        &[[0.0, 1e-300], [1.0, 2e-300]],
        &[[0.0, 5e-324], [1.0, 0.0]],
        &[[1e15, 1.0], [1e15 + 1.0, 1.0]],
        &[[0.0, 0.0], [0.0, 0.0]],
        &[[1e200, -1e200], [1e200, 1e200]],
    ];
    for (i, points) in cases.iter().enumerate() {
        for equal_aspect in [false, true] {
            let mut panel = Panel::new("extreme", "x", "y");
            panel.equal_aspect = equal_aspect;
            panel.lines.push(Line::new(points.to_vec(), Color::BLACK));
            let figure = Figure {
                panels: vec![panel],
                ..Figure::default()
            };
            match figure.to_svg() {
                Ok(svg) => {
                    roxmltree::Document::parse(&svg).unwrap();
                }
                Err(e) => assert!(matches!(e, PlotError::Invalid(_)), "case {i}: {e}"),
            }
        }
    }
}

#[test]
fn text_is_escaped_and_a_failed_result_says_so() {
    let mut out = buckled();
    out.converged = false;
    out.notes = vec!["a <note> & more".into()];
    let figure = curve_figure(&out, PlotOptions::default()).unwrap();
    assert!(figure.title.as_deref().unwrap().ends_with("NOT CONVERGED"));
    let svg = figure.to_svg().unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let texts = texts(&doc);
    assert!(texts.iter().any(|t| t == "note: a <note> & more"));
    assert!(texts.iter().any(|t| t.starts_with("converged: NO")));
}

#[test]
fn space_figure_marks_a_splines_pins() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/space-pins.toml");
    let input = crate::read(&path).unwrap();
    let lath::Problem::SpaceSpline(problem) = &input.problem else {
        panic!("space-pins.toml is a spatial spline")
    };
    let solution = input.solve().unwrap();
    let Output::Space(out) = Output::new(&solution, input.samples) else {
        panic!("a spatial output")
    };
    let pin_s = out.pin_s.clone().unwrap();
    let figure = space_figure(&out, PlotOptions::default()).unwrap();
    // the three views mark every pin at its projection (the plan: x and y)
    for panel in &figure.panels[..3] {
        let pins = panel
            .markers
            .iter()
            .find(|m| m.label.as_deref() == Some("pin"))
            .expect("pin markers on each view");
        assert_eq!(pins.points.len(), problem.pins.len());
    }
    let plan = figure.panels[0]
        .markers
        .iter()
        .find(|m| m.label.as_deref() == Some("pin"))
        .unwrap();
    for (p, q) in plan.points.iter().zip(&problem.pins) {
        // (linear between samples: within the chord's sag of the pin)
        assert!((p[0] - q.x).hypot(p[1] - q.y) < 1e-2, "{p:?} vs {q}");
    }
    // the profiles draw a line at each pin's arc length
    for panel in &figure.panels[3..] {
        let lines = panel
            .segments
            .iter()
            .find(|s| s.color == Color::PURPLE)
            .expect("pin lines in the profile");
        let s: Vec<f64> = lines.segments.iter().map(|l| l[0][0]).collect();
        assert_eq!(s, pin_s);
    }
    assert!(figure
        .caption
        .iter()
        .any(|c| c.starts_with("8 pins (purple)")));
}
