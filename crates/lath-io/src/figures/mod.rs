//! The paper's figures, recomputed (docs/mathematics.md §7).
//!
//! One module per figure; each computes its data with the library's solvers through its one
//! door ([`lath::solve`] of a [`lath::Problem`], the results read from the [`lath::Solution`];
//! no shape is drawn by hand) and returns a data struct with its caption lines, which print every
//! parameter the paper leaves open and the deviations measured:
//!
//! - [`fig1`]: the truss analogy, a pin-jointed truss solved exactly beside the Euler spiral
//!   it approximates;
//! - [`fig3`] to [`fig6`]: families of curves marched by [`lath::plane::march::march`](fn@lath::plane::march::march)
//!   (constant moment; forces along one line; compression; tension), Fig. 6's symmetric red
//!   curve found by [`lath::plane::bvp::solve`](fn@lath::plane::bvp::solve);
//! - [`fig7`], [`fig8`]: the 3D curve under a torque by the paper's finite elements
//!   ([`lath::space::fem`]), plan, elevation and curvature vectors; its curvature for DES and DES-alt
//!   against the quartic `k_max (1 - s^2)^2`.

pub mod fig1;
pub mod fig3;
pub mod fig4;
pub mod fig5;
pub mod fig6;
pub mod fig7;
pub mod fig8;

use crate::plot::{Color, Figure, Line, Markers, Panel, PlotError, Segments};
use lath::space::DVec3;
use lath::{
    AnyPlaneCurve, AnySpaceCurve, Curve, Energy, Error, MarchProblem, PlaneCurve, Problem,
    Solution, N_DERIV,
};

/// A numerical failure of a figure computation.
pub(crate) fn numerical(reason: &str, iterations: usize, residual: f64) -> Error {
    Error::Numerical {
        reason: reason.into(),
        iterations,
        residual,
    }
}

/// `n` values uniform on `[a, b]`, both ends included (`n >= 2`).
pub(crate) fn spread(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| a + (b - a) * i as f64 / (n - 1) as f64)
}

/// The least-squares slope of `log deviation` against `log N`, negated: the observed order of
/// the deviation in `h = L / N`.
pub(crate) fn observed_order(study: &[(usize, f64)]) -> f64 {
    let xs: Vec<f64> = study.iter().map(|(n, _)| (*n as f64).ln()).collect();
    let ys: Vec<f64> = study.iter().map(|(_, e)| e.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    -sxy / sxx
}

/// The march tolerance of the figures.
pub(crate) const MARCH_TOLERANCE: f64 = 1e-11;

/// Solves `problem` through the door ([`lath::solve`]) with the door's defaults but for what
/// `params` sets.
pub(crate) fn solve(problem: Problem, params: &lath::Params) -> Result<Solution, Error> {
    lath::solve(&problem, params)
}

/// Marches `problem` through the door to `tolerance`: its curve.
pub(crate) fn march(problem: MarchProblem, tolerance: f64) -> Result<AnyPlaneCurve, Error> {
    let params = lath::Params::default().with_tolerance(tolerance);
    match solve(Problem::March(problem), &params)?.curve {
        Curve::Plane(c) => Ok(c),
        Curve::Space(_) => Err(numerical("a plane march gave a spatial curve", 0, f64::NAN)),
    }
}

/// The curve of the solution of a plane problem.
///
/// # Panics
///
/// If the solution is of a spatial problem (the door solves a plane problem to a plane curve).
pub(crate) fn plane_curve(solution: &Solution) -> &AnyPlaneCurve {
    solution
        .curve
        .as_plane()
        .expect("the solution of a plane problem is a plane curve")
}

/// The curve of the solution of a spatial problem.
///
/// # Panics
///
/// If the solution is of a plane problem (the door solves a spatial problem to a spatial
/// curve).
pub(crate) fn space_curve(solution: &Solution) -> &AnySpaceCurve {
    solution
        .curve
        .as_space()
        .expect("the solution of a spatial problem is a spatial curve")
}

/// The plane components of a force.
pub(crate) fn plane_force(f: DVec3) -> [f64; 2] {
    [f.x, f.y]
}

/// Marches a DES curve (`beta = 1`) from `point` at `angle` with curvature `kappa` and rate
/// `rate`, under the constant internal force `force` and the start moment `moment`.
pub(crate) fn march_des(
    length: f64,
    point: [f64; 2],
    angle: f64,
    kappa: [f64; 2],
    force: [f64; 2],
    moment: f64,
) -> Result<AnyPlaneCurve, Error> {
    let mut curvature = [0.0; N_DERIV];
    curvature[0] = kappa[0];
    curvature[1] = kappa[1];
    let problem = MarchProblem {
        length,
        stiffness: 1.0,
        energy: Energy::DES,
        point,
        angle,
        curvature,
        force,
        moment,
    };
    march(problem, MARCH_TOLERANCE)
}

/// `n` points of `curve`, uniform in arc length.
pub(crate) fn points(curve: &impl PlaneCurve, n: usize) -> Vec<[f64; 2]> {
    curve.samples(n).iter().map(|s| s.point).collect()
}

/// A curve marched both ways from a point: `back` is the part before it, reversed (it runs
/// from the point backwards), `ahead` the part after it.
#[derive(Clone, Debug)]
pub struct TwoWay {
    /// The part marched backwards from the start point (reversed direction).
    pub back: AnyPlaneCurve,
    /// The part marched forwards.
    pub ahead: AnyPlaneCurve,
}

impl TwoWay {
    /// Marches both ways from `point` at `angle`, `kappa = (kappa, kappa')` there, force `force`
    /// and moment `moment` (docs/mathematics.md §1 conventions for the forward direction): `ahead`
    /// for `length_ahead`, `back` for `length_back` along the reversed curve, whose angle is
    /// `angle + pi`, curvature `-kappa`, rate `kappa'`, force `-F` and moment `-M` (the
    /// parts before and beyond a cut swap).
    pub fn march(
        point: [f64; 2],
        angle: f64,
        kappa: [f64; 2],
        force: [f64; 2],
        moment: f64,
        length_back: f64,
        length_ahead: f64,
    ) -> Result<TwoWay, Error> {
        let ahead = march_des(length_ahead, point, angle, kappa, force, moment)?;
        let back = march_des(
            length_back,
            point,
            angle + std::f64::consts::PI,
            [-kappa[0], kappa[1]],
            [-force[0], -force[1]],
            -moment,
        )?;
        Ok(TwoWay { back, ahead })
    }

    /// The whole curve as one polyline from the back end to the front end, `n` points a part.
    pub fn polyline(&self, n: usize) -> Vec<[f64; 2]> {
        let mut out = points(&self.back, n);
        out.reverse();
        out.pop();
        out.extend(points(&self.ahead, n));
        out
    }
}

/// A circle of radius `r` about `c`, `n` points, closed.
pub(crate) fn circle(c: [f64; 2], r: f64, n: usize) -> Vec<[f64; 2]> {
    spread(0.0, std::f64::consts::TAU, n)
        .map(|t| [c[0] + r * t.cos(), c[1] + r * t.sin()])
        .collect()
}

/// The figures `lath figures` writes, in order.
pub const NAMES: [&str; 7] = ["fig1", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8"];

/// Why a figure could not be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FigureError {
    /// The name is not one of [`NAMES`].
    #[error("unknown figure `{0}`: expected one of fig1, fig3, fig4, fig5, fig6, fig7, fig8")]
    Unknown(String),
    /// A computation failed.
    #[error("{name}: {source}")]
    Compute {
        /// The figure.
        name: String,
        /// The failure.
        #[source]
        source: Error,
    },
    /// Drawing failed.
    #[error("{name}: {source}")]
    Plot {
        /// The figure.
        name: String,
        /// The failure.
        #[source]
        source: PlotError,
    },
}

/// Computes the figure `name` (one of [`NAMES`]) with its default parameters.
///
/// ```
/// let figure = lath_io::figures::build("fig3").unwrap();
/// assert!(figure.title.as_deref().unwrap().starts_with("Fig. 3. Deformed Euler spirals"));
/// assert_eq!(figure.panels[0].lines.len(), 7); // the circle and six curves, three each way
/// let err = lath_io::figures::build("fig2").unwrap_err();
/// assert_eq!(
///     err.to_string(),
///     "unknown figure `fig2`: expected one of fig1, fig3, fig4, fig5, fig6, fig7, fig8"
/// );
/// ```
pub fn build(name: &str) -> Result<Figure, FigureError> {
    let compute = |e: Error| FigureError::Compute {
        name: name.into(),
        source: e,
    };
    Ok(match name {
        "fig1" => fig1::compute(&fig1::Params::default())
            .map_err(compute)?
            .figure(),
        "fig3" => fig3::compute(&fig3::Params::default())
            .map_err(compute)?
            .figure(),
        "fig4" => fig4::compute(&fig4::Params::default())
            .map_err(compute)?
            .figure(),
        "fig5" => fig5::compute(&fig5::Params::default())
            .map_err(compute)?
            .figure(),
        "fig6" => fig6::compute(&fig6::Params::default())
            .map_err(compute)?
            .figure(),
        "fig7" => fig7::compute(&fig7::Params::default())
            .map_err(compute)?
            .figure(),
        "fig8" => fig8::compute(&fig7::Params::default())
            .map_err(compute)?
            .figure(),
        other => return Err(FigureError::Unknown(other.into())),
    })
}

/// Every figure of [`NAMES`], computed with its default parameters.
///
/// ```
/// let figures = lath_io::figures::all().unwrap();
/// let names: Vec<&str> = figures.iter().map(|(name, _)| *name).collect();
/// assert_eq!(names, lath_io::figures::NAMES);
/// assert!(figures.iter().all(|(_, figure)| figure.title.is_some()));
/// ```
pub fn all() -> Result<Vec<(&'static str, Figure)>, FigureError> {
    NAMES.iter().map(|&n| build(n).map(|f| (n, f))).collect()
}

/// Draws the figure `name` as SVG (`png == false`) or PNG.
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let figure = lath_io::figures::build("fig3")?;
/// let svg = lath_io::figures::render("fig3", &figure, false)?;
/// assert!(svg.starts_with(b"<svg"));
/// let png = lath_io::figures::render("fig3", &figure, true)?;
/// assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"));
/// # Ok(())
/// # }
/// ```
pub fn render(name: &str, figure: &Figure, png: bool) -> Result<Vec<u8>, FigureError> {
    let plot = |e: PlotError| FigureError::Plot {
        name: name.into(),
        source: e,
    };
    if png {
        figure.to_png().map_err(plot)
    } else {
        figure.to_svg().map(String::into_bytes).map_err(plot)
    }
}

/// Colours for the members of a family, in turn.
pub(crate) const PALETTE: [Color; 6] = [
    Color::BLACK,
    Color::BLUE,
    Color::RED,
    Color::GREEN,
    Color::ORANGE,
    Color::GREY,
];

/// A polyline of `width` pixels, optionally dashed and labelled.
pub(crate) fn line(
    points: Vec<[f64; 2]>,
    color: Color,
    width: f64,
    dashed: bool,
    label: Option<String>,
) -> Line {
    let mut l = Line::new(points, color);
    l.width = width;
    l.dashed = dashed;
    l.label = label;
    l
}

/// Segments of `width` pixels, optionally labelled.
pub(crate) fn segments(
    segs: Vec<[[f64; 2]; 2]>,
    color: Color,
    width: f64,
    label: Option<&str>,
) -> Segments {
    let mut s = Segments::new(segs, color);
    s.width = width;
    s.label = label.map(String::from);
    s
}

/// Markers of radius `size` pixels, optionally labelled.
pub(crate) fn markers(
    points: Vec<[f64; 2]>,
    color: Color,
    size: f64,
    label: Option<&str>,
) -> Markers {
    let mut m = Markers::new(points, color);
    m.size = size;
    m.label = label.map(String::from);
    m
}

/// An equal-aspect panel of a plane curve view.
pub(crate) fn view(title: &str) -> Panel {
    let mut p = Panel::new(title, "x", "y");
    p.equal_aspect = true;
    p
}

/// Each line broken at spaces into lines of at most `width` characters (a longer word stays
/// whole); continuation lines are indented by two spaces.
pub(crate) fn wrap(lines: &[String], width: usize) -> Vec<String> {
    let mut out = Vec::new();
    for l in lines {
        let mut cur = String::new();
        for word in l.split_whitespace() {
            if !cur.is_empty() && cur.chars().count() + 1 + word.chars().count() > width {
                out.push(std::mem::take(&mut cur));
                cur.push_str("  ");
            } else if !cur.is_empty() && !cur.ends_with("  ") {
                cur.push(' ');
            }
            cur.push_str(word);
        }
        if !cur.is_empty() {
            out.push(cur);
        }
    }
    out
}

/// A figure of `panels` in `columns`, panels `size` pixels.
pub(crate) fn figure(
    title: &str,
    caption: Vec<String>,
    panels: Vec<Panel>,
    columns: usize,
    size: (u32, u32),
) -> Figure {
    // about 6.3 pixels a character in the caption font
    let chars = (columns as f64 * size.0 as f64 / 6.3) as usize;
    Figure {
        title: Some(title.into()),
        caption: wrap(&caption, chars),
        panels,
        columns,
        panel_size: size,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_breaks_at_spaces_and_indents() {
        let lines = vec!["aaa bbb ccc dddddddddd e".to_string(), "x".to_string()];
        let w = wrap(&lines, 8);
        assert_eq!(w, ["aaa bbb", "  ccc", "  dddddddddd", "  e", "x"]);
        for l in &w[..1] {
            assert!(l.len() <= 8);
        }
    }

    #[test]
    fn unknown_figure_is_an_error() {
        assert!(matches!(build("fig2"), Err(FigureError::Unknown(_))));
    }
}
