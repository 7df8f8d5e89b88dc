//! Problem reading and solving (issue #18 §4): the bytes as UTF-8 text, read by
//! `lath_io::parse_as` as TOML and as JSON for each `Kind` (and, for text of several lines,
//! each line as a `lath batch` line), and every problem that reads solved by `lath::solve_with`
//! and rendered to JSON.
//!
//! What it asserts (a failure is a crash, as is any panic):
//! - every error, `lath_io::Error` or `lath::Error`, displays as one line;
//! - a returned solution is converged, its sampled output (`lath_io::Output`) is finite, and it
//!   renders to JSON (`lath_io::render`) with no `NaN` or `inf` in it.
//!
//! The work is bounded so that one run stays fast: problems of more than `MAX_PINS` pins,
//! `MAX_SAMPLES` samples or `MAX_ELEMENTS` finite elements are read but not solved (the
//! readers' own limits are far larger, by design).
#![no_main]

use lath_io::{Export, Input, InputFormat, Kind, Output, OutputFormat};
use libfuzzer_sys::fuzz_target;

/// The most pins of a spline solved here.
const MAX_PINS: usize = 200;
/// The most output samples rendered here.
const MAX_SAMPLES: usize = 10_000;
/// The most finite elements solved here.
const MAX_ELEMENTS: usize = 128;
/// The most lines of a text read as batch lines.
const MAX_LINES: usize = 8;

fn one_line(what: &str, message: &str, text: &str) {
    assert!(
        !message.contains('\n') && !message.contains('\r'),
        "{what} of more than one line: {message:?}\ninput: {text:?}"
    );
}

/// Whether the problem is small enough to solve here.
fn bounded(input: &Input) -> bool {
    if input.samples > MAX_SAMPLES {
        return false;
    }
    match &input.problem {
        lath::Problem::Spline(p) => p.pins.len() <= MAX_PINS,
        lath::Problem::SpaceSpline(p) => p.pins.len() <= MAX_PINS,
        lath::Problem::Space(_) => input.params.elements <= MAX_ELEMENTS,
        _ => true,
    }
}

fn solve(input: &Input, text: &str, workspace: &mut lath::Workspace) {
    if let Err(e) = input.method() {
        one_line("a lath::Error (method)", &e.to_string(), text);
    }
    match lath::solve_with(&input.problem, &input.params, workspace) {
        Err(e) => one_line("a lath::Error", &e.to_string(), text),
        Ok(solution) => {
            assert!(
                solution.report.converged,
                "a solution that did not converge: {:?}\ninput: {text:?}",
                solution.report
            );
            let output = Output::new(&solution, input.samples);
            assert!(
                output.is_finite(),
                "non-finite output of a converged solution\ninput: {text:?}"
            );
            let json = lath_io::render(&solution, &Export::new(OutputFormat::Json), input.samples)
                .unwrap_or_else(|e| {
                    panic!("a converged solution does not render to JSON: {e}\ninput: {text:?}")
                });
            let json = String::from_utf8(json).expect("JSON is UTF-8");
            assert!(
                !json.contains("NaN") && !json.contains("inf"),
                "non-finite number in the JSON\ninput: {text:?}"
            );
            let mut line = Vec::new();
            output.write_json_line(&mut line);
            assert!(!line.contains(&b'\n'), "a JSON line of several lines");
        }
    }
}

/// Reads `text` as `format` for every kind, and solves each distinct problem that reads.
fn read_solve(text: &str, format: InputFormat, workspace: &mut lath::Workspace) {
    let mut seen: Vec<Input> = Vec::new();
    for kind in [Kind::Any, Kind::Solve, Kind::March] {
        match lath_io::parse_as(text, format, kind) {
            Err(e) => one_line("a lath_io::Error", &e.to_string(), text),
            Ok(input) => {
                assert!(input.samples >= 2, "fewer than 2 samples read");
                if bounded(&input) && !seen.contains(&input) {
                    solve(&input, text, workspace);
                    seen.push(input);
                }
            }
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut workspace = lath::Workspace::new();
    read_solve(text, InputFormat::Toml, &mut workspace);
    read_solve(text, InputFormat::Json, &mut workspace);
    // Several lines: each a line of `lath batch` (JSON, its kind decided by the line), in one
    // workspace lent from line to line as the batch does.
    if text.lines().nth(1).is_some() {
        for line in text
            .lines()
            .filter(|l| !l.trim().is_empty())
            .take(MAX_LINES)
        {
            match lath_io::parse_as(line, InputFormat::Json, Kind::Any) {
                Err(e) => one_line("a lath_io::Error (batch line)", &e.to_string(), line),
                Ok(input) if bounded(&input) => solve(&input, line, &mut workspace),
                Ok(_) => {}
            }
        }
    }
});
