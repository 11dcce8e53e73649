//! Contour tracing on analytic shapes.

use mls_core::synth::{self, Sampling, Torus};
use mls_core::{MlsSurface, PointCloud, Real, SurfaceOptions, Vec3};

use super::*;
use crate::model::{Contour, LayerFrame};

/// The seeds of a cloud with normals (its points), sorted by height.
pub(super) fn seeds_of(cloud: &PointCloud, frame: &LayerFrame) -> Vec<Seed> {
    let normals = cloud.normals.as_ref().unwrap();
    let mut seeds: Vec<Seed> = cloud
        .positions
        .iter()
        .zip(normals)
        .map(|(p, n)| Seed {
            point: *p,
            normal: *n,
            height: frame.height(*p),
        })
        .collect();
    seeds.sort_by(|a, b| a.height.total_cmp(&b.height));
    seeds
}

fn check_on_surface_and_plane(surface: &MlsSurface, c: &Contour, frame: &LayerFrame, height: Real) {
    for p in &c.points {
        assert!(
            (frame.height(*p) - height).abs() <= 1e-9 * surface.bbox().diagonal(),
            "off plane"
        );
        let proj = surface.project(*p).unwrap();
        assert!(
            (proj.point - *p).length() <= 1e-7 * surface.h(),
            "off surface by {}",
            (proj.point - *p).length()
        );
    }
}

#[test]
fn sphere_slice_is_one_ccw_circle_within_the_chord_bound() {
    let cloud = synth::sphere(20_000, 1.0, Sampling::QuasiUniform);
    let frame = LayerFrame::from_axis(Vec3::Z);
    let seeds = seeds_of(&cloud, &frame);
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.1)).unwrap();
    let chord = 1e-3;
    let opts = ContourOptions::new(chord);
    for height in [-0.8, -0.3, 0.0, 0.45, 0.9] {
        let near = seeds_near(&seeds, height, opts.seed_band_for(&surface));
        let out = trace_slice(&surface, frame, height, &near, &opts);
        assert_eq!(
            out.contours.len(),
            1,
            "height {height}: {:?}",
            out.contours
                .iter()
                .map(|c| (c.closed, c.points.len()))
                .collect::<Vec<_>>()
        );
        let c = &out.contours[0];
        assert!(c.closed && !c.hole);
        assert!(super::assemble::signed_area(&c.points, &frame) > 0.0);
        check_on_surface_and_plane(&surface, c, &frame, height);
        assert!(out.max_chord_error <= chord);
        // Step count close to what eq. 10 predicts for a circle of the section's radius.
        let rho = c.points[0].truncate().length();
        let dp = 2.0 * (2.0 * rho * chord - chord * chord).sqrt();
        let expected = std::f64::consts::TAU * rho / dp;
        let n = c.points.len() as Real;
        assert!(
            n >= 0.9 * expected && n <= 1.6 * expected,
            "height {height}: {n} points, eq. 10 says {expected:.0}"
        );
        // Every chord midpoint is within δs of the true section circle (plus MLS bias).
        for (i, a) in c.points.iter().enumerate() {
            let b = c.points[(i + 1) % c.points.len()];
            let mid = a.lerp(b, 0.5);
            let r_here = a.truncate().length();
            assert!(
                (r_here - mid.truncate().length()) <= chord * 1.01,
                "chord sag too large"
            );
        }
    }
}

#[test]
fn torus_equator_gives_an_outer_loop_and_a_hole() {
    let t = Torus {
        big_r: 1.0,
        small_r: 0.35,
    };
    let cloud = t.sample(40_000, Sampling::QuasiUniform);
    let frame = LayerFrame::from_axis(Vec3::Z);
    let seeds = seeds_of(&cloud, &frame);
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default()).unwrap();
    let opts = ContourOptions::new(5e-4);
    let near = seeds_near(&seeds, 0.1, opts.seed_band_for(&surface));
    let out = trace_slice(&surface, frame, 0.1, &near, &opts);
    assert_eq!(out.contours.len(), 2);
    assert!(out.contours[0].closed && !out.contours[0].hole);
    assert!(out.contours[1].closed && out.contours[1].hole);
    assert!(super::assemble::signed_area(&out.contours[1].points, &frame) < 0.0);
    for c in &out.contours {
        check_on_surface_and_plane(&surface, c, &frame, 0.1);
    }
    // Above the tube: no contour at all.
    let near = seeds_near(&seeds, 0.5, opts.seed_band_for(&surface));
    assert!(
        trace_slice(&surface, frame, 0.5, &near, &opts)
            .contours
            .is_empty()
    );
}

#[test]
fn a_hole_in_the_scan_gives_an_open_contour() {
    // A sphere with a cap of points removed around +x: a slice through the gap is open.
    let mut cloud = synth::sphere(20_000, 1.0, Sampling::QuasiUniform);
    let normals = cloud.normals.take().unwrap();
    let (positions, normals): (Vec<Vec3>, Vec<Vec3>) = cloud
        .positions
        .into_iter()
        .zip(normals)
        .filter(|(p, _)| p.x < 0.9)
        .unzip();
    let cloud = PointCloud::with_normals(positions, normals).unwrap();
    let frame = LayerFrame::from_axis(Vec3::Z);
    let seeds = seeds_of(&cloud, &frame);
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.1)).unwrap();
    let opts = ContourOptions::new(1e-3);
    let near = seeds_near(&seeds, 0.0, opts.seed_band_for(&surface));
    let out = trace_slice(&surface, frame, 0.0, &near, &opts);
    assert_eq!(out.contours.len(), 1);
    let c = &out.contours[0];
    assert!(!c.closed, "a contour across a scan hole must be open");
    // Its ends are at the hole's rim, not far inside it.
    for end in [c.points[0], *c.points.last().unwrap()] {
        assert!(end.x < 0.98 && end.x > 0.75, "end at {end}");
    }
    // Bridging the gap closes it.
    let gap = c.points[0].distance(*c.points.last().unwrap());
    let out = trace_slice(
        &surface,
        frame,
        0.0,
        &near,
        &opts.with_close_gaps(gap * 1.01),
    );
    assert!(out.contours[0].closed);
}

#[test]
fn a_grazing_plane_near_a_flat_cap_gives_each_loop_once() {
    // Regression: a closed loop's closing segment was not marked as covered, so a seed
    // beside it traced the same loop again (duplicates on the can's top layers).
    let cloud = synth::RevolvedShape::can().sample(20_000, Sampling::QuasiUniform);
    let frame = LayerFrame::from_axis(Vec3::Z);
    let seeds = seeds_of(&cloud, &frame);
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default()).unwrap();
    let opts = ContourOptions::new(0.005);
    for height in [1.9476795536130416, 1.988241063475063, 1.99875] {
        let near = seeds_near(&seeds, height, opts.seed_band_for(&surface));
        let out = trace_slice(&surface, frame, height, &near, &opts);
        assert_eq!(
            out.contours.len(),
            1,
            "height {height}: {} contours",
            out.contours.len()
        );
    }
}
