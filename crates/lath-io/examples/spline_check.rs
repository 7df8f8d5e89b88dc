//! Checks the results of `lath batch` on spline problems (`bench/spline.sh`): are the pins met?
//!
//! ```text
//! cargo run --release -p lath-io --example spline_check -- PROBLEMS.jsonl RESULTS.jsonl [TOL]
//! ```
//!
//! Line by line, the result of problem `i` must be a converged plane result with one `pin_s`
//! per pin and a sample at each `pin_s` exactly, that sample within `TOL` (default 1e-10,
//! relative to the larger side of the pins' bounding box) of its pin. A sample at a pin is the
//! state of the span that starts there, so that alone does not show that the span before it
//! reaches the pin: the problem is therefore also solved here, the result is checked to be the
//! same curve (its `pin_s` and samples to 1e-12 relative), and the end of every span,
//! `eval(s)` just below the `pin_s` where it ends (the last sample for the end of the curve),
//! must be within `TOL` of its pin. Prints one line with the largest errors; exits 1 if a
//! check fails, 2 on bad arguments or files.

use std::collections::HashMap;
use std::process::ExitCode;

use lath::plane::spline::SplineProblem;
use lath::{PlaneCurve, Problem, Solution};
use lath_io::{InputFormat, Output};

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The larger side of the pins' bounding box.
fn size(pins: &[[f64; 2]]) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in pins {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (hi[0] - lo[0]).max(hi[1] - lo[1])
}

#[derive(Default)]
struct Worst {
    /// Samples at the pins (right-sided: the span starting there).
    at_pins: f64,
    /// Ends of the spans (left-sided), from the solve here.
    span_ends: f64,
    /// The result against the solve here.
    same_curve: f64,
    iterations: Vec<usize>,
    nodes: Vec<usize>,
}

fn check_line(
    n: usize,
    problem: &SplineProblem,
    sol: &Solution,
    result: &str,
    tol: f64,
    worst: &mut Worst,
) -> Result<(), String> {
    let value: serde_json::Value =
        serde_json::from_str(result).map_err(|e| format!("line {n}: not JSON: {e}"))?;
    if let Some(e) = value.get("error") {
        return Err(format!("line {n}: the batch failed: {e}"));
    }
    let Output::Plane(out) = Output::from_json(result).map_err(|e| format!("line {n}: {e}"))?
    else {
        return Err(format!("line {n}: not a plane result"));
    };
    if !out.converged {
        return Err(format!("line {n}: not converged"));
    }
    let pins = &problem.pins;
    let scale = size(pins);
    let pin_s = out.pin_s.as_deref().unwrap_or(&[]);
    if pin_s.len() != pins.len() {
        return Err(format!(
            "line {n}: {} pin_s for {} pins",
            pin_s.len(),
            pins.len()
        ));
    }
    for (j, (s, pin)) in pin_s.iter().zip(pins).enumerate() {
        let i = out
            .s
            .iter()
            .position(|v| v == s)
            .ok_or_else(|| format!("line {n}: no sample at pin_s[{j}] = {s}"))?;
        worst.at_pins = worst.at_pins.max(dist(out.point[i], *pin) / scale);
    }
    // The same curve as solved here.
    let curve = sol.curve.as_plane().ok_or("the solve here is not plane")?;
    let sol_pin_s = sol.pin_s.as_deref().ok_or("the solve here has no pin_s")?;
    let length = curve.length();
    for (a, b) in pin_s.iter().zip(sol_pin_s) {
        worst.same_curve = worst.same_curve.max((a - b).abs() / length);
    }
    for (s, p) in out.s.iter().zip(&out.point) {
        worst.same_curve = worst.same_curve.max(dist(*p, curve.eval(*s).point) / scale);
    }
    // Where each span ends: just below the next pin_s, and at the length for the last span.
    let np = pins.len();
    let ends = (1..np)
        .map(|j| (j, sol_pin_s[j].next_down()))
        .chain(problem.closed.then_some((0, length)));
    for (j, s) in ends {
        let miss = dist(curve.eval(s).point, pins[j]) / scale;
        worst.span_ends = worst.span_ends.max(miss);
    }
    // The last sample is the end of the last span: the last pin, or pin 0 again if closed.
    let end_pin = if problem.closed { 0 } else { np - 1 };
    let last = out.point[out.point.len() - 1];
    worst.span_ends = worst.span_ends.max(dist(last, pins[end_pin]) / scale);
    worst.iterations.push(out.iterations);
    worst.nodes.push(out.nodes);
    if worst.at_pins > tol || worst.span_ends > tol {
        return Err(format!(
            "line {n}: a pin is missed by {:.3e} (samples at the pins) / {:.3e} (span ends) \
             relative, more than {tol:e}",
            worst.at_pins, worst.span_ends
        ));
    }
    if worst.same_curve > 1e-12 {
        return Err(format!(
            "line {n}: the result differs from the curve solved here by {:.3e} relative",
            worst.same_curve
        ));
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (problems, results) = match args.as_slice() {
        [p, r] | [p, r, _] => (p, r),
        _ => {
            eprintln!("usage: spline_check PROBLEMS.jsonl RESULTS.jsonl [TOL]");
            return ExitCode::from(2);
        }
    };
    let tol: f64 = match args.get(2).map(|t| t.parse()) {
        None => 1e-10,
        Some(Ok(t)) => t,
        Some(Err(e)) => {
            eprintln!("spline_check: TOL: {e}");
            return ExitCode::from(2);
        }
    };
    let read = |path: &str| {
        std::fs::read_to_string(path).map_err(|e| eprintln!("spline_check: {path}: {e}"))
    };
    let (Ok(problems), Ok(results)) = (read(problems), read(results)) else {
        return ExitCode::from(2);
    };
    let problems: Vec<&str> = problems.lines().filter(|l| !l.trim().is_empty()).collect();
    let results: Vec<&str> = results.lines().collect();
    if problems.len() != results.len() {
        eprintln!(
            "spline_check: {} problems but {} results",
            problems.len(),
            results.len()
        );
        return ExitCode::from(1);
    }
    let mut solved: HashMap<&str, (SplineProblem, Solution)> = HashMap::new();
    let mut worst = Worst::default();
    for (i, (problem, result)) in problems.iter().zip(&results).enumerate() {
        let n = i + 1;
        if !solved.contains_key(problem) {
            let input = match lath_io::parse(problem, InputFormat::Json) {
                Ok(input) => input,
                Err(e) => {
                    eprintln!("spline_check: problem {n}: {e}");
                    return ExitCode::from(2);
                }
            };
            let Problem::Spline(spline) = &input.problem else {
                eprintln!("spline_check: problem {n}: not a spline problem (no pins)");
                return ExitCode::from(2);
            };
            match input.solve() {
                Ok(sol) => solved.insert(problem, (spline.clone(), sol)),
                Err(e) => {
                    eprintln!("spline_check: problem {n}: the solve here failed: {e}");
                    return ExitCode::from(1);
                }
            };
        }
        let (spline, sol) = &solved[problem];
        if let Err(e) = check_line(n, spline, sol, result, tol, &mut worst) {
            eprintln!("spline_check: {e}");
            return ExitCode::from(1);
        }
    }
    let range = |v: &mut Vec<usize>| {
        v.sort_unstable();
        v.dedup();
        format!("{v:?}")
    };
    println!(
        "pins met in {} results: largest miss {:.1e} at the pins' samples, {:.1e} at the span \
         ends (relative to the pins' extent; <= {tol:e}); same curve as solved here to {:.1e}; \
         iterations {}, collocation points per span {}",
        results.len(),
        worst.at_pins,
        worst.span_ends,
        worst.same_curve,
        range(&mut worst.iterations),
        range(&mut worst.nodes)
    );
    ExitCode::SUCCESS
}
