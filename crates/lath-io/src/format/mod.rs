//! The formats of a result and the one way out: [`render`] a [`lath::Solution`] as JSON, CSV,
//! SVG, Wavefront OBJ or AutoCAD R12 DXF, as an [`Export`] says.
//!
//! - JSON and CSV: the output model ([`crate::Output`]);
//! - [`cad`]: the samples as a polyline, OBJ ([`cad::to_obj`]) or DXF ([`cad::to_dxf`]);
//! - [`svg`]: the curve (a 3D curve's plan view) drawn as fitted cubic Beziers, optionally with
//!   a curvature comb; a plane spline's fitted span by span with its pins drawn.

pub mod cad;
pub mod svg;

use std::path::Path;
use std::str::FromStr;

use lath::space::SpaceCurve;
use lath::{Curve, PlaneCurve, Solution};

use crate::model::{with_pins, Header, PlaneOutput, SpaceOutput};
use crate::sampling::Sampling;
use crate::Error;
use svg::{to_svg, to_svg_space, to_svg_through, SvgOptions, FIT_ACCURACY};

/// An output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputFormat {
    /// [`Output::to_json`](crate::Output::to_json).
    Json,
    /// [`Output::to_csv`](crate::Output::to_csv).
    Csv,
    /// [`svg::to_svg`].
    Svg,
    /// [`cad::to_obj`]: Wavefront OBJ, the curve as a polyline.
    Obj,
    /// [`cad::to_dxf`]: AutoCAD R12 ASCII DXF, the curve as a 3D polyline.
    Dxf,
}

impl OutputFormat {
    /// The format for a file name: `.json`, `.csv`, `.svg`, `.obj` or `.dxf` (any case), else
    /// `None`.
    pub fn from_path(path: &Path) -> Option<Self> {
        path.extension()?.to_str()?.parse().ok()
    }

    /// The extension of the format's files: `json`, `csv`, `svg`, `obj` or `dxf`.
    pub fn extension(self) -> &'static str {
        match self {
            OutputFormat::Json => "json",
            OutputFormat::Csv => "csv",
            OutputFormat::Svg => "svg",
            OutputFormat::Obj => "obj",
            OutputFormat::Dxf => "dxf",
        }
    }
}

impl FromStr for OutputFormat {
    type Err = Error;
    /// `json`, `csv`, `svg`, `obj` or `dxf` (any case).
    fn from_str(s: &str) -> Result<Self, Error> {
        match s.to_ascii_lowercase().as_str() {
            "json" => Ok(OutputFormat::Json),
            "csv" => Ok(OutputFormat::Csv),
            "svg" => Ok(OutputFormat::Svg),
            "obj" => Ok(OutputFormat::Obj),
            "dxf" => Ok(OutputFormat::Dxf),
            _ => Err(Error::input(
                "format",
                format!("unknown output format `{s}`: expected json, csv, svg, obj or dxf"),
            )),
        }
    }
}

/// How to export a result: the format and the options that only some formats take
/// ([`Export::new`] and the `with_*` setters; the struct is `#[non_exhaustive]`).
///
/// ```
/// use lath_io::{Export, OutputFormat};
/// let export = Export::new(OutputFormat::Svg).with_comb(true).with_accuracy(Some(1e-5));
/// assert!(export.check().is_ok());
/// let err = Export::new(OutputFormat::Csv).with_comb(true).check().unwrap_err();
/// assert_eq!(err.to_string(), "comb: only SVG output has a curvature comb");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct Export {
    /// The format.
    pub format: OutputFormat,
    /// SVG only: draw a curvature comb (its teeth: the problem's `samples`).
    pub comb: bool,
    /// The sampled formats (JSON, CSV, OBJ, DXF) only: refine the uniform samples until every
    /// chord is within this fraction of the length of the curve ([`Sampling`]).
    pub chord_tolerance: Option<f64>,
    /// SVG only: fit the Beziers to within this fraction of the length (default
    /// [`FIT_ACCURACY`]).
    pub accuracy: Option<f64>,
}

impl Export {
    /// `format` with no options.
    pub fn new(format: OutputFormat) -> Self {
        Export {
            format,
            comb: false,
            chord_tolerance: None,
            accuracy: None,
        }
    }

    /// Sets [`comb`](Self::comb).
    #[must_use]
    pub fn with_comb(mut self, comb: bool) -> Self {
        self.comb = comb;
        self
    }

    /// Sets [`chord_tolerance`](Self::chord_tolerance).
    #[must_use]
    pub fn with_chord_tolerance(mut self, chord_tolerance: Option<f64>) -> Self {
        self.chord_tolerance = chord_tolerance;
        self
    }

    /// Sets [`accuracy`](Self::accuracy).
    #[must_use]
    pub fn with_accuracy(mut self, accuracy: Option<f64>) -> Self {
        self.accuracy = accuracy;
        self
    }

    /// Checks that each option given is one the format takes: an input error naming it
    /// (`comb`, `chord_tolerance`, `accuracy`) otherwise.
    pub fn check(&self) -> Result<(), Error> {
        let svg = self.format == OutputFormat::Svg;
        if self.comb && !svg {
            return Err(Error::input("comb", "only SVG output has a curvature comb"));
        }
        if self.chord_tolerance.is_some() && svg {
            return Err(Error::input(
                "chord_tolerance",
                "SVG output is fitted to the curve, not sampled (give --accuracy)",
            ));
        }
        if self.accuracy.is_some() && !svg {
            return Err(Error::input(
                "accuracy",
                "only SVG output is fitted; the sampled formats (JSON, CSV, OBJ, DXF) take \
                 --chord-tolerance",
            ));
        }
        Ok(())
    }

    /// The sampling of the export with `samples` uniform samples.
    pub fn sampling(&self, samples: usize) -> Sampling {
        Sampling {
            samples,
            chord_tolerance: self.chord_tolerance,
            accuracy: self.accuracy.unwrap_or(FIT_ACCURACY),
        }
    }
}

/// Renders `solution` as `export` says, with `samples` uniform samples (the problem's): JSON,
/// CSV, OBJ and DXF from the output model ([`Output`](crate::Output)) sampled uniformly or to the chord
/// tolerance; SVG fitted to the curve itself (a spatial curve's plan view; a plane spline
/// span by span through its pins), its comb with `samples` teeth.
///
/// # Errors
///
/// An input error for an option the format does not take ([`Export::check`]), for a chord
/// tolerance that is not positive or needs too many vertices (`chord_tolerance`) and for a
/// fit accuracy out of range (`accuracy`); [`Error::Output`] for a result with non-finite
/// numbers, which is refused rather than written.
///
/// `examples/march-spiral.toml` (R1 of docs/mathematics.md §9, marched) as JSON with 11
/// samples, read back: energy 4.5, the last sample at the tabulated end point.
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use lath_io::{render, Export, Output, OutputFormat};
/// let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
/// let solution = lath_io::read(&examples.join("march-spiral.toml"))?.solve()?;
/// let json = render(&solution, &Export::new(OutputFormat::Json), 11)?;
/// let Output::Plane(out) = Output::from_json(std::str::from_utf8(&json)?)? else { panic!() };
/// assert_eq!((out.s.len(), out.s[10]), (11, 1.0));
/// assert!((out.energy - 4.5).abs() < 1e-10);
/// let end = out.point[10];
/// assert!((end[0] - 0.5639404407930605).abs() < 1e-10);
/// assert!((end[1] - 0.6183675279793057).abs() < 1e-10);
/// let csv = Export::new(OutputFormat::Csv).with_comb(true); // a comb is SVG's alone
/// let err = render(&solution, &csv, 11).unwrap_err();
/// assert_eq!(err.to_string(), "comb: only SVG output has a curvature comb");
/// # Ok(())
/// # }
/// ```
pub fn render(solution: &Solution, export: &Export, samples: usize) -> Result<Vec<u8>, Error> {
    let header = Header::of(solution);
    match &solution.curve {
        Curve::Plane(c) => render_plane(&header, c, export, samples),
        Curve::Space(c) => render_space(&header, c, export, samples),
    }
}

/// [`render`] of the plane curve `curve` with the rest of its solution, `header` (a curve of
/// any type: the unit tests draw exact ones).
pub(crate) fn render_plane<C: PlaneCurve>(
    header: &Header<'_>,
    curve: &C,
    export: &Export,
    samples: usize,
) -> Result<Vec<u8>, Error> {
    export.check()?;
    let sampling = export.sampling(samples);
    let svg = export.format == OutputFormat::Svg;
    let s = if svg {
        Sampling::uniform(samples).plane_positions(curve)?
    } else {
        sampling.plane_positions(curve)?
    };
    let output = match header.pin_s {
        Some(pin_s) => PlaneOutput::at(header, curve, &with_pins(&s, pin_s, curve.length())),
        None => PlaneOutput::at(header, curve, &s),
    };
    finite(output.is_finite())?;
    let text = match export.format {
        OutputFormat::Json => output.to_json(),
        OutputFormat::Csv => output.to_csv(),
        OutputFormat::Obj => output.to_obj(),
        OutputFormat::Dxf => {
            let points: Vec<[f64; 3]> = output.point.iter().map(|p| [p[0], p[1], 0.0]).collect();
            cad::to_dxf(&points)
        }
        OutputFormat::Svg => {
            let options = svg_options(export, &sampling, samples);
            match header.pin_s {
                Some(pin_s) => to_svg_through(curve, pin_s, &options)?,
                None => to_svg(curve, &options)?,
            }
        }
    };
    Ok(text.into_bytes())
}

/// [`render`] of the spatial curve `curve` with the rest of its solution, `header`.
pub(crate) fn render_space<C: SpaceCurve>(
    header: &Header<'_>,
    curve: &C,
    export: &Export,
    samples: usize,
) -> Result<Vec<u8>, Error> {
    export.check()?;
    let sampling = export.sampling(samples);
    let sampled = if export.format == OutputFormat::Svg {
        Sampling::uniform(samples)
    } else {
        sampling
    };
    let s = sampled.positions(curve.length(), |s| curve.eval(s).point.to_array())?;
    let output = SpaceOutput::at(header, curve, &s);
    finite(output.is_finite())?;
    let text = match export.format {
        OutputFormat::Json => output.to_json(),
        OutputFormat::Csv => output.to_csv(),
        OutputFormat::Obj => cad::to_obj(&output.energy_kind, output.length, &output.point),
        OutputFormat::Dxf => cad::to_dxf(&output.point),
        OutputFormat::Svg => to_svg_space(curve, &svg_options(export, &sampling, samples))?,
    };
    Ok(text.into_bytes())
}

/// The SVG options of `export`: its comb with `samples` teeth, its fit accuracy.
fn svg_options(export: &Export, sampling: &Sampling, samples: usize) -> SvgOptions {
    SvgOptions {
        comb: export.comb,
        comb_teeth: samples,
        accuracy: sampling.accuracy,
        ..SvgOptions::default()
    }
}

/// A result with non-finite numbers is refused rather than written.
fn finite(is_finite: bool) -> Result<(), Error> {
    if is_finite {
        Ok(())
    } else {
        Err(Error::Output(
            "the result has non-finite numbers; nothing written".into(),
        ))
    }
}
