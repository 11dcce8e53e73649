//! The data's edge ([`DataEdge`], [`MlsSurface::data_coverage`]) on shapes with holes cut
//! at known places.

use std::f64::consts::PI;

use super::*;
use crate::synth::{self, RevolvedShape, Sampling};

use rand::{Rng as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;

/// The can's wall with the window |φ| < 0.5, 0.6 < z < 1.4 cut out.
fn windowed_can(n: usize, sampling: Sampling) -> MlsSurface {
    let cloud = synth::cut_out(&RevolvedShape::can().sample(n, sampling), |p| {
        p.y.atan2(p.x).abs() < 0.5 && p.z > 0.6 && p.z < 1.4
    });
    MlsSurface::new(
        cloud,
        &SurfaceOptions::default().with_kind(SurfaceKind::Apss),
    )
    .unwrap()
}

/// The point of the can's wall (radius 1) at angle φ and height z, with its normal.
fn wall(phi: Real, z: Real) -> (Vec3, Vec3) {
    let n = Vec3::new(phi.cos(), phi.sin(), 0.0);
    (n + Vec3::Z * z, n)
}

#[test]
fn the_angular_gap_is_small_inside_pi_on_the_edge_and_larger_beyond() {
    let s = windowed_can(40_000, Sampling::QuasiUniform);
    let spacing = s.spacing();
    // Along z = 1, from far inside the data (φ = −2) into the window (its edge at −0.5).
    let at = |phi: Real| {
        let (p, n) = wall(phi, 1.0);
        s.data_coverage(p, n, &DataEdge::DEFAULT)
    };
    let inside = at(-2.0);
    assert!(inside.angular_gap < 0.4 * PI, "{inside:?}");
    assert!(inside.centroid_offset < 0.1, "{inside:?}");
    assert!(inside.nearest < spacing, "{inside:?}");
    // On the exact edge the last samples lie up to half a spacing behind: a little over a
    // half plane is empty.
    let edge = at(-0.5);
    assert!(
        edge.angular_gap > 0.9 * PI && edge.angular_gap < 1.4 * PI,
        "{edge:?}"
    );
    assert!(edge.centroid_offset > 0.3, "{edge:?}");
    let beyond = at(-0.5 + 2.0 * spacing);
    assert!(beyond.angular_gap > 1.3 * PI, "{beyond:?}");
    let deep = at(0.0);
    assert_eq!(deep.neighbors, 0, "{deep:?}");
    assert!((deep.angular_gap - 2.0 * PI).abs() < 1e-12);
}

#[test]
fn the_flagged_region_starts_within_a_spacing_of_the_exact_edge() {
    // The edge test (the angular gap) flags the data's edge; on random samples the
    // distance test also flags gaps inside the data, which the march crosses.
    for sampling in [Sampling::QuasiUniform, Sampling::Random(3)] {
        let s = windowed_can(40_000, sampling);
        let spacing = s.spacing();
        let edge = DataEdge::DEFAULT;
        for z in [0.8, 1.0, 1.2] {
            // Walk from inside the data into the window in steps of a tenth of a spacing;
            // the first point flagged, against the exact edge at φ = −0.5 (arc length on
            // the unit circle = angle).
            let step = 0.1 * spacing;
            let mut phi = -0.5 - 4.0 * spacing;
            while phi < 0.0 {
                let (p, n) = wall(phi, z);
                if !edge.surrounds(&s.data_coverage(p, n, &edge)) {
                    break;
                }
                phi += step;
            }
            let off = (phi + 0.5) / spacing;
            assert!(
                off.abs() <= 1.0,
                "{sampling:?} z {z}: flagged {off:.2} spacings from the edge"
            );
            if sampling == Sampling::QuasiUniform {
                let (p, n) = wall(phi - step, z);
                assert!(s.is_within_data(p, n, &edge), "z {z}");
            }
        }
    }
}

#[test]
fn the_interior_of_random_and_noisy_samples_is_surrounded() {
    // No false edge anywhere inside the data: 5000 random places on a noisy random sphere.
    let mut cloud = synth::sphere(20_000, 1.0, Sampling::Random(9));
    synth::add_normal_noise(&mut cloud, 0.005, 2);
    let s = MlsSurface::new(
        cloud,
        &SurfaceOptions::default().with_recompute_normals(true),
    )
    .unwrap();
    let edge = DataEdge::DEFAULT;
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let mut worst: Real = 0.0;
    let mut far = 0;
    for _ in 0..5000 {
        let n = Vec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        )
        .normalize();
        let p = s.project(n).unwrap();
        let c = s.data_coverage(p.point, p.normal, &edge);
        worst = worst.max(c.angular_gap);
        assert!(edge.surrounds(&c), "false edge at {}: {c:?}", p.point);
        far += usize::from(!edge.is_near(&c));
    }
    // Measured: the widest gap 0.52π; 244 of the 5000 places (4.9%; e^−π = 4.3% for a
    // Poisson sample) are more than a spacing from every point: the gaps of random
    // sampling, which the march crosses.
    assert!(worst < 0.7 * PI, "widest interior gap {:.2}π", worst / PI);
    assert!(far < 400, "{far} of 5000 places farther than a spacing");
}

#[test]
fn a_hole_smaller_than_the_disc_is_found_by_the_distance_test() {
    // A round hole of radius 2 spacings: its middle is surrounded by its rim (the angular
    // gap misses it), but no point is within a spacing.
    let base = RevolvedShape::can().sample(40_000, Sampling::QuasiUniform);
    let spacing = MlsSurface::new(base.clone(), &SurfaceOptions::default())
        .unwrap()
        .spacing();
    let (centre, normal) = wall(2.0, 1.0);
    let cloud = synth::cut_out(&base, |p| p.distance(centre) < 2.0 * spacing);
    let s = MlsSurface::new(cloud, &SurfaceOptions::default()).unwrap();
    let edge = DataEdge::DEFAULT;
    let c = s.data_coverage(centre, normal, &edge);
    assert!(edge.surrounds(&c), "{c:?}");
    assert!(!edge.is_near(&c), "{c:?}");
    assert!(!s.is_within_data(centre, normal, &edge));
}

#[test]
fn bad_edge_options_are_refused() {
    let ok = DataEdge::DEFAULT;
    assert!(ok.validate().is_ok());
    for bad in [
        DataEdge { radius: 0.0, ..ok },
        DataEdge {
            radius: Real::NAN,
            ..ok
        },
        ok.with_limits(Some(7.0), None, None),
        ok.with_limits(None, Some(1.5), None),
        ok.with_limits(None, None, Some(-1.0)),
    ] {
        assert!(
            matches!(bad.validate(), Err(MlsError::InvalidParameter { .. })),
            "{bad:?}"
        );
    }
}
