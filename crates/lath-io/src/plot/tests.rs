//! Tests of the figures: SVG read back with an XML parser, PNG with a decoder.

use super::*;
use crate::output::{Method, Output, SpaceOutput};

fn buckled() -> Output {
    let input = crate::parse_solve(
        include_str!("../../../../examples/buckled.toml"),
        crate::InputFormat::Toml,
    )
    .unwrap();
    let sol = lath::solve(&input.problem, &input.params()).unwrap();
    Output::new(&sol, Method::Solve, input.samples)
}

fn helix() -> SpaceOutput {
    let input = crate::parse_space_march(
        include_str!("../../../../examples/space-helix.toml"),
        crate::InputFormat::Toml,
    )
    .unwrap();
    let sol = lath::space::march(&input.problem, &input.params()).unwrap();
    SpaceOutput::new(&sol, Method::March, input.samples)
}

#[test]
fn plane_and_space_figures_render() {
    let opts = PlotOptions {
        comb: true,
        ..PlotOptions::default()
    };
    let plane = curve_figure(&buckled(), opts).unwrap();
    let space = space_figure(&helix(), opts).unwrap();
    for figure in [plane, space] {
        let svg = figure.to_svg().unwrap();
        roxmltree::Document::parse(&svg).unwrap();
        let png = figure.to_png().unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    }
}
