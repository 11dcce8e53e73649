//! End-to-end tests of the facade: the library pipeline as a cargo user calls it.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use mlsslice::core::synth::{self, Sampling, Torus};
use mlsslice::core::{MlsSurface, SurfaceOptions, Vec3};
use mlsslice::slicer::{
    Containment, Format, LayerFrame, OutputOptions, Payload, PlanOptions, Silent, SliceOptions,
    slice,
};

/// A torus sliced along z: every layer through the tube has an outer loop and a hole, all
/// points on their planes, the chord bound held, and the JSON names every layer.
#[test]
fn torus_through_the_facade() {
    let torus = Torus {
        big_r: 1.0,
        small_r: 0.35,
    };
    let cloud = torus.sample(20_000, Sampling::QuasiUniform);
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default()).unwrap();
    let plan = PlanOptions::default()
        .with_cusp(0.01)
        .with_containment(Containment::Mid)
        .with_layer_limits(0.0025, 0.1);
    let opts = SliceOptions::new(Vec3::Z, plan, 0.005);
    let (result, layer_plan) = slice(&surface, &opts, &Silent).unwrap();
    assert_eq!(result.layers.len(), layer_plan.layers.len());
    let frame = LayerFrame::from_axis(Vec3::Z);
    let mut with_hole = 0;
    for layer in &result.layers {
        assert!(
            layer.contours.iter().all(|c| c.closed),
            "open contour at {}",
            layer.slice_height
        );
        for c in &layer.contours {
            assert!(
                c.points
                    .iter()
                    .all(|p| (frame.height(*p) - layer.slice_height).abs() < 1e-12)
            );
        }
        // Away from the top and bottom of the tube a plane cuts two circles.
        if layer.slice_height.abs() < 0.3 {
            assert_eq!(layer.contours.len(), 2, "at {}", layer.slice_height);
            assert!(!layer.contours[0].hole && layer.contours[1].hole);
            with_hole += 1;
        }
    }
    assert!(with_hole > 5);
    assert!(result.stats.max_chord_error <= 0.005);
    assert!(result.stats.max_cusp <= 0.01 * (1.0 + 1e-9));
    let mut json = Vec::new();
    Payload::Layers(&result)
        .write(&mut json, Format::Json, &OutputOptions::default())
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&json).unwrap();
    assert_eq!(v["layers"].as_array().unwrap().len(), result.layers.len());
}

/// The same sphere sliced twice gives the same layers: the pipeline is deterministic.
#[test]
fn slicing_is_deterministic() {
    let cloud = synth::sphere(8000, 1.0, Sampling::Random(2));
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default()).unwrap();
    let opts = SliceOptions::new(
        Vec3::Z,
        PlanOptions::default()
            .with_cusp(0.02)
            .with_layer_limits(0.005, 0.2),
        0.01,
    );
    let (a, _) = slice(&surface, &opts, &Silent).unwrap();
    let (b, _) = slice(&surface, &opts, &Silent).unwrap();
    assert_eq!(a.layers, b.layers);
}
