//! The sphere's adaptive stack against the exact optimum and the nominal sphere.

use mls_core::synth::{Sampling, sphere};
use mls_core::{MlsSurface, Real, SurfaceOptions};
use mls_slicer::{Containment, Silent, SliceSettings, slice};

use mlsslice_experiments::{
    Nominal, bottle, exact_envelope_greedy_layers, mls_envelope_greedy_layers, optimum_layers,
    sphere_shape,
};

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

/// The can's rims (an arc meeting the wall and the caps) are where a sample's osculating
/// circle overstates the cusp; the measurement's restack (issue 12) takes the slack: the
/// stack is within 3% of the fewest layers under the exact cusp of the nominal can, with
/// fewer layers than without the restack, and every layer measured within the bound.
#[test]
fn the_cans_restacked_stack_is_within_three_percent_of_the_fewest() {
    let shape = mls_core::synth::RevolvedShape::can();
    let nominal = Nominal::new(shape.clone());
    let (surface, cusp) = crate::revolved_surface(&shape, 30_000);
    for containment in [Containment::Mid, Containment::Excess] {
        let opts = crate::settings(&surface, cusp, containment);
        let (result, _) = slice(&surface, &opts, &Silent).unwrap();
        let mut plain = opts;
        plain.restack = mls_slicer::Restack::Off;
        let (before, _) = slice(&surface, &plain, &Silent).unwrap();
        // Under excess, the fewest whose walls stand where the profile reaches farthest
        // out over each layer (the outline the slicer builds).
        let fewest = exact_envelope_greedy_layers(&nominal, &opts.plan).len();
        let ratio = result.layers.len() as Real / fewest as Real;
        println!(
            "{containment:?}: {} layers ({} restacked runs), {} without, fewest {fewest}: {ratio:.3}",
            result.layers.len(),
            result.stats.restacked,
            before.layers.len()
        );
        assert!(ratio <= 1.03, "{containment:?}: {ratio:.3}");
        assert!(result.layers.len() < before.layers.len());
        assert!(result.stats.restacked > 0);
        assert_eq!(result.stats.cusp_violations, 0);
        assert_eq!(result.stats.containment_violations, 0);
        let measured = result.stats.measured.unwrap().cusp;
        assert!(
            measured <= cusp * (1.0 + mls_slicer::MEASURE_TOLERANCE),
            "{measured}"
        );
    }
}

/// The bottle (a shoulder, a neck, a flared lip) under excess and deficient: within 3 % of
/// the fewest layers meeting the slicer's bound on its own MLS surface, with the outline
/// the containment needs (issue 12's target; 1.039 and 1.038 before the intersection's
/// vertices were moved onto their sections and the fewest stacks were contained), every
/// layer within the bound and on the side asked (but for the depth of a flat end's
/// section under deficient).
#[test]
fn the_bottles_contained_stacks_are_within_three_percent_of_the_fewest() {
    let shape = bottle().unwrap();
    let (surface, cusp) = crate::revolved_surface(&shape, 60_000);
    for containment in [Containment::Excess, Containment::Deficient] {
        let opts = crate::settings(&surface, cusp, containment);
        let (result, _) = slice(&surface, &opts, &Silent).unwrap();
        let (first, last) = (result.layers[0].bottom, result.layers.last().unwrap().top);
        let fewest = mls_envelope_greedy_layers(&surface, (first, last), &opts.plan).len();
        let ratio = result.layers.len() as Real / fewest as Real;
        println!(
            "{containment:?}: {} layers, fewest {fewest}: {ratio:.3}",
            result.layers.len()
        );
        assert!(ratio <= 1.03, "{containment:?}: {ratio:.3}");
        assert_eq!(result.stats.cusp_violations, 0);
        // (A flat end's section is traced at most a tenth of the cusp inside it: README.)
        let end_face = 0.1 * cusp;
        assert!(
            result.stats.max_wrong_side <= end_face,
            "{containment:?}: {}",
            result.stats.max_wrong_side / cusp
        );
    }
}
