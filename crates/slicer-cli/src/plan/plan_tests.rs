//! Planner tests on analytic shapes: a sphere (whose osculating circle is exact), a vase
//! profile, a bump between slices, and the error paths.

use super::*;

fn opts(cusp: Real, containment: Containment, layer_min: Real, layer_max: Real) -> PlanOptions {
    PlanOptions::default()
        .with_cusp(cusp)
        .with_containment(containment)
        .with_layer_limits(layer_min, layer_max)
}

/// A unit sphere's meridian, sampled uniformly in latitude: z = sin φ, κ = −1.
fn sphere_samples(n: usize) -> Vec<SurfaceSample> {
    (0..n)
        .map(|i| {
            let phi =
                -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * (i as f64 + 0.5) / n as f64;
            let azimuth = i as f64 * 2.399_963; // golden angle: spread around the axis
            let normal = Vec3::new(
                phi.cos() * azimuth.cos(),
                phi.cos() * azimuth.sin(),
                phi.sin(),
            );
            SurfaceSample {
                height: phi.sin(),
                normal,
                vertical_curvature: -1.0,
            }
        })
        .collect()
}

/// Exact cusp on the unit sphere of a layer `[b, t]` cut at `h`, from the geometry alone:
/// the wall at the sphere's radius at `h`, distance of its points to the sphere.
fn sphere_layer_cusp(b: Real, t: Real, h: Real) -> (Real, Real) {
    let radius = (1.0 - h * h).max(0.0).sqrt();
    let (mut excess, mut deficit) = (0.0_f64, 0.0_f64);
    let n = 8; // |offset| is convex along the wall: the ends and z = 0 (below) suffice
    for i in 0..=n {
        let z = b + (t - b) * i as f64 / n as f64;
        let off = (radius * radius + z * z).sqrt() - 1.0;
        excess = excess.max(off);
        deficit = deficit.max(-off);
    }
    if b <= 0.0 && t >= 0.0 {
        deficit = deficit.max(1.0 - radius);
    }
    (excess, deficit)
}

/// Admissible thickness at height z of the sphere for a middle cut, by bisection on the
/// exact geometry (independent of `cusp.rs`).
fn sphere_admissible_mid(z: Real, delta: Real) -> Real {
    let (mut lo, mut hi) = (0.0, 4.0);
    for _ in 0..60 {
        let d = 0.5 * (lo + hi);
        let (e, f) = sphere_layer_cusp(z - 0.5 * d, z + 0.5 * d, z);
        if e.max(f) <= delta { lo = d } else { hi = d }
    }
    lo
}

/// Fewest layers by dynamic programming over a height grid: a layer between grid heights
/// i < j is allowed when it is no thicker than `d` at every grid height in it.
fn dp_fewest(z: &[Real], d: &[Real]) -> usize {
    let mut best = vec![usize::MAX; z.len()];
    best[0] = 0;
    for j in 1..z.len() {
        let mut m = d[j];
        for i in (0..j).rev() {
            m = m.min(d[i]);
            if z[j] - z[i] > m + 1e-12 {
                break;
            }
            if best[i] != usize::MAX {
                best[j] = best[j].min(best[i] + 1);
            }
        }
    }
    best[z.len() - 1]
}

fn assert_covers(plan: &LayerPlan, range: (Real, Real)) {
    assert_eq!(plan.layers.first().unwrap().bottom, range.0);
    assert_eq!(plan.layers.last().unwrap().top, range.1);
    for w in plan.layers.windows(2) {
        assert_eq!(w[0].top, w[1].bottom);
    }
    for l in &plan.layers {
        assert!(l.top > l.bottom && l.slice_height >= l.bottom && l.slice_height <= l.top);
    }
    assert_eq!(plan.layers.len(), plan.diagnostics.len());
}

#[test]
fn sphere_mid_is_near_optimal_and_beats_uniform() {
    let (delta, lmin, lmax) = (0.002, 0.001, 0.2);
    let samples = sphere_samples(40_000);
    let range = (-1.0, 1.0);
    let o = opts(delta, Containment::Mid, lmin, lmax);
    let plan = plan_layers(&samples, Vec3::Z, range, &o).unwrap();
    assert_covers(&plan, range);
    assert_eq!(plan.cusp_violations, 0);
    assert!(plan.max_cusp <= delta * (1.0 + 1e-9), "{}", plan.max_cusp);
    // Exact geometry of every layer, independently of the planner's measurement.
    for l in &plan.layers {
        let (e, f) = sphere_layer_cusp(l.bottom, l.top, l.slice_height);
        assert!(e.max(f) <= delta * (1.0 + 1e-6), "{l:?}: {e} {f}");
    }

    // Optimum by DP over a fine grid of the exact admissible thickness.
    let grid = 20_000;
    let z: Vec<Real> = (0..=grid)
        .map(|i| -1.0 + 2.0 * i as f64 / grid as f64)
        .collect();
    let d: Vec<Real> = z
        .iter()
        .map(|&z| sphere_admissible_mid(z, delta).clamp(lmin, lmax))
        .collect();
    let optimum = dp_fewest(&z, &d);
    let greedy = fewest_layers(
        |zz| sphere_admissible_mid(zz, delta).clamp(lmin, lmax),
        range,
        grid,
    )
    .unwrap();
    let n = plan.layers.len();
    eprintln!(
        "sphere mid: planner {n} layers (greedy {}, splits {}), DP optimum {optimum}, fewest_layers {greedy}",
        plan.greedy_layers, plan.splits
    );
    // The grid DP puts boundaries on grid heights only, so it is slightly above the
    // continuous optimum that the greedy approaches.
    assert!(
        greedy <= optimum && (greedy as f64) >= 0.98 * optimum as f64,
        "{greedy} vs {optimum}"
    );
    assert!(
        (n as f64) <= 1.1 * optimum as f64,
        "{n} vs optimum {optimum}"
    );
    assert!(
        (n as f64) >= 0.98 * optimum as f64,
        "{n} vs optimum {optimum}"
    );

    // A uniform stack meeting the same worst cusp.
    let thinnest = d.iter().copied().fold(f64::INFINITY, f64::min);
    let uniform = plan_layers(&samples, Vec3::Z, range, &o.with_uniform(Some(thinnest))).unwrap();
    assert_covers(&uniform, range);
    assert!(
        uniform.max_cusp <= delta * (1.0 + 1e-6),
        "{}",
        uniform.max_cusp
    );
    let ratio = uniform.layers.len() as f64 / n as f64;
    eprintln!(
        "uniform {thinnest:.5}: {} layers, {ratio:.2}× the adaptive count",
        uniform.layers.len()
    );
    assert!(ratio > 1.5, "{ratio}");
}

#[test]
fn sphere_containment_cuts_and_reports() {
    let samples = sphere_samples(20_000);
    let range = (-1.0, 1.0);
    for containment in [Containment::Excess, Containment::Deficient] {
        let plan = plan_layers(
            &samples,
            Vec3::Z,
            range,
            &opts(0.005, containment, 0.002, 0.2),
        )
        .unwrap();
        assert_covers(&plan, range);
        assert_eq!(plan.cusp_violations, 0, "{containment:?}");
        let mut mixed = 0;
        for (l, diag) in plan.layers.iter().zip(&plan.diagnostics) {
            let (e, f) = sphere_layer_cusp(l.bottom, l.top, l.slice_height);
            assert!(e.max(f) <= 0.005 * (1.0 + 1e-6), "{containment:?} {l:?}");
            let upper = l.bottom >= 0.0;
            let lower = l.top <= 0.0;
            // Excess: up-facing cut at the bottom, down-facing at the top; deficient: reverse.
            let want = match (containment, upper, lower) {
                (Containment::Excess, true, _) | (Containment::Deficient, _, true) => {
                    Some(CutAt::Bottom)
                }
                (Containment::Excess, _, true) | (Containment::Deficient, true, _) => {
                    Some(CutAt::Top)
                }
                _ => None,
            };
            match want {
                Some(cut) => {
                    assert_eq!(diag.cut, cut, "{containment:?} {l:?}");
                    // And the exact geometry agrees: nothing on the forbidden side.
                    let wrong = if containment == Containment::Excess {
                        f
                    } else {
                        e
                    };
                    assert!(wrong <= 1e-12, "{containment:?} {l:?}: {e} {f}");
                    assert!(diag.wrong_side <= 1e-12);
                }
                None => {
                    mixed += 1;
                    assert!(diag.mixed_facing, "{containment:?} {l:?} {diag:?}");
                }
            }
        }
        assert!(mixed <= 1, "{mixed}");
        eprintln!(
            "sphere {containment:?}: {} layers, containment violations {}, max wrong side {:.2e}",
            plan.layers.len(),
            plan.containment_violations,
            plan.max_wrong_side
        );
    }
}

/// A vase: r(z) = 1 + 0.3 sin 3z, convex and concave, up- and down-facing.
fn vase_samples(n: usize) -> Vec<SurfaceSample> {
    (0..n)
        .map(|i| {
            let z = 3.0 * (i as f64 + 0.5) / n as f64;
            let (r1, r2) = (0.9 * (3.0 * z).cos(), -2.7 * (3.0 * z).sin());
            let len = (1.0 + r1 * r1).sqrt();
            let a = i as f64 * 2.399_963;
            SurfaceSample {
                height: z,
                normal: Vec3::new(a.cos() / len, a.sin() / len, -r1 / len),
                vertical_curvature: r2 / len.powi(3),
            }
        })
        .collect()
}

fn vase_radius(z: Real) -> Real {
    1.0 + 0.3 * (3.0 * z).sin()
}

#[test]
fn vase_meets_the_cusp_in_every_mode() {
    let samples = vase_samples(30_000);
    let range = (0.0, 3.0);
    let delta = 0.003;
    for containment in [
        Containment::Mid,
        Containment::Excess,
        Containment::Deficient,
    ] {
        let plan = plan_layers(
            &samples,
            Vec3::Z,
            range,
            &opts(delta, containment, 0.002, 0.3),
        )
        .unwrap();
        assert_covers(&plan, range);
        assert_eq!(plan.cusp_violations, 0, "{containment:?}");
        assert!(
            plan.max_cusp <= delta * (1.0 + 1e-9),
            "{containment:?}: {} > {delta}",
            plan.max_cusp
        );
        assert!(plan.max_wrong_side <= delta * (1.0 + 1e-9));
        // Against the true profile (not its osculating circles): distance from the wall to
        // the profile curve, sampled finely.
        let mut worst: Real = 0.0;
        for l in &plan.layers {
            let r = vase_radius(l.slice_height);
            for i in 0..=20 {
                let z = l.bottom + (l.top - l.bottom) * i as f64 / 20.0;
                let mut best = f64::INFINITY;
                for k in -400..=400 {
                    let zeta = z + 0.5 * (l.top - l.bottom) * k as f64 / 200.0;
                    best = best.min(((vase_radius(zeta) - r).powi(2) + (zeta - z).powi(2)).sqrt());
                }
                worst = worst.max(best);
            }
        }
        eprintln!(
            "vase {containment:?}: {} layers (greedy {}, splits {}), planner cusp {:.5}, true-profile cusp {worst:.5}, containment violations {}",
            plan.layers.len(),
            plan.greedy_layers,
            plan.splits,
            plan.max_cusp,
            plan.containment_violations
        );
        assert!(worst <= 1.05 * delta, "{containment:?}: {worst}");
    }
}

#[test]
fn a_bump_between_slices_limits_its_layer() {
    // A vertical flat wall allows layer_max everywhere...
    let mut samples: Vec<SurfaceSample> = (0..=1000)
        .map(|i| SurfaceSample {
            height: i as f64 / 1000.0,
            normal: Vec3::X,
            vertical_curvature: 0.0,
        })
        .collect();
    let o = opts(0.01, Containment::Mid, 0.001, 0.2);
    let flat = plan_layers(&samples, Vec3::Z, (0.0, 1.0), &o).unwrap();
    assert_eq!(flat.layers.len(), 5);
    // ... a small bump (ρ = 0.01) at 0.55, between the would-be slices at 0.5 and 0.7.
    samples.push(SurfaceSample {
        height: 0.55,
        normal: Vec3::new(0.714, 0.0, 0.7).normalize(),
        vertical_curvature: -100.0,
    });
    let bumped = plan_layers(&samples, Vec3::Z, (0.0, 1.0), &o).unwrap();
    // The bump's circle spans z ∈ [0.533, 0.553]; no layer holding part of it may deviate
    // from it by more than the cusp, wherever its slice is (the bump's vertical extent in a
    // layer whose slice misses it counts in full), and the bump changes the plan.
    let holding: Vec<_> = bumped
        .layers
        .iter()
        .zip(&bumped.diagnostics)
        .filter(|(l, _)| l.bottom <= 0.55 && 0.55 <= l.top)
        .collect();
    assert!(!holding.is_empty());
    for (layer, diag) in &holding {
        let dev = layer_deviation(
            0.7,
            -100.0,
            layer.bottom - 0.55,
            layer.top - 0.55,
            layer.slice_height - 0.55,
        );
        assert!(dev.cusp() <= 0.01 * (1.0 + 1e-9), "{layer:?} {dev:?}");
        assert!(diag.cusp() <= 0.01 * (1.0 + 1e-9), "{diag:?}");
    }
    // The flat plan's layer around 0.55 would be 0.4..0.6 (slice 0.5): the bump, 0.05 above
    // its slice, would be missed entirely there.
    let missed = layer_deviation(0.7, -100.0, 0.4 - 0.55, 0.6 - 0.55, 0.5 - 0.55);
    assert!(missed.cusp() > 0.01, "{missed:?}");
    assert_ne!(bumped.layers, flat.layers);
    assert_eq!(bumped.cusp_violations, 0);
}

#[test]
fn horizontal_faces_cost_thin_layers_only_where_they_are() {
    // Two stacked boxes: vertical walls, the lower box's exposed top face at z = 0.6, the
    // upper box's top face at z = 1 (the range's top).
    let mut samples: Vec<SurfaceSample> = (0..=100)
        .map(|i| SurfaceSample {
            height: i as f64 / 100.0,
            normal: Vec3::Y,
            vertical_curvature: 0.0,
        })
        .collect();
    for height in [0.6, 1.0] {
        samples.push(SurfaceSample {
            height,
            normal: Vec3::Z,
            vertical_curvature: 0.0,
        });
    }
    let delta = 0.02;
    let plan = plan_layers(
        &samples,
        Vec3::Z,
        (0.0, 1.0),
        &opts(delta, Containment::Excess, 0.01, 0.25),
    )
    .unwrap();
    assert_covers(&plan, (0.0, 1.0));
    // The face inside the stack: the layer holding it overhangs it by at most δ.
    let (layer, diag) = plan
        .layers
        .iter()
        .zip(&plan.diagnostics)
        .find(|(l, _)| l.bottom <= 0.6 && 0.6 < l.top)
        .unwrap();
    if layer.bottom == 0.6 {
        // A boundary on the face: the layer above, cut at its top, holds only the upper box.
        assert_eq!(diag.cut, CutAt::Top);
        assert!(diag.cusp() <= 1e-12, "{diag:?}");
    } else {
        assert!(layer.top - 0.6 <= delta * (1.0 + 1e-9), "{layer:?}");
        assert_eq!(diag.cut, CutAt::Bottom);
    }
    // The face at the range's top ends the last layer exactly: no cusp, no thin layer.
    let last = plan.diagnostics.last().unwrap();
    assert!(last.cusp() <= 1e-12, "{last:?}");
    assert!(plan.layers.len() <= 7, "{:?}", plan.layers);
    assert_eq!(plan.cusp_violations, 0);
    assert_eq!(plan.containment_violations, 0);
}

#[test]
fn layer_min_wins_and_is_reported() {
    let samples = sphere_samples(2000);
    let plan = plan_layers(
        &samples,
        Vec3::Z,
        (-1.0, 1.0),
        &opts(0.001, Containment::Mid, 0.05, 0.2),
    )
    .unwrap();
    assert_covers(&plan, (-1.0, 1.0));
    assert!(plan.cusp_violations > 0);
    assert!(plan.layers.iter().all(|l| l.thickness() >= 0.05 - 1e-12));
}

#[test]
fn uniform_covers_the_range() {
    let samples = sphere_samples(1000);
    let o = opts(0.05, Containment::Mid, 0.01, 0.3).with_uniform(Some(0.3));
    let plan = plan_layers(&samples, Vec3::Z, (-1.0, 1.0), &o).unwrap();
    assert_covers(&plan, (-1.0, 1.0));
    assert_eq!(plan.layers.len(), 7);
    assert!((plan.layers[6].thickness() - 0.2).abs() < 1e-12);
    for l in &plan.layers {
        assert!((l.slice_height - 0.5 * (l.bottom + l.top)).abs() < 1e-15);
    }
    // An exact multiple gains no sliver.
    let plan = plan_layers(&samples, Vec3::Z, (-1.0, 1.0), &o.with_uniform(Some(0.1))).unwrap();
    assert_eq!(plan.layers.len(), 20);
}

#[test]
fn other_axes_and_unnormalised_input() {
    // The sphere along x, with normals of length 2.
    let samples: Vec<SurfaceSample> = sphere_samples(5000)
        .into_iter()
        .map(|s| SurfaceSample {
            normal: Vec3::new(s.normal.z, s.normal.x, s.normal.y) * 2.0,
            ..s
        })
        .collect();
    let along_x = plan_layers(
        &samples,
        Vec3::new(3.0, 0.0, 0.0),
        (-1.0, 1.0),
        &PlanOptions::default(),
    )
    .unwrap();
    let along_z = plan_layers(
        &sphere_samples(5000),
        Vec3::Z,
        (-1.0, 1.0),
        &PlanOptions::default(),
    )
    .unwrap();
    // The same plan, up to rounding in the bisection's last bits (the normals' components
    // are rounded differently).
    assert_eq!(along_x.layers.len(), along_z.layers.len());
    for (a, b) in along_x.layers.iter().zip(&along_z.layers) {
        for (x, z) in [
            (a.bottom, b.bottom),
            (a.top, b.top),
            (a.slice_height, b.slice_height),
        ] {
            assert!((x - z).abs() <= 1e-12, "{a:?} vs {b:?}");
        }
    }
}

#[test]
fn bad_input_gives_typed_errors() {
    let good = sphere_samples(100);
    let o = PlanOptions::default();
    let err = |samples: &[SurfaceSample], axis: Vec3, range: (Real, Real), o: &PlanOptions| {
        plan_layers(samples, axis, range, o).unwrap_err()
    };
    assert_eq!(err(&[], Vec3::Z, (0.0, 1.0), &o), PlanError::NoSamples);
    let mut nan = good.clone();
    nan[7].height = f64::NAN;
    assert_eq!(
        err(&nan, Vec3::Z, (-1.0, 1.0), &o),
        PlanError::InvalidSample {
            index: 7,
            field: "height"
        }
    );
    let mut nan = good.clone();
    nan[3].vertical_curvature = f64::INFINITY;
    assert!(matches!(
        err(&nan, Vec3::Z, (-1.0, 1.0), &o),
        PlanError::InvalidSample { index: 3, .. }
    ));
    let mut zero = good.clone();
    zero[5].normal = Vec3::ZERO;
    assert!(matches!(
        err(&zero, Vec3::Z, (-1.0, 1.0), &o),
        PlanError::InvalidSample {
            index: 5,
            field: "normal"
        }
    ));
    for cusp in [0.0, -1.0, f64::NAN] {
        assert!(matches!(
            err(&good, Vec3::Z, (-1.0, 1.0), &o.with_cusp(cusp)),
            PlanError::InvalidValue {
                field: Field::Cusp,
                ..
            }
        ));
    }
    let e = err(&good, Vec3::Z, (-1.0, 1.0), &o.with_layer_limits(0.3, 0.1));
    let msg = e.to_string();
    assert!(msg.contains("0.3") && msg.contains("0.1"), "{msg}");
    assert!(matches!(e, PlanError::ContradictoryLayerLimits { .. }));
    assert!(matches!(
        err(&good, Vec3::Z, (-1.0, 1.0), &o.with_layer_limits(0.0, 0.1)),
        PlanError::InvalidValue {
            field: Field::LayerMin,
            ..
        }
    ));
    assert!(matches!(
        err(&good, Vec3::Z, (-1.0, 1.0), &o.with_uniform(Some(0.0))),
        PlanError::InvalidValue {
            field: Field::Uniform,
            ..
        }
    ));
    assert!(matches!(
        err(&good, Vec3::ZERO, (-1.0, 1.0), &o),
        PlanError::InvalidAxis { .. }
    ));
    assert!(matches!(
        err(&good, Vec3::Z, (1.0, 1.0), &o),
        PlanError::InvalidRange { .. }
    ));
    assert!(matches!(
        err(&good, Vec3::Z, (0.0, f64::NAN), &o),
        PlanError::InvalidRange { .. }
    ));
    assert!(matches!(
        err(&good, Vec3::Z, (-1.0, 1.0), &o.with_rho_limits(2.0, 1.0)),
        PlanError::InvalidRadiusLimits { .. }
    ));
    // Too many layers: up front for uniform, during the stack for a tiny cusp.
    assert!(matches!(
        err(&good, Vec3::Z, (-1.0, 1.0), &o.with_uniform(Some(1e-7))),
        PlanError::TooManyLayers { .. }
    ));
    let tiny = o
        .with_cusp(1e-9)
        .with_layer_limits(1e-9, 0.1)
        .with_max_layers(10_000);
    let e = err(&sphere_samples(20_000), Vec3::Z, (-1.0, 1.0), &tiny);
    assert!(e.to_string().contains("cusp too small"), "{e}");
}

#[test]
fn samples_outside_the_range_are_counted_and_ignored() {
    let samples = sphere_samples(1000);
    let plan = plan_layers(&samples, Vec3::Z, (-0.5, 0.5), &PlanOptions::default()).unwrap();
    assert_covers(&plan, (-0.5, 0.5));
    assert_eq!(plan.samples_used + plan.samples_outside_range, 1000);
    assert!(plan.samples_outside_range > 0);
}

#[test]
fn a_million_samples_plan_quickly() {
    let samples = sphere_samples(1_000_000);
    let start = std::time::Instant::now();
    let plan = plan_layers(
        &samples,
        Vec3::Z,
        (-1.0, 1.0),
        &opts(0.001, Containment::Excess, 0.0005, 0.2),
    )
    .unwrap();
    let seconds = start.elapsed().as_secs_f64();
    eprintln!(
        "1e6 samples: {} layers in {seconds:.2} s",
        plan.layers.len()
    );
    assert_eq!(plan.cusp_violations, 0);
}
