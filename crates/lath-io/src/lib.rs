//! Problem files and output formats for [lath].
//!
//! - [`problem`]: TOML or JSON problem files into [`lath::PlaneProblem`] ([`read_solve`],
//!   [`parse_solve`]), [`lath::MarchProblem`] ([`read_march`], [`parse_march`]) or
//!   [`lath::space::SpaceMarchProblem`] ([`parse_space_march`]; either march by dimension:
//!   [`read_any_march`], [`parse_any_march`]) or [`lath::space::SpaceProblem`] for the spatial
//!   spectral solver or the finite element solver ([`SpaceMethod`]; either solve by dimension:
//!   [`read_any_solve`], [`parse_any_solve`]), with
//!   the output `samples` and the `tolerance`; every input error names its dotted key.
//! - [`output`]: a solution as data ([`Output`], 3D [`SpaceOutput`], also of the finite
//!   element solver: [`SpaceOutput::from_fem`]), written as JSON (the contract for other
//!   tools) or CSV.
//! - [`pins`]: spline problems through pins ([`parse_pins`], `lath::plane::spline`);
//!   [`pins_output`]: their outputs, every format through the pins (samples at each `pin_s`,
//!   a CSV `pin` column, SVG fitted span by span with the pins drawn).
//! - [`result_file`]: a JSON result read back ([`parse_output`], [`AnyOutput`]).
//! - [`mod@sampling`]: uniform samples, or adaptive ones to a chord tolerance ([`Sampling`]),
//!   for every sampled format.
//! - [`cad`]: the curve as a polyline, Wavefront OBJ ([`to_obj`]) or AutoCAD R12 DXF
//!   ([`to_dxf`]).
//! - [`svg`]: the curve (a 3D curve's plan view) drawn as fitted cubic Beziers, optionally
//!   with a curvature comb.
//! - [`plot`] (feature `plot`, on by default): figures (panels of curves and profiles, with
//!   axes and legends) as SVG or PNG, and the figures of `lath plot`
//!   ([`plot::curve_figure`], [`plot::space_figure`]).
//! - [`figures`] (feature `plot`): the paper's Figs. 1 and 3-8 recomputed with the library's
//!   solvers, each a data struct with its caption and a [`plot::Figure`] (`lath figures`;
//!   [`figures::build`], [`figures::all`]).
//! - [`mod@write`]: choosing a format ([`OutputFormat`], [`render`]) and atomic file writes
//!   ([`write_atomic`], in parts: [`AtomicFile`]).
//!
//! ```
//! use lath_io::{parse_solve, parse_space_march, InputFormat};
//! let input = parse_solve(
//!     "length = 1\n[start]\npoint = [0, 0]\nangle = 0\n[end]\npoint = [0.5, 0]\nangle = 0\n",
//!     InputFormat::Toml,
//! )
//! .unwrap();
//! assert_eq!(input.problem.end.point, Some([0.5, 0.0]));
//! assert_eq!(input.samples, 101);
//!
//! // parse_solve reads plane problems only; 3D ones are read by parse_any_solve:
//! let err = parse_solve("length = 1\n[start]\npoint = [0, 0, 1]\n", InputFormat::Toml);
//! assert_eq!(
//!     err.unwrap_err().to_string(),
//!     "start.point: 3D boundary value problems are not supported yet"
//! );
//!
//! let input = parse_space_march(
//!     "length = 1\n[start]\ntangent = [0, 0, 2]\n[load]\nforce = [0, 0, 1]\n",
//!     InputFormat::Toml,
//! )
//! .unwrap();
//! assert_eq!(input.problem.tangent, lath::space::DVec3::Z);
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod cad;
mod error;
#[cfg(feature = "plot")]
pub mod figures;
pub mod output;
pub mod pins;
mod pins_json;
pub mod pins_output;
#[cfg(feature = "plot")]
pub mod plot;
pub mod problem;
pub mod result_file;
pub mod sampling;
pub mod space_pins;
pub mod svg;
pub mod write;

pub use cad::{to_dxf, to_obj};
pub use error::Error;
pub use output::{fem_space_solution, Method, Output, SpaceOutput};
pub use pins::{parse_any_pins, parse_pins, AnyPins, PinsInput};
pub use problem::{
    nearest_branch, parse_any, parse_any_march, parse_any_solve, parse_march, parse_solve,
    parse_space_march, read_any_march, read_any_solve, read_march, read_solve, read_text, AnyMarch,
    AnySolve, InputFormat, MarchInput, ProblemInput, SolveInput, SpaceMarchInput, SpaceMethod,
    SpaceSolveInput, DEFAULT_SAMPLES, DEFAULT_TOLERANCE, MAX_ELEMENTS, MAX_SAMPLES,
};
pub use result_file::{looks_like_output, parse_output, AnyOutput};
pub use sampling::{check_chord_tolerance, Sampling, MAX_ADAPTIVE_VERTICES};
pub use space_pins::{parse_space_pins, SpacePinsInput};
pub use svg::{
    check_accuracy, fit_curve, fit_curve_through, fit_curve_to, to_svg, to_svg_space,
    to_svg_through, FitCurve, SvgOptions, FIT_ACCURACY,
};
pub use write::{
    render, render_fem, render_fem_sampled, render_sampled, render_space, render_space_sampled,
    write_atomic, write_stdout, AtomicFile, OutputFormat,
};

#[cfg(test)]
mod tests;
