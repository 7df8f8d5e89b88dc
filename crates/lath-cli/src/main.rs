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
//! Every command goes through one door: the problem file is read by `lath_io::read_as` (any
//! kind and dimension; TOML or JSON), solved by `lath::solve` (the method chosen by the
//! problem: spectral collocation for boundary value problems, the finite elements of
//! `lath::space::fem` for a spatial one with `[solver] method = "fem"`, integration for a
//! march, a spline for `pins`), and rendered by `lath_io::render` (files) or
//! `lath_io::plot::figure` (plots) from the one `lath::Solution`. `lath solve` takes boundary
//! value problems and pins, `lath march` start data; `lath batch` and `lath plot` take any.
//! A spline's outputs pass through its pins (samples at every `pin_s`, a CSV `pin` column, a
//! plane SVG fitted span by span with the pins drawn). The JSON `method` is `solve`, `march`
//! or `fem`; the finite elements' result adds `max_stretch_error`, and as `error_estimate`
//! their Richardson estimate (a second solve on half the spans). The notes say how a curve
//! was found (plane start, continuation in the torque or the end data) and which gauges were
//! fixed.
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
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};
use lath_io::{Export, Kind, OutputFormat};

mod batch;
mod plot;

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
    remove_temporary_files_on_signals();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Solve(args) => run(&args, Kind::Solve),
        Command::March(args) => run(&args, Kind::March),
        Command::Batch(args) => batch::batch(&args),
        Command::Figures(args) => figures(&args),
        Command::Plot(args) => plot::plot(&args),
    };
    if INTERRUPTED.load(std::sync::atomic::Ordering::SeqCst) {
        // The signal's thread is ending the process with the signal's status; a write refused
        // meanwhile is no error to report.
        loop {
            std::thread::park();
        }
    }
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

/// A core error for `file`: input errors are bad input, the rest computational failures
/// (named by the method as the JSON names it: `solve`, `march` or `fem`).
fn core_error(file: &Path, e: lath::Error, method: Option<lath::Method>) -> anyhow::Error {
    match failure(e, method) {
        Failure::Input(why) => bad(file, why),
        Failure::Numerical(why) => anyhow::anyhow!("{}: {why}", file.display()),
    }
}

/// Why a solve failed, as one message: bad input, or the computation.
enum Failure {
    /// `key: reason`.
    Input(String),
    /// `solve failed: ...`.
    Numerical(String),
}

/// The message of a failed solve by `method` (`None` where it could not be chosen).
fn failure(e: lath::Error, method: Option<lath::Method>) -> Failure {
    match e {
        lath::Error::Input { key, reason } => Failure::Input(format!("{key}: {reason}")),
        other => {
            let name = method.map_or("solve", |m| lath_io::Method::from(m).name());
            Failure::Numerical(format!("{name} failed: {other}"))
        }
    }
}

/// Reads the problem in `file` (of kind `kind`) and solves it: the one way from a file to a
/// solution of `lath solve` and `lath march`.
fn solve_file(file: &Path, kind: Kind) -> anyhow::Result<(lath_io::Input, lath::Solution)> {
    let input = lath_io::read_as(file, kind).map_err(|e| read_error(file, e))?;
    solve_input(file, input)
}

/// Solves a problem read from `file`: its failures named as [`core_error`] says.
fn solve_input(
    file: &Path,
    input: lath_io::Input,
) -> anyhow::Result<(lath_io::Input, lath::Solution)> {
    let method = input.method().ok();
    let solution = input.solve().map_err(|e| core_error(file, e, method))?;
    Ok((input, solution))
}

/// The export the options ask for in `format`: bad input naming an option the format does
/// not take.
fn export(
    format: OutputFormat,
    comb: bool,
    chord_tolerance: Option<f64>,
    accuracy: Option<f64>,
) -> anyhow::Result<Export> {
    let export = Export::new(format)
        .with_comb(comb)
        .with_chord_tolerance(chord_tolerance)
        .with_accuracy(accuracy);
    export.check().map_err(option_error)?;
    Ok(export)
}

/// An error of an export option (`key` `comb`, `chord_tolerance` or `accuracy`): bad input
/// naming its flag, `--chord-tolerance: reason`.
fn option_error(e: lath_io::Error) -> anyhow::Error {
    match e {
        lath_io::Error::Input { key, reason } => {
            anyhow::Error::new(BadInput(format!("{}: {reason}", flag(&key))))
        }
        other => anyhow::Error::new(other),
    }
}

/// The command-line flag of an export option's key: `--chord-tolerance` for
/// `chord_tolerance`.
fn flag(key: &str) -> String {
    format!("--{}", key.replace('_', "-"))
}

fn output_format(args: &RunArgs) -> anyhow::Result<OutputFormat> {
    Ok(match (args.format, &args.output) {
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
    })
}

/// A rendering error for `file`: an export option's value at fault is bad input naming it.
fn render_error(file: &Path, e: lath_io::Error) -> anyhow::Error {
    match e {
        e @ lath_io::Error::Input { .. } => option_error(e),
        other => anyhow::Error::new(other)
            .context(format!("{}: cannot render the result", file.display())),
    }
}

/// `lath solve` and `lath march`: one problem through the door, rendered as asked.
fn run(args: &RunArgs, kind: Kind) -> anyhow::Result<ExitCode> {
    let export = export(
        output_format(args)?,
        args.comb,
        args.chord_tolerance,
        args.accuracy,
    )?;
    let file = &args.file;
    let (input, solution) = solve_file(file, kind)?;
    let bytes =
        lath_io::render(&solution, &export, input.samples).map_err(|e| render_error(file, e))?;
    emit(args.output.as_deref(), &bytes)?;
    Ok(ExitCode::SUCCESS)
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

/// A signal came ([`remove_temporary_files_on_signals`]): the process is ending.
static INTERRUPTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// On SIGINT or SIGTERM: the temporary files of the writes under way removed (their targets
/// left as they were; a rename under way is finished first), then the exit status of a process
/// ended by the signal, 128 + its number (130, 143). Without the handler (it could not be set
/// up) a signal ends the process as before.
fn remove_temporary_files_on_signals() {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGINT, SIGTERM};
        let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
            return;
        };
        // (if the thread cannot start, `signals` is dropped and the defaults are back)
        let _ = std::thread::Builder::new()
            .name("signals".into())
            .spawn(move || {
                if let Some(signal) = signals.forever().next() {
                    INTERRUPTED.store(true, std::sync::atomic::Ordering::SeqCst);
                    lath_io::remove_temporary_files();
                    std::process::exit(128 + signal);
                }
            });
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
