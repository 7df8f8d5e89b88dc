//! Per-line phase times of `lath batch` for plane spline problems, in-process: parse
//! (`lath_io::parse`), solve (`lath::solve`), output (`Output::new`) and JSON
//! (`Output::write_json_line` into a buffer of the last line, as `lath batch` does), in
//! microseconds a line, and the mean JSON line length.
//!
//!     cargo run --release -p lath-io --example phase_time FILE.jsonl
//!
//! Every line must be a plane pins problem that solves (a scratch tool: it panics otherwise).
//! Wall time on a shared machine is noisy: compare builds alternately, or count instructions
//! (valgrind --tool=callgrind).
use std::time::Instant;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let text = std::fs::read_to_string(path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let (mut tp, mut ts, mut to, mut tj) = (0.0, 0.0, 0.0, 0.0);
    let mut total = 0usize;
    let mut buf = Vec::new();
    let t0 = Instant::now();
    for l in &lines {
        let t = Instant::now();
        let input = lath_io::parse(l, lath_io::InputFormat::Json).unwrap();
        let lath::Problem::Spline(_) = &input.problem else {
            panic!("not a plane spline problem")
        };
        let t1 = Instant::now();
        let sol = lath::solve(&input.problem, &input.params).unwrap();
        let t2 = Instant::now();
        let out = lath_io::Output::new(&sol, input.samples);
        assert!(out.is_finite());
        let t3 = Instant::now();
        buf.clear();
        out.write_json_line(&mut buf);
        let t4 = Instant::now();
        total += buf.len();
        tp += (t1 - t).as_secs_f64();
        ts += (t2 - t1).as_secs_f64();
        to += (t3 - t2).as_secs_f64();
        tj += (t4 - t3).as_secs_f64();
    }
    let all = t0.elapsed().as_secs_f64();
    let k = lines.len() as f64 * 1e-6;
    println!(
        "per line us: parse {:.1} solve {:.1} output {:.1} json {:.1} all {:.1} (json bytes {})",
        tp / k,
        ts / k,
        to / k,
        tj / k,
        all / k,
        total / lines.len()
    );
}
