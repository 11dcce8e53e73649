//! The surface and h choices measured against each other: Amenta–Kil and APSS, fixed
//! multiples of the spacing and the data-driven h, on the seed's noisy cans (Fig. 11), the
//! bunny against its mesh, the merged range scans and exact shapes.
//!
//! Run: `cargo run --release -p mlsslice-experiments --bin choices > docs/choices.md`
//! (a few minutes on 2 cores). `--only can,bunny,scans,shapes` runs a subset.

use std::time::Instant;

use anyhow::Context as _;
use clap::Parser;
use mls_core::synth::{self, RevolvedShape, Sampling, Torus};
use mls_core::{MlsSurface, PointCloud, Real, Scale, SurfaceKind, SurfaceOptions, Vec3};
use mlsslice_experiments::{
    BUNNY_HOLE_BANDS, CliRun, Mesh, Nominal, bunny_conf_path, bunny_path, quantile, slice_as_cli,
    slice_z, sphere_shape,
};
use slicer_cli::SliceResult;

#[derive(Parser)]
struct Args {
    /// Benchmarks to run (comma separated): can, bunny, scans, shapes.
    #[arg(long, value_delimiter = ',', default_value = "can,bunny,scans,shapes")]
    only: Vec<String>,
    /// Surface kinds (ak, apss).
    #[arg(long, value_delimiter = ',', default_value = "ak,apss")]
    kind: Vec<String>,
    /// Multiples of the spacing for a fixed-factor automatic h.
    #[arg(long, value_delimiter = ',', default_value = "2,2.5,3,4")]
    factor: Vec<Real>,
    /// Confidences (interval half-widths) of the data-driven h (`Scale::FromData`, 2 to 6
    /// spacings); none to skip.
    #[arg(long, value_delimiter = ',', default_value = "1", num_args = 0..)]
    from_data: Vec<Real>,
    /// Reference noises of the noise-driven h (`Scale::FromNoise`, 2.5 to 4 spacings).
    #[arg(long, value_delimiter = ',', default_value = "0.1", num_args = 0..)]
    from_noise: Vec<Real>,
}

/// One choice of surface and scale.
#[derive(Clone, Copy)]
struct Choice {
    kind: SurfaceKind,
    scale: Scale,
}

impl Choice {
    fn name(&self) -> String {
        let scale = match self.scale {
            Scale::Auto { factor } => format!("{factor} × spacing"),
            Scale::Fixed(h) => format!("h = {h}"),
            Scale::Adaptive { factor } => format!("adaptive {factor} × local spacing"),
            Scale::FromData {
                min_factor,
                max_factor,
                confidence,
            } => format!("from data ({min_factor}–{max_factor} × spacing, ±{confidence})"),
            Scale::FromNoise {
                reference,
                min_factor,
                max_factor,
            } => format!("from noise (ref {reference}, {min_factor}–{max_factor} × spacing)"),
        };
        format!("{}, {scale}", self.kind.name())
    }

    fn options(&self) -> SurfaceOptions {
        SurfaceOptions::default()
            .with_kind(self.kind)
            .with_scale(self.scale)
    }
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let kinds: Vec<SurfaceKind> = args
        .kind
        .iter()
        .map(|k| match k.as_str() {
            "ak" => Ok(SurfaceKind::AmentaKil),
            "apss" => Ok(SurfaceKind::Apss),
            other => anyhow::bail!("unknown surface kind {other:?}"),
        })
        .collect::<anyhow::Result<_>>()?;
    let mut choices = Vec::new();
    for &kind in &kinds {
        for &factor in &args.factor {
            choices.push(Choice {
                kind,
                scale: Scale::Auto { factor },
            });
        }
        for &reference in &args.from_noise {
            choices.push(Choice {
                kind,
                scale: Scale::FromNoise {
                    reference,
                    min_factor: 2.5,
                    max_factor: 4.0,
                },
            });
        }
        for &confidence in &args.from_data {
            choices.push(Choice {
                kind,
                scale: Scale::FromData {
                    min_factor: 2.0,
                    max_factor: 6.0,
                    confidence,
                },
            });
        }
    }
    let run = |name: &str| args.only.iter().any(|o| o == name);
    if run("can") {
        can_table(&choices)?;
    }
    if run("bunny") {
        bunny_table(&choices)?;
    }
    if run("scans") {
        scans_table(&choices)?;
    }
    if run("shapes") {
        shapes_table(&choices)?;
    }
    Ok(())
}

/// The seed's Fig. 11 case, every row of docs/accuracy.md (a) with this choice's h.
fn can_table(choices: &[Choice]) -> anyhow::Result<()> {
    println!("## The noisy can (Fig. 11), z = 1.2\n");
    println!(
        "| choice | rows | max < σ | worst max/σ | worst row | median max/σ | median h |"
    );
    println!("|---|---|---|---|---|---|---|");
    let can = Nominal::new(RevolvedShape::can());
    for choice in choices {
        let mut ratios = Vec::new();
        let mut hs = Vec::new();
        let mut worst = (0.0, String::new());
        for recompute in [false, true] {
            for n in [2500, 5000] {
                for sampling in [Sampling::QuasiUniform, Sampling::Random(11)] {
                    for sigma in [0.01, 0.02, 0.03] {
                        let mut cloud = can.shape.sample(n, sampling);
                        synth::add_normal_noise(&mut cloud, sigma, 7);
                        let opts = choice.options().with_recompute_normals(recompute);
                        let surface = MlsSurface::new(cloud, &opts)?;
                        let out = slice_z(&surface, 1.2, 1e-3);
                        let max = out
                            .contours
                            .iter()
                            .flat_map(|c| c.points.iter())
                            .map(|p| can.distance(*p))
                            .fold(0.0, Real::max);
                        let closed = out.contours.len() == 1 && out.contours[0].closed;
                        let ratio = if closed { max / sigma } else { Real::INFINITY };
                        if ratio > worst.0 {
                            worst = (
                                ratio,
                                format!(
                                    "{n} {} {} σ {sigma}",
                                    match sampling {
                                        Sampling::QuasiUniform => "quasi",
                                        Sampling::Random(_) => "random",
                                    },
                                    if recompute { "PCA" } else { "exact" }
                                ),
                            );
                        }
                        ratios.push(ratio);
                        hs.push(surface.h());
                    }
                }
            }
        }
        let below = ratios.iter().filter(|r| **r < 1.0).count();
        ratios.sort_by(Real::total_cmp);
        hs.sort_by(Real::total_cmp);
        println!(
            "| {} | {} | {below} | {:.2} | {} | {:.2} | {:.3} |",
            choice.name(),
            ratios.len(),
            worst.0,
            worst.1,
            quantile(&ratios, 0.5),
            quantile(&hs, 0.5),
        );
    }
    println!();
    Ok(())
}

/// Distances of a result's contour points to a mesh, split by whether the layer is in or
/// near (within `margin` of) the bunny's hole bands.
struct Split {
    all: Vec<Real>,
    away: Vec<Real>,
    near: Vec<Real>,
    open: usize,
    /// Open contours in layers away from the holes.
    open_away: usize,
    contours: usize,
    layers: usize,
    /// Contour points farther than the spacing from every input point.
    off_data: usize,
}

fn split(result: &SliceResult, mesh: &Mesh, surface_points: &MlsSurface, margin: Real) -> Split {
    let mut s = Split {
        all: Vec::new(),
        away: Vec::new(),
        near: Vec::new(),
        open: result.stats.open_contours,
        open_away: 0,
        contours: result.stats.contours,
        layers: result.layers.len(),
        off_data: 0,
    };
    let spacing = surface_points.spacing();
    for l in &result.layers {
        let y = l.slice_height;
        let near = BUNNY_HOLE_BANDS
            .iter()
            .any(|&(a, b)| y >= a - margin && y <= b + margin);
        for c in &l.contours {
            if !near && !c.closed {
                s.open_away += 1;
            }
            for p in &c.points {
                let d = mesh.distance_within(*p, 0.01);
                s.all.push(d);
                if near {
                    s.near.push(d);
                } else {
                    s.away.push(d);
                }
                if surface_points.index().nearest(*p).dist2 > spacing * spacing {
                    s.off_data += 1;
                }
            }
        }
    }
    for v in [&mut s.all, &mut s.away, &mut s.near] {
        v.sort_by(Real::total_cmp);
    }
    s
}

fn mm(x: Real) -> String {
    format!("{:.3}", x * 1e3)
}

fn last(d: &[Real]) -> Real {
    d.last().copied().unwrap_or(Real::NAN)
}

fn bunny_table(choices: &[Choice]) -> anyhow::Result<()> {
    let Some(path) = bunny_path() else {
        println!("_Bunny skipped: the data is absent._\n");
        return Ok(());
    };
    let mesh = Mesh::read_ascii_ply(&path)?;
    println!("## The bunny (bun_zipper.ply, axis y) against its mesh, mm\n");
    println!(
        "Away from the holes: layers farther than 3.233 mm (the default h) from the hole bands. \
         Off data: contour points farther than one spacing from every input point.\n"
    );
    println!(
        "| choice | h | layers | contours | open (away from holes) | max | away: max | 95th | median | near holes: max | off data | seconds |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for choice in choices {
        let t = Instant::now();
        let run = CliRun {
            surface: Some(choice.options()),
            ..CliRun::default()
        };
        let result = slice_as_cli(&path, Vec3::Y, &run)?;
        let seconds = t.elapsed().as_secs_f64();
        let cloud = mls_core::read_cloud(&path)?;
        let surface = MlsSurface::new(cloud, &choice.options())?;
        let s = split(&result, &mesh, &surface, 3.233e-3);
        println!(
            "| {} | {} | {} | {} | {} ({}) | {} | {} | {} | {} | {} | {} of {} | {seconds:.1} |",
            choice.name(),
            mm(result.params.h),
            s.layers,
            s.contours,
            s.open,
            s.open_away,
            mm(last(&s.all)),
            mm(last(&s.away)),
            mm(quantile(&s.away, 0.95)),
            mm(quantile(&s.away, 0.5)),
            mm(last(&s.near)),
            s.off_data,
            s.all.len(),
        );
    }
    println!();
    Ok(())
}

fn scans_table(choices: &[Choice]) -> anyhow::Result<()> {
    let (Some(conf), Some(mesh_path)) = (bunny_conf_path(), bunny_path()) else {
        println!("_Range scans skipped: the data is absent._\n");
        return Ok(());
    };
    let mesh = Mesh::read_ascii_ply(&mesh_path)?;
    println!("## The merged range scans (bun.conf, axis y) against bun_zipper, mm\n");
    println!(
        "| choice | h | layers | contours | open | median | 95th | max | inside | signed median | seconds |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for choice in choices {
        let t = Instant::now();
        let run = CliRun {
            surface: Some(choice.options()),
            ..CliRun::default()
        };
        let result = slice_as_cli(&conf, Vec3::Y, &run).context("slicing bun.conf")?;
        let seconds = t.elapsed().as_secs_f64();
        let mut d: Vec<Real> = result
            .layers
            .iter()
            .flat_map(|l| l.contours.iter().flat_map(|c| c.points.iter()))
            .map(|p| mesh.distance_within(*p, 0.01))
            .collect();
        d.sort_by(Real::total_cmp);
        let mut signed: Vec<Real> = result
            .layers
            .iter()
            .flat_map(|l| l.contours.iter().flat_map(|c| c.points.iter()))
            .map(|p| mesh.signed_distance_within(*p, 0.01))
            .collect();
        signed.sort_by(Real::total_cmp);
        let inside = signed.iter().filter(|d| **d < 0.0).count();
        println!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {:.0}% | {} | {seconds:.1} |",
            choice.name(),
            mm(result.params.h),
            result.layers.len(),
            result.stats.contours,
            result.stats.open_contours,
            mm(quantile(&d, 0.5)),
            mm(quantile(&d, 0.95)),
            mm(last(&d)),
            100.0 * inside as Real / signed.len().max(1) as Real,
            mm(quantile(&signed, 0.5)),
        );
    }
    println!();
    Ok(())
}

/// Exact shapes: the distance of projected points to the nominal surface.
fn shapes_table(choices: &[Choice]) -> anyhow::Result<()> {
    println!("## Exact shapes: projected input points against the nominal surface\n");
    println!("| choice | shape | h | max | rms |");
    println!("|---|---|---|---|---|");
    let torus = Torus {
        big_r: 1.0,
        small_r: 0.35,
    };
    let cases: Vec<(&str, PointCloud, Box<dyn Fn(Vec3) -> Real>)> = vec![
        (
            "sphere, 20k random",
            synth::sphere(20_000, 1.0, Sampling::Random(1)),
            Box::new(|p: Vec3| (p.length() - 1.0).abs()),
        ),
        (
            "torus, 40k random",
            torus.sample(40_000, Sampling::Random(2)),
            Box::new(move |p: Vec3| {
                let rho = p.truncate().length();
                ((rho - 1.0).hypot(p.z) - 0.35).abs()
            }),
        ),
        (
            "can, 20k quasi-uniform",
            RevolvedShape::can().sample(20_000, Sampling::QuasiUniform),
            {
                let can = RevolvedShape::can();
                Box::new(move |p: Vec3| can.distance(p))
            },
        ),
        (
            "wine glass, 150k quasi-uniform",
            RevolvedShape::wine_glass().sample(150_000, Sampling::QuasiUniform),
            {
                let glass = RevolvedShape::wine_glass();
                Box::new(move |p: Vec3| glass.distance(p))
            },
        ),
    ];
    let _ = sphere_shape(1.0)?;
    for choice in choices {
        for (name, cloud, distance) in &cases {
            let surface = MlsSurface::new(cloud.clone(), &choice.options())?;
            let stride = (cloud.positions.len() / 2000).max(1);
            let d: Vec<Real> = cloud
                .positions
                .iter()
                .step_by(stride)
                .filter_map(|p| surface.project(*p).ok())
                .map(|p| distance(p.point))
                .collect();
            let max = d.iter().copied().fold(0.0, Real::max);
            let rms = (d.iter().map(|x| x * x).sum::<Real>() / d.len().max(1) as Real).sqrt();
            println!(
                "| {} | {name} | {:.4} | {max:.2e} | {rms:.2e} |",
                choice.name(),
                surface.h()
            );
        }
    }
    println!();
    Ok(())
}
