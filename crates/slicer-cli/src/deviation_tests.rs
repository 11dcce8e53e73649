//! The measured deviation against a dense measurement and against the exact sphere.

use mls_core::synth::{self, Sampling};
use mls_core::{MlsSurface, Real, SurfaceOptions, Vec3};

use super::*;
use crate::contour::{ContourOptions, seeds_near, surface_seeds, trace_slice};

fn sphere() -> MlsSurface {
    let cloud = synth::sphere(20_000, 1.0, Sampling::QuasiUniform);
    MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.1)).unwrap()
}

fn contours_at(surface: &MlsSurface, height: Real) -> Vec<Contour> {
    let frame = LayerFrame::from_axis(Vec3::Z);
    let seeds = surface_seeds(surface, Vec3::Z);
    let opts = ContourOptions::new(2e-3);
    let near = seeds_near(&seeds, height, opts.seed_band_for(surface));
    trace_slice(surface, frame, height, &near, &opts).contours
}

/// The same walls with 64 points on each half-wall.
fn dense(
    surface: &MlsSurface,
    walls: LayerWalls,
    contours: &[Contour],
    cusp: Real,
) -> MeasuredDeviation {
    let mut probe = WallProbe::new(surface, Vec3::ZERO, 0.5 * surface.h(), cusp);
    let mut out = MeasuredDeviation::default();
    for c in contours {
        for &p in &c.points {
            for (sign, length) in [
                (-1.0, walls.slice_height - walls.bottom),
                (1.0, walls.top - walls.slice_height),
            ] {
                for k in 1..=64 {
                    let s = length * Real::from(k) / 64.0;
                    if s > 0.0 {
                        out.record(
                            probe
                                .signed_distance(p + Vec3::Z * (sign * s))
                                .map(|(d, _)| d),
                            p.z + sign * s,
                        );
                    }
                }
            }
        }
    }
    out
}

/// Layers on the unit sphere: (bottom, top, slice height), with bottom, top and middle cuts
/// up-facing, down-facing and across the equator, thin and thick.
const LAYERS: [(Real, Real, Real); 10] = [
    (0.30, 0.40, 0.30),   // up-facing, bottom cut: wall outward (no turn)
    (0.30, 0.40, 0.40),   // up-facing, top cut: wall inward (turn)
    (0.30, 0.40, 0.35),   // middle
    (-0.62, -0.5, -0.62), // down-facing, bottom cut: inward (turn)
    (-0.62, -0.5, -0.5),  // down-facing, top cut
    (-0.1, 0.12, 0.0),    // across the equator
    (-0.1, 0.12, -0.1),
    (0.85, 0.95, 0.9), // near the pole
    (0.6, 0.85, 0.6),  // a thick layer: the wall re-crosses the surface
    (0.1, 0.6, 0.35),  // 5 h thick: the walls reach past one neighbour query (WALL_REACH)
];

#[test]
fn the_end_and_the_turn_find_the_dense_maximum() {
    let surface = sphere();
    let frame = LayerFrame::from_axis(Vec3::Z);
    let cusp = 0.01;
    for (bottom, top, slice_height) in LAYERS {
        let contours = contours_at(&surface, slice_height);
        assert_eq!(contours.len(), 1);
        let walls = LayerWalls {
            bottom,
            top,
            slice_height,
        };
        let fast = measure_layer(&surface, frame, walls, &contours, cusp);
        let slow = dense(&surface, walls, &contours, cusp);
        assert_eq!(fast.unmeasured, 0, "{walls:?}");
        for (a, b, side) in [
            (fast.excess, slow.excess, "excess"),
            (fast.deficit, slow.deficit, "deficit"),
        ] {
            // Not above the dense maximum (the vertex point may fall between the dense
            // points, by 10⁻³ at most), and within 1% of it (or 10⁻⁵ where it is ~0).
            assert!(
                a <= b * (1.0 + 1e-3) + 1e-12,
                "{walls:?} {side}: {a} > dense {b}"
            );
            assert!(
                a >= 0.99 * b - 1e-5,
                "{walls:?} {side}: {a} vs dense {b} ({fast:?} {slow:?})"
            );
        }
    }
}

#[test]
fn the_measure_is_the_distance_to_the_sphere() {
    let surface = sphere();
    let frame = LayerFrame::from_axis(Vec3::Z);
    for (bottom, top, slice_height) in LAYERS {
        let contours = contours_at(&surface, slice_height);
        // The MLS sphere's radius, from its contour (the MLS shrinks a sphere slightly).
        let points = &contours[0].points;
        let radius = points.iter().map(|p| p.length()).sum::<Real>() / points.len() as Real;
        let walls = LayerWalls {
            bottom,
            top,
            slice_height,
        };
        let measured = measure_layer(&surface, frame, walls, &contours, 0.01);
        // Exactly: the wall at ρ from bottom to top against the sphere of that radius; the
        // signed distance √(ρ² + z²) − r is largest at an end (excess) or at z = 0 when the
        // wall spans it (deficit: ρ − r), else at the end nearer to z = 0.
        let rho = points[0].truncate().length();
        let f = |z: Real| rho.hypot(z) - radius;
        let ends = [f(bottom), f(top)];
        let inner = if bottom < 0.0 && top > 0.0 {
            f(0.0)
        } else {
            ends[0].min(ends[1])
        };
        let excess = ends[0].max(ends[1]).max(0.0);
        let deficit = (-inner).max(0.0);
        // The MLS sphere is round to ~1e-5 here; the distances agree to that.
        assert!(
            (measured.excess - excess).abs() < 3e-5,
            "{walls:?}: excess {} vs {excess}",
            measured.excess
        );
        assert!(
            (measured.deficit - deficit).abs() < 3e-5,
            "{walls:?}: deficit {} vs {deficit}",
            measured.deficit
        );
        assert_eq!(measured.cusp, measured.excess.max(measured.deficit));
    }
}

#[test]
fn containment_is_measured_on_both_sides() {
    let surface = sphere();
    let frame = LayerFrame::from_axis(Vec3::Z);
    // A bottom cut on an up-facing layer: outside the surface only (excess, contained).
    let up = LayerWalls {
        bottom: 0.3,
        top: 0.4,
        slice_height: 0.3,
    };
    let m = measure_layer(&surface, frame, up, &contours_at(&surface, 0.3), 0.01);
    assert!(m.excess > 1e-3 && m.deficit < 1e-7, "{m:?}");
    assert!(m.wrong_side(Containment::Excess) < 1e-7);
    assert_eq!(m.wrong_side(Containment::Deficient), m.excess);
    assert_eq!(m.wrong_side(Containment::Mid), 0.0);
    // Across the equator no single cut contains the sphere: the bottom cut's contour has
    // radius ρ(−0.1) < 1, so its wall is inside the sphere at the equator, by 1 − ρ ≈ 0.005.
    let across = LayerWalls {
        bottom: -0.1,
        top: 0.12,
        slice_height: -0.1,
    };
    let m = measure_layer(&surface, frame, across, &contours_at(&surface, -0.1), 0.01);
    assert!(m.deficit > 4e-3, "{m:?}");
    assert!(m.wrong_side(Containment::Excess) > 4e-3);
    // No contours: nothing measured.
    let none = measure_layer(&surface, frame, across, &[], 0.01);
    assert_eq!(none, MeasuredDeviation::default());
}

#[test]
fn near_and_far_distances_agree() {
    let surface = sphere();
    let mut probe = WallProbe::new(&surface, Vec3::ZERO, 0.5 * surface.h(), 0.01);
    // The MLS sphere's radius at this direction.
    let dir = Vec3::new(0.3, 0.5, -0.7).normalize();
    let on = probe.onto_surface(dir).unwrap().0;
    let radius = on.length();
    for offset in [-0.3, -0.15, -0.02, -0.005, 0.005, 0.02, 0.15, 0.3] {
        let w = dir * (radius + offset);
        let far = probe.far_distance(w).unwrap().0;
        let any = probe.signed_distance(w).unwrap().0;
        // The bracketed root along the ray agrees too, where the ray applies.
        let Ok(f) = probe.patch.gradient(w) else {
            continue; // no data within the cutoff: only the far method answers
        };
        let slope = f.gradient.length();
        let near = f.weight_sum >= surface.min_weight() && f.gradient.dot(f.normal) > 0.0;
        if near && f.g.abs() <= 0.25 * surface.h() * slope {
            let dir = f.gradient * (-f.g.signum() / slope);
            let t = probe.ray_root(w, dir, f.g, f.g.abs() / slope).unwrap();
            assert!(
                (t.copysign(f.g) - offset).abs() < 2e-5,
                "{offset}: bracketed {t}"
            );
        }
        assert!((far - offset).abs() < 2e-5, "{offset}: far {far}");
        assert!((any - offset).abs() < 2e-5, "{offset}: {any}");
    }
    // Beyond the data: no surface point to slide to is not an issue here (the sphere is
    // closed); far from any data g is undefined but the nearest point still answers.
    assert!(probe.signed_distance(dir * 3.0).is_some());
}

#[test]
fn the_farthest_points_height_is_kept_and_of_equals_the_lowest() {
    let at = |excess, excess_at, deficit, deficit_at| MeasuredDeviation {
        cusp: Real::max(excess, deficit),
        excess,
        deficit,
        points: 1,
        unmeasured: 0,
        excess_at,
        deficit_at,
    };
    let a = at(2.0, 0.5, 1.0, 0.1);
    let b = at(1.0, 0.9, 3.0, 0.7);
    for m in [a.max(b), b.max(a)] {
        assert_eq!((m.excess, m.excess_at), (2.0, 0.5));
        assert_eq!((m.deficit, m.deficit_at), (3.0, 0.7));
        assert_eq!(m.points, 2);
        assert_eq!(m.wrong_side_at(Containment::Deficient), Some(0.5));
        assert_eq!(m.wrong_side_at(Containment::Excess), Some(0.7));
        assert_eq!(m.wrong_side_at(Containment::Mid), None);
    }
    // Equal distances: the lower height, whichever way they combine.
    let c = at(2.0, 0.2, 0.0, 0.0);
    assert_eq!(a.max(c).excess_at, 0.2);
    assert_eq!(c.max(a).excess_at, 0.2);
    // Nothing on a side: no height for it.
    assert_eq!(c.wrong_side_at(Containment::Excess), None);
}
