//! Energy measures.

/// The strain energy a curve minimises, `beta/2 * integral(density) ds`.
///
/// In the plane, with signed curvature `kappa`:
///
/// | variant | density | moment `M` |
/// |---|---|---|
/// | `Order(0)`, the elastica | `kappa^2` | `beta kappa` |
/// | `Order(1)`, the deformed Euler spiral | `kappa'^2` | `-beta kappa''` |
/// | `Order(n)` | `(kappa^(n))^2` | `(-1)^n beta kappa^(2n)` |
/// | `DesAlt` | `kappa'^2 + kappa^4` (`T''.T''`) | `-beta kappa'' + 2 beta kappa^3` |
///
/// (Paper eqs. 18-20 and 32-34; DES-alt is the red curve of its Fig. 8.)
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Energy {
    /// `(d^n kappa / ds^n)^2`: 0 is the elastica, 1 the deformed Euler spiral.
    Order(usize),
    /// `T''.T'' = kappa'^2 + kappa^2 tau^2 + kappa^4`.
    DesAlt,
}

impl Default for Energy {
    fn default() -> Self {
        Energy::DES
    }
}

impl Energy {
    /// The elastica, `kappa^2`.
    pub const ELASTICA: Energy = Energy::Order(0);
    /// The deformed Euler spiral, `kappa'^2 + kappa^2 tau^2` (the paper's measure).
    pub const DES: Energy = Energy::Order(1);

    /// The order `n`: the highest curvature derivative in the density (DES-alt: 1).
    ///
    /// Each end takes `n + 3` conditions; the equilibrium equation has order `2n + 1` in the
    /// tangent angle.
    pub fn order(self) -> usize {
        match self {
            Energy::Order(n) => n,
            Energy::DesAlt => 1,
        }
    }

    /// A short name: `elastica`, `des`, `des-alt` or `order-n`.
    pub fn name(self) -> String {
        match self {
            Energy::Order(0) => "elastica".into(),
            Energy::Order(1) => "des".into(),
            Energy::Order(n) => format!("order-{n}"),
            Energy::DesAlt => "des-alt".into(),
        }
    }

    /// The moment `M / beta` from the angle derivatives `d[k] = d^k lambda / ds^k`
    /// (`d.len() >= 2n + 2`).
    pub fn moment(self, d: &[f64]) -> f64 {
        match self {
            Energy::Order(n) => sign(n) * d[2 * n + 1],
            Energy::DesAlt => -d[3] + 2.0 * d[1].powi(3),
        }
    }

    /// The energy density `(density) / beta` (without the factor 1/2) from the angle
    /// derivatives `d[k] = d^k lambda / ds^k`.
    pub fn density(self, d: &[f64]) -> f64 {
        match self {
            Energy::Order(n) => d[n + 1] * d[n + 1],
            Energy::DesAlt => d[2] * d[2] + d[1].powi(4),
        }
    }
}

/// `(-1)^n`.
pub(crate) fn sign(n: usize) -> f64 {
    if n.is_multiple_of(2) {
        1.0
    } else {
        -1.0
    }
}
