use super::*;
use crate::synth::Torus;

fn shapes() -> Vec<(&'static str, RevolvedShape)> {
    vec![
        ("can", RevolvedShape::can()),
        ("wine_glass", RevolvedShape::wine_glass()),
        ("reducer", RevolvedShape::reducer()),
    ]
}

/// Arc lengths that stay `margin` away from the joins of segments (where curvature jumps).
fn interior_params(shape: &RevolvedShape, per_segment: usize, margin: Real) -> Vec<Real> {
    let mut out = Vec::new();
    let mut start = 0.0;
    for seg in shape.segments() {
        let len = seg.length();
        if len > 4.0 * margin {
            for k in 0..per_segment {
                let t = (k as Real + 0.5) / per_segment as Real;
                out.push(start + margin + t * (len - 2.0 * margin));
            }
        }
        start += len;
    }
    out
}

#[test]
fn built_in_shapes_have_their_nominal_size() {
    // (rho_max, z_min, z_max): a fallback profile would give (1, -1, 1). The glass's rim is
    // rounded, so its widest point is a little inside 0.75.
    let want = [(1.0, 0.0, 2.0), (0.75, 0.0, 2.0), (2.0, 0.0, 4.3)];
    for ((name, shape), (rho, lo, hi)) in shapes().into_iter().zip(want) {
        let (r, a, b) = shape.extent();
        assert!(
            (r - rho).abs() < 0.01 && (a - lo).abs() < 1e-9 && (b - hi).abs() < 1e-9,
            "{name}: {r} {a} {b}"
        );
    }
    assert!(!RevolvedShape::can().is_closed());
    assert!(RevolvedShape::reducer().is_closed());
}

#[test]
fn profiles_are_tangent_continuous() {
    for (name, shape) in shapes() {
        let segs = shape.segments();
        let pairs = segs.windows(2).map(|w| (w[0], w[1]));
        let wrap = shape.is_closed().then(|| (segs[segs.len() - 1], segs[0]));
        for (a, b) in pairs.chain(wrap) {
            let (pa, pb) = (a.point(a.length()), b.point(0.0));
            assert!(pa.distance(pb) < 1e-12, "{name}: gap");
            assert!(
                a.tangent(a.length()).distance(b.tangent(0.0)) < 1e-9,
                "{name}: kink at {pa}"
            );
        }
    }
}

#[test]
fn area_matches_numerical_integration() {
    for (name, shape) in shapes() {
        let steps = 200_000;
        let len = shape.profile_length();
        let ds = len / steps as Real;
        let area: Real = (0..steps)
            .map(|i| TAU * shape.frame((i as Real + 0.5) * ds).point.x * ds)
            .sum();
        assert!(
            (area - shape.area()).abs() < 1e-6 * area,
            "{name}: {area} vs {}",
            shape.area()
        );
    }
    // The can: flat caps 2π(0.8²/2)·2, cylinder 2π·1.6, two quarter-torus rims.
    let can = RevolvedShape::can();
    let r = 0.2;
    let rim = TAU * (0.8 * r * PI / 2.0 + r * r);
    let want = 2.0 * PI * 0.8 * 0.8 + TAU * 1.0 * 1.6 + 2.0 * rim;
    assert!(
        (can.area() - want).abs() < 1e-12,
        "{} vs {want}",
        can.area()
    );
}

#[test]
fn samples_lie_on_the_surface_with_unit_outward_normals() {
    for (name, shape) in shapes() {
        for sampling in [Sampling::QuasiUniform, Sampling::Random(11)] {
            let c = shape.sample(5000, sampling);
            let normals = c.normals.as_ref().unwrap();
            for (p, n) in c.positions.iter().zip(normals) {
                assert!(
                    shape.distance(*p) < 1e-12,
                    "{name}: {p} off by {}",
                    shape.distance(*p)
                );
                assert!((n.length() - 1.0).abs() < 1e-12);
                // Outward: stepping along n leaves the solid, against n enters it. The step
                // is well below half the thinnest wall.
                let eps = 5e-3;
                assert!(
                    shape.signed_distance(*p + *n * eps) > 0.9 * eps,
                    "{name}: {p}"
                );
                assert!(
                    shape.signed_distance(*p - *n * eps) < -0.9 * eps,
                    "{name}: {p}"
                );
            }
        }
    }
}

#[test]
fn sampling_is_area_uniform() {
    for (name, shape) in shapes() {
        let len = shape.profile_length();
        let bins = 20;
        let n = 40_000;
        // Area of each bin of profile arc length, by fine integration.
        let steps = 100_000;
        let mut area = vec![0.0; bins];
        for i in 0..steps {
            let s = (i as Real + 0.5) * len / steps as Real;
            let bin = ((s / len * bins as Real) as usize).min(bins - 1);
            area[bin] += shape.frame(s).point.x;
        }
        let total: Real = area.iter().sum();
        for (sampling, tol) in [(Sampling::QuasiUniform, 1e-3), (Sampling::Random(5), 0.006)] {
            let c = shape.sample(n, sampling);
            let mut count = vec![0usize; bins];
            for p in &c.positions {
                let (s, _) = shape.closest(*p);
                count[((s / len * bins as Real) as usize).min(bins - 1)] += 1;
            }
            for b in 0..bins {
                let got = count[b] as Real / n as Real;
                let want = area[b] / total;
                assert!(
                    (got - want).abs() < tol,
                    "{name} {sampling:?} bin {b}: {got} vs {want}"
                );
            }
            // Angles: the share with y > 0 is one half.
            let upper = c.positions.iter().filter(|p| p.y > 0.0).count() as Real / n as Real;
            assert!((upper - 0.5).abs() < 0.01, "{name}: {upper}");
        }
    }
}

#[test]
fn curvatures_match_finite_differences() {
    for (name, shape) in shapes() {
        let d = 1e-5;
        for s in interior_params(&shape, 7, 1e-3) {
            let f = shape.frame(s);
            // Meridian: (dT/ds)·N by central differences of the profile tangent.
            let dt = (shape.frame(s + d).tangent - shape.frame(s - d).tangent) / (2.0 * d);
            let want = dt.dot(f.normal);
            assert!(
                (f.meridian_curvature - want).abs() < 1e-5 * (1.0 + want.abs()),
                "{name} s={s}: {} vs {want}",
                f.meridian_curvature
            );
            // Also from the points alone: second difference of the position.
            let dd =
                (shape.frame(s + 1e-4).point - 2.0 * f.point + shape.frame(s - 1e-4).point) / 1e-8;
            assert!(
                (dd.dot(f.normal) - want).abs() < 1e-3 * (1.0 + want.abs()),
                "{name} s={s}"
            );
            if f.point.x < 1e-3 {
                continue;
            }
            // Azimuthal normal curvature: second difference of the 3D point around the axis,
            // against the 3D normal.
            let (p, n) = shape.point_normal(s, 0.3);
            let a = 1e-4;
            let p_plus = shape.point_normal(s, 0.3 + a).0;
            let p_minus = shape.point_normal(s, 0.3 - a).0;
            let step = f.point.x * a;
            let k_az = (p_plus - 2.0 * p + p_minus).dot(n) / (step * step);
            assert!(
                (f.azimuthal_curvature - k_az).abs() < 1e-4 * (1.0 + k_az.abs()),
                "{name} s={s}: {} vs {k_az}",
                f.azimuthal_curvature
            );
            // Section curvature: the horizontal circle's curvature against the projected normal.
            match f.section_curvature {
                Some(k) => {
                    let projected = Vec3::new(n.x, n.y, 0.0).normalize();
                    let k_fd = (p_plus - 2.0 * p + p_minus).dot(projected) / (step * step);
                    assert!(
                        (k - k_fd).abs() < 1e-4 * (1.0 + k_fd.abs()),
                        "{name} s={s}: {k} vs {k_fd}"
                    );
                    assert!((k - f.azimuthal_curvature / f.normal.x.abs()).abs() < 1e-9);
                }
                None => assert!(f.normal.x.abs() < 1e-9, "{name}"),
            }
            assert!((f.normal_elevation.sin() - n.z).abs() < 1e-12);
        }
    }
}

#[test]
fn sphere_and_torus_profiles_match_the_closed_forms() {
    let r = 1.5;
    let sphere = RevolvedShape::from_segments(
        vec![ProfileSegment::Arc {
            centre: DVec2::ZERO,
            radius: r,
            start_angle: -PI / 2.0,
            sweep: PI,
        }],
        false,
    )
    .unwrap();
    assert!((sphere.area() - 4.0 * PI * r * r).abs() < 1e-12);
    for s in [0.3, 1.0, 2.0, 4.0] {
        let f = sphere.frame(s);
        assert!((f.meridian_curvature + 1.0 / r).abs() < 1e-12);
        assert!((f.azimuthal_curvature + 1.0 / r).abs() < 1e-12);
    }
    let q = Vec3::new(0.3, -2.0, 0.7);
    assert!((sphere.signed_distance(q) - (q.length() - r)).abs() < 1e-12);
    assert!((sphere.signed_distance(q * 0.1) - (0.1 * q.length() - r)).abs() < 1e-12);

    let torus = Torus {
        big_r: 1.0,
        small_r: 0.3,
    };
    let revolved = RevolvedShape::from_segments(
        vec![ProfileSegment::Arc {
            centre: DVec2::new(1.0, 0.0),
            radius: 0.3,
            start_angle: 0.0,
            sweep: TAU,
        }],
        true,
    )
    .unwrap();
    assert!((revolved.area() - torus.area()).abs() < 1e-12);
    for (u, v) in [(0.1, 0.2), (2.0, 2.5), (4.0, -1.2)] {
        let (p, n) = torus.point_normal(u, v);
        assert!(revolved.distance(p) < 1e-12);
        let q = p + n * 0.05;
        assert!((revolved.signed_distance(q) - 0.05).abs() < 1e-12);
        let s = revolved.closest(p).0;
        let f = revolved.frame(s);
        // Torus: meridian −1/r, azimuthal −cos v/(R + r cos v).
        assert!((f.meridian_curvature + 1.0 / 0.3).abs() < 1e-12);
        assert!((f.azimuthal_curvature + v.cos() / (1.0 + 0.3 * v.cos())).abs() < 1e-9);
    }
}

#[test]
fn distance_matches_brute_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for (name, shape) in shapes() {
        let (rho, lo, hi) = shape.extent();
        let len = shape.profile_length();
        let (ns, na) = (3000, 1200);
        let grid: Vec<Vec3> = (0..ns)
            .flat_map(|i| {
                let s = (i as Real + 0.5) * len / ns as Real;
                let shape = &shape;
                (0..na).map(move |j| shape.point_normal(s, TAU * j as Real / na as Real).0)
            })
            .collect();
        let ds = len / ns as Real;
        let da = TAU / na as Real * rho;
        for _ in 0..8 {
            let q = Vec3::new(
                rng.random_range(-1.2 * rho..1.2 * rho),
                rng.random_range(-1.2 * rho..1.2 * rho),
                rng.random_range(lo - 0.2..hi + 0.2),
            );
            let exact = shape.distance(q);
            let brute = grid
                .iter()
                .map(|p| p.distance(q))
                .fold(Real::INFINITY, Real::min);
            assert!(brute >= exact - 1e-12, "{name}: {brute} < {exact}");
            assert!(
                brute - exact <= 0.5 * ds.hypot(da) + 1e-12,
                "{name}: {brute} vs {exact}"
            );
        }
    }
}

#[test]
fn bad_profiles_are_rejected() {
    let gap = RevolvedShape::from_segments(
        vec![
            ProfileSegment::Line {
                start: DVec2::new(0.0, 0.0),
                end: DVec2::new(1.0, 0.0),
            },
            ProfileSegment::Line {
                start: DVec2::new(1.0, 0.1),
                end: DVec2::new(1.0, 1.0),
            },
        ],
        false,
    );
    assert!(matches!(gap, Err(MlsError::InvalidParameter { .. })));
    let negative = RevolvedShape::from_segments(
        vec![ProfileSegment::Line {
            start: DVec2::new(-1.0, 0.0),
            end: DVec2::new(1.0, 0.0),
        }],
        false,
    );
    assert!(matches!(negative, Err(MlsError::InvalidParameter { .. })));
    let overlapping = RevolvedShape::filleted_polygon(
        &[
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 0.1),
            DVec2::new(0.0, 0.1),
        ],
        &[0.0, 0.2, 0.2, 0.0],
        false,
    );
    assert!(matches!(
        overlapping,
        Err(MlsError::InvalidParameter { .. })
    ));
    assert!(RevolvedShape::from_segments(Vec::new(), false).is_err());
}
