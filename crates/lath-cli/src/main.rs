//! `lath`: curves of minimal higher-order strain energy from the command line.
//!
//! ```text
//! lath solve FILE [--format FMT] [-o OUT] [--comb] [--accuracy ACC] [--chord-tolerance TOL]
//! lath march FILE [--format FMT] [-o OUT] [--comb] [--accuracy ACC] [--chord-tolerance TOL]
//! lath batch FILE.jsonl [-o OUT] [--out-dir DIR [--format FMT] [--comb] [--accuracy ACC]
//!            [--chord-tolerance TOL]]                         one JSON problem per line
//! lath figures --out DIR [--format svg|png]                   the paper's figures, recomputed
//! lath plot FILE [-o OUT.svg|OUT.png] [--comb]                a figure of a result
//! ```
//!
//! `solve` solves a boundary value problem, `march` marches from start data. Formats (`FMT`):
//! JSON (the contract for other tools), CSV, SVG (cubic Beziers fitted to within `ACC * L` of
//! the curve, `--accuracy` default 1e-4; a spatial curve's plan view), Wavefront OBJ and
//! AutoCAD R12 DXF (the curve as a polyline, z = 0 for a plane curve). The sampled formats
//! (JSON, CSV, OBJ, DXF) take the problem file's `samples` uniformly in arc length; with
//! `--chord-tolerance TOL` (relative to the length) the samples are refined by bisection until
//! the curve's midpoint on every chord is within `TOL * L` of it (at least `samples` vertices,
//! at most 100000: more is bad input). SVG takes no chord tolerance, the sampled formats no
//! accuracy, only SVG a comb: such an option is bad input naming it.
//!
//! `lath batch` prints one JSON result per line (to `-o OUT`, which may not name a curve
//! format); with `--out-dir DIR` it also writes each line's curve to `DIR/line-N.FMT` (N the
//! line number, `--format` default `json`).
//!
//! A problem with `pins` (`lath solve`, `lath batch`, `lath plot`) is a spline through them
//! (`lath::plane::spline`; `lath_io::pins`): its outputs pass through the pins (samples at every
//! `pin_s`, a CSV `pin` column, the SVG fitted span by span with the pins drawn).
//!
//! `lath march` takes plane (2-vector) or spatial (3-vector) problems; a spatial curve's SVG
//! is its plan view. `lath solve` takes plane problems (the spectral solver, `lath::plane::bvp::solve`)
//! and spatial ones (3-vectors; the torque as `[load] torque`): by default the spatial spectral
//! solver (`lath::space::bvp`, `tolerance` as in the plane), whose result is the 3D march's
//! output with `method = "solve"`; with `[solver] method = "fem"` B-spline finite elements
//! (`lath::space::fem`; `degree` 3, 4 or 5, default 3; `elements`, default 32), whose result has
//! `method = "fem"`, `max_stretch_error`, and as `error_estimate` the solver's Richardson
//! estimate of the position error (a second solve on half the spans). Both say in the notes how
//! they found the curve (plane start, continuation in the torque or the end data) and which
//! gauges they fixed.
//!
//! `lath figures` computes the paper's Figs. 1 and 3-8 (`lath_io::figures`) and writes them to
//! `DIR` (created if missing) as `fig1.svg`, `fig3.svg` ... `fig8.svg` (or `.png`), each file
//! atomically; a progress bar is drawn on standard error only when it is a terminal.
//!
//! `lath plot` draws a result (a JSON output of `lath solve`/`lath march`, plane or 3D) or a
//! problem file (solved or marched first, as `lath batch` decides; a spline's pins are
//! marked on the curve and at their arc lengths in the profiles): the curve (3D: plan,
//! elevation and isometric views), with `--comb` its curvature comb, and the profiles of
//! kappa, kappa', tau (3D) and the moment against arc length (`lath_io::plot`). SVG by default
//! and on standard output without `-o`; PNG for `-o *.png`.
//!
//! Exit status: 0 success; 1 the computation failed (no curve is printed) or an output could
//! not be written, or in a batch any line failed; 2 bad input, with one line
//! `lath: <file>: <key>: <reason>` on standard error.
#![forbid(unsafe_code)]

use std::fmt;
use std::io::IsTerminal;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};
use lath::space::fem::FemSolution;
use lath_io::{
    AnyMarch, AnyPins, AnySolve, Method, Output, OutputFormat, ProblemInput, Sampling, SpaceMethod,
    SpaceOutput, SpaceSolveInput,
};
use rayon::prelude::*;

#[derive(Parser)]
#[command(
    name = "lath",
    version,
    about = "Curves of minimal higher-order strain energy (the deformed Euler spiral)",
    long_about = "Curves of minimal higher-order strain energy (the deformed Euler spiral and \
                  its relatives), plane or spatial.\n\nExit status: 0 success; 1 the computation or writing \
                  failed (in a batch: any line failed); 2 bad input."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Solve a two-point boundary value problem ([start] and [end]): plane or spatial
    /// (spectral by default; [solver] method = "fem" for finite elements in 3D).
    Solve(RunArgs),
    /// March the equilibrium equations from complete start data ([start] and [load]), in the
    /// plane (2-vectors) or in space (3-vectors).
    March(RunArgs),
    /// Solve or march one JSON problem per line; one JSON result per line, in order.
    Batch(BatchArgs),
    /// Recompute the paper's figures (Figs. 1, 3-8) and write them to a directory as
    /// fig1.svg, fig3.svg ... fig8.svg.
    Figures(FiguresArgs),
    /// Draw a result or a problem's solution: the curve (3D: plan, elevation, isometric) and
    /// its kappa, kappa', tau and moment against arc length, as SVG or PNG.
    Plot(PlotArgs),
}

#[derive(Args)]
struct FiguresArgs {
    /// The directory to write the figures to (created if missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Image format.
    #[arg(long, value_enum, default_value_t = ImageFormat::Svg)]
    format: ImageFormat,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ImageFormat {
    Svg,
    Png,
}

#[derive(Args)]
struct PlotArgs {
    /// A JSON result of `lath solve`/`lath march` (plane or 3D), or a problem file (.toml or
    /// .json; solved or marched first); - for JSON on standard input.
    file: PathBuf,
    /// Write to this file (atomically): *.svg or *.png; without it (or -), SVG on standard
    /// output.
    #[arg(short, long, value_name = "OUT")]
    output: Option<PathBuf>,
    /// Draw the curvature comb on the curve views.
    #[arg(long)]
    comb: bool,
}

#[derive(Args)]
struct RunArgs {
    /// The problem file: .toml or .json, or - for JSON on standard input.
    file: PathBuf,
    /// Output format [default: by the extension of -o, else json].
    #[arg(long, value_enum)]
    format: Option<Format>,
    /// Write to this file (atomically; - for standard output); its extension (.json, .csv,
    /// .svg, .obj, .dxf) chooses the format unless --format is given.
    #[arg(short, long, value_name = "OUT")]
    output: Option<PathBuf>,
    /// Draw a curvature comb (SVG only).
    #[arg(long)]
    comb: bool,
    /// Adaptive sampling (JSON, CSV, OBJ, DXF): bisect the samples until the curve's midpoint
    /// on every chord is within TOL times the length of it (at most 100000 vertices).
    #[arg(long, value_name = "TOL", allow_negative_numbers = true, value_parser = chord_tolerance)]
    chord_tolerance: Option<f64>,
    /// SVG only: fit the cubic Beziers to within ACC times the length of the curve [default:
    /// 1e-4].
    #[arg(long, value_name = "ACC", allow_negative_numbers = true, value_parser = accuracy)]
    accuracy: Option<f64>,
}

/// A relative accuracy of the SVG's Bezier fit (`lath_io::check_accuracy`).
fn accuracy(s: &str) -> Result<f64, String> {
    let v: f64 = s.trim().parse().map_err(|e| format!("{e}"))?;
    lath_io::check_accuracy(v).map_err(|e| match e {
        lath_io::Error::Input { reason, .. } => reason,
        other => other.to_string(),
    })?;
    Ok(v)
}

/// A chord tolerance: a positive finite number.
fn chord_tolerance(s: &str) -> Result<f64, String> {
    let v: f64 = s.trim().parse().map_err(|e| format!("{e}"))?;
    lath_io::check_chord_tolerance(v)
        .map_err(|_| String::from("must be a positive finite number"))?;
    Ok(v)
}

#[derive(Args)]
struct BatchArgs {
    /// JSON lines: one problem object per line (a line with `load` is a march problem), or -
    /// for standard input. Blank lines are skipped but counted.
    file: PathBuf,
    /// Write the JSON lines of the results to this file (atomically; - for standard output).
    #[arg(short, long, value_name = "OUT")]
    output: Option<PathBuf>,
    /// Also write each curve to its own file in DIR (created if missing): `line-N.EXT` for the
    /// problem on line N, in --format.
    #[arg(long, value_name = "DIR")]
    out_dir: Option<PathBuf>,
    /// The format of the files in --out-dir.
    #[arg(long, value_enum, default_value_t = Format::Json, requires = "out_dir")]
    format: Format,
    /// Draw a curvature comb (SVG files in --out-dir only).
    #[arg(long, requires = "out_dir")]
    comb: bool,
    /// Adaptive sampling of the files in --out-dir (JSON, CSV, OBJ, DXF), as for `lath solve`.
    #[arg(long, value_name = "TOL", allow_negative_numbers = true, value_parser = chord_tolerance,
          requires = "out_dir")]
    chord_tolerance: Option<f64>,
    /// The accuracy of the Bezier fit of the SVG files in --out-dir, as for `lath solve`.
    #[arg(long, value_name = "ACC", allow_negative_numbers = true, value_parser = accuracy,
          requires = "out_dir")]
    accuracy: Option<f64>,
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    Json,
    Csv,
    Svg,
    Obj,
    Dxf,
}

impl From<Format> for OutputFormat {
    fn from(f: Format) -> Self {
        match f {
            Format::Json => OutputFormat::Json,
            Format::Csv => OutputFormat::Csv,
            Format::Svg => OutputFormat::Svg,
            Format::Obj => OutputFormat::Obj,
            Format::Dxf => OutputFormat::Dxf,
        }
    }
}

/// Bad input: exit status 2.
#[derive(Debug)]
struct BadInput(String);

impl fmt::Display for BadInput {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// Messages go on one line.
fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn bad(file: &Path, what: impl fmt::Display) -> anyhow::Error {
    anyhow::Error::new(BadInput(format!("{}: {what}", file.display())))
}

fn main() -> ExitCode {
    std::panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        eprintln!(
            "lath: internal error: {}{at} (this is a bug)",
            one_line(&msg)
        );
    }));
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Solve(args) => run(&args, Method::Solve),
        Command::March(args) => run(&args, Method::March),
        Command::Batch(args) => batch(&args),
        Command::Figures(args) => figures(&args),
        Command::Plot(args) => plot(&args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("lath: {}", one_line(&format!("{e:#}")));
            if e.downcast_ref::<BadInput>().is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}

/// A `lath-io` error while reading `file`: bad input unless it is not about the content.
fn read_error(file: &Path, e: lath_io::Error) -> anyhow::Error {
    match e {
        lath_io::Error::Io { source, .. } => bad(file, format_args!("cannot read: {source}")),
        other => bad(file, other),
    }
}

/// A core error for `file`: input errors are bad input, the rest computational failures.
fn core_error(file: &Path, method: Method, e: lath::Error) -> anyhow::Error {
    match e {
        lath::Error::Input { key, reason } => bad(file, format_args!("{key}: {reason}")),
        other => anyhow::anyhow!("{}: {} failed: {other}", file.display(), method.name()),
    }
}

fn output_format(args: &RunArgs) -> anyhow::Result<OutputFormat> {
    let format: OutputFormat = match (args.format, &args.output) {
        (Some(f), _) => f.into(),
        (None, Some(out)) if out.as_os_str() == "-" => OutputFormat::Json,
        (None, Some(out)) => OutputFormat::from_path(out).ok_or_else(|| {
            bad(
                out,
                "cannot tell the output format from the extension: name it *.json, *.csv, \
                 *.svg, *.obj or *.dxf, or give --format",
            )
        })?,
        (None, None) => OutputFormat::Json,
    };
    check_export_options(format, args.comb, args.chord_tolerance, args.accuracy)?;
    Ok(format)
}

/// The options of an export that only some formats take: bad input naming the option.
fn check_export_options(
    format: OutputFormat,
    comb: bool,
    chord_tolerance: Option<f64>,
    accuracy: Option<f64>,
) -> anyhow::Result<()> {
    if comb && format != OutputFormat::Svg {
        return Err(anyhow::Error::new(BadInput(
            "--comb: only SVG output has a curvature comb".into(),
        )));
    }
    if chord_tolerance.is_some() && format == OutputFormat::Svg {
        return Err(anyhow::Error::new(BadInput(
            "--chord-tolerance: SVG output is fitted to the curve, not sampled (give --accuracy)"
                .into(),
        )));
    }
    if accuracy.is_some() && format != OutputFormat::Svg {
        return Err(anyhow::Error::new(BadInput(
            "--accuracy: only SVG output is fitted; the sampled formats (JSON, CSV, OBJ, DXF) \
             take --chord-tolerance"
                .into(),
        )));
    }
    Ok(())
}

/// The sampling of an export.
fn export_sampling(
    samples: usize,
    chord_tolerance: Option<f64>,
    accuracy: Option<f64>,
) -> Sampling {
    Sampling::uniform(samples)
        .with_chord_tolerance(chord_tolerance)
        .with_accuracy(accuracy.unwrap_or(lath_io::FIT_ACCURACY))
}

/// A rendering error for `file`: a chord tolerance that needs too many vertices is bad input.
fn render_error(file: &Path, e: lath_io::Error) -> anyhow::Error {
    match e {
        lath_io::Error::Input { key, reason } if key == "chord_tolerance" => {
            anyhow::Error::new(BadInput(format!("--chord-tolerance: {reason}")))
        }
        lath_io::Error::Input { key, reason } if key == "accuracy" => {
            anyhow::Error::new(BadInput(format!("--accuracy: {reason}")))
        }
        other => anyhow::Error::new(other)
            .context(format!("{}: cannot render the result", file.display())),
    }
}

fn run(args: &RunArgs, method: Method) -> anyhow::Result<ExitCode> {
    let format = output_format(args)?;
    let file = &args.file;
    let sampling = |samples| export_sampling(samples, args.chord_tolerance, args.accuracy);
    let text = match method {
        Method::Solve | Method::Fem => {
            let format_in =
                lath_io::InputFormat::from_path(file).map_err(|e| read_error(file, e))?;
            let text = lath_io::read_text(file).map_err(|e| read_error(file, e))?;
            if let Some(input) = lath_io::parse_any_pins(&text, format_in) {
                let text = match input.map_err(|e| read_error(file, e))? {
                    AnyPins::Space(input) => {
                        let sol = lath::space::spline::solve(&input.problem, &input.params())
                            .map_err(|e| core_error(file, Method::Solve, e))?;
                        lath_io::space_pins::render(
                            &sol,
                            &sampling(input.samples),
                            format,
                            args.comb,
                        )
                    }
                    AnyPins::Plane(input) => {
                        let sol = lath::plane::spline::solve(&input.problem, &input.params())
                            .map_err(|e| core_error(file, Method::Solve, e))?;
                        lath_io::pins::render(&sol, &sampling(input.samples), format, args.comb)
                    }
                }
                .map_err(|e| render_error(file, e))?;
                emit(args.output.as_deref(), text.as_bytes())?;
                return Ok(ExitCode::SUCCESS);
            }
            match lath_io::parse_any_solve(&text, format_in).map_err(|e| read_error(file, e))? {
                AnySolve::Plane(input) => {
                    let sol = lath::plane::bvp::solve(&input.problem, &input.params())
                        .map_err(|e| core_error(file, Method::Solve, e))?;
                    let sampling = sampling(input.samples);
                    lath_io::render_sampled(&sol, Method::Solve, &sampling, format, args.comb)
                }
                AnySolve::Space(input) if input.method == SpaceMethod::Spectral => {
                    let sol = lath::space::bvp::solve(&input.problem, &input.spectral_params())
                        .map_err(|e| core_error(file, Method::Solve, e))?;
                    let sampling = sampling(input.samples);
                    lath_io::render_space_sampled(&sol, Method::Solve, &sampling, format, args.comb)
                }
                AnySolve::Space(input) => {
                    let sol = solve_space(&input).map_err(|e| core_error(file, Method::Fem, e))?;
                    let sampling = sampling(input.samples);
                    lath_io::render_fem_sampled(&sol, &input.problem, &sampling, format, args.comb)
                }
            }
        }
        Method::March => match lath_io::read_any_march(file).map_err(|e| read_error(file, e))? {
            AnyMarch::Plane(input) => {
                let sol = lath::plane::march::march(&input.problem, &input.params())
                    .map_err(|e| core_error(file, method, e))?;
                lath_io::render_sampled(&sol, method, &sampling(input.samples), format, args.comb)
            }
            AnyMarch::Space(input) => {
                let sol = lath::space::march::march(&input.problem, &input.params())
                    .map_err(|e| core_error(file, method, e))?;
                let sampling = sampling(input.samples);
                lath_io::render_space_sampled(&sol, method, &sampling, format, args.comb)
            }
        },
    }
    .map_err(|e| render_error(file, e))?;
    emit(args.output.as_deref(), text.as_bytes())?;
    Ok(ExitCode::SUCCESS)
}

/// Solves a spatial boundary value problem by finite elements (`lath::space::fem`).
fn solve_space(input: &SpaceSolveInput) -> Result<FemSolution, lath::Error> {
    lath::space::fem::solve(&input.problem, &input.params())
}

/// Writes to `out` atomically, or to standard output (no `out`, or `-`).
fn emit(out: Option<&Path>, bytes: &[u8]) -> anyhow::Result<()> {
    match out.filter(|p| p.as_os_str() != "-") {
        Some(path) => {
            lath_io::write_atomic(path, bytes).map_err(|e| anyhow::anyhow!("cannot write: {e}"))
        }
        None => lath_io::write_stdout(bytes).map_err(|e| anyhow::anyhow!("cannot write: {e}")),
    }
}

/// The file export of a batch (`--out-dir`): each curve in `format`, sampled as `sampling`
/// says (its `samples` are each line's own).
struct Export {
    format: OutputFormat,
    comb: bool,
    chord_tolerance: Option<f64>,
    accuracy: Option<f64>,
}

/// The result of one line of a batch (see [`batch_line`]).
type LineResult = Result<(Vec<u8>, Option<String>), String>;

/// One line of a batch: the compact JSON result (without its newline) and, with an export, the
/// curve rendered in its format; or the error message. A plane spline is solved in the buffers
/// of `ws` (the thread's, lent from line to line; the result does not depend on them).
fn batch_line(
    line: &str,
    export: Option<&Export>,
    buf: Vec<u8>,
    ws: &mut lath::plane::spline::Workspace,
) -> LineResult {
    let compute = || -> LineResult {
        let failed = |method: Method, e: lath::Error| match e {
            lath::Error::Input { key, reason } => format!("{key}: {reason}"),
            other => format!("{} failed: {other}", method.name()),
        };
        let rendered = |r: Result<String, lath_io::Error>| match r {
            Err(lath_io::Error::Input { key, reason }) => {
                Err(format!("--{}: {reason}", key.replace('_', "-")))
            }
            Err(e) => Err(format!("cannot render the result: {e}")),
            Ok(text) => Ok(text),
        };
        let sampling =
            |samples| export.map(|x| (x, export_sampling(samples, x.chord_tolerance, x.accuracy)));
        // a spline problem (pins), from one reading of the text; any other through `parse_any`
        let pins = lath_io::parse_any_pins(line, lath_io::InputFormat::Json);
        let (json, finite, file) = if let Some(input) = pins {
            match input.map_err(|e| e.to_string())? {
                AnyPins::Space(input) => {
                    let sol = lath::space::spline::solve(&input.problem, &input.params())
                        .map_err(|e| failed(Method::Solve, e))?;
                    let output = lath_io::space_pins::output(&sol, None, input.samples);
                    let file = sampling(input.samples).map(|(x, sampling)| {
                        lath_io::space_pins::render(&sol, &sampling, x.format, x.comb)
                    });
                    (
                        json_line(buf, |b| output.write_json_line(b)),
                        output.is_finite(),
                        file,
                    )
                }
                AnyPins::Plane(input) => {
                    let sol = lath::plane::spline::solve_with(&input.problem, &input.params(), ws)
                        .map_err(|e| failed(Method::Solve, e))?;
                    let output = lath_io::pins::output(&sol, None, input.samples);
                    let file = sampling(input.samples).map(|(x, sampling)| {
                        lath_io::pins::render(&sol, &sampling, x.format, x.comb)
                    });
                    (
                        json_line(buf, |b| output.write_json_line(b)),
                        output.is_finite(),
                        file,
                    )
                }
            }
        } else {
            let input =
                lath_io::parse_any(line, lath_io::InputFormat::Json).map_err(|e| e.to_string())?;
            match input {
                ProblemInput::Solve(i) => {
                    let sol = lath::plane::bvp::solve(&i.problem, &i.params())
                        .map_err(|e| failed(Method::Solve, e))?;
                    let output = Output::new(&sol, Method::Solve, i.samples);
                    let file = sampling(i.samples).map(|(x, sampling)| {
                        lath_io::render_sampled(&sol, Method::Solve, &sampling, x.format, x.comb)
                    });
                    (
                        json_line(buf, |b| output.write_json_line(b)),
                        output.is_finite(),
                        file,
                    )
                }
                ProblemInput::March(i) => {
                    let sol = lath::plane::march::march(&i.problem, &i.params())
                        .map_err(|e| failed(Method::March, e))?;
                    let output = Output::new(&sol, Method::March, i.samples);
                    let file = sampling(i.samples).map(|(x, sampling)| {
                        lath_io::render_sampled(&sol, Method::March, &sampling, x.format, x.comb)
                    });
                    (
                        json_line(buf, |b| output.write_json_line(b)),
                        output.is_finite(),
                        file,
                    )
                }
                ProblemInput::SpaceSolve(i) => {
                    if i.method == SpaceMethod::Spectral {
                        let sol = lath::space::bvp::solve(&i.problem, &i.spectral_params())
                            .map_err(|e| failed(Method::Solve, e))?;
                        let output = SpaceOutput::new(&sol, Method::Solve, i.samples);
                        let file = sampling(i.samples).map(|(x, sampling)| {
                            lath_io::render_space_sampled(
                                &sol,
                                Method::Solve,
                                &sampling,
                                x.format,
                                x.comb,
                            )
                        });
                        (
                            json_line(buf, |b| output.write_json_line(b)),
                            output.is_finite(),
                            file,
                        )
                    } else {
                        let sol = solve_space(&i).map_err(|e| failed(Method::Fem, e))?;
                        let output = SpaceOutput::from_fem(&sol, &i.problem, i.samples);
                        let file = sampling(i.samples).map(|(x, sampling)| {
                            lath_io::render_fem_sampled(
                                &sol, &i.problem, &sampling, x.format, x.comb,
                            )
                        });
                        (
                            json_line(buf, |b| output.write_json_line(b)),
                            output.is_finite(),
                            file,
                        )
                    }
                }
                ProblemInput::SpaceMarch(i) => {
                    let sol = lath::space::march::march(&i.problem, &i.params())
                        .map_err(|e| failed(Method::March, e))?;
                    let output = SpaceOutput::new(&sol, Method::March, i.samples);
                    let file = sampling(i.samples).map(|(x, sampling)| {
                        lath_io::render_space_sampled(
                            &sol,
                            Method::March,
                            &sampling,
                            x.format,
                            x.comb,
                        )
                    });
                    (
                        json_line(buf, |b| output.write_json_line(b)),
                        output.is_finite(),
                        file,
                    )
                }
            }
        };
        if !finite {
            return Err("the result has non-finite numbers".into());
        }
        Ok((json, file.map(rendered).transpose()?))
    };
    catch_unwind(AssertUnwindSafe(compute)).unwrap_or_else(|_| {
        // (a panic may have left the buffers half written: fresh ones for the next line)
        *ws = lath::plane::spline::Workspace::new();
        Err("internal error (this is a bug)".into())
    })
}

/// The extension of a format's files.
fn extension(format: OutputFormat) -> &'static str {
    match format {
        OutputFormat::Json => "json",
        OutputFormat::Csv => "csv",
        OutputFormat::Svg => "svg",
        OutputFormat::Obj => "obj",
        OutputFormat::Dxf => "dxf",
    }
}

fn batch(args: &BatchArgs) -> anyhow::Result<ExitCode> {
    let file = &args.file;
    // The JSON lines go to -o; a curve file format there would be misread.
    if let Some(out) = args.output.as_deref() {
        if let Some(f) = OutputFormat::from_path(out).filter(|f| *f != OutputFormat::Json) {
            return Err(bad(
                out,
                format_args!(
                    "-o: a batch writes JSON lines (one result per line), not {}; for one {} \
                     file per curve give --out-dir DIR --format {}",
                    extension(f).to_uppercase(),
                    extension(f).to_uppercase(),
                    extension(f)
                ),
            ));
        }
    }
    let export = match &args.out_dir {
        Some(dir) => {
            let format = args.format.into();
            check_export_options(format, args.comb, args.chord_tolerance, args.accuracy)?;
            std::fs::create_dir_all(dir)
                .map_err(|e| bad(dir, format_args!("cannot create the directory: {e}")))?;
            Some(Export {
                format,
                comb: args.comb,
                chord_tolerance: args.chord_tolerance,
                accuracy: args.accuracy,
            })
        }
        None => None,
    };
    let text = lath_io::read_text(file).map_err(|e| read_error(file, e))?;
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| (i + 1, l))
        .collect();
    // A progress bar on standard error when it is a terminal; nothing otherwise.
    let progress = progress_bar(lines.len());
    let mut sink = Sink::open(args.output.as_deref(), args.out_dir.is_some());
    let mut failed = 0;
    // The lines in chunks, each solved in parallel and written in order before the next, so
    // that the results stream out (no batch-sized buffers) with the order of the input.
    let chunk = BATCH_CHUNK * rayon::current_num_threads();
    // The JSON buffers of the last chunk, for the next.
    let mut spare: Vec<Vec<u8>> = Vec::new();
    for part in lines.chunks(chunk) {
        spare.resize_with(part.len(), Vec::new);
        let results: Vec<LineResult> = part
            .par_iter()
            .zip(std::mem::take(&mut spare))
            .map_init(lath::plane::spline::Workspace::new, |ws, ((_, l), buf)| {
                let r = batch_line(l, export.as_ref(), buf, ws);
                progress.inc(1);
                r
            })
            .collect();
        for ((n, _), r) in part.iter().zip(results) {
            match r {
                Ok((mut json, curve)) => {
                    json.push(b'\n');
                    sink.write(&json);
                    spare.push(json);
                    if let (Some(dir), Some(x), Some(curve)) = (&args.out_dir, &export, curve) {
                        let path = dir.join(format!("line-{n}.{}", extension(x.format)));
                        lath_io::write_atomic(&path, curve.as_bytes())
                            .map_err(|e| anyhow::anyhow!("cannot write: {e}"))?;
                    }
                }
                Err(e) => {
                    failed += 1;
                    // `line` first, as documented (serde_json's maps would sort the keys).
                    let error =
                        serde_json::to_string(&one_line(&e)).expect("a string always serialises");
                    sink.write(format!("{{\"line\":{n},\"error\":{error}}}\n").as_bytes());
                }
            }
        }
    }
    progress.finish_and_clear();
    sink.finish()?;
    if failed > 0 {
        eprintln!(
            "lath: {}: {failed} of {} problems failed",
            file.display(),
            lines.len()
        );
        Ok(ExitCode::from(1))
    } else {
        Ok(ExitCode::SUCCESS)
    }
}

/// Lines of a batch per chunk and thread: enough to keep the threads busy between the writes.
const BATCH_CHUNK: usize = 64;

/// The compact JSON of a result, written by `write` into `buf` (emptied first: a buffer of
/// an earlier line, so that its memory serves again).
fn json_line(mut buf: Vec<u8>, write: impl FnOnce(&mut Vec<u8>)) -> Vec<u8> {
    buf.clear();
    write(&mut buf);
    buf
}

/// Where the JSON lines of a batch go, in order, as they are computed. A failure to write is
/// kept and reported by [`Sink::finish`], after every line is done (as when the lines were
/// written all at once at the end): the curve files of `--out-dir` are written all the same,
/// and the output file is left as it was.
enum Sink {
    /// `-o FILE`: a temporary file beside it, renamed over it by `finish`.
    File(lath_io::AtomicFile),
    /// Standard output, streamed.
    Stdout(std::io::BufWriter<std::io::StdoutLock<'static>>),
    /// Standard output with `--out-dir`: held until every curve file is written, so that a
    /// failed one leaves nothing printed.
    Held(Vec<u8>),
    /// A write failed: the lines go nowhere and `finish` reports the error.
    Failed(anyhow::Error),
}

impl Sink {
    fn open(out: Option<&Path>, hold: bool) -> Sink {
        match out.filter(|p| p.as_os_str() != "-") {
            Some(path) => match lath_io::AtomicFile::create(path) {
                Ok(file) => Sink::File(file),
                Err(e) => Sink::Failed(anyhow::anyhow!("cannot write: {e}")),
            },
            None if hold => Sink::Held(Vec::new()),
            None => Sink::Stdout(std::io::BufWriter::with_capacity(
                1 << 16,
                std::io::stdout().lock(),
            )),
        }
    }

    fn write(&mut self, bytes: &[u8]) {
        use std::io::Write;
        let result = match self {
            Sink::File(file) => file.write_all(bytes),
            Sink::Stdout(out) => out.write_all(bytes).map_err(|e| lath_io::Error::Io {
                path: "-".into(),
                source: e,
            }),
            Sink::Held(held) => {
                held.extend_from_slice(bytes);
                Ok(())
            }
            Sink::Failed(_) => Ok(()),
        };
        if let Err(e) = result {
            *self = Sink::Failed(anyhow::anyhow!("cannot write: {e}"));
        }
    }

    fn finish(self) -> anyhow::Result<()> {
        use std::io::Write;
        match self {
            Sink::File(file) => file
                .commit()
                .map_err(|e| anyhow::anyhow!("cannot write: {e}")),
            Sink::Stdout(mut out) => out.flush().map_err(|e| {
                anyhow::anyhow!(
                    "cannot write: {}",
                    lath_io::Error::Io {
                        path: "-".into(),
                        source: e
                    }
                )
            }),
            Sink::Held(held) => emit(None, &held),
            Sink::Failed(e) => Err(e),
        }
    }
}

/// The progress bar of a long run: drawn on standard error when it is a terminal, else hidden.
fn progress_bar(len: usize) -> indicatif::ProgressBar {
    if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(len as u64)
    } else {
        indicatif::ProgressBar::hidden()
    }
}

fn figures(args: &FiguresArgs) -> anyhow::Result<ExitCode> {
    let dir = &args.out;
    std::fs::create_dir_all(dir)
        .map_err(|e| bad(dir, format_args!("cannot create the directory: {e}")))?;
    let (png, ext) = match args.format {
        ImageFormat::Svg => (false, "svg"),
        ImageFormat::Png => (true, "png"),
    };
    let names = lath_io::figures::NAMES;
    let progress = progress_bar(names.len());
    // the figure in hand beside the bar
    if let Ok(style) = indicatif::ProgressStyle::with_template("{wide_bar} {pos}/{len} {msg}") {
        progress.set_style(style);
    }
    for name in names {
        progress.set_message(name);
        let result = lath_io::figures::build(name)
            .and_then(|figure| lath_io::figures::render(name, &figure, png));
        let bytes = match result {
            Ok(b) => b,
            Err(e) => {
                progress.finish_and_clear();
                return Err(anyhow::anyhow!("figures: {e}"));
            }
        };
        let path = dir.join(format!("{name}.{ext}"));
        if let Err(e) = lath_io::write_atomic(&path, &bytes) {
            progress.finish_and_clear();
            return Err(anyhow::anyhow!("cannot write: {e}"));
        }
        progress.inc(1);
    }
    progress.finish_and_clear();
    Ok(ExitCode::SUCCESS)
}

/// An image format of `lath plot`.
#[derive(Clone, Copy, PartialEq, Eq)]
enum PlotFormat {
    Svg,
    Png,
}

fn plot(args: &PlotArgs) -> anyhow::Result<ExitCode> {
    use lath_io::plot::{curve_figure, space_figure, PlotOptions};
    use lath_io::AnyOutput;

    let format =
        match args.output.as_deref().filter(|p| p.as_os_str() != "-") {
            None => PlotFormat::Svg,
            Some(out) => {
                let ext = out
                    .extension()
                    .and_then(|e| e.to_str())
                    .map(str::to_ascii_lowercase);
                match ext.as_deref() {
                    Some("svg") => PlotFormat::Svg,
                    Some("png") => PlotFormat::Png,
                    _ => return Err(bad(
                        out,
                        "cannot tell the image format from the extension: name it *.svg or *.png",
                    )),
                }
            }
        };
    let file = &args.file;
    let text = lath_io::read_text(file).map_err(|e| read_error(file, e))?;
    let input_format = lath_io::InputFormat::from_path(file).map_err(|e| read_error(file, e))?;
    // A result from a file: its faults are bad input. A computed one: they are failures.
    let (output, from_file) =
        if input_format == lath_io::InputFormat::Json && lath_io::looks_like_output(&text) {
            let output = lath_io::parse_output(&text).map_err(|e| read_error(file, e))?;
            if !output.is_finite() {
                return Err(bad(
                    file,
                    "the result has non-finite numbers (null): nothing to plot",
                ));
            }
            (output, true)
        } else if let Some(input) = lath_io::parse_pins(&text, input_format) {
            let input = input.map_err(|e| read_error(file, e))?;
            let sol = lath::plane::spline::solve(&input.problem, &input.params())
                .map_err(|e| core_error(file, Method::Solve, e))?;
            let output = lath_io::pins::output(&sol, None, input.samples);
            if !output.is_finite() {
                anyhow::bail!("{}: the result has non-finite numbers", file.display());
            }
            (AnyOutput::Plane(output), false)
        } else {
            let input = lath_io::parse_any(&text, input_format).map_err(|e| read_error(file, e))?;
            (compute(file, input)?, false)
        };
    let options = PlotOptions::default().with_comb(args.comb);
    let figure = match &output {
        AnyOutput::Plane(o) => curve_figure(o, options),
        AnyOutput::Space(o) => space_figure(o, options),
    };
    let drawn = figure.and_then(|f| match format {
        PlotFormat::Svg => f.to_svg().map(String::into_bytes),
        PlotFormat::Png => f.to_png(),
    });
    let bytes = match drawn {
        Ok(bytes) => bytes,
        Err(e) if from_file => return Err(bad(file, e)),
        Err(e) => anyhow::bail!("{}: cannot plot the result: {e}", file.display()),
    };
    emit(args.output.as_deref(), &bytes)?;
    Ok(ExitCode::SUCCESS)
}

/// Solves or marches a problem as `lath solve` or `lath march` would, with the problem's
/// samples; a result with non-finite numbers is a failure.
fn compute(file: &Path, input: ProblemInput) -> anyhow::Result<lath_io::AnyOutput> {
    use lath_io::AnyOutput;
    let output = match input {
        ProblemInput::Solve(i) => {
            let sol = lath::plane::bvp::solve(&i.problem, &i.params())
                .map_err(|e| core_error(file, Method::Solve, e))?;
            AnyOutput::Plane(Output::new(&sol, Method::Solve, i.samples))
        }
        ProblemInput::March(i) => {
            let sol = lath::plane::march::march(&i.problem, &i.params())
                .map_err(|e| core_error(file, Method::March, e))?;
            AnyOutput::Plane(Output::new(&sol, Method::March, i.samples))
        }
        ProblemInput::SpaceSolve(i) => {
            let sol = solve_space(&i).map_err(|e| core_error(file, Method::Fem, e))?;
            AnyOutput::Space(SpaceOutput::from_fem(&sol, &i.problem, i.samples))
        }
        ProblemInput::SpaceMarch(i) => {
            let sol = lath::space::march::march(&i.problem, &i.params())
                .map_err(|e| core_error(file, Method::March, e))?;
            AnyOutput::Space(SpaceOutput::new(&sol, Method::March, i.samples))
        }
    };
    if !output.is_finite() {
        anyhow::bail!(
            "{}: the result has non-finite numbers; nothing plotted",
            file.display()
        );
    }
    Ok(output)
}
