//! MLS upsampling, for scaling benchmarks: reads a cloud, builds its MLS surface, makes
//! `k` jittered copies of every point (uniform in the ball of radius h/3), projects them
//! onto the surface with [`MlsSurface::project`] and writes the input points plus the
//! projected copies, with normals, as binary PLY. Copies whose projection fails are
//! dropped (the count is printed).
//!
//! Run: `cargo run --release -p mlsslice-experiments --bin upsample -- IN.ply OUT.ply K
//! [SEED]`

use std::path::Path;
use std::process::ExitCode;

use anyhow::Context as _;

use mls_core::{MlsSurface, PlyEncoding, PointCloud, SurfaceOptions, Vec3};
use rayon::prelude::*;

/// SplitMix64: a small deterministic generator, one stream per input point.
struct SplitMix(u64);

impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [-1, 1).
    fn symmetric(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// Uniform in the unit ball (rejection).
    fn in_ball(&mut self) -> Vec3 {
        loop {
            let v = Vec3::new(self.symmetric(), self.symmetric(), self.symmetric());
            if v.length_squared() <= 1.0 {
                return v;
            }
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let [_, input, output, k, rest @ ..] = args.as_slice() else {
        eprintln!("usage: upsample IN OUT.ply K [SEED]");
        return ExitCode::FAILURE;
    };
    match upsample(input, output, k, rest.first()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("upsample: {err:#}");
            ExitCode::FAILURE
        }
    }
}

fn upsample(input: &str, output: &str, k: &str, seed: Option<&String>) -> anyhow::Result<()> {
    let k: usize = k.parse().with_context(|| format!("K = {k:?}"))?;
    let seed: u64 = seed.map_or(Ok(1), |s| {
        s.parse().with_context(|| format!("SEED = {s:?}"))
    })?;
    let cloud =
        mls_core::read_cloud(Path::new(input)).with_context(|| format!("reading {input:?}"))?;
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default())?;
    let radius = surface.h() / 3.0;
    let copies: Vec<Option<(Vec3, Vec3)>> = surface
        .positions()
        .par_iter()
        .enumerate()
        .flat_map_iter(|(i, p)| {
            let mut rng = SplitMix(seed ^ (i as u64).wrapping_mul(0xD134_2543_DE82_EF95));
            (0..k)
                .map(|_| {
                    let q = *p + rng.in_ball() * radius;
                    surface.project(q).ok().map(|pr| (pr.point, pr.normal))
                })
                .collect::<Vec<_>>()
        })
        .collect();
    let failed = copies.iter().filter(|c| c.is_none()).count();
    let mut positions = surface.positions().to_vec();
    let mut normals = surface.point_normals().to_vec();
    for (p, n) in copies.into_iter().flatten() {
        positions.push(p);
        normals.push(n);
    }
    let n = positions.len();
    let out = PointCloud::with_normals(positions, normals)?;
    mls_core::write_ply_file(Path::new(output), &out, PlyEncoding::BinaryLittleEndian)
        .with_context(|| format!("writing {output:?}"))?;
    println!(
        "upsample: {} input points, k = {k}, h = {:.4e}: wrote {n} points to {output} ({failed} projections failed)",
        surface.positions().len(),
        surface.h(),
    );
    Ok(())
}
