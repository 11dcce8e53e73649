//! Slicing benchmarks: the whole pipeline on the Stanford bunny, its stages one by one,
//! one layer's contour tracing on a sphere and a torus, and the slice stage of a can under
//! excess and deficient containment.
//!
//! Run: `cargo bench --bench slice` (about three to four minutes on two cores;
//! `cargo bench --bench slice -- contained` for the containment group alone). The bunny
//! is read from `MLSSLICE_BUNNY` or
//! `/work/shared/data/real/stanford_bunny/reconstruction/bun_zipper.ply`; when the file
//! is absent the bunny groups run on a synthetic can instead (a message says so).
//!
//! Parameters follow `mlsslice slice` defaults: axis +y for the bunny (+z for the can),
//! cusp 0.5 % of the height, chord half the cusp, layer limits as the CLI sets them.

#![allow(
    missing_docs,
    clippy::unwrap_used,
    clippy::print_stdout,
    reason = "a benchmark: criterion_group! generates undocumented items, setup failures \
              may panic, and the setup prints what it measured"
)]

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::{
    BenchmarkId, Criterion, SamplingMode, Throughput, criterion_group, criterion_main,
};
use mlsslice::core::synth::{self, Sampling};
use mlsslice::core::{MlsSurface, PointCloud, SurfaceOptions, Vec3, read_cloud};
use mlsslice::slicer::{
    Containment, ContourOptions, Format, LayerFrame, LayerWalls, Silent, SliceOptions,
    SliceSettings, measure_layer, seeds_near, slice, surface_samples, trace_slice,
};

const BUNNY: &str = "/work/shared/data/real/stanford_bunny/reconstruction/bun_zipper.ply";

/// Where the input cloud comes from.
enum Input {
    /// A file, read on every iteration of the whole-pipeline benchmark.
    File(PathBuf),
    /// The fallback: a synthetic can (cloned on every iteration instead of read).
    Synthetic(PointCloud),
}

impl Input {
    fn find() -> (Self, Vec3) {
        let path =
            std::env::var_os("MLSSLICE_BUNNY").map_or_else(|| PathBuf::from(BUNNY), PathBuf::from);
        if path.is_file() {
            (Self::File(path), Vec3::Y)
        } else {
            println!(
                "slice bench: {} is absent; the bunny groups run on a synthetic can (36k points) instead",
                path.display()
            );
            let can = synth::RevolvedShape::can().sample(36_000, Sampling::QuasiUniform);
            (Self::Synthetic(can), Vec3::Z)
        }
    }

    fn load(&self) -> PointCloud {
        match self {
            Self::File(path) => read_cloud(Path::new(path)).unwrap(),
            Self::Synthetic(cloud) => cloud.clone(),
        }
    }
}

/// The CLI's default slicing options for a surface along `axis` (the library's
/// [`SliceSettings`] defaults: cusp 0.5% of the height, chord half the cusp, layer limits
/// as the CLI sets them).
fn cli_options(surface: &MlsSurface, axis: Vec3) -> SliceOptions {
    SliceSettings::default()
        .with_axis(axis)
        .resolve(surface)
        .unwrap()
}

/// read → surface → slice → JSON in memory, through the job as the binary runs it;
/// returns the JSON's length.
fn pipeline(input: &Input, axis: Vec3) -> usize {
    let sliced = mlsslice::Job::from_cloud(input.load())
        .axis(axis.to_array())
        .run()
        .unwrap();
    let mut json = Vec::new();
    sliced.write_to(&mut json, Format::Json).unwrap();
    json.len()
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

fn whole_pipeline(c: &mut Criterion) {
    let (input, axis) = Input::find();
    {
        let surface = MlsSurface::new(input.load(), &SurfaceOptions::default()).unwrap();
        let opts = cli_options(&surface, axis);
        let (result, _) = slice(&surface, &opts, &Silent).unwrap();
        println!(
            "slice bench: {} points, h = {:.4e}, {} layers, {} contours, {} contour points",
            surface.positions().len(),
            surface.h(),
            result.stats.layers,
            result.stats.contours,
            result.stats.contour_points
        );
    }
    let mut group = c.benchmark_group("pipeline_bunny");
    group.sampling_mode(SamplingMode::Flat);
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(10));
    for threads in [1usize, 2] {
        let pool = pool(threads);
        group.bench_function(BenchmarkId::new("threads", threads), |b| {
            b.iter(|| pool.install(|| pipeline(black_box(&input), axis)));
        });
    }
    group.finish();
}

fn stages(c: &mut Criterion) {
    let (input, axis) = Input::find();
    let cloud = input.load();
    let surface = MlsSurface::new(cloud.clone(), &SurfaceOptions::default()).unwrap();
    let opts = cli_options(&surface, axis);
    let cell = opts.sample_cell * surface.h();
    let mut group = c.benchmark_group("stages_bunny");
    group.sampling_mode(SamplingMode::Flat);
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(5));
    for threads in [1usize, 2] {
        let pool = pool(threads);
        group.bench_function(BenchmarkId::new("surface_new", threads), |b| {
            b.iter_batched(
                || cloud.clone(),
                |cloud| {
                    pool.install(|| MlsSurface::new(cloud, &SurfaceOptions::default()).unwrap())
                },
                criterion::BatchSize::LargeInput,
            );
        });
        group.bench_function(BenchmarkId::new("surface_samples", threads), |b| {
            b.iter(|| pool.install(|| surface_samples(&surface, axis, cell).len()));
        });
        group.bench_function(BenchmarkId::new("slice", threads), |b| {
            b.iter(|| {
                pool.install(|| {
                    slice(black_box(&surface), &opts, &Silent)
                        .unwrap()
                        .0
                        .stats
                        .contour_points
                })
            });
        });
    }
    group.finish();
}

fn one_layer(c: &mut Criterion) {
    let torus = synth::Torus {
        big_r: 1.0,
        small_r: 0.35,
    };
    // (name, cloud, plane height along z, model height along z)
    let shapes = [
        (
            "sphere",
            synth::sphere(20_000, 1.0, Sampling::QuasiUniform),
            0.3,
            2.0,
        ),
        (
            "torus",
            torus.sample(20_000, Sampling::QuasiUniform),
            0.1,
            0.7,
        ),
    ];
    let mut group = c.benchmark_group("trace_slice");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(3));
    for (name, cloud, height, model_height) in shapes {
        let surface = MlsSurface::new(cloud, &SurfaceOptions::default()).unwrap();
        let frame = LayerFrame::from_axis(Vec3::Z);
        let chord = 0.5 * 0.005 * model_height;
        let copts = ContourOptions::new(chord);
        let seeds = mlsslice::slicer::surface_seeds(&surface, frame.axis);
        let near = seeds_near(&seeds, height, copts.seed_band_for(&surface));
        let out = trace_slice(&surface, frame, height, &near, &copts);
        let points: usize = out.contours.iter().map(|c| c.points.len()).sum();
        println!(
            "trace_slice bench: {name}, 20k points, plane z = {height}, chord {chord:.2e}: \
             {} contours, {points} points, {} seeds, {} tried",
            out.contours.len(),
            near.len(),
            out.seeds_tried
        );
        group.throughput(Throughput::Elements(points as u64));
        group.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                trace_slice(black_box(&surface), frame, height, &near, &copts)
                    .contours
                    .len()
            });
        });
        // The same layer's walls measured on the surface (a layer of the cusp bound's
        // thickness around the plane), on 1 and 2 threads: a restack's or a split's single
        // layer is measured in tasks of contour points.
        let cusp = 0.005 * model_height;
        let walls = LayerWalls {
            bottom: height - 0.5 * (8.0 * cusp).sqrt(),
            top: height + 0.5 * (8.0 * cusp).sqrt(),
            slice_height: height,
        };
        for threads in [1, 2] {
            let pool = pool(threads);
            group.bench_function(
                BenchmarkId::new(format!("measure_layer_{name}"), threads),
                |b| {
                    b.iter(|| {
                        pool.install(|| {
                            measure_layer(black_box(&surface), frame, walls, &out.contours, cusp)
                                .points
                        })
                    });
                },
            );
        }
    }
    group.finish();
}

/// The slice stage under excess and deficient containment (a synthetic can of 5 000
/// points: its rims are where the outlines take extra sections, the restack stacks again
/// and, under deficient, the flat caps' end sections are traced again): each trial layer
/// traces its sections in parallel, shares their traces with its neighbours, and moves its
/// outline's vertices onto the bounding section with one neighbour query per vertex.
fn contained(c: &mut Criterion) {
    let cloud = synth::RevolvedShape::can().sample(5_000, Sampling::QuasiUniform);
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default()).unwrap();
    let mut group = c.benchmark_group("contained_can");
    group.sampling_mode(SamplingMode::Flat);
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(5));
    for (name, containment) in [
        ("excess", Containment::Excess),
        ("deficient", Containment::Deficient),
    ] {
        let opts = SliceSettings::default()
            .with_axis(Vec3::Z)
            .with_containment(containment)
            .resolve(&surface)
            .unwrap();
        for threads in [1usize, 2] {
            let pool = pool(threads);
            group.bench_function(BenchmarkId::new(name, threads), |b| {
                b.iter(|| {
                    pool.install(|| {
                        slice(black_box(&surface), &opts, &Silent)
                            .unwrap()
                            .0
                            .layers
                            .len()
                    })
                });
            });
        }
    }
    group.finish();
}

criterion_group!(benches, whole_pipeline, stages, one_layer, contained);
criterion_main!(benches);
