//! Open contours end where the data does ([`ContourOptions::data_edge`]): shapes with
//! holes cut at known places, whose exact edges are known.

use mls_core::synth::{self, RevolvedShape, Sampling};
use mls_core::{MlsSurface, PointCloud, Real, SurfaceOptions, Vec3};

use super::tests::seeds_of;
use super::*;
use crate::model::{Contour, LayerFrame};

/// The contours of the plane z = `height`.
fn slice(
    cloud: &PointCloud,
    surface: &MlsSurface,
    height: Real,
    opts: &ContourOptions,
) -> Vec<Contour> {
    let frame = LayerFrame::from_axis(Vec3::Z);
    let seeds = seeds_of(cloud, &frame);
    let near = seeds_near(&seeds, height, opts.seed_band_for(surface));
    trace_slice(surface, frame, height, &near, opts).contours
}

/// The largest distance from a contour point to the nearest input point, in spacings.
fn farthest_from_data(surface: &MlsSurface, c: &Contour) -> Real {
    c.points
        .iter()
        .map(|p| surface.index().nearest(*p).dist2.sqrt())
        .fold(0.0, Real::max)
        / surface.spacing()
}

/// The can with the window |φ| < 0.5, 0.6 < z < 1.4 cut out of its wall.
fn windowed_can(n: usize, sampling: Sampling) -> PointCloud {
    synth::cut_out(&RevolvedShape::can().sample(n, sampling), |p| {
        p.y.atan2(p.x).abs() < 0.5 && p.z > 0.6 && p.z < 1.4
    })
}

#[test]
fn a_slice_across_a_window_ends_at_its_exact_edges() {
    for sampling in [Sampling::QuasiUniform, Sampling::Random(5)] {
        let cloud = windowed_can(40_000, sampling);
        let surface = MlsSurface::new(cloud.clone(), &SurfaceOptions::default()).unwrap();
        let spacing = surface.spacing();
        let opts = ContourOptions::new(1e-3);
        for height in [0.8, 1.0, 1.2] {
            let contours = slice(&cloud, &surface, height, &opts);
            assert_eq!(contours.len(), 1, "{sampling:?} z {height}");
            let c = &contours[0];
            assert!(
                !c.closed,
                "{sampling:?} z {height}: closed across the window"
            );
            // Both ends at the window's edges φ = ±0.5 (arc length = angle on the unit
            // circle), within a spacing: not past them, and not short of them by more.
            // Measured: 0.2 to 0.7 spacings short of the edge, on the data's side.
            for end in [c.points[0], c.points[c.points.len() - 1]] {
                let off = (end.y.atan2(end.x).abs() - 0.5) / spacing;
                assert!(
                    (-1.0..=1.0).contains(&off),
                    "{sampling:?} z {height}: end {off:.2} spacings from the edge"
                );
            }
            // Every point within a spacing of the data (measured: 0.92 at most on the even
            // sampling, 0.996 on the random one, whose gaps the contour crosses with one
            // chord; 1.32 when a vertex was placed in them).
            let far = farthest_from_data(&surface, c);
            assert!(
                far <= 1.0,
                "{sampling:?} z {height}: a point {far:.2} spacings off"
            );
        }
        // Below and above the window the wall is whole: one closed loop.
        for height in [0.4, 1.6] {
            let contours = slice(&cloud, &surface, height, &opts);
            assert!(
                contours.len() == 1 && contours[0].closed,
                "{sampling:?} z {height}"
            );
        }
    }
}

#[test]
fn without_the_data_edge_the_contour_runs_past_it() {
    // The feature's counter-test: with only the fading weight to stop it, the march
    // follows the surface's extrapolation into the window, by more than a spacing
    // (measured: 1.57, with a point 2.1 spacings from the data).
    let cloud = windowed_can(40_000, Sampling::QuasiUniform);
    let surface = MlsSurface::new(cloud.clone(), &SurfaceOptions::default()).unwrap();
    let opts = ContourOptions::new(1e-3).with_data_edge(None);
    let contours = slice(&cloud, &surface, 1.0, &opts);
    let past = contours
        .iter()
        .flat_map(|c| [c.points[0], c.points[c.points.len() - 1]])
        .map(|end| (end.y.atan2(end.x).abs() - 0.5) / surface.spacing())
        .fold(Real::INFINITY, Real::min);
    assert!(past < -1.0, "ends only {past:.2} spacings into the window");
    assert!(
        contours
            .iter()
            .any(|c| farthest_from_data(&surface, c) > 1.5)
    );
}

/// The can (40 000 quasi-uniform points) with the points where `cut(p, spacing)` holds
/// removed, `spacing` being the whole can's; the cut cloud, its surface and that spacing.
fn can_cut_by(cut: impl Fn(Vec3, Real) -> bool) -> (PointCloud, MlsSurface, Real) {
    let base = RevolvedShape::can().sample(40_000, Sampling::QuasiUniform);
    let spacing = MlsSurface::new(base.clone(), &SurfaceOptions::default())
        .unwrap()
        .spacing();
    let cloud = synth::cut_out(&base, |p| cut(p, spacing));
    let surface = MlsSurface::new(cloud.clone(), &SurfaceOptions::default()).unwrap();
    (cloud, surface, spacing)
}

#[test]
fn a_small_round_hole_is_not_bridged() {
    // A hole of radius 3 spacings on the wall: its rim surrounds its middle (the angular
    // test alone would miss it); the slice through its middle ends at the rim, ±3 spacings
    // from the centre along the wall (measured: ends 0.56 and 0.70 spacings inside the
    // rim, every point within 0.96 spacings of the data).
    let centre = Vec3::new(2.0_f64.cos(), 2.0_f64.sin(), 1.0);
    let (cloud, surface, spacing) = can_cut_by(|p, spacing| p.distance(centre) < 3.0 * spacing);
    let radius = 3.0 * spacing;
    let contours = slice(&cloud, &surface, 1.0, &ContourOptions::new(1e-3));
    assert_eq!(contours.len(), 1);
    let c = &contours[0];
    assert!(!c.closed, "the small hole was bridged");
    for end in [c.points[0], c.points[c.points.len() - 1]] {
        // Angle from the hole's centre along the unit circle, against the rim at ±radius.
        let off = ((end.y.atan2(end.x) - 2.0).abs() - radius) / spacing;
        assert!(
            (-1.0..=1.0).contains(&off),
            "end {off:.2} spacings from the rim"
        );
    }
    assert!(farthest_from_data(&surface, c) <= 1.0);
}

#[test]
fn narrow_gaps_of_the_sampling_are_crossed_with_no_vertex_in_them() {
    // Eight vertical slots 2.4 spacings wide cut out of the can's wall: the points
    // surround their middle, none within a spacing. The slice crosses them (one closed
    // loop) and places no vertex in them: every point within a spacing of the data
    // (measured: 0.98 at most; 1.30 when the march left its vertices in the slots, as
    // it did before the gaps were bridged by one chord).
    let (cloud, surface, _) = can_cut_by(|p, spacing| {
        let phi = p.y.atan2(p.x);
        (0..8).any(|k| {
            let centre = -3.0 + 0.75 * Real::from(k);
            (phi - centre).abs() < 1.2 * spacing && p.z > 0.5 && p.z < 1.5
        })
    });
    for height in [0.8, 0.9, 1.0, 1.1, 1.2] {
        let contours = slice(&cloud, &surface, height, &ContourOptions::new(1e-3));
        assert!(
            contours.len() == 1 && contours[0].closed,
            "z {height}: the slots broke the loop ({} contours)",
            contours.len()
        );
        let far = farthest_from_data(&surface, &contours[0]);
        assert!(
            far <= 1.0,
            "z {height}: a vertex {far:.2} spacings off the data"
        );
    }
}
