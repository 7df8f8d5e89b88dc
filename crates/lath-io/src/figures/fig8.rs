//! Fig. 8: curvature against arc length for DES and DES-alt, and the quartic.
//!
//! The curve of Fig. 7 ([`super::fig7`]) for the energy `X.X` (DES, black) and for `T''.T''`
//! (DES-alt, red, docs/mathematics.md §2), both by [`lath::space::fem::solve`], with `s` scaled to
//! `[-1, 1]` over the curve. The paper: the DES curvature is almost indistinguishable from the
//! quartic `k_max (1 - s^2)^2`, `k_max` the largest curvature; DES-alt has a slightly lower peak
//! spread further. The deviation stated is `max |kappa - k_max (1 - s^2)^2| / k_max` over 401
//! points.

use lath::space::SpaceCurve;
use lath::{Energy, Error, Solution};

use super::fig7::{self, Params};
use super::{figure, line, space_curve};
use crate::plot::{Color, Figure, Panel};

/// Curvature samples of one solution.
#[derive(Clone, Debug)]
pub struct Profile {
    /// The energy.
    pub energy: Energy,
    /// `(s, kappa)`, `s` scaled to `[-1, 1]`, 401 points.
    pub kappa: Vec<[f64; 2]>,
    /// The largest curvature.
    pub kappa_max: f64,
    /// `max |kappa - k_max (1 - s^2)^2| / k_max` with this profile's own `k_max`.
    pub deviation: f64,
    /// Newton iterations of the solve.
    pub iterations: usize,
}

impl Profile {
    /// The profile of a solution.
    ///
    /// # Panics
    ///
    /// If `sol` is not a spatial curve (that of [`fig7::solve`] is).
    pub fn new(sol: &Solution, energy: Energy) -> Profile {
        let c = space_curve(sol);
        let l = c.length();
        let kappa: Vec<[f64; 2]> = c
            .samples(401)
            .iter()
            .map(|st| [2.0 * st.s / l - 1.0, st.curvature()])
            .collect();
        let kappa_max = kappa.iter().map(|p| p[1]).fold(0.0, f64::max);
        let deviation = kappa
            .iter()
            .map(|p| (p[1] - quartic(kappa_max, p[0])).abs())
            .fold(0.0, f64::max)
            / kappa_max;
        Profile {
            energy,
            kappa,
            kappa_max,
            deviation,
            iterations: sol.report.iterations,
        }
    }
}

/// `k_max (1 - s^2)^2`.
pub fn quartic(kmax: f64, s: f64) -> f64 {
    kmax * (1.0 - s * s).powi(2)
}

/// The data of Fig. 8.
#[derive(Clone, Debug)]
pub struct Fig8 {
    /// The parameters (those of Fig. 7).
    pub params: Params,
    /// DES (black).
    pub des: Profile,
    /// DES-alt (red).
    pub alt: Profile,
}

/// Computes Fig. 8.
pub fn compute(params: &Params) -> Result<Fig8, Error> {
    let des = fig7::solve(params, Energy::DES)?;
    compute_with(params, &des)
}

/// Computes Fig. 8 from the DES solution of Fig. 7 (only DES-alt is solved).
pub fn compute_with(params: &Params, des: &Solution) -> Result<Fig8, Error> {
    let alt = fig7::solve(params, Energy::DesAlt)?;
    Ok(Fig8 {
        params: params.clone(),
        des: Profile::new(des, Energy::DES),
        alt: Profile::new(&alt, Energy::DesAlt),
    })
}

impl Fig8 {
    /// The quartic with the DES `k_max`, 401 points.
    pub fn quartic(&self) -> Vec<[f64; 2]> {
        self.des
            .kappa
            .iter()
            .map(|p| [p[0], quartic(self.des.kappa_max, p[0])])
            .collect()
    }

    /// The caption.
    pub fn caption(&self) -> Vec<String> {
        let p = &self.params;
        vec![
            format!(
                "Curvature of the Fig. 7 curve (L = {}, ends at x = -+{}, mu = {}; lath::space::fem, \
                 degree {}, {} elements) against s scaled to [-1, 1]: DES (black, k_max = {:.4}) \
                 and DES-alt (red, k_max = {:.4}); dashed: the quartic k_max (1 - s^2)^2 with \
                 the DES k_max.",
                p.length,
                p.half_chord,
                p.torque,
                p.degree,
                p.elements,
                self.des.kappa_max,
                self.alt.kappa_max
            ),
            format!(
                "max |kappa - k_max (1 - s^2)^2| / k_max: DES {:.2}%, DES-alt (its own k_max) \
                 {:.2}%.",
                100.0 * self.des.deviation,
                100.0 * self.alt.deviation
            ),
        ]
    }
}

impl Fig8 {
    /// The figure.
    pub fn figure(&self) -> Figure {
        let mut p = Panel::new("curvature", "s (scaled to [-1, 1])", "kappa");
        p.lines.push(line(
            self.quartic(),
            Color::BLUE,
            1.5,
            true,
            Some("k_max (1 - s^2)^2".into()),
        ));
        p.lines.push(line(
            self.des.kappa.clone(),
            Color::BLACK,
            2.0,
            false,
            Some("DES, X.X".into()),
        ));
        p.lines.push(line(
            self.alt.kappa.clone(),
            Color::RED,
            2.0,
            false,
            Some("DES-alt, T''.T''".into()),
        ));
        p.legend = true;
        figure(
            "Fig. 8. Curvature against arc length, X.X (black) and T''.T'' (red)",
            self.caption(),
            vec![p],
            1,
            (800, 500),
        )
    }
}
