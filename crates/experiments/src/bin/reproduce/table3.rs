//! Table 3: every shape of the seed (and the torus) sliced adaptively with containment
//! excess, against the uniform stack of the same cusp, with front views. The same runs
//! give Fig. 12 (the wine glass, [`crate::fig12`]).

use std::time::Instant;

use anyhow::Context as _;
use mls_core::synth::{self, RevolvedShape, Sampling, Torus};
use mls_core::{MlsSurface, PointCloud, Real, SurfaceOptions, Vec3};
use mls_slicer::{
    Containment, LayerPlan, Silent, SliceResult, SliceSettings, SurfaceSample, slice,
    surface_samples, uniform_for_bound,
};
use mlsslice_experiments::bunny_path;
use plotters::prelude::*;

use crate::page::{Page, fmt};
use crate::plot::{Area, FONT, GREEN, bbox2, canvas, equal_ranges};
use crate::stats::min_max;
use crate::{CMD, fig12};

/// One row of Table 3: a shape's cloud and the parameters it is sliced with.
pub(crate) struct Case {
    /// The row's name.
    pub(crate) name: &'static str,
    /// The input; `None` where the data is absent (the bunny), and the row is skipped.
    pub(crate) cloud: Option<PointCloud>,
    /// The input, in words.
    pub(crate) describe: String,
    /// The build axis.
    pub(crate) axis: Vec3,
    /// The cusp bound δ.
    pub(crate) cusp: Real,
    /// The support radius, or `None` for the automatic one.
    pub(crate) h: Option<Real>,
    /// Whether the normals are re-estimated (PCA + MST).
    pub(crate) pca: bool,
    /// The seed's layer count for this shape.
    pub(crate) seed_layers: Option<usize>,
    /// The seed's δ / h, in words.
    pub(crate) seed_params: &'static str,
}

/// A [`Case`] sliced: the surface, the stack and its plan, the planner's samples, and the
/// uniform stack of the same cusp.
pub(crate) struct CaseRun {
    /// The MLS surface of the case's cloud.
    pub(crate) surface: MlsSurface,
    /// The adaptive stack.
    pub(crate) result: SliceResult,
    /// Its plan, with the per-layer diagnostics.
    pub(crate) plan: LayerPlan,
    /// The planner's samples, (surface point, sample).
    pub(crate) samples: Vec<(Vec3, SurfaceSample)>,
    /// Wall-clock seconds of building the surface and slicing it.
    pub(crate) seconds: Real,
    /// The fewest uniform layers found whose measured cusp meets the bound (bisection).
    pub(crate) uniform: usize,
    /// That uniform stack's cusp.
    pub(crate) uniform_cusp: Real,
    /// The model's height along the axis.
    pub(crate) height: Real,
}

/// Slices one case as the CLI would with containment excess, and bisects the uniform stack
/// of the same measured cusp.
fn run_case(case: &Case) -> anyhow::Result<CaseRun> {
    let t = Instant::now();
    let mut opts = SurfaceOptions::default().with_recompute_normals(case.pca);
    if let Some(h) = case.h {
        opts = opts.with_h(h);
    }
    let surface = MlsSurface::new(case.cloud.clone().context("the case has no cloud")?, &opts)?;
    let axis = case.axis;
    let (lo, hi) = surface
        .positions()
        .iter()
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.dot(axis)), hi.max(p.dot(axis)))
        });
    let height = hi - lo;
    let sopts = SliceSettings::default()
        .with_axis(axis)
        .with_cusp(case.cusp)
        .with_containment(Containment::Excess)
        .resolve(&surface)?;
    let (result, lp) = slice(&surface, &sopts, &Silent)?;
    let seconds = t.elapsed().as_secs_f64();
    // The planner's samples, as the pipeline makes them, for the diagnostics.
    let samples = surface_samples(&surface, axis, sopts.sample_cell * surface.h());
    // The thickest uniform stack whose cusp, measured on the surface as the adaptive
    // layers' is, meets the same bound.
    let stack = uniform_for_bound(&surface, &sopts, &result.layers, &Silent)?
        .context("no uniform stack up to 65 536 layers meets the bound")?;
    Ok(CaseRun {
        uniform_cusp: stack.measured_cusp,
        uniform: stack.layers,
        surface,
        result,
        plan: lp,
        samples,
        seconds,
        height,
    })
}

pub(crate) fn run(page: &mut Page) -> anyhow::Result<()> {
    const GLASS_N: usize = 150_000;
    let bunny = bunny_path().map(|p| mls_core::read_cloud(&p)).transpose()?;
    let bunny_h = bunny.as_ref().map_or(1.0, |c| {
        let (lo, hi) = c
            .positions
            .iter()
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.y), hi.max(p.y))
            });
        hi - lo
    });
    let noisy = |shape: RevolvedShape, n: usize, sigma: Real, sampling: Sampling| {
        let mut c = shape.sample(n, sampling);
        synth::add_normal_noise(&mut c, sigma, 7);
        c
    };
    let cases = [
        Case {
            name: "can",
            cloud: Some(noisy(
                RevolvedShape::can(),
                5000,
                0.01,
                Sampling::Random(11),
            )),
            describe: "5000 i.i.d. points, σ = 0.01, PCA normals (seed's Table 1)".into(),
            axis: Vec3::Z,
            cusp: 0.02,
            h: Some(0.12),
            pca: true,
            seed_layers: Some(61),
            seed_params: "0.02 / 0.12",
        },
        Case {
            name: "wine glass",
            cloud: Some(RevolvedShape::wine_glass().sample(GLASS_N, Sampling::QuasiUniform)),
            describe: format!("{GLASS_N} quasi-uniform points, no noise, exact normals"),
            axis: Vec3::Z,
            cusp: 0.01,
            h: None,
            pca: false,
            seed_layers: Some(87),
            seed_params: "0.01 / 0.02",
        },
        Case {
            name: "wine glass, seed's h",
            cloud: Some(RevolvedShape::wine_glass().sample(GLASS_N, Sampling::QuasiUniform)),
            describe: format!("{GLASS_N} quasi-uniform points, no noise, exact normals"),
            axis: Vec3::Z,
            cusp: 0.01,
            h: Some(0.02),
            pca: false,
            seed_layers: Some(87),
            seed_params: "0.01 / 0.02",
        },
        Case {
            name: "reducer",
            cloud: Some(noisy(
                RevolvedShape::reducer(),
                45_326,
                0.002,
                Sampling::Random(11),
            )),
            describe: "45 326 i.i.d. points, σ = 0.002, exact normals (seed's Table 1); h = \
                       0.06, not the seed's 0.035, which is below this cloud's spacing (0.044)"
                .into(),
            axis: Vec3::Z,
            cusp: 0.03,
            h: Some(0.06),
            pca: false,
            seed_layers: Some(98),
            seed_params: "0.03 / 0.035",
        },
        Case {
            name: "reducer, seed's h",
            cloud: Some(noisy(
                RevolvedShape::reducer(),
                200_000,
                0.002,
                Sampling::Random(11),
            )),
            describe: "200 000 i.i.d. points, σ = 0.002, exact normals".into(),
            axis: Vec3::Z,
            cusp: 0.03,
            h: Some(0.035),
            pca: false,
            seed_layers: Some(98),
            seed_params: "0.03 / 0.035",
        },
        Case {
            name: "bunny (m)",
            cloud: bunny,
            describe: "bun_zipper.ply, 35 947 points, PCA normals, axis y; cusp and h = the \
                       seed's rabbit values scaled by height (0.02 and 0.06 in at 2.8 in)"
                .into(),
            axis: Vec3::Y,
            cusp: 0.02 / 2.8 * bunny_h,
            h: Some(0.06 / 2.8 * bunny_h),
            pca: false,
            seed_layers: Some(130),
            seed_params: "0.02 / 0.06 (in)",
        },
        Case {
            name: "torus (ours)",
            cloud: Some(
                Torus {
                    big_r: 1.0,
                    small_r: 0.35,
                }
                .sample(20_000, Sampling::QuasiUniform),
            ),
            describe: "R = 1, r = 0.35, 20 000 quasi-uniform points, exact normals".into(),
            axis: Vec3::Z,
            cusp: 0.01,
            h: None,
            pca: false,
            seed_layers: None,
            seed_params: "–",
        },
    ];
    let mut runs: Vec<(usize, CaseRun)> = Vec::new();
    for (i, case) in cases.iter().enumerate() {
        if case.cloud.is_none() {
            continue;
        }
        let t = Instant::now();
        let run = run_case(case)?;
        eprintln!(
            "[reproduce] {}: {} layers in {:.1} s",
            case.name,
            run.result.layers.len(),
            t.elapsed().as_secs_f64()
        );
        runs.push((i, run));
    }

    // Fig. 12: the wine glass (automatic h).
    page.p("## Fig. 12: the wine glass sliced adaptively");
    if let Some((_, run)) = runs.iter().find(|(i, _)| cases[*i].name == "wine glass") {
        fig12::run(page, run, &cases[1])?;
    }

    // Table 3.
    page.p("## Table 3: every shape, adaptive against uniform");
    page.p(
        "Each row: `slice` with containment **excess** (the seed's), cusp δ, chord δs = δ/2, \
         layer limits [δ/4, min(25δ, H/8)] (the CLI's defaults), the given h. *Uniform for \
         the same cusp*: the thickest uniform stack whose cusp, measured on the MLS surface \
         as every adaptive layer's is (`mls_slicer::uniform_for_bound`: uniform slices over \
         the adaptive stack's range, from its count up along the measured cusp, then \
         bisected), meets the same bound δ (to 10⁻³ δ); its measured cusp in brackets. Until \
         this version the column compared both stacks in the planner's model \
         (`LayerPlan::max_cusp`, each sample's osculating circle), which the measurement can \
         put well off. The measured cusp is not strictly monotone in N, so this is the \
         bisection's answer, not a proven minimum. *Seconds*: building the MLS surface \
         (normals included) and slicing it, wall clock on 2 cores.",
    );
    let mut rows = vec![
        "| shape | input | cusp δ | h | adaptive layers | achieved cusp (measured) | open contours | uniform layers, same cusp | ratio | seconds | seed: δ / h | seed: layers |".to_string(),
        "|---|---|---|---|---|---|---|---|---|---|---|---|".to_string(),
    ];
    for (i, run) in &runs {
        let c = &cases[*i];
        rows.push(format!(
            "| {} | {} | {} | {}{} | {} | {} | {} of {} | {} (cusp {}) | {:.1}× | {:.2} | {} | {} |",
            c.name,
            c.describe,
            fmt(c.cusp),
            fmt(run.surface.h()),
            if c.h.is_none() { " (auto)" } else { "" },
            run.result.layers.len(),
            fmt(measured_cusp(run)),
            run.result.stats.open_contours,
            run.result.stats.contours,
            run.uniform,
            fmt(run.uniform_cusp),
            run.uniform as Real / run.result.layers.len() as Real,
            run.seconds,
            c.seed_params,
            c.seed_layers.map_or("–".to_string(), |n| n.to_string()),
        ));
    }
    if runs.iter().all(|(i, _)| cases[*i].name != "bunny (m)") {
        rows.push("| bunny | _skipped: bun_zipper.ply absent_ | | | | | | | | | | |".into());
    }
    page.p(rows.join("\n"));

    // Pictures: front views with slicing planes for every shape.
    let (fpath, rel) = page.fig("table3-front-views.svg");
    let footer = format!(
        "{CMD} — front views (points within a thin slab through the axis, projected on the \
         plane of the axis) with the adaptive layer boundaries; parameters as in Table 3."
    );
    let root = SVGBackend::new(&fpath, (1500, 1100)).into_drawing_area();
    let main = canvas(&root, &footer)?;
    let shown: Vec<&(usize, CaseRun)> = runs
        .iter()
        .filter(|(i, _)| cases[*i].name != "wine glass, seed's h")
        .collect();
    let panels = main.split_evenly((2, shown.len().div_ceil(2).max(1)));
    for ((i, run), area) in shown.iter().zip(panels.iter()) {
        let c = &cases[*i];
        front_view(
            area,
            &format!("{}: {} layers", c.name, run.result.layers.len()),
            run,
            c.axis,
        )?;
    }
    root.present()?;
    page.image("Table 3: front views with slicing planes", &rel);
    let layers_of = |name: &str| {
        runs.iter()
            .find(|(i, _)| cases[*i].name == name)
            .map_or("–".to_string(), |(_, r)| {
                r.result.layers.len().to_string()
            })
    };
    let open_of = |name: &str| {
        runs.iter()
            .find(|(i, _)| cases[*i].name == name)
            .map_or("–".to_string(), |(_, r)| {
                format!(
                    "{} of {}",
                    r.result.stats.open_contours, r.result.stats.contours
                )
            })
    };
    let h_of = |name: &str| {
        runs.iter()
            .find(|(i, _)| cases[*i].name == name)
            .map_or("–".to_string(), |(_, r)| format!("{:.4}", r.surface.h()))
    };
    page.p(format!(
        "**Against the seed.** Our layer counts are {} (can), {} / {} (wine glass, automatic \
         h / the seed's h), {} / {} (reducer), {} (bunny) against the seed's 61, 87, 98 and \
         130. They are not comparable one to one. The seed's counts come from its own \
         planner (its four printed thickness formulas, two of which do not follow from the \
         geometry: [cusp.md](cusp.md)), layer limits it does not state, and its own data \
         (noisy random samples; the rabbit a 67 038-point Cyberware scan, ours Stanford's \
         35 947-point `bun_zipper`). Ours bound the cusp measured on the MLS surface for every \
         layer (the achieved-cusp column, the walls' largest distance from the surface, is \
         at most δ up to its tolerance of 10⁻³ δ) and cap a layer at min(25δ, H/8). \
         That cap matters for the can: its straight wall has no cusp at all, so the 1.6 of \
         wall between the fillets takes layers of H/8 = 0.25, and the layers go to the \
         fillets and caps; the seed's 61 layers for a 2-inch can (0.033 on average) mean a \
         much smaller cap or thickness limited by the noisy curvature. Wine glass: with the \
         seed's 35 109 points our implementation does not keep the 0.05 walls apart \
         (open contours at 30 000 points, accuracy.md (b)), so we sample 150 000 points \
         (automatic h {}). Reducer: the seed's h = 0.035 is below the spacing of 45 326 points \
         on our two-sheet (0.1 thick) reducer, and the MLS breaks up (most contours open, \
         measured in a trial run); it needs about 200 000 points, so the table has h = 0.06 at the \
         seed's count and h = 0.035 at 200 000; at the seed's count even h = 0.06 (1.4 × \
         spacing) leaves {} contours open (gaps of the random sampling), and its rougher \
         surface costs layers ({} against {}). Bunny: with the seed's h scaled to the \
         bunny's height (2.6 × spacing) the ears, thinner than the kernel, leave open \
         contours. The uniform column is the seed's claim that adaptive slicing needs fewer \
         layers for the same surface quality: uniform stacks need more, most where flat faces \
         (caps, the glass's foot and bowl bottom, the torus's top and bottom) force thin \
         layers everywhere; the bunny, with no large flat face and curvature everywhere, \
         gains least.",
        layers_of("can"),
        layers_of("wine glass"),
        layers_of("wine glass, seed's h"),
        layers_of("reducer"),
        layers_of("reducer, seed's h"),
        layers_of("bunny (m)"),
        h_of("wine glass"),
        open_of("reducer"),
        layers_of("reducer"),
        layers_of("reducer, seed's h"),
    ));
    Ok(())
}

/// Points within a thin slab through the axis, projected on the plane of the axis and the
/// first in-plane direction, with horizontal lines at the layer boundaries spanning the
/// layer's contours.
pub(crate) fn front_view(
    area: &Area<'_>,
    title: &str,
    run: &CaseRun,
    axis: Vec3,
) -> anyhow::Result<()> {
    // Horizontal direction of the picture: x for the z axis, x for the y axis too.
    let side = Vec3::X;
    let depth = axis.cross(side).normalize();
    let slab = 0.6 * run.surface.spacing().max(0.004 * run.height);
    let pts: Vec<(Real, Real)> = run
        .surface
        .positions()
        .iter()
        .filter(|p| p.dot(depth).abs() <= slab)
        .map(|p| (p.dot(side), p.dot(axis)))
        .collect();
    let bb = bbox2(pts.iter().copied());
    let (w, h) = area.dim_in_pixel();
    let (xr, yr) = equal_ranges(bb.0, bb.1, w - 70, h - 80, 0.08);
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 14))
        .margin(8)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x")
        .y_desc(if axis == Vec3::Y {
            "y (build axis)"
        } else {
            "z (build axis)"
        })
        .x_labels(5)
        .y_labels(8)
        .draw()?;
    chart.draw_series(
        pts.iter()
            .map(|p| Circle::new(*p, 1, GREEN.mix(0.7).filled())),
    )?;
    for l in &run.result.layers {
        let xs: Vec<Real> = l
            .contours
            .iter()
            .flat_map(|c| c.points.iter().map(|p| p.dot(side)))
            .collect();
        let (x0, x1) = if xs.is_empty() {
            (bb.0.0, bb.0.1)
        } else {
            min_max(&xs)
        };
        for y in [l.bottom, l.top] {
            chart.draw_series(LineSeries::new(
                [(x0, y), (x1, y)],
                BLACK.mix(0.8).stroke_width(1),
            ))?;
        }
    }
    Ok(())
}

/// The largest cusp of the run's layers measured on the MLS surface (the slicer's own
/// measurement, [`mls_slicer::SliceStats::measured`]); NaN where none was measured.
pub(crate) fn measured_cusp(run: &CaseRun) -> Real {
    run.result.stats.measured.map_or(Real::NAN, |m| m.cusp)
}
