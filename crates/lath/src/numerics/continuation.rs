//! Natural-parameter continuation: the one step rule of every solver that follows a path of
//! problems `P(t)` from a solved `P(t0)` to `P(1)`.
//!
//! From `t` the step `h` tries `t1 = min(t + h, 1)`. With `b = h` (or, `tried`, the step
//! tried, `b = t1 - t`, shorter at the end of the path): accepted, `t = t1` and
//! `h = min(grow b, max)`; failed, `h = b / 2`, and the continuation stops when that is below
//! `floor`, after more than `max_failures` failures or more than `max_steps` accepted steps
//! (the work budget).

/// The step rule of a [`run`] (module docs).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Steps {
    /// The first step.
    pub start: f64,
    /// The factor on an accepted step.
    pub grow: f64,
    /// The largest step.
    pub max: f64,
    /// The smallest step.
    pub floor: f64,
    /// Most accepted steps.
    pub max_steps: usize,
    /// Most failed steps.
    pub max_failures: usize,
    /// The next step from the step tried (`t1 - t`), not from `h`.
    pub tried: bool,
}

impl Steps {
    /// Steps of `start` that grow by `grow` up to `max` and halve down to `floor`, with no
    /// budget but the floor.
    pub const fn new(start: f64, grow: f64, max: f64, floor: f64) -> Steps {
        Steps {
            start,
            grow,
            max,
            floor,
            max_steps: usize::MAX,
            max_failures: usize::MAX,
            tried: false,
        }
    }
}

/// Where a [`run`] stopped short of `t = 1`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Stalled {
    /// The last accepted parameter.
    pub t: f64,
    /// The accepted steps.
    pub steps: usize,
}

/// Continues from `t0` to 1 by `step(t, t1)`, which solves `P(t1)` from the solution at `t`
/// and returns whether it did (the caller keeps the solutions). The number of accepted steps,
/// or where it stalled.
pub(crate) fn run(
    rule: &Steps,
    t0: f64,
    mut step: impl FnMut(f64, f64) -> bool,
) -> Result<usize, Stalled> {
    let (mut t, mut h) = (t0, rule.start);
    let (mut steps, mut failures) = (0, 0);
    while t < 1.0 {
        if steps > rule.max_steps {
            return Err(Stalled { t, steps });
        }
        let t1 = (t + h).min(1.0);
        let b = if rule.tried { t1 - t } else { h };
        if step(t, t1) {
            h = (rule.grow * b).min(rule.max);
            t = t1;
            steps += 1;
        } else {
            h = 0.5 * b;
            failures += 1;
            if h < rule.floor || failures > rule.max_failures {
                return Err(Stalled { t, steps });
            }
        }
    }
    Ok(steps)
}

/// The secant prediction at `t + h` from the solution `z` at `t` and `(zp, hp)`, the one a step
/// `hp` before: `z + h / hp (z - zp)`; `z` itself without one.
pub(crate) fn secant(z: &[f64], prev: Option<(&[f64], f64)>, h: f64) -> Vec<f64> {
    match prev {
        Some((zp, hp)) if hp > 0.0 => z
            .iter()
            .zip(zp)
            .map(|(a, b)| a + h / hp * (a - b))
            .collect(),
        _ => z.to_vec(),
    }
}
