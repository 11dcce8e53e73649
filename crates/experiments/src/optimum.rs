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

/// The exact cusp of the layer `[bottom, top]` cut at `cut`: the largest deviation of the
/// vertical walls through the nominal section at the cut height from the nominal surface
/// ([`Nominal::wall`] at each crossing radius).
fn exact_layer_cusp(nominal: &Nominal, bottom: Real, top: Real, cut: Real) -> Real {
    nominal
        .crossings(cut)
        .into_iter()
        .map(|rho| nominal.wall(rho, bottom, top).cusp())
        .fold(0.0, Real::max)
}

/// A greedy stack under the exact cusp: bottom-up, each layer as thick as the layer limits
/// allow while the walls through the nominal section at its cut deviate from the nominal
/// surface by at most the cusp (mid: cut in the middle; excess and deficient: at the bottom
/// or the top, whichever is within the bound). The top of each layer is found by bisection
/// (50 halvings), which assumes a thinner layer from the same bottom is within the bound
/// when a thicker one is; where even `layer_min` is not, the layer is `layer_min` thick.
///
/// This is the fewest layers meeting the bound on the exact geometry itself (not on a model
/// of it), as far as greedy stacking is optimal for it (it is for a monotone bound, see
/// `slicer_cli::fewest_layers`). Features between two cut heights are seen only through
/// the walls (a dome wholly between two cuts would be missed; the shapes here have none).
#[must_use]
pub fn exact_greedy_layers(nominal: &Nominal, opts: &PlanOptions) -> Vec<slicer_cli::PlannedLayer> {
    let (_, lo, hi) = nominal.shape.extent();
    let cuts = |b: Real, t: Real| -> Vec<Real> {
        match opts.containment {
            Containment::Mid => vec![0.5 * (b + t)],
            Containment::Excess | Containment::Deficient => vec![b, t],
        }
    };
    // Cut height of the layer, or None when no cut is within the bound.
    let admissible = |b: Real, t: Real| -> Option<Real> {
        cuts(b, t)
            .into_iter()
            .find(|&c| exact_layer_cusp(nominal, b, t, c) <= opts.cusp)
    };
    let mut layers = Vec::new();
    let mut bottom = lo;
    while bottom < hi - 1e-12 {
        let ceiling = (bottom + opts.layer_max).min(hi);
        let floor = (bottom + opts.layer_min).min(hi);
        let top = if admissible(bottom, ceiling).is_some() {
            ceiling
        } else if admissible(bottom, floor).is_none() {
            floor
        } else {
            let (mut ok, mut bad) = (floor, ceiling);
            for _ in 0..50 {
                let mid = 0.5 * (ok + bad);
                if admissible(bottom, mid).is_some() {
                    ok = mid;
                } else {
                    bad = mid;
                }
            }
            ok
        };
        // No sliver thinner than layer_min at the top.
        let top = if hi - top < opts.layer_min && top < hi {
            if admissible(bottom, hi).is_some() { hi } else { (hi - opts.layer_min).max(floor) }
        } else {
            top
        };
        let slice_height = admissible(bottom, top).unwrap_or(0.5 * (bottom + top));
        layers.push(slicer_cli::PlannedLayer {
            bottom,
            top,
            slice_height,
        });
        bottom = top;
    }
    layers
}
