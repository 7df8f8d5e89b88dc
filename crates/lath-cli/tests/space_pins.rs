//! The `lath` binary on spatial pins files (3-vector pins): `lath solve` and `lath batch`.

use serde_json::Value;
use std::process::{Command, Stdio};

fn lath(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_lath"))
        .args(args)
        .stdin(Stdio::null())
        .output()
        .expect("the lath binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn example() -> String {
    format!(
        "{}/../../examples/space-pins.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn solve_writes_the_spatial_spline_with_pin_s_and_span_forces() {
    let (code, stdout, stderr) = lath(&["solve", &example()]);
    assert_eq!(code, 0, "{stderr}");
    let v: Value = serde_json::from_str(&stdout).unwrap();
    let pin_s = v["pin_s"].as_array().unwrap();
    assert_eq!(pin_s.len(), 8);
    assert_eq!(v["span_forces"].as_array().unwrap().len(), 8);
    assert_eq!(v["span_forces"][0].as_array().unwrap().len(), 3);
    assert!(v["converged"].as_bool().unwrap());
    // the curve passes through pin 2 = (0, 1, -0.3) at pin_s[2]: find the sample there
    let s: Vec<f64> = v["s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let target = pin_s[2].as_f64().unwrap();
    let i = s
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - target).abs().total_cmp(&(b.1 - target).abs()))
        .unwrap()
        .0;
    let p: Vec<f64> = v["point"][i]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let ds = (s[i] - target).abs();
    let d = (p[0].powi(2) + (p[1] - 1.0).powi(2) + (p[2] + 0.3).powi(2)).sqrt();
    assert!(d <= ds + 1e-9, "{p:?} at {} vs pin_s {target}", s[i]);
}

#[test]
fn batch_takes_spatial_pins_and_names_bad_keys() {
    let lines =
        "{\"pins\": [[0, 0, 0], [1, 0.5, 0.2], [2, 0.3, -0.4], [3, 0, 0]], \"tension\": 1}\n\
                 {\"pins\": [[0, 0, 0], [1, 0.5]]}\n\
                 {\"pins\": [[0, 0, 0], [1, 0, 0]], \"corners\": [5]}\n";
    let file = std::env::temp_dir().join(format!("lath-space-batch-{}.jsonl", std::process::id()));
    std::fs::write(&file, lines).unwrap();
    let (code, stdout, _) = lath(&["batch", file.to_str().unwrap()]);
    std::fs::remove_file(&file).ok();
    assert_ne!(code, 0);
    let rows: Vec<Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(rows.len(), 3);
    assert_eq!(rows[0]["pin_s"].as_array().unwrap().len(), 4);
    let e1 = rows[1]["error"].as_str().unwrap();
    assert!(
        e1.starts_with("pins:") && e1.contains("pin 1 has 2"),
        "{e1}"
    );
    assert!(rows[2]["error"].as_str().unwrap().starts_with("corners:"));
}

#[test]
fn exports_of_a_spatial_spline() {
    let dir = std::env::temp_dir().join(format!("lath-space-pins-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for ext in ["obj", "dxf", "svg", "csv"] {
        let out = dir.join(format!("saddle.{ext}"));
        let (code, _, stderr) = lath(&["solve", &example(), "-o", out.to_str().unwrap()]);
        assert_eq!(code, 0, "{ext}: {stderr}");
        assert!(std::fs::metadata(&out).unwrap().len() > 100, "{ext}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
