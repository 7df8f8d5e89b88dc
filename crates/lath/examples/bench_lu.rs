//! In-process timing of the factorisation and solve (`Lu::refactor` + `Lu::solve`) of the span
//! systems the spline solvers produce, the present `Lu` (which replays the elimination it
//! recorded) side by side with the previous one (`OldLu` below, threshold pivoting every step
//! each time): `cargo run --release -p lath --features bench-internals --example bench_lu [rounds] [case]` (`case`: a
//! part of the case names to run only those). The matrices are the Jacobians of the Newton
//! steps of a solve (captured with `linear::capture`): libspiro's 15-point glyph closed
//! (smooth, and with corners at pins 0, 1, 7, 8; DES and order 2), open with free and with
//! given length, and a closed spatial spline (8 pins on a saddle). Prints, over `rounds`
//! rounds (old and new interleaved), the median (and minimum) time of a factor + solve: of
//! the last matrix again and again (5 calls a round; the new one replays it), then of the
//! solve's matrices in turn by one `Lu` each (as the Newton steps of a batch use it: a round
//! a pass over them), with the counts of replayed, resumed (replayed up to a pivot that
//! failed, then factored in full from there) and full factorisations; and the largest
//! difference of the two solutions. `LUPROF=count` (and `LUSEQ` for the matrices in turn):
//! only the new one, `count` times, for a profiler.

use lath::numerics::linear::{capture, Lu};
use lath::plane::spline::{solve, Params, SplineProblem};
use lath::space::spline::{solve as space_solve, Params as SpaceParams, SpaceSplineProblem};
use lath::space::DVec3;
use lath::Energy;
use std::f64::consts::TAU;
use std::time::Instant;
#[path = "../tests/glyph/mod.rs"]
mod glyph;
use glyph::GLYPH;

/// The factorisation before the recorded elimination (commit 44df77f, for comparison): the
/// flat buffer with threshold pivoting and a border, every step of it each time.
mod old {
    use lath::numerics::linear::Matrix;

    /// Zero columns after each row of `OldLu`'s buffer: the updates and dot products run over
    /// fixed widths `4`, `8` or `16` (loops of constant length, unrolled and vectorised, instead
    /// of the few entries a step of a narrow band has; wider ones measured no faster), reading
    /// zeros past a row's band.
    const PAD: usize = 16;

    /// The factors of `P A = L U` with the rows left in place, in one dense row-major buffer
    /// (rows of `n` rounded up to a multiple of 4 plus `PAD` entries) of which each row holds
    /// only its band `first[r]..=last[r]`, zero elsewhere (the band grows with the fill): pivot
    /// `k` is row `pivots[k]`; its entries in columns `first..k` are its multipliers (row `k` of
    /// `L`, zero where it was not eliminated), those from column `k` on row `k` of `U`. Rows
    /// join the elimination at their first column; the pivot of column `k` is, of the active
    /// rows within a factor `10` of the column's largest entry (threshold partial pivoting),
    /// the one whose band ends first, so that a wrap row of a cyclic band, or the dense `H` row,
    /// is chosen only when needed. The work is the band's: `O(m b^2)` plus `O(m b)` per row that
    /// fills to a far column, with no allocation once the buffers have their size.
    #[derive(Clone, Debug, Default)]
    pub struct OldLu {
        n: usize,
        w: Vec<f64>,
        first: Vec<usize>,
        last: Vec<usize>,
        /// The border: columns `nb..n` (`n`: none).
        nb: usize,
        /// Each row's last column before the border (zero from there to `nb`; kept only with a
        /// border, and for the rows that reach it).
        lastb: Vec<usize>,
        pivots: Vec<usize>,
        /// `1 / U_kk`.
        inv: Vec<f64>,
        // scratch
        order: Vec<usize>,
        count: Vec<usize>,
        active: Vec<usize>,
        y: Vec<f64>,
    }

    /// Row `p` (read) and row `r` (written) of the row-major buffer `w` with rows of length `s`.
    fn two_rows(w: &mut [f64], s: usize, p: usize, r: usize) -> (&[f64], &mut [f64]) {
        if p < r {
            let (a, b) = w.split_at_mut(r * s);
            (&a[p * s..(p + 1) * s], &mut b[..s])
        } else {
            let (a, b) = w.split_at_mut(p * s);
            (&b[..s], &mut a[r * s..(r + 1) * s])
        }
    }

    /// The active rows, the buffer and its row length, the step `k` and `1 / pivot`.
    type Step<'a> = (&'a [usize], &'a mut [f64], usize, usize, f64);

    /// Step `k` of the elimination with pivot row `p` ending at `lp`, `lp - k <= W` (or with
    /// `border`, its band ending at `lbp`, `lbp - k <= W`, and its border from `nb` within
    /// `PAD`): each active row with an entry in column `k` gets its multiplier there and loses
    /// its multiple of the pivot row over the `W` columns after `k` (and the border; the pivot
    /// row's pieces copied once, zero past their ends).
    #[inline(always)]
    fn eliminate<const W: usize, const B: bool>(
        (active, w, s, k, inv): Step,
        p: usize,
        (last, lastb, lp, lbp): Ends,
        border: Option<usize>,
    ) {
        let mut seg = [0.0f64; W];
        seg.copy_from_slice(&w[p * s + k + 1..p * s + k + 1 + W]);
        let mut bseg = [0.0f64; PAD];
        if let (true, Some(nb)) = (B, border) {
            bseg.copy_from_slice(&w[p * s + nb..p * s + nb + PAD]);
        }
        for &r in active {
            let row = &mut w[r * s + k..r * s + k + 1 + W];
            let v = row[0];
            if v == 0.0 {
                continue;
            }
            let l = v * inv;
            row[0] = l;
            last[r] = last[r].max(lp);
            if B {
                lastb[r] = lastb[r].max(lbp);
            }
            let x: &mut [f64; W] = (&mut row[1..]).try_into().unwrap();
            for i in 0..W {
                x[i] -= l * seg[i];
            }
            if let (true, Some(nb)) = (B, border) {
                let x: &mut [f64; PAD] = (&mut w[r * s + nb..r * s + nb + PAD]).try_into().unwrap();
                for i in 0..PAD {
                    x[i] -= l * bseg[i];
                }
            }
        }
    }

    /// [`eliminate`] for a pivot row reaching more than 16 columns past `k` (in one piece).
    fn eliminate_long((active, w, s, k, inv): Step, p: usize, (last, lastb, lp, lbp): Ends) {
        for &r in active {
            let v = w[r * s + k];
            if v == 0.0 {
                continue;
            }
            let l = v * inv;
            let (prow, row) = two_rows(w, s, p, r);
            row[k] = l;
            last[r] = last[r].max(lp);
            lastb[r] = lastb[r].max(lbp);
            for (x, pv) in row[k + 1..=lp].iter_mut().zip(&prow[k + 1..=lp]) {
                *x -= l * pv;
            }
        }
    }

    /// The row ends: `last`, `lastb` (kept only with a border: `B`), and those of the pivot
    /// row.
    type Ends<'a> = (&'a mut [usize], &'a mut [usize], usize, usize);

    /// Whether the pivot row of step `k`, ending at `lp` and its band at `lbp`, is eliminated in
    /// two pieces, band (fixed width up to 16 from `k`, short of the border) and border (fixed
    /// width `PAD`).
    fn split(k: usize, nb: usize, lp: usize, lbp: usize) -> bool {
        k < nb && lp >= nb && lbp + PAD < nb && lbp <= k + 16 && lp < nb + PAD
    }

    /// `a[..W] . b[..W]`.
    #[inline(always)]
    fn dot_w<const W: usize>(a: &[f64], b: &[f64]) -> f64 {
        let a: &[f64; W] = a[..W].try_into().unwrap();
        let b: &[f64; W] = b[..W].try_into().unwrap();
        let mut s = [0.0f64; 4];
        for i in 0..W {
            s[i % 4] += a[i] * b[i];
        }
        (s[0] + s[1]) + (s[2] + s[3])
    }

    /// `a[..len] . b[..len]`, over the next fixed width (the slices hold at least `PAD` entries,
    /// those of `a` past `len` zero), in four partial sums.
    #[inline]
    fn dot(a: &[f64], b: &[f64], len: usize) -> f64 {
        match len {
            0 => 0.0,
            1..=4 => dot_w::<4>(a, b),
            5..=8 => dot_w::<8>(a, b),
            9..=16 => dot_w::<16>(a, b),
            _ => dot_exact(&a[..len], &b[..len]),
        }
    }

    /// `a . b` (equal lengths), in four partial sums.
    fn dot_exact(a: &[f64], b: &[f64]) -> f64 {
        let mut s = [0.0f64; 4];
        let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
        let tail: f64 = ca
            .remainder()
            .iter()
            .zip(cb.remainder())
            .map(|(x, y)| x * y)
            .sum();
        for (x, y) in ca.zip(cb) {
            for i in 0..4 {
                s[i] += x[i] * y[i];
            }
        }
        (s[0] + s[1]) + (s[2] + s[3]) + tail
    }

    impl OldLu {
        /// Factors `a` (left as it is); `false` if an entry is not finite or a pivot vanishes (the
        /// largest entry of a column among the candidate rows is below `1e-15` times the largest
        /// entry of `a`, or `1e-300`: the matrix is singular to working precision).
        pub fn refactor(&mut self, a: &Matrix) -> bool {
            let n = a.size();
            // rows of a multiple of 4 entries, at least PAD past the last column
            let s = n.div_ceil(4) * 4 + PAD;
            if self.n != n || self.w.len() != n * s {
                self.w.clear();
                self.w.resize(n * s, 0.0);
            } else {
                // back to zero: the previous bands (and what the fixed widths may have written),
                // from a multiple of 4 on in fours
                let nb = self.nb;
                for (r, &f) in self.first.iter().enumerate() {
                    let l = self.last[r];
                    let lb = if l >= nb { self.lastb[r] } else { l };
                    let row = &mut self.w[r * s..(r + 1) * s];
                    let end = (lb.max(f) + PAD).div_ceil(4).min(s / 4) * 4;
                    for q in row[f / 4 * 4..end].chunks_exact_mut(4) {
                        q.copy_from_slice(&[0.0; 4]);
                    }
                    if l >= nb {
                        for q in row[nb / 4 * 4..].chunks_exact_mut(4) {
                            q.copy_from_slice(&[0.0; 4]);
                        }
                    }
                }
            }
            self.n = n;
            self.first.clear();
            self.last.clear();
            self.count.clear();
            self.count.resize(n + 1, 0);
            // the largest |entry| in four running maxima, and whether one is not finite
            let mut big4 = [0.0f64; 4];
            let mut bad = false;
            for r in 0..n {
                let (f, row) = a.row(r);
                if row.is_empty() {
                    self.first.push(r);
                    self.last.push(r);
                    bad = true;
                    continue;
                }
                let dst = &mut self.w[r * s + f..r * s + f + row.len()];
                let (mut d4, mut s4) = (dst.chunks_exact_mut(4), row.chunks_exact(4));
                for (d, v) in (&mut d4).zip(&mut s4) {
                    let v: &[f64; 4] = v.try_into().unwrap();
                    d.copy_from_slice(v);
                    for i in 0..4 {
                        let x = v[i].abs();
                        bad |= !x.is_finite();
                        big4[i] = if x > big4[i] { x } else { big4[i] };
                    }
                }
                for (d, v) in d4.into_remainder().iter_mut().zip(s4.remainder()) {
                    *d = *v;
                    let x = v.abs();
                    bad |= !x.is_finite();
                    big4[0] = if x > big4[0] { x } else { big4[0] };
                }
                self.first.push(f);
                self.last.push(f + row.len() - 1);
                self.count[f + 1] += 1;
            }
            if bad {
                // what to clear next time: the rows as copied
                self.nb = n;
                self.lastb.clear();
                self.lastb.extend_from_slice(&self.last);
                return false;
            }
            let scale = big4.iter().fold(0.0f64, |m, &v| if v > m { v } else { m });
            // the rows by first column (a counting sort)
            for f in 0..n {
                self.count[f + 1] += self.count[f];
            }
            self.order.clear();
            self.order.resize(n, 0);
            for r in 0..n {
                let f = self.first[r];
                self.order[self.count[f]] = r;
                self.count[f] += 1;
            }
            self.pivots.clear();
            self.inv.clear();
            self.active.clear();
            self.border(s);
            let nb = self.nb;
            let (w, first, last, lastb) =
                (&mut self.w, &self.first, &mut self.last, &mut self.lastb);
            let mut next = 0;
            for k in 0..n {
                while next < n && first[self.order[next]] <= k {
                    self.active.push(self.order[next]);
                    next += 1;
                }
                // an active row ends at `k - 1` at the earliest (it starts at or before `k` and
                // its band reaches each pivot column): extend it by the zero it holds there
                let (mut b0, mut b1) = (0.0f64, 0.0f64);
                if nb < n {
                    for &r in &self.active {
                        lastb[r] = lastb[r].max(k);
                    }
                }
                for pair in self.active.chunks(2) {
                    last[pair[0]] = last[pair[0]].max(k);
                    let x = w[pair[0] * s + k].abs();
                    b0 = if x > b0 { x } else { b0 };
                    if let Some(&r) = pair.get(1) {
                        last[r] = last[r].max(k);
                        let x = w[r * s + k].abs();
                        b1 = if x > b1 { x } else { b1 };
                    }
                }
                let big = if b0 > b1 { b0 } else { b1 };
                if big <= 1e-300 || big <= scale * 1e-15 {
                    return false;
                }
                let mut pick = 0;
                let mut reach = usize::MAX;
                for (i, &r) in self.active.iter().enumerate() {
                    if w[r * s + k].abs() >= 0.1 * big && last[r] < reach {
                        reach = last[r];
                        pick = i;
                    }
                }
                let p = self.active.swap_remove(pick);
                let (lp, lbp) = (last[p], lastb[p]);
                let inv = 1.0 / w[p * s + k];
                self.pivots.push(p);
                self.inv.push(inv);
                let act = &self.active[..];
                let ends: Ends = (&mut last[..], &mut lastb[..], lp, lbp);
                // a pivot row reaching the border: its band and its border apart
                if split(k, nb, lp, lbp) {
                    let b = Some(nb);
                    match lbp - k {
                        0 => eliminate::<0, true>((act, &mut w[..], s, k, inv), p, ends, b),
                        1..=4 => eliminate::<4, true>((act, &mut w[..], s, k, inv), p, ends, b),
                        5..=8 => eliminate::<8, true>((act, &mut w[..], s, k, inv), p, ends, b),
                        _ => eliminate::<16, true>((act, &mut w[..], s, k, inv), p, ends, b),
                    }
                    continue;
                }
                if nb < n {
                    match lp - k {
                        0 => eliminate::<0, true>((act, &mut w[..], s, k, inv), p, ends, None),
                        1..=4 => eliminate::<4, true>((act, &mut w[..], s, k, inv), p, ends, None),
                        5..=8 => eliminate::<8, true>((act, &mut w[..], s, k, inv), p, ends, None),
                        9..=16 => {
                            eliminate::<16, true>((act, &mut w[..], s, k, inv), p, ends, None)
                        }
                        _ => eliminate_long((act, &mut w[..], s, k, inv), p, ends),
                    }
                    continue;
                }
                match lp - k {
                    0 => eliminate::<0, false>((act, &mut w[..], s, k, inv), p, ends, None),
                    1..=4 => eliminate::<4, false>((act, &mut w[..], s, k, inv), p, ends, None),
                    5..=8 => eliminate::<8, false>((act, &mut w[..], s, k, inv), p, ends, None),
                    9..=16 => eliminate::<16, false>((act, &mut w[..], s, k, inv), p, ends, None),
                    _ => eliminate_long((act, &mut w[..], s, k, inv), p, ends),
                }
            }
            true
        }

        /// Chooses the border `nb..n` (the columns far from the band that rows reach: those of
        /// the last span, which the wrap rows of a closed curve couple to the first; the `H`
        /// column of a given length) and each row's band end `lastb` before it. A row longer than
        /// `n / 2` reaches the border from the last of its two adjacent zeros; `nb` is the least
        /// over such rows (none, or a border wider than `n / 2`: no border). The factors are the
        /// same for any border: it only saves the updates of the zeros between band and border.
        fn border(&mut self, s: usize) {
            let n = self.n;
            let w = &self.w;
            let mut nb = n;
            for (r, (&f, &l)) in self.first.iter().zip(&self.last).enumerate() {
                if l + 1 - f > n / 2 {
                    let row = &w[r * s..];
                    let mut c = l;
                    while c > f + 1 && !(row[c - 1] == 0.0 && row[c - 2] == 0.0) {
                        c -= 1;
                    }
                    nb = nb.min(c);
                }
            }
            if nb < n / 2 {
                nb = n;
            }
            self.nb = nb;
            self.lastb.clear();
            for (r, (&f, &l)) in self.first.iter().zip(&self.last).enumerate() {
                let mut c = l;
                if l >= nb && f < nb {
                    c = nb - 1;
                    let row = &w[r * s..];
                    while c > f && row[c] == 0.0 {
                        c -= 1;
                    }
                }
                self.lastb.push(c);
            }
        }

        /// Solves `A x = b` in place with the factors.
        pub fn solve(&mut self, b: &mut [f64]) {
            let n = self.n;
            let s = n.div_ceil(4) * 4 + PAD;
            let w = &self.w;
            // L y = P b, row by row: y_k = b[pivots[k]] - (multipliers of row k) . y, the term of
            // y_(k-1) last (the chain from one row to the next is then one product and one
            // difference), the others over a fixed width ending at k - 1 where it fits (the
            // entries before the row's first are zero)
            self.y.clear();
            self.y.resize(n + PAD, 0.0);
            for k in 0..n {
                let p = self.pivots[k];
                let f = self.first[p];
                if f == k {
                    self.y[k] = b[p];
                    continue;
                }
                let rest = k - 1 - f;
                let width = match rest {
                    0 => 0,
                    1..=4 => 4,
                    5..=8 => 8,
                    9..=16 => 16,
                    _ => rest,
                };
                let t = if width < k {
                    dot(&w[p * s + k - 1 - width..], &self.y[k - 1 - width..], width)
                } else {
                    dot_exact(&w[p * s + f..p * s + k - 1], &self.y[f..k - 1])
                };
                self.y[k] = (b[p] - t) - w[p * s + k - 1] * self.y[k - 1];
            }
            // U x = y, in place in y, the term of x_(k+1) last
            for k in (0..n).rev() {
                let p = self.pivots[k];
                let (l, lb, nb) = (self.last[p], self.lastb[p], self.nb);
                if l == k {
                    self.y[k] *= self.inv[k];
                    continue;
                }
                let (y, x) = self.y.split_at_mut(k + 1);
                let t = if split(k, nb, l, lb) {
                    dot(&w[p * s + k + 2..], &x[1..], lb.max(k + 1) - k - 1)
                        + dot(&w[p * s + nb..], &x[nb - k - 1..], l + 1 - nb)
                } else {
                    dot(&w[p * s + k + 2..], &x[1..], l - k - 1)
                };
                y[k] = ((y[k] - t) - w[p * s + k + 1] * x[0]) * self.inv[k];
            }
            b.copy_from_slice(&self.y[..n]);
        }
    }
}
use old::OldLu;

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
        if let Some(count) = std::env::var("LUPROF")
            .ok()
            .and_then(|v| v.parse::<usize>().ok())
        {
            // for a profiler: the new factorisation only, on the solve's matrices in turn
            let mut x = b.clone();
            for i in 0..count {
                // (LUSEQ: the solve's matrices in turn, else the last)
                let a = if std::env::var_os("LUSEQ").is_some() {
                    &mats[i % mats.len()]
                } else {
                    a
                };
                x.clear();
                x.resize(a.size(), 0.5);
                new.refactor(std::hint::black_box(a));
                new.solve(&mut x);
            }
            println!("{name}: {:?} (replayed, resumed, full)", new.counts());
            return;
        }
        // the last matrix again and again (the new one replays it)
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
            "{name}: n = {n}, {} matrices a solve\n  last matrix repeated: factor + solve median \
             (min) old {:.2} ({:.2}) us, new {:.2} ({:.2}) us: {:.2}x; solutions differ by \
             {:.1e} (relative to max |x| = {scale:.1e})",
            mats.len(),
            t_old * 1e-3,
            m_old * 1e-3,
            t_new * 1e-3,
            m_new * 1e-3,
            t_old / t_new,
            diff / scale,
        );
        // the solve's matrices in turn, as Newton factors them (one Lu each)
        let (mut old, mut new) = (OldLu::default(), Lu::default());
        let m = mats.len();
        let (mut i_old, mut i_new) = (0, 0);
        // each matrix's right-hand side (the sizes may differ: a given length adds `H`)
        let bs: Vec<Vec<f64>> = mats
            .iter()
            .map(|a| (0..a.size()).map(|i| (0.37 * i as f64).sin()).collect())
            .collect();
        let [(t_old, m_old), (t_new, m_new)] = time_pair(
            rounds,
            m,
            || {
                x_old.clone_from(&bs[i_old % m]);
                assert!(old.refactor(std::hint::black_box(&mats[i_old % m])));
                old.solve(&mut x_old);
                i_old += 1;
            },
            || {
                x.clone_from(&bs[i_new % m]);
                assert!(new.refactor(std::hint::black_box(&mats[i_new % m])));
                new.solve(&mut x);
                i_new += 1;
            },
        );
        let [replayed, resumed, full] = new.counts();
        // the solutions of each matrix, old against new
        let mut diff = 0.0f64;
        for (a, b) in mats.iter().zip(&bs) {
            x_old.clone_from(b);
            x.clone_from(b);
            assert!(old.refactor(a) && new.refactor(a));
            old.solve(&mut x_old);
            new.solve(&mut x);
            let scale = x_old.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            diff = x
                .iter()
                .zip(&x_old)
                .fold(diff, |d, (u, v)| d.max((u - v).abs() / scale));
        }
        println!(
            "  the {m} matrices in turn: factor + solve median (min) old {:.2} ({:.2}) us, new \
             {:.2} ({:.2}) us: {:.2}x; {replayed} replayed, {resumed} resumed, {full} full; solutions differ by \
             {diff:.1e} (relative)",
            t_old * 1e-3,
            m_old * 1e-3,
            t_new * 1e-3,
            m_new * 1e-3,
            t_old / t_new,
        );
    }
}
