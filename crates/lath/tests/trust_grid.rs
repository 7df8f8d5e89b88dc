//! A seeded slice of the trust survey (`examples/trust_grid.rs`): no family returns a wrong
//! curve. The slice is small while the slowest refusals take seconds (see bench/RESULTS.md);
//! `LATH_TRUST_CASES=200 cargo test --release -p lath --test trust_grid` runs 200 of each.

#[path = "../examples/support/grid.rs"]
#[allow(dead_code)]
mod grid;

use grid::{Family, Tally};

fn slice(family: Family, default: u64) {
    let n = std::env::var("LATH_TRUST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default);
    let t = Tally::of(family, 0..n);
    println!(
        "{}: {n} cases, {} converged, {} refused, {} wrong",
        family.name(),
        t.converged,
        t.refused.len(),
        t.wrong.len()
    );
    for (i, why) in &t.refused {
        println!("  refused #{i}: {why}");
    }
    assert!(t.wrong.is_empty(), "wrong curves: {:?}", t.wrong);
}

#[test]
fn plane_clamped() {
    slice(Family::Plane, 16);
}

#[test]
fn space_clamped() {
    slice(Family::Space, 3);
}

#[test]
fn space_clamped_fem() {
    slice(Family::Fem, 3);
}

#[test]
fn plane_pins() {
    slice(Family::Pins, 40);
}
