//! Spatial curves: the boundary value problem by spectral collocation ([`mod@bvp`]) or by the
//! paper's finite elements ([`mod@fem`]), the march from complete start data ([`mod@march`]) and
//! splines through pins ([`mod@spline`]), with the types they share.
//!
//! Frames: the Frenet frame is singular where `kappa = 0`, so spatial curves are described in a
//! natural (parallel transport, Bishop) frame `T, M1, M2` with `T' = k1 M1 + k2 M2`,
//! `M1' = -k1 T`, `M2' = -k2 T` (docs/mathematics.md §3): `|k| = kappa` and the angle of
//! `k = (k1, k2)` grows at the rate `tau`.

pub use glam::DVec3;

pub mod bvp;
mod check;
pub mod fem;
pub mod march;
pub mod spline;

pub use march::{invariants, march, SpaceMarchCurve, SpaceMarchProblem};

/// The state of a spatial curve at arc length `s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpaceState {
    /// Arc length.
    pub s: f64,
    /// Position `r(s)`.
    pub point: DVec3,
    /// Unit tangent `T = r'`.
    pub tangent: DVec3,
    /// The natural frame vectors `M1`, `M2` (orthonormal, perpendicular to `T`, `T x M1 = M2`).
    pub frame: [DVec3; 2],
    /// Natural curvature `k = (k1, k2)` and its arc-length derivatives: `natural[j] = d^j k/ds^j`.
    pub natural: [[f64; 2]; crate::N_DERIV],
    /// The internal moment `M(s)` (sign convention: docs/mathematics.md §1).
    pub moment: DVec3,
}

impl SpaceState {
    /// Curvature vector `K = T' = k1 M1 + k2 M2`.
    pub fn curvature_vector(&self) -> DVec3 {
        self.frame[0] * self.natural[0][0] + self.frame[1] * self.natural[0][1]
    }

    /// `X = T'' - (T''.T) T = k1' M1 + k2' M2`.
    pub fn curvature_rate_vector(&self) -> DVec3 {
        self.frame[0] * self.natural[1][0] + self.frame[1] * self.natural[1][1]
    }

    /// Curvature `kappa = |k|`.
    pub fn curvature(&self) -> f64 {
        self.natural[0][0].hypot(self.natural[0][1])
    }

    /// `kappa' = (k . k') / |k|` (0 where `kappa = 0`).
    pub fn curvature_rate(&self) -> f64 {
        let [k, d] = [self.natural[0], self.natural[1]];
        let kappa = k[0].hypot(k[1]);
        if kappa > 0.0 {
            (k[0] * d[0] + k[1] * d[1]) / kappa
        } else {
            0.0
        }
    }

    /// `kappa tau = (k1 k2' - k2 k1') / |k|`, always defined (0 where `kappa = 0`).
    pub fn curvature_torsion(&self) -> f64 {
        let [k, d] = [self.natural[0], self.natural[1]];
        let kappa = k[0].hypot(k[1]);
        if kappa > 0.0 {
            (k[0] * d[1] - k[1] * d[0]) / kappa
        } else {
            0.0
        }
    }

    /// Torsion `tau = (k1 k2' - k2 k1') / kappa^2`, `None` where `kappa` is below `min_kappa`.
    pub fn torsion(&self, min_kappa: f64) -> Option<f64> {
        let [k, d] = [self.natural[0], self.natural[1]];
        let k2 = k[0] * k[0] + k[1] * k[1];
        (k2.sqrt() > min_kappa).then(|| (k[0] * d[1] - k[1] * d[0]) / k2)
    }
}

/// A spatial curve parametrised by arc length on `[0, length]`.
pub trait SpaceCurve {
    /// The arc length `L`.
    fn length(&self) -> f64;
    /// The state at arc length `s`, clamped to `[0, L]`.
    fn eval(&self, s: f64) -> SpaceState;

    /// `n` states uniform in arc length, both ends included.
    fn samples(&self, n: usize) -> Vec<SpaceState> {
        crate::curve::sample_positions(self.length(), n)
            .map(|s| self.eval(s))
            .collect()
    }
}

/// What holds one end of a spatial curve (docs/mathematics.md §5): one of each pair, the omitted
/// geometric quantity taking its natural condition.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpaceEnd {
    /// Prescribed position.
    pub point: Option<DVec3>,
    /// Applied force where `point` is free (default 0).
    pub force: Option<DVec3>,
    /// Prescribed unit tangent.
    pub tangent: Option<DVec3>,
    /// Applied moment where `tangent` is free (default 0).
    pub moment: Option<DVec3>,
    /// Prescribed curvature vector `K = T'` (perpendicular to the tangent).
    pub curvature: Option<DVec3>,
    /// Prescribed `X = T'' - (T''.T) T` (perpendicular to the tangent).
    pub curvature_rate: Option<DVec3>,
}

/// A spatial two-point boundary value problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpaceProblem {
    /// Arc length `L > 0`.
    pub length: f64,
    /// Bending stiffness `beta > 0`.
    pub stiffness: f64,
    /// Energy measure (DES by default; DES-alt, elastica).
    pub energy: crate::Energy,
    /// Conditions at `s = 0`.
    pub start: SpaceEnd,
    /// Conditions at `s = L`.
    pub end: SpaceEnd,
    /// The constant torque `mu` about the tangent carried by the natural frame (docs/mathematics.md
    /// §4).
    pub torque: f64,
}

/// A computed spatial curve with its loads and energy.
#[derive(Clone, Debug)]
pub struct SpaceSolution<C> {
    /// The curve.
    pub curve: C,
    /// The energy measure.
    pub energy_kind: crate::Energy,
    /// Bending stiffness `beta`.
    pub stiffness: f64,
    /// The constant internal force `F`.
    pub force: DVec3,
    /// The torque `mu` about the tangent carried by the natural frame: the conserved
    /// `C = M.T - beta (k1 k2' - k2 k1')` for DES (docs/mathematics.md §4; other orders in
    /// [`mod@march`]).
    pub torque: f64,
    /// The strain energy `beta/2 * integral(density) ds`.
    pub energy: f64,
    /// Diagnostics.
    pub report: crate::Report,
}

impl<C: SpaceCurve> SpaceSolution<C> {
    /// The moment at the start, `M(0)`.
    pub fn moment0(&self) -> DVec3 {
        self.curve.eval(0.0).moment
    }
}
