//! Curvature error of every estimator against exact curvatures: the table of
//! `docs/curvature.md`.
//!
//! Shapes: unit sphere, torus (R = 1, r = 0.35), the can of the seed (radius 1, height 2,
//! rim fillets 0.2). Quasi-uniform and i.i.d. random sampling, 5 000 / 20 000 / 100 000
//! points, Gaussian noise along the normal of 0, 0.5% and 1% of the model size. h = 4 ×
//! sqrt(area / n) (h = 0.1 on the 20 000-point sphere), or adaptive. At each evaluation
//! point (a nominal surface point, projected onto the MLS surface): the section curvature
//! of the horizontal plane and the vertical normal curvature, as relative errors
//! |k − k₀| / max(|k₀|, 1/L) with L = 1 (the sphere's and can's radius; the torus's
//! curvatures are all larger than 1/L in magnitude; L only matters where k₀ = 0, on the
//! can's wall and caps).
//!
//! Run: `scripts/curvature-doc.sh` (writes `docs/curvature.md` from this table, the slicer
//! comparison of `crates/experiments/src/bin/curvature_effect.rs` and the text in
//! `docs/curvature.head.md`), or `cargo run --release -p mlsslice-experiments --bin
//! curvature_table` alone for the tables. `-- target` prints only the random 20 000-point
//! sphere rows; `-- sweep` a parameter sweep of the estimators there; `-- recomputed` the
//! positions-only fit's width on clouds whose normals are estimated.

use std::f64::consts::TAU;
use std::time::Instant;

use mls_core::synth::{self, RevolvedShape, Sampling, Torus};
use mls_core::{CurvatureEstimator, MlsSurface, PointCloud, Real, Scale, SurfaceOptions, Vec3};
use rand::{Rng as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// A nominal surface point with its exact curvatures (`section` is `None` where the
/// horizontal plane is tangent).
#[derive(Clone, Copy)]
struct Truth {
    point: Vec3,
    section: Option<Real>,
    vertical: Real,
}

#[derive(Clone, Copy, PartialEq)]
enum Shape {
    Sphere,
    Torus,
    Can,
}

impl Shape {
    fn name(self) -> &'static str {
        match self {
            Shape::Sphere => "sphere",
            Shape::Torus => "torus",
            Shape::Can => "can",
        }
    }
    fn size(self) -> Real {
        match self {
            Shape::Sphere | Shape::Can => 2.0,
            Shape::Torus => 2.7,
        }
    }
    fn area(self) -> Real {
        match self {
            Shape::Sphere => 4.0 * std::f64::consts::PI,
            Shape::Torus => torus().area(),
            Shape::Can => RevolvedShape::can().area(),
        }
    }
    fn cloud(self, n: usize, sampling: Sampling) -> PointCloud {
        match self {
            Shape::Sphere => synth::sphere(n, 1.0, sampling),
            Shape::Torus => torus().sample(n, sampling),
            Shape::Can => RevolvedShape::can().sample(n, sampling),
        }
    }
    /// `count` evaluation points; for the can, only points at least `margin` (profile arc
    /// length) from a junction of profile segments, where the curvature jumps.
    fn truths(self, count: usize, margin: Real) -> Vec<Truth> {
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let mut out = Vec::with_capacity(count);
        match self {
            Shape::Sphere => {
                while out.len() < count {
                    let z: Real = rng.random_range(-0.6..0.6);
                    let phi: Real = rng.random_range(0.0..TAU);
                    let rho = (1.0 - z * z).sqrt();
                    out.push(Truth {
                        point: Vec3::new(rho * phi.cos(), rho * phi.sin(), z),
                        section: Some(-1.0 / rho),
                        vertical: -1.0,
                    });
                }
            }
            Shape::Torus => {
                let t = torus();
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
                        section: Some(-v.cos().signum() / rho),
                        vertical: -1.0 / t.small_r,
                    });
                }
            }
            Shape::Can => {
                let can = RevolvedShape::can();
                let mut junctions = vec![0.0];
                let mut last = 0.0;
                for seg in can.segments() {
                    last += seg.length();
                    junctions.push(last);
                }
                let total = can.profile_length();
                let mut tries = 0;
                while out.len() < count && tries < 100 * count {
                    tries += 1;
                    // Uniform by area.
                    let s = can.arc_length_at_area_fraction(rng.random_range(0.0..1.0));
                    let phi: Real = rng.random_range(0.0..TAU);
                    let near_joint = junctions
                        .iter()
                        .any(|&j| (s - j).abs() < margin && j > 0.0 && j < total);
                    let f = can.frame(s);
                    // Near the axis the caps' section is undefined; skip the centre of the
                    // caps (ρ < margin) too.
                    if near_joint || f.point.x < margin {
                        continue;
                    }
                    let (point, _) = can.point_normal(s, phi);
                    out.push(Truth {
                        point,
                        section: f.section_curvature,
                        vertical: f.meridian_curvature,
                    });
                }
            }
        }
        out
    }
}

fn torus() -> Torus {
    Torus {
        big_r: 1.0,
        small_r: 0.35,
    }
}

#[derive(Clone, Copy, Default)]
struct Stats {
    section: (Real, Real),
    vertical: (Real, Real),
    failed: usize,
    micros: Real,
}

/// Projects the truths onto the surface (in parallel); `None` where that fails.
fn project(surface: &MlsSurface, truths: &[Truth]) -> Vec<Option<(Vec3, Truth)>> {
    truths
        .par_iter()
        .map(|t| surface.project(t.point).ok().map(|p| (p.point, *t)))
        .collect()
}

fn rel(k: Real, k0: Real) -> Real {
    (k - k0).abs() / k0.abs().max(1.0)
}

fn evaluate(
    surface: &MlsSurface,
    points: &[Option<(Vec3, Truth)>],
    estimator: CurvatureEstimator,
) -> Stats {
    let start = Instant::now();
    let results: Vec<Option<(Option<Real>, Real)>> = points
        .par_iter()
        .map(|pt| {
            let (p, t) = (*pt)?;
            let c = surface.curvature_at(p, estimator).ok()?;
            let kv = c.vertical_curvature(Vec3::Z)?;
            let ks = match t.section {
                Some(k0) => Some(rel(c.section_curvature(Vec3::Z)?, k0)),
                None => None,
            };
            Some((ks, rel(kv, t.vertical)))
        })
        .collect();
    let micros = start.elapsed().as_secs_f64() * 1e6 / points.len().max(1) as Real
        * rayon::current_num_threads() as Real;
    let ok: Vec<(Option<Real>, Real)> = results.iter().flatten().copied().collect();
    let failed = results.len() - ok.len();
    let stat = |v: Vec<Real>| {
        let max = v.iter().copied().fold(0.0, Real::max);
        let rms = (v.iter().map(|e| e * e).sum::<Real>() / v.len().max(1) as Real).sqrt();
        (max, rms)
    };
    Stats {
        section: stat(ok.iter().filter_map(|e| e.0).collect()),
        vertical: stat(ok.iter().map(|e| e.1).collect()),
        failed,
        micros,
    }
}

fn pct(v: (Real, Real)) -> String {
    format!("{:.2}% | {:.2}%", v.0 * 100.0, v.1 * 100.0)
}

struct Case {
    shape: Shape,
    sampling: Sampling,
    noise: Real,
    points: usize,
    scale: Option<Real>, // adaptive factor, or None for h = 4 × sqrt(area/n)
    recompute: bool,
}

fn surface_for(case: &Case) -> mls_core::Result<MlsSurface> {
    let mut cloud = case.shape.cloud(case.points, case.sampling);
    synth::add_normal_noise(&mut cloud, case.noise * case.shape.size(), 7);
    let h = 4.0 * (case.shape.area() / case.points as Real).sqrt();
    let scale = match case.scale {
        Some(factor) => Scale::Adaptive { factor },
        None => Scale::Fixed(h),
    };
    let opts = SurfaceOptions::default()
        .with_scale(scale)
        .with_recompute_normals(case.recompute);
    MlsSurface::new(cloud, &opts)
}

fn sampling_name(s: Sampling) -> &'static str {
    match s {
        Sampling::QuasiUniform => "quasi-uniform",
        Sampling::Random(_) => "random",
    }
}

fn estimators() -> Vec<CurvatureEstimator> {
    vec![
        CurvatureEstimator::ClosedForm,
        CurvatureEstimator::DEFAULT_SMOOTHED,
        CurvatureEstimator::DEFAULT,
        // Positions only, wider: the most robust to bad (recomputed, noisy) normals.
        CurvatureEstimator::Quadric {
            scale: 2.0,
            normal_weight: 0.0,
        },
    ]
}

fn header() {
    println!(
        "| shape | sampling | noise σ | points | h | estimator | section max | section rms | vertical max | vertical rms | failed | µs/eval |"
    );
    println!("|---|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|");
}

fn rows(case: &Case, estimators: &[CurvatureEstimator], evals: usize) -> mls_core::Result<()> {
    let surface = surface_for(case)?;
    let truths = case.shape.truths(evals, 2.0 * surface.h());
    let points = project(&surface, &truths);
    let failed_projection = points.iter().filter(|p| p.is_none()).count();
    let h_label = if surface.is_adaptive() {
        format!("adaptive {:.4}", surface.h())
    } else {
        format!("{:.4}", surface.h())
    };
    for est in estimators {
        let s = evaluate(&surface, &points, *est);
        println!(
            "| {} | {}{} | {:.1}% | {} | {} | {} | {} | {} | {} | {:.0} |",
            case.shape.name(),
            sampling_name(case.sampling),
            if case.recompute {
                ", normals recomputed"
            } else {
                ""
            },
            case.noise * 100.0,
            case.points,
            h_label,
            est.name(),
            pct(s.section),
            pct(s.vertical),
            s.failed,
            s.micros
        );
    }
    if failed_projection > 0 {
        println!(
            "| | | | | | ({failed_projection} evaluation points did not project) | | | | | | |"
        );
    }
    Ok(())
}

fn main() -> mls_core::Result<()> {
    let mode = std::env::args().nth(1).unwrap_or_default();
    let target = Case {
        shape: Shape::Sphere,
        sampling: Sampling::Random(42),
        noise: 0.0,
        points: 20_000,
        scale: None,
        recompute: false,
    };
    if mode == "recomputed" {
        // The positions-only fit's width on clouds whose normals are estimated.
        header();
        let mut ests = vec![CurvatureEstimator::ClosedForm];
        for scale in [1.25, 1.5, 2.0] {
            ests.push(CurvatureEstimator::Quadric {
                scale,
                normal_weight: 0.0,
            });
        }
        ests.push(CurvatureEstimator::DEFAULT);
        for shape in [Shape::Sphere, Shape::Torus, Shape::Can] {
            for noise in [0.0, 0.005] {
                let case = Case {
                    shape,
                    noise,
                    recompute: true,
                    ..target
                };
                rows(&case, &ests, 300)?;
            }
        }
        return Ok(());
    }
    if mode == "sweep" {
        header();
        let mut ests = vec![CurvatureEstimator::ClosedForm];
        for (radius, rings) in [(1.0, 1), (1.5, 2)] {
            ests.push(CurvatureEstimator::Smoothed { radius, rings });
        }
        for scale in [1.0, 1.5, 2.0] {
            for normal_weight in [0.0, 0.3, 1.0] {
                ests.push(CurvatureEstimator::Quadric {
                    scale,
                    normal_weight,
                });
            }
        }
        rows(&target, &ests, 500)?;
        let torus_case = Case {
            shape: Shape::Torus,
            ..target
        };
        rows(&torus_case, &ests, 300)?;
        for noise in [0.005, 0.01] {
            for recompute in [false, true] {
                let case = Case {
                    noise,
                    recompute,
                    ..target
                };
                rows(&case, &ests[3..], 300)?;
            }
        }
        return Ok(());
    }
    if mode == "target" {
        header();
        rows(&target, &estimators(), 1000)?;
        return Ok(());
    }
    println!(
        "<!-- generated by `cargo run --release -p mlsslice-experiments --bin curvature_table` -->\n"
    );
    println!("### The target case: unit sphere, 20 000 i.i.d. random points, h = 0.1, |z| ≤ 0.6\n");
    header();
    rows(&target, &estimators(), 1000)?;
    println!("\n### All shapes, samplings, sizes and noise levels (exact input normals)\n");
    header();
    for shape in [Shape::Sphere, Shape::Torus, Shape::Can] {
        for sampling in [Sampling::QuasiUniform, Sampling::Random(42)] {
            for points in [5_000, 20_000, 100_000] {
                for noise in [0.0, 0.005, 0.01] {
                    let evals = if points >= 100_000 { 150 } else { 300 };
                    let case = Case {
                        shape,
                        sampling,
                        noise,
                        points,
                        scale: None,
                        recompute: false,
                    };
                    rows(&case, &estimators(), evals)?;
                }
            }
        }
    }
    println!(
        "\n### Normals recomputed from the points (as on a scan without normals), 20 000 random points\n"
    );
    header();
    for shape in [Shape::Sphere, Shape::Torus, Shape::Can] {
        for noise in [0.0, 0.005, 0.01] {
            let case = Case {
                shape,
                sampling: Sampling::Random(42),
                noise,
                points: 20_000,
                scale: None,
                recompute: true,
            };
            rows(&case, &estimators(), 300)?;
        }
    }
    println!(
        "\n### Adaptive scale (hᵢ = 4 × local spacing) against the constant h, 20 000 random points\n"
    );
    header();
    for shape in [Shape::Sphere, Shape::Torus, Shape::Can] {
        for noise in [0.0, 0.01] {
            for scale in [None, Some(4.0)] {
                let case = Case {
                    shape,
                    sampling: Sampling::Random(42),
                    noise,
                    points: 20_000,
                    scale,
                    recompute: false,
                };
                rows(&case, &estimators(), 300)?;
            }
        }
    }
    Ok(())
}
