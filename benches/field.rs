//! MLS field benchmarks: tree build, projection, exact g + ∇g + H, curvature, the patch
//! evaluations of the march (APSS: summed from the selected candidates on the fly), the
//! Gaussian-weight exp, the quadric fit at a known normal, the curvature field build and
//! the noise estimate behind the default h, and the data-edge test of the march's stations.
//!
//! Run: `cargo bench --bench field`. Each group reports time per call; the neighbour count
//! per evaluation is printed once per cloud (it sets the cost).

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use mlsslice::core::synth::{self, Sampling};
use mlsslice::core::{
    CurvatureEstimator, CurvatureField, DataEdge, MlsSurface, SpatialIndex, SurfaceOptions, Vec3,
};
use std::hint::black_box;

fn queries(surface: &MlsSurface, count: usize) -> Vec<Vec3> {
    surface
        .positions()
        .iter()
        .step_by((surface.positions().len() / count).max(1))
        .take(count)
        .map(|p| *p * 1.01)
        .collect()
}

fn tree_build(c: &mut Criterion) {
    let mut group = c.benchmark_group("tree_build");
    group.sample_size(10);
    for n in [100_000usize, 1_000_000] {
        let cloud = synth::sphere(n, 1.0, Sampling::Random(1));
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(
            BenchmarkId::from_parameter(n),
            &cloud.positions,
            |b, pts| {
                b.iter(|| SpatialIndex::new(black_box(pts)).map(|i| i.len()));
            },
        );
    }
    group.finish();
}

fn field(c: &mut Criterion) {
    // Neighbours within 3h on the unit sphere at 20k points grow as h²: h = 0.1 sees
    // ~440, h = 0.082 ~300 (the reference count), h = 0.06 ~160.
    for (n, h) in [(20_000usize, 0.1), (20_000, 0.082), (20_000, 0.06)] {
        let cloud = synth::sphere(n, 1.0, Sampling::QuasiUniform);
        let surface =
            MlsSurface::new(cloud, &SurfaceOptions::default().with_h(h)).expect("valid sphere");
        let qs = queries(&surface, 256);
        let neighbors = surface.sample(qs[0]).map(|s| s.neighbors).unwrap_or(0);
        println!("field bench: {n} points, h = {h}: {neighbors} neighbours per evaluation");
        let label = format!("{neighbors}nb");
        let mut group = c.benchmark_group("field");
        group.throughput(Throughput::Elements(qs.len() as u64));
        group.bench_function(BenchmarkId::new("g", &label), |b| {
            b.iter(|| {
                qs.iter()
                    .map(|q| surface.implicit(*q).map_or(0.0, |v| v.g))
                    .sum::<f64>()
            });
        });
        group.bench_function(BenchmarkId::new("g_gradient", &label), |b| {
            b.iter(|| {
                qs.iter()
                    .map(|q| surface.gradient(*q).map_or(0.0, |v| v.g))
                    .sum::<f64>()
            });
        });
        group.bench_function(BenchmarkId::new("g_gradient_hessian", &label), |b| {
            b.iter(|| {
                qs.iter()
                    .map(|q| surface.sample(*q).map_or(0.0, |s| s.hessian.x_axis.x))
                    .sum::<f64>()
            });
        });
        group.bench_function(BenchmarkId::new("projection", &label), |b| {
            b.iter(|| {
                qs.iter()
                    .map(|q| surface.project(*q).map_or(0.0, |p| p.point.x))
                    .sum::<f64>()
            });
        });
        group.finish();
    }
}

/// Cost per evaluation of each curvature estimator on the random 20 000-point sphere at
/// h = 0.1 (the target case of docs/curvature.md), and of a `CurvatureField` lookup.
fn curvature(c: &mut Criterion) {
    let cloud = synth::sphere(20_000, 1.0, Sampling::Random(42));
    let surface =
        MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.1)).expect("valid sphere");
    let points: Vec<Vec3> = queries(&surface, 256)
        .iter()
        .filter_map(|q| surface.project(*q).ok().map(|p| p.point))
        .collect();
    let samples: Vec<_> = points
        .iter()
        .filter_map(|p| surface.sample(*p).ok())
        .collect();
    let mut group = c.benchmark_group("curvature");
    group.throughput(Throughput::Elements(samples.len() as u64));
    for estimator in [
        CurvatureEstimator::ClosedForm,
        CurvatureEstimator::DEFAULT,
        CurvatureEstimator::DEFAULT_POSITIONS_ONLY,
        CurvatureEstimator::DEFAULT_SMOOTHED,
    ] {
        group.bench_function(BenchmarkId::new("estimator", estimator.name()), |b| {
            b.iter(|| {
                samples
                    .iter()
                    .map(|s| {
                        surface
                            .curvature_from_sample(s, estimator)
                            .map_or(0.0, |c| c.shape.x_axis.x)
                    })
                    .sum::<f64>()
            });
        });
    }
    let on_surface: Vec<Vec3> = surface.positions().to_vec();
    let field = CurvatureField::for_surface(&surface, &on_surface).expect("a robust default");
    group.bench_function("field_lookup", |b| {
        b.iter(|| {
            samples
                .iter()
                .map(|s| {
                    field
                        .curvature(&surface, s)
                        .map_or(0.0, |c| c.shape.x_axis.x)
                })
                .sum::<f64>()
        });
    });
    group.finish();
}

/// The evaluations the march and the planning samples make: many near one place through
/// one [`mlsslice::core::Patch`] (one neighbour query, then the cutoff filter and the
/// weights per evaluation), 256 points within reach of the patch centre.
fn patch(c: &mut Criterion) {
    let cloud = synth::sphere(20_000, 1.0, Sampling::QuasiUniform);
    let surface =
        MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.082)).expect("valid sphere");
    let h = surface.h();
    let center = Vec3::new(0.0, 0.6, 0.8);
    let points: Vec<Vec3> = (0..256)
        .map(|k| {
            let t = f64::from(k) / 256.0;
            center + Vec3::new(t.cos(), t.sin(), 0.3 * t) * (1.4 * h * t)
        })
        .collect();
    let mut group = c.benchmark_group("patch");
    group.throughput(Throughput::Elements(points.len() as u64));
    let mut p = surface.patch(center, 1.5 * h);
    group.bench_function("implicit", |b| {
        b.iter(|| {
            points
                .iter()
                .map(|x| p.implicit(*x).map_or(0.0, |v| v.g))
                .sum::<f64>()
        });
    });
    group.bench_function("gradient", |b| {
        b.iter(|| {
            points
                .iter()
                .map(|x| p.gradient(*x).map_or(0.0, |v| v.g))
                .sum::<f64>()
        });
    });
    group.bench_function("sample", |b| {
        b.iter(|| {
            points
                .iter()
                .map(|x| p.sample(*x).map_or(0.0, |s| s.hessian.x_axis.x))
                .sum::<f64>()
        });
    });
    group.bench_function("query", |b| {
        b.iter(|| {
            p.recenter(black_box(center));
        });
    });
    group.finish();
}

/// The Gaussian weights' exp: libm's `f64::exp` against the vectorisable
/// [`mlsslice::core::exp_weight`] (and its batched [`mlsslice::core::exp_weights`]), over 1024 arguments in [−9, 0] (the default cutoff).
fn exp(c: &mut Criterion) {
    let args: Vec<f64> = (0..1024).map(|i| -9.0 * f64::from(i) / 1023.0).collect();
    let mut out = vec![0.0; args.len()];
    let mut group = c.benchmark_group("exp");
    group.throughput(Throughput::Elements(args.len() as u64));
    group.bench_function("libm", |b| {
        b.iter(|| {
            for (o, a) in out.iter_mut().zip(black_box(&args)) {
                *o = a.exp();
            }
            out[7]
        });
    });
    group.bench_function("exp_weight", |b| {
        b.iter(|| {
            for (o, a) in out.iter_mut().zip(black_box(&args)) {
                *o = mlsslice::core::exp_weight(*a);
            }
            out[7]
        });
    });
    // The same values, eight at a time through the polynomial (issue 24).
    group.bench_function("exp_weights", |b| {
        b.iter(|| {
            out.copy_from_slice(black_box(&args));
            mlsslice::core::exp_weights(&mut out);
            out[7]
        });
    });
    group.finish();
}

/// The robust curvature as the planning samples use it: the quadric fit at points whose
/// normal is known (no exact sample first), and the whole curvature field over the
/// random 20 000-point sphere (h = 0.1), with the normals given and estimated.
fn quadric(c: &mut Criterion) {
    let cloud = synth::sphere(20_000, 1.0, Sampling::Random(42));
    let surface =
        MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.1)).expect("valid sphere");
    let on_surface: Vec<(Vec3, Vec3)> = queries(&surface, 256)
        .iter()
        .filter_map(|q| surface.project(*q).ok().map(|p| (p.point, p.normal)))
        .collect();
    let mut group = c.benchmark_group("quadric");
    group.throughput(Throughput::Elements(on_surface.len() as u64));
    for estimator in [
        CurvatureEstimator::DEFAULT,
        CurvatureEstimator::DEFAULT_POSITIONS_ONLY,
    ] {
        group.bench_function(BenchmarkId::new("with_normal", estimator.name()), |b| {
            b.iter(|| {
                on_surface
                    .iter()
                    .map(|(p, n)| {
                        surface
                            .curvature_with_normal(*p, *n, estimator)
                            .map_or(0.0, |c| c.shape.x_axis.x)
                    })
                    .sum::<f64>()
            });
        });
    }
    group.finish();
    let points: Vec<Vec3> = surface.positions().to_vec();
    let normals: Vec<Vec3> = surface.point_normals().to_vec();
    let mut group = c.benchmark_group("curvature_field");
    group.sample_size(10);
    group.throughput(Throughput::Elements(points.len() as u64));
    group.bench_function("for_surface_with_normals", |b| {
        b.iter(|| {
            CurvatureField::for_surface_with_normals(&surface, &points, &normals)
                .map_or(0, |f| f.len())
        });
    });
    group.bench_function("for_surface", |b| {
        b.iter(|| CurvatureField::for_surface(&surface, &points).map_or(0, |f| f.len()));
    });
    group.finish();
}

/// The noise estimate that sets the default h (`Scale::FromNoise`): the leave-one-out
/// distance at 2 spacings over 4 000 points of the random 20 000-point sphere (one neighbour
/// query and one APSS value + gradient per point, in per-thread scratch buffers).
fn bandwidth(c: &mut Criterion) {
    let cloud = synth::sphere(20_000, 1.0, Sampling::Random(7));
    let surface =
        MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.05)).expect("valid sphere");
    let mut group = c.benchmark_group("bandwidth");
    group.sample_size(10);
    group.throughput(Throughput::Elements(4000));
    group.bench_function("noise_estimate", |b| {
        b.iter(|| black_box(&surface).noise_estimate());
    });
    group.finish();
}

/// The march's data-edge test at every station ([`MlsSurface::data_coverage`]): the nearest
/// input point, its local spacing (its 17 nearest, kept per point after the first time:
/// issue 24) and the points of the tangent disc. 256 surface points along an arc, each
/// nearest to a point asked about before (as a contour's stations are, traced again by
/// the restack's trial layers).
fn data_coverage(c: &mut Criterion) {
    let cloud = synth::sphere(20_000, 1.0, Sampling::QuasiUniform);
    let surface =
        MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.082)).expect("valid sphere");
    let points: Vec<Vec3> = (0..256)
        .map(|k| {
            let t = 0.4 * f64::from(k) / 256.0;
            Vec3::new(t.sin(), 0.0, t.cos())
        })
        .collect();
    let edge = DataEdge::DEFAULT;
    let mut group = c.benchmark_group("data_coverage");
    group.throughput(Throughput::Elements(points.len() as u64));
    group.bench_function("sphere_20k", |b| {
        b.iter(|| {
            points
                .iter()
                .map(|p| surface.data_coverage(black_box(*p), *p, &edge).angular_gap)
                .sum::<f64>()
        });
    });
    group.finish();
}

criterion_group!(
    benches,
    tree_build,
    field,
    curvature,
    patch,
    exp,
    quadric,
    bandwidth,
    data_coverage
);
criterion_main!(benches);
