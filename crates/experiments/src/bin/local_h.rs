//! The local h's constants, measured: `cargo run --release -p mlsslice-experiments --bin
//! local_h -- [MIN MAX TOLERANCE]...` prints, for each triple (default: the defaults of
//! `Scale::Local`), the bunny's and the merged range scans' contour points against
//! `bun_zipper.ply` (median, 95th percentile, max, points off the data) and the worst
//! max/σ of the 24 Fig. 11 rows, beside the default h and `--h-factor 1.6`.
//!
//! The bunny rows run `mlsslice slice bun_zipper.ply --axis 0,1,0` through the library
//! (`slice_as_cli`); the scans `mlsslice slice range_scans/bun.conf --axis 0,1,0`.

use mls_core::{Real, Scale, SurfaceOptions, Vec3};
use mlsslice_experiments::{
    CliRun, DataCloud, Mesh, bunny_conf_path, bunny_path, contour_points, fig11_worst,
    mesh_distances, slice_as_cli,
};

fn main() -> anyhow::Result<()> {
    let args: Vec<Real> = std::env::args()
        .skip(1)
        .map(|a| a.parse::<Real>())
        .collect::<Result<_, _>>()?;
    let mut scales = Vec::new();
    if args.is_empty() {
        scales.push(("defaults".to_string(), SurfaceOptions::DEFAULT_SCALE));
        scales.push(("--h-factor 1.6".to_string(), Scale::Auto { factor: 1.6 }));
        scales.push(("--h local".to_string(), SurfaceOptions::DEFAULT_LOCAL));
    }
    for t in args.chunks(3) {
        if let &[min_factor, max_factor, tolerance] = t {
            scales.push((
                format!("local {min_factor}–{max_factor}, +{tolerance}"),
                Scale::Local {
                    min_factor,
                    max_factor,
                    tolerance,
                },
            ));
        }
    }
    let (Some(bunny), Some(conf)) = (bunny_path(), bunny_conf_path()) else {
        anyhow::bail!("the bunny data is absent");
    };
    let mesh = Mesh::read_ascii_ply(&bunny)?;
    let bunny_data = DataCloud::new(mls_core::read_cloud(&bunny)?.positions)?;
    let scans_data = DataCloud::new(mls_core::read_cloud(&conf)?.positions)?;
    println!(
        "| scale | bunny h | median | p95 | max | off | layers | scans h | median | p95 | max | off | Fig. 11 worst max/σ | below σ | seconds |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (name, scale) in scales {
        let t = std::time::Instant::now();
        let run = CliRun {
            surface: Some(SurfaceOptions::default().with_scale(scale)),
            ..CliRun::default()
        };
        let b = slice_as_cli(&bunny, Vec3::Y, &run)?;
        let db = mesh_distances(&contour_points(&b), &mesh, &bunny_data);
        let s = slice_as_cli(&conf, Vec3::Y, &run)?;
        let ds = mesh_distances(&contour_points(&s), &mesh, &scans_data);
        let (worst, below) = fig11_worst(SurfaceOptions::default().with_scale(scale))?;
        println!(
            "| {name} | {:.3} | {:.4} | {:.4} | {:.3} | {} | {} | {:.3} | {:.4} | {:.4} | {:.3} | {} | {worst:.2} | {below} | {:.1} |",
            b.params.h * 1000.0,
            db.median * 1000.0,
            db.p95 * 1000.0,
            db.max * 1000.0,
            db.off_data,
            b.layers.len(),
            s.params.h * 1000.0,
            ds.median * 1000.0,
            ds.p95 * 1000.0,
            ds.max * 1000.0,
            ds.off_data,
            t.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
