//! Binary CLI files (long format: 127 layer, 130 polyline, 132 hatches) read back by
//! colain, an independent CLI parser from crates.io, and compared with what was written.
//!
//! colain reads coordinates by casting unaligned bytes to `f32` slices, which the
//! standard library's debug checks abort on; this package is built without debug
//! assertions (the workspace's `[profile.dev.package.mlsslice-conformance]` and
//! `[profile.dev.package.colain]`), so `cargo test --workspace` runs it as it is.
#![allow(
    clippy::unwrap_used,
    reason = "tests: a failed unwrap is a failed test"
)]

use colain::clitype::LongCLI;
use colain::{CLI, Point as _, Segment as _};
use mls_core::synth::{RevolvedShape, Sampling};
use mls_core::{MlsSurface, SurfaceOptions};
use mls_slicer::{
    CliOptions, PathRole, ProcessKind, Silent, SliceResult, SliceSettings, Toolpaths, slice,
    toolpaths, write_cli_binary, write_toolpaths_cli_binary,
};

/// The seed's can sliced for SLM at 4 mm per unit (8 mm tall), and its toolpaths.
fn can_slm() -> (SliceResult, Toolpaths) {
    let cloud = RevolvedShape::can().sample(6000, Sampling::QuasiUniform);
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default()).unwrap();
    let opts = SliceSettings::default()
        .with_process(ProcessKind::Slm)
        .with_units(Some(4.0))
        .resolve(&surface)
        .unwrap();
    let (result, _) = slice(&surface, &opts, &Silent).unwrap();
    let t = toolpaths(&result, &opts.process, opts.units_mm).unwrap();
    (result, t)
}

#[test]
fn colain_reads_our_contours_and_hatches() {
    let (_, t) = can_slm();
    let mut bytes = Vec::new();
    write_toolpaths_cli_binary(&mut bytes, &t, &CliOptions::default()).unwrap();
    let cli = CLI::<LongCLI>::new(&bytes).unwrap();
    let header = cli.header();
    assert!(header.binary);
    assert!((header.units - 1.0).abs() < 1e-12, "mm");
    assert_eq!(header.layers, Some(t.layers.len()));
    let layers: Vec<_> = cli.iter().collect();
    assert_eq!(layers.len(), t.layers.len());
    let mut hatches = 0;
    for (read, layer) in layers.iter().zip(&t.layers) {
        assert!((f64::from(read.height()) - layer.top).abs() < 1e-5);
        let contours: Vec<_> = layer
            .paths
            .iter()
            .filter(|p| p.role != PathRole::Hatch)
            .collect();
        let loops: Vec<_> = read.iter_loops().collect();
        assert_eq!(loops.len(), contours.len());
        for (l, p) in loops.iter().zip(&contours) {
            assert_eq!(l.id(), 1);
            let pts: Vec<[f32; 2]> = l.iter().collect();
            // Closed loops repeat their first point.
            assert_eq!(pts.len(), p.points.len() + usize::from(p.closed));
            for (a, b) in pts.iter().zip(&p.points) {
                assert!((f64::from(a.x()) - b[0]).abs() < 1e-4);
                assert!((f64::from(a.y()) - b[1]).abs() < 1e-4);
            }
            // Outer loops counter-clockwise (1), holes clockwise (0).
            assert!(l.dir() == 0 || l.dir() == 1);
        }
        let ours: Vec<_> = layer
            .paths
            .iter()
            .filter(|p| p.role == PathRole::Hatch)
            .collect();
        let theirs: Vec<[f32; 4]> = read
            .iter_hatches()
            .flat_map(|h| h.iter().copied().collect::<Vec<_>>())
            .collect();
        assert_eq!(theirs.len(), ours.len());
        for (s, p) in theirs.iter().zip(&ours) {
            let (a, b) = (s.start(), s.end());
            assert!((f64::from(a.x()) - p.points[0][0]).abs() < 1e-4);
            assert!((f64::from(a.y()) - p.points[0][1]).abs() < 1e-4);
            assert!((f64::from(b.x()) - p.points[1][0]).abs() < 1e-4);
            assert!((f64::from(b.y()) - p.points[1][1]).abs() < 1e-4);
        }
        hatches += theirs.len();
    }
    assert!(hatches > 1000, "{hatches} hatches");
}

#[test]
fn colain_reads_our_contour_files() {
    let (result, _) = can_slm();
    let mut bytes = Vec::new();
    write_cli_binary(
        &mut bytes,
        &result,
        &CliOptions::default().with_units_mm(4.0),
    )
    .unwrap();
    let cli = CLI::<LongCLI>::new(&bytes).unwrap();
    assert!((cli.header().units - 4.0).abs() < 1e-12);
    let layers: Vec<_> = cli.iter().collect();
    assert_eq!(layers.len(), result.layers.len());
    for (read, layer) in layers.iter().zip(&result.layers) {
        assert!((f64::from(read.height()) - layer.top).abs() < 1e-6);
        assert_eq!(read.iter_loops().count(), layer.contours.len());
        assert_eq!(read.iter_hatches().count(), 0);
    }
}
