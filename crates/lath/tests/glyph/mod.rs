//! libspiro's 15-point test glyph (issue #5's benchmark; `examples/glyph.toml`): a closed curve,
//! libspiro marks pins 0, 1, 7, 8 as corners. Shared by the tests, benches and examples with
//! `#[path = ".../tests/glyph/mod.rs"] mod glyph;`.

/// The glyph's points, in order.
pub const GLYPH: [[f64; 2]; 15] = [
    [334.0, 117.0],
    [305.0, 176.0],
    [212.0, 142.0],
    [159.0, 171.0],
    [224.0, 237.0],
    [347.0, 335.0],
    [202.0, 467.0],
    [81.0, 429.0],
    [114.0, 368.0],
    [201.0, 402.0],
    [276.0, 369.0],
    [218.0, 308.0],
    [91.0, 211.0],
    [124.0, 111.0],
    [229.0, 82.0],
];
