//! Output formats and atomic file writes.

use std::io::Write;
use std::path::Path;
use std::str::FromStr;

use lath::fem::FemSolution;
use lath::space::{SpaceCurve, SpaceProblem, SpaceSolution};
use lath::{PlaneCurve, Solution};

use crate::output::{Method, Output, SpaceOutput};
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
}

impl OutputFormat {
    /// The format for a file name: `.json`, `.csv` or `.svg` (any case), else `None`.
    pub fn from_path(path: &Path) -> Option<Self> {
        path.extension()?.to_str()?.parse().ok()
    }
}

impl FromStr for OutputFormat {
    type Err = Error;
    /// `json`, `csv` or `svg` (any case).
    fn from_str(s: &str) -> Result<Self, Error> {
        match s.to_ascii_lowercase().as_str() {
            "json" => Ok(OutputFormat::Json),
            "csv" => Ok(OutputFormat::Csv),
            "svg" => Ok(OutputFormat::Svg),
            _ => Err(Error::input(
                "format",
                format!("unknown output format `{s}`: expected json, csv or svg"),
            )),
        }
    }
}

/// Renders a solution in `format`, with `samples` samples (JSON, CSV; and the teeth of the
/// SVG's curvature comb when `comb` is set).
///
/// Refuses a result with non-finite numbers rather than write it.
pub fn render<C: PlaneCurve>(
    solution: &Solution<C>,
    method: Method,
    samples: usize,
    format: OutputFormat,
    comb: bool,
) -> Result<String, Error> {
    let output = Output::new(solution, method, samples);
    if !output.is_finite() {
        return Err(Error::Output(
            "the result has non-finite numbers; nothing written".into(),
        ));
    }
    match format {
        OutputFormat::Json => Ok(output.to_json()),
        OutputFormat::Csv => Ok(output.to_csv()),
        OutputFormat::Svg => to_svg(
            &solution.curve,
            &SvgOptions {
                comb,
                comb_teeth: samples,
                ..SvgOptions::default()
            },
        ),
    }
}

/// Renders a spatial solution in `format`, as [`render`] does: [`SpaceOutput`] as JSON or
/// CSV, or the plan view as SVG ([`to_svg_space`]).
///
/// Refuses a result with non-finite numbers rather than write it.
pub fn render_space<C: SpaceCurve>(
    solution: &SpaceSolution<C>,
    method: Method,
    samples: usize,
    format: OutputFormat,
    comb: bool,
) -> Result<String, Error> {
    render_space_output(
        &SpaceOutput::new(solution, method, samples),
        &solution.curve,
        samples,
        format,
        comb,
    )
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
    render_space_output(
        &SpaceOutput::from_fem(solution, problem, samples),
        &solution.curve,
        samples,
        format,
        comb,
    )
}

fn render_space_output<C: SpaceCurve>(
    output: &SpaceOutput,
    curve: &C,
    samples: usize,
    format: OutputFormat,
    comb: bool,
) -> Result<String, Error> {
    if !output.is_finite() {
        return Err(Error::Output(
            "the result has non-finite numbers; nothing written".into(),
        ));
    }
    match format {
        OutputFormat::Json => Ok(output.to_json()),
        OutputFormat::Csv => Ok(output.to_csv()),
        OutputFormat::Svg => to_svg_space(
            curve,
            &SvgOptions {
                comb,
                comb_teeth: samples,
                ..SvgOptions::default()
            },
        ),
    }
}

/// Writes `contents` to `path` atomically: into a temporary file in the same directory,
/// which is then renamed over `path`. On any error the temporary file is removed and `path`
/// is left as it was.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), Error> {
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
    let mut tmp = builder.tempfile_in(dir).map_err(|e| Error::io(path, e))?;
    tmp.write_all(contents).map_err(|e| Error::io(path, e))?;
    tmp.as_file().sync_all().map_err(|e| Error::io(path, e))?;
    // On failure the PersistError owns the temporary file, which is removed when dropped.
    tmp.persist(path).map_err(|e| Error::io(path, e.error))?;
    Ok(())
}

/// Writes `contents` to standard output.
pub fn write_stdout(contents: &[u8]) -> Result<(), Error> {
    let mut out = std::io::stdout().lock();
    out.write_all(contents)
        .and_then(|()| out.flush())
        .map_err(|e| Error::io("-", e))
}
