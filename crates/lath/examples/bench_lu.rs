//! In-process timing of the factorisation and solve (`Lu::refactor` + `Lu::solve`) of the span
//! systems the spline solvers produce, the present `Lu` side by side with the previous one
//! (`OldLu` below: one `Vec` per row, multipliers listed per column): `cargo run --release -p
//! lath --example bench_lu [rounds] [case]` (`case`: a part of the case names to run only
//! those). The matrices are the Jacobians of the last Newton step of a solve (captured with
//! `linear::capture`): libspiro's 15-point glyph closed (smooth, and with corners at pins 0,
//! 1, 7, 8; DES and order 2), open with free and with given length, and a closed spatial
//! spline (8 pins on a saddle). Prints the median (and minimum) over `rounds` rounds (old and
//! new interleaved, 5 calls a round) of the time a factor + solve, and the largest difference
//! of the two solutions.

use lath::space::spline::{solve as space_solve, Params as SpaceParams, SpaceSplineProblem};
use lath::space::DVec3;
use lath::spline::linear::{capture, Lu, Matrix};
use lath::spline::{solve, Params, SplineProblem};
use lath::Energy;
use std::f64::consts::TAU;
use std::time::Instant;
#[path = "../tests/glyph/mod.rs"]
mod glyph;
use glyph::GLYPH;

/// The factorisation before the flat storage (for comparison).
#[derive(Default)]
struct OldLu {
    n: usize,
    pivots: Vec<usize>,
    first: Vec<usize>,
    last: Vec<usize>,
    rows: Vec<Vec<f64>>,
    mults: Vec<(usize, f64)>,
    starts: Vec<usize>,
    order: Vec<usize>,
    active: Vec<usize>,
    vals: Vec<f64>,
    y: Vec<f64>,
}

impl OldLu {
    fn refactor(&mut self, a: &Matrix) -> bool {
        let n = a.size();
        self.n = n;
        self.first.clear();
        self.last.clear();
        self.rows.resize_with(n, Vec::new);
        let mut scale = 0.0f64;
        for r in 0..n {
            let (f, row) = a.row(r);
            if row.is_empty() {
                return false;
            }
            scale = row.iter().fold(scale, |m, v| m.max(v.abs()));
            self.first.push(f);
            self.last.push(f + row.len() - 1);
            self.rows[r].clear();
            self.rows[r].extend_from_slice(row);
        }
        self.order.clear();
        self.order.extend(0..n);
        let first = &self.first;
        self.order.sort_by_key(|&r| first[r]);
        self.pivots.clear();
        self.mults.clear();
        self.starts.clear();
        self.active.clear();
        let mut next = 0;
        for k in 0..n {
            while next < n && self.first[self.order[next]] <= k {
                self.active.push(self.order[next]);
                next += 1;
            }
            self.vals.clear();
            let mut big = 0.0f64;
            for &r in &self.active {
                let v = self.rows[r].get(k - first[r]).copied().unwrap_or(0.0);
                big = big.max(v.abs());
                self.vals.push(v);
            }
            if big <= 1e-300 || big <= scale * 1e-15 {
                return false;
            }
            let mut pick = 0;
            let mut reach = usize::MAX;
            for (i, (&r, v)) in self.active.iter().zip(&self.vals).enumerate() {
                if v.abs() >= 0.01 * big && self.last[r] < reach {
                    reach = self.last[r];
                    pick = i;
                }
            }
            let p = self.active.swap_remove(pick);
            let piv = self.vals.swap_remove(pick);
            self.pivots.push(p);
            self.starts.push(self.mults.len());
            let prow = std::mem::take(&mut self.rows[p]);
            let (fp, lp) = (first[p], self.last[p]);
            let tail = &prow[k + 1 - fp..];
            for (&r, &v) in self.active.iter().zip(&self.vals) {
                if v == 0.0 {
                    continue;
                }
                let l = v / piv;
                self.mults.push((r, l));
                let fr = first[r];
                let row = &mut self.rows[r];
                if row.len() < lp + 1 - fr {
                    row.resize(lp + 1 - fr, 0.0);
                }
                for (x, pv) in row[k + 1 - fr..=lp - fr].iter_mut().zip(tail) {
                    *x -= l * pv;
                }
                if lp > self.last[r] {
                    self.last[r] = lp;
                }
            }
            self.rows[p] = prow;
        }
        self.starts.push(self.mults.len());
        true
    }

    fn solve(&mut self, b: &mut [f64]) {
        let n = self.n;
        for k in 0..n {
            let bk = b[self.pivots[k]];
            if bk != 0.0 {
                for &(r, l) in &self.mults[self.starts[k]..self.starts[k + 1]] {
                    b[r] -= l * bk;
                }
            }
        }
        self.y.clear();
        self.y.extend(self.pivots.iter().map(|&p| b[p]));
        for k in (0..n).rev() {
            let p = self.pivots[k];
            let (row, f) = (&self.rows[p], self.first[p]);
            let mut s = self.y[k];
            for c in k + 1..=self.last[p].max(k) {
                s -= row[c - f] * b[c];
            }
            b[k] = s / row[k - f];
        }
    }
}

/// Median and minimum of `rounds` timings (ns a call) of `reps` calls of `f` and of `g`,
/// interleaved (round by round) so that a load on the machine hits both alike.
fn time_pair(
    rounds: usize,
    reps: usize,
    mut f: impl FnMut(),
    mut g: impl FnMut(),
) -> [(f64, f64); 2] {
    let mut t = [Vec::new(), Vec::new()];
    for _ in 0..rounds {
        for (i, h) in [&mut f as &mut dyn FnMut(), &mut g].into_iter().enumerate() {
            let s = Instant::now();
            for _ in 0..reps {
                h();
            }
            t[i].push(s.elapsed().as_secs_f64() * 1e9 / reps as f64);
        }
    }
    t.map(|mut v| {
        v.sort_by(f64::total_cmp);
        (v[v.len() / 2], v[0])
    })
}

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(2000);
    let plane = |closed: bool, corners: Vec<usize>, energy: Energy, length: Option<f64>| {
        let p = SplineProblem {
            pins: GLYPH.to_vec(),
            closed,
            corners,
            energy,
            length,
            ..SplineProblem::default()
        };
        let (sol, mats) = capture(|| solve(&p, &Params::default()));
        (sol.map(|s| s.length).map_err(|e| e.to_string()), mats)
    };
    let open = plane(false, vec![], Energy::DES, None);
    let open_len = open.0.clone().unwrap_or(1.0);
    let saddle: Vec<DVec3> = (0..8)
        .map(|i| {
            let t = TAU * i as f64 / 8.0;
            DVec3::new(t.cos(), t.sin(), 0.3 * (2.0 * t).cos())
        })
        .collect();
    let space = {
        let p = SpaceSplineProblem {
            pins: saddle,
            closed: true,
            ..SpaceSplineProblem::default()
        };
        let (sol, mats) = capture(|| space_solve(&p, &SpaceParams::default()));
        (sol.map(|s| s.length).map_err(|e| e.to_string()), mats)
    };
    let cases = [
        (
            "glyph closed smooth, DES",
            plane(true, vec![], Energy::DES, None),
        ),
        (
            "glyph closed corners [0,1,7,8], DES",
            plane(true, vec![0, 1, 7, 8], Energy::DES, None),
        ),
        (
            "glyph closed smooth, order 2",
            plane(true, vec![], Energy::Order(2), None),
        ),
        ("glyph open, DES", open),
        (
            "glyph open, given length 1.001 x free, DES",
            plane(false, vec![], Energy::DES, Some(1.001 * open_len)),
        ),
        ("saddle 8 pins closed, 3D", space),
    ];
    let only = std::env::args().nth(2).unwrap_or_default();
    for (name, (sol, mats)) in cases {
        if !name.contains(&only) {
            continue;
        }
        if let Err(e) = sol {
            println!("{name}: solve failed ({e}), skipped");
            continue;
        }
        let Some(a) = mats.last() else {
            println!("{name}: no matrix captured");
            continue;
        };
        let n = a.size();
        let b: Vec<f64> = (0..n).map(|i| (0.37 * i as f64).sin()).collect();
        let (mut old, mut new) = (OldLu::default(), Lu::default());
        if std::env::var_os("LUPROF").is_some() {
            let mut x = b.clone();
            for _ in 0..300000 {
                x.copy_from_slice(&b);
                new.refactor(std::hint::black_box(a));
                new.solve(&mut x);
            }
            return;
        }
        let (mut x_old, mut x) = (b.clone(), b.clone());
        let [(t_old, m_old), (t_new, m_new)] = time_pair(
            rounds,
            5,
            || {
                x_old.copy_from_slice(&b);
                assert!(old.refactor(std::hint::black_box(a)));
                old.solve(&mut x_old);
            },
            || {
                x.copy_from_slice(&b);
                assert!(new.refactor(std::hint::black_box(a)));
                new.solve(&mut x);
            },
        );
        let scale = x_old.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let diff = x
            .iter()
            .zip(&x_old)
            .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()));
        println!(
            "{name}: n = {n}, {} matrices a solve; factor + solve median (min) old {:.2} \
             ({:.2}) us, new {:.2} ({:.2}) us: {:.1}x; solutions differ by {:.1e} (relative \
             to max |x| = {scale:.1e})",
            mats.len(),
            t_old * 1e-3,
            m_old * 1e-3,
            t_new * 1e-3,
            m_new * 1e-3,
            t_old / t_new,
            diff / scale,
        );
    }
}
