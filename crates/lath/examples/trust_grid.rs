//! The trust survey: seeded random problems of four families solved one at a time through
//! `lath::solve`, each judged independently of the solvers' own checks (`support/grid.rs`):
//! how many converged, were refused, or came back wrong, and the time quantiles.
//!
//! ```text
//! cargo run --release -p lath --example trust_grid            # 10^4 plane, 10^3 of the rest
//! cargo run --release -p lath --example trust_grid -- 200     # 200 of each
//! ```
//!
//! Results in `bench/RESULTS.md`; the test suite runs a seeded slice (`tests/trust_grid.rs`).

#[path = "support/grid.rs"]
mod grid;

use grid::{Family, Tally};

fn main() {
    let args: Vec<u64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("a case count"))
        .collect();
    let counts = match args.as_slice() {
        [] => [10_000, 1000, 1000, 1000],
        [n] => [*n; 4],
        [a, b, c, d] => [*a, *b, *c, *d],
        _ => panic!("give no count, one for every family, or four (plane, space, fem, pins)"),
    };
    let families = [Family::Plane, Family::Space, Family::Fem, Family::Pins];
    println!(
        "{:<20} {:>6} {:>9} {:>8} {:>6} {:>9} {:>9} {:>9} {:>9}",
        "family", "cases", "converged", "refused", "wrong", "median", "p99", "max", "total"
    );
    for (family, n) in families.into_iter().zip(counts) {
        let t = Tally::of(family, 0..n);
        let total: std::time::Duration = t.times.iter().sum();
        println!(
            "{:<20} {:>6} {:>9} {:>8} {:>6} {:>9.1?} {:>9.1?} {:>9.1?} {:>9.1?}",
            family.name(),
            n,
            t.converged,
            t.refused.len(),
            t.wrong.len(),
            t.quantile(0.5),
            t.quantile(0.99),
            t.quantile(1.0),
            total
        );
        for (i, why) in t.wrong.iter().take(10) {
            println!("    wrong   #{i}: {why}");
        }
        for (i, why) in t.refused.iter().take(10) {
            println!("    refused #{i}: {why}");
        }
    }
}
