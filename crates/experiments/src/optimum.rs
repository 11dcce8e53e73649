//! The fewest layers a stack can have under the planner's model of the cusp, from the
//! exact geometry ([`optimum_layers`]) or from the planner's own surface samples
//! ([`optimum_for_samples`]).

use mls_core::{MlsSurface, Real, Vec3};
use slicer_cli::{
    Containment, Contour, CutAt, LayerFrame, LayerWalls, PlanError, PlanOptions, SurfaceSample,
    fewest_layers, max_thickness, measure_layer,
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

/// A layer's deviation from a surface on each side when cut at a height: `(cusp, wrong
/// side)`, the wrong side being the deviation the containment forbids (0 for mid).
type LayerMeasure<'a> = dyn Fn(Real, Real, Real) -> (Real, Real) + 'a;

/// The greedy stack of [`exact_greedy_layers`] and [`mls_greedy_layers`] over `range`, for
/// a measure of the layer `[b, t]` cut at `c`.
fn greedy_under(
    measure: &LayerMeasure<'_>,
    range: (Real, Real),
    opts: &PlanOptions,
) -> Vec<slicer_cli::PlannedLayer> {
    let (lo, hi) = range;
    let tolerance = slicer_cli::MEASURE_TOLERANCE * opts.cusp;
    // The cut the planner would take (the middle for mid; for excess and deficient the end
    // that keeps the containment, then the cusp, then deviates least), if within the bound.
    let admissible = |b: Real, t: Real| -> Option<Real> {
        let cuts = match opts.containment {
            Containment::Mid => vec![0.5 * (b + t)],
            Containment::Excess | Containment::Deficient => vec![b, t],
        };
        let key = |&(_, cusp, wrong): &(Real, Real, Real)| {
            (
                wrong > tolerance,
                cusp > opts.cusp * (1.0 + 1e-9),
                wrong,
                cusp,
            )
        };
        cuts.into_iter()
            .map(|c| {
                let (cusp, wrong) = measure(b, t, c);
                (c, cusp, wrong)
            })
            .min_by(|x, y| {
                key(x)
                    .partial_cmp(&key(y))
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .filter(|&(_, cusp, _)| cusp <= opts.cusp * (1.0 + 1e-9))
            .map(|(c, _, _)| c)
    };
    let mut layers = Vec::new();
    let mut bottom = lo;
    while bottom < hi - 1e-12 * (hi - lo) {
        let ceiling = (bottom + opts.layer_max).min(hi);
        let floor = (bottom + opts.layer_min).min(hi);
        let mut top = if admissible(bottom, ceiling).is_some() {
            ceiling
        } else if admissible(bottom, floor).is_none() {
            floor
        } else {
            let (mut ok, mut bad) = (floor, ceiling);
            while bad - ok > 1e-6 * opts.cusp {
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
        if hi - top < opts.layer_min && top < hi {
            top = if admissible(bottom, hi).is_some() {
                hi
            } else {
                (hi - opts.layer_min).max(floor)
            };
        }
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

/// A greedy stack under the exact cusp of the nominal surface: bottom-up, each layer as
/// thick as the layer limits allow while the vertical walls through the nominal section at
/// its cut deviate from the nominal surface by at most the cusp ([`Nominal::wall`] at each
/// crossing radius). The cut is the planner's: the middle for mid; for excess and deficient
/// the bottom or the top, the one that keeps the containment if one does (within
/// [`slicer_cli::MEASURE_TOLERANCE`] of the cusp), then the one within the cusp. The top of
/// each layer is found by bisection, which assumes a thinner layer from the same bottom is
/// within the bound when a thicker one is; where even `layer_min` is not, the layer is
/// `layer_min` thick.
///
/// As far as greedy stacking is optimal for this bound (it is for a monotone one, see
/// `slicer_cli::fewest_layers`), this is the fewest layers meeting it on the exact geometry
/// itself, not on a model of it. Features between two cut heights are seen only through the
/// walls (the shapes here have none: their only horizontal faces are at the ends); a cut
/// with no section at all (on such a face) is never admissible.
#[must_use]
pub fn exact_greedy_layers(nominal: &Nominal, opts: &PlanOptions) -> Vec<slicer_cli::PlannedLayer> {
    let (_, lo, hi) = nominal.shape.extent();
    let measure = |b: Real, t: Real, c: Real| {
        let crossings = nominal.crossings(c);
        if crossings.is_empty() {
            // A cut on a horizontal face (or past the part) has no wall: the layer would
            // miss the surface inside it.
            return (Real::INFINITY, Real::INFINITY);
        }
        let dev = crossings
            .into_iter()
            .map(|rho| nominal.wall(rho, b, t))
            .fold(crate::Deviation::default(), crate::Deviation::max);
        let wrong = match opts.containment {
            Containment::Excess => dev.deficit,
            Containment::Deficient => dev.excess,
            Containment::Mid => 0.0,
        };
        (dev.cusp(), wrong)
    };
    greedy_under(&measure, (lo, hi), opts)
}

/// [`exact_greedy_layers`] on the MLS surface of a revolved shape instead of the nominal
/// one: the layer's walls are those through the MLS section at the cut, in the half-plane
/// y = 0, x > 0 (every root of g on the line from the axis outward at the cut height), and
/// their deviation is [`slicer_cli::measure_layer`]'s, against the MLS surface. This is the
/// fewest layers meeting the bound the slicer checks, on the surface it slices (at one
/// angle: the MLS surface of a sampled shape of revolution is round only to about 10⁻⁴ of
/// its size, so the bound at other angles can differ slightly). `range` is the height range
/// to stack (the slicer's: its samples' lowest and highest).
#[must_use]
pub fn mls_greedy_layers(
    surface: &MlsSurface,
    range: (Real, Real),
    opts: &PlanOptions,
) -> Vec<slicer_cli::PlannedLayer> {
    let frame = LayerFrame::from_axis(Vec3::Z);
    let reach = surface.bbox().max.x.max(-surface.bbox().min.x) + 2.0 * surface.h();
    let measure = |b: Real, t: Real, c: Real| {
        let points = meridian_roots(surface, c, reach);
        if points.is_empty() {
            // A cut with no section (on a horizontal face or past the part) would miss the
            // surface inside the layer.
            return (Real::INFINITY, Real::INFINITY);
        }
        let contour = Contour {
            closed: false,
            hole: false,
            points,
        };
        let walls = LayerWalls {
            bottom: b,
            top: t,
            slice_height: c,
        };
        let m = measure_layer(
            surface,
            frame,
            walls,
            std::slice::from_ref(&contour),
            opts.cusp,
        );
        (m.cusp, m.wrong_side(opts.containment))
    };
    greedy_under(&measure, range, opts)
}

/// The valid roots of g on the segment from (0, 0, z) to (reach, 0, z): sign changes on a
/// grid of h/4, refined by bisection to 10⁻¹² h, kept where the root is a surface point
/// (enough data, an energy minimum).
fn meridian_roots(surface: &MlsSurface, z: Real, reach: Real) -> Vec<Vec3> {
    let step = 0.25 * surface.h();
    let g = |x: Real| {
        surface
            .implicit(Vec3::new(x, 0.0, z))
            .ok()
            .filter(|v| v.weight_sum >= surface.min_weight())
            .map(|v| v.g)
    };
    let n = (reach / step).ceil() as usize;
    let mut roots = Vec::new();
    let mut prev: Option<(Real, Real)> = None;
    for i in 0..=n {
        let x = step * i as Real;
        let Some(gx) = g(x) else {
            prev = None;
            continue;
        };
        if let Some((xp, gp)) = prev
            && gp.signum() != gx.signum()
        {
            let (mut a, mut b, mut ga) = (xp, x, gp);
            while b - a > 1e-12 * surface.h() {
                let m = 0.5 * (a + b);
                let Some(gm) = g(m) else { break };
                if gm.signum() == ga.signum() {
                    (a, ga) = (m, gm);
                } else {
                    b = m;
                }
            }
            let p = Vec3::new(0.5 * (a + b), 0.0, z);
            if surface.sample(p).is_ok_and(|s| surface.is_valid_root(&s)) {
                roots.push(p);
            }
        }
        prev = Some((x, gx));
    }
    roots
}
