//! Tight plans: layer counts against the fewest layers meeting the same cusp bound.
//!
//! Run: `cargo run --release -p mlsslice-experiments --bin plans > docs/plans.md`

use std::time::Instant;

use mls_core::synth::{RevolvedShape, Sampling};
use mls_core::{MlsSurface, PointCloud, SurfaceOptions};
use mlsslice_experiments::{
    Nominal, bottle, cup, exact_greedy_layers, mls_greedy_layers, optimum_layers, sphere_shape, torus_shape, two_tori,
};
use slicer_cli::{Containment, Silent, SliceSettings, slice};

struct Case {
    name: &'static str,
    shape: RevolvedShape,
    points: usize,
}

fn main() -> anyhow::Result<()> {
    let start = Instant::now();
    let cases = [
        Case { name: "sphere", shape: sphere_shape(1.0)?, points: 20_000 },
        Case { name: "can", shape: RevolvedShape::can(), points: 30_000 },
        Case { name: "torus", shape: torus_shape(1.0, 0.35)?, points: 30_000 },
        Case { name: "bottle", shape: bottle()?, points: 60_000 },
        Case { name: "two tori", shape: two_tori()?, points: 60_000 },
        Case { name: "cup", shape: cup()?, points: 100_000 },
    ];
    println!("| shape | containment | h | layers | model optimum | exact greedy | plan cusp | measured cusp | viol | wrong side | cviol | nominal-section cusp | at contours | MLS dev | splits | unmeasured | contours s | measure s |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let only = std::env::var("ONLY").ok();
    for case in cases.iter().filter(|c| only.as_deref().is_none_or(|o| o.split(',').any(|x| x == c.name))) {
        let nominal = Nominal::new(case.shape.clone());
        let cloud: PointCloud = case.shape.sample(case.points, Sampling::QuasiUniform);
        let curvature = match std::env::var("CURV").as_deref() {
            Ok("closed") => mls_core::CurvatureEstimator::ClosedForm,
            Ok("smoothed") => mls_core::CurvatureEstimator::DEFAULT_SMOOTHED,
            _ => mls_core::CurvatureEstimator::Auto,
        };
        let surface = MlsSurface::new(cloud, &SurfaceOptions::default().with_curvature(curvature))?;
        let (_, lo, hi) = case.shape.extent();
        let cusp = 0.003 * (hi - lo);
        for containment in [Containment::Mid, Containment::Excess, Containment::Deficient] {
            let opts = SliceSettings::default()
                .with_cusp(cusp)
                .with_containment(containment)
                .resolve(&surface)?;
            let (result, plan) = slice(&surface, &opts, &Silent)?;
            if std::env::var_os("COST").is_some() {
                let (trace, measure) = cost(&surface, &opts, &result);
                eprintln!("cost {} {containment:?}: trace {trace:.3} s, measure {measure:.3} s, ratio {:.3}", case.name, measure / trace);
            }
            let model = optimum_layers(&nominal, &opts.plan, 40_000)?;
            let exact = exact_greedy_layers(&nominal, &opts.plan);
            let range = (result.layers[0].bottom, result.layers[result.layers.len() - 1].top);
            let mls = mls_greedy_layers(&surface, range, &opts.plan);
            let nominal_dev = nominal.stack_nominal(&plan.layers);
            if std::env::var("DUMP").ok().as_deref() == Some(case.name) && std::env::var("DUMPC").map_or(containment == Containment::Mid, |c| format!("{containment:?}") == c) {
                let mut j = 0;
                for (i, l) in plan.layers.iter().enumerate() {
                    let d = &plan.diagnostics[i];
                    let m = result.layers[i].measured.unwrap_or_default();
                    while j < exact.len() && exact[j].top <= l.bottom + 1e-9 { j += 1; }
                    let e = mls.iter().find(|e| e.top > l.bottom + 1e-9).map(|e| (e.bottom, e.top - e.bottom)).unwrap_or_default();
                    let nd = nominal.stack_nominal(std::slice::from_ref(l));
                    eprintln!("{i:3} b {:.4} d {:.4} cusp {:.3} meas {:.3} (+{:.3} -{:.3}) nomcusp {:.3} | exact b {:.4} d {:.4}", l.bottom, l.thickness(), d.cusp()/cusp, m.cusp/cusp, m.excess/cusp, m.deficit/cusp, nd.cusp()/cusp, e.0, e.1);
                }
            }
            let (dev, own, _) = nominal.stack_at_contours(&result);
            println!(
                "| {} | {containment:?} | {:.3} | {} | {model} | {} / {} | {:.4} | {:.4} | {} | {:.3} | {} | {:.3} | {:.3} | {:.3} | {} | {} | {:.3} | {:.3} |",
                case.name,
                surface.h(),
                result.layers.len(),
                exact.len(),
                mls.len(),
                plan.max_cusp / cusp,
                result.stats.measured.map_or(0.0, |m| m.cusp) / cusp,
                result.stats.cusp_violations,
                result.stats.max_wrong_side / cusp,
                result.stats.containment_violations,
                nominal_dev.cusp() / cusp,
                dev.cusp() / cusp,
                own / cusp,
                result.stats.splits,
                result.stats.measured.map_or(0, |m| m.unmeasured),
                result.stats.seconds.contours.unwrap_or(0.0),
                result.stats.seconds.measure.unwrap_or(0.0),
            );
        }
    }
    println!("\n_Total run time: {:.1} s._", start.elapsed().as_secs_f64());
    Ok(())
}

/// Seconds to trace every layer's contours and to measure them, on one thread, each layer
/// traced then measured (so both see the same load), the smaller of three runs per phase.
fn cost(surface: &MlsSurface, opts: &slicer_cli::SliceOptions, result: &slicer_cli::SliceResult) -> (f64, f64) {
    use slicer_cli::{LayerFrame, LayerWalls, measure_layer, seeds_near, surface_samples_and_field, surface_seeds, trace_slice_with};
    let frame = LayerFrame::from_axis(opts.axis);
    let (_, field) = surface_samples_and_field(surface, frame.axis, opts.sample_cell * surface.h());
    let seeds = surface_seeds(surface, frame.axis);
    let band = opts.contour.seed_band_for(surface);
    let mut best = (f64::INFINITY, f64::INFINITY);
    for _ in 0..3 {
        let (mut trace, mut measure) = (0.0, 0.0);
        for layer in &result.layers {
            let t = Instant::now();
            let near = seeds_near(&seeds, layer.slice_height, band);
            let out = trace_slice_with(surface, frame, layer.slice_height, &near, &opts.contour, field.as_ref());
            trace += t.elapsed().as_secs_f64();
            let t = Instant::now();
            let walls = LayerWalls { bottom: layer.bottom, top: layer.top, slice_height: layer.slice_height };
            let m = measure_layer(surface, frame, walls, &out.contours, opts.plan.cusp);
            measure += t.elapsed().as_secs_f64();
            std::hint::black_box(m);
        }
        best = (best.0.min(trace), best.1.min(measure));
    }
    best
}
