//! The curve as a polyline for CAD and 3D programs: Wavefront OBJ and AutoCAD R12 ASCII DXF.
//!
//! Both take the sample points as `[x, y, z]` (z = 0 for a plane curve). Numbers are written
//! in the shortest form that reads back to the same `f64` (Rust's `{:?}`: `0.1`, `1.0`,
//! `1e-7`).

use std::fmt::Write as _;

/// Wavefront OBJ: a comment with the energy kind, length and sample count, one `v x y z` line
/// per point, then one `l 1 2 ... n` line (the polyline through them, 1-based).
///
/// ```
/// let obj = lath_io::format::cad::to_obj("des", 1.5, &[[0.0, 0.0, 0.0], [1.0, 0.5, 1e-7]]);
/// assert_eq!(
///     obj,
///     "# lath curve: energy des, length 1.5, 2 samples\nv 0.0 0.0 0.0\nv 1.0 0.5 1e-7\nl 1 2\n"
/// );
/// ```
pub fn to_obj(energy_kind: &str, length: f64, points: &[[f64; 3]]) -> String {
    let mut out = format!(
        "# lath curve: energy {energy_kind}, length {length:?}, {} samples\n",
        points.len()
    );
    for [x, y, z] in points {
        let _ = writeln!(out, "v {x:?} {y:?} {z:?}");
    }
    if points.len() >= 2 {
        out.push('l');
        for i in 1..=points.len() {
            let _ = write!(out, " {i}");
        }
        out.push('\n');
    }
    out
}

/// AutoCAD R12 ASCII DXF (`$ACADVER` `AC1009`): a HEADER section (with the extents of the
/// points) and an ENTITIES section with one 3D `POLYLINE` on layer `0` (group 66 = 1,
/// group 70 = 8), one `VERTEX` per point (group 70 = 32, with 10/20/30 coordinates), then
/// `SEQEND`; then `EOF`. Group codes are right-aligned in 3 columns, as AutoCAD writes them.
///
/// ```
/// let dxf = lath_io::format::cad::to_dxf(&[[0.0, 0.0, 0.0], [1.0, 0.5, 0.1]]);
/// assert!(dxf.starts_with("  0\nSECTION\n  2\nHEADER\n  9\n$ACADVER\n  1\nAC1009\n"));
/// assert!(dxf.contains("  9\n$EXTMAX\n 10\n1.0\n 20\n0.5\n 30\n0.1\n"));
/// assert!(dxf.contains("  0\nVERTEX\n  8\n0\n 10\n1.0\n 20\n0.5\n 30\n0.1\n 70\n32\n"));
/// assert_eq!(dxf.matches("VERTEX").count(), 2);
/// assert!(dxf.ends_with("  0\nSEQEND\n  8\n0\n  0\nENDSEC\n  0\nEOF\n"));
/// ```
pub fn to_dxf(points: &[[f64; 3]]) -> String {
    let mut out = String::new();
    let mut pair = |code: i32, value: &str| {
        let _ = writeln!(out, "{code:>3}\n{value}");
    };
    let num = |v: f64| format!("{v:?}");
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if points.is_empty() {
        lo = [0.0; 3];
        hi = [0.0; 3];
    }
    pair(0, "SECTION");
    pair(2, "HEADER");
    pair(9, "$ACADVER");
    pair(1, "AC1009");
    for (name, p) in [("$EXTMIN", lo), ("$EXTMAX", hi)] {
        pair(9, name);
        pair(10, &num(p[0]));
        pair(20, &num(p[1]));
        pair(30, &num(p[2]));
    }
    pair(0, "ENDSEC");
    pair(0, "SECTION");
    pair(2, "ENTITIES");
    pair(0, "POLYLINE");
    pair(8, "0");
    pair(66, "1");
    pair(10, "0.0");
    pair(20, "0.0");
    pair(30, "0.0");
    pair(70, "8");
    for p in points {
        pair(0, "VERTEX");
        pair(8, "0");
        pair(10, &num(p[0]));
        pair(20, &num(p[1]));
        pair(30, &num(p[2]));
        pair(70, "32");
    }
    pair(0, "SEQEND");
    pair(8, "0");
    pair(0, "ENDSEC");
    pair(0, "EOF");
    out
}
