//! Where to sample a curve: uniformly in arc length, or adaptively to a chord tolerance.
//!
//! With a chord tolerance `tol` the uniform samples are refined by recursive bisection of each
//! arc-length interval `[a, b]` until the curve's midpoint `r((a + b) / 2)` lies within
//! `tol * L` of the chord from `r(a)` to `r(b)`, so that the polyline through the samples
//! follows the curve to about `tol * L`. There are never fewer vertices than `samples`, and
//! never more than [`MAX_ADAPTIVE_VERTICES`] (an error names `chord_tolerance` if more would
//! be needed).

use lath::{Curve, PlaneCurve};

use crate::format::svg::FIT_ACCURACY;
use crate::Error;

/// The most vertices adaptive sampling makes.
pub const MAX_ADAPTIVE_VERTICES: usize = 100_000;

/// How to sample a curve for output.
///
/// [`Sampling::default`] is [`DEFAULT_SAMPLES`](crate::DEFAULT_SAMPLES) uniform samples; the
/// `with_*` setters change one field (the struct is `#[non_exhaustive]`).
///
/// ```
/// use lath_io::Sampling;
///
/// let s = Sampling::uniform(11).with_chord_tolerance(Some(1e-6));
/// assert_eq!(s, Sampling::adaptive(11, 1e-6));
/// let at = Sampling::uniform(5).positions(2.0, |s| [s, 0.0, 0.0]).unwrap();
/// assert_eq!(at, [0.0, 0.5, 1.0, 1.5, 2.0]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct Sampling {
    /// The number of samples uniform in arc length (the problem file's `samples`; fewer than 2
    /// are taken as 2; default [`DEFAULT_SAMPLES`](crate::DEFAULT_SAMPLES)).
    pub samples: usize,
    /// With a tolerance relative to the length: refine the uniform samples until every chord
    /// is within `tol * L` of the curve's midpoint on it (see the [module docs](self));
    /// default `None`.
    pub chord_tolerance: Option<f64>,
    /// For SVG, which is fitted rather than sampled: the accuracy of the cubic Bezier fit,
    /// relative to the length (see [`SvgOptions::accuracy`](crate::format::svg::SvgOptions::accuracy));
    /// default [`FIT_ACCURACY`].
    pub accuracy: f64,
}

impl Default for Sampling {
    fn default() -> Self {
        Sampling::uniform(crate::DEFAULT_SAMPLES)
    }
}

impl Sampling {
    /// Sets [`samples`](Self::samples) (default [`DEFAULT_SAMPLES`](crate::DEFAULT_SAMPLES)).
    #[must_use]
    pub fn with_samples(mut self, samples: usize) -> Self {
        self.samples = samples;
        self
    }

    /// Sets [`chord_tolerance`](Self::chord_tolerance) (default `None`).
    #[must_use]
    pub fn with_chord_tolerance(mut self, chord_tolerance: Option<f64>) -> Self {
        self.chord_tolerance = chord_tolerance;
        self
    }

    /// Sets [`accuracy`](Self::accuracy) (default [`FIT_ACCURACY`]).
    #[must_use]
    pub fn with_accuracy(mut self, accuracy: f64) -> Self {
        self.accuracy = accuracy;
        self
    }

    /// `samples` uniform samples.
    pub fn uniform(samples: usize) -> Self {
        Sampling {
            samples,
            chord_tolerance: None,
            accuracy: FIT_ACCURACY,
        }
    }

    /// `samples` samples refined to the chord tolerance `tol`.
    pub fn adaptive(samples: usize, tol: f64) -> Self {
        Sampling {
            samples,
            chord_tolerance: Some(tol),
            accuracy: FIT_ACCURACY,
        }
    }

    /// The arc lengths at which to sample the plane curve `curve` (in increasing order, both
    /// ends included).
    pub fn plane_positions<C: PlaneCurve>(&self, curve: &C) -> Result<Vec<f64>, Error> {
        self.positions(curve.length(), |s| {
            let p = curve.eval(s).point;
            [p[0], p[1], 0.0]
        })
    }

    /// The arc lengths at which to sample `curve`, plane or spatial (in increasing order, both
    /// ends included).
    pub fn curve_positions(&self, curve: &Curve) -> Result<Vec<f64>, Error> {
        self.positions(curve.length(), |s| curve.point(s).to_array())
    }

    /// The arc lengths on `[0, length]` for the curve with positions `point(s)`.
    pub fn positions(
        &self,
        length: f64,
        point: impl Fn(f64) -> [f64; 3],
    ) -> Result<Vec<f64>, Error> {
        let n = self.samples.max(2);
        let uniform: Vec<f64> = (0..n).map(|i| length * i as f64 / (n - 1) as f64).collect();
        let Some(tol) = self.chord_tolerance else {
            return Ok(uniform);
        };
        check_chord_tolerance(tol)?;
        let too_many = || {
            Error::input(
                "chord_tolerance",
                format!(
                    "{tol:?} needs more than {MAX_ADAPTIVE_VERTICES} vertices; give a larger \
                     tolerance"
                ),
            )
        };
        if n > MAX_ADAPTIVE_VERTICES {
            return Err(too_many());
        }
        let limit = tol * length;
        let points: Vec<[f64; 3]> = uniform.iter().map(|&s| point(s)).collect();
        let mut out = Vec::with_capacity(n);
        out.push(uniform[0]);
        let mut count = n;
        let mut stack = Vec::new();
        for i in 0..n - 1 {
            stack.push((uniform[i], points[i], uniform[i + 1], points[i + 1]));
            while let Some((a, pa, b, pb)) = stack.pop() {
                let m = 0.5 * (a + b);
                let pm = point(m);
                if a < m && m < b && chord_distance(pm, pa, pb) > limit {
                    count += 1;
                    if count > MAX_ADAPTIVE_VERTICES {
                        return Err(too_many());
                    }
                    // Left half first.
                    stack.push((m, pm, b, pb));
                    stack.push((a, pa, m, pm));
                } else {
                    out.push(b);
                }
            }
        }
        Ok(out)
    }
}

/// Checks a chord tolerance: finite and positive, else an input error for `chord_tolerance`.
pub fn check_chord_tolerance(tol: f64) -> Result<(), Error> {
    if tol.is_finite() && tol > 0.0 {
        Ok(())
    } else {
        Err(Error::input(
            "chord_tolerance",
            format!("must be a positive finite number, got {tol:?}"),
        ))
    }
}

/// The distance of `p` from the segment from `a` to `b`.
pub fn chord_distance(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let sub = |u: [f64; 3], v: [f64; 3]| [u[0] - v[0], u[1] - v[1], u[2] - v[2]];
    let dot = |u: [f64; 3], v: [f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let ab = sub(b, a);
    let ap = sub(p, a);
    let len2 = dot(ab, ab);
    let t = if len2 > 0.0 {
        (dot(ap, ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let d = [ap[0] - t * ab[0], ap[1] - t * ab[1], ap[2] - t * ab[2]];
    dot(d, d).sqrt()
}
