//! `lath batch`: one JSON problem a line through the door, in parallel, the results in order.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::process::ExitCode;

use lath_io::{Export, InputFormat, Kind, Output, OutputFormat};
use rayon::prelude::*;

use crate::{bad, emit, export, failure, flag, one_line, progress_bar, read_error, BatchArgs};

/// The result of one line of a batch (see [`line`]).
type LineResult = Result<(Vec<u8>, Option<Vec<u8>>), String>;

/// One line of a batch: the compact JSON result (without its newline, written into `buf`)
/// and, with an export, the curve rendered in its format; or the error message. The solve
/// runs in the buffers of `ws` (the thread's, lent from line to line; the result does not
/// depend on them).
fn line(
    text: &str,
    export: Option<&Export>,
    mut buf: Vec<u8>,
    ws: &mut lath::Workspace,
) -> LineResult {
    let compute = || -> LineResult {
        let input =
            lath_io::parse_as(text, InputFormat::Json, Kind::Any).map_err(|e| e.to_string())?;
        let method = input.method().ok();
        let solution = lath::solve_with(&input.problem, &input.params, ws).map_err(|e| {
            match failure(e, method) {
                crate::Failure::Input(why) | crate::Failure::Numerical(why) => why,
            }
        })?;
        let output = Output::new(&solution, input.samples);
        if !output.is_finite() {
            return Err("the result has non-finite numbers".into());
        }
        buf.clear();
        output.write_json_line(&mut buf);
        let file = export
            .map(|x| {
                lath_io::render(&solution, x, input.samples).map_err(|e| match e {
                    lath_io::Error::Input { key, reason } => format!("{}: {reason}", flag(&key)),
                    e => format!("cannot render the result: {e}"),
                })
            })
            .transpose()?;
        Ok((buf, file))
    };
    catch_unwind(AssertUnwindSafe(compute)).unwrap_or_else(|_| {
        // (a panic may have left the buffers half written: fresh ones for the next line)
        *ws = lath::Workspace::new();
        Err("internal error (this is a bug)".into())
    })
}

pub(crate) fn batch(args: &BatchArgs) -> anyhow::Result<ExitCode> {
    let file = &args.file;
    // The JSON lines go to -o; a curve file format there would be misread.
    if let Some(out) = args.output.as_deref() {
        if let Some(f) = OutputFormat::from_path(out).filter(|f| *f != OutputFormat::Json) {
            let (upper, ext) = (f.extension().to_uppercase(), f.extension());
            return Err(bad(
                out,
                format_args!(
                    "-o: a batch writes JSON lines (one result per line), not {upper}; for one \
                     {upper} file per curve give --out-dir DIR --format {ext}"
                ),
            ));
        }
    }
    let export = match &args.out_dir {
        Some(dir) => {
            let x = export(
                args.format.into(),
                args.comb,
                args.chord_tolerance,
                args.accuracy,
            )?;
            std::fs::create_dir_all(dir)
                .map_err(|e| bad(dir, format_args!("cannot create the directory: {e}")))?;
            Some(x)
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
    // The solvers' buffers, lent to each rayon job and returned when it ends: they keep their
    // size from line to line and chunk to chunk (rayon starts many more jobs than threads).
    let workspaces = Pool::default();
    for part in lines.chunks(chunk) {
        spare.resize_with(part.len(), Vec::new);
        let results: Vec<LineResult> = part
            .par_iter()
            .zip(std::mem::take(&mut spare))
            .map_init(
                || workspaces.lend(),
                |ws, ((_, l), buf)| {
                    let r = line(l, export.as_ref(), buf, ws.get());
                    progress.inc(1);
                    r
                },
            )
            .collect();
        for ((n, _), r) in part.iter().zip(results) {
            match r {
                Ok((mut json, curve)) => {
                    json.push(b'\n');
                    sink.write(&json);
                    spare.push(json);
                    if let (Some(dir), Some(x), Some(curve)) = (&args.out_dir, &export, curve) {
                        let path = dir.join(format!("line-{n}.{}", x.format.extension()));
                        lath_io::write_atomic(&path, &curve)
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

/// Workspaces for the rayon jobs of a batch: a job borrows one for its lines ([`Pool::lend`])
/// and gives it back when it ends, so that buffers grown for one line serve the next (the
/// results do not depend on them: see [`lath::Workspace`]).
#[derive(Default)]
struct Pool(std::sync::Mutex<Vec<lath::Workspace>>);

impl Pool {
    /// A workspace of the pool (a new one when all are lent), back in the pool on drop.
    fn lend(&self) -> Lent<'_> {
        let ws = self
            .0
            .lock()
            .ok()
            .and_then(|mut v| v.pop())
            .unwrap_or_default();
        Lent { pool: self, ws }
    }
}

/// A workspace lent by a [`Pool`].
struct Lent<'a> {
    pool: &'a Pool,
    ws: lath::Workspace,
}

impl Lent<'_> {
    fn get(&mut self) -> &mut lath::Workspace {
        &mut self.ws
    }
}

impl Drop for Lent<'_> {
    fn drop(&mut self) {
        if let Ok(mut pool) = self.pool.0.lock() {
            pool.push(std::mem::take(&mut self.ws));
        }
    }
}

/// Lines of a batch per chunk and thread: enough to keep the threads busy between the writes.
const BATCH_CHUNK: usize = 64;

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
