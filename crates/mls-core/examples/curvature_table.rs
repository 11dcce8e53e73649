//! Curvature error of the closed formula on the plain MLS surface: the baseline table.
//!
//! Sphere (r = 1, 20 000 points, h = 0.1) and torus (R = 1, r = 0.35, 40 000 points,
//! h = 4 × spacing), quasi-uniform and i.i.d. random sampling, Gaussian noise along the
//! normal of 0, 0.5% and 1% of the model size. For each: section curvature of horizontal
//! planes and vertical normal curvature, max and rms relative error over 1000 surface
//! points (sphere: |z| ≤ 0.6; torus: |sin v| ≤ 0.8), each projected onto the MLS surface.
//!
//! Run: `cargo run --release -p mls-core --example curvature_table > docs/curvature-baseline.md`
#![allow(clippy::print_stdout, clippy::unwrap_used)] // a report generator

use std::f64::consts::TAU;
use std::time::Instant;

use mls_core::synth::{self, Sampling, Torus};
use mls_core::{MlsSurface, PointCloud, Real, SurfaceOptions, Vec3};
use rand::{Rng as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;

/// A nominal surface point with its exact curvatures.
struct Truth {
    point: Vec3,
    section: Real,
    vertical: Real,
}

struct Row {
    shape: &'static str,
    sampling: &'static str,
    noise: Real,
    points: usize,
    h: Real,
    section: (Real, Real),
    vertical: (Real, Real),
    failed: usize,
    micros: Real,
}

fn errors(surface: &MlsSurface, truths: &[Truth]) -> ((Real, Real), (Real, Real), usize, Real) {
    use rayon::prelude::*;
    let start = Instant::now();
    let results: Vec<Option<(Real, Real)>> = truths
        .par_iter()
        .map(|t| {
            let p = surface.project(t.point).ok()?;
            let s = surface.sample(p.point).ok()?;
            let k = s.section_curvature(Vec3::Z)?;
            let kv = s.vertical_curvature(Vec3::Z)?;
            Some((
                (k - t.section).abs() / t.section.abs(),
                (kv - t.vertical).abs() / t.vertical.abs(),
            ))
        })
        .collect();
    let micros = start.elapsed().as_secs_f64() * 1e6 / truths.len() as Real
        * rayon::current_num_threads() as Real;
    let ok: Vec<(Real, Real)> = results.iter().flatten().copied().collect();
    let failed = results.len() - ok.len();
    let stat = |f: &dyn Fn(&(Real, Real)) -> Real| {
        let max = ok.iter().map(f).fold(0.0, Real::max);
        let rms = (ok.iter().map(|e| f(e).powi(2)).sum::<Real>() / ok.len().max(1) as Real).sqrt();
        (max, rms)
    };
    (stat(&|e| e.0), stat(&|e| e.1), failed, micros)
}

fn sphere_truths(count: usize) -> Vec<Truth> {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    (0..count)
        .map(|_| {
            let z: Real = rng.random_range(-0.6..0.6);
            let phi: Real = rng.random_range(0.0..TAU);
            let rho = (1.0 - z * z).sqrt();
            Truth {
                point: Vec3::new(rho * phi.cos(), rho * phi.sin(), z),
                section: -1.0 / rho,
                vertical: -1.0,
            }
        })
        .collect()
}

fn torus_truths(t: &Torus, count: usize) -> Vec<Truth> {
    let mut rng = ChaCha8Rng::seed_from_u64(19);
    let mut out = Vec::with_capacity(count);
    while out.len() < count {
        let u: Real = rng.random_range(0.0..TAU);
        let v: Real = rng.random_range(0.0..TAU);
        if v.sin().abs() > 0.8 {
            continue;
        }
        let (point, _) = t.point_normal(u, v);
        let rho = t.big_r + t.small_r * v.cos();
        out.push(Truth {
            point,
            section: -v.cos().signum() / rho,
            vertical: -1.0 / t.small_r,
        });
    }
    out
}

fn main() {
    let mut rows = Vec::new();
    let torus = Torus {
        big_r: 1.0,
        small_r: 0.35,
    };
    let sphere_t = sphere_truths(1000);
    let torus_t = torus_truths(&torus, 1000);
    for (sampling, label) in [
        (Sampling::QuasiUniform, "quasi-uniform"),
        (Sampling::Random(42), "random"),
    ] {
        for noise in [0.0, 0.005, 0.01] {
            // Sphere: size 2.
            let mut cloud: PointCloud = synth::sphere(20_000, 1.0, sampling);
            synth::add_normal_noise(&mut cloud, noise * 2.0, 7);
            let n = cloud.len();
            let s = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.1)).unwrap();
            let (section, vertical, failed, micros) = errors(&s, &sphere_t);
            rows.push(Row {
                shape: "sphere r=1",
                sampling: label,
                noise,
                points: n,
                h: s.h(),
                section,
                vertical,
                failed,
                micros,
            });
            // Torus: size 2(R + r) = 2.7.
            let mut cloud = torus.sample(40_000, sampling);
            synth::add_normal_noise(&mut cloud, noise * 2.7, 7);
            let n = cloud.len();
            let h = 4.0 * (torus.area() / n as Real).sqrt();
            let s = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(h)).unwrap();
            let (section, vertical, failed, micros) = errors(&s, &torus_t);
            rows.push(Row {
                shape: "torus 1/0.35",
                sampling: label,
                noise,
                points: n,
                h,
                section,
                vertical,
                failed,
                micros,
            });
        }
    }
    println!("# Curvature of the plain MLS surface (closed formula): baseline\n");
    println!(
        "Generated by `cargo run --release -p mls-core --example curvature_table > docs/curvature-baseline.md`."
    );
    println!(
        "Relative error against the exact curvature at 1000 surface points (projected onto the MLS"
    );
    println!(
        "surface first): section curvature of the horizontal plane, and vertical normal curvature."
    );
    println!(
        "Sphere points at |z| ≤ 0.6; torus points at |sin v| ≤ 0.8. Noise is Gaussian along the normal,"
    );
    println!(
        "σ as a share of the model size (sphere 2, torus 2.7). µs/eval is projection + exact g, ∇g, H on one core.\n"
    );
    println!(
        "| shape | sampling | noise σ | points | h | section max | section rms | vertical max | vertical rms | failed | µs/eval |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for r in rows {
        println!(
            "| {} | {} | {:.1}% | {} | {:.4} | {:.2}% | {:.2}% | {:.2}% | {:.2}% | {} | {:.0} |",
            r.shape,
            r.sampling,
            r.noise * 100.0,
            r.points,
            r.h,
            r.section.0 * 100.0,
            r.section.1 * 100.0,
            r.vertical.0 * 100.0,
            r.vertical.1 * 100.0,
            r.failed,
            r.micros
        );
    }
}
