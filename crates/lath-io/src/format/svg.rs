//! SVG drawing of a curve: cubic Beziers fitted to the curve (a spatial curve's plan view),
//! optionally a curvature comb.

use kurbo::{
    fit_to_bezpath, BezPath, CurveFitSample, ParamCurveFit, PathEl, Point, Rect, Shape, Vec2,
};
use lath::space::SpaceCurve;
use lath::PlaneCurve;

use crate::Error;

/// The default accuracy of the Bezier fit, relative to the curve's length
/// ([`SvgOptions::accuracy`]).
pub const FIT_ACCURACY: f64 = 1e-4;

/// What to draw besides the curve: [`SvgOptions::default`] and the `with_*` setters (the
/// struct is `#[non_exhaustive]`).
///
/// ```
/// let options = lath_io::format::svg::SvgOptions::default().with_comb(true).with_comb_teeth(31);
/// assert_eq!((options.comb, options.comb_teeth), (true, 31));
/// assert_eq!(options.accuracy, lath_io::FIT_ACCURACY);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct SvgOptions {
    /// Draw a curvature comb: at each of `comb_teeth` points uniform in arc length, a tooth
    /// along the normal of length proportional to the curvature, on the convex side of the
    /// curve (away from the centre of curvature), the tips joined by the comb's outline
    /// (default `false`).
    pub comb: bool,
    /// Number of teeth of the comb (at least 2; default 101).
    pub comb_teeth: usize,
    /// Width in pixels of the larger side of the drawing (default 800).
    pub size_px: f64,
    /// Accuracy of the Bezier fit relative to the length `L`: the fitted path stays within
    /// `accuracy * L` of the curve (kurbo's `fit_to_bezpath`); default [`FIT_ACCURACY`].
    pub accuracy: f64,
}

impl Default for SvgOptions {
    fn default() -> Self {
        SvgOptions {
            comb: false,
            comb_teeth: 101,
            size_px: 800.0,
            accuracy: FIT_ACCURACY,
        }
    }
}

impl SvgOptions {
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

    /// Sets [`size_px`](Self::size_px) (default 800).
    #[must_use]
    pub fn with_size_px(mut self, size_px: f64) -> Self {
        self.size_px = size_px;
        self
    }

    /// Sets [`accuracy`](Self::accuracy) (default [`FIT_ACCURACY`]).
    #[must_use]
    pub fn with_accuracy(mut self, accuracy: f64) -> Self {
        self.accuracy = accuracy;
        self
    }
}

/// A [`PlaneCurve`] as kurbo sees it: parameter `t` in `[0, 1]` is arc length `t L`.
pub struct FitCurve<'a, C> {
    curve: &'a C,
    length: f64,
}

impl<'a, C: PlaneCurve> FitCurve<'a, C> {
    /// Wraps `curve`.
    pub fn new(curve: &'a C) -> Self {
        FitCurve {
            curve,
            length: curve.length(),
        }
    }

    fn point_tangent(&self, t: f64) -> (Point, Vec2) {
        let st = self.curve.eval(t * self.length);
        let [tx, ty] = st.tangent();
        (Point::new(st.point[0], st.point[1]), Vec2::new(tx, ty))
    }
}

impl<C: PlaneCurve> ParamCurveFit for FitCurve<'_, C> {
    fn sample_pt_tangent(&self, t: f64, _sign: f64) -> CurveFitSample {
        let (p, tangent) = self.point_tangent(t);
        CurveFitSample { p, tangent }
    }

    fn sample_pt_deriv(&self, t: f64) -> (Point, Vec2) {
        let (p, tangent) = self.point_tangent(t);
        (p, tangent * self.length)
    }

    /// An arc-length parametrised curve of a smooth energy minimiser has no cusps.
    fn break_cusp(&self, _range: std::ops::Range<f64>) -> Option<f64> {
        None
    }
}

/// Fits cubic Beziers to `curve` to within [`FIT_ACCURACY`] times its length (kurbo's
/// `fit_to_bezpath`), in the curve's own (mathematical, y up) coordinates.
///
/// Fails, instead of fitting, if the curve has a non-finite length or point: the fit would
/// not end.
pub fn fit_curve<C: PlaneCurve>(curve: &C) -> Result<BezPath, Error> {
    fit_curve_to(curve, FIT_ACCURACY)
}

/// Fits cubic Beziers to `curve` as [`fit_curve`] does, to within `accuracy` times its length;
/// an input error for `accuracy` unless it is positive and finite (see [`check_accuracy`]).
pub fn fit_curve_to<C: PlaneCurve>(curve: &C, accuracy: f64) -> Result<BezPath, Error> {
    let length = check_drawable(curve, accuracy)?;
    Ok(fit_to_bezpath(&FitCurve::new(curve), accuracy * length))
}

/// The length of `curve` if it can be fitted to `accuracy`: the accuracy in range, the
/// length and the points (257 samples) finite.
fn check_drawable<C: PlaneCurve>(curve: &C, accuracy: f64) -> Result<f64, Error> {
    check_accuracy(accuracy)?;
    let length = curve.length();
    if !(length.is_finite() && length > 0.0) {
        return Err(Error::Output(format!(
            "cannot draw a curve of length {length}"
        )));
    }
    let finite = curve
        .samples(257)
        .iter()
        .all(|st| st.point.iter().all(|v| v.is_finite()) && st.angle.is_finite());
    if !finite {
        return Err(Error::Output(
            "cannot draw a curve with non-finite coordinates".into(),
        ));
    }
    Ok(length)
}

/// One piece `[s0, s1]` of a curve as kurbo sees it: parameter `t` in `[0, 1]` is arc length
/// `s0 + t (s1 - s0)`. At `t = 1` the tangent is taken just before `s1` (left-sided), so a
/// piece ending at a corner ends along its own tangent, not the next piece's.
struct PieceFit<'a, C> {
    curve: &'a C,
    s0: f64,
    s1: f64,
}

impl<C: PlaneCurve> PieceFit<'_, C> {
    fn point_tangent(&self, t: f64) -> (Point, Vec2) {
        let h = self.s1 - self.s0;
        let st = self.curve.eval(self.s0 + t * h);
        let [tx, ty] = if t >= 1.0 {
            // A relative step of 1e-10 changes the tangent by about kappa * 1e-10 * h.
            self.curve.eval(self.s1 - 1e-10 * h).tangent()
        } else {
            st.tangent()
        };
        (Point::new(st.point[0], st.point[1]), Vec2::new(tx, ty))
    }
}

impl<C: PlaneCurve> ParamCurveFit for PieceFit<'_, C> {
    fn sample_pt_tangent(&self, t: f64, _sign: f64) -> CurveFitSample {
        let (p, tangent) = self.point_tangent(t);
        CurveFitSample { p, tangent }
    }

    fn sample_pt_deriv(&self, t: f64) -> (Point, Vec2) {
        let (p, tangent) = self.point_tangent(t);
        (p, tangent * (self.s1 - self.s0))
    }

    /// Within a piece (between pins) the curve is smooth.
    fn break_cusp(&self, _range: std::ops::Range<f64>) -> Option<f64> {
        None
    }
}

/// Fits cubic Beziers to `curve` as [`fit_curve_to`] does, but piece by piece between the
/// arc lengths `breaks` (pins, corners; those outside `(0, L)` are ignored), each piece to
/// within `accuracy` times the whole length. The path is one subpath whose segment ends
/// include the curve's point at every break exactly (`curve.eval(s).point`), so it passes
/// through the pins whatever the accuracy, and at a corner each side keeps its own tangent.
pub fn fit_curve_through<C: PlaneCurve>(
    curve: &C,
    breaks: &[f64],
    accuracy: f64,
) -> Result<BezPath, Error> {
    let length = check_drawable(curve, accuracy)?;
    let mut knots: Vec<f64> = breaks
        .iter()
        .copied()
        .filter(|&s| s > 0.0 && s < length)
        .collect();
    if knots.is_empty() {
        return Ok(fit_to_bezpath(&FitCurve::new(curve), accuracy * length));
    }
    knots.sort_by(f64::total_cmp);
    knots.dedup();
    knots.insert(0, 0.0);
    knots.push(length);
    let mut path = BezPath::new();
    for w in knots.windows(2) {
        let piece = PieceFit {
            curve,
            s0: w[0],
            s1: w[1],
        };
        let fitted = fit_to_bezpath(&piece, accuracy * length);
        for el in fitted.elements() {
            match el {
                // Each piece starts where the last ended (the same evaluation of the curve).
                PathEl::MoveTo(_) if !path.elements().is_empty() => {}
                el => path.push(*el),
            }
        }
    }
    Ok(path)
}

/// The smallest accuracy of the Bezier fit relative to the length: below it the fit would
/// chase round-off (and kurbo's subdivision would not end in reasonable time).
pub const MIN_FIT_ACCURACY: f64 = 1e-10;

/// Checks a relative fit accuracy: finite, at least [`MIN_FIT_ACCURACY`] and below 1, else an
/// input error for `accuracy`.
pub fn check_accuracy(accuracy: f64) -> Result<(), Error> {
    if accuracy.is_finite() && (MIN_FIT_ACCURACY..1.0).contains(&accuracy) {
        Ok(())
    } else {
        Err(Error::input(
            "accuracy",
            format!(
                "must be a number from {MIN_FIT_ACCURACY:e} up to (not including) 1, \
                 relative to the length; got {accuracy:?}"
            ),
        ))
    }
}

/// Writes numbers for SVG: plain decimals (no exponent), full precision, with round-off
/// below `eps` (a tiny fraction of the drawing's size) written as 0.
struct Num {
    eps: f64,
}

impl Num {
    fn num(&self, v: f64) -> String {
        let v = if v.abs() < self.eps { 0.0 } else { v };
        format!("{v}")
    }

    fn pt(&self, p: Point) -> String {
        format!("{},{}", self.num(p.x), self.num(p.y))
    }

    /// SVG path data of `path` (moves, lines and cubics).
    fn path(&self, path: &BezPath) -> String {
        let mut d = Vec::new();
        for el in path.elements() {
            d.push(match *el {
                PathEl::MoveTo(p) => format!("M{}", self.pt(p)),
                PathEl::LineTo(p) => format!("L{}", self.pt(p)),
                PathEl::QuadTo(p1, p2) => format!("Q{} {}", self.pt(p1), self.pt(p2)),
                PathEl::CurveTo(p1, p2, p3) => {
                    format!("C{} {} {}", self.pt(p1), self.pt(p2), self.pt(p3))
                }
                PathEl::ClosePath => "Z".to_string(),
            });
        }
        d.join(" ")
    }
}

/// Draws `curve` as SVG. The drawing is in the curve's coordinates with the y axis pointing
/// up (a `scale(1,-1)` group), so it looks as the mathematics says; the view box has a margin
/// of 5% of the larger side, and the stroke width is relative to that side.
///
/// A whole unit circle about the origin (DES from `kappa = 1`, `kappa' = 0`, no load, marched
/// for `2 pi`): the view box is `[-1, 1]^2` with a margin of 5% of 2, y flipped.
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use lath_io::format::svg::{to_svg, SvgOptions};
/// let mut curvature = [0.0; lath::N_DERIV];
/// curvature[0] = 1.0;
/// let problem = lath::MarchProblem {
///     length: std::f64::consts::TAU, stiffness: 1.0, energy: lath::Energy::DES,
///     point: [0.0, -1.0], angle: 0.0, curvature, force: [0.0, 0.0], moment: 0.0,
/// };
/// let circle = lath::plane::march::march(&problem, &Default::default())?.curve;
/// let svg = to_svg(&circle, &SvgOptions::default())?;
/// let view = svg.split("viewBox=\"").nth(1).and_then(|v| v.split('"').next()).unwrap();
/// let view: Vec<f64> = view.split(' ').map(str::parse).collect::<Result<_, _>>()?;
/// for (got, want) in view.iter().zip([-1.1, -1.1, 2.2, 2.2]) {
///     assert!((got - want).abs() < 1e-3, "view box {view:?}");
/// }
/// # Ok(())
/// # }
/// ```
pub fn to_svg<C: PlaneCurve>(curve: &C, options: &SvgOptions) -> Result<String, Error> {
    to_svg_through(curve, &[], options)
}

/// Draws `curve` as [`to_svg`] does, with pins: the Beziers are fitted piece by piece between
/// the arc lengths `pins` ([`fit_curve_through`]), so the path passes exactly through the
/// curve's point at each, and each pin is drawn as a small filled circle (group `pins`, one
/// `circle` per pin, in order, radius 1% of the drawing's larger side).
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use lath::plane::spline::{solve, SplineProblem};
/// use lath_io::format::svg::{to_svg_through, SvgOptions};
/// let pins = vec![[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]];
/// let spline = solve(&SplineProblem { pins, ..Default::default() }, &Default::default())?;
/// let svg = to_svg_through(&spline.curve, &spline.pin_s, &SvgOptions::default())?;
/// let number = |t: &str| t.split('"').next().unwrap().parse::<f64>().unwrap();
/// let cx: Vec<f64> = svg.split("<circle cx=\"").skip(1).map(number).collect();
/// assert_eq!(cx.len(), 3); // one circle a pin, in order, at the pin
/// assert!(cx.iter().zip([0.0, 1.0, 2.0]).all(|(got, want)| (got - want).abs() < 1e-9));
/// # Ok(())
/// # }
/// ```
pub fn to_svg_through<C: PlaneCurve>(
    curve: &C,
    pins: &[f64],
    options: &SvgOptions,
) -> Result<String, Error> {
    let path = fit_curve_through(curve, pins, options.accuracy)?;
    let pin_points: Vec<Point> = pins
        .iter()
        .map(|&s| {
            let p = curve.eval(s).point;
            Point::new(p[0], p[1])
        })
        .collect();
    let comb = |size0: f64| {
        let mut teeth = Vec::new();
        let states = curve.samples(options.comb_teeth.max(2));
        let kmax = states
            .iter()
            .map(|st| st.curvature[0].abs())
            .fold(0.0, f64::max);
        if kmax > 0.0 && kmax.is_finite() {
            let scale = 0.2 * size0 / kmax;
            for st in &states {
                let p = Point::new(st.point[0], st.point[1]);
                let [tx, ty] = st.tangent();
                // The left normal points to the centre of curvature where kappa > 0.
                let normal = Vec2::new(-ty, tx);
                teeth.push((p, p - normal * (scale * st.curvature[0])));
            }
        }
        teeth
    };
    Ok(draw(
        &path,
        curve.length(),
        options.comb.then_some(&comb),
        &pin_points,
        options,
    ))
}

/// The plan view of a spatial curve as kurbo sees it: parameter `t` in `[0, 1]` is arc length
/// `t L`; the point is `(x, y)`, the tangent the direction of `(tx, ty)`.
struct PlanView<'a, C> {
    curve: &'a C,
    length: f64,
}

impl<C: SpaceCurve> PlanView<'_, C> {
    fn point_deriv(&self, t: f64) -> (Point, Vec2) {
        let st = self.curve.eval(t * self.length);
        (
            Point::new(st.point.x, st.point.y),
            Vec2::new(st.tangent.x, st.tangent.y),
        )
    }
}

impl<C: SpaceCurve> ParamCurveFit for PlanView<'_, C> {
    fn sample_pt_tangent(&self, t: f64, _sign: f64) -> CurveFitSample {
        let (p, d) = self.point_deriv(t);
        CurveFitSample {
            p,
            tangent: d.normalize(),
        }
    }

    fn sample_pt_deriv(&self, t: f64) -> (Point, Vec2) {
        let (p, d) = self.point_deriv(t);
        (p, d * self.length)
    }

    /// Only used where the projected tangent never vanishes ([`to_svg_space`]).
    fn break_cusp(&self, _range: std::ops::Range<f64>) -> Option<f64> {
        None
    }
}

/// The smallest size of the projected tangent `(tx, ty)` for which [`to_svg_space`] fits
/// Beziers to the plan view; where the curve is steeper somewhere the plan view may have a
/// cusp, and it is drawn as a polyline of [`PLAN_POLYLINE_SAMPLES`] samples instead.
pub const PLAN_MIN_SLOPE: f64 = 1e-2;
/// Samples of the polyline of a plan view with (near) cusps.
pub const PLAN_POLYLINE_SAMPLES: usize = 4097;

/// Draws the plan view (`x`, `y`; the projection along `z`) of a spatial curve as SVG, laid
/// out as [`to_svg`] does. The projection is drawn as cubic Beziers fitted to within
/// `options.accuracy` times the length (default [`FIT_ACCURACY`]), or, where its tangent `(tx, ty)` drops below
/// [`PLAN_MIN_SLOPE`] somewhere (a near-vertical stretch, where the projection may have a
/// cusp), as a polyline of [`PLAN_POLYLINE_SAMPLES`] samples uniform in arc length. The comb's
/// teeth are the plan projections of `-K` (away from the centre of curvature), scaled so that
/// the largest `kappa` is a fifth of the drawing; for a curve in the plane `z = 0` this is the
/// plane curve's comb.
///
/// The R5 helix of docs/mathematics.md §9 (`examples/space-helix-bvp.toml`) goes once round
/// the circle of radius `R = kappa / (kappa^2 + tau^2)` about the z axis in plan: the view box
/// is `[-R, R]^2` with a margin of 5% of `2 R`.
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use lath_io::format::svg::{to_svg_space, SvgOptions};
/// let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
/// let solution = lath_io::read(&examples.join("space-helix-bvp.toml"))?.solve()?;
/// let svg = to_svg_space(solution.curve.as_space().unwrap(), &SvgOptions::default())?;
/// let view = svg.split("viewBox=\"").nth(1).and_then(|v| v.split('"').next()).unwrap();
/// let view: Vec<f64> = view.split(' ').map(str::parse).collect::<Result<_, _>>()?;
/// let r = 2.0 / (2.0f64.powi(2) + 0.7f64.powi(2));
/// for (got, want) in view.iter().zip([-1.1 * r, -1.1 * r, 2.2 * r, 2.2 * r]) {
///     assert!((got - want).abs() < 1e-3, "view box {view:?}");
/// }
/// # Ok(())
/// # }
/// ```
pub fn to_svg_space<C: SpaceCurve>(curve: &C, options: &SvgOptions) -> Result<String, Error> {
    check_accuracy(options.accuracy)?;
    let length = curve.length();
    if !(length.is_finite() && length > 0.0) {
        return Err(Error::Output(format!(
            "cannot draw a curve of length {length}"
        )));
    }
    let dense = curve.samples(PLAN_POLYLINE_SAMPLES);
    if !dense
        .iter()
        .all(|st| st.point.is_finite() && st.tangent.is_finite())
    {
        return Err(Error::Output(
            "cannot draw a curve with non-finite coordinates".into(),
        ));
    }
    let min_slope = dense
        .iter()
        .map(|st| st.tangent.x.hypot(st.tangent.y))
        .fold(f64::INFINITY, f64::min);
    let path = if min_slope >= PLAN_MIN_SLOPE {
        let view = PlanView { curve, length };
        fit_to_bezpath(&view, options.accuracy * length)
    } else {
        let mut path = BezPath::new();
        for (i, st) in dense.iter().enumerate() {
            let p = Point::new(st.point.x, st.point.y);
            if i == 0 {
                path.move_to(p);
            } else {
                path.line_to(p);
            }
        }
        path
    };
    let comb = |size0: f64| {
        let mut teeth = Vec::new();
        let states = curve.samples(options.comb_teeth.max(2));
        let kmax = states.iter().map(|st| st.curvature()).fold(0.0, f64::max);
        if kmax > 0.0 && kmax.is_finite() {
            let scale = 0.2 * size0 / kmax;
            for st in &states {
                let p = Point::new(st.point.x, st.point.y);
                let k = st.curvature_vector();
                teeth.push((p, p - Vec2::new(k.x, k.y) * scale));
            }
        }
        teeth
    };
    Ok(draw(
        &path,
        length,
        options.comb.then_some(&comb),
        &[],
        options,
    ))
}

/// Lays out and writes the SVG of a curve's `path` and, if `comb` is given, the comb whose
/// teeth `(foot, tip)` it returns for a drawing of size `size0`, and the `pins` as circles.
fn draw(
    path: &BezPath,
    length: f64,
    comb: Option<&dyn Fn(f64) -> Vec<(Point, Point)>>,
    pins: &[Point],
    options: &SvgOptions,
) -> String {
    let mut bbox = path.bounding_box();
    let size0 = bbox.width().max(bbox.height());
    let size0 = if size0 > 0.0 { size0 } else { length };

    // The comb: teeth from the curve to the tips, and the outline through the tips.
    let mut teeth = BezPath::new();
    let mut outline = BezPath::new();
    if let Some(comb) = comb {
        for (i, (p, tip)) in comb(size0).into_iter().enumerate() {
            bbox = bbox.union(Rect::from_points(tip, tip));
            teeth.move_to(p);
            teeth.line_to(tip);
            if i == 0 {
                outline.move_to(tip);
            } else {
                outline.line_to(tip);
            }
        }
    }

    let size = bbox.width().max(bbox.height());
    let size = if size > 0.0 { size } else { size0 };
    let margin = 0.05 * size;
    let (vx, vy) = (bbox.x0 - margin, -bbox.y1 - margin);
    let (vw, vh) = (bbox.width() + 2.0 * margin, bbox.height() + 2.0 * margin);
    let big = vw.max(vh);
    let (wpx, hpx) = (options.size_px * vw / big, options.size_px * vh / big);
    let stroke = 0.004 * size;
    let f = Num { eps: 1e-15 * size };

    let mut svg = String::new();
    svg.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    svg.push_str(&format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.1}\" height=\"{:.1}\" \
         viewBox=\"{} {} {} {}\">\n",
        wpx,
        hpx,
        f.num(vx),
        f.num(vy),
        f.num(vw),
        f.num(vh)
    ));
    svg.push_str(&format!("  <title>lath curve, length {length}</title>\n"));
    svg.push_str(
        "  <g transform=\"scale(1,-1)\" fill=\"none\" stroke-linecap=\"round\" \
         stroke-linejoin=\"round\">\n",
    );
    if !teeth.elements().is_empty() {
        svg.push_str(&format!(
            "    <path id=\"comb-teeth\" d=\"{}\" stroke=\"#d05050\" stroke-width=\"{}\"/>\n",
            f.path(&teeth),
            f.num(0.4 * stroke)
        ));
        svg.push_str(&format!(
            "    <path id=\"comb\" d=\"{}\" stroke=\"#d05050\" stroke-width=\"{}\"/>\n",
            f.path(&outline),
            f.num(0.6 * stroke)
        ));
    }
    svg.push_str(&format!(
        "    <path id=\"curve\" d=\"{}\" stroke=\"#202020\" stroke-width=\"{}\"/>\n",
        f.path(path),
        f.num(stroke)
    ));
    if !pins.is_empty() {
        svg.push_str("    <g id=\"pins\" fill=\"#2060d0\" stroke=\"none\">\n");
        for p in pins {
            svg.push_str(&format!(
                "      <circle cx=\"{}\" cy=\"{}\" r=\"{}\"/>\n",
                f.num(p.x),
                f.num(p.y),
                f.num(2.5 * stroke)
            ));
        }
        svg.push_str("    </g>\n");
    }
    svg.push_str("  </g>\n</svg>\n");
    svg
}
