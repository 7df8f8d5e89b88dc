//! Integration tests: the `lath` binary on problem files.
//!
//! Tests marked "needs lath::plane::march" or "needs lath::plane::bvp" exercise the core's integrator or
//! boundary value solver; all others only need the core's input checks.

use std::ffi::OsStr;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use serde_json::Value;
#[path = "../../lath/tests/glyph/mod.rs"]
mod glyph;
use glyph::GLYPH;

// ---------------------------------------------------------------------------------------------
// Helpers.

const R1_END: [f64; 2] = [0.5639404407930605, 0.6183675279793057];

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

fn run_with<I, S>(args: I, stdin: Option<&str>) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_lath"));
    cmd.args(args)
        // A backtrace must not show even when asked for.
        .env("RUST_BACKTRACE", "full")
        .stdin(if stdin.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let mut child = cmd.spawn().expect("the lath binary runs");
    if let Some(input) = stdin {
        child
            .stdin
            .take()
            .unwrap()
            .write_all(input.as_bytes())
            .unwrap();
    }
    let out = child.wait_with_output().unwrap();
    Run {
        code: out
            .status
            .code()
            .expect("lath exits, not killed by a signal"),
        stdout: String::from_utf8(out.stdout).unwrap(),
        stderr: String::from_utf8(out.stderr).unwrap(),
    }
}

fn run<I, S>(args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    run_with(args, None)
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn json(text: &str) -> Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("not JSON ({e}): {text}"))
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn last_point(out: &Value) -> [f64; 2] {
    let p = out["point"].as_array().unwrap().last().unwrap();
    [f(&p[0]), f(&p[1])]
}

#[track_caller]
fn assert_clean_stderr(r: &Run) {
    assert!(
        !r.stderr.contains("panicked") && !r.stderr.contains("backtrace"),
        "{}",
        r.stderr
    );
}

/// Checks exit code 2, one line `lath: <file>: <prefix>...` on stderr and no curve on stdout.
#[track_caller]
fn assert_bad_input(r: &Run, file: &str, prefix: &str) {
    assert_eq!(r.code, 2, "stderr: {}", r.stderr);
    assert_eq!(r.stdout, "", "no curve on stdout");
    assert_eq!(r.stderr.lines().count(), 1, "one line: {:?}", r.stderr);
    let want = format!("lath: {file}: {prefix}");
    assert!(
        r.stderr.starts_with(&want),
        "expected {want:?}, got {:?}",
        r.stderr
    );
    assert_clean_stderr(r);
}

// ---------------------------------------------------------------------------------------------
// Bad input: exit 2, one line naming the key, nothing written.

/// (subcommand, extension, file contents, what the message says after the file name).
const BAD: &[(&str, &str, &str, &str)] = &[
    // Non-finite numbers.
    ("solve", "toml", "length = nan\n", "length: "),
    ("solve", "toml", "length = inf\n", "length: "),
    (
        "solve",
        "toml",
        "length = 1\nstiffness = nan\n",
        "stiffness: ",
    ),
    (
        "solve",
        "toml",
        "length = 1\n[start]\npoint = [0, -inf]\n",
        "start.point.y: ",
    ),
    (
        "solve",
        "toml",
        "length = 1\n[end]\nangle = nan\n",
        "end.angle: ",
    ),
    (
        "solve",
        "toml",
        "length = 1\n[end]\ncurvature_rate = inf\n",
        "end.curvature_rate: ",
    ),
    (
        "march",
        "toml",
        "length = 1\n[load]\nmoment = nan\n",
        "load.moment: ",
    ),
    (
        "march",
        "toml",
        "length = 1\n[start]\ncurvature = -inf\n",
        "start.curvature: ",
    ),
    ("solve", "json", r#"{"length": 1e999}"#, "line 1, column "),
    // Zero or negative length or stiffness (checked by lath itself).
    ("solve", "toml", "length = 0\n", "length: "),
    ("solve", "json", r#"{"length": -1}"#, "length: "),
    ("march", "toml", "length = -2\n", "length: "),
    (
        "solve",
        "toml",
        "length = 1\nstiffness = 0\n",
        "stiffness: ",
    ),
    (
        "march",
        "json",
        r#"{"length": 1, "stiffness": -1}"#,
        "stiffness: ",
    ),
    // End points farther apart than the length.
    (
        "solve",
        "toml",
        "length = 1\n[start]\npoint = [0, 0]\n[end]\npoint = [1.5, 0]\n",
        "end.point: ",
    ),
    // Over-determined ends.
    (
        "solve",
        "toml",
        "length = 1\n[end]\nangle = 1\nmoment = 1\n",
        "end.moment: ",
    ),
    (
        "solve",
        "toml",
        "length = 1\norder = 1\n[start]\nangle = 0\ncurvature = 1\ncurvature_rate = 0\n\
         moment = 1\n",
        "start.moment: ",
    ),
    (
        "solve",
        "toml",
        "length = 1\n[start]\npoint = [0, 0]\nangle = 0\ncurvature = 1\ncurvature_rate = 0\n",
        "start: over-determined",
    ),
    (
        "solve",
        "toml",
        "length = 1\n[start]\npoint = [0, 0]\nforce = [1, 0]\n",
        "start.force: ",
    ),
    // 3-vectors and other wrong shapes.
    (
        "solve",
        "toml",
        "length = 1\n[start]\npoint = [0, 0, 0]\n",
        "start.tangent: the orientation is undetermined",
    ),
    (
        "solve",
        "toml",
        "length = 1\n[start]\nangle = 0\n[end]\ncurvature = [0, 0, 1]\n",
        "start.angle: `angle` is a plane key and this is a 3D problem (see `end.curvature`)",
    ),
    // 3D march problems: mixed dimensions, plane keys, zero tangent, checks of the core.
    (
        "march",
        "json",
        r#"{"length": 1, "start": {"point": [0, 0]}, "load": {"force": [0, 0, 1]}}"#,
        "load.force: mixed dimensions",
    ),
    (
        "march",
        "toml",
        "length = 1\n[start]\npoint = [0, 0, 0]\ntangent = [1, 0]\n",
        "start.tangent: mixed dimensions",
    ),
    (
        "march",
        "toml",
        "length = 1\n[start]\ncurvature = [0, 1, 0]\n[load]\nmoment = [0, 0]\n",
        "load.moment: ",
    ),
    (
        "march",
        "toml",
        "length = 1\n[start]\ntangent = [0, 0, 0]\n",
        "start.tangent: must be nonzero",
    ),
    (
        "march",
        "toml",
        "length = 1\n[start]\npoint = [0, 0, 0]\nangle = 0.5\n",
        "start.angle: `angle` is a plane key",
    ),
    (
        "march",
        "toml",
        "length = 1\n[start]\ntangent = [1, 0, 0]\ncurvature = 0.5\n",
        "start.curvature: ",
    ),
    (
        "march",
        "toml",
        "length = 1\n[start]\nangle = 0\n[load]\ntorque = 0\n",
        "load.torque: `torque` is a 3D key",
    ),
    (
        "march",
        "toml",
        "length = 1\n[start]\ntangent = [1, 0, 0]\ncurvature = [0.1, 1, 0]\n",
        "start.curvature: must be perpendicular to the tangent",
    ),
    (
        "march",
        "toml",
        "length = 1\n[start]\ntangent = [0, 1, 0]\ncurvature_rate = [0, 1, 1]\n",
        "start.curvature_rate: must be perpendicular to the tangent",
    ),
    (
        "march",
        "toml",
        "length = 1\norder = 2\n[start]\ntangent = [0, 0, 1]\n\
         curvature_derivatives = [[1, 0, 0], [0, 1, 1e-3]]\n",
        "start.curvature_derivatives[1]: must be perpendicular to the tangent",
    ),
    (
        "march",
        "toml",
        "length = 1\n[start]\ntangent = [1, 0, 0]\nframe = [2, 0, 0]\n",
        "start.frame: ",
    ),
    (
        "march",
        "toml",
        "length = 1\n[start]\ntangent = [1, 0, 0]\n[load]\nmoment = [1, 0, 0]\n\
         torque = 0.5\n",
        "load.torque: ",
    ),
    (
        "march",
        "json",
        r#"{"length": 1, "start": {"point": [0, 0, 0], "frame": [0, 1]}}"#,
        "start.frame: ",
    ),
    (
        "solve",
        "toml",
        "length = 1\n[end]\nforce = [1]\n",
        "end.force: ",
    ),
    (
        "solve",
        "toml",
        "length = 1\n[end]\ntangent = [0, 0]\n",
        "end.tangent: ",
    ),
    ("solve", "toml", "length = \"one\"\n", "length: "),
    // Malformed files.
    (
        "solve",
        "toml",
        "length = 1\n[start\npoint = [0, 0]\n",
        "line 2, column ",
    ),
    (
        "solve",
        "toml",
        "length = 1\nlength = 2\n",
        "line 2, column ",
    ),
    (
        "solve",
        "json",
        "{\"length\": 1,\n \"start\": {\"point\": [0, 0}}",
        "line 2, column ",
    ),
    ("march", "json", "{\"length\": 1", "line 1, column "),
    // Empty files.
    ("solve", "toml", "", "length: "),
    ("solve", "json", "", "length: "),
    ("march", "toml", "\n\n", "length: "),
    // Unknown keys.
    (
        "solve",
        "toml",
        "length = 1\n[start]\nfoo = 1\n",
        "start.foo: ",
    ),
    ("solve", "json", r#"{"length": 1, "lenght": 1}"#, "lenght: "),
    (
        "march",
        "toml",
        "length = 1\n[load]\ntorque = 1\n",
        "load.torque: ",
    ),
    // Tables of the other kind of problem.
    (
        "solve",
        "toml",
        "length = 1\n[load]\nmoment = 1\n",
        "load: ",
    ),
    (
        "march",
        "toml",
        "length = 1\n[end]\npoint = [1, 0]\n",
        "end: ",
    ),
    (
        "march",
        "toml",
        "length = 1\n[start]\nmoment = 1\n",
        "start.moment: ",
    ),
    // Settings.
    ("solve", "toml", "length = 1\norder = 1.5\n", "order: "),
    ("solve", "toml", "length = 1\norder = -1\n", "order: "),
    (
        "solve",
        "toml",
        "length = 1\norder = 1\nenergy = \"des\"\n",
        "order: ",
    ),
    (
        "solve",
        "toml",
        "length = 1\nenergy = \"spline\"\n",
        "energy: ",
    ),
    ("solve", "toml", "length = 1\nsamples = 1\n", "samples: "),
    (
        "solve",
        "toml",
        "length = 1\ntolerance = 0\n",
        "tolerance: ",
    ),
    // A file that is neither TOML nor JSON by name.
    ("solve", "txt", "length = 1\n", "file: "),
    // [solver]: the finite element method for 3D problems only, and its settings.
    (
        "solve",
        "toml",
        "length = 1\n[solver]\nmethod = \"fem\"\ndegree = 7\n[start]\npoint = [0, 0, 0]\n\
         [end]\npoint = [0.5, 0, 0]\n",
        "solver.degree: must be 3, 4 or 5, got 7",
    ),
    (
        "solve",
        "toml",
        "length = 1\n[solver]\nmethod = \"fem\"\nelements = 0\n[start]\npoint = [0, 0, 0]\n\
         [end]\npoint = [0.5, 0, 0]\n",
        "solver.elements: must be an integer in 1..=",
    ),
    (
        "solve",
        "toml",
        "length = 1\n[solver]\nmethod = \"spectral\"\n[start]\npoint = [0, 0, 0]\n",
        "start.tangent: the orientation is undetermined",
    ),
    (
        "solve",
        "toml",
        "length = 1\n[solver]\nmethod = \"fem\"\n[start]\npoint = [0, 0]\n",
        "solver.method: the finite element method is spatial",
    ),
    (
        "solve",
        "toml",
        "length = 1\n[solver]\nmethod = \"fdm\"\n[start]\npoint = [0, 0]\n",
        "solver.method: unknown method `fdm`",
    ),
    (
        "solve",
        "toml",
        "length = 1\n[solver]\ndegree = 3\n[start]\npoint = [0, 0]\n",
        "solver.degree: only method = \"fem\"",
    ),
    (
        "solve",
        "toml",
        "length = 1\ntolerance = 1e-8\n[solver]\nmethod = \"fem\"\n[start]\npoint = [0, 0, 0]\n",
        "tolerance: the finite element method takes no `tolerance`",
    ),
    (
        "solve",
        "toml",
        "length = 1\n[solver]\nmethod = \"fem\"\n[start]\npoint = [0, 0, 0]\ntangent = [0, 0, 0]\n",
        "start.tangent: must be nonzero",
    ),
    (
        "solve",
        "toml",
        "length = 1\n[solver]\nmethod = \"fem\"\n[start]\npoint = [0, 0, 0]\n[load]\nforce = [0, 0, 1]\n",
        "load.force: a boundary value problem gives its applied loads",
    ),
    (
        "solve",
        "toml",
        "length = 1\n[solver]\nmethod = \"fem\"\n[start]\npoint = [0, 0, 0]\n\
         [end]\npoint = [1, 0, 0]\n",
        "end.point: the end points are at least the length apart",
    ),
    (
        "march",
        "toml",
        "length = 1\n[solver]\nmethod = \"fem\"\n[load]\nforce = [0, 0, 1]\n",
        "solver: a march problem has no solver settings",
    ),
];

#[test]
fn bad_input_exits_2_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    for (i, (cmd, ext, text, prefix)) in BAD.iter().enumerate() {
        let file = dir.path().join(format!("bad{i}.{ext}"));
        std::fs::write(&file, text).unwrap();
        let name = file.display().to_string();

        let r = run([*cmd, name.as_str()]);
        assert_bad_input(&r, &name, prefix);

        // With -o, in every format: nothing is left in the output directory.
        let out_dir = tempfile::tempdir().unwrap();
        for out_ext in ["json", "csv", "svg"] {
            let out = out_dir.path().join(format!("out.{out_ext}"));
            let r = run([
                OsStr::new(cmd),
                file.as_os_str(),
                "-o".as_ref(),
                out.as_os_str(),
            ]);
            assert_bad_input(&r, &name, prefix);
        }
        assert!(entries(out_dir.path()).is_empty(), "case {i}: {text:?}");
    }
}

#[test]
fn missing_or_unreadable_files_are_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.toml");
    let name = missing.display().to_string();
    assert_bad_input(&run(["solve", name.as_str()]), &name, "cannot read: ");
    let sub = dir.path().join("sub.json");
    std::fs::create_dir(&sub).unwrap();
    let name = sub.display().to_string();
    assert_bad_input(&run(["march", name.as_str()]), &name, "cannot read: ");
}

#[test]
fn standard_input_is_json() {
    let r = run_with(
        ["solve", "-"],
        Some(r#"{"length": 1, "start": {"point": [1, 2, 3]}}"#),
    );
    assert_bad_input(&r, "-", "start.tangent: the orientation is undetermined");
    let r = run_with(["march", "-"], Some("length = 1\n"));
    assert_bad_input(&r, "-", "line 1, column ");
}

#[test]
fn output_options_are_checked_before_solving() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.txt");
    let problem = example("march-spiral.toml");
    let r = run([
        OsStr::new("march"),
        problem.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    assert_bad_input(
        &r,
        &out.display().to_string(),
        "cannot tell the output format",
    );
    assert!(entries(dir.path()).is_empty());

    let r = run([OsStr::new("march"), problem.as_os_str(), "--comb".as_ref()]);
    assert_eq!(r.code, 2);
    assert_eq!(r.stdout, "");
    assert!(r.stderr.starts_with("lath: --comb: "), "{}", r.stderr);

    // clap's own usage errors also exit 2.
    assert_eq!(run(["solve"]).code, 2);
    assert_eq!(run(["solve", "x.toml", "--format", "png"]).code, 2);
    assert_eq!(run(["--help"]).code, 0);
}

// ---------------------------------------------------------------------------------------------
// Batch.

#[test]
fn batch_reports_bad_lines_by_number_in_order() {
    // Every line fails (in its own way), so this needs neither solver nor integrator.
    let mut text = String::new();
    let mut expected = Vec::new();
    for n in 1..=40 {
        if n % 7 == 0 {
            text.push_str("   \n");
        } else if n % 5 == 0 {
            text.push_str("{\"length\": 1, \"start\": {\"point\": [0, 0, 0]}}\n");
            expected.push((
                n,
                "start.tangent: the orientation is undetermined".to_string(),
            ));
        } else if n % 11 == 0 {
            text.push_str("{\"length\": 1,\n");
            expected.push((n, "line 1, column ".to_string()));
        } else {
            text.push_str(&format!("{{\"length\": 1, \"bad_{n}\": 1}}\n"));
            expected.push((n, format!("bad_{n}: unknown field")));
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bad.jsonl");
    std::fs::write(&file, &text).unwrap();

    let check = |stdout: &str| {
        let lines: Vec<&str> = stdout.lines().collect();
        assert_eq!(lines.len(), expected.len());
        for (line, (n, prefix)) in lines.iter().zip(&expected) {
            assert!(line.starts_with("{\"line\":"), "{line}");
            let v = json(line);
            assert_eq!(v.as_object().unwrap().len(), 2, "{line}");
            assert_eq!(v["line"], *n, "{line}");
            let e = v["error"].as_str().unwrap();
            assert!(e.starts_with(prefix.as_str()), "line {n}: {e}");
        }
    };
    let r = run([OsStr::new("batch"), file.as_os_str()]);
    assert_eq!(r.code, 1);
    assert_clean_stderr(&r);
    check(&r.stdout);

    // The same from standard input, and atomically to -o.
    let r = run_with(["batch", "-"], Some(&text));
    assert_eq!(r.code, 1);
    check(&r.stdout);
    let out = dir.path().join("results.jsonl");
    let r = run([
        OsStr::new("batch"),
        file.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(r.code, 1);
    assert_eq!(r.stdout, "");
    check(&std::fs::read_to_string(&out).unwrap());
    assert_eq!(entries(dir.path()), vec!["bad.jsonl", "results.jsonl"]);
}

#[test]
fn batch_of_a_missing_file_is_bad_input() {
    let r = run(["batch", "/nonexistent/problems.jsonl"]);
    assert_bad_input(&r, "/nonexistent/problems.jsonl", "cannot read: ");
}

/// Needs lath::plane::march.
#[test]
fn batch_of_good_lines_exits_0() {
    let line = r#"{"length": 1.0, "samples": 3, "start": {"angle": 0.1, "curvature": 0.5, "curvature_rate": 3.0}, "load": {}}"#;
    let text = format!("{line}\n\n{line}\n{line}\n");
    let r = run_with(["batch", "-"], Some(&text));
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.stderr, "");
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(lines.len(), 3);
    for l in lines {
        let v = json(l);
        assert_eq!(v["method"], "march");
        assert_eq!(v["s"].as_array().unwrap().len(), 3);
        let p = last_point(&v);
        assert!((p[0] - R1_END[0]).abs() < 1e-9 && (p[1] - R1_END[1]).abs() < 1e-9);
    }
}

/// Needs lath::plane::bvp and lath::plane::march.
#[test]
fn batch_example_keeps_good_lines_around_a_bad_one() {
    let r = run([OsStr::new("batch"), example("batch.jsonl").as_os_str()]);
    assert_eq!(r.code, 1);
    assert_clean_stderr(&r);
    let lines: Vec<Value> = r.stdout.lines().map(json).collect();
    assert_eq!(lines.len(), 5, "one result per non-blank line");
    let methods: Vec<&str> = lines
        .iter()
        .map(|v| v["method"].as_str().unwrap_or("error"))
        .collect();
    assert_eq!(methods, ["solve", "march", "error", "solve", "march"]);
    assert_eq!(lines[2]["line"], 4, "blank lines are counted");
    assert!(lines[2]["error"]
        .as_str()
        .unwrap()
        .starts_with("start.angle: `angle` is a plane key"));
    // The R1 solve and march.
    for v in &lines[..2] {
        assert!(f(&v["force"][0]).abs() < 1e-9 && f(&v["force"][1]).abs() < 1e-9);
        assert!((f(&v["energy"]) - 4.5).abs() < 1e-9);
        let p = last_point(v);
        assert!((p[0] - R1_END[0]).abs() < 1e-9 && (p[1] - R1_END[1]).abs() < 1e-9);
    }
    assert_eq!(lines[3]["s"].as_array().unwrap().len(), 11);
    assert_eq!(lines[4]["energy_kind"], "elastica");
}

// ---------------------------------------------------------------------------------------------
// March (needs lath::plane::march).

/// Needs lath::plane::march.
#[test]
fn march_spiral_json_reaches_the_r1_end() {
    let r = run([
        OsStr::new("march"),
        example("march-spiral.toml").as_os_str(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.stderr, "");
    let v = json(&r.stdout);
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    let mut keys = keys;
    keys.sort_unstable();
    let mut want = vec![
        "length",
        "stiffness",
        "energy_kind",
        "method",
        "converged",
        "iterations",
        "residual",
        "error_estimate",
        "nodes",
        "notes",
        "energy",
        "force",
        "moment0",
        "s",
        "point",
        "tangent",
        "angle",
        "curvature",
        "curvature_rate",
        "moment",
    ];
    want.sort_unstable();
    assert_eq!(keys, want);
    assert_eq!(v["method"], "march");
    assert_eq!(v["energy_kind"], "des");
    assert_eq!(v["converged"], true);
    assert_eq!(v["s"].as_array().unwrap().len(), 101);
    let p = last_point(&v);
    assert!((p[0] - R1_END[0]).abs() < 1e-9, "{p:?}");
    assert!((p[1] - R1_END[1]).abs() < 1e-9, "{p:?}");
    let angle = v["angle"].as_array().unwrap();
    assert!((f(angle.last().unwrap()) - 2.1).abs() < 1e-9);
    let kappa = v["curvature"].as_array().unwrap();
    assert!((f(kappa.last().unwrap()) - 3.5).abs() < 1e-9);
    assert!((f(&v["energy"]) - 4.5).abs() < 1e-8);
}

/// Needs lath::plane::march.
#[test]
fn march_spiral_csv_reaches_the_r1_end() {
    let r = run([
        OsStr::new("march"),
        example("march-spiral.toml").as_os_str(),
        "--format".as_ref(),
        "csv".as_ref(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let mut lines = r.stdout.lines();
    assert_eq!(
        lines.next(),
        Some("s,x,y,angle,curvature,curvature_rate,moment")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 101);
    assert!(rows.iter().all(|r| r.len() == 7));
    let last = rows.last().unwrap();
    assert_eq!(last[0], 1.0);
    assert!((last[1] - R1_END[0]).abs() < 1e-9 && (last[2] - R1_END[1]).abs() < 1e-9);
    assert_eq!(&rows[0][..4], &[0.0, 0.0, 0.0, 0.1]);
}

/// Needs lath::plane::march.
#[test]
fn output_format_by_extension() {
    let problem = example("march-spiral.toml");
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, extra: &[&str]| -> String {
        let out = dir.path().join(name);
        let mut args: Vec<&OsStr> = vec!["march".as_ref(), problem.as_os_str()];
        args.extend(extra.iter().map(OsStr::new));
        args.push("-o".as_ref());
        args.push(out.as_os_str());
        let r = run(args);
        assert_eq!(r.code, 0, "{}", r.stderr);
        assert_eq!(r.stdout, "", "-o writes nothing to stdout");
        std::fs::read_to_string(&out).unwrap()
    };
    let j = write("out.json", &[]);
    assert_eq!(json(&j)["method"], "march");
    let c = write("out.csv", &[]);
    assert!(c.starts_with("s,x,y,angle,curvature,curvature_rate,moment\n"));
    let s = write("out.svg", &[]);
    assert!(s.starts_with("<?xml") && s.contains("<svg") && s.trim_end().ends_with("</svg>"));
    assert!(s.contains("id=\"curve\"") && !s.contains("id=\"comb\""));
    let s = write("comb.svg", &["--comb"]);
    assert!(s.contains("id=\"comb\""));
    // -o - is standard output.
    let r = run([
        OsStr::new("march"),
        problem.as_os_str(),
        "-o".as_ref(),
        "-".as_ref(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(json(&r.stdout)["method"], "march");
    // --format wins over the extension.
    let c = write("really-csv.json", &["--format", "csv"]);
    assert!(c.starts_with("s,x,"));
    // Overwriting is atomic and leaves no temporary files.
    let j = write("out.json", &["--format", "json"]);
    assert_eq!(json(&j)["method"], "march");
    assert_eq!(
        entries(dir.path()),
        vec![
            "comb.svg",
            "out.csv",
            "out.json",
            "out.svg",
            "really-csv.json"
        ]
    );
}

/// Needs lath::plane::march.
#[test]
fn unwritable_output_exits_1_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("missing/out.json");
    let r = run([
        OsStr::new("march"),
        example("march-spiral.toml").as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(r.code, 1);
    assert_eq!(r.stdout, "");
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
    assert!(r.stderr.contains("cannot write"), "{}", r.stderr);
    assert!(entries(dir.path()).is_empty());
}

/// Needs lath::plane::bvp.
#[cfg(unix)]
#[test]
fn output_through_a_symbolic_link_keeps_the_link_and_the_mode() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let real = dir.path().join("real.json");
    std::fs::write(&real, "old").unwrap();
    std::fs::set_permissions(&real, std::fs::Permissions::from_mode(0o600)).unwrap();
    let link = dir.path().join("link.json");
    std::os::unix::fs::symlink("real.json", &link).unwrap();
    let r = run([
        OsStr::new("solve"),
        example("buckled.toml").as_os_str(),
        "-o".as_ref(),
        link.as_os_str(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_clean_stderr(&r);
    let meta = std::fs::symlink_metadata(&link).unwrap();
    assert!(meta.file_type().is_symlink(), "the link was replaced");
    assert_eq!(std::fs::read_link(&link).unwrap(), Path::new("real.json"));
    let out = json(&std::fs::read_to_string(&real).unwrap());
    assert_eq!(out["method"], "solve");
    let mode = std::fs::metadata(&real).unwrap().permissions().mode() & 0o7777;
    assert_eq!(mode, 0o600, "{mode:o}");
    assert_eq!(entries(dir.path()), ["link.json", "real.json"]);
}

/// A batch big enough to take seconds, in `dir`.
#[cfg(unix)]
fn long_batch(dir: &Path) -> PathBuf {
    let lines = std::fs::read_to_string(example("batch.jsonl")).unwrap();
    let path = dir.join("batch.jsonl");
    std::fs::write(&path, lines.repeat(100)).unwrap();
    path
}

/// Starts `lath` with `args`, sends it `signal` (by `kill`) after 300 ms, and returns its exit
/// code, or `None` if it had finished before (then no signal was sent).
#[cfg(unix)]
fn interrupted(args: &[&OsStr], signal: &str) -> Option<i32> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_lath"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the lath binary runs");
    std::thread::sleep(std::time::Duration::from_millis(300));
    if let Some(status) = child.try_wait().unwrap() {
        eprintln!("lath had finished before the signal ({status}): only the files are checked");
        return None;
    }
    let killed = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    Some(
        status
            .code()
            .unwrap_or_else(|| panic!("lath was killed: {status}")),
    )
}

/// A batch interrupted by SIGTERM while writing its -o file exits 143, removes its temporary
/// file and leaves the old output as it was.
#[cfg(unix)]
#[test]
fn sigterm_leaves_no_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    let batch = long_batch(dir.path());
    let out = dir.path().join("out.jsonl");
    std::fs::write(&out, "old\n").unwrap();
    let args = [
        OsStr::new("batch"),
        batch.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ];
    match interrupted(&args, "TERM") {
        Some(code) => {
            assert_eq!(code, 143);
            assert_eq!(std::fs::read_to_string(&out).unwrap(), "old\n");
        }
        None => assert_ne!(std::fs::read_to_string(&out).unwrap(), "old\n"),
    }
    assert_eq!(entries(dir.path()), ["batch.jsonl", "out.jsonl"]);
}

/// The same with SIGINT (exit 130) and the curve files of --out-dir.
#[cfg(unix)]
#[test]
fn sigint_leaves_no_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    let batch = long_batch(dir.path());
    let out_dir = dir.path().join("curves");
    let args = [
        OsStr::new("batch"),
        batch.as_os_str(),
        "--out-dir".as_ref(),
        out_dir.as_os_str(),
        "--format".as_ref(),
        "csv".as_ref(),
    ];
    if let Some(code) = interrupted(&args, "INT") {
        assert_eq!(code, 130);
    }
    assert_eq!(entries(dir.path()), ["batch.jsonl", "curves"]);
    let temporary: Vec<String> = entries(&out_dir)
        .into_iter()
        .filter(|name| !name.ends_with(".csv"))
        .collect();
    assert!(temporary.is_empty(), "{temporary:?}");
}

// ---------------------------------------------------------------------------------------------
// Solve (needs lath::plane::bvp).

fn solve_example(name: &str) -> Value {
    let r = run([OsStr::new("solve"), example(name).as_os_str()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.stderr, "");
    let v = json(&r.stdout);
    assert_eq!(v["method"], "solve");
    assert_eq!(v["converged"], true);
    v
}

/// Needs lath::plane::bvp.
#[test]
fn euler_spiral_has_no_force_no_moment_and_energy_4_5() {
    let v = solve_example("euler-spiral.toml");
    assert!(f(&v["force"][0]).abs() < 1e-9, "{}", v["force"]);
    assert!(f(&v["force"][1]).abs() < 1e-9, "{}", v["force"]);
    assert!(f(&v["moment0"]).abs() < 1e-9, "{}", v["moment0"]);
    assert!((f(&v["energy"]) - 4.5).abs() < 1e-9, "{}", v["energy"]);
    let p = last_point(&v);
    assert!((p[0] - R1_END[0]).abs() < 1e-9 && (p[1] - R1_END[1]).abs() < 1e-9);
    // kappa' = 3 along the clothoid, though the file does not prescribe it.
    for k in v["curvature_rate"].as_array().unwrap() {
        assert!((f(k) - 3.0).abs() < 1e-8, "{k}");
    }
}

/// Needs lath::plane::bvp.
#[test]
fn buckled_example_is_the_r3_arch() {
    let v = solve_example("buckled.toml");
    // R3 of docs/mathematics.md §9, d = 0.5, symmetric branch.
    let p = -f(&v["force"][0]);
    assert!((p - 5407.9201640).abs() < 1e-6 * 5407.92, "P = {p}");
    assert!((f(&v["moment0"]).abs() - 1112.2703874).abs() < 1e-6 * 1112.27);
    let mid = &v["point"][100]; // 201 samples
    assert!((f(&mid[1]).abs() - 0.3459473241).abs() < 1e-8, "{mid}");
}

/// Needs lath::plane::bvp.
#[test]
fn transition_example_meets_the_design_conditions() {
    let v = solve_example("transition.toml");
    let angle = v["angle"].as_array().unwrap();
    assert!(f(&angle[0]).abs() < 1e-9, "start heading {}", angle[0]);
    let end = f(angle.last().unwrap());
    assert!((end - 100.0 / 600.0).abs() < 1e-9, "end angle {end}");
    let rate = v["curvature_rate"].as_array().unwrap();
    assert!(f(&rate[0]).abs() < 1e-12 && f(rate.last().unwrap()).abs() < 1e-12);
    let kappa = v["curvature"].as_array().unwrap();
    assert!((f(kappa.last().unwrap()) - 1.0 / 300.0).abs() < 1e-12);
}

/// A clamped problem under a force near 1e10 whose end conditions the plane solver cannot meet
/// to the tolerance (boundary layers a few 1e-5 wide): refused by the after-solve check. A
/// tolerance out of reach of double precision (1e-300) is bad input instead (exit 2).
#[test]
fn numerical_failure_exits_1_and_prints_no_curve() {
    let text = "length = 1.0\nenergy = \"des\"\n\
        [start]\npoint = [0.0, 0.0]\nangle = -2.129085630644929\ncurvature = 8.660598928458136\n\
        [end]\npoint = [-0.974547328321661, 0.1494803067248639]\nangle = 2.5026727240405044\n\
        curvature = -3.650075783161217\n";
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("hopeless.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.path().join("out.svg");
    for with_output in [false, true] {
        let mut args: Vec<&OsStr> = vec!["solve".as_ref(), file.as_os_str()];
        if with_output {
            args.extend(["-o".as_ref(), out.as_os_str()]);
        }
        let r = run(args);
        assert_eq!(r.code, 1, "{}", r.stderr);
        assert_eq!(r.stdout, "");
        assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
        let want = format!("lath: {}: solve failed: ", file.display());
        assert!(r.stderr.starts_with(&want), "{}", r.stderr);
        assert!(r.stderr.contains("misses end."), "{}", r.stderr);
        assert_clean_stderr(&r);
    }
    assert_eq!(entries(dir.path()), vec!["hopeless.toml"]);
    let hopeless = text.replace("energy = \"des\"", "energy = \"des\"\ntolerance = 1e-300");
    std::fs::write(&file, hopeless).unwrap();
    let r = run([OsStr::new("solve"), file.as_os_str()]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let want = format!(
        "lath: {}: tolerance: must lie in [1e-14, 1)",
        file.display()
    );
    assert!(r.stderr.starts_with(&want), "{}", r.stderr);
    assert!(r.stderr.trim_end().ends_with("got 1e-300"), "{}", r.stderr);
}

// ---------------------------------------------------------------------------------------------
// 3D march (needs lath::space::march).

// ---------------------------------------------------------------------------------------------
// Splines through pins (needs lath::plane::spline).

/// 1e-9 relative to the glyph's size.
const GLYPH_TOL: f64 = 1e-9 * 467.0;

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// A spline result meets the pins: converged, `pin_s` one per pin, and the sample at each
/// `pin_s` (there is one, exactly) within 1e-9 relative of the pin.
#[track_caller]
fn assert_meets_pins(out: &Value, pins: &[[f64; 2]]) {
    assert_eq!(out["converged"], Value::Bool(true), "{out}");
    let s: Vec<f64> = out["s"].as_array().unwrap().iter().map(f).collect();
    let points: Vec<[f64; 2]> = out["point"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| [f(&p[0]), f(&p[1])])
        .collect();
    let pin_s: Vec<f64> = out["pin_s"].as_array().unwrap().iter().map(f).collect();
    assert_eq!(pin_s.len(), pins.len());
    assert!(pin_s.windows(2).all(|w| w[0] < w[1]), "{pin_s:?}");
    for (j, (ps, pin)) in pin_s.iter().zip(pins).enumerate() {
        let i = s
            .iter()
            .position(|v| v == ps)
            .unwrap_or_else(|| panic!("no sample at pin_s[{j}] = {ps}"));
        let d = dist(points[i], *pin);
        assert!(
            d <= GLYPH_TOL,
            "pin {j}: {:?} is {d} from {pin:?}",
            points[i]
        );
    }
}

/// examples/glyph.toml with extra lines, written to `dir`.
fn glyph_file(dir: &Path, name: &str, extra: &str) -> PathBuf {
    let text = std::fs::read_to_string(example("glyph.toml")).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, format!("{text}{extra}")).unwrap();
    path
}

#[test]
fn glyph_json_meets_the_pins_smooth_and_with_corners() {
    let r = run([OsStr::new("solve"), example("glyph.toml").as_os_str()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.stderr, "");
    let out = json(&r.stdout);
    assert_meets_pins(&out, &GLYPH);
    assert_eq!(out["span_forces"].as_array().unwrap().len(), 15);
    // Closed: the curve ends back at pin 0.
    assert!(dist(last_point(&out), GLYPH[0]) <= GLYPH_TOL);

    let dir = tempfile::tempdir().unwrap();
    let file = glyph_file(dir.path(), "corners.toml", "corners = [0, 1, 7, 8]\n");
    let r = run([
        OsStr::new("solve"),
        file.as_os_str(),
        "--format".as_ref(),
        "json".as_ref(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let corners = json(&r.stdout);
    assert_meets_pins(&corners, &GLYPH);
    // The corners change the curve.
    assert!((f(&corners["length"]) - f(&out["length"])).abs() > 1.0);
}

#[test]
fn glyph_files_by_extension_pass_through_the_pins() {
    let dir = tempfile::tempdir().unwrap();
    let file = glyph_file(dir.path(), "g.toml", "corners = [0, 1, 7, 8]\n");
    // CSV: the pin column names each pin's row.
    let csv = write_to(dir.path(), "solve", &file, "g.csv", &[]);
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("s,x,y,angle,curvature,curvature_rate,moment,pin")
    );
    let mut seen = [0; 15];
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), 8, "{line}");
        if let Ok(j) = cells[7].parse::<usize>() {
            let p = [cells[1].parse().unwrap(), cells[2].parse().unwrap()];
            assert!(dist(p, GLYPH[j]) <= GLYPH_TOL, "{line}");
            seen[j] += 1;
        }
    }
    // Pin 0 starts and ends the closed curve.
    let mut want = [1; 15];
    want[0] = 2;
    assert_eq!(seen, want);
    // SVG: one circle per pin, at the pin; the path's segment ends include every pin.
    let svg = write_to(dir.path(), "solve", &file, "g.svg", &["--comb"]);
    let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
    let circles: Vec<[f64; 2]> = doc
        .descendants()
        .filter(|n| n.has_tag_name("circle"))
        .map(|n| {
            let at = |k| n.attribute(k).unwrap().parse::<f64>().unwrap();
            [at("cx"), at("cy")]
        })
        .collect();
    assert_eq!(circles.len(), 15);
    for (c, pin) in circles.iter().zip(&GLYPH) {
        assert!(dist(*c, *pin) <= GLYPH_TOL);
    }
    assert!(doc.descendants().any(|n| n.attribute("id") == Some("comb")));
    let d = doc
        .descendants()
        .find(|n| n.attribute("id") == Some("curve"))
        .and_then(|n| n.attribute("d"))
        .unwrap();
    let ends: Vec<[f64; 2]> = d
        .split_whitespace()
        .filter(|w| w.starts_with('M') || w.starts_with('C') || w.contains(','))
        .map(|w| {
            let (x, y) = w.trim_start_matches(['M', 'C']).split_once(',').unwrap();
            [x.parse().unwrap(), y.parse().unwrap()]
        })
        .collect();
    for pin in &GLYPH {
        assert!(ends.iter().any(|p| dist(*p, *pin) <= GLYPH_TOL), "{pin:?}");
    }
    // OBJ and DXF: the polyline has a vertex at each pin.
    let obj = write_to(dir.path(), "solve", &file, "g.obj", &[]);
    let (vertices, _) = obj_vertices(&obj);
    for pin in &GLYPH {
        assert!(vertices
            .iter()
            .any(|v| dist([v[0], v[1]], *pin) <= GLYPH_TOL));
    }
    let dxf = write_to(dir.path(), "solve", &file, "g.dxf", &[]);
    let drawing = dxf::Drawing::load(&mut dxf.as_bytes()).expect("a readable DXF");
    let entity = drawing.entities().next().unwrap();
    let dxf::entities::EntityType::Polyline(poly) = &entity.specific else {
        panic!("not a POLYLINE");
    };
    let vertices: Vec<[f64; 2]> = poly
        .vertices()
        .map(|v| [v.location.x, v.location.y])
        .collect();
    for pin in &GLYPH {
        assert!(vertices.iter().any(|v| dist(*v, *pin) <= GLYPH_TOL));
    }
}

/// Bad pins files: (contents, what the message says after the file name).
const BAD_PINS: &[(&str, &str)] = &[
    ("pins = [[0, 0]]\n", "pins: at least two pins are needed"),
    ("pins = []\n", "pins: at least two pins are needed"),
    (
        "pins = [[0, 0], [1, 1], [1, 1], [2, 0]]\n",
        "pins: pins 1 and 2 coincide",
    ),
    (
        "pins = [[0, 0], [1, 1], [2, 0]]\ncorners = [3]\n",
        "corners: pin index 3 is out of range",
    ),
    (
        "pins = [[0, 0], [1, 1], [2, 0]]\ncorners = [0]\n",
        "corners: pin 0 is an end of the open curve",
    ),
    (
        "pins = [[0, 0], [1, 1, 0], [2, 0]]\n",
        "pins: mixed dimensions",
    ),
    ("pins = [[0, 0], [1, 1]]\ncorners = [0.5]\n", "corners: "),
    (
        "pins = [[0, 0], [1, 1]]\nwobble = 1\n",
        "wobble: unknown key",
    ),
    ("pins = [[0, 0], [1, 1]]\ntension = -1\n", "tension: "),
];

#[test]
fn bad_pins_exit_2_naming_the_key_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    for (i, (text, prefix)) in BAD_PINS.iter().enumerate() {
        let file = dir.path().join(format!("bad{i}.toml"));
        std::fs::write(&file, text).unwrap();
        let name = file.display().to_string();
        assert_bad_input(&run(["solve", name.as_str()]), &name, prefix);
        let out_dir = tempfile::tempdir().unwrap();
        for ext in ["json", "csv", "svg", "obj", "dxf"] {
            let out = out_dir.path().join(format!("out.{ext}"));
            let r = run([
                OsStr::new("solve"),
                file.as_os_str(),
                "-o".as_ref(),
                out.as_os_str(),
            ]);
            assert_bad_input(&r, &name, prefix);
        }
        assert!(entries(out_dir.path()).is_empty(), "case {i}: {text:?}");
        // `lath plot` of the same file: the same message, no image.
        let png = out_dir.path().join("plot.png");
        let r = run([
            OsStr::new("plot"),
            file.as_os_str(),
            "-o".as_ref(),
            png.as_os_str(),
        ]);
        assert_bad_input(&r, &name, prefix);
        assert!(entries(out_dir.path()).is_empty());
    }
}

#[test]
fn batch_of_pins_keeps_the_good_lines_around_a_bad_one() {
    let dir = tempfile::tempdir().unwrap();
    let glyph = r#"{"pins": [[334, 117], [305, 176], [212, 142], [159, 171], [224, 237], [347, 335], [202, 467], [81, 429], [114, 368], [201, 402], [276, 369], [218, 308], [91, 211], [124, 111], [229, 82]], "closed": true, "samples": 5"#;
    let lines = [
        format!("{glyph}}}"),
        r#"{"pins": [[0, 0], [1, 1], [2, 0]], "corners": [7]}"#.to_string(),
        format!("{glyph}, \"corners\": [0, 1, 7, 8]}}"),
    ];
    let file = dir.path().join("pins.jsonl");
    std::fs::write(&file, lines.join("\n") + "\n").unwrap();
    let out_dir = dir.path().join("curves");
    let r = run([
        OsStr::new("batch"),
        file.as_os_str(),
        "--out-dir".as_ref(),
        out_dir.as_os_str(),
        "--format".as_ref(),
        "svg".as_ref(),
    ]);
    assert_eq!(r.code, 1, "a line failed: {}", r.stderr);
    assert_clean_stderr(&r);
    let results: Vec<Value> = r.stdout.lines().map(json).collect();
    assert_eq!(results.len(), 3, "{}", r.stdout);
    assert_meets_pins(&results[0], &GLYPH);
    assert_eq!(results[1]["line"], 2);
    let error = results[1]["error"].as_str().unwrap();
    assert!(
        error.starts_with("corners: pin index 7 is out of range"),
        "{error}"
    );
    assert_meets_pins(&results[2], &GLYPH);
    assert_ne!(results[0]["length"], results[2]["length"]);
    // The curves of the good lines only.
    assert_eq!(entries(&out_dir), ["line-1.svg", "line-3.svg"]);
}

/// Issue #18: a line too big to solve, and one that used to abort the whole batch (5000 pins:
/// a dense Jacobian of 9.8 GB), lose no other line: the first is refused as bad input naming
/// `pins`, the second solves in linear memory, and the glyphs around them come out.
#[test]
fn batch_with_huge_lines_keeps_every_other_line() {
    let glyph = r#"{"pins": [[334, 117], [305, 176], [212, 142], [159, 171], [224, 237], [347, 335], [202, 467], [81, 429], [114, 368], [201, 402], [276, 369], [218, 308], [91, 211], [124, 111], [229, 82]], "closed": true, "samples": 5"#;
    let pins = |np: usize, y: fn(usize) -> f64| -> String {
        let v: Vec<String> = (0..np).map(|i| format!("[{i}, {}]", y(i))).collect();
        format!(r#"{{"pins": [{}], "samples": 5}}"#, v.join(", "))
    };
    let row = |i: usize| (0.3 * (0.4 * i as f64).sin() * 1e6).round() / 1e6;
    let lines = [
        format!("{glyph}}}"),
        pins(1_000_001, |_| 0.0),
        pins(5000, row),
        format!("{glyph}, \"corners\": [0, 1, 7, 8]}}"),
    ];
    let r = run_with(["batch", "-"], Some(&(lines.join("\n") + "\n")));
    assert_eq!(r.code, 1, "a line failed: {}", r.stderr);
    assert_clean_stderr(&r);
    let results: Vec<Value> = r.stdout.lines().map(json).collect();
    assert_eq!(results.len(), 4, "{}", r.stderr);
    assert_meets_pins(&results[0], &GLYPH);
    assert_eq!(results[1]["line"], 2);
    let error = results[1]["error"].as_str().unwrap();
    assert!(
        error.starts_with("pins: at most 1000000 pins are supported"),
        "{error}"
    );
    let big: Vec<[f64; 2]> = (0..5000).map(|i| [i as f64, row(i)]).collect();
    assert_meets_pins(&results[2], &big);
    assert_meets_pins(&results[3], &GLYPH);
}

#[test]
fn plot_of_a_glyph_marks_its_pins() {
    let purple = "#9467BD";
    // From the problem file.
    let r = run([OsStr::new("plot"), example("glyph.toml").as_os_str()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    roxmltree::Document::parse(&r.stdout).expect("well-formed SVG");
    assert!(r.stdout.to_ascii_uppercase().contains(purple));
    // From a result file.
    let dir = tempfile::tempdir().unwrap();
    let result = write_to(dir.path(), "solve", &example("glyph.toml"), "g.json", &[]);
    assert_meets_pins(&json(&result), &GLYPH);
    let png = dir.path().join("g.png");
    let r = run([
        OsStr::new("plot"),
        dir.path().join("g.json").as_os_str(),
        "-o".as_ref(),
        png.as_os_str(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    let r = run([OsStr::new("plot"), dir.path().join("g.json").as_os_str()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.to_ascii_uppercase().contains(purple));
}

const R6_END: [f64; 3] = [0.28111919, 0.80339854, 0.21063946];

fn last3(out: &Value, key: &str) -> [f64; 3] {
    let p = out[key].as_array().unwrap().last().unwrap();
    [f(&p[0]), f(&p[1]), f(&p[2])]
}

fn march_json(args: &[&OsStr], stdin: Option<&str>) -> Value {
    let mut all: Vec<&OsStr> = vec!["march".as_ref()];
    all.extend_from_slice(args);
    let r = run_with(all, stdin);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.stderr, "");
    json(&r.stdout)
}

/// Needs lath::space::march.
#[test]
fn space_r6_json_reaches_the_r6_end() {
    let v = march_json(&[example("space-r6.toml").as_os_str()], None);
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort_unstable();
    let mut want = vec![
        "length",
        "stiffness",
        "energy_kind",
        "method",
        "converged",
        "iterations",
        "residual",
        "error_estimate",
        "nodes",
        "notes",
        "energy",
        "force",
        "torque",
        "moment0",
        "s",
        "point",
        "tangent",
        "curvature",
        "curvature_vector",
        "curvature_rate",
        "torsion",
        "curvature_torsion",
        "moment",
    ];
    want.sort_unstable();
    assert_eq!(keys, want);
    assert_eq!(v["method"], "march");
    assert_eq!(v["energy_kind"], "des");
    assert_eq!(v["converged"], true);
    assert_eq!(
        v["notes"].as_array().unwrap().len(),
        0,
        "the frame is given"
    );
    assert_eq!(v["s"].as_array().unwrap().len(), 101);
    let p = last3(&v, "point");
    for c in 0..3 {
        assert!((p[c] - R6_END[c]).abs() < 1e-7, "{p:?}");
    }
    assert_eq!(f(&v["torque"]), -0.85);
    // F = 0 and M = 0 all along; DES energy beta/2 |k'|^2 L = (1.5^2 + 0.8^2) = 2.89.
    assert!(v["force"].as_array().unwrap().iter().all(|x| f(x) == 0.0));
    assert!(last3(&v, "moment").iter().all(|m| m.abs() < 1e-12));
    assert!((f(&v["energy"]) - 2.89).abs() < 1e-9, "{}", v["energy"]);
    // At s = 2: k = (3.5, 1.3).
    let kappa = f64::hypot(3.5, 1.3);
    let kl = v["curvature"].as_array().unwrap().last().unwrap();
    assert!((f(kl) - kappa).abs() < 1e-9);
    let kt = v["curvature_torsion"].as_array().unwrap().last().unwrap();
    assert!((f(kt) - (3.5 * 0.8 - 1.3 * 1.5) / kappa).abs() < 1e-9);
}

/// Needs lath::space::march.
#[test]
fn space_r6_csv_reaches_the_r6_end() {
    let r = run([
        OsStr::new("march"),
        example("space-r6.toml").as_os_str(),
        "--format".as_ref(),
        "csv".as_ref(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let mut lines = r.stdout.lines();
    assert_eq!(
        lines.next(),
        Some("s,x,y,z,tx,ty,tz,curvature,curvature_rate,torsion,curvature_torsion,mx,my,mz")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 101);
    assert!(rows.iter().all(|r| r.len() == 14));
    let last = rows.last().unwrap();
    assert_eq!(last[0], 2.0);
    for c in 0..3 {
        assert!((last[1 + c] - R6_END[c]).abs() < 1e-7, "{last:?}");
    }
    assert_eq!(&rows[0][..7], &[0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
}

/// Needs lath::space::march.
#[test]
fn space_outputs_by_extension() {
    let problem = example("space-r6.toml");
    let dir = tempfile::tempdir().unwrap();
    for (name, start) in [
        ("out.json", "{"),
        ("out.csv", "s,x,y,z,"),
        ("out.svg", "<?xml"),
    ] {
        let out = dir.path().join(name);
        let r = run([
            OsStr::new("march"),
            problem.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
        ]);
        assert_eq!(r.code, 0, "{}", r.stderr);
        assert_eq!(r.stdout, "");
        let text = std::fs::read_to_string(&out).unwrap();
        assert!(text.starts_with(start), "{name}: {text:.80}");
    }
    let r = run([
        OsStr::new("march"),
        problem.as_os_str(),
        "--format".as_ref(),
        "svg".as_ref(),
        "--comb".as_ref(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("id=\"curve\"") && r.stdout.contains("id=\"comb\""));
}

/// Needs lath::plane::march and lath::space::march.
#[test]
fn a_plane_problem_in_3_vectors_marches_as_in_the_plane() {
    // The R1 spiral, and a loaded elastica, each written with z = 0 3-vectors.
    let (a, k0, k1) = (0.1f64, 0.5, 3.0);
    let (c, s) = (a.cos(), a.sin());
    let spiral_3d = format!(
        r#"{{"length": 1.0, "start": {{"point": [0, 0, 0], "tangent": [{c}, {s}, 0],
            "curvature": [{}, {}, 0], "curvature_rate": [{}, {}, 0]}},
            "load": {{"force": [0, 0, 0], "moment": [0, 0, 0]}}}}"#,
        -k0 * s,
        k0 * c,
        -k1 * s,
        k1 * c
    );
    let elastica_2d = r#"{"length": 2.0, "energy": "elastica", "start": {"angle": 0.0},
        "load": {"force": [-1.0, 0.0], "moment": 0.5}}"#;
    let elastica_3d = r#"{"length": 2.0, "energy": "elastica",
        "start": {"tangent": [1, 0, 0], "frame": [0, 1, 0]},
        "load": {"force": [-1.0, 0.0, 0.0], "moment": [0, 0, 0.5]}}"#;
    let spiral_2d = std::fs::read_to_string(example("march-spiral.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let plane_file = dir.path().join("spiral.toml");
    std::fs::write(&plane_file, spiral_2d).unwrap();
    let pairs = [
        (
            march_json(&[plane_file.as_os_str()], None),
            spiral_3d.as_str(),
        ),
        (march_json(&["-".as_ref()], Some(elastica_2d)), elastica_3d),
    ];
    for (plane, text) in pairs {
        let space = march_json(&["-".as_ref()], Some(text));
        let (p2, p3) = (
            plane["point"].as_array().unwrap(),
            space["point"].as_array().unwrap(),
        );
        assert_eq!(p2.len(), p3.len());
        for (a, b) in p2.iter().zip(p3) {
            assert!((f(&a[0]) - f(&b[0])).abs() < 1e-9, "{a} {b}");
            assert!((f(&a[1]) - f(&b[1])).abs() < 1e-9, "{a} {b}");
            assert_eq!(f(&b[2]), 0.0);
        }
        let (k2, k3) = (
            plane["curvature"].as_array().unwrap(),
            space["curvature"].as_array().unwrap(),
        );
        for (a, b) in k2.iter().zip(k3) {
            assert!((f(a).abs() - f(b)).abs() < 1e-8, "{a} {b}");
        }
        let (m2, m3) = (
            plane["moment"].as_array().unwrap(),
            space["moment"].as_array().unwrap(),
        );
        for (a, b) in m2.iter().zip(m3) {
            assert!((f(a) - f(&b[2])).abs() < 1e-8, "{a} {b}");
        }
        assert!((f(&plane["energy"]) - f(&space["energy"])).abs() < 1e-8);
    }
}

/// Needs lath::plane::march, lath::plane::bvp and lath::space::march.
#[test]
fn batch_takes_3d_march_lines() {
    let r6 = r#"{"length": 2, "samples": 3, "start": {"tangent": [1, 0, 0], "frame": [0, 1, 0], "curvature": [0, 0.5, -0.3], "curvature_rate": [0, 1.5, 0.8]}, "load": {"torque": -0.85}}"#;
    let plane = r#"{"length": 1.0, "samples": 3, "start": {"angle": 0.1, "curvature": 0.5, "curvature_rate": 3.0}, "load": {}}"#;
    let solve3 = r#"{"length": 1, "start": {"point": [0, 0, 0]}, "end": {"point": [0.5, 0, 0]}}"#;
    let bad =
        r#"{"length": 1, "start": {"tangent": [1, 0, 0], "curvature": [1, 1, 0]}, "load": {}}"#;
    let text = format!("{r6}\n{plane}\n{solve3}\n{bad}\n{r6}\n");
    let r = run_with(["batch", "-"], Some(&text));
    assert_eq!(r.code, 1, "{}", r.stderr);
    let lines: Vec<Value> = r.stdout.lines().map(json).collect();
    assert_eq!(lines.len(), 5);
    for v in [&lines[0], &lines[4]] {
        assert_eq!(v["method"], "march");
        assert_eq!(v["s"].as_array().unwrap().len(), 3);
        let p = last3(v, "point");
        for c in 0..3 {
            assert!((p[c] - R6_END[c]).abs() < 1e-7, "{p:?}");
        }
    }
    assert!(r
        .stdout
        .lines()
        .next()
        .unwrap()
        .contains("\"torque\":-0.85"));
    let p = last_point(&lines[1]);
    assert!((p[0] - R1_END[0]).abs() < 1e-9 && (p[1] - R1_END[1]).abs() < 1e-9);
    // a 3D boundary value problem: the spatial spectral solver
    assert_eq!(lines[2]["method"], "solve", "{}", lines[2]);
    let p = last3(&lines[2], "point");
    assert!((p[0] - 0.5).abs() < 1e-9 && p[1].abs() < 1e-9 && p[2].abs() < 1e-9);
    assert_eq!(lines[3]["line"], 4);
    let e = lines[3]["error"].as_str().unwrap();
    assert!(
        e.starts_with("start.curvature: must be perpendicular"),
        "{e}"
    );
}

/// Needs lath::space::bvp.
#[test]
fn solving_a_3d_problem_without_a_method_is_spectral() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("space.toml");
    std::fs::write(
        &file,
        "length = 1\n[start]\npoint = [0, 0, 0]\ntangent = [1, 0, 0]\n\
         [end]\npoint = [0.5, 0, 0.5]\ntangent = [0, 0, 1]\n",
    )
    .unwrap();
    let name = file.display().to_string();
    let r = run(["solve", name.as_str()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v = json(&r.stdout);
    assert_eq!(v["method"], "solve");
    assert_eq!(v["converged"], true);
    let p = last3(&v, "point");
    assert!((p[0] - 0.5).abs() < 1e-9 && p[1].abs() < 1e-9 && (p[2] - 0.5).abs() < 1e-9);
}

/// Needs lath::space::march.
#[test]
fn helix_example_is_the_r5_helix() {
    let v = march_json(&[example("space-helix.toml").as_os_str()], None);
    let (kappa, tau) = (2.0f64, 0.7f64);
    let w = kappa.hypot(tau);
    let (rad, h) = (kappa / (w * w), tau / (w * w));
    let s = v["s"].as_array().unwrap();
    let points = v["point"].as_array().unwrap();
    for (s, p) in s.iter().zip(points) {
        let s = f(s);
        let want = [rad * (w * s).cos(), rad * (w * s).sin(), h * w * s];
        for c in 0..3 {
            assert!(
                (f(&p[c]) - want[c]).abs() < 1e-8,
                "s = {s}: {p} vs {want:?}"
            );
        }
    }
    for k in v["curvature"].as_array().unwrap() {
        assert!((f(k) - kappa).abs() < 1e-8, "{k}");
    }
    for t in v["torsion"].as_array().unwrap() {
        assert!((f(t) - tau).abs() < 1e-8, "{t}");
    }
    for k in v["curvature_rate"].as_array().unwrap() {
        assert!(f(k).abs() < 1e-8, "{k}");
    }
    assert!((f(&v["energy"]) - 2.94).abs() < 1e-8, "{}", v["energy"]);
    assert_eq!(f(&v["torque"]), 0.0);
    assert!((f(&v["force"][2]) - 5.206289658672479).abs() < 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Spatial boundary value problems by finite elements (needs lath::space::fem).

/// The R1 Euler spiral (`lambda = 0.1 + 0.5 s + 1.5 s^2`, `kappa = 0.5 + 3 s`) written in 3D
/// (z = 0): the clamped ends of `examples/euler-spiral.toml` as points, tangents and
/// curvature vectors.
fn r1_space(extra: &str) -> String {
    let end = |s: f64, point: [f64; 2]| {
        let lam: f64 = 0.1 + 0.5 * s + 1.5 * s * s;
        let kap = 0.5 + 3.0 * s;
        let (sn, cs) = lam.sin_cos();
        format!(
            "point = [{:?}, {:?}, 0.0]\ntangent = [{cs:?}, {sn:?}, 0.0]\n\
             curvature = [{:?}, {:?}, 0.0]\n",
            point[0],
            point[1],
            -sn * kap,
            cs * kap
        )
    };
    format!(
        "length = 1.0\nenergy = \"des\"\n{extra}\n[start]\n{}\n[end]\n{}",
        end(0.0, [0.0, 0.0]),
        end(1.0, R1_END)
    )
}

fn solve_file(dir: &Path, name: &str, text: &str, extra: &[&str]) -> Run {
    let file = dir.join(name);
    std::fs::write(&file, text).unwrap();
    let mut args = vec![OsStr::new("solve"), file.as_os_str()];
    args.extend(extra.iter().map(OsStr::new));
    run(args)
}

/// Needs lath::plane::bvp and lath::space::fem.
#[test]
fn r1_in_3d_by_fem_matches_the_plane_solve() {
    let dir = tempfile::tempdir().unwrap();
    let text = r1_space("[solver]\nmethod = \"fem\"\ndegree = 5\nelements = 32\n");
    let r = solve_file(dir.path(), "r1.toml", &text, &[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.stderr, "");
    let space = json(&r.stdout);
    let plane = solve_example("euler-spiral.toml");
    assert_eq!(space["method"], "fem");
    assert_eq!(space["converged"], true);
    assert_eq!(space["energy_kind"], "des");
    assert_eq!(space["torque"], 0.0);
    // Richardson from 16 spans: the true error is near 1.4e-11 (tests/fem.rs in lath)
    let est = f(&space["error_estimate"]);
    assert!(est > 1e-12 && est < 1e-10, "{est}");
    let stretch = f(&space["max_stretch_error"]);
    assert!(stretch < 1e-6, "{stretch}");
    assert_eq!(
        space["nodes"], 37,
        "32 spans of degree 5: 37 control points"
    );
    for key in [
        "length",
        "stiffness",
        "iterations",
        "residual",
        "notes",
        "energy",
        "force",
        "moment0",
        "s",
        "point",
        "tangent",
        "curvature",
        "curvature_vector",
        "curvature_rate",
        "torsion",
        "curvature_torsion",
        "moment",
    ] {
        assert!(space.get(key).is_some(), "{key}");
    }
    let (p2, p3) = (
        plane["point"].as_array().unwrap(),
        space["point"].as_array().unwrap(),
    );
    assert_eq!(p2.len(), 101);
    assert_eq!(p3.len(), 101);
    let mut worst = 0.0f64;
    for (a, b) in p2.iter().zip(p3) {
        worst = worst
            .max((f(&a[0]) - f(&b[0])).abs())
            .max((f(&a[1]) - f(&b[1])).abs())
            .max(f(&b[2]).abs());
    }
    assert!(worst < 1e-8, "position difference {worst}");
    assert!((f(&space["energy"]) - 4.5).abs() < 1e-7);
    for c in 0..3 {
        assert!(f(&space["force"][c]).abs() < 1e-5, "{}", space["force"]);
    }
}

/// Needs lath::space::fem.
#[test]
fn fem_writes_csv_and_a_plan_view_svg() {
    let dir = tempfile::tempdir().unwrap();
    let text = r1_space("samples = 5\n[solver]\nmethod = \"fem\"\nelements = 8\n");
    let r = solve_file(dir.path(), "r1.toml", &text, &["--format", "csv"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(
        lines[0],
        "s,x,y,z,tx,ty,tz,curvature,curvature_rate,torsion,curvature_torsion,mx,my,mz"
    );
    assert_eq!(lines.len(), 6);
    let r = solve_file(dir.path(), "r1.toml", &text, &["--format", "svg", "--comb"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.starts_with("<svg") || r.stdout.starts_with("<?xml"));
    assert!(r.stdout.contains("<path"));
}

/// Needs lath::space::fem.
#[test]
fn a_3d_solve_names_its_solver_keys() {
    let dir = tempfile::tempdir().unwrap();
    // no method: the spatial spectral solver
    let r = solve_file(dir.path(), "none.toml", &r1_space(""), &[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(json(&r.stdout)["method"], "solve");
    let text = r1_space("[solver]\nmethod = \"fem\"\ndegree = 7\n");
    let r = solve_file(dir.path(), "seven.toml", &text, &[]);
    let name = dir.path().join("seven.toml").display().to_string();
    assert_bad_input(&r, &name, "solver.degree: must be 3, 4 or 5, got 7");
    // spectral in the plane is the default, and may be named
    let r = run_with(
        ["solve", "-"],
        Some(&format!(
            r#"{{"length": 1, "solver": {{"method": "spectral"}}, "start": {{"point": [0, 0], "angle": 0.1, "curvature": 0.5}}, "end": {{"point": [{:?}, {:?}], "angle": 2.1, "curvature": 3.5}}}}"#,
            R1_END[0], R1_END[1]
        )),
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(json(&r.stdout)["method"], "solve");
}

/// Needs lath::space::fem.
#[test]
fn fig7_example_solves_and_is_symmetric_in_plan() {
    let r = run([OsStr::new("solve"), example("space-fig7.toml").as_os_str()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.stderr, "");
    let v = json(&r.stdout);
    assert_eq!(v["method"], "fem");
    assert_eq!(v["converged"], true);
    assert_eq!(v["torque"], 30.0);
    assert_eq!(v["nodes"], 29, "24 spans of degree 5");
    let p: Vec<[f64; 3]> = v["point"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| [f(&p[0]), f(&p[1]), f(&p[2])])
        .collect();
    let n = p.len();
    assert_eq!(n, 101);
    assert!((p[0][0] + 0.6).abs() < 1e-12 && (p[n - 1][0] - 0.6).abs() < 1e-12);
    let ymax = p.iter().map(|q| q[1].abs()).fold(0.0, f64::max);
    let zmax = p.iter().map(|q| q[2].abs()).fold(0.0, f64::max);
    assert!(
        zmax > 1e-2,
        "the torque lifts the curve out of its plane: {zmax}"
    );
    // symmetric in plan (x -> -x about the midpoint, reversed) and antisymmetric in elevation
    let (mut plan, mut elev) = (0.0f64, 0.0f64);
    for i in 0..n {
        let (a, b) = (p[i], p[n - 1 - i]);
        plan = plan.max((a[0] + b[0]).abs()).max((a[1] - b[1]).abs());
        elev = elev.max((a[2] + b[2]).abs());
    }
    assert!(plan < 1e-3 * ymax, "plan asymmetry {plan} (max |y| {ymax})");
    assert!(elev < 1e-2 * zmax, "elevation {elev} (max |z| {zmax})");
    // kappa = kappa' = 0 at both ends
    let k = v["curvature"].as_array().unwrap();
    let kr = v["curvature_rate"].as_array().unwrap();
    for i in [0, n - 1] {
        assert!(f(&k[i]) < 1e-8 && f(&kr[i]).abs() < 1e-6);
    }
    assert!(f(&v["max_stretch_error"]) < 1e-5);
}

/// Needs lath::space::fem and lath::space::bvp.
#[test]
fn batch_takes_3d_solve_lines() {
    let fem = r#"{"length": 2, "samples": 3, "solver": {"method": "fem", "degree": 4, "elements": 16}, "start": {"point": [-0.6, 0, 0], "curvature": [0, 0, 0], "curvature_rate": [0, 0, 0]}, "end": {"point": [0.6, 0, 0], "curvature": [0, 0, 0], "curvature_rate": [0, 0, 0]}, "load": {"torque": 5}}"#;
    let no_method = r#"{"length": 2, "start": {"point": [-0.6, 0, 0]}, "end": {"point": [0.6, 0, 0]}, "load": {"torque": 5}}"#;
    let text = format!("{fem}\n{no_method}\n");
    let r = run_with(["batch", "-"], Some(&text));
    assert_eq!(r.code, 0, "{}", r.stderr);
    let lines: Vec<Value> = r.stdout.lines().map(json).collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0]["method"], "fem", "{}", lines[0]);
    assert_eq!(lines[0]["torque"], 5.0);
    assert_eq!(lines[0]["s"].as_array().unwrap().len(), 3);
    assert!(f(&lines[0]["error_estimate"]) > 0.0);
    assert!(f(&lines[0]["max_stretch_error"]) < 1e-4);
    let p = last3(&lines[0], "point");
    assert!((p[0] - 0.6).abs() < 1e-12 && p[1].abs() < 1e-12 && p[2].abs() < 1e-12);
    // no method: the spatial spectral solver (pinned ends under a torque)
    assert_eq!(lines[1]["method"], "solve", "{}", lines[1]);
    assert_eq!(lines[1]["torque"], 5.0);
    let p = last3(&lines[1], "point");
    assert!((p[0] - 0.6).abs() < 1e-9 && p[1].abs() < 1e-9 && p[2].abs() < 1e-9);
}

// ---------------------------------------------------------------------------------------------
// OBJ and DXF polylines, adaptive sampling.

/// The `v` lines of an OBJ file, and the indices of its one `l` line.
fn obj_vertices(text: &str) -> (Vec<[f64; 3]>, Vec<usize>) {
    let mut v = Vec::new();
    let mut l = Vec::new();
    for line in text.lines() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                let xyz: Vec<f64> = words.map(|w| w.parse().unwrap()).collect();
                v.push([xyz[0], xyz[1], xyz[2]]);
            }
            Some("l") => l.extend(words.map(|w| w.parse::<usize>().unwrap())),
            _ => assert!(line.starts_with('#') || line.is_empty(), "{line}"),
        }
    }
    (v, l)
}

fn write_to(dir: &Path, command: &str, problem: &Path, name: &str, extra: &[&str]) -> String {
    let out = dir.join(name);
    let mut args: Vec<&OsStr> = vec![command.as_ref(), problem.as_os_str()];
    args.extend(extra.iter().map(OsStr::new));
    args.push("-o".as_ref());
    args.push(out.as_os_str());
    let r = run(args);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.stdout, "", "-o writes nothing to stdout");
    std::fs::read_to_string(&out).unwrap()
}

/// Needs lath::plane::march and lath::plane::bvp.
#[test]
fn obj_and_dxf_by_extension_are_written_atomically() {
    let dir = tempfile::tempdir().unwrap();
    let spiral = example("march-spiral.toml");
    let obj = write_to(dir.path(), "march", &spiral, "out.obj", &[]);
    let (v, l) = obj_vertices(&obj);
    assert!(obj.starts_with("# lath curve: energy des, length 1.0, "));
    assert_eq!(l, (1..=v.len()).collect::<Vec<_>>());
    let end = v.last().unwrap();
    assert!((end[0] - R1_END[0]).abs() < 1e-8 && (end[1] - R1_END[1]).abs() < 1e-8);
    assert!(v.iter().all(|p| p[2] == 0.0));
    let dxf = write_to(dir.path(), "march", &spiral, "out.dxf", &[]);
    assert!(dxf.contains("$ACADVER\n  1\nAC1009\n"));
    assert!(dxf.contains("  0\nPOLYLINE\n") && dxf.trim_end().ends_with("EOF"));
    assert_eq!(dxf.matches("  0\nVERTEX\n").count(), v.len());
    // The same vertices: JSON's points.
    let j = json(&write_to(dir.path(), "march", &spiral, "out.json", &[]));
    assert_eq!(j["point"].as_array().unwrap().len(), v.len());
    // A spatial march and a finite element solve.
    let space = write_to(
        dir.path(),
        "march",
        &example("space-r6.toml"),
        "r6.obj",
        &[],
    );
    let (v, _) = obj_vertices(&space);
    let end = v.last().unwrap();
    let want = [0.28111919, 0.80339854, 0.21063946];
    assert!((0..3).all(|k| (end[k] - want[k]).abs() < 1e-6), "{end:?}");
    let fig7 = write_to(
        dir.path(),
        "solve",
        &example("space-fig7.toml"),
        "fig7.dxf",
        &[],
    );
    assert!(fig7.contains("  0\nVERTEX\n"));
    // Overwriting is atomic and leaves no temporary files; --format wins over the extension.
    let obj = write_to(
        dir.path(),
        "march",
        &spiral,
        "out.obj",
        &["--format", "obj"],
    );
    assert!(obj.starts_with("# lath curve"));
    assert_eq!(
        entries(dir.path()),
        vec!["fig7.dxf", "out.dxf", "out.json", "out.obj", "r6.obj"]
    );
}

/// Needs lath::plane::march.
#[test]
fn chord_tolerance_refines_every_sampled_format() {
    let dir = tempfile::tempdir().unwrap();
    let problem = example("space-r6.toml");
    let uniform = json(&write_to(dir.path(), "march", &problem, "u.json", &[]));
    let tol = ["--chord-tolerance", "1e-6"];
    let fine = json(&write_to(dir.path(), "march", &problem, "f.json", &tol));
    let n = fine["s"].as_array().unwrap().len();
    assert!(n > uniform["s"].as_array().unwrap().len(), "{n}");
    let csv = write_to(dir.path(), "march", &problem, "f.csv", &tol);
    assert_eq!(csv.lines().count(), n + 1);
    let (v, _) = obj_vertices(&write_to(dir.path(), "march", &problem, "f.obj", &tol));
    assert_eq!(v.len(), n);
    for (p, q) in v.iter().zip(fine["point"].as_array().unwrap()) {
        assert!((0..3).all(|k| p[k] == f(&q[k])));
    }
    let dxf = write_to(dir.path(), "march", &problem, "f.dxf", &tol);
    assert_eq!(dxf.matches("  0\nVERTEX\n").count(), n);
}

#[test]
fn bad_chord_tolerance_exits_2_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.obj");
    let problem = example("march-spiral.toml");
    for bad in ["0", "-1", "-0.5", "NaN", "nan", "inf", "x", ""] {
        for form in [
            vec!["--chord-tolerance".to_string(), bad.to_string()],
            vec![format!("--chord-tolerance={bad}")],
        ] {
            let mut args: Vec<&OsStr> = vec!["march".as_ref(), problem.as_os_str()];
            args.extend(form.iter().map(OsStr::new));
            args.push("-o".as_ref());
            args.push(out.as_os_str());
            let r = run(args);
            assert_eq!(r.code, 2, "{bad}: {}", r.stderr);
            assert_eq!(r.stdout, "");
            assert!(
                r.stderr.contains("--chord-tolerance"),
                "{bad}: {}",
                r.stderr
            );
        }
    }
    // SVG is fitted, not sampled; a tolerance beyond the vertex cap is bad input too.
    let r = run([
        OsStr::new("march"),
        problem.as_os_str(),
        "--format".as_ref(),
        "svg".as_ref(),
        "--chord-tolerance".as_ref(),
        "1e-3".as_ref(),
    ]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr.starts_with("lath: --chord-tolerance: "),
        "{}",
        r.stderr
    );
    let r = run([
        OsStr::new("march"),
        problem.as_os_str(),
        "--chord-tolerance".as_ref(),
        "1e-15".as_ref(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
    assert!(
        r.stderr.starts_with("lath: --chord-tolerance: "),
        "{}",
        r.stderr
    );
    assert!(entries(dir.path()).is_empty());
}

// ---------------------------------------------------------------------------------------------
// lath figures

const FIGURES: [&str; 7] = ["fig1", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8"];

#[test]
fn figures_writes_every_figure_as_well_formed_svg() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("new").join("figures");
    let r = run([OsStr::new("figures"), OsStr::new("--out"), out.as_os_str()]);
    assert_eq!(r.code, 0, "stderr: {}", r.stderr);
    // standard error is not a terminal here: no progress bar, nothing else either
    assert_eq!(r.stderr, "");
    assert_eq!(r.stdout, "");
    let want: Vec<String> = FIGURES.iter().map(|n| format!("{n}.svg")).collect();
    assert_eq!(
        entries(&out),
        want,
        "exactly the figures, no temporary files"
    );
    for name in FIGURES {
        let text = std::fs::read_to_string(out.join(format!("{name}.svg"))).unwrap();
        let doc = roxmltree::Document::parse(&text)
            .unwrap_or_else(|e| panic!("{name}.svg is not XML: {e}"));
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "svg", "{name}");
        for attr in ["width", "height"] {
            let v: f64 = root
                .attribute(attr)
                .unwrap_or_else(|| panic!("{name}: no {attr}"))
                .trim_end_matches("px")
                .parse()
                .unwrap();
            assert!(v > 100.0, "{name}: {attr} {v}");
        }
        // the title and a caption with the parameters are drawn as text
        let number = name.trim_start_matches("fig");
        let texts: String = doc
            .descendants()
            .filter(|n| n.is_text())
            .filter_map(|n| n.text())
            .collect::<Vec<_>>()
            .join(" ");
        assert!(
            texts.contains(&format!("Fig. {number}.")),
            "{name}: {texts}"
        );
        // many drawn elements: the curves are there
        let drawn = doc
            .descendants()
            .filter(|n| matches!(n.tag_name().name(), "polyline" | "path" | "line" | "circle"))
            .count();
        assert!(drawn > 20, "{name}: {drawn} drawn elements");
    }
    let fig6 = std::fs::read_to_string(out.join("fig6.svg")).unwrap();
    assert!(
        fig6.contains("secant"),
        "Fig. 6's caption says how its red curve was found"
    );
}

#[test]
fn figures_as_png() {
    let dir = tempfile::tempdir().unwrap();
    let r = run([
        OsStr::new("figures"),
        OsStr::new("--out"),
        dir.path().as_os_str(),
        OsStr::new("--format"),
        OsStr::new("png"),
    ]);
    assert_eq!(r.code, 0, "stderr: {}", r.stderr);
    assert_eq!(r.stderr, "");
    let want: Vec<String> = FIGURES.iter().map(|n| format!("{n}.png")).collect();
    assert_eq!(entries(dir.path()), want);
    for name in FIGURES {
        let file = std::fs::File::open(dir.path().join(format!("{name}.png"))).unwrap();
        let reader = png::Decoder::new(std::io::BufReader::new(file))
            .read_info()
            .unwrap_or_else(|e| panic!("{name}.png: {e}"));
        let info = reader.info();
        assert!(info.width > 100 && info.height > 100, "{name}");
    }
}

#[test]
fn figures_into_an_impossible_directory_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("plain");
    std::fs::write(&file, "not a directory").unwrap();
    let out = file.join("figures");
    let r = run([OsStr::new("figures"), OsStr::new("--out"), out.as_os_str()]);
    assert_bad_input(
        &r,
        &out.display().to_string(),
        "cannot create the directory: ",
    );
    assert_eq!(entries(dir.path()), vec!["plain".to_string()]);
}

// ---------------------------------------------------------------------------------------------
// lath plot.

#[test]
fn plot_of_a_problem_file_is_svg_on_stdout() {
    // needs lath::plane::bvp
    let file = example("buckled.toml");
    let r = run([OsStr::new("plot"), file.as_os_str(), OsStr::new("--comb")]);
    assert_eq!(r.code, 0, "stderr: {}", r.stderr);
    assert_eq!(r.stderr, "");
    assert!(r.stdout.starts_with("<svg "), "{}", &r.stdout[..100]);
    assert!(r.stdout.trim_end().ends_with("</svg>"));
    for panel in ["curve", "curvature κ", "curvature rate κ′", "moment M"] {
        assert!(
            r.stdout.contains(&format!("\n{panel}\n")),
            "no panel {panel}"
        );
    }
    assert!(r
        .stdout
        .contains("lath solve: des energy, L = 1, 201 samples"));
    assert!(r.stdout.contains("comb: "));
}

#[test]
fn plot_of_a_problem_on_standard_input_is_that_of_its_file() {
    // needs lath::plane::bvp (a problem read once from standard input, then solved)
    let file = example("euler-spiral.toml");
    let from_file = run([OsStr::new("plot"), file.as_os_str()]);
    assert_eq!(from_file.code, 0, "stderr: {}", from_file.stderr);
    let json = r#"{"length": 1.0, "energy": "des", "start": {"point": [0.0, 0.0], "angle": 0.1, "curvature": 0.5}, "end": {"point": [0.5639404407930605, 0.6183675279793057], "angle": 2.1, "curvature": 3.5}}"#;
    let r = run_with(["plot", "-"], Some(json));
    assert_eq!(r.code, 0, "stderr: {}", r.stderr);
    assert_eq!(r.stderr, "");
    assert_eq!(r.stdout, from_file.stdout);
}

#[test]
fn plot_of_json_outputs_plane_and_3d_writes_png_and_svg_files() {
    // needs lath::plane::bvp and lath::plane::march
    let dir = tempfile::tempdir().unwrap();
    let plane = dir.path().join("arch.json");
    let r = run([
        OsStr::new("solve"),
        example("buckled.toml").as_os_str(),
        OsStr::new("-o"),
        plane.as_os_str(),
    ]);
    assert_eq!(r.code, 0, "stderr: {}", r.stderr);
    let png = dir.path().join("arch.PNG");
    let r = run([
        OsStr::new("plot"),
        plane.as_os_str(),
        OsStr::new("-o"),
        png.as_os_str(),
        OsStr::new("--comb"),
    ]);
    assert_eq!(r.code, 0, "stderr: {}", r.stderr);
    assert_eq!(r.stdout, "");
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    // The IHDR chunk: width and height, big-endian (2 columns of 480, 2 rows of 360 and
    // the title and caption bands).
    let width = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let height = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!(width, 960);
    assert!(height > 720 && height < 900, "{height}");

    let space = dir.path().join("helix.json");
    let r = run([
        OsStr::new("march"),
        example("space-helix.toml").as_os_str(),
        OsStr::new("-o"),
        space.as_os_str(),
    ]);
    assert_eq!(r.code, 0, "stderr: {}", r.stderr);
    let svg = dir.path().join("helix.svg");
    let r = run([
        OsStr::new("plot"),
        space.as_os_str(),
        OsStr::new("-o"),
        svg.as_os_str(),
    ]);
    assert_eq!(r.code, 0, "stderr: {}", r.stderr);
    let text = std::fs::read_to_string(&svg).unwrap();
    for panel in [
        "plan (from +z)",
        "elevation (from −y)",
        "isometric (from (1, −1, 1))",
        "torsion τ (none where κ = 0)",
    ] {
        assert!(text.contains(&format!("\n{panel}\n")), "no panel {panel}");
    }
    assert!(text.contains("lath march: des energy, L = 3"));
    assert_eq!(
        entries(dir.path()),
        ["arch.PNG", "arch.json", "helix.json", "helix.svg"]
    );
}

#[test]
fn plot_of_bad_input_exits_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("plot.svg");
    std::fs::write(&out, "keep").unwrap();

    // A result with a null (non-finite) sample: named by its key.
    let result = dir.path().join("result.json");
    std::fs::write(
        &result,
        r#"{"length": 1, "s": [0, null], "point": [[0, 0], [1, 0]]}"#,
    )
    .unwrap();
    let r = run([
        OsStr::new("plot"),
        result.as_os_str(),
        OsStr::new("-o"),
        out.as_os_str(),
    ]);
    assert_bad_input(
        &r,
        &result.display().to_string(),
        "s[1]: invalid type: null",
    );

    // A result missing a key.
    std::fs::write(&result, r#"{"s": [0, 1]}"#).unwrap();
    let r = run([OsStr::new("plot"), result.as_os_str()]);
    assert_bad_input(
        &r,
        &result.display().to_string(),
        "output: missing field `length`",
    );

    // A bad problem file: its key.
    let problem = dir.path().join("bad.toml");
    std::fs::write(
        &problem,
        "length = -1\n[start]\npoint = [0, 0]\nangle = 0\n",
    )
    .unwrap();
    let r = run([
        OsStr::new("plot"),
        problem.as_os_str(),
        OsStr::new("-o"),
        out.as_os_str(),
    ]);
    assert_eq!(r.code, 2, "stderr: {}", r.stderr);
    assert!(r.stderr.contains("length"), "{}", r.stderr);
    assert_eq!(r.stderr.lines().count(), 1);

    // An image format it cannot tell.
    let pdf = dir.path().join("plot.pdf");
    let r = run([
        OsStr::new("plot"),
        example("buckled.toml").as_os_str(),
        OsStr::new("-o"),
        pdf.as_os_str(),
    ]);
    assert_bad_input(
        &r,
        &pdf.display().to_string(),
        "cannot tell the image format from the extension",
    );

    // A missing file.
    let missing = dir.path().join("missing.json");
    let r = run([OsStr::new("plot"), missing.as_os_str()]);
    assert_bad_input(&r, &missing.display().to_string(), "cannot read");

    // Nothing was written, and the old output is untouched.
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep");
    assert_eq!(entries(dir.path()), ["bad.toml", "plot.svg", "result.json"]);
}

// ---------------------------------------------------------------------------------------------
// Every export read back by an independent parser and compared with the solved curve.

/// The cubic segments of the SVG path `id="curve"`: the XML read by roxmltree, the path data
/// (`M x,y C x,y x,y x,y ...`) by a plain parse; only cubics are accepted.
fn svg_cubics(text: &str) -> Vec<[[f64; 2]; 4]> {
    let doc = roxmltree::Document::parse(text).expect("well-formed XML");
    let d = doc
        .descendants()
        .find(|n| n.has_tag_name("path") && n.attribute("id") == Some("curve"))
        .and_then(|n| n.attribute("d"))
        .expect("a curve path");
    let pt = |w: &str| -> [f64; 2] {
        let (x, y) = w.split_once(',').expect("x,y");
        [x.parse().unwrap(), y.parse().unwrap()]
    };
    let mut words = d.split_whitespace();
    let mut at = pt(words.next().unwrap().strip_prefix('M').expect("M first"));
    let mut cubics = Vec::new();
    while let Some(w) = words.next() {
        let p1 = pt(w.strip_prefix('C').expect("only cubics"));
        let p2 = pt(words.next().unwrap());
        let p3 = pt(words.next().unwrap());
        cubics.push([at, p1, p2, p3]);
        at = p3;
    }
    cubics
}

/// The distance from `p` to the polyline through `points` (in the plane of the first two
/// coordinates).
fn polyline_distance(p: [f64; 2], points: &[[f64; 3]]) -> f64 {
    points
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let (ax, ay) = (b[0] - a[0], b[1] - a[1]);
            let (px, py) = (p[0] - a[0], p[1] - a[1]);
            let l2 = ax * ax + ay * ay;
            let t = if l2 > 0.0 {
                ((px * ax + py * ay) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (px - t * ax).hypot(py - t * ay)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The largest distance of the cubics' points (17 on each) from the polyline `points`.
fn svg_deviation(cubics: &[[[f64; 2]; 4]], points: &[[f64; 3]]) -> f64 {
    let mut worst: f64 = 0.0;
    for c in cubics {
        for k in 0..=16 {
            let t = k as f64 / 16.0;
            let u = 1.0 - t;
            let w = [u * u * u, 3.0 * u * u * t, 3.0 * u * t * t, t * t * t];
            let p = [0, 1].map(|j| (0..4).map(|i| w[i] * c[i][j]).sum::<f64>());
            worst = worst.max(polyline_distance(p, points));
        }
    }
    worst
}

/// The points of a JSON result as 3-vectors (z = 0 in the plane).
fn json_points(out: &Value) -> Vec<[f64; 3]> {
    out["point"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let p = p.as_array().unwrap();
            [f(&p[0]), f(&p[1]), p.get(2).map(f).unwrap_or(0.0)]
        })
        .collect()
}

/// The points of a CSV export, after checking its header: `s,x,y,angle,...` in the plane,
/// `s,x,y,z,...` in space.
fn csv_points(text: &str, space: bool) -> Vec<[f64; 3]> {
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let want = if space { "s,x,y,z," } else { "s,x,y,angle," };
    assert!(header.starts_with(want), "{header}");
    lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            let z = if space { v[3].parse().unwrap() } else { 0.0 };
            [v[1].parse().unwrap(), v[2].parse().unwrap(), z]
        })
        .collect()
}

/// The vertices of the one 3D polyline of a DXF export, read by the `dxf` crate.
fn dxf_points(text: &str) -> Vec<[f64; 3]> {
    let drawing = dxf::Drawing::load(&mut text.as_bytes()).expect("a readable DXF");
    assert_eq!(drawing.header.version, dxf::enums::AcadVersion::R12);
    let entities: Vec<&dxf::entities::Entity> = drawing.entities().collect();
    assert_eq!(entities.len(), 1);
    let dxf::entities::EntityType::Polyline(poly) = &entities[0].specific else {
        panic!("not a POLYLINE: {:?}", entities[0].specific);
    };
    assert!(poly.is_3d_polyline());
    poly.vertices()
        .map(|v| [v.location.x, v.location.y, v.location.z])
        .collect()
}

/// The vertices of an OBJ export, in the order of its `l` line (which takes each once).
fn obj_points(text: &str) -> Vec<[f64; 3]> {
    let (v, l) = obj_vertices(text);
    assert_eq!(l, (1..=v.len()).collect::<Vec<_>>());
    v
}

/// An example with its `samples` replaced by `samples`, written to `dir`.
fn with_samples(dir: &Path, name: &str, samples: usize) -> PathBuf {
    let text = std::fs::read_to_string(example(name)).unwrap();
    let body: String = text
        .lines()
        .filter(|l| !l.trim_start().starts_with("samples"))
        .map(|l| format!("{l}\n"))
        .collect();
    let path = dir.join(name);
    std::fs::write(&path, format!("samples = {samples}\n{body}")).unwrap();
    path
}

/// Needs lath::plane::bvp, lath::plane::march and lath::space::fem.
#[test]
fn every_export_reads_back_to_the_solved_curve() {
    let dir = tempfile::tempdir().unwrap();
    for (command, name, space) in [
        ("solve", "euler-spiral.toml", false),
        ("march", "march-spiral.toml", false),
        ("march", "space-r6.toml", true),
        ("solve", "space-fig7.toml", true),
    ] {
        // The truth: the JSON contract, densely sampled.
        let dense = with_samples(dir.path(), name, 2001);
        let truth = json(&write_to(dir.path(), command, &dense, "dense.json", &[]));
        let curve = json_points(&truth);
        let length = f(&truth["length"]);
        // SVG: a few cubics within the stated accuracy of the curve (the dense polyline is
        // within 1e-6 L of it), ending where the curve does (in plan).
        let mut counts = Vec::new();
        for (accuracy, extra) in [(1e-4, vec![]), (1e-6, vec!["--accuracy", "1e-6"])] {
            let svg = write_to(dir.path(), command, &dense, "c.svg", &extra);
            let cubics = svg_cubics(&svg);
            let dev = svg_deviation(&cubics, &curve);
            assert!(
                dev <= (accuracy + 1e-6) * length,
                "{name} at {accuracy}: {dev}"
            );
            let (a, b) = (cubics[0][0], cubics.last().unwrap()[3]);
            let (p, q) = (curve[0], curve.last().unwrap());
            assert!(
                (a[0] - p[0]).abs() < 1e-9 && (a[1] - p[1]).abs() < 1e-9,
                "{name}"
            );
            assert!(
                (b[0] - q[0]).abs() < 1e-9 && (b[1] - q[1]).abs() < 1e-9,
                "{name}"
            );
            counts.push(cubics.len());
        }
        assert!(
            counts[0] <= 8 && counts[1] > counts[0],
            "{name}: {counts:?}"
        );

        // The sampled formats from the problem's own samples: the same points as JSON's.
        let problem = with_samples(dir.path(), name, 41);
        let out = json(&write_to(dir.path(), command, &problem, "c.json", &[]));
        let points = json_points(&out);
        assert_eq!(points.len(), 41, "{name}");
        assert_eq!(out["s"].as_array().unwrap().len(), 41);
        let csv = csv_points(
            &write_to(dir.path(), command, &problem, "c.csv", &[]),
            space,
        );
        let obj = obj_points(&write_to(dir.path(), command, &problem, "c.obj", &[]));
        let dxf = dxf_points(&write_to(dir.path(), command, &problem, "c.dxf", &[]));
        assert_eq!(csv, points, "{name}: CSV");
        assert_eq!(obj, points, "{name}: OBJ");
        assert_eq!(dxf, points, "{name}: DXF");
        // ... and on the curve.
        for p in &points {
            let d = polyline_distance([p[0], p[1]], &curve);
            assert!(d < 1e-9 * length, "{name}: {d}");
        }
        if space {
            assert!(
                points.iter().any(|p| p[2].abs() > 1e-3),
                "{name} is spatial"
            );
        } else {
            assert!(points.iter().all(|p| p[2] == 0.0));
        }

        // Adaptive sampling: at least the samples, and the polyline within the tolerance.
        let tol = 1e-5;
        let fine = ["--chord-tolerance", "1e-5"];
        let obj = obj_points(&write_to(dir.path(), command, &problem, "f.obj", &fine));
        let dxf = dxf_points(&write_to(dir.path(), command, &problem, "f.dxf", &fine));
        assert!(obj.len() > 41, "{name}: {}", obj.len());
        assert_eq!(dxf, obj);
        for p in &curve {
            let d = polyline_distance([p[0], p[1]], &obj);
            assert!(d <= 1.5 * tol * length, "{name}: {d}");
        }
    }
}

/// Needs lath::plane::bvp, lath::plane::march and lath::space::fem.
#[test]
fn batch_writes_every_format_to_its_out_dir() {
    let dir = tempfile::tempdir().unwrap();
    let fem = r#"{"length": 2, "samples": 9, "solver": {"method": "fem", "degree": 4, "elements": 16}, "start": {"point": [-0.6, 0, 0], "curvature": [0, 0, 0], "curvature_rate": [0, 0, 0]}, "end": {"point": [0.6, 0, 0], "curvature": [0, 0, 0], "curvature_rate": [0, 0, 0]}, "load": {"torque": 5}}"#;
    let r6 = r#"{"length": 2, "samples": 9, "start": {"point": [0, 0, 0], "tangent": [1, 0, 0], "frame": [0, 1, 0], "curvature": [0, 0.5, -0.3], "curvature_rate": [0, 1.5, 0.8]}, "load": {"force": [0, 0, 0], "moment": [0, 0, 0], "torque": -0.85}}"#;
    let plane = std::fs::read_to_string(example("batch.jsonl")).unwrap();
    let first_two: Vec<&str> = plane.lines().take(2).collect();
    let text = format!("{}\n{}\n\n{fem}\n{r6}\n", first_two[0], first_two[1]);
    let batch = dir.path().join("b.jsonl");
    std::fs::write(&batch, text).unwrap();
    let lines = [1, 2, 4, 5];
    let space = |n: usize| n >= 4;
    let mut results: Vec<Value> = Vec::new();
    for format in ["json", "csv", "svg", "obj", "dxf"] {
        let out = dir.path().join(format);
        let r = run([
            OsStr::new("batch"),
            batch.as_os_str(),
            "--out-dir".as_ref(),
            out.as_os_str(),
            "--format".as_ref(),
            format.as_ref(),
        ]);
        assert_eq!(r.code, 0, "{}", r.stderr);
        assert_clean_stderr(&r);
        // The JSON lines as without --out-dir, one file per curve beside them.
        results = r.stdout.lines().map(json).collect();
        assert_eq!(results.len(), 4);
        let want: Vec<String> = lines.iter().map(|n| format!("line-{n}.{format}")).collect();
        assert_eq!(entries(&out), want);
        for (n, result) in lines.iter().zip(&results) {
            let text = std::fs::read_to_string(out.join(format!("line-{n}.{format}"))).unwrap();
            let points = json_points(result);
            match format {
                "json" => assert_eq!(json(&text), *result),
                "csv" => assert_eq!(csv_points(&text, space(*n)), points),
                "obj" => assert_eq!(obj_points(&text), points),
                "dxf" => assert_eq!(dxf_points(&text), points),
                _ => {
                    let cubics = svg_cubics(&text);
                    let q = points.last().unwrap();
                    let b = cubics.last().unwrap()[3];
                    assert!((b[0] - q[0]).abs() < 1e-9 && (b[1] - q[1]).abs() < 1e-9);
                }
            }
        }
    }
    let plain = run([OsStr::new("batch"), batch.as_os_str()]);
    let plain: Vec<Value> = plain.stdout.lines().map(json).collect();
    assert_eq!(plain, results);

    // The options of the files, checked as for `lath solve`; -o takes JSON lines only.
    let out = dir.path().join("x");
    let cases: [(&[&str], &str); 5] = [
        (&["--format", "svg"], "--out-dir"),
        (
            &[
                "--out-dir",
                "X",
                "--format",
                "svg",
                "--chord-tolerance",
                "1e-3",
            ],
            "--chord-tolerance",
        ),
        (
            &["--out-dir", "X", "--format", "obj", "--accuracy", "1e-3"],
            "--accuracy",
        ),
        (&["--out-dir", "X", "--format", "csv", "--comb"], "--comb"),
        (&["-o", "X.svg"], "--out-dir DIR --format svg"),
    ];
    for (extra, names) in cases {
        let mut args: Vec<&OsStr> = vec!["batch".as_ref(), batch.as_os_str()];
        for a in extra {
            args.push(match *a {
                "X" => out.as_os_str(),
                "X.svg" => "x.svg".as_ref(),
                a => a.as_ref(),
            });
        }
        let r = run(args);
        assert_eq!(r.code, 2, "{extra:?}: {}", r.stderr);
        assert!(r.stderr.contains(names), "{extra:?}: {}", r.stderr);
        assert_eq!(r.stdout, "");
    }
    assert!(!out.exists());
    assert!(!Path::new("x.svg").exists());
}

// ---------------------------------------------------------------------------------------------
// Reproducible batches (needs lath::plane::bvp, lath::plane::march and the splines).

/// `lath` with `args` and `stdin`, its rayon pool of `threads` threads: the exit code and
/// standard output.
fn run_threads(threads: usize, args: &[&OsStr], stdin: &str) -> (i32, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_lath"))
        .args(args)
        .env("RAYON_NUM_THREADS", threads.to_string())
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
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr, "", "lath {args:?}");
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
    )
}

/// The JSON text `text` without the whitespace outside its strings (a pretty-printed output
/// as the compact line of a batch).
fn compact(text: &str) -> String {
    let (mut out, mut quoted, mut escaped) = (String::new(), false, false);
    for c in text.chars() {
        if quoted {
            out.push(c);
            (quoted, escaped) = match (escaped, c) {
                (true, _) => (true, false),
                (false, '\\') => (true, true),
                (false, '"') => (false, false),
                _ => (true, false),
            };
        } else if c == '"' {
            out.push(c);
            quoted = true;
        } else if !c.is_whitespace() {
            out.push(c);
        }
    }
    out
}

/// Needs lath::plane::bvp, lath::plane::march and the splines.
#[test]
fn batch_lines_are_the_bits_of_their_lone_solves_in_any_order_and_thread_count() {
    let pins = |pins: &[[f64; 2]], extra: &str| {
        let p: Vec<String> = pins
            .iter()
            .map(|q| format!("[{}, {}]", q[0], q[1]))
            .collect();
        format!("{{\"pins\": [{}]{extra}, \"samples\": 9}}", p.join(", "))
    };
    let few = [[0.0, 0.0], [1.0, 0.5], [2.2, 0.4], [3.2, -0.1], [4.3, 0.2]];
    let ring = [[0.0, 0.0], [1.0, -0.2], [1.8, 0.5], [1.2, 1.4], [0.1, 1.0]];
    let r6 = "[1.0, 0.0, 0.3], [0.7071067811865476, 0.7071067811865476, 0.0], \
              [0.0, 1.0, -0.3], [-0.7071067811865476, 0.7071067811865476, 0.0], \
              [-1.0, 0.0, 0.3], [-0.7071067811865476, -0.7071067811865476, 0.0], \
              [0.0, -1.0, -0.3], [0.7071067811865476, -0.7071067811865476, 0.0]";
    // (each line, the command that solves it alone)
    let lines: Vec<(String, &str)> = vec![
        (
            r#"{"length": 1.0, "samples": 7, "start": {"point": [0.0, 0.0], "angle": 0.1, "curvature": 0.5}, "end": {"point": [0.5639404407930605, 0.6183675279793057], "angle": 2.1, "curvature": 3.5}}"#.into(),
            "solve",
        ),
        (
            r#"{"length": 1.0, "samples": 7, "start": {"point": [0.0, 0.0], "angle": 0.1, "curvature": 0.5, "curvature_rate": 3.0}, "load": {"force": [0.0, 0.0], "moment": 0.0}}"#.into(),
            "march",
        ),
        (
            r#"{"length": 2.0, "energy": "elastica", "samples": 5, "start": {"angle": 0.0}, "load": {"force": [-1.0, 0.0], "moment": 0.5}}"#.into(),
            "march",
        ),
        (pins(&GLYPH, ", \"closed\": true"), "solve"),
        (pins(&GLYPH, ", \"closed\": true, \"corners\": [0, 1, 7, 8]"), "solve"),
        (pins(&few, ""), "solve"),
        (pins(&ring, ", \"closed\": true, \"energy\": \"order-2\""), "solve"),
        (pins(&few, ", \"tension\": 2.0"), "solve"),
        (
            format!("{{\"pins\": [{r6}], \"closed\": true, \"samples\": 9}}"),
            "solve",
        ),
        (
            r#"{"length": 3.0, "energy": "des", "samples": 9, "start": {"point": [0.4454342984409799, 0.0, 0.0], "tangent": [0.0, 0.9438583563660173, 0.33035042472810605], "curvature": [-1.9999999999999998, 0.0, 0.0]}, "end": {"point": [0.44422509169116564, 0.03279911796959531, 0.9910512741843182], "tangent": [-0.06950008494044882, 0.9412960932008748, 0.33035042472810605], "curvature": [-1.9945706616933336, -0.14726803968348293, 0.0]}}"#.into(),
            "solve",
        ),
        (
            r#"{"length": 3.0, "energy": "des", "samples": 9, "start": {"point": [0.4454342984409799, 0.0, 0.0], "tangent": [0.0, 2.0, 0.7], "frame": [-1.0, 0.0, 0.0], "curvature": [-2.0, 0.0, 0.0], "curvature_rate": [0.0, -0.46249059461934844, 1.3214016989124244]}, "load": {"force": [0.0, 0.0, 5.206289658672479], "moment": [0.0, 2.319059981591305, 1.849962378477394], "torque": 0.0}}"#.into(),
            "march",
        ),
    ];
    let batch = [OsStr::new("batch"), OsStr::new("-")];
    // each line alone: as `lath solve` / `lath march` prints it (pretty), compacted, and as a
    // batch of one line
    let alone: Vec<String> = lines
        .iter()
        .map(|(line, command)| {
            let (code, out) = run_threads(1, &[OsStr::new(command), OsStr::new("-")], line);
            assert_eq!(code, 0, "{line}");
            let (code, one) = run_threads(1, &batch, &format!("{line}\n"));
            assert_eq!(code, 0, "{line}");
            assert_eq!(
                one,
                format!("{}\n", compact(&out)),
                "lath {command} and a batch of one"
            );
            one
        })
        .collect();
    // the whole batch (each line twice) in order and shuffled, on one and on two threads
    let n = lines.len();
    let forwards: Vec<usize> = (0..2 * n).map(|k| k % n).collect();
    let mut shuffled = forwards.clone();
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    for i in (1..shuffled.len()).rev() {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        shuffled.swap(i, (seed >> 33) as usize % (i + 1));
    }
    let reversed: Vec<usize> = forwards.iter().rev().copied().collect();
    for order in [&forwards, &shuffled, &reversed] {
        let text: String = order.iter().map(|&i| format!("{}\n", lines[i].0)).collect();
        for threads in [1, 2] {
            let (code, out) = run_threads(threads, &batch, &text);
            assert_eq!(code, 0);
            let got: Vec<&str> = out.split_inclusive('\n').collect();
            assert_eq!(got.len(), order.len());
            for (g, &i) in got.iter().zip(order) {
                assert!(
                    *g == alone[i],
                    "line {i} ({} threads, order {order:?}): not the bytes of its lone solve",
                    threads
                );
            }
        }
    }
}
