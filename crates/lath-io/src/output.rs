//! The result of a solve or march as data: JSON (the contract for other tools) and CSV.
//!
//! Samples are uniform in arc length (`samples` of the problem file), or adaptive where a
//! chord tolerance is given ([`crate::Sampling`]: [`Output::at`], [`SpaceOutput::at`] with its
//! arc lengths).
//!
//! A plane curve is an [`Output`], a spatial one a [`SpaceOutput`]; their JSON differs in the
//! per-sample keys (and `point` has 2 or 3 components), so a reader can tell them apart by
//! the presence of `torque`.

use lath::space::fem::{FemCurve, FemSolution};
use lath::space::{SpaceCurve, SpaceProblem, SpaceSolution, SpaceState};
use lath::{PlaneCurve, PlaneState, Solution};
use serde::{Deserialize, Serialize};

/// Which computation produced a result.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// The spectral boundary value solver, `lath::plane::bvp::solve` (plane) or `lath::space::bvp`
    /// (space).
    Solve,
    /// The marching integrator, `lath::plane::march::march`.
    March,
    /// The finite element boundary value solver, `lath::space::fem::solve` (spatial problems).
    Fem,
}

impl Method {
    /// `"solve"`, `"march"` or `"fem"`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Solve => "solve",
            Method::March => "march",
            Method::Fem => "fem",
        }
    }
}

/// A computed curve as data, sampled uniformly in arc length (both ends included), or at the
/// adaptive arc lengths of a chord tolerance ([`crate::Sampling`]).
///
/// Serialised to JSON with exactly these keys, which other tools rely on. Non-finite numbers
/// (which a converged solution does not have) are written as `null` and read back as NaN.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Arc length `L`.
    pub length: f64,
    /// Bending stiffness `beta`.
    pub stiffness: f64,
    /// The energy measure (`lath::Energy::name`: `des`, `elastica`, `des-alt`, `order-n`).
    pub energy_kind: String,
    /// How the curve was computed.
    pub method: Method,
    /// Whether the solver met its conditions.
    pub converged: bool,
    /// Newton iterations or integration steps.
    pub iterations: usize,
    /// Largest residual of the discrete equations.
    #[serde(deserialize_with = "nan_if_null")]
    pub residual: f64,
    /// Estimated position error relative to the length.
    #[serde(deserialize_with = "nan_if_null")]
    pub error_estimate: f64,
    /// Collocation nodes or integration steps.
    pub nodes: usize,
    /// Choices the solver made (gauge fixing) or how it found the solution.
    pub notes: Vec<String>,
    /// The strain energy.
    #[serde(deserialize_with = "nan_if_null")]
    pub energy: f64,
    /// The constant internal force `[Fx, Fy]`.
    pub force: [f64; 2],
    /// The internal moment at the start, `M(0)`.
    #[serde(deserialize_with = "nan_if_null")]
    pub moment0: f64,
    /// Arc length of each sample.
    pub s: Vec<f64>,
    /// Position `[x, y]` of each sample.
    pub point: Vec<[f64; 2]>,
    /// Unit tangent `[tx, ty]` of each sample.
    pub tangent: Vec<[f64; 2]>,
    /// Tangent angle (radians, continuous) of each sample.
    pub angle: Vec<f64>,
    /// Signed curvature `kappa` of each sample.
    pub curvature: Vec<f64>,
    /// Curvature rate `kappa'` of each sample.
    pub curvature_rate: Vec<f64>,
    /// Internal moment `M(s)` of each sample.
    pub moment: Vec<f64>,
    /// Splines through pins only: the arc length at each pin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pin_s: Option<Vec<f64>>,
    /// Splines through pins only: the constant force `[Fx, Fy]` of each span.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub span_forces: Option<Vec<[f64; 2]>>,
}

/// What a plane result says besides its curve and samples: the parts of a [`Solution`].
pub(crate) struct Header<'a> {
    pub stiffness: f64,
    pub energy_kind: lath::Energy,
    pub force: [f64; 2],
    pub energy: f64,
    pub report: &'a lath::Report,
}

impl Header<'_> {
    /// The header of `solution`.
    fn of<C>(solution: &Solution<C>) -> Header<'_> {
        Header {
            stiffness: solution.stiffness,
            energy_kind: solution.energy_kind,
            force: solution.force,
            energy: solution.energy,
            report: &solution.report,
        }
    }
}

/// About the length of a compact JSON result with this many numbers in its series and these
/// notes, so that its buffer is allocated once: 24 bytes a number (the longest shortest
/// round-trip form and a comma) and a kilobyte for the keys and scalars.
fn json_size_hint(numbers: usize, notes: &[String]) -> usize {
    1024 + 24 * numbers + notes.iter().map(|n| n.len() + 8).sum::<usize>()
}

fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

impl Output {
    /// Samples `solution` at `samples` points uniform in arc length (`samples >= 2`; fewer
    /// are taken as 2).
    pub fn new<C: PlaneCurve>(solution: &Solution<C>, method: Method, samples: usize) -> Self {
        let states = solution.curve.samples(samples.max(2));
        Self::from_parts(&solution.curve, &Header::of(solution), method, &states)
    }

    /// Samples `solution` at the arc lengths `s` (in order; for example the adaptive ones of
    /// [`crate::Sampling::plane_positions`]).
    pub fn at<C: PlaneCurve>(solution: &Solution<C>, method: Method, s: &[f64]) -> Self {
        Self::of_curve_at(&solution.curve, &Header::of(solution), method, s)
    }

    /// The output of `curve` with the solver's `header`, sampled at the arc lengths `s` (in
    /// order): what [`Output::at`] gives for a [`Solution`] of the same parts, without one.
    pub(crate) fn of_curve_at<C: PlaneCurve>(
        curve: &C,
        header: &Header<'_>,
        method: Method,
        s: &[f64],
    ) -> Self {
        let states: Vec<PlaneState> = s.iter().map(|&s| curve.eval(s)).collect();
        Self::from_parts(curve, header, method, &states)
    }

    fn from_parts<C: PlaneCurve>(
        curve: &C,
        header: &Header<'_>,
        method: Method,
        states: &[PlaneState],
    ) -> Self {
        let r = header.report;
        // M(0) (`Solution::moment0`): the first state's where it is at s = 0 exactly
        let moment0 = match states.first() {
            Some(st) if st.s.to_bits() == 0.0f64.to_bits() => st.moment,
            _ => curve.eval(0.0).moment,
        };
        Output {
            length: curve.length(),
            stiffness: header.stiffness,
            energy_kind: header.energy_kind.name(),
            method,
            converged: r.converged,
            iterations: r.iterations,
            residual: r.residual,
            error_estimate: r.error_estimate,
            nodes: r.nodes,
            notes: r.notes.clone(),
            energy: header.energy,
            force: header.force,
            moment0,
            s: states.iter().map(|st| st.s).collect(),
            point: states.iter().map(|st| st.point).collect(),
            tangent: states.iter().map(|st| st.tangent()).collect(),
            angle: states.iter().map(|st| st.angle).collect(),
            curvature: states.iter().map(|st| st.curvature[0]).collect(),
            curvature_rate: states.iter().map(|st| st.curvature[1]).collect(),
            moment: states.iter().map(|st| st.moment).collect(),
            pin_s: None,
            span_forces: None,
        }
    }

    /// Whether every number in the result is finite.
    pub fn is_finite(&self) -> bool {
        let scalars = [
            self.length,
            self.stiffness,
            self.energy,
            self.force[0],
            self.force[1],
            self.moment0,
        ];
        let vectors = self.point.iter().chain(&self.tangent).flatten();
        let series = [
            &self.s,
            &self.angle,
            &self.curvature,
            &self.curvature_rate,
            &self.moment,
        ];
        scalars.iter().chain(vectors).all(|v| v.is_finite())
            && series.iter().all(|v| v.iter().all(|x| x.is_finite()))
    }

    /// Pretty-printed JSON with a final newline. Numbers are written in the shortest form that
    /// reads back to the same `f64`.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("an Output always serialises");
        s.push('\n');
        s
    }

    /// Compact JSON on one line, without a newline (one line of `lath batch`).
    pub fn to_json_line(&self) -> String {
        serde_json::to_string(self).expect("an Output always serialises")
    }

    /// [`Output::to_json_line`] appended to `out` (room reserved for it first).
    pub fn write_json_line(&self, out: &mut Vec<u8>) {
        let pins = self.pin_s.as_ref().map_or(0, Vec::len);
        let forces = self.span_forces.as_ref().map_or(0, Vec::len);
        let numbers = 9 * self.s.len() + pins + 2 * forces;
        out.reserve(json_size_hint(numbers, &self.notes));
        serde_json::to_writer(out, self).expect("an Output always serialises");
    }

    /// CSV: the header `s,x,y,angle,curvature,curvature_rate,moment`, then one row per sample.
    /// Numbers are written in the shortest form that reads back to the same `f64` (Rust's
    /// `{:?}`: `0.1`, `1.0`, `1e-7`).
    pub fn to_csv(&self) -> String {
        let mut out = String::from("s,x,y,angle,curvature,curvature_rate,moment\n");
        for i in 0..self.s.len() {
            let row = [
                self.s[i],
                self.point[i][0],
                self.point[i][1],
                self.angle[i],
                self.curvature[i],
                self.curvature_rate[i],
                self.moment[i],
            ];
            let row: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
            out.push_str(&row.join(","));
            out.push('\n');
        }
        out
    }
}

/// Where the torsion of a sample is undefined: `kappa` below this fraction of the largest
/// `kappa` of the samples.
pub const TORSION_CUTOFF: f64 = 1e-8;

/// A computed spatial curve as data, sampled uniformly in arc length (both ends included), or
/// at the adaptive arc lengths of a chord tolerance ([`crate::Sampling`]).
///
/// Serialised to JSON with exactly these keys, in this order (the contract for other tools).
/// Vectors are `[x, y, z]`. `torsion` is `null` where it is undefined (`kappa` below
/// [`TORSION_CUTOFF`] times the largest `kappa` of the samples); other non-finite numbers
/// (which a successful march does not have) are written as `null` and read back as NaN.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpaceOutput {
    /// Arc length `L`.
    pub length: f64,
    /// Bending stiffness `beta`.
    pub stiffness: f64,
    /// The energy measure (`lath::Energy::name`).
    pub energy_kind: String,
    /// How the curve was computed.
    pub method: Method,
    /// Whether the computation met its conditions.
    pub converged: bool,
    /// Newton iterations or integration steps.
    pub iterations: usize,
    /// Largest residual (for a march: the drift of the integrated frame from orthonormality).
    #[serde(deserialize_with = "nan_if_null")]
    pub residual: f64,
    /// Estimated position error relative to the length.
    #[serde(deserialize_with = "nan_if_null")]
    pub error_estimate: f64,
    /// Collocation nodes or integration steps.
    pub nodes: usize,
    /// Choices the solver made (gauge fixing) or how it found the solution.
    pub notes: Vec<String>,
    /// The strain energy.
    #[serde(deserialize_with = "nan_if_null")]
    pub energy: f64,
    /// The constant internal force `[Fx, Fy, Fz]`.
    pub force: [f64; 3],
    /// The torque `mu` about the tangent carried by the natural frame.
    #[serde(deserialize_with = "nan_if_null")]
    pub torque: f64,
    /// The internal moment at the start, `M(0)`.
    pub moment0: [f64; 3],
    /// Arc length of each sample.
    pub s: Vec<f64>,
    /// Position of each sample.
    pub point: Vec<[f64; 3]>,
    /// Unit tangent `T` of each sample.
    pub tangent: Vec<[f64; 3]>,
    /// Curvature `kappa = |K|` (never negative) of each sample.
    pub curvature: Vec<f64>,
    /// Curvature vector `K = T'` of each sample.
    pub curvature_vector: Vec<[f64; 3]>,
    /// Curvature rate `kappa'` of each sample (0 where `kappa = 0`).
    pub curvature_rate: Vec<f64>,
    /// Torsion `tau` of each sample, `null` where it is undefined.
    pub torsion: Vec<Option<f64>>,
    /// `kappa tau` of each sample, defined everywhere (0 where `kappa = 0`).
    pub curvature_torsion: Vec<f64>,
    /// Internal moment `M(s)` of each sample.
    pub moment: Vec<[f64; 3]>,
    /// Finite element results only (absent otherwise): the worst stretch
    /// `| |r'(u)|/L - 1 |` of the discrete curve.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_stretch_error: Option<f64>,
    /// Splines through pins only: the arc length at each pin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pin_s: Option<Vec<f64>>,
    /// Splines through pins only: the constant force `[Fx, Fy, Fz]` of each span.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub span_forces: Option<Vec<[f64; 3]>>,
}

/// A finite element solution of `problem` as a [`SpaceSolution`] (its torque is the
/// problem's).
pub fn fem_space_solution(
    solution: &FemSolution,
    problem: &SpaceProblem,
) -> SpaceSolution<FemCurve> {
    SpaceSolution {
        curve: solution.curve.clone(),
        energy_kind: problem.energy,
        stiffness: problem.stiffness,
        force: solution.force,
        torque: problem.torque,
        energy: solution.energy,
        report: solution.report.clone(),
    }
}

impl SpaceOutput {
    /// A finite element solution of `problem` ([`Method::Fem`]), sampled as [`SpaceOutput::new`]
    /// does, with `max_stretch_error`. Its `error_estimate` is the solver's a-posteriori
    /// (Richardson) estimate of the position error relative to `L`, NaN (written `null`) where
    /// it was not computed.
    pub fn from_fem(solution: &FemSolution, problem: &SpaceProblem, samples: usize) -> Self {
        let mut out =
            SpaceOutput::new(&fem_space_solution(solution, problem), Method::Fem, samples);
        out.max_stretch_error = Some(solution.max_stretch_error);
        out
    }

    /// A finite element solution of `problem`, as [`SpaceOutput::from_fem`], sampled at the
    /// arc lengths `s` (in order).
    pub fn from_fem_at(solution: &FemSolution, problem: &SpaceProblem, s: &[f64]) -> Self {
        let mut out = SpaceOutput::at(&fem_space_solution(solution, problem), Method::Fem, s);
        out.max_stretch_error = Some(solution.max_stretch_error);
        out
    }

    /// Samples `solution` at the arc lengths `s` (in order; for example the adaptive ones of
    /// [`crate::Sampling::space_positions`]).
    pub fn at<C: SpaceCurve>(solution: &SpaceSolution<C>, method: Method, s: &[f64]) -> Self {
        let states: Vec<SpaceState> = s.iter().map(|&s| solution.curve.eval(s)).collect();
        Self::from_states(solution, method, &states)
    }

    /// Samples `solution` at `samples` points uniform in arc length (`samples >= 2`; fewer
    /// are taken as 2).
    pub fn new<C: SpaceCurve>(solution: &SpaceSolution<C>, method: Method, samples: usize) -> Self {
        Self::from_states(solution, method, &solution.curve.samples(samples.max(2)))
    }

    fn from_states<C: SpaceCurve>(
        solution: &SpaceSolution<C>,
        method: Method,
        states: &[SpaceState],
    ) -> Self {
        let r = &solution.report;
        let kmax = states.iter().map(|st| st.curvature()).fold(0.0, f64::max);
        let cutoff = TORSION_CUTOFF * kmax;
        SpaceOutput {
            length: solution.curve.length(),
            stiffness: solution.stiffness,
            energy_kind: solution.energy_kind.name(),
            method,
            converged: r.converged,
            iterations: r.iterations,
            residual: r.residual,
            error_estimate: r.error_estimate,
            nodes: r.nodes,
            notes: r.notes.clone(),
            energy: solution.energy,
            force: solution.force.to_array(),
            torque: solution.torque,
            moment0: solution.moment0().to_array(),
            s: states.iter().map(|st| st.s).collect(),
            point: states.iter().map(|st| st.point.to_array()).collect(),
            tangent: states.iter().map(|st| st.tangent.to_array()).collect(),
            curvature: states.iter().map(|st| st.curvature()).collect(),
            curvature_vector: states
                .iter()
                .map(|st| st.curvature_vector().to_array())
                .collect(),
            curvature_rate: states.iter().map(|st| st.curvature_rate()).collect(),
            torsion: states.iter().map(|st| st.torsion(cutoff)).collect(),
            curvature_torsion: states.iter().map(|st| st.curvature_torsion()).collect(),
            moment: states.iter().map(|st| st.moment.to_array()).collect(),
            max_stretch_error: None,
            pin_s: None,
            span_forces: None,
        }
    }

    /// Whether every number in the result is finite (an undefined torsion does not count).
    pub fn is_finite(&self) -> bool {
        let scalars = [
            self.length,
            self.stiffness,
            self.energy,
            self.torque,
            self.max_stretch_error.unwrap_or(0.0),
        ];
        let vectors = [&self.force, &self.moment0]
            .into_iter()
            .chain(&self.point)
            .chain(&self.tangent)
            .chain(&self.curvature_vector)
            .chain(&self.moment)
            .flatten();
        let series = [
            &self.s,
            &self.curvature,
            &self.curvature_rate,
            &self.curvature_torsion,
        ];
        scalars.iter().chain(vectors).all(|v| v.is_finite())
            && series.iter().all(|v| v.iter().all(|x| x.is_finite()))
            && self.torsion.iter().flatten().all(|x| x.is_finite())
    }

    /// Pretty-printed JSON with a final newline (shortest round-trip numbers).
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("an Output always serialises");
        s.push('\n');
        s
    }

    /// Compact JSON on one line, without a newline (one line of `lath batch`).
    pub fn to_json_line(&self) -> String {
        serde_json::to_string(self).expect("an Output always serialises")
    }

    /// [`SpaceOutput::to_json_line`] appended to `out` (room reserved for it first).
    pub fn write_json_line(&self, out: &mut Vec<u8>) {
        let pins = self.pin_s.as_ref().map_or(0, Vec::len);
        let forces = self.span_forces.as_ref().map_or(0, Vec::len);
        let numbers = 20 * self.s.len() + pins + 3 * forces;
        out.reserve(json_size_hint(numbers, &self.notes));
        serde_json::to_writer(out, self).expect("an Output always serialises");
    }

    /// CSV: the header `s,x,y,z,tx,ty,tz,curvature,curvature_rate,torsion,curvature_torsion,
    /// mx,my,mz`, then one row per sample, with an empty field where the torsion is
    /// undefined. Numbers as in [`Output::to_csv`].
    pub fn to_csv(&self) -> String {
        let mut out = String::from(
            "s,x,y,z,tx,ty,tz,curvature,curvature_rate,torsion,curvature_torsion,mx,my,mz\n",
        );
        let num = |v: f64| format!("{v:?}");
        for i in 0..self.s.len() {
            let mut row = vec![num(self.s[i])];
            row.extend(self.point[i].map(num));
            row.extend(self.tangent[i].map(num));
            row.push(num(self.curvature[i]));
            row.push(num(self.curvature_rate[i]));
            row.push(self.torsion[i].map(num).unwrap_or_default());
            row.push(num(self.curvature_torsion[i]));
            row.extend(self.moment[i].map(num));
            out.push_str(&row.join(","));
            out.push('\n');
        }
        out
    }
}
