//! Problem statements: what holds the ends of a plane curve.

use crate::{Energy, Error};

/// The highest energy order supported in the plane.
pub const MAX_ORDER: usize = 4;
/// Number of curvature derivatives a [`crate::PlaneState`] carries: `kappa^(j)`, `j <= 2 MAX_ORDER`.
pub const N_DERIV: usize = 2 * MAX_ORDER + 1;

/// What holds one end of a plane curve (docs/mathematics.md §5).
///
/// Each end pairs a geometric quantity with its conjugate load; prescribe one of each pair, and
/// an omitted geometric quantity takes the natural condition:
///
/// | geometric | conjugate (natural condition when free) |
/// |---|---|
/// | `point` | applied `force` (default 0) |
/// | `angle` | applied `moment` (default 0) |
/// | `curvature[j]` = `kappa^(j)`, `j < n` | `beta kappa^(2n-1-j)` up to sign: zero when free |
///
/// Applied loads are those the outside exerts on the curve: at the end `s = L` they equal the
/// internal `F(L)`, `M(L)`; at the start `s = 0` they are `-F(0)`, `-M(0)`.
///
/// The paper's non-variational mix is allowed: a pair given twice (for DES, both `curvature[0]`
/// and `curvature[1]`) releases the natural condition of the lowest free pair (the angle first).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct End {
    /// Prescribed position.
    pub point: Option<[f64; 2]>,
    /// Applied force, where `point` is free.
    pub force: Option<[f64; 2]>,
    /// Prescribed tangent angle (radians, not wrapped: the turning between the ends counts).
    pub angle: Option<f64>,
    /// Applied moment, where `angle` is free.
    pub moment: Option<f64>,
    /// Prescribed curvature derivatives: `curvature[j] = d^j kappa / ds^j` (`j = 0` curvature,
    /// `j = 1` curvature rate); up to `j = 2n - 1` for order `n`.
    pub curvature: [Option<f64>; N_DERIV],
}

/// A plane two-point boundary value problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneProblem {
    /// Arc length `L > 0`.
    pub length: f64,
    /// Bending stiffness `beta > 0`.
    pub stiffness: f64,
    /// Energy measure.
    pub energy: Energy,
    /// Conditions at `s = 0`.
    pub start: End,
    /// Conditions at `s = L`.
    pub end: End,
}

/// Complete start data for integrating the equilibrium equations (paper eq. 31 and its
/// order-`n` forms) from `s = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MarchProblem {
    /// Arc length `L > 0`.
    pub length: f64,
    /// Bending stiffness `beta > 0`.
    pub stiffness: f64,
    /// Energy measure.
    pub energy: Energy,
    /// Start point `r(0)`.
    pub point: [f64; 2],
    /// Start angle `lambda(0)`.
    pub angle: f64,
    /// `curvature[j] = kappa^(j)(0)` for `j < 2n` (order `n`); later entries are ignored.
    pub curvature: [f64; N_DERIV],
    /// The constant internal force `F`.
    pub force: [f64; 2],
    /// The internal moment at the start, `M(0)`.
    pub moment: f64,
}

impl Default for PlaneProblem {
    fn default() -> Self {
        PlaneProblem {
            length: 1.0,
            stiffness: 1.0,
            energy: Energy::DES,
            start: End::default(),
            end: End::default(),
        }
    }
}

/// One scalar or vector boundary condition in internal (dimensional) form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Condition {
    /// `r(end) = p`.
    Point([f64; 2]),
    /// The internal force `F = f`.
    Force([f64; 2]),
    /// `d^k lambda / ds^k (end) = v`, `k <= 2n`.
    Deriv(usize, f64),
    /// The internal moment `M(end) = m`.
    Moment(f64),
}

/// The boundary conditions of a problem, resolved to exactly `n + 3` scalars per end, with the
/// gauge choices made where the problem leaves rigid motions free.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Resolved {
    pub start: Vec<Condition>,
    pub end: Vec<Condition>,
    /// Human-readable gauge choices.
    pub notes: Vec<String>,
}

/// `v` is finite, else an input error for `key` (written out only then: a `format_args!` key
/// costs nothing for a finite value).
pub(crate) fn check_finite(key: impl std::fmt::Display, v: f64) -> Result<(), Error> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::input(
            key.to_string(),
            format!("must be a finite number, got {v}"),
        ))
    }
}

/// `v` is finite and positive, else an input error for `key`.
pub(crate) fn check_positive(key: &str, v: f64) -> Result<(), Error> {
    check_finite(key, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(Error::input(key, format!("must be positive, got {v}")))
    }
}

/// The smallest `tolerance` any solver takes: relative accuracy below it is out of reach of
/// double precision (`2.2e-16`) once a curve's rounding has been summed along it.
pub const MIN_TOLERANCE: f64 = 1e-14;

/// A solver's `tolerance` lies in `[MIN_TOLERANCE, 1)`, else an input error for `tolerance`.
pub(crate) fn check_tolerance(v: f64) -> Result<(), Error> {
    if (MIN_TOLERANCE..1.0).contains(&v) {
        Ok(())
    } else {
        Err(Error::input(
            "tolerance",
            format!(
                "must lie in [{MIN_TOLERANCE:e}, 1) (below, rounding in double precision \
                 dominates), got {v:e}"
            ),
        ))
    }
}

fn check_energy(energy: Energy) -> Result<(), Error> {
    if energy.order() > MAX_ORDER {
        return Err(Error::input(
            "order",
            format!("at most {MAX_ORDER} is supported, got {}", energy.order()),
        ));
    }
    Ok(())
}

impl End {
    fn check(&self, name: &str, n: usize) -> Result<(), Error> {
        if let Some(p) = self.point {
            for (c, v) in ["x", "y"].iter().zip(p) {
                check_finite(format_args!("{name}.point.{c}"), v)?;
            }
        }
        if let Some(f) = self.force {
            for (c, v) in ["x", "y"].iter().zip(f) {
                check_finite(format_args!("{name}.force.{c}"), v)?;
            }
        }
        if self.point.is_some() && self.force.is_some() {
            return Err(Error::input(
                format!("{name}.force"),
                "an applied force needs a free end: remove `point` or `force`",
            ));
        }
        if let Some(a) = self.angle {
            check_finite(format_args!("{name}.angle"), a)?;
        }
        if let Some(m) = self.moment {
            check_finite(format_args!("{name}.moment"), m)?;
        }
        if self.angle.is_some() && self.moment.is_some() {
            return Err(Error::input(
                format!("{name}.moment"),
                "an applied moment needs a free angle: remove `angle` (or `tangent`) or `moment`",
            ));
        }
        for (j, c) in self.curvature.iter().enumerate() {
            let Some(v) = c else { continue };
            let key = curvature_key(name, j);
            check_finite(&key, *v)?;
            if j > max_deriv(n) {
                return Err(Error::input(
                    key,
                    format!(
                        "order {n} takes curvature derivatives up to d^{}kappa/ds^{} only",
                        max_deriv(n),
                        max_deriv(n)
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The highest curvature derivative an end may prescribe at order `n`.
fn max_deriv(n: usize) -> usize {
    if n == 0 {
        0
    } else {
        2 * n - 1
    }
}

/// The problem-file key of `kappa^(j)` at an end.
pub(crate) fn curvature_key(end: &str, j: usize) -> String {
    match j {
        0 => format!("{end}.curvature"),
        1 => format!("{end}.curvature_rate"),
        _ => format!("{end}.curvature_derivatives[{}]", j - 1),
    }
}

impl PlaneProblem {
    /// Checks the problem and resolves its end conditions (docs/mathematics.md §5):
    /// exactly `n + 3` scalar conditions per end, natural conditions where quantities are free,
    /// gauges fixed where rigid motions are free.
    pub(crate) fn resolve(&self) -> Result<Resolved, Error> {
        check_positive("length", self.length)?;
        check_positive("stiffness", self.stiffness)?;
        check_energy(self.energy)?;
        let n = self.energy.order();
        self.start.check("start", n)?;
        self.end.check("end", n)?;
        if let (Some(a), Some(b)) = (self.start.point, self.end.point) {
            let d = (b[0] - a[0]).hypot(b[1] - a[1]);
            if d > self.length * (1.0 + 1e-12) {
                return Err(Error::input(
                    "end.point",
                    format!(
                        "the end points are {d} apart, farther than the length {}",
                        self.length
                    ),
                ));
            }
            if d >= self.length * (1.0 - 1e-12) {
                return Err(Error::input(
                    "end.point",
                    format!(
                        "the end points are the length {} apart: only a taut straight segment \
                         fits, under an undetermined tension; shorten the chord or lengthen the \
                         curve",
                        self.length
                    ),
                ));
            }
        }
        let beta = self.stiffness;
        let mut notes = Vec::new();
        let mut start = resolve_end(&self.start, "start", n, beta, -1.0)?;
        let end = resolve_end(&self.end, "end", n, beta, 1.0)?;

        // Translation gauge: neither end placed.
        let placed = [self.start.point.is_some(), self.end.point.is_some()];
        let zero = |f: [f64; 2]| f == [0.0, 0.0];
        let mut force_zero = false;
        if !placed[0] && !placed[1] {
            let (Condition::Force(f0), Condition::Force(f1)) = (start[0], end[0]) else {
                unreachable!("free ends resolve to force conditions first")
            };
            let scale = 1.0 + f0[0].abs() + f0[1].abs() + f1[0].abs() + f1[1].abs();
            if (f0[0] - f1[0]).abs() > 1e-12 * scale || (f0[1] - f1[1]).abs() > 1e-12 * scale {
                return Err(Error::input(
                    "end.force",
                    "with both ends free in position the applied forces must balance \
                     (start.force = -end.force)",
                ));
            }
            start[0] = Condition::Point([0.0, 0.0]);
            notes.push("gauge: neither end is placed; the start is put at the origin".into());
            force_zero = zero(f1);
        } else if placed[0] != placed[1] {
            let free = if placed[0] { &end } else { &start };
            let Condition::Force(f) = free[0] else {
                unreachable!()
            };
            force_zero = zero(f);
        }

        // Rotation gauge: no angle prescribed, the force vanishes and at most one end placed.
        let angled = has_angle(&start) || has_angle(&end);
        if force_zero && !angled && !(placed[0] && placed[1]) {
            let m0 = moment_of(&start);
            let m1 = moment_of(&end);
            match (m0, m1) {
                (Some((i0, a)), Some((_, b))) => {
                    // F = 0 makes M constant: the two moment conditions must agree.
                    if (a - b).abs() > 1e-12 * (1.0 + a.abs() + b.abs()) {
                        return Err(Error::input(
                            "end.moment",
                            "with no force and no angle prescribed the applied moments must \
                             balance (start.moment = -end.moment)",
                        ));
                    }
                    start[i0] = Condition::Deriv(0, 0.0);
                    notes.push(
                        "gauge: no angle is prescribed and no force acts; the start angle is set to 0"
                            .into(),
                    );
                }
                _ => {
                    return Err(Error::input(
                        "start.angle",
                        "the orientation is undetermined (no angle prescribed, no force, at most \
                         one end placed) and no condition is redundant: prescribe an angle",
                    ));
                }
            }
        }
        Ok(Resolved { start, end, notes })
    }
}

fn has_angle(c: &[Condition]) -> bool {
    c.iter().any(|c| matches!(c, Condition::Deriv(0, _)))
}

fn moment_of(c: &[Condition]) -> Option<(usize, f64)> {
    c.iter().enumerate().find_map(|(i, c)| match c {
        Condition::Moment(m) => Some((i, *m)),
        _ => None,
    })
}

/// The conditions on one end's rotational chain: slot `i <= 2n` for `d^i lambda / ds^i` (in
/// space: the tangent and the derivatives of the curvature vector), slot `2n + 1` for the
/// moment, conjugate in pairs `(i, 2n + 1 - i)`, `i <= n`; each with the input key that gave it.
pub(crate) struct Slots<C> {
    n: usize,
    slots: Vec<Option<C>>,
    keys: Vec<String>,
}

impl<C> Slots<C> {
    /// No conditions yet, for order `n`.
    pub fn new(n: usize) -> Slots<C> {
        Slots {
            n,
            slots: (0..2 * n + 2).map(|_| None).collect(),
            keys: vec![String::new(); 2 * n + 2],
        }
    }

    /// The moment's slot, `2n + 1`.
    pub fn top(&self) -> usize {
        2 * self.n + 1
    }

    /// Puts `c` (given by `key`) in `slot`: an input error beyond the chain or where the slot
    /// is taken (over-determined).
    pub fn put(&mut self, slot: usize, c: C, key: String) -> Result<(), Error> {
        if slot > self.top() {
            return Err(Error::input(
                key,
                format!(
                    "order {} takes curvature derivatives below {} only",
                    self.n,
                    2 * self.n
                ),
            ));
        }
        if self.slots[slot].is_some() {
            return Err(Error::input(
                key,
                format!(
                    "over-determined: {} and this give the same condition",
                    self.keys[slot]
                ),
            ));
        }
        self.slots[slot] = Some(c);
        self.keys[slot] = key;
        Ok(())
    }

    /// The end `name`'s `n + 1` conditions in slot order: an input error for more than
    /// `n + 1` given (`first` names slot 0's quantity); else each pair with both quantities
    /// free, beyond as many pairs as are given twice, gets `natural(i)` in slot `2n + 1 - i`.
    pub fn complete(
        mut self,
        name: &str,
        first: &str,
        natural: impl Fn(usize) -> C,
    ) -> Result<impl Iterator<Item = C>, Error> {
        let (n, top) = (self.n, self.top());
        let given = self.slots.iter().filter(|s| s.is_some()).count();
        if given > n + 1 {
            return Err(Error::input(
                name,
                format!(
                    "over-determined: {given} of {first}, moment and curvature derivatives are \
                     given, order {n} takes at most {} at each end (given: {})",
                    n + 1,
                    self.keys
                        .iter()
                        .filter(|k| !k.is_empty())
                        .cloned()
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
        let slots = &mut self.slots;
        let doubled = (0..=n)
            .filter(|&i| slots[i].is_some() && slots[top - i].is_some())
            .count();
        let mut release = doubled;
        for i in 0..=n {
            if slots[i].is_some() || slots[top - i].is_some() {
                continue;
            }
            if release > 0 {
                release -= 1;
                continue;
            }
            slots[top - i] = Some(natural(i));
        }
        Ok(self.slots.into_iter().flatten())
    }
}

/// Resolves one end. `side` is -1 at the start (applied load = -internal) and +1 at the end.
fn resolve_end(
    e: &End,
    name: &str,
    n: usize,
    beta: f64,
    side: f64,
) -> Result<Vec<Condition>, Error> {
    let mut out = Vec::with_capacity(n + 3);
    out.push(match (e.point, e.force) {
        (Some(p), _) => Condition::Point(p),
        (None, f) => {
            let f = f.unwrap_or([0.0, 0.0]);
            Condition::Force([side * f[0], side * f[1]])
        }
    });
    // The rotational chain: slot i <= 2n is d^i lambda/ds^i, slot 2n+1 is the moment; pairs
    // (i, 2n+1-i) for i <= n. The elastica's curvature is its moment / beta.
    let mut slots = Slots::new(n);
    let top = slots.top();
    if let Some(a) = e.angle {
        slots.put(0, Condition::Deriv(0, a), format!("{name}.angle"))?;
    }
    if let Some(m) = e.moment {
        slots.put(top, Condition::Moment(side * m), format!("{name}.moment"))?;
    }
    for (j, c) in e.curvature.iter().enumerate() {
        if let Some(v) = c {
            let key = curvature_key(name, j);
            if n == 0 {
                slots.put(top, Condition::Moment(beta * v), key)?;
            } else {
                slots.put(j + 1, Condition::Deriv(j + 1, *v), key)?;
            }
        }
    }
    // Natural conditions: the conjugate of a free quantity vanishes.
    out.extend(slots.complete(name, "angle", |i| {
        if i == 0 {
            Condition::Moment(0.0)
        } else {
            Condition::Deriv(top - i, 0.0)
        }
    })?);
    debug_assert_eq!(out.len(), n + 2, "one vector and n + 1 scalar conditions");
    Ok(out)
}

impl MarchProblem {
    /// Checks the start data.
    pub fn check(&self) -> Result<(), Error> {
        check_positive("length", self.length)?;
        check_positive("stiffness", self.stiffness)?;
        check_energy(self.energy)?;
        let n = self.energy.order();
        check_finite("start.point.x", self.point[0])?;
        check_finite("start.point.y", self.point[1])?;
        check_finite("start.angle", self.angle)?;
        for j in 0..(2 * n).min(N_DERIV) {
            check_finite(curvature_key("start", j), self.curvature[j])?;
        }
        check_finite("load.force.x", self.force[0])?;
        check_finite("load.force.y", self.force[1])?;
        check_finite("load.moment", self.moment)?;
        Ok(())
    }
}
