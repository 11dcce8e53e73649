//! The process stage's cost against the slicing it follows: the Stanford bunny sliced for
//! FDM (`--units 1000 --axis 0,1,0`: 150 mm tall, layers 0.05–0.3 mm), then its toolpaths
//! (compensation, perimeters, skins, infill, travel order). Issue 11 asks the toolpath stage
//! to cost at most 20% of the slicing.
//!
//! Run: `cargo bench --bench process` (about two minutes on two cores). The bunny is read
//! from `MLSSLICE_BUNNY` or
//! `/work/shared/data/real/stanford_bunny/reconstruction/bun_zipper.ply`; without it the
//! groups run on a synthetic can of 36 000 points at `--units 50` (a message says so).
//! The two benchmarks of one group run on the same pool, one after the other: compare
//! their times (`slice` = samples + plan + contours; `toolpaths` = the process stage).

#![allow(
    missing_docs,
    clippy::unwrap_used,
    clippy::print_stdout,
    reason = "a benchmark: criterion_group! generates undocumented items, setup failures \
              may panic, and the setup prints what it measured"
)]

use std::hint::black_box;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, SamplingMode, criterion_group, criterion_main};
use mlsslice::core::synth::{self, Sampling};
use mlsslice::core::{MlsSurface, PointCloud, SurfaceOptions, Vec3, read_cloud};
use mlsslice::slicer::{ProcessKind, Silent, SliceSettings, slice, toolpaths};

const BUNNY: &str = "/work/shared/data/real/stanford_bunny/reconstruction/bun_zipper.ply";

/// The cloud, its build axis and unit size.
fn input() -> (PointCloud, Vec3, f64) {
    let path =
        std::env::var_os("MLSSLICE_BUNNY").map_or_else(|| PathBuf::from(BUNNY), PathBuf::from);
    if path.is_file() {
        (read_cloud(&path).unwrap(), Vec3::Y, 1000.0)
    } else {
        println!(
            "process bench: {} is absent; running on a synthetic can (36k points) at --units 50",
            path.display()
        );
        let can = synth::RevolvedShape::can().sample(36_000, Sampling::QuasiUniform);
        (can, Vec3::Z, 50.0)
    }
}

fn process_stage(c: &mut Criterion) {
    let (cloud, axis, units) = input();
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default()).unwrap();
    let opts = SliceSettings::default()
        .with_axis(axis)
        .with_process(ProcessKind::Fdm)
        .with_units(Some(units))
        .resolve(&surface)
        .unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let t = Instant::now();
    let (result, _) = pool.install(|| slice(&surface, &opts, &Silent)).unwrap();
    let slice_seconds = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let paths = pool
        .install(|| toolpaths(&result, &opts.process, opts.units_mm))
        .unwrap();
    let toolpath_seconds = t.elapsed().as_secs_f64();
    println!(
        "process bench: {} layers, {} islands, {:.0} mm of paths; one run: slice {slice_seconds:.3} s, toolpaths {toolpath_seconds:.3} s ({:.1}%)",
        result.layers.len(),
        paths.stats.islands,
        paths.stats.path_length,
        100.0 * toolpath_seconds / slice_seconds
    );
    let mut group = c.benchmark_group("process_bunny");
    group.sampling_mode(SamplingMode::Flat);
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(20));
    group.bench_function(BenchmarkId::new("slice", 2), |b| {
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
    group.bench_function(BenchmarkId::new("toolpaths", 2), |b| {
        b.iter(|| {
            pool.install(|| {
                toolpaths(black_box(&result), &opts.process, opts.units_mm)
                    .unwrap()
                    .layers
                    .len()
            })
        });
    });
    group.finish();
}

criterion_group!(benches, process_stage);
criterion_main!(benches);
