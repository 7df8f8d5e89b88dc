//! Figures: panels of curves and profiles drawn as SVG or PNG (`lath plot`).
//!
//! A [`Figure`] is data: a grid of [`Panel`]s, each with polylines ([`Line`]), groups of
//! separate segments ([`Segments`]: curvature combs, vectors) and markers ([`Markers`]) in
//! its own coordinates, with axes, ticks, labels and an optional legend. [`Figure::to_svg`]
//! and [`Figure::to_png`] draw it with `plotters` (no system font library: the text is
//! measured, and for PNG drawn, with a bundled subset of DejaVu Sans). Non-finite data are a
//! [`PlotError`], never a panic.
//!
//! [`curve_figure`] and [`space_figure`] build the figure of `lath plot` from a result: the
//! curve (plane) or its plan, elevation and isometric views (3D), with an optional curvature
//! comb, and the profiles of `kappa`, `kappa'`, `tau` (3D) and the moment against arc length.
//!
//! ```
//! use lath_io::plot::{Color, Figure, Line, Panel};
//! let mut panel = Panel::new("a parabola", "x", "y");
//! let points = (0..=20).map(|i| { let x = i as f64 / 10.0 - 1.0; [x, x * x] }).collect();
//! panel.lines.push(Line::new(points, Color::BLUE).with_label("y = x²"));
//! panel.legend = true;
//! let figure = Figure { panels: vec![panel], columns: 1, ..Figure::default() };
//! let svg = figure.to_svg().unwrap();
//! assert!(svg.contains("a parabola"));
//! ```

mod curve;
mod error;
mod figure;
mod font;
mod render;
mod space;
mod ticks;

#[cfg(test)]
mod tests;

pub use curve::{curve_figure, figure, PlotOptions};
pub use error::PlotError;
pub use figure::{Color, Figure, Line, Markers, Panel, Segments, MAX_WIDTH};
pub use space::space_figure;
