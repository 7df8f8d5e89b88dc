//! The figure of `lath plot` of a spatial result: plan, elevation and isometric views and
//! the profiles against arc length.

use super::curve::{
    check_lengths, comb_indices, first_non_finite, not_converged, num, pin_lines, pins_caption,
    point_at, profile, report_line, vector, zero_line, PlotOptions, COMB_FRACTION,
};
use super::figure::{Color, Figure, Line, Markers, Panel, Segments};
use super::PlotError;
use crate::model::SpaceOutput;

/// A view of a spatial curve: the plane coordinates of a point.
type Projection = fn([f64; 3]) -> [f64; 2];

const SQRT2: f64 = std::f64::consts::SQRT_2;

/// The isometric view from `(1, -1, 1)`: `u = (x + y)/√2`, `v = (2z - x + y)/√6` (z up, x
/// to the lower right, y to the upper right).
fn isometric(p: [f64; 3]) -> [f64; 2] {
    [
        (p[0] + p[1]) / SQRT2,
        (2.0 * p[2] - p[0] + p[1]) / 6f64.sqrt(),
    ]
}

/// The figure of a spatial result: plan (`x`, `y`), elevation (`x`, `z`) and isometric views
/// (equal scales; start marked; with `options.comb` the comb of `-K` projected), and the
/// profiles of `kappa`, `kappa'`, `tau` (broken where it is undefined), `kappa tau` and the
/// moment's components and magnitude against arc length. Title and caption as
/// [`curve_figure`](crate::plot::curve_figure)'s, with the torque.
///
/// The figure of R6 of docs/mathematics.md §9 (`examples/space-r6.toml`, marched: energy 2.89
/// under the torque -0.85):
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use lath_io::plot::{space_figure, PlotOptions};
/// let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
/// let solution = lath_io::read(&examples.join("space-r6.toml"))?.solve()?;
/// let lath_io::Output::Space(out) = lath_io::Output::new(&solution, 101) else { panic!() };
/// let figure = space_figure(&out, PlotOptions::default())?;
/// let titles: Vec<&str> = figure.panels.iter().map(|p| p.title.as_str()).collect();
/// assert_eq!(titles.len(), 8); // plan, elevation, isometric; kappa, kappa', tau, kappa tau, M
/// assert_eq!(titles[..2], ["plan (from +z)", "elevation (from −y)"]);
/// assert!(figure.caption[1].starts_with("energy 2.89, "));
/// assert!(figure.caption[1].contains("torque μ = −0.85"));
/// # Ok(())
/// # }
/// ```
pub fn space_figure(out: &SpaceOutput, options: PlotOptions) -> Result<Figure, PlotError> {
    let n = out.s.len();
    check_lengths(
        n,
        &[
            ("point", out.point.len()),
            ("tangent", out.tangent.len()),
            ("curvature", out.curvature.len()),
            ("curvature_vector", out.curvature_vector.len()),
            ("curvature_rate", out.curvature_rate.len()),
            ("torsion", out.torsion.len()),
            ("curvature_torsion", out.curvature_torsion.len()),
            ("moment", out.moment.len()),
        ],
    )?;
    first_non_finite([
        ("length", vec![out.length]),
        ("s", out.s.clone()),
        ("point", out.point.iter().flatten().copied().collect()),
        ("curvature", out.curvature.clone()),
        (
            "curvature_vector",
            out.curvature_vector.iter().flatten().copied().collect(),
        ),
        ("curvature_rate", out.curvature_rate.clone()),
        ("torsion", out.torsion.iter().flatten().copied().collect()),
        ("curvature_torsion", out.curvature_torsion.clone()),
        ("moment", out.moment.iter().flatten().copied().collect()),
    ])?;

    // The comb in space: teeth from r to r - scale K.
    let teeth: Vec<[[f64; 3]; 2]> = if options.comb {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in &out.point {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let size = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
        let size = if size > 0.0 { size } else { out.length };
        let kmax = out.curvature.iter().fold(0.0f64, |m, &k| m.max(k));
        if kmax > 0.0 {
            let scale = COMB_FRACTION * size / kmax;
            comb_indices(n, options.comb_teeth)
                .into_iter()
                .map(|i| {
                    let (p, k) = (out.point[i], out.curvature_vector[i]);
                    [p, [0, 1, 2].map(|c| p[c] - scale * k[c])]
                })
                .collect()
        } else {
            Vec::new()
        }
    } else {
        Vec::new()
    };

    let pins = out.pin_s.as_deref().unwrap_or(&[]);
    let view = |title: &str, x: &str, y: &str, project: Projection| {
        let mut panel = Panel::new(title, x, y);
        panel.equal_aspect = true;
        if !teeth.is_empty() {
            let tips: Vec<[f64; 2]> = teeth.iter().map(|t| project(t[1])).collect();
            let mut outline = Line::new(tips, Color::RED);
            outline.width = 1.0;
            panel.lines.push(outline);
            panel.segments.push(Segments::new(
                teeth
                    .iter()
                    .map(|t| [project(t[0]), project(t[1])])
                    .collect(),
                Color::RED,
            ));
        }
        let mut line = Line::new(
            out.point.iter().map(|&p| project(p)).collect(),
            Color::BLACK,
        );
        line.width = 2.0;
        panel.lines.push(line);
        panel
            .markers
            .push(Markers::new(vec![project(out.point[0])], Color::GREEN));
        if !pins.is_empty() {
            let points = pins
                .iter()
                .map(|&s| project(point_at(&out.s, &out.point, s)))
                .collect();
            let mut markers = Markers::new(points, Color::PURPLE).with_label("pin");
            markers.size = 4.0;
            panel.markers.push(markers);
        }
        panel
    };
    let plan = view("plan (from +z)", "x", "y", |p| [p[0], p[1]]);
    let elevation = view("elevation (from −y)", "x", "z", |p| [p[0], p[2]]);
    let mut iso = view(
        "isometric (from (1, −1, 1))",
        "u = (x + y)/√2",
        "v = (2z − x + y)/√6",
        isometric,
    );
    // An axis triad at the lower corner of the curve's bounding box.
    {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in &out.point {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let size = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
        let size = if size > 0.0 { size } else { out.length };
        let arm = 0.2 * size;
        let o = isometric(lo);
        for (k, (name, color)) in [("x", Color::RED), ("y", Color::GREEN), ("z", Color::BLUE)]
            .into_iter()
            .enumerate()
        {
            let mut tip = lo;
            tip[k] += arm;
            let mut axis = Segments::new(vec![[o, isometric(tip)]], color).with_label(name);
            axis.width = 2.0;
            iso.segments.push(axis);
        }
        iso.legend = true;
    }

    let mut kappa = profile("curvature κ", "κ", &out.s, &out.curvature, Color::BLUE);
    let mut rate = profile(
        "curvature rate κ′",
        "κ′ = dκ/ds",
        &out.s,
        &out.curvature_rate,
        Color::BLUE,
    );
    let mut torsion = Panel::new("torsion τ (none where κ = 0)", "arc length s", "τ");
    torsion.lines.push(zero_line(&out.s));
    let mut run: Vec<[f64; 2]> = Vec::new();
    for (i, tau) in out.torsion.iter().enumerate() {
        match tau {
            Some(t) => run.push([out.s[i], *t]),
            None => {
                if !run.is_empty() {
                    torsion.lines.push(torsion_line(std::mem::take(&mut run)));
                }
            }
        }
    }
    if !run.is_empty() {
        torsion.lines.push(torsion_line(run));
    }
    let mut kt = profile("κτ", "κτ", &out.s, &out.curvature_torsion, Color::BLUE);
    let mut moment = Panel::new("moment M", "arc length s", "M");
    moment.legend = true;
    moment.lines.push(zero_line(&out.s));
    for (k, (name, color)) in [
        ("Mx", Color::RED),
        ("My", Color::GREEN),
        ("Mz", Color::BLUE),
    ]
    .into_iter()
    .enumerate()
    {
        let points = out
            .s
            .iter()
            .zip(&out.moment)
            .map(|(&s, m)| [s, m[k]])
            .collect();
        let mut line = Line::new(points, color).with_label(name);
        line.width = 2.0;
        moment.lines.push(line);
    }
    let magnitude = out
        .s
        .iter()
        .zip(&out.moment)
        .map(|(&s, m)| [s, (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]).sqrt()])
        .collect();
    let mut line = Line::new(magnitude, Color::BLACK).with_label("|M|");
    line.dashed = true;
    moment.lines.push(line);

    if !pins.is_empty() {
        let taus: Vec<f64> = out.torsion.iter().flatten().copied().collect();
        let moments: Vec<f64> = out.moment.iter().flatten().copied().collect();
        for (panel, values) in [
            (&mut kappa, &out.curvature),
            (&mut rate, &out.curvature_rate),
            (&mut torsion, &taus),
            (&mut kt, &out.curvature_torsion),
            (&mut moment, &moments),
        ] {
            panel.segments.push(pin_lines(pins, values));
        }
    }
    let mut caption = vec![
        report_line(
            out.converged,
            out.iterations,
            out.residual,
            out.error_estimate,
            out.nodes,
        ),
        format!(
            "energy {}, stiffness β = {}, force F = {}, torque μ = {}, moment M(0) = {}",
            num(out.energy),
            num(out.stiffness),
            vector(&out.force),
            num(out.torque),
            vector(&out.moment0)
        ),
    ];
    if let Some(e) = out.max_stretch_error {
        caption.push(format!("largest stretch error {}", num(e)));
    }
    if !pins.is_empty() {
        caption.push(pins_caption(pins.len()));
    }
    caption.extend(out.notes.iter().take(4).map(|n| format!("note: {n}")));
    Ok(Figure {
        title: Some(format!(
            "lath {}: {} energy, L = {}, {} samples (3D){}",
            out.method.name(),
            out.energy_kind,
            num(out.length),
            n,
            not_converged(out.converged)
        )),
        caption,
        panels: vec![plan, elevation, iso, kappa, rate, torsion, kt, moment],
        columns: 3,
        panel_size: options.panel_size,
    })
}

fn torsion_line(points: Vec<[f64; 2]>) -> Line {
    let mut line = Line::new(points, Color::BLUE);
    line.width = 2.0;
    line
}
