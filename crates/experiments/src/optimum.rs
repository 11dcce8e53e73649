//! The fewest layers a stack can have under the planner's model of the cusp, from the
//! exact geometry ([`optimum_layers`]) or from the planner's own surface samples
//! ([`optimum_for_samples`]).

use mls_core::Real;
use slicer_cli::{
    Containment, CutAt, PlanError, PlanOptions, SurfaceSample, fewest_layers, max_thickness,
};

use crate::Nominal;

/// The fewest layers any stack over the nominal height range can have when no layer is
/// thicker than the admissible thickness of any profile point inside it.
///
/// The profile is sampled at even arc-length steps (`4096` per unit, at least 20 000
/// points; the polyline of [`Nominal`]); each point's admissible thickness is
/// [`max_thickness`] from its exact normal z-component and exact meridian (= vertical)
/// curvature, with the cut its facing asks for under `opts.containment` (as the planner
/// does), clamped to the layer limits. Heights are binned on a grid of `resolution` steps
/// (minimum per bin), and [`fewest_layers`] stacks greedily (optimal for such a bound).
///
/// # Errors
///
/// [`PlanError`] from [`fewest_layers`]: an empty height range or `resolution` 0.
pub fn optimum_layers(
    nominal: &Nominal,
    opts: &PlanOptions,
    resolution: usize,
) -> Result<usize, PlanError> {
    let (_, lo, hi) = nominal.shape.extent();
    let dz = (hi - lo) / resolution as Real;
    let mut bins = vec![opts.layer_max; resolution + 1];
    for &(s, _) in nominal.polyline() {
        let f = nominal.shape.frame(s);
        let nz = f.normal.y;
        let cut = CutAt::for_containment(opts.containment, nz);
        let d = max_thickness(nz, f.meridian_curvature, opts.cusp, Containment::Mid, cut)
            .clamp(opts.layer_min, opts.layer_max);
        let i = (((f.point.y - lo) / dz).round() as usize).min(resolution);
        bins[i] = bins[i].min(d);
    }
    fewest_layers(
        |z| bins[(((z - lo) / dz).round() as usize).min(resolution)],
        (lo, hi),
        resolution,
    )
}

/// The fewest layers for the planner's own surface samples: each sample's admissible
/// thickness as in [`optimum_layers`] (from its MLS normal and vertical curvature), binned
/// on `resolution` steps of `range`, stacked by [`fewest_layers`].
///
/// # Errors
///
/// [`PlanError`] from [`fewest_layers`]: an empty `range` or `resolution` 0.
pub fn optimum_for_samples(
    samples: &[SurfaceSample],
    range: (Real, Real),
    opts: &PlanOptions,
    resolution: usize,
) -> Result<usize, PlanError> {
    let (lo, hi) = range;
    let dz = (hi - lo) / resolution as Real;
    let mut bins = vec![opts.layer_max; resolution + 1];
    for s in samples {
        let nz = s.normal.normalize().z;
        let cut = CutAt::for_containment(opts.containment, nz);
        let d = max_thickness(nz, s.vertical_curvature, opts.cusp, Containment::Mid, cut)
            .clamp(opts.layer_min, opts.layer_max);
        let i = (((s.height - lo) / dz).round().max(0.0) as usize).min(resolution);
        bins[i] = bins[i].min(d);
    }
    fewest_layers(
        |z| bins[(((z - lo) / dz).round().max(0.0) as usize).min(resolution)],
        range,
        resolution,
    )
}
