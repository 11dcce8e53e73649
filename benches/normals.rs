//! Normal estimation + MST orientation (`compute_normals`) on 100k and 1M sphere points.
//!
//! `cargo bench --bench normals` (about two minutes on two cores).

#![allow(missing_docs, reason = "criterion_group! generates an undocumented fn")]

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use mlsslice::core::{SpatialIndex, compute_normals, density_spacing, synth};

fn normals(c: &mut Criterion) {
    let mut group = c.benchmark_group("compute_normals");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(20));
    for n in [100_000usize, 1_000_000] {
        let cloud = synth::sphere(n, 1.0, synth::Sampling::Random(1));
        let Ok(index) = SpatialIndex::new(&cloud.positions) else {
            return;
        };
        let h = 4.0 * density_spacing(&index, &cloud.positions, 16, 4096);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| compute_normals(black_box(&cloud.positions), &index, h, 16));
        });
    }
    group.finish();
}

criterion_group!(benches, normals);
criterion_main!(benches);
