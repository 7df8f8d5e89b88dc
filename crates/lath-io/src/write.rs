//! Output formats and atomic file writes.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::str::FromStr;

use lath::space::fem::FemSolution;
use lath::space::{SpaceCurve, SpaceProblem, SpaceSolution};
use lath::{PlaneCurve, Solution};

use crate::cad::{to_dxf, to_obj};
use crate::output::{Method, Output, SpaceOutput};
use crate::sampling::Sampling;
use crate::svg::{to_svg, to_svg_space, SvgOptions};
use crate::Error;

/// An output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputFormat {
    /// [`Output::to_json`].
    Json,
    /// [`Output::to_csv`].
    Csv,
    /// [`to_svg`].
    Svg,
    /// [`to_obj`]: Wavefront OBJ, the curve as a polyline.
    Obj,
    /// [`to_dxf`]: AutoCAD R12 ASCII DXF, the curve as a 3D polyline.
    Dxf,
}

impl OutputFormat {
    /// The format for a file name: `.json`, `.csv`, `.svg`, `.obj` or `.dxf` (any case), else
    /// `None`.
    pub fn from_path(path: &Path) -> Option<Self> {
        path.extension()?.to_str()?.parse().ok()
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

/// Renders a solution in `format`, with `samples` samples (JSON, CSV, OBJ, DXF; and the
/// teeth of the SVG's curvature comb when `comb` is set).
///
/// Refuses a result with non-finite numbers rather than write it.
pub fn render<C: PlaneCurve>(
    solution: &Solution<C>,
    method: Method,
    samples: usize,
    format: OutputFormat,
    comb: bool,
) -> Result<String, Error> {
    render_sampled(solution, method, &Sampling::uniform(samples), format, comb)
}

/// Renders a solution in `format`, as [`render`] does, sampled as `sampling` says: uniformly,
/// or adaptively to a chord tolerance, for JSON, CSV, OBJ and DXF alike. The SVG's Beziers
/// are fitted to the curve itself, to `sampling.accuracy` times the length; its comb has
/// `sampling.samples` teeth.
///
/// Refuses a result with non-finite numbers rather than write it; an input error for
/// `chord_tolerance` if the tolerance is not positive or needs too many vertices, and for
/// `accuracy` if the SVG's fit accuracy is out of range.
pub fn render_sampled<C: PlaneCurve>(
    solution: &Solution<C>,
    method: Method,
    sampling: &Sampling,
    format: OutputFormat,
    comb: bool,
) -> Result<String, Error> {
    let output = if format == OutputFormat::Svg {
        Output::new(solution, method, sampling.samples)
    } else {
        let s = sampling.plane_positions(&solution.curve)?;
        Output::at(solution, method, &s)
    };
    finite(output.is_finite())?;
    let points = || -> Vec<[f64; 3]> { output.point.iter().map(|p| [p[0], p[1], 0.0]).collect() };
    match format {
        OutputFormat::Json => Ok(output.to_json()),
        OutputFormat::Csv => Ok(output.to_csv()),
        OutputFormat::Obj => Ok(to_obj(&output.energy_kind, output.length, &points())),
        OutputFormat::Dxf => Ok(to_dxf(&points())),
        OutputFormat::Svg => to_svg(
            &solution.curve,
            &SvgOptions {
                comb,
                comb_teeth: sampling.samples,
                accuracy: sampling.accuracy,
                ..SvgOptions::default()
            },
        ),
    }
}

/// Renders a spatial solution in `format`, as [`render`] does: [`SpaceOutput`] as JSON or
/// CSV, the polyline as OBJ or DXF, or the plan view as SVG ([`to_svg_space`]).
///
/// Refuses a result with non-finite numbers rather than write it.
pub fn render_space<C: SpaceCurve>(
    solution: &SpaceSolution<C>,
    method: Method,
    samples: usize,
    format: OutputFormat,
    comb: bool,
) -> Result<String, Error> {
    render_space_sampled(solution, method, &Sampling::uniform(samples), format, comb)
}

/// Renders a spatial solution in `format`, as [`render_space`] does, sampled as `sampling`
/// says (as in [`render_sampled`]).
pub fn render_space_sampled<C: SpaceCurve>(
    solution: &SpaceSolution<C>,
    method: Method,
    sampling: &Sampling,
    format: OutputFormat,
    comb: bool,
) -> Result<String, Error> {
    let output = if format == OutputFormat::Svg {
        SpaceOutput::new(solution, method, sampling.samples)
    } else {
        SpaceOutput::at(
            solution,
            method,
            &sampling.space_positions(&solution.curve)?,
        )
    };
    render_space_output(&output, &solution.curve, sampling, format, comb)
}

/// Renders a finite element solution of `problem` in `format`, as [`render_space`] does, with
/// [`SpaceOutput::from_fem`] for JSON and CSV.
///
/// Refuses a result with non-finite numbers rather than write it.
pub fn render_fem(
    solution: &FemSolution,
    problem: &SpaceProblem,
    samples: usize,
    format: OutputFormat,
    comb: bool,
) -> Result<String, Error> {
    render_fem_sampled(solution, problem, &Sampling::uniform(samples), format, comb)
}

/// Renders a finite element solution of `problem` in `format`, as [`render_fem`] does,
/// sampled as `sampling` says (as in [`render_sampled`]).
pub fn render_fem_sampled(
    solution: &FemSolution,
    problem: &SpaceProblem,
    sampling: &Sampling,
    format: OutputFormat,
    comb: bool,
) -> Result<String, Error> {
    let output = if format == OutputFormat::Svg {
        SpaceOutput::from_fem(solution, problem, sampling.samples)
    } else {
        let s = sampling.space_positions(&solution.curve)?;
        SpaceOutput::from_fem_at(solution, problem, &s)
    };
    render_space_output(&output, &solution.curve, sampling, format, comb)
}

fn render_space_output<C: SpaceCurve>(
    output: &SpaceOutput,
    curve: &C,
    sampling: &Sampling,
    format: OutputFormat,
    comb: bool,
) -> Result<String, Error> {
    finite(output.is_finite())?;
    match format {
        OutputFormat::Json => Ok(output.to_json()),
        OutputFormat::Csv => Ok(output.to_csv()),
        OutputFormat::Obj => Ok(to_obj(&output.energy_kind, output.length, &output.point)),
        OutputFormat::Dxf => Ok(to_dxf(&output.point)),
        OutputFormat::Svg => to_svg_space(
            curve,
            &SvgOptions {
                comb,
                comb_teeth: sampling.samples,
                accuracy: sampling.accuracy,
                ..SvgOptions::default()
            },
        ),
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

/// Writes `contents` to `path` atomically: into a temporary file in the same directory,
/// which is then renamed over `path`. On any error the temporary file is removed and `path`
/// is left as it was.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), Error> {
    let mut file = AtomicFile::create(path)?;
    file.write_all(contents)?;
    file.commit()
}

/// A file written atomically piece by piece ([`write_atomic`] in parts): a temporary file in
/// the target's directory, buffered, which [`AtomicFile::commit`] flushes, syncs and renames
/// over the target. Dropped without a commit (an error on the way), the temporary file is
/// removed and the target left as it was.
pub struct AtomicFile {
    path: PathBuf,
    file: BufWriter<tempfile::NamedTempFile>,
}

impl AtomicFile {
    /// A temporary file beside `path` (created now; `path` is not touched until the commit).
    pub fn create(path: &Path) -> Result<AtomicFile, Error> {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let mut builder = tempfile::Builder::new();
        builder.prefix(".lath-").suffix(".tmp");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            // As for a plain new file: read-write for all, less the umask.
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let tmp = builder.tempfile_in(dir).map_err(|e| Error::io(path, e))?;
        Ok(AtomicFile {
            path: path.to_path_buf(),
            file: BufWriter::with_capacity(1 << 16, tmp),
        })
    }

    /// Appends `bytes`.
    pub fn write_all(&mut self, bytes: &[u8]) -> Result<(), Error> {
        self.file
            .write_all(bytes)
            .map_err(|e| Error::io(&self.path, e))
    }

    /// Flushes and syncs the temporary file and renames it over the target.
    pub fn commit(self) -> Result<(), Error> {
        let path = self.path;
        let tmp = self
            .file
            .into_inner()
            .map_err(|e| Error::io(&path, e.into_error()))?;
        tmp.as_file().sync_all().map_err(|e| Error::io(&path, e))?;
        // On failure the PersistError owns the temporary file, which is removed when dropped.
        tmp.persist(&path).map_err(|e| Error::io(&path, e.error))?;
        Ok(())
    }
}

/// Writes `contents` to standard output.
pub fn write_stdout(contents: &[u8]) -> Result<(), Error> {
    let mut out = std::io::stdout().lock();
    out.write_all(contents)
        .and_then(|()| out.flush())
        .map_err(|e| Error::io("-", e))
}
