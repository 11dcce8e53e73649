//! The sphere's adaptive stack against the exact optimum and the nominal sphere.

use mls_core::synth::{Sampling, sphere};
use mls_core::{MlsSurface, Real, SurfaceOptions};
use slicer_cli::{Containment, Silent, SliceSettings, slice};

use mlsslice_experiments::{Nominal, optimum_layers, sphere_shape};

#[test]
fn sphere_mid_stack_is_near_optimal_and_within_the_cusp() {
    let nominal = Nominal::new(sphere_shape(1.0).unwrap());
    let surface = MlsSurface::new(
        sphere(20_000, 1.0, Sampling::QuasiUniform),
        &SurfaceOptions::default(),
    )
    .unwrap();
    let cusp = 0.02; // 1% of the height
    let opts = SliceSettings::default()
        .with_cusp(cusp)
        .with_containment(Containment::Mid)
        .resolve_for(2.0, surface.spacing())
        .unwrap();
    let plan = opts.plan;
    let (result, _) = slice(&surface, &opts, &Silent).unwrap();
    let optimum = optimum_layers(&nominal, &plan, 40_000).unwrap();
    let ratio = result.layers.len() as Real / optimum as Real;
    println!(
        "layers {} optimum {optimum} ratio {ratio:.3}",
        result.layers.len()
    );
    assert!(
        (ratio - 1.0).abs() <= 0.10,
        "{} layers vs optimum {optimum}",
        result.layers.len()
    );
    assert_eq!(result.stats.open_contours, 0);
    let (dev, own, _) = nominal.stack_at_contours(&result);
    println!(
        "cusp vs nominal {:.4e}, MLS deviation {own:.4e}",
        dev.cusp()
    );
    assert!(
        dev.cusp() <= cusp + own + 1e-9,
        "cusp {} > δ {cusp} + MLS deviation {own}",
        dev.cusp()
    );
    assert!(result.stats.max_chord_error <= 0.5 * cusp * (1.0 + 1e-6));
}
