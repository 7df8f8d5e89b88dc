//! Every shipped example and every fixture through every door: `lath solve`/`lath march`, a
//! line of `lath batch` (with and without `--out-dir` files), `lath plot` (of the problem and
//! of the solve's JSON result), and the library's own way (`lath_io::read`, `lath::solve`,
//! `lath_io::render`, `lath_io::plot::figure`). They must agree on the method, and byte for
//! byte on the JSON, every export format and the figure: one problem type, one solution type,
//! one way to render.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use lath_io::{Export, Output, OutputFormat};

/// `lath args` with `stdin`: exit code, standard output (bytes), standard error.
fn lath(args: &[&std::ffi::OsStr], stdin: &str) -> (i32, Vec<u8>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_lath"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the lath binary runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        out.stdout,
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// `lath args` that must succeed: its standard output.
fn ok(args: &[&std::ffi::OsStr], stdin: &str) -> Vec<u8> {
    let (code, out, err) = lath(args, stdin);
    assert_eq!(code, 0, "lath {args:?}: {err}");
    assert_eq!(err, "", "lath {args:?}");
    out
}

/// A problem and where it came from.
struct Case {
    /// The file to give the commands (a `.json` written for a batch line).
    path: PathBuf,
    /// The problem as one compact JSON line.
    line: String,
}

/// The problem files of `examples/` and `tests/fixtures/`, and every good line of the
/// example batches (each written to a file of its own in `scratch`).
fn cases(scratch: &Path) -> Vec<Case> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<PathBuf> = Vec::new();
    for dir in [root.join("../../examples"), root.join("tests/fixtures")] {
        for entry in std::fs::read_dir(&dir).unwrap() {
            files.push(entry.unwrap().path());
        }
    }
    files.sort();
    let mut cases = Vec::new();
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        match path.extension().and_then(|e| e.to_str()) {
            Some("toml") => {
                let value: serde_json::Value = toml::from_str(&text).unwrap();
                let line = serde_json::to_string(&value).unwrap();
                cases.push(Case { path, line });
            }
            Some("json") => {
                let value: serde_json::Value = serde_json::from_str(&text).unwrap();
                let line = serde_json::to_string(&value).unwrap();
                cases.push(Case { path, line });
            }
            Some("jsonl") => {
                let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
                for (n, line) in text.lines().enumerate() {
                    // the good lines (a batch example shows bad ones too)
                    let good = lath_io::parse(line, lath_io::InputFormat::Json)
                        .is_ok_and(|input| input.solve().is_ok());
                    if line.trim().is_empty() || !good {
                        continue;
                    }
                    let path = scratch.join(format!("{stem}-line-{}.json", n + 1));
                    std::fs::write(&path, line).unwrap();
                    cases.push(Case {
                        path,
                        line: line.to_owned(),
                    });
                }
            }
            _ => panic!("{}: not a problem file", path.display()),
        }
    }
    cases
}

/// `text` without the whitespace outside its strings (pretty JSON as a compact line).
fn compact(text: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(text.len());
    let mut in_string = false;
    let mut escaped = false;
    for &b in text {
        if in_string {
            out.push(b);
            if escaped {
                escaped = false;
            } else if b == b'\\' {
                escaped = true;
            } else if b == b'"' {
                in_string = false;
            }
        } else if b == b'"' {
            in_string = true;
            out.push(b);
        } else if !b.is_ascii_whitespace() {
            out.push(b);
        }
    }
    out
}

const FORMATS: [OutputFormat; 4] = [
    OutputFormat::Csv,
    OutputFormat::Svg,
    OutputFormat::Obj,
    OutputFormat::Dxf,
];

#[test]
fn every_example_and_fixture_through_every_door_is_the_same_curve() {
    let scratch = tempfile::tempdir().unwrap();
    let cases = cases(scratch.path());
    // the examples (10 problem files, 2 batches) and the fixtures
    assert!(cases.len() >= 25, "{} cases", cases.len());
    let mut methods = std::collections::BTreeSet::new();
    for (k, case) in cases.iter().enumerate() {
        let name = case.path.display().to_string();
        let file = case.path.as_os_str();
        // the library's way
        let input = lath_io::read(&case.path).unwrap_or_else(|e| panic!("{name}: {e}"));
        let method = input.method().unwrap();
        let solution = input.solve().unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(solution.report.converged, "{name}");
        assert_eq!(solution.method, method, "{name}");
        let json = Output::new(&solution, input.samples).to_json();
        // the method is the one the problem asks for
        let value: serde_json::Value = serde_json::from_str(&json).unwrap();
        let expected = match &input.problem {
            lath::Problem::March(_) | lath::Problem::SpaceMarch(_) => "march",
            lath::Problem::Space(_) if case.line.contains("\"fem\"") => "fem",
            _ => "solve",
        };
        assert_eq!(value["method"], expected, "{name}");
        methods.insert(format!("{:?} {:?}", input.problem.dimension(), method));

        // lath solve / lath march
        let command = if expected == "march" {
            "march"
        } else {
            "solve"
        };
        let printed = ok(&[command.as_ref(), file], "");
        assert_eq!(
            String::from_utf8_lossy(&printed),
            json,
            "{name}: lath {command} and the library"
        );
        // a batch line: the compact form of the same JSON
        let line = ok(
            &["batch".as_ref(), "-".as_ref()],
            &format!("{}\n", case.line),
        );
        let mut expected_line = compact(&printed);
        expected_line.push(b'\n');
        assert_eq!(
            String::from_utf8_lossy(&line),
            String::from_utf8_lossy(&expected_line),
            "{name}: lath batch and lath {command}"
        );
        // every export format: lath solve --format, lath batch --out-dir and lath_io::render
        for format in FORMATS {
            let ext = format.extension();
            let rendered = lath_io::render(&solution, &Export::new(format), input.samples)
                .unwrap_or_else(|e| panic!("{name} {ext}: {e}"));
            let printed = ok(
                &[command.as_ref(), file, "--format".as_ref(), ext.as_ref()],
                "",
            );
            assert!(printed == rendered, "{name}: lath {command} --format {ext}");
            let dir = scratch.path().join(format!("out-{k}-{ext}"));
            ok(
                &[
                    "batch".as_ref(),
                    "-".as_ref(),
                    "--out-dir".as_ref(),
                    dir.as_os_str(),
                    "--format".as_ref(),
                    ext.as_ref(),
                ],
                &format!("{}\n", case.line),
            );
            let written = std::fs::read(dir.join(format!("line-1.{ext}"))).unwrap();
            assert!(
                written == rendered,
                "{name}: lath batch --out-dir --format {ext}"
            );
        }
        // the figure: of the problem, of the solve's JSON result and the library's
        let plotted = ok(&["plot".as_ref(), file], "");
        let result = scratch.path().join(format!("result-{k}.json"));
        std::fs::write(&result, &printed).unwrap();
        let replotted = ok(&["plot".as_ref(), result.as_os_str()], "");
        assert!(
            plotted == replotted,
            "{name}: lath plot of the problem and of its result"
        );
        let output = Output::new(&solution, input.samples);
        let options = lath_io::plot::PlotOptions::default();
        let figure = lath_io::plot::figure(&output, options).unwrap();
        assert!(
            plotted == figure.to_svg().unwrap().into_bytes(),
            "{name}: lath plot and the library's figure"
        );
    }
    // every kind of problem was there: plane and space, spectral, march, spline and fem
    for m in [
        "Plane Spectral",
        "Plane March",
        "Plane Spline",
        "Space Spectral",
        "Space March",
        "Space Spline",
        "Space Fem",
    ] {
        assert!(methods.contains(m), "no {m} case: {methods:?}");
    }
}
