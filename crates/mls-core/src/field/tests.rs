//! Checks of the field against finite differences and analytic shapes.

use super::*;
use crate::options::CurvatureEstimator;
use crate::synth::{self, Sampling, Torus};

use rand::{Rng as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;

/// The Amenta–Kil surface with the classic automatic h (2.5 × spacing): the field these
/// tests check (APSS has its own, `apss_tests.rs`).
fn ak() -> SurfaceOptions {
    SurfaceOptions::default()
        .with_kind(SurfaceKind::AmentaKil)
        .with_scale(Scale::Auto { factor: 2.5 })
}

fn sphere_surface(n: usize, h: Real, cutoff: Real) -> MlsSurface {
    let cloud = synth::sphere(n, 1.0, Sampling::QuasiUniform);
    MlsSurface::new(cloud, &ak().with_h(h).with_cutoff(cutoff)).unwrap()
}

fn random_points_near_unit_sphere(count: usize, band: Real, seed: u64) -> Vec<Vec3> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let on_sphere = unit_sphere_point(&mut rng, 1.0);
            let radius = 1.0 + rng.random_range(-band..band);
            on_sphere * radius
        })
        .collect()
}

/// Central differences of g (for ∇g) and of ∇g (for H), with step `eps`.
fn finite_differences(s: &MlsSurface, x: Vec3, eps: Real) -> (Vec3, Mat3) {
    let axes = [Vec3::X, Vec3::Y, Vec3::Z];
    let g = |p: Vec3| s.implicit(p).unwrap().g;
    let grad = |p: Vec3| s.sample(p).unwrap().gradient;
    let fd_grad = Vec3::new(
        (g(x + axes[0] * eps) - g(x - axes[0] * eps)) / (2.0 * eps),
        (g(x + axes[1] * eps) - g(x - axes[1] * eps)) / (2.0 * eps),
        (g(x + axes[2] * eps) - g(x - axes[2] * eps)) / (2.0 * eps),
    );
    let cols = axes.map(|a| (grad(x + a * eps) - grad(x - a * eps)) / (2.0 * eps));
    (fd_grad, Mat3::from_cols(cols[0], cols[1], cols[2]))
}

#[test]
fn gradient_and_hessian_match_finite_differences() {
    // A wide cutoff makes the truncation jump (weight e^-36) invisible to the differences.
    let s = sphere_surface(4000, 0.15, 6.0);
    let mut worst_grad: Real = 0.0;
    let mut worst_hess: Real = 0.0;
    for x in random_points_near_unit_sphere(40, 0.1, 1) {
        let exact = s.sample(x).unwrap();
        let (fd_grad, fd_hess) = finite_differences(&s, x, 1e-5);
        let g_err = (exact.gradient - fd_grad).length() / exact.gradient.length();
        let h_scale = exact
            .hessian
            .to_cols_array()
            .iter()
            .map(|v| v * v)
            .sum::<Real>()
            .sqrt();
        let h_diff = (exact.hessian - fd_hess)
            .to_cols_array()
            .iter()
            .map(|v| v * v)
            .sum::<Real>()
            .sqrt();
        let FieldGradient {
            g: g1,
            gradient: grad1,
            normal: n1,
            weight_sum: w1,
        } = s.gradient(x).unwrap();
        assert!((g1 - exact.g).abs() <= 1e-12 * exact.g.abs().max(1.0));
        assert!((grad1 - exact.gradient).length() <= 1e-12 * exact.gradient.length());
        assert!((n1 - exact.normal).length() < 1e-14 && (w1 - exact.weight_sum).abs() < 1e-9);
        worst_grad = worst_grad.max(g_err);
        worst_hess = worst_hess.max(h_diff / h_scale);
        // The Hessian is symmetric.
        let asym = (exact.hessian - exact.hessian.transpose())
            .to_cols_array()
            .iter()
            .map(|v| v.abs())
            .fold(0.0, Real::max);
        assert!(asym <= 1e-9 * h_scale, "asymmetric Hessian {asym}");
    }
    assert!(worst_grad <= 1e-6, "gradient relative error {worst_grad:e}");
    assert!(worst_hess <= 1e-6, "Hessian relative error {worst_hess:e}");
}

#[test]
fn gradient_matches_finite_differences_on_a_noisy_random_torus() {
    let t = Torus {
        big_r: 1.0,
        small_r: 0.35,
    };
    let mut cloud = t.sample(8000, Sampling::Random(5));
    synth::add_normal_noise(&mut cloud, 0.01, 9);
    let s = MlsSurface::new(cloud, &ak().with_h(0.08).with_cutoff(6.0)).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..30 {
        let (p, n) = t.point_normal(
            rng.random_range(0.0..std::f64::consts::TAU),
            rng.random_range(0.0..std::f64::consts::TAU),
        );
        let x = p + n * rng.random_range(-0.03..0.03);
        let exact = s.sample(x).unwrap();
        let (fd_grad, fd_hess) = finite_differences(&s, x, 1e-5);
        let g_err = (exact.gradient - fd_grad).length() / exact.gradient.length();
        let h_scale = exact
            .hessian
            .to_cols_array()
            .iter()
            .map(|v| v * v)
            .sum::<Real>()
            .sqrt();
        let h_err = (exact.hessian - fd_hess)
            .to_cols_array()
            .iter()
            .map(|v| v * v)
            .sum::<Real>()
            .sqrt()
            / h_scale;
        assert!(g_err <= 1e-6, "gradient {g_err:e} at {x}");
        assert!(h_err <= 1e-6, "Hessian {h_err:e} at {x}");
    }
}

#[test]
fn projection_is_idempotent_and_lands_on_a_root() {
    let s = sphere_surface(20_000, 0.1, 3.0);
    let size = s.bbox().diagonal();
    for x in random_points_near_unit_sphere(200, 0.1, 2) {
        let p = s.project(x).unwrap();
        let again = s.project(p.point).unwrap();
        assert!(
            (again.point - p.point).length() <= 1e-9 * size,
            "ψ(ψ(x)) moved {:e}",
            (again.point - p.point).length()
        );
        let sample = s.sample(p.point).unwrap();
        // g ≈ 0 relative to its slope: the distance to the zero set is g/|∇g|.
        assert!(
            sample.g.abs() / sample.gradient.length() <= 1e-9 * size,
            "g/|∇g| = {:e}",
            sample.g / sample.gradient.length()
        );
        assert!(s.is_valid_root(&sample));
        // The MLS sphere sits slightly inside the true one (the Gaussian-weighted energy
        // biases it inward by about h²/2 on a unit sphere, 0.5% at h = 0.1).
        assert!(
            (p.point.length() - 1.0).abs() < 1e-2,
            "radius {}",
            p.point.length()
        );
    }
}

#[test]
fn sphere_curvature_matches_analytic_values() {
    let s = sphere_surface(20_000, 0.1, 3.0);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut worst_section, mut worst_vertical): (Real, Real) = (0.0, 0.0);
    for _ in 0..300 {
        let on_sphere = unit_sphere_point(&mut rng, 0.6);
        let p = s.project(on_sphere).unwrap();
        let sample = s.sample(p.point).unwrap();
        let z = p.point.z;
        let want_section = -1.0 / (1.0 - z * z).sqrt();
        let k = sample.section_curvature(Vec3::Z).unwrap();
        let kv = sample.vertical_curvature(Vec3::Z).unwrap();
        worst_section = worst_section.max((k - want_section).abs() / want_section.abs());
        worst_vertical = worst_vertical.max((kv + 1.0).abs());
        assert!(k < 0.0 && kv < 0.0, "convex must be negative: {k} {kv}");
    }
    assert!(
        worst_section <= 0.015,
        "section curvature error {worst_section}"
    );
    assert!(
        worst_vertical <= 0.015,
        "vertical curvature error {worst_vertical}"
    );
}

#[test]
fn torus_curvature_matches_analytic_values() {
    let t = Torus {
        big_r: 1.0,
        small_r: 0.35,
    };
    let cloud = t.sample(40_000, Sampling::QuasiUniform);
    let spacing = (t.area() / 40_000.0).sqrt();
    let s = MlsSurface::new(cloud, &ak().with_h(4.0 * spacing)).unwrap();
    let mut worst: Real = 0.0;
    for i in 0..60 {
        let u = i as Real * 0.1047;
        for (v, want_section, label) in [
            (0.0, -1.0 / 1.35, "outer"),
            (std::f64::consts::PI, 1.0 / 0.65, "inner"),
        ] {
            let (p0, _) = t.point_normal(u, v);
            let p = s.project(p0).unwrap();
            let sample = s.sample(p.point).unwrap();
            let k = sample.section_curvature(Vec3::Z).unwrap();
            let kv = sample.vertical_curvature(Vec3::Z).unwrap();
            let e1 = (k - want_section).abs() / want_section.abs();
            let e2 = (kv + 1.0 / 0.35).abs() * 0.35;
            assert!(e1 <= 0.03, "{label} section {k} vs {want_section}");
            assert!(e2 <= 0.03, "{label} vertical {kv} vs {}", -1.0 / 0.35);
            worst = worst.max(e1).max(e2);
        }
    }
    assert!(worst > 0.0);
}

#[test]
fn principal_curvatures_of_a_sphere() {
    let s = sphere_surface(20_000, 0.1, 3.0);
    let p = s
        .project(Vec3::new(0.4, -0.5, 0.6).normalize() * 1.05)
        .unwrap();
    let c = s.sample(p.point).unwrap().curvature().unwrap();
    assert!(
        (c.k1 + 1.0).abs() < 0.015 && (c.k2 + 1.0).abs() < 0.015,
        "{c:?}"
    );
    assert!((c.gaussian - 1.0).abs() < 0.03);
    assert!(c.dir1.dot(c.normal).abs() < 1e-9 && c.dir2.dot(c.normal).abs() < 1e-9);
}

#[test]
fn spurious_zero_between_sheets_is_rejected() {
    // Two parallel planes 0.3 apart with h = 0.1: halfway between, g = 0 by symmetry, but
    // only with normals of both sheets cancelling or giving an energy maximum.
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    for i in 0..60 {
        for j in 0..60 {
            let (x, y) = (i as Real * 0.02 - 0.6, j as Real * 0.02 - 0.6);
            positions.push(Vec3::new(x, y, 0.15));
            normals.push(Vec3::Z);
            positions.push(Vec3::new(x, y, -0.15));
            normals.push(Vec3::Z);
        }
    }
    let cloud = PointCloud::with_normals(positions, normals).unwrap();
    let s = MlsSurface::new(cloud, &ak().with_h(0.1)).unwrap();
    let mid = s.sample(Vec3::ZERO).unwrap();
    assert!(mid.g.abs() < 1e-9, "g = {} midway", mid.g);
    assert!(!s.is_valid_root(&mid), "energy maximum accepted as surface");
    let top = s.project(Vec3::new(0.0, 0.0, 0.13)).unwrap();
    assert!((top.point.z - 0.15).abs() < 1e-3);
    assert!(s.is_valid_root(&s.sample(top.point).unwrap()));
}

#[test]
fn far_field_is_no_surface() {
    let s = sphere_surface(2000, 0.15, 3.0);
    assert!(matches!(
        s.project(Vec3::new(5.0, 0.0, 0.0)),
        Err(MlsError::NoSurfaceNearby { .. })
    ));
    assert!(matches!(
        s.sample(Vec3::splat(10.0)),
        Err(MlsError::NoSurfaceNearby { .. })
    ));
}

#[test]
fn h_too_small_or_too_large_is_explained() {
    let cloud = synth::sphere(2000, 1.0, Sampling::QuasiUniform);
    let small = MlsSurface::new(cloud.clone(), &ak().with_h(1e-4));
    let Err(MlsError::InvalidParameter {
        name: "h", hint, ..
    }) = small
    else {
        panic!("{small:?}")
    };
    assert!(hint.contains("too small"), "{hint}");
    let large = MlsSurface::new(cloud, &ak().with_h(10.0));
    let Err(MlsError::InvalidParameter {
        name: "h", hint, ..
    }) = large
    else {
        panic!("{large:?}")
    };
    assert!(hint.contains("blurs"), "{hint}");
}

#[test]
fn results_do_not_depend_on_point_order_or_rigid_motion() {
    let cloud = synth::sphere(5000, 1.0, Sampling::Random(4));
    let mut shuffled = cloud.clone();
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let normals = shuffled.normals.as_mut().unwrap();
    for i in (1..shuffled.positions.len()).rev() {
        let j = rng.random_range(0..=i);
        shuffled.positions.swap(i, j);
        normals.swap(i, j);
    }
    let rot = glam::DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -1.1, 0.7);
    let shift = Vec3::new(10.0, -3.0, 2.5);
    let moved = PointCloud::with_normals(
        cloud.positions.iter().map(|p| rot * *p + shift).collect(),
        cloud
            .normals
            .as_ref()
            .unwrap()
            .iter()
            .map(|n| rot * *n)
            .collect(),
    )
    .unwrap();
    let opts = ak().with_h(0.15);
    let a = MlsSurface::new(cloud, &opts).unwrap();
    let b = MlsSurface::new(shuffled, &opts).unwrap();
    let c = MlsSurface::new(moved, &opts).unwrap();
    let x = Vec3::new(0.2, 0.5, 0.9);
    let (pa, pb, pc) = (
        a.project(x).unwrap(),
        b.project(x).unwrap(),
        c.project(rot * x + shift).unwrap(),
    );
    assert!((pa.point - pb.point).length() < 1e-12);
    assert!((rot * pa.point + shift - pc.point).length() < 1e-9);
    let (ka, kc) = (
        a.sample(pa.point).unwrap().curvature().unwrap().mean,
        c.sample(pc.point).unwrap().curvature().unwrap().mean,
    );
    assert!((ka - kc).abs() < 1e-6 * ka.abs());
}

#[test]
fn adaptive_scale_derivatives_match_finite_differences() {
    // Per-point hᵢ (here varying by a factor of about two over the sphere, from a density
    // that varies with z) must keep ∇g and H exact: αᵢ is a constant of each term.
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut positions = Vec::new();
    while positions.len() < 6000 {
        let z: Real = rng.random_range(-1.0..1.0);
        // Three times denser at the top than at the bottom.
        if rng.random_range(0.0..1.0) > (2.0 + z) / 3.0 {
            continue;
        }
        let phi: Real = rng.random_range(0.0..std::f64::consts::TAU);
        let rho = (1.0 - z * z).sqrt();
        positions.push(Vec3::new(rho * phi.cos(), rho * phi.sin(), z));
    }
    let normals = positions.clone();
    let cloud = PointCloud::with_normals(positions, normals).unwrap();
    let s = MlsSurface::new(
        cloud,
        &ak()
            .with_scale(Scale::Adaptive { factor: 4.0 })
            .with_cutoff(6.0),
    )
    .unwrap();
    assert!(s.is_adaptive());
    let hs: Vec<Real> = (0..s.positions().len())
        .filter_map(|i| s.point_h(i))
        .collect();
    let (lo, hi) = hs
        .iter()
        .fold((Real::INFINITY, 0.0), |(a, b): (Real, Real), h| {
            (a.min(*h), b.max(*h))
        });
    assert!(hi / lo > 1.3, "h should vary: {lo} .. {hi}");
    let mut worst_grad: Real = 0.0;
    let mut worst_hess: Real = 0.0;
    for x in random_points_near_unit_sphere(40, 0.05, 4) {
        let exact = s.sample(x).unwrap();
        let (fd_grad, fd_hess) = finite_differences(&s, x, 1e-5);
        let norm = |m: Mat3| m.to_cols_array().iter().map(|v| v * v).sum::<Real>().sqrt();
        worst_grad = worst_grad.max((exact.gradient - fd_grad).length() / exact.gradient.length());
        worst_hess = worst_hess.max(norm(exact.hessian - fd_hess) / norm(exact.hessian));
        // The patch sees the same per-point scales.
        let mut patch = s.patch(x, 0.05);
        let b = patch.sample(x).unwrap();
        assert!((b.gradient - exact.gradient).length() <= 1e-10 * exact.gradient.length());
        assert_eq!(b.neighbors, exact.neighbors);
    }
    assert!(worst_grad <= 1e-6, "gradient relative error {worst_grad:e}");
    assert!(worst_hess <= 1e-6, "Hessian relative error {worst_hess:e}");
    // And the projection lands on a root of the adaptive g.
    let p = s.project(Vec3::new(0.3, 0.4, 0.9)).unwrap();
    let at = s.sample(p.point).unwrap();
    assert!(at.g.abs() / at.gradient.length() < 1e-9);
    // The inward bias is about h²/2 and hᵢ reaches 0.2 on the sparse side.
    assert!(
        (p.point.length() - 1.0).abs() < 2e-2,
        "{}",
        p.point.length()
    );
}

/// Section and vertical curvature errors of `estimator` on the random 20 000-point unit
/// sphere at h = 0.1, over 300 points at |z| ≤ 0.6: (section max, section rms, vertical max).
fn random_sphere_errors(estimator: CurvatureEstimator) -> (Real, Real, Real) {
    random_sphere_errors_with(estimator, false)
}

/// [`random_sphere_errors`], with the normals recomputed from the points if `recompute`.
fn random_sphere_errors_with(estimator: CurvatureEstimator, recompute: bool) -> (Real, Real, Real) {
    let cloud = synth::sphere(20_000, 1.0, Sampling::Random(42));
    let opts = ak().with_h(0.1).with_recompute_normals(recompute);
    let s = MlsSurface::new(cloud, &opts).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut max, mut sum2, mut vmax): (Real, Real, Real) = (0.0, 0.0, 0.0);
    let count = 300;
    for _ in 0..count {
        let on_sphere = unit_sphere_point(&mut rng, 0.6);
        let p = s.project(on_sphere).unwrap();
        let c = s.curvature_at(p.point, estimator).unwrap();
        let want = -1.0 / (1.0 - p.point.z * p.point.z).sqrt();
        let k = c.section_curvature(Vec3::Z).unwrap();
        let kv = c.vertical_curvature(Vec3::Z).unwrap();
        assert!(k < 0.0 && kv < 0.0, "convex must be negative: {k} {kv}");
        let e = (k - want).abs() / want.abs();
        max = max.max(e);
        sum2 += e * e;
        vmax = vmax.max((kv + 1.0).abs());
    }
    (max, (sum2 / Real::from(count)).sqrt(), vmax)
}

#[test]
fn default_estimator_meets_the_random_sphere_target() {
    // The target: 5% max, 2% rms section-curvature error on the random 20 000-point
    // sphere at h = 0.1, |z| ≤ 0.6. Measured: about 0.2% max, 0.1% rms.
    let (max, rms, vmax) = random_sphere_errors(CurvatureEstimator::DEFAULT);
    assert!(max <= 0.05 && rms <= 0.02, "section max {max}, rms {rms}");
    assert!(vmax <= 0.05, "vertical max {vmax}");
    // The smoothed closed form: measured 4.1% max, 1.4% rms.
    let (max, rms, _) = random_sphere_errors(CurvatureEstimator::DEFAULT_SMOOTHED);
    assert!(
        max <= 0.06 && rms <= 0.02,
        "smoothed: section max {max}, rms {rms}"
    );
    // The closed formula is far off there (about 55% max, 16% rms): this is why it is not
    // the default. If this ever passes, the baseline moved and docs/curvature.md is stale.
    let (max, rms, _) = random_sphere_errors(CurvatureEstimator::ClosedForm);
    assert!(max > 0.2 && rms > 0.05, "closed form: {max} {rms}");
}

#[test]
fn auto_estimator_meets_the_target_with_recomputed_normals() {
    // As a scan without normals: PCA normals, then `Auto` fits the positions only.
    // Measured: 0.27% max, 0.24% rms; the fit with those normals, 2.7% / 0.6%.
    let (max, rms, vmax) = random_sphere_errors_with(CurvatureEstimator::Auto, true);
    assert!(max <= 0.05 && rms <= 0.02, "section max {max}, rms {rms}");
    assert!(vmax <= 0.05, "vertical max {vmax}");
    let (with_normals, _, _) = random_sphere_errors_with(CurvatureEstimator::DEFAULT, true);
    assert!(
        max < with_normals,
        "positions only {max} should beat the fit to PCA normals {with_normals}"
    );
}

#[test]
fn closed_form_local_curvature_matches_the_field_sample() {
    let s = sphere_surface(5000, 0.15, 3.0);
    let p = s.project(Vec3::new(0.3, -0.2, 0.9)).unwrap();
    let sample = s.sample(p.point).unwrap();
    let c = s
        .curvature_at(p.point, CurvatureEstimator::ClosedForm)
        .unwrap();
    for a in [Vec3::Z, Vec3::X, Vec3::new(0.3, 0.4, 0.5).normalize()] {
        let k1 = c.section_curvature(a).unwrap();
        let k2 = sample.section_curvature(a).unwrap();
        assert!((k1 - k2).abs() <= 1e-9 * k2.abs(), "{k1} {k2}");
        let v1 = c.vertical_curvature(a).unwrap();
        let v2 = sample.vertical_curvature(a).unwrap();
        assert!((v1 - v2).abs() <= 1e-9 * v2.abs(), "{v1} {v2}");
        let n1 = c.normal_curvature(a).unwrap();
        let n2 = sample.normal_curvature(a).unwrap();
        assert!((n1 - n2).abs() <= 1e-9 * n2.abs(), "{n1} {n2}");
    }
    let (a, b) = (c.principal(), sample.curvature().unwrap());
    assert!((a.k1 - b.k1).abs() < 1e-9 && (a.k2 - b.k2).abs() < 1e-9);
}

#[test]
fn every_estimator_keeps_the_sign_conventions_on_a_torus() {
    // Outer equator: everything convex (negative). Inner equator: the horizontal section
    // is a circle seen from inside (concave, +1/(R − r)), the vertical section (the tube)
    // convex, −1/r; the principal curvatures are +1/(R − r) and −1/r.
    let t = Torus {
        big_r: 1.0,
        small_r: 0.35,
    };
    let cloud = t.sample(40_000, Sampling::Random(9));
    let spacing = (t.area() / 40_000.0).sqrt();
    let s = MlsSurface::new(cloud, &ak().with_h(4.0 * spacing)).unwrap();
    for estimator in [
        CurvatureEstimator::ClosedForm,
        CurvatureEstimator::DEFAULT_SMOOTHED,
        CurvatureEstimator::DEFAULT,
        CurvatureEstimator::DEFAULT_POSITIONS_ONLY,
    ] {
        let tol = match estimator {
            // The closed formula is noisy on random samples; mostly the sign is checked.
            CurvatureEstimator::ClosedForm => 0.6,
            // Smoothing over 1.5 h biases the tube's curvature (measured 4% rms, 9% max).
            CurvatureEstimator::Smoothed { .. } => 0.15,
            CurvatureEstimator::Quadric { .. } | CurvatureEstimator::Auto => 0.03,
        };
        for i in 0..20 {
            let u = Real::from(i) * 0.314;
            for (v, section, label) in [
                (0.0, -1.0 / 1.35_f64, "outer"),
                (std::f64::consts::PI, 1.0 / 0.65, "inner"),
            ] {
                let (p0, _) = t.point_normal(u, v);
                let p = s.project(p0).unwrap();
                let c = s.curvature_at(p.point, estimator).unwrap();
                let k = c.section_curvature(Vec3::Z).unwrap();
                let kv = c.vertical_curvature(Vec3::Z).unwrap();
                let name = estimator.name();
                assert!(
                    k.signum() == section.signum() && kv < 0.0,
                    "{name} {label}: section {k}, vertical {kv}"
                );
                assert!(
                    (k - section).abs() <= tol * section.abs(),
                    "{name} {label} section {k} vs {section}"
                );
                assert!(
                    (kv + 1.0 / 0.35).abs() <= tol / 0.35,
                    "{name} {label} vertical {kv}"
                );
                if label == "inner" {
                    let pc = c.principal();
                    assert!(pc.k1 > 0.0 && pc.k2 < 0.0, "{name}: {pc:?}");
                    assert!(pc.dir1.dot(c.normal).abs() < 1e-9);
                }
            }
        }
    }
}

#[test]
fn estimator_parameters_are_validated() {
    let s = sphere_surface(2000, 0.2, 3.0);
    let p = s.project(Vec3::new(0.0, 0.0, 1.1)).unwrap().point;
    for bad in [
        CurvatureEstimator::Smoothed {
            radius: -1.0,
            rings: 1,
        },
        CurvatureEstimator::Smoothed {
            radius: 1.0,
            rings: 0,
        },
        CurvatureEstimator::Quadric {
            scale: Real::NAN,
            normal_weight: 1.0,
        },
        CurvatureEstimator::Quadric {
            scale: 1.0,
            normal_weight: -1.0,
        },
    ] {
        assert!(matches!(
            s.curvature_at(p, bad),
            Err(MlsError::InvalidParameter { .. })
        ));
    }
    // The surface's own choice (`Auto` by default, here with the cloud's exact normals: the
    // quadric fit with normals) is what `curvature` uses.
    assert_eq!(s.options().curvature, CurvatureEstimator::Auto);
    assert_eq!(s.curvature_estimator(), CurvatureEstimator::DEFAULT);
    let a = s.curvature(p).unwrap();
    let b = s.curvature_at(p, CurvatureEstimator::DEFAULT).unwrap();
    assert_eq!(a, b);
    assert_ne!(
        a,
        s.curvature_at(p, CurvatureEstimator::ClosedForm).unwrap()
    );
}

#[test]
fn auto_estimator_fits_positions_only_when_the_normals_were_computed() {
    let cloud = synth::sphere(5000, 1.0, Sampling::Random(3));
    let given = MlsSurface::new(cloud.clone(), &ak()).unwrap();
    assert!(!given.normals_computed());
    assert_eq!(given.curvature_estimator(), CurvatureEstimator::DEFAULT);
    let computed = MlsSurface::new(cloud, &ak().with_recompute_normals(true)).unwrap();
    assert!(computed.normals_computed());
    assert_eq!(
        computed.curvature_estimator(),
        CurvatureEstimator::DEFAULT_POSITIONS_ONLY
    );
    let p = computed.project(Vec3::new(0.3, 0.2, 0.9)).unwrap().point;
    assert_eq!(
        computed.curvature(p).unwrap(),
        computed
            .curvature_at(p, CurvatureEstimator::DEFAULT_POSITIONS_ONLY)
            .unwrap()
    );
    // Concrete estimators resolve to themselves.
    for e in [
        CurvatureEstimator::ClosedForm,
        CurvatureEstimator::DEFAULT,
        CurvatureEstimator::DEFAULT_SMOOTHED,
    ] {
        assert_eq!(e.resolve(true), e);
        assert_eq!(e.resolve(false), e);
    }
}

#[test]
fn curvature_field_transports_the_estimate_to_nearby_points() {
    // Random sphere, normals recomputed: `Auto` is the positions-only fit, sampled on a
    // grid and answered for other points from the nearest sample.
    let cloud = synth::sphere(20_000, 1.0, Sampling::Random(42));
    let opts = ak().with_h(0.1).with_recompute_normals(true);
    let s = MlsSurface::new(cloud, &opts).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut on_surface = Vec::new();
    for _ in 0..3000 {
        let on_sphere = unit_sphere_point(&mut rng, 0.9);
        let q = on_sphere;
        on_surface.push(s.project(q).unwrap().point);
    }
    let field = crate::CurvatureField::for_surface(&s, &on_surface).unwrap();
    assert_eq!(
        field.estimator(),
        CurvatureEstimator::DEFAULT_POSITIONS_ONLY
    );
    // Thinned on a grid of 0.75 × 2h = 0.15: far fewer samples than points.
    assert!(field.len() > 200 && field.len() < 2000, "{}", field.len());
    // Held compactly (issue 27): 72 bytes a tensor, 8 for its curvature, its point and
    // the index's 4 bytes and stems — no whole shape kept (the fit's are symmetric).
    let per_tensor = field.memory_bytes() as Real / field.len() as Real;
    assert!(per_tensor <= 112.0, "{per_tensor} bytes a tensor");
    let mut worst: Real = 0.0;
    let mut answered = 0;
    for _ in 0..300 {
        let on_sphere = unit_sphere_point(&mut rng, 0.6);
        let p = s.project(on_sphere).unwrap();
        let sample = s.sample(p.point).unwrap();
        let normal = sample.surface_normal().unwrap();
        if let Some(c) = field.at(p.point, normal) {
            answered += 1;
            assert_eq!(c.point, p.point);
            assert!((c.normal - normal).length() < 1e-12);
            // The transported tensor is tangent to the query's plane.
            assert!((c.shape * normal).length() < 1e-9);
            let want = -1.0 / (1.0 - p.point.z * p.point.z).sqrt();
            let k = c.section_curvature(Vec3::Z).unwrap();
            worst = worst.max((k - want).abs() / want.abs());
        }
        // `curvature` always answers on the surface.
        assert!(field.curvature(&s, &sample).is_some());
    }
    // On a unit sphere every sample is within half a radius: the field answers everywhere,
    // as accurately as the fit itself (measured 0.3%).
    assert_eq!(answered, 300);
    assert!(worst < 0.02, "worst section-curvature error {worst}");
    // The closed form needs no field.
    let closed = MlsSurface::new(
        synth::sphere(2000, 1.0, Sampling::QuasiUniform),
        &ak().with_curvature(CurvatureEstimator::ClosedForm),
    )
    .unwrap();
    assert!(crate::CurvatureField::for_surface(&closed, &on_surface).is_none());
}

/// A uniformly random point of the unit sphere with |z| ≤ `zmax`.
fn unit_sphere_point(rng: &mut ChaCha8Rng, zmax: Real) -> Vec3 {
    let z: Real = rng.random_range(-zmax..zmax);
    let phi: Real = rng.random_range(0.0..std::f64::consts::TAU);
    let rho = (1.0 - z * z).sqrt();
    Vec3::new(rho * phi.cos(), rho * phi.sin(), z)
}

#[test]
fn a_cloud_written_three_times_over_is_the_same_surface() {
    // Each point three times in a row: without merging them, the 16 nearest neighbours
    // are about 5 distinct points, the spacing reads about half the true one and the
    // automatic h falls below the spacing (open contours everywhere).
    let once = synth::sphere(3000, 1.0, Sampling::Random(5));
    let thrice = PointCloud::new(
        once.positions
            .iter()
            .flat_map(|p| [*p, *p, *p])
            .collect::<Vec<_>>(),
    );
    let opts = SurfaceOptions::default().with_recompute_normals(true);
    let a = MlsSurface::new(PointCloud::new(once.positions.clone()), &opts).unwrap();
    let b = MlsSurface::new(thrice, &opts).unwrap();
    assert_eq!(a.duplicates_removed(), 0);
    assert_eq!(b.duplicates_removed(), 6000);
    assert_eq!(b.positions(), a.positions());
    assert_eq!(b.h(), a.h());
    for x in [Vec3::new(0.0, 0.0, 1.02), Vec3::new(0.6, -0.5, 0.62)] {
        assert_eq!(b.implicit(x).unwrap().g, a.implicit(x).unwrap().g);
    }
}
