//! The data-driven scales ([`Scale::FromNoise`], [`Scale::FromData`], [`Scale::Local`])
//! and the leave-one-out error they read.

use super::*;
use crate::synth::{self, RevolvedShape, Sampling};

fn noisy_can(n: usize, sampling: Sampling, sigma: Real) -> PointCloud {
    let mut cloud = RevolvedShape::can().sample(n, sampling);
    synth::add_normal_noise(&mut cloud, sigma, 7);
    cloud
}

fn finite_difference_errors(s: &MlsSurface, points: &[Vec3]) -> (Real, Real) {
    let eps = 1e-5;
    let axes = [Vec3::X, Vec3::Y, Vec3::Z];
    let norm = |m: Mat3| m.to_cols_array().iter().map(|v| v * v).sum::<Real>().sqrt();
    let (mut grad, mut hess): (Real, Real) = (0.0, 0.0);
    for &x in points {
        let exact = s.sample(x).unwrap();
        let g = |p: Vec3| s.implicit(p).unwrap().g;
        let gr = |p: Vec3| s.sample(p).unwrap().gradient;
        let fd = Vec3::new(
            (g(x + axes[0] * eps) - g(x - axes[0] * eps)) / (2.0 * eps),
            (g(x + axes[1] * eps) - g(x - axes[1] * eps)) / (2.0 * eps),
            (g(x + axes[2] * eps) - g(x - axes[2] * eps)) / (2.0 * eps),
        );
        let cols = axes.map(|a| (gr(x + a * eps) - gr(x - a * eps)) / (2.0 * eps));
        let fd_h = Mat3::from_cols(cols[0], cols[1], cols[2]);
        grad = grad.max((exact.gradient - fd).length() / exact.gradient.length());
        hess = hess.max(norm(exact.hessian - fd_h) / norm(exact.hessian));
    }
    (grad, hess)
}

#[test]
fn the_leave_one_out_error_measures_the_noise() {
    // Measured (APSS, 2 × spacing): 1.04 and 1.01 σ on the noisy cans; 5e-3 of a spacing
    // on the noise-free can (its fillets, smoothed even at 2 spacings).
    for (n, sampling, sigma) in [
        (2500, Sampling::Random(11), 0.01),
        (5000, Sampling::QuasiUniform, 0.03),
    ] {
        let s = MlsSurface::new(noisy_can(n, sampling, sigma), &SurfaceOptions::default()).unwrap();
        let noise = s.noise_estimate();
        assert!(
            noise > 0.95 * sigma && noise < 1.2 * sigma,
            "{n} {sampling:?}: σ̂ {noise:.4} for σ {sigma}"
        );
    }
    let clean = MlsSurface::new(
        RevolvedShape::can().sample(20_000, Sampling::QuasiUniform),
        &SurfaceOptions::default(),
    )
    .unwrap();
    assert!(clean.noise_estimate() < 0.02 * clean.spacing());
    let loo = clean.leave_one_out(2.0 * clean.spacing(), 1000);
    assert_eq!(loo.failed, 0);
    assert!(loo.median <= loo.rms && loo.points >= 900);
}

#[test]
fn the_noise_driven_h_grows_with_the_noise_and_keeps_clean_scans_sharp() {
    let factor = |cloud: PointCloud| {
        let s = MlsSurface::new(cloud, &SurfaceOptions::default()).unwrap();
        assert!(!s.is_adaptive());
        s.h() / s.spacing()
    };
    let clean = factor(RevolvedShape::can().sample(20_000, Sampling::QuasiUniform));
    assert!((clean - 2.5).abs() < 1e-9, "clean: {clean}");
    let mut last = clean;
    for sigma in [0.01, 0.02, 0.03] {
        let f = factor(noisy_can(5000, Sampling::Random(11), sigma));
        // 2.5 (σ̂ / 0.1 s)^⅓, measured: 3.0, 3.76, 4 (clamped) spacings.
        assert!(f >= last && f <= 4.0 + 1e-9, "σ {sigma}: {f} after {last}");
        last = f;
    }
    assert!(last > 3.9, "the noisiest can: {last}");
}

#[test]
fn the_per_point_h_is_large_on_the_wall_and_small_at_the_rims() {
    let s = MlsSurface::new(
        noisy_can(5000, Sampling::Random(11), 0.02),
        &SurfaceOptions::default().with_scale(SurfaceOptions::DEFAULT_FROM_DATA),
    )
    .unwrap();
    assert!(s.is_adaptive());
    let wall = median_factor(&s, &|p| {
        p.truncate().length() > 0.98 && (p.z - 1.0).abs() < 0.3
    });
    let rims = median_factor(&s, &|p| p.z < 0.15 || p.z > 1.85);
    // Measured: 6 on the wall's middle (the ladder's top), 4.4 at the rims (fillets and
    // caps' edges).
    assert!(wall >= rims + 1.0, "wall {wall}, rims {rims}");
    // The per-point scale keeps the derivatives exact.
    let points: Vec<Vec3> = (0..20)
        .map(|i| {
            let a = Real::from(i) * 0.31;
            Vec3::new(a.cos(), a.sin(), 0.3 + 0.07 * Real::from(i)) * 1.005
        })
        .collect();
    let wide = MlsSurface::new(
        noisy_can(5000, Sampling::Random(11), 0.02),
        &SurfaceOptions::default()
            .with_scale(SurfaceOptions::DEFAULT_FROM_DATA)
            .with_cutoff(6.0),
    )
    .unwrap();
    let (grad, hess) = finite_difference_errors(&wide, &points);
    assert!(grad <= 1e-6 && hess <= 1e-6, "∇g {grad:e}, H {hess:e}");
}

/// The can with noise of `sigma` on its upper half (z > 1) only: clean and noisy data in
/// one cloud, with the exact normals.
fn half_noisy_can(n: usize, sigma: Real) -> PointCloud {
    let clean = RevolvedShape::can().sample(n, Sampling::QuasiUniform);
    let mut cloud = clean.clone();
    synth::add_normal_noise(&mut cloud, sigma, 7);
    for (p, q) in cloud.positions.iter_mut().zip(&clean.positions) {
        if q.z < 1.0 {
            *p = *q;
        }
    }
    cloud
}

/// The median hᵢ / spacing over the points where `keep` holds.
fn median_factor(s: &MlsSurface, keep: &dyn Fn(Vec3) -> bool) -> Real {
    let mut f: Vec<Real> = (0..s.positions().len())
        .filter(|&i| keep(s.positions()[i]))
        .filter_map(|i| s.point_h(i))
        .map(|h| h / s.spacing())
        .collect();
    f.sort_by(Real::total_cmp);
    f[f.len() / 2]
}

#[test]
fn the_local_h_is_small_on_clean_data_and_wide_on_noisy_data() {
    let s = MlsSurface::new(
        half_noisy_can(20_000, 0.01),
        &SurfaceOptions::default().with_scale(SurfaceOptions::DEFAULT_LOCAL),
    )
    .unwrap();
    assert!(s.is_adaptive());
    let wall = |p: Vec3| p.truncate().length() > 0.98;
    let clean = median_factor(&s, &|p| wall(p) && p.z > 0.3 && p.z < 0.8);
    let noisy = median_factor(&s, &|p| wall(p) && p.z > 1.2 && p.z < 1.7);
    let rim = median_factor(&s, &|p| p.z < 0.1 && p.truncate().length() > 0.75);
    // Measured: 1.25 spacings at the clean lower rim (the fillet of radius 0.2 and the
    // cap's edge: the cross-validation error grows with h at once, the ladder's foot), 2.3
    // on the clean wall (a cylinder: the error grows slowly), 4 on the noisy wall (σ = 0.1
    // spacing: the error is flat in h, the ladder's top).
    assert!(rim <= 1.5, "clean rim: {rim} spacings");
    assert!(clean >= rim + 0.5, "clean wall: {clean}, clean rim: {rim}");
    assert!(
        noisy >= 1.5 * clean && noisy >= 3.5,
        "noisy wall: {noisy}, clean wall: {clean}"
    );
    // The scale varies gradually: a point's h is within 40% of its nearest neighbour's
    // (the per-point means over 16 samples of a ladder in steps of ¼ to ½ spacing;
    // measured: 35% at worst, where the scale changes from the foot to the top of the
    // ladder). The derivatives need no more: hᵢ belongs to the point, so g is smooth in x
    // whatever the hᵢ (`derivatives_match_finite_differences_with_a_local_scale`).
    let mut found = Vec::new();
    let mut worst: Real = 0.0;
    for (i, p) in s.positions().iter().enumerate() {
        s.index().k_nearest(*p, 2, &mut found);
        let j = found.iter().find(|nb| nb.index != i).unwrap().index;
        let (hi, hj) = (s.point_h(i).unwrap(), s.point_h(j).unwrap());
        worst = worst.max((hi - hj).abs() / hi.min(hj));
    }
    assert!(worst <= 0.4, "neighbouring h differ by {worst}");
}

#[test]
fn derivatives_match_finite_differences_with_a_local_scale() {
    // A wide cutoff makes the truncation jump (weight e^-36) invisible to the differences.
    let s = MlsSurface::new(
        half_noisy_can(8000, 0.01),
        &SurfaceOptions::default()
            .with_scale(SurfaceOptions::DEFAULT_LOCAL)
            .with_cutoff(6.0),
    )
    .unwrap();
    // Points across the change from the clean to the noisy half, where hᵢ varies most.
    let points: Vec<Vec3> = (0..30)
        .map(|i| {
            let a = Real::from(i) * 0.7;
            Vec3::new(a.cos(), a.sin(), 0.7 + 0.02 * Real::from(i)) * 1.005
        })
        .collect();
    let (lo, hi) = s
        .positions()
        .iter()
        .enumerate()
        .filter(|(_, p)| (p.z - 1.0).abs() < 0.3 && p.truncate().length() > 0.98)
        .filter_map(|(i, _)| s.point_h(i))
        .fold((Real::INFINITY, 0.0), |(lo, hi): (Real, Real), h| {
            (lo.min(h), hi.max(h))
        });
    assert!(hi >= 1.5 * lo, "h varies from {lo} to {hi} only");
    let (grad, hess) = finite_difference_errors(&s, &points);
    assert!(grad <= 1e-6 && hess <= 1e-6, "∇g {grad:e}, H {hess:e}");
}

#[test]
fn bad_scale_rules_are_refused() {
    let cloud = RevolvedShape::can().sample(2000, Sampling::QuasiUniform);
    for scale in [
        Scale::FromNoise {
            reference: 0.0,
            min_factor: 2.5,
            max_factor: 4.0,
        },
        Scale::FromNoise {
            reference: 0.1,
            min_factor: 4.0,
            max_factor: 2.5,
        },
        Scale::FromData {
            min_factor: 2.0,
            max_factor: 30.0,
            confidence: 1.0,
        },
        Scale::FromData {
            min_factor: 2.0,
            max_factor: 6.0,
            confidence: Real::NAN,
        },
        Scale::Local {
            min_factor: 1.25,
            max_factor: 4.0,
            tolerance: 0.0,
        },
        Scale::Local {
            min_factor: 4.0,
            max_factor: 1.25,
            tolerance: 0.1,
        },
        Scale::Local {
            min_factor: 0.0,
            max_factor: 4.0,
            tolerance: 0.1,
        },
    ] {
        let r = MlsSurface::new(cloud.clone(), &SurfaceOptions::default().with_scale(scale));
        assert!(
            matches!(r, Err(MlsError::InvalidParameter { .. })),
            "{scale:?}: {r:?}"
        );
    }
}
