//! The figures of `lath plot`: a result's curve (or, in 3D, its plan, elevation and
//! isometric views) with an optional curvature comb, and its profiles against arc length.

use super::figure::{Color, Figure, Line, Markers, Panel, Segments};
use super::space_figure;
use super::PlotError;
use crate::model::{Output, PlaneOutput};

/// What `lath plot` draws besides the curve, and how large: [`PlotOptions::default`] and the
/// `with_*` setters (the struct is `#[non_exhaustive]`).
///
/// ```
/// let options = lath_io::plot::PlotOptions::default().with_comb(true);
/// assert!(options.comb);
/// assert_eq!(options.panel_size, (480, 360));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct PlotOptions {
    /// Draw a curvature comb on the curve views: teeth along the normal, on the convex side
    /// (away from the centre of curvature; in 3D along `-K`), of length `scale * kappa` with
    /// the largest tooth 15% of the curve's extent, the tips joined by the comb's outline
    /// (default `false`).
    pub comb: bool,
    /// Most teeth of the comb (at least 2): every sample if there are no more, else samples
    /// evenly spread over them (default 101).
    pub comb_teeth: usize,
    /// Size of each panel in pixels (default `(480, 360)`).
    pub panel_size: (u32, u32),
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions {
            comb: false,
            comb_teeth: 101,
            panel_size: (480, 360),
        }
    }
}

impl PlotOptions {
    /// Sets [`comb`](Self::comb) (default `false`).
    #[must_use]
    pub fn with_comb(mut self, comb: bool) -> Self {
        self.comb = comb;
        self
    }

    /// Sets [`comb_teeth`](Self::comb_teeth) (default `101`).
    #[must_use]
    pub fn with_comb_teeth(mut self, comb_teeth: usize) -> Self {
        self.comb_teeth = comb_teeth;
        self
    }

    /// Sets [`panel_size`](Self::panel_size) (default `(480, 360)`).
    #[must_use]
    pub fn with_panel_size(mut self, panel_size: (u32, u32)) -> Self {
        self.panel_size = panel_size;
        self
    }
}

/// The largest comb tooth as a fraction of the curve's extent.
pub const COMB_FRACTION: f64 = 0.15;

/// A number for a caption: 6 significant digits, scientific notation outside `[1e-3, 1e5)`,
/// `n/a` if not finite.
pub(super) fn num(v: f64) -> String {
    if !v.is_finite() {
        return "n/a".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.decimals$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        };
        s.replace('-', "\u{2212}")
    } else {
        format!("{v:.4e}").replace('-', "\u{2212}")
    }
}

pub(super) fn vector(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|&x| num(x)).collect();
    format!("({})", parts.join(", "))
}

/// Checks that every series has as many values as `s`, and that there are at least 2.
pub(super) fn check_lengths(n: usize, series: &[(&str, usize)]) -> Result<(), PlotError> {
    if n < 2 {
        return Err(PlotError::Invalid(format!(
            "s: a plot needs at least 2 samples, the result has {n}"
        )));
    }
    for (name, len) in series {
        if *len != n {
            return Err(PlotError::Invalid(format!(
                "{name}: {len} values for {n} samples of s"
            )));
        }
    }
    Ok(())
}

/// The first non-finite value of the named series, as `name[i]`.
pub(super) fn first_non_finite<'a>(
    series: impl IntoIterator<Item = (&'a str, Vec<f64>)>,
) -> Result<(), PlotError> {
    for (name, values) in series {
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(PlotError::NonFinite {
                panel: "data".into(),
                what: format!("{name}[{i}]"),
            });
        }
    }
    Ok(())
}

/// Indices of at most `m` samples of `n`, evenly spread, both ends included.
pub(super) fn comb_indices(n: usize, m: usize) -> Vec<usize> {
    let m = m.clamp(2, n.max(2)).min(n);
    if m == n {
        return (0..n).collect();
    }
    (0..m)
        .map(|k| ((k as f64) * (n - 1) as f64 / (m - 1) as f64).round() as usize)
        .collect()
}

/// Where a series changes sign between samples, by linear interpolation: the parameters
/// `i + t` (`t` in `[0, 1)`) of the crossings.
fn sign_changes(values: &[f64]) -> Vec<(usize, f64)> {
    let kmax = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // Round-off about zero is no inflection.
    let tiny = 1e-9 * kmax;
    let mut out = Vec::new();
    let mut last: Option<(usize, f64)> = None;
    for (i, &v) in values.iter().enumerate() {
        if v.abs() <= tiny {
            continue;
        }
        if let Some((j, u)) = last {
            if u.signum() != v.signum() {
                // The crossing between samples j and i (adjacent unless zeros lie between).
                let t = u / (u - v);
                let at = j as f64 + t * (i - j) as f64;
                out.push((at.floor() as usize, at.fract()));
            }
        }
        last = Some((i, v));
    }
    out
}

fn lerp<const D: usize>(a: [f64; D], b: [f64; D], t: f64) -> [f64; D] {
    std::array::from_fn(|k| a[k] + t * (b[k] - a[k]))
}

/// A profile panel: `values` against `s`, with the zero line.
pub(super) fn profile(
    title: &str,
    y_label: &str,
    s: &[f64],
    values: &[f64],
    color: Color,
) -> Panel {
    let mut panel = Panel::new(title, "arc length s", y_label);
    panel.lines.push(zero_line(s));
    let mut line = Line::new(s.iter().zip(values).map(|(&s, &v)| [s, v]).collect(), color);
    line.width = 2.0;
    panel.lines.push(line);
    panel
}

pub(super) fn zero_line(s: &[f64]) -> Line {
    let mut zero = Line::new(vec![[s[0], 0.0], [s[s.len() - 1], 0.0]], Color::GREY);
    zero.width = 1.0;
    zero
}

pub(super) fn extent(points: impl Iterator<Item = [f64; 2]>) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (hi[0] - lo[0]).max(hi[1] - lo[1]).max(0.0)
}

/// The figure of a plane result: the curve (equal scales; its start marked, inflections
/// where `kappa` changes sign, and with `options.comb` the curvature comb), and the profiles
/// of `kappa`, `kappa'` and the moment `M` against arc length. A spline's pins (`pin_s`) are
/// marked on the curve and as vertical lines at their `s` in the profiles. The title names the
/// method and energy (and says NOT CONVERGED where the result did not meet its conditions); the
/// caption gives the convergence report, energy, force and `M(0)`.
///
/// Fails on series of different lengths, fewer than 2 samples, or non-finite data (the
/// report's residual and error estimate may be unknown: they are printed `n/a`).
///
/// The figure of R1 of docs/mathematics.md §9 (`examples/euler-spiral.toml`, energy 4.5):
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use lath_io::plot::{curve_figure, PlotOptions};
/// let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
/// let solution = lath_io::read(&examples.join("euler-spiral.toml"))?.solve()?;
/// let lath_io::Output::Plane(out) = lath_io::Output::new(&solution, 51) else { panic!() };
/// let figure = curve_figure(&out, PlotOptions::default().with_comb(true))?;
/// assert_eq!(figure.title.as_deref(), Some("lath solve: des energy, L = 1, 51 samples"));
/// let titles: Vec<&str> = figure.panels.iter().map(|p| p.title.as_str()).collect();
/// assert_eq!(titles, ["curve", "curvature κ", "curvature rate κ′", "moment M"]);
/// assert!(figure.caption[1].starts_with("energy 4.5, stiffness β = 1, "));
/// assert!(figure.to_svg()?.starts_with("<svg"));
/// # Ok(())
/// # }
/// ```
pub fn curve_figure(out: &PlaneOutput, options: PlotOptions) -> Result<Figure, PlotError> {
    let n = out.s.len();
    check_lengths(
        n,
        &[
            ("point", out.point.len()),
            ("tangent", out.tangent.len()),
            ("angle", out.angle.len()),
            ("curvature", out.curvature.len()),
            ("curvature_rate", out.curvature_rate.len()),
            ("moment", out.moment.len()),
        ],
    )?;
    first_non_finite([
        ("length", vec![out.length]),
        ("s", out.s.clone()),
        ("point", out.point.iter().flatten().copied().collect()),
        ("tangent", out.tangent.iter().flatten().copied().collect()),
        ("curvature", out.curvature.clone()),
        ("curvature_rate", out.curvature_rate.clone()),
        ("moment", out.moment.clone()),
    ])?;

    let mut curve = Panel::new("curve", "x", "y");
    curve.equal_aspect = true;
    curve.legend = true;
    if options.comb {
        let size = extent(out.point.iter().copied());
        let size = if size > 0.0 { size } else { out.length };
        let kmax = out.curvature.iter().fold(0.0f64, |m, k| m.max(k.abs()));
        if kmax > 0.0 {
            let scale = COMB_FRACTION * size / kmax;
            let mut teeth = Vec::new();
            for i in comb_indices(n, options.comb_teeth) {
                let p = out.point[i];
                let [tx, ty] = out.tangent[i];
                // The left normal (-ty, tx) points to the centre of curvature where kappa > 0.
                let d = scale * out.curvature[i];
                teeth.push([p, [p[0] + ty * d, p[1] - tx * d]]);
            }
            let mut outline = Line::new(teeth.iter().map(|t| t[1]).collect(), Color::RED);
            outline.width = 1.0;
            curve.lines.push(outline);
            curve.segments.push(
                Segments::new(teeth, Color::RED).with_label(format!("comb: {} κ", num(scale))),
            );
        }
    }
    let mut line = Line::new(out.point.clone(), Color::BLACK).with_label("curve");
    line.width = 2.0;
    curve.lines.push(line);
    curve
        .markers
        .push(Markers::new(vec![out.point[0]], Color::GREEN).with_label("start, s = 0"));

    let mut kappa = profile("curvature κ", "κ", &out.s, &out.curvature, Color::BLUE);
    let inflections = sign_changes(&out.curvature);
    if !inflections.is_empty() {
        let at = |i: usize, t: f64| {
            let j = (i + 1).min(n - 1);
            (
                lerp(out.point[i], out.point[j], t),
                out.s[i] + t * (out.s[j] - out.s[i]),
            )
        };
        let (points, s): (Vec<[f64; 2]>, Vec<f64>) =
            inflections.iter().map(|&(i, t)| at(i, t)).unzip();
        curve
            .markers
            .push(Markers::new(points, Color::ORANGE).with_label("inflection, κ = 0"));
        kappa.markers.push(Markers::new(
            s.iter().map(|&s| [s, 0.0]).collect(),
            Color::ORANGE,
        ));
    }
    let mut rate = profile(
        "curvature rate κ′",
        "κ′ = dκ/ds",
        &out.s,
        &out.curvature_rate,
        Color::BLUE,
    );
    let mut moment = profile("moment M", "M", &out.s, &out.moment, Color::RED);
    let pins = out.pin_s.as_deref().unwrap_or(&[]);
    if !pins.is_empty() {
        let points = pins
            .iter()
            .map(|&s| point_at(&out.s, &out.point, s))
            .collect();
        let mut markers = Markers::new(points, Color::PURPLE).with_label("pin");
        markers.size = 4.0;
        curve.markers.push(markers);
        for (panel, values) in [
            (&mut kappa, &out.curvature),
            (&mut rate, &out.curvature_rate),
            (&mut moment, &out.moment),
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
            "energy {}, stiffness β = {}, force F = {}, moment M(0) = {}",
            num(out.energy),
            num(out.stiffness),
            vector(&out.force),
            num(out.moment0)
        ),
    ];
    if !pins.is_empty() {
        caption.push(pins_caption(pins.len()));
    }
    caption.extend(out.notes.iter().take(4).map(|n| format!("note: {n}")));
    Ok(Figure {
        title: Some(format!(
            "lath {}: {} energy, L = {}, {} samples{}",
            out.method.name(),
            out.energy_kind,
            num(out.length),
            n,
            not_converged(out.converged)
        )),
        caption,
        panels: vec![curve, kappa, rate, moment],
        columns: 2,
        panel_size: options.panel_size,
    })
}

/// The point at arc length `s` of samples `points` at `at`: the sample's where one is at `s`,
/// else interpolated linearly between the neighbouring samples (clamped to the ends).
pub(super) fn point_at<const D: usize>(at: &[f64], points: &[[f64; D]], s: f64) -> [f64; D] {
    let n = at.len();
    let j = at.partition_point(|&v| v < s);
    if j >= n {
        return points[n - 1];
    }
    if j == 0 || at[j] == s {
        return points[j];
    }
    let (a, b) = (at[j - 1], at[j]);
    lerp(points[j - 1], points[j], (s - a) / (b - a))
}

/// The caption line of a spline's pins.
pub(super) fn pins_caption(pins: usize) -> String {
    format!("{pins} pins (purple): on the curve, and vertical lines at their arc lengths s")
}

/// Vertical lines at the arc lengths `pins` over the range of `values` (and zero).
pub(super) fn pin_lines(pins: &[f64], values: &[f64]) -> Segments {
    let (lo, hi) = values
        .iter()
        .fold((0.0f64, 0.0f64), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    Segments::new(
        pins.iter().map(|&s| [[s, lo], [s, hi]]).collect(),
        Color::PURPLE,
    )
}

/// A warning for the title of a result that did not meet its conditions.
pub(super) fn not_converged(converged: bool) -> &'static str {
    if converged {
        ""
    } else {
        " \u{2014} NOT CONVERGED"
    }
}

pub(super) fn report_line(
    converged: bool,
    iterations: usize,
    residual: f64,
    error_estimate: f64,
    nodes: usize,
) -> String {
    format!(
        "converged: {}, iterations {iterations}, residual {}, error estimate {}, nodes {nodes}",
        if converged { "yes" } else { "NO" },
        num(residual),
        num(error_estimate)
    )
}

/// The figure of `lath plot` of any result: [`curve_figure`] of a plane one, [`space_figure`]
/// of a spatial one.
///
/// ```
/// let input = lath_io::parse(
///     "length = 1\n[start]\npoint = [0, 0, 0]\ntangent = [1, 0, 0]\n\
///      [end]\npoint = [0.8, 0.3, 0.2]\ntangent = [0, 1, 0]\n",
///     lath_io::InputFormat::Toml,
/// )
/// .unwrap();
/// let solution = input.solve().unwrap();
/// let output = lath_io::Output::new(&solution, input.samples);
/// let options = lath_io::plot::PlotOptions::default();
/// let svg = lath_io::plot::figure(&output, options).unwrap().to_svg().unwrap();
/// assert!(svg.starts_with("<svg"));
/// ```
///
/// # Errors
///
/// As [`curve_figure`] and [`space_figure`].
pub fn figure(out: &Output, options: PlotOptions) -> Result<Figure, PlotError> {
    match out {
        Output::Plane(o) => curve_figure(o, options),
        Output::Space(o) => space_figure(o, options),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_changes_interpolate_and_ignore_round_off() {
        assert_eq!(sign_changes(&[1.0, -1.0]), vec![(0, 0.5)]);
        assert_eq!(sign_changes(&[1.0, 0.0, -3.0]), vec![(0, 0.5)]);
        assert_eq!(sign_changes(&[1.0, 1e-18, -1e-18, 2.0]), vec![]);
        assert_eq!(
            sign_changes(&[3.0, -1.0, -1.0, 1.0]),
            vec![(0, 0.75), (2, 0.5)]
        );
    }

    #[test]
    fn comb_indices_spread_over_the_samples() {
        assert_eq!(comb_indices(5, 101), vec![0, 1, 2, 3, 4]);
        assert_eq!(comb_indices(201, 3), vec![0, 100, 200]);
        assert_eq!(comb_indices(3, 0), vec![0, 2]);
    }

    #[test]
    fn caption_numbers() {
        assert_eq!(num(5407.92016402), "5407.92");
        assert_eq!(num(-0.34594732), "\u{2212}0.345947");
        assert_eq!(num(1e-12), "1.0000e\u{2212}12");
        assert_eq!(num(f64::NAN), "n/a");
        assert_eq!(num(1.0), "1");
    }
}
