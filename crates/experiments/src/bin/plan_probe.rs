//! One shape of docs/plans.md, layer by layer: each layer's thickness, measured cusp and
//! wrong side (shares of δ), and where the MLS surface's fewest stack stands at its top —
//! to see where a stack loses layers against the fewest (slivers, split halves, slack).
//!
//! Run: `PROBE=cup:deficient cargo run --release -p mlsslice-experiments --bin plan_probe`
//! (shapes `cup`, `tori`, `bottle`, `can`; containments `mid`, `excess`, `deficient`).
//! `NO_FEWEST=1` skips the fewest stack (slow), `RESTACK_OFF=1` shows the planner's own
//! stack, `PLAN=1` prints the returned plan's layers with their model cusp first.
use std::time::Instant;

use mls_core::synth::Sampling;
use mls_core::{MlsSurface, PointCloud, Real, SurfaceOptions};
use mls_slicer::{Containment, Silent, SliceSettings, slice};
use mlsslice_experiments::{bottle, cup, mls_envelope_greedy_layers, two_tori};

fn main() -> anyhow::Result<()> {
    let probe = std::env::var("PROBE").unwrap_or_else(|_| "cup:deficient".into());
    let (name, mode) = probe.split_once(':').unwrap_or((&probe, "mid"));
    let (shape, points) = match name {
        "cup" => (cup()?, 100_000),
        "tori" => (two_tori()?, 60_000),
        "bottle" => (bottle()?, 60_000),
        _ => (mls_core::synth::RevolvedShape::can(), 30_000),
    };
    let containment = match mode {
        "excess" => Containment::Excess,
        "deficient" => Containment::Deficient,
        _ => Containment::Mid,
    };
    let cloud: PointCloud = shape.sample(points, Sampling::QuasiUniform);
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default())?;
    let (_, lo, hi) = shape.extent();
    let cusp = 0.003 * (hi - lo);
    let opts = SliceSettings::default()
        .with_cusp(cusp)
        .with_containment(containment)
        .resolve(&surface)?;
    let mut opts = opts;
    if std::env::var("RESTACK_OFF").is_ok() {
        opts.restack = mls_slicer::Restack::Off;
    }
    let t0 = Instant::now();
    let (result, lp) = slice(&surface, &opts, &Silent)?;
    if std::env::var("PLAN").is_ok() {
        for (l, d) in lp.layers.iter().zip(&lp.diagnostics) {
            println!(
                "plan {:9.5} {:9.5} t={:.5} model={:.4}",
                l.bottom,
                l.top,
                l.top - l.bottom,
                d.cusp() / cusp
            );
        }
    }
    let secs = t0.elapsed().as_secs_f64();
    let (Some(first), Some(last)) = (result.layers.first(), result.layers.last()) else {
        anyhow::bail!("no layers");
    };
    let fewest = if std::env::var("NO_FEWEST").is_ok() {
        Vec::new()
    } else {
        mls_envelope_greedy_layers(&surface, (first.bottom, last.top), &opts.plan)
    };
    println!(
        "{name} {mode}: {} layers ({:.1} s, restacked {}, splits {}), fewest MLS {}",
        result.layers.len(),
        secs,
        result.stats.restacked,
        result.stats.splits,
        fewest.len()
    );
    let fewest_at = |z: Real| {
        fewest
            .iter()
            .position(|l| l.top > z)
            .map_or(fewest.len() as Real, |i| {
                let l = &fewest[i];
                i as Real + (z - l.bottom) / (l.top - l.bottom)
            })
    };
    for (i, l) in result.layers.iter().enumerate() {
        let m = l.measured.map_or(Real::NAN, |m| m.cusp / cusp);
        let w = l
            .measured
            .map_or(Real::NAN, |m| m.wrong_side(containment) / cusp);
        println!(
            "{i:4} {:9.5} {:9.5} t={:.5} cusp={m:.4} wrong={w:.4} fewest_at_top={:.2}",
            l.bottom,
            l.top,
            l.top - l.bottom,
            fewest_at(l.top)
        );
    }
    Ok(())
}
