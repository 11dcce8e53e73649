//! Tight plans: layer counts against the fewest layers meeting the same cusp bound.
//!
//! Run: `cargo run --release -p mlsslice-experiments --bin plans > docs/plans.md`

use std::time::Instant;

use mls_core::synth::{RevolvedShape, Sampling};
use mls_core::{MlsSurface, PointCloud, Real, SurfaceOptions};
use mlsslice_experiments::{
    Nominal, bottle, cup, exact_greedy_layers, optimum_layers, sphere_shape, torus_shape, two_tori,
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
    println!("| shape | containment | h | layers | model optimum | exact greedy | plan cusp | nominal-section cusp | at contours | MLS dev | splits | greedy |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for case in &cases {
        let nominal = Nominal::new(case.shape.clone());
        let cloud: PointCloud = case.shape.sample(case.points, Sampling::QuasiUniform);
        let surface = MlsSurface::new(cloud, &SurfaceOptions::default())?;
        let (_, lo, hi) = case.shape.extent();
        let cusp = 0.003 * (hi - lo);
        for containment in [Containment::Mid, Containment::Excess, Containment::Deficient] {
            let opts = SliceSettings::default()
                .with_cusp(cusp)
                .with_containment(containment)
                .resolve(&surface)?;
            let (result, plan) = slice(&surface, &opts, &Silent)?;
            let model = optimum_layers(&nominal, &opts.plan, 40_000)?;
            let exact = exact_greedy_layers(&nominal, &opts.plan);
            let nominal_dev = nominal.stack_nominal(&plan.layers);
            if std::env::var("DUMP").ok().as_deref() == Some(case.name) && containment == Containment::Mid {
                let mut j = 0;
                for (i, l) in plan.layers.iter().enumerate() {
                    let d = &plan.diagnostics[i];
                    while j < exact.len() && exact[j].top <= l.bottom + 1e-9 { j += 1; }
                    let e = exact.get(j).map(|e| (e.bottom, e.top - e.bottom)).unwrap_or_default();
                    let nd = nominal.stack_nominal(std::slice::from_ref(l));
                    eprintln!("{i:3} b {:.4} d {:.4} cusp {:.3} nomcusp {:.3} lim {:?} adm {:.4} | exact b {:.4} d {:.4}", l.bottom, l.thickness(), d.cusp()/cusp, nd.cusp()/cusp, d.worst_sample, d.admissible_thickness, e.0, e.1);
                }
            }
            let (dev, own, _) = nominal.stack_at_contours(&result);
            println!(
                "| {} | {containment:?} | {:.3} | {} | {model} | {} | {:.3e} | {:.3e} | {:.3e} | {:.3e} | {} | {} |",
                case.name,
                surface.h(),
                result.layers.len(),
                exact.len(),
                plan.max_cusp / cusp,
                nominal_dev.cusp() / cusp,
                dev.cusp() / cusp,
                own / cusp,
                plan.splits,
                plan.greedy_layers,
            );
        }
    }
    println!("\n_Total run time: {:.1} s._", start.elapsed().as_secs_f64());
    Ok(())
}
