//! Checks of the APSS field ([`SurfaceKind::Apss`]) against finite differences and
//! analytic shapes.

use super::*;
use crate::synth::{self, RevolvedShape, Sampling, Torus};

use rand::{Rng as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;

fn apss(cloud: PointCloud, opts: SurfaceOptions) -> MlsSurface {
    MlsSurface::new(cloud, &opts.with_kind(SurfaceKind::Apss)).unwrap()
}

fn frobenius(m: Mat3) -> Real {
    m.to_cols_array().iter().map(|v| v * v).sum::<Real>().sqrt()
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

/// The largest relative errors of ∇g and H against finite differences at `points`, and
/// checks that the value-only and gradient-only paths agree with the full sample.
fn worst_derivative_errors(s: &MlsSurface, points: &[Vec3]) -> (Real, Real) {
    let (mut worst_grad, mut worst_hess): (Real, Real) = (0.0, 0.0);
    for &x in points {
        let exact = s.sample(x).unwrap();
        let value = s.implicit(x).unwrap();
        let first = s.gradient(x).unwrap();
        assert!((value.g - exact.g).abs() <= 1e-12 * exact.gradient.length());
        assert!((first.g - exact.g).abs() <= 1e-12 * exact.gradient.length());
        assert!((first.gradient - exact.gradient).length() <= 1e-12 * exact.gradient.length());
        assert!((first.normal - exact.normal).length() <= 1e-14);
        let asym = frobenius(exact.hessian - exact.hessian.transpose());
        assert!(asym <= 1e-10 * frobenius(exact.hessian), "asymmetric H");
        let (fd_grad, fd_hess) = finite_differences(s, x, 1e-5);
        worst_grad = worst_grad.max((exact.gradient - fd_grad).length() / exact.gradient.length());
        worst_hess = worst_hess.max(frobenius(exact.hessian - fd_hess) / frobenius(exact.hessian));
    }
    (worst_grad, worst_hess)
}

#[test]
fn derivatives_match_finite_differences_on_a_noisy_random_torus() {
    // A wide cutoff makes the truncation jump (weight e^-36) invisible to the differences.
    let t = Torus {
        big_r: 1.0,
        small_r: 0.35,
    };
    let mut cloud = t.sample(8000, Sampling::Random(5));
    synth::add_normal_noise(&mut cloud, 0.01, 9);
    let s = apss(
        cloud,
        SurfaceOptions::default().with_h(0.08).with_cutoff(6.0),
    );
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let points: Vec<Vec3> = (0..30)
        .map(|_| {
            let (p, n) = t.point_normal(
                rng.random_range(0.0..std::f64::consts::TAU),
                rng.random_range(0.0..std::f64::consts::TAU),
            );
            p + n * rng.random_range(-0.03..0.03)
        })
        .collect();
    let (grad, hess) = worst_derivative_errors(&s, &points);
    assert!(grad <= 1e-6, "gradient relative error {grad:e}");
    assert!(hess <= 1e-6, "Hessian relative error {hess:e}");
}

#[test]
fn derivatives_match_finite_differences_with_an_adaptive_scale() {
    // Density varying threefold over the can: per-point hᵢ from 0.5 to 2 × the median.
    let mut cloud = RevolvedShape::can().sample(6000, Sampling::Random(2));
    let keep: Vec<bool> = cloud
        .positions
        .iter()
        .enumerate()
        .map(|(i, p)| i % 3 == 0 || p.z > 1.0)
        .collect();
    let mut it = keep.iter();
    cloud.positions.retain(|_| *it.next().unwrap());
    let mut it = keep.iter();
    cloud
        .normals
        .as_mut()
        .unwrap()
        .retain(|_| *it.next().unwrap());
    let s = apss(
        cloud,
        SurfaceOptions::default()
            .with_scale(Scale::Adaptive { factor: 3.0 })
            .with_cutoff(6.0),
    );
    assert!(s.is_adaptive());
    let points: Vec<Vec3> = (0..30)
        .map(|i| {
            let a = Real::from(i) * 0.7;
            Vec3::new(a.cos(), a.sin(), 0.3 + 0.045 * Real::from(i)) * 1.01
        })
        .collect();
    let (grad, hess) = worst_derivative_errors(&s, &points);
    assert!(grad <= 1e-6, "gradient relative error {grad:e}");
    assert!(hess <= 1e-6, "Hessian relative error {hess:e}");
}

#[test]
fn the_field_of_a_sampled_sphere_is_the_sphere_itself() {
    // Points and normals of a sphere give that sphere for any weights: with outward normals
    // g(x) = (|x − c|² − R²)/2R exactly, whatever h and the (random) sampling.
    let (c, r) = (Vec3::new(0.3, -0.2, 0.5), 0.8);
    let mut cloud = synth::sphere(3000, r, Sampling::Random(7));
    for p in &mut cloud.positions {
        *p += c;
    }
    for h in [0.06, 0.15, 0.3] {
        let s = apss(cloud.clone(), SurfaceOptions::default().with_h(h));
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for _ in 0..50 {
            let dir = Vec3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
            .normalize();
            let x = c + dir * (r + rng.random_range(-0.3..0.3) * h);
            let d = x - c;
            let f = s.sample(x).unwrap();
            let want = (d.length_squared() - r * r) / (2.0 * r);
            assert!((f.g - want).abs() <= 1e-10, "h {h}: g {} want {want}", f.g);
            assert!(
                (f.gradient - d / r).length() <= 1e-9,
                "h {h}: ∇g {}",
                f.gradient
            );
            assert!(
                frobenius(f.hessian - Mat3::IDENTITY / r) <= 1e-7,
                "h {h}: H {}",
                f.hessian
            );
            assert!(s.is_valid_root(&f) || f.g.abs() > 0.0);
            let p = s.project(x).unwrap();
            assert!(
                ((p.point - c).length() - r).abs() <= 1e-9,
                "h {h}: projected to radius {}",
                (p.point - c).length()
            );
            let k = s.sample(p.point).unwrap().curvature().unwrap();
            assert!((k.k1 + 1.0 / r).abs() < 1e-7 && (k.k2 + 1.0 / r).abs() < 1e-7);
        }
    }
}

#[test]
fn the_field_of_a_sampled_plane_is_the_signed_distance() {
    let mut positions = Vec::new();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let n = Vec3::new(1.0, 2.0, 2.0) / 3.0;
    let e1 = crate::math::any_perpendicular(n);
    let e2 = n.cross(e1);
    for _ in 0..4000 {
        let (u, v): (Real, Real) = (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        positions.push(e1 * u + e2 * v + n * 0.25);
    }
    let normals = vec![n; positions.len()];
    let s = apss(
        PointCloud::with_normals(positions, normals).unwrap(),
        SurfaceOptions::default().with_h(0.1),
    );
    for t in [-0.05, -0.01, 0.0, 0.02, 0.06] {
        let x = e1 * 0.2 - e2 * 0.3 + n * (0.25 + t);
        let f = s.sample(x).unwrap();
        assert!((f.g - t).abs() <= 1e-9, "g {} at distance {t}", f.g);
        assert!((f.gradient - n).length() <= 1e-8);
        assert!(frobenius(f.hessian) <= 1e-6, "H {}", f.hessian);
    }
}

#[test]
fn a_cylinder_keeps_its_radius() {
    // The can's straight wall, noise-free: Amenta–Kil moves it in by about h²/2r; the fitted
    // spheres do not round it off, though a sphere cannot be a cylinder.
    let cloud = RevolvedShape::can().sample(20_000, Sampling::QuasiUniform);
    let opts = SurfaceOptions::default().with_h(0.1);
    let ak = MlsSurface::new(cloud.clone(), &opts.with_kind(SurfaceKind::AmentaKil)).unwrap();
    let ap = apss(cloud, opts);
    let worst = |s: &MlsSurface| {
        (0..40)
            .map(|i| {
                let a = Real::from(i) * 0.157;
                let x = Vec3::new(a.cos(), a.sin(), 0.6 + 0.02 * Real::from(i));
                let p = s.project(x).unwrap().point;
                (p.truncate().length() - 1.0).abs()
            })
            .fold(0.0, Real::max)
    };
    let (e_ak, e_apss) = (worst(&ak), worst(&ap));
    assert!(e_ak > 2e-3, "Amenta–Kil radius error {e_ak:e}");
    // Measured: 2.5e-3 against 1.7e-6.
    assert!(
        e_apss < 1e-3 * e_ak,
        "APSS {e_apss:e} against Amenta–Kil {e_ak:e}"
    );
}

#[test]
fn spurious_zero_between_sheets_is_rejected() {
    // Two parallel sheets 0.3 apart, normals both up (the Amenta–Kil test's case), and a
    // thin slab with opposite normals: neither midway zero is a valid root.
    for opposite in [false, true] {
        let mut positions = Vec::new();
        let mut normals = Vec::new();
        for i in 0..60 {
            for j in 0..60 {
                let (x, y) = (Real::from(i) * 0.02 - 0.6, Real::from(j) * 0.02 - 0.6);
                positions.push(Vec3::new(x, y, 0.15));
                normals.push(Vec3::Z);
                positions.push(Vec3::new(x, y, -0.15));
                normals.push(if opposite { -Vec3::Z } else { Vec3::Z });
            }
        }
        let cloud = PointCloud::with_normals(positions, normals).unwrap();
        let s = apss(cloud, SurfaceOptions::default().with_h(0.1));
        match s.sample(Vec3::ZERO) {
            Ok(mid) => assert!(
                mid.g.abs() > 1e-6 || !s.is_valid_root(&mid),
                "midway zero accepted (opposite normals: {opposite})"
            ),
            Err(e) => assert!(matches!(e, MlsError::NoSurfaceNearby { .. }), "{e}"),
        }
        let top = s.project(Vec3::new(0.0, 0.0, 0.13)).unwrap();
        assert!((top.point.z - 0.15).abs() < 1e-6, "{}", top.point);
        assert!(s.is_valid_root(&s.sample(top.point).unwrap()));
    }
}

#[test]
fn projection_is_idempotent_and_far_field_is_no_surface() {
    let mut cloud = Torus {
        big_r: 1.0,
        small_r: 0.35,
    }
    .sample(20_000, Sampling::Random(3));
    synth::add_normal_noise(&mut cloud, 0.005, 1);
    let s = apss(cloud, SurfaceOptions::default());
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..100 {
        let (u, v) = (
            rng.random_range(0.0..std::f64::consts::TAU),
            rng.random_range(0.0..std::f64::consts::TAU),
        );
        let x = Vec3::new(
            (1.0 + 0.38 * v.cos()) * u.cos(),
            (1.0 + 0.38 * v.cos()) * u.sin(),
            0.38 * v.sin(),
        );
        let p = s.project(x).unwrap();
        let again = s.project(p.point).unwrap();
        assert!((again.point - p.point).length() <= 1e-9);
        let at = s.sample(p.point).unwrap();
        assert!(at.g.abs() / at.gradient.length() <= 1e-9 * s.h());
        assert!(s.is_valid_root(&at));
    }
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
fn patch_agrees_with_fresh_queries() {
    let cloud = synth::sphere(5000, 1.0, Sampling::Random(3));
    let mut cloud = cloud;
    synth::add_normal_noise(&mut cloud, 0.01, 2);
    let s = apss(cloud, SurfaceOptions::default().with_h(0.12));
    let mut patch = s.patch(Vec3::new(0.0, 0.6, 0.8), 0.06);
    for k in 0..30 {
        let t = Real::from(k) * 0.01;
        let x = Vec3::new(0.3 * t, 0.6 - 0.2 * t, 0.8 + 0.05 * t);
        let (a, b) = (s.sample(x).unwrap(), patch.sample(x).unwrap());
        assert_eq!(a.neighbors, b.neighbors);
        assert!((a.g - b.g).abs() <= 1e-12);
        assert!((a.gradient - b.gradient).length() <= 1e-10);
        assert!(frobenius(a.hessian - b.hessian) <= 1e-8);
        assert!((patch.implicit(x).unwrap().g - a.g).abs() <= 1e-12);
    }
}
