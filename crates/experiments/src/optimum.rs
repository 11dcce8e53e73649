//! The fewest layers a stack can have under the planner's model of the cusp, from the
//! exact geometry ([`optimum_layers`]) or from the planner's own surface samples
//! ([`optimum_for_samples`]).

use mls_core::{MlsSurface, Real, Vec3};
use mls_slicer::{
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
) -> Vec<mls_slicer::PlannedLayer> {
    greedy_with_cuts(
        measure,
        &|b, t| planner_cuts(opts.containment, b, t),
        range,
        opts,
    )
}

/// The cuts the planner may take for the layer `[b, t]`: the middle for mid, either end
/// for excess and deficient.
fn planner_cuts(containment: Containment, b: Real, t: Real) -> Vec<Real> {
    match containment {
        Containment::Excess | Containment::Deficient => vec![b, t],
        _ => vec![0.5 * (b + t)],
    }
}

/// [`greedy_under`] with the cuts of the layer `[b, t]` given by `cuts`.
fn greedy_with_cuts(
    measure: &LayerMeasure<'_>,
    cuts: &dyn Fn(Real, Real) -> Vec<Real>,
    range: (Real, Real),
    opts: &PlanOptions,
) -> Vec<mls_slicer::PlannedLayer> {
    let (lo, hi) = range;
    let tolerance = mls_slicer::MEASURE_TOLERANCE * opts.cusp;
    // The cut the planner would take (the middle for mid; for excess and deficient the end
    // that keeps the containment, then the cusp, then deviates least), if within the bound.
    // The first and the last layer hold the part's ends, where no wall can keep a
    // containment (a flat end's section is empty, a rounded edge curves away from the
    // wall): there the cut that keeps it best is taken, as the slicer does.
    let span = (hi - lo).abs().max(Real::MIN_POSITIVE);
    let at_end = |b: Real, t: Real| b <= lo + 1e-12 * span || t >= hi - 1e-12 * span;
    let admissible = |b: Real, t: Real| -> Option<Real> {
        let key = |&(_, cusp, wrong): &(Real, Real, Real)| {
            (
                wrong > tolerance,
                cusp > opts.cusp * (1.0 + 1e-9),
                wrong,
                cusp,
            )
        };
        cuts(b, t)
            .into_iter()
            .map(|c| {
                let (cusp, wrong) = measure(b, t, c);
                (c, cusp, wrong)
            })
            .min_by(|x, y| {
                key(x)
                    .partial_cmp(&key(y))
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .filter(|&(_, cusp, wrong)| {
                cusp <= opts.cusp * (1.0 + 1e-9) && (wrong <= tolerance || at_end(b, t))
            })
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
        layers.push(mls_slicer::PlannedLayer {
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
/// the bottom or the top, the one that keeps the containment (within
/// [`mls_slicer::MEASURE_TOLERANCE`] of the cusp); a layer neither keeps is not admissible,
/// but for the first and the last (the part's ends, where no wall can keep it: the cut
/// that keeps it best is taken, as the slicer does). One cut cannot contain a layer over a
/// bulge or a neck: [`exact_envelope_greedy_layers`] stacks under the outline the slicer
/// builds there. The top of
/// each layer is found by bisection, which assumes a thinner layer from the same bottom is
/// within the bound when a thicker one is; where even `layer_min` is not, the layer is
/// `layer_min` thick.
///
/// As far as greedy stacking is optimal for this bound (it is for a monotone one, see
/// `mls_slicer::fewest_layers`), this is the fewest layers meeting it on the exact geometry
/// itself, not on a model of it. Features between two cut heights are seen only through the
/// walls (the shapes here have none: their only horizontal faces are at the ends); a cut
/// with no section at all (on such a face) is never admissible.
#[must_use]
pub fn exact_greedy_layers(nominal: &Nominal, opts: &PlanOptions) -> Vec<mls_slicer::PlannedLayer> {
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
            _ => 0.0,
        };
        (dev.cusp(), wrong)
    };
    greedy_under(&measure, (lo, hi), opts)
}

/// [`exact_greedy_layers`] on the MLS surface of a revolved shape instead of the nominal
/// one: the layer's walls are those through the MLS section at the cut, in the half-plane
/// y = 0, x > 0 (every root of g on the line from the axis outward at the cut height), and
/// their deviation is [`mls_slicer::measure_layer`]'s, against the MLS surface. This is the
/// fewest layers meeting the bound the slicer checks, on the surface it slices (at one
/// angle: the MLS surface of a sampled shape of revolution is round only to about 10⁻⁴ of
/// its size, so the bound at other angles can differ slightly). Under excess and deficient
/// a layer is admissible only where its walls are on the side asked along their whole
/// height ([`dense_deviation`]): the wall ends alone miss where the MLS surface dips
/// between them (the bottle's neck and lip under deficient, its top under excess: without
/// it, stacks of 78 and 77 layers whose walls cross the surface by up to a δ). `range` is
/// the height range to stack (the slicer's: its samples' lowest and highest).
#[must_use]
pub fn mls_greedy_layers(
    surface: &MlsSurface,
    range: (Real, Real),
    opts: &PlanOptions,
) -> Vec<mls_slicer::PlannedLayer> {
    let frame = LayerFrame::from_axis(Vec3::Z);
    let reach = surface.bbox().max.x.max(-surface.bbox().min.x) + 2.0 * surface.h();
    let measure = |b: Real, t: Real, c: Real| {
        let points = meridian_roots(surface, c, reach);
        if points.is_empty() {
            // A cut with no section (on a horizontal face or past the part) would miss the
            // surface inside the layer.
            return (Real::INFINITY, Real::INFINITY);
        }
        let contour = Contour::new(points, false, false);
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
        let dense = if opts.containment == Containment::Mid {
            0.0
        } else {
            dense_deviation(surface, walls, &contour.points, opts.containment, opts.cusp).1
        };
        (m.cusp, m.wrong_side(opts.containment).max(dense))
    };
    greedy_under(&measure, range, opts)
}

/// The wall height `z` of a layer `[b, t]`, moved a billionth of the layer off the wall's
/// own point at height `from` if it is there: [`measure_layer`] measures the ends of
/// half-walls from a contour point and skips one of zero length (the point itself is on
/// the surface for a slice contour, but not for the walls measured here).
fn off_the_point(z: Real, from: Real, b: Real, t: Real) -> Real {
    let tiny = 1e-9 * (t - b).abs().max(Real::MIN_POSITIVE);
    if (z - from).abs() >= tiny {
        z
    } else if from + tiny <= t {
        from + tiny
    } else {
        from - tiny
    }
}

/// Walls measured densely per wall in [`dense_deviation`] (the slicer's own measure
/// looks at a wall's ends and where it turns back only).
pub const DENSE_PER_WALL: usize = 32;

/// The cusp and the wrong side (`containment`'s; 0 for mid) of the vertical walls through
/// `points` (all at the cut, `walls.slice_height`) over the layer `walls`, in input
/// units: each wall measured at [`DENSE_PER_WALL`]` + 1` evenly spaced heights from the
/// bottom to the top by [`measure_layer`] (each height the end of a half-wall from the
/// cut).
#[must_use]
pub fn dense_deviation(
    surface: &MlsSurface,
    walls: LayerWalls,
    points: &[Vec3],
    containment: Containment,
    cusp: Real,
) -> (Real, Real) {
    if points.is_empty() {
        return (0.0, 0.0);
    }
    let frame = LayerFrame::from_axis(Vec3::Z);
    let contour = Contour::new(points.to_vec(), false, false);
    let c = walls.slice_height;
    (0..=DENSE_PER_WALL)
        .map(|k| {
            #[allow(clippy::cast_precision_loss)] // small counts
            let z = off_the_point(
                walls.bottom + (walls.top - walls.bottom) * k as Real / DENSE_PER_WALL as Real,
                c,
                walls.bottom,
                walls.top,
            );
            let half = LayerWalls {
                bottom: z.min(c),
                top: z.max(c),
                slice_height: c,
            };
            let m = measure_layer(surface, frame, half, std::slice::from_ref(&contour), cusp);
            (m.cusp, m.wrong_side(containment))
        })
        .fold((0.0, 0.0), |(a, b), (c, w)| {
            (Real::max(a, c), Real::max(b, w))
        })
}

/// How far the walls of the slicer's layers lie on the side the containment forbids,
/// measured densely ([`dense_deviation`], [`DENSE_PER_WALL`]) through every `stride`-th
/// point of each contour: the layers out by more than [`mls_slicer::MEASURE_TOLERANCE`]
/// of the cusp, and the most any is out (input units).
#[must_use]
pub fn result_wrong_side(
    surface: &MlsSurface,
    result: &mls_slicer::SliceResult,
    opts: &PlanOptions,
    stride: usize,
) -> (usize, Real) {
    let tolerance = mls_slicer::MEASURE_TOLERANCE * opts.cusp;
    let mut out = (0, 0.0);
    for layer in &result.layers {
        let points: Vec<Vec3> = layer
            .contours
            .iter()
            .flat_map(|c| c.points.iter().step_by(stride.max(1)).copied())
            .collect();
        let walls = LayerWalls {
            bottom: layer.bottom,
            top: layer.top,
            slice_height: layer.slice_height,
        };
        let worst = if opts.containment == Containment::Mid {
            0.0
        } else {
            dense_deviation(surface, walls, &points, opts.containment, opts.cusp).1
        };
        if worst > tolerance {
            out.0 += 1;
        }
        out.1 = Real::max(out.1, worst);
    }
    out
}

/// [`exact_greedy_layers`] with the outline a containment asks for: under excess each
/// wall stands where the nominal profile reaches farthest out over the layer (each of its
/// crossings, the outermost facing out and the others alternately in and out), under
/// deficient where it reaches least far — at the bottom, the top, or a radius extremum of
/// the profile inside, as the slicer's union and intersection of sections do; the walls
/// are then on the side asked by construction, and the cusp is their deviation from the
/// nominal surface ([`Nominal::wall`]). Where the number of crossings changes inside the
/// layer, the walls are those through one cut section, admissible only when on the side
/// asked. For mid it is [`exact_greedy_layers`].
#[must_use]
pub fn exact_envelope_greedy_layers(
    nominal: &Nominal,
    opts: &PlanOptions,
) -> Vec<mls_slicer::PlannedLayer> {
    if opts.containment == Containment::Mid {
        return exact_greedy_layers(nominal, opts);
    }
    let (_, lo, hi) = nominal.shape.extent();
    let extrema: Vec<Real> = {
        let mut z: Vec<Real> = nominal
            .polyline()
            .windows(3)
            .filter(|w| (w[1].1.x - w[0].1.x) * (w[2].1.x - w[1].1.x) < 0.0)
            .map(|w| w[1].1.y)
            .collect();
        z.sort_by(Real::total_cmp);
        z
    };
    let containment = opts.containment;
    let sorted = |z: Real| {
        let mut c = nominal.crossings(z);
        c.sort_by(Real::total_cmp);
        c
    };
    let measure = |b: Real, t: Real, c: Real| {
        let mut heights = vec![b, t];
        heights.extend(extrema.iter().copied().filter(|&z| z > b && z < t));
        let sections: Vec<Vec<Real>> = heights.iter().map(|&z| sorted(z)).collect();
        let count = sections.first().map_or(0, Vec::len);
        let radii: Vec<Real> = if count > 0 && sections.iter().all(|r| r.len() == count) {
            (0..count)
                .map(|i| {
                    // The outermost crossing faces out; inward they alternate.
                    let faces_out = (count - 1 - i).is_multiple_of(2);
                    let outward = (containment == Containment::Excess) == faces_out;
                    let all = sections.iter().map(|r| r[i]);
                    if outward {
                        all.fold(Real::NEG_INFINITY, Real::max)
                    } else {
                        all.fold(Real::INFINITY, Real::min)
                    }
                })
                .collect()
        } else {
            sorted(c)
        };
        if radii.is_empty() {
            return (Real::INFINITY, Real::INFINITY);
        }
        let dev = radii
            .into_iter()
            .map(|rho| nominal.wall(rho, b, t))
            .fold(crate::Deviation::default(), crate::Deviation::max);
        let wrong = match containment {
            Containment::Excess => dev.deficit,
            Containment::Deficient => dev.excess,
            _ => 0.0,
        };
        (dev.cusp(), wrong)
    };
    greedy_with_cuts(&measure, &|b, t| vec![b, t], (lo, hi), opts)
}

/// [`mls_greedy_layers`] with the outline a containment asks for: under excess each wall
/// of the meridian (each root of g on the half-line y = 0, x > 0) stands where the surface
/// reaches farthest out over the layer, under deficient where it reaches least far — its
/// radius at the bottom, the top, or an extremum of the root's radius inside (found on a
/// grid of h/8 of the surface's meridian, refined by a parabola), as the slicer's union and
/// intersection of sections do. Such walls are on the side asked by construction; the
/// cusp is their deviation from the MLS surface measured densely ([`dense_deviation`]).
/// Where the number of roots changes inside the layer (a torus's top, the cup's rim), the
/// walls are those through one cut section, as in [`mls_greedy_layers`], and admissible
/// only when on the side asked. This is the fewest layers meeting the slicer's bound with
/// the outline the containment needs, at one angle; for mid it is [`mls_greedy_layers`].
#[must_use]
pub fn mls_envelope_greedy_layers(
    surface: &MlsSurface,
    range: (Real, Real),
    opts: &PlanOptions,
) -> Vec<mls_slicer::PlannedLayer> {
    if opts.containment == Containment::Mid {
        return mls_greedy_layers(surface, range, opts);
    }
    let reach = surface.bbox().max.x.max(-surface.bbox().min.x) + 2.0 * surface.h();
    // The roots at a height, with the sign of the outward normal's x (memoised: the
    // bisection measures many layers from one bottom).
    let memo = std::cell::RefCell::new(std::collections::HashMap::<u64, Vec<(Real, Real)>>::new());
    let roots_at = |z: Real| -> Vec<(Real, Real)> {
        if let Some(r) = memo.borrow().get(&z.to_bits()) {
            return r.clone();
        }
        let roots: Vec<(Real, Real)> = meridian_roots(surface, z, reach)
            .into_iter()
            .map(|p| {
                let side = surface
                    .gradient(p)
                    .map_or(1.0, |v| if v.gradient.x >= 0.0 { 1.0 } else { -1.0 });
                (p.x, side)
            })
            .collect();
        memo.borrow_mut().insert(z.to_bits(), roots.clone());
        roots
    };
    // The extrema of each root's radius along the height.
    let (lo, hi) = range;
    let dz = 0.125 * surface.h();
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // a few thousand
    let n = ((hi - lo) / dz).ceil().max(2.0) as usize;
    #[allow(clippy::cast_precision_loss)] // a few thousand
    let grid: Vec<(Real, Vec<(Real, Real)>)> = (0..=n)
        .map(|j| {
            let z = lo + (hi - lo) * j as Real / n as Real;
            (z, roots_at(z))
        })
        .collect();
    let mut extrema: Vec<Real> = Vec::new();
    for w in grid.windows(3) {
        let [(_, r0), (z1, r1), (_, r2)] = w else {
            continue;
        };
        if r0.len() != r1.len() || r1.len() != r2.len() {
            continue;
        }
        let step = (hi - lo) / n as Real;
        for i in 0..r1.len() {
            let (a, b, c) = (r0[i].0, r1[i].0, r2[i].0);
            if (b - a) * (c - b) < 0.0 {
                let curve = a - 2.0 * b + c;
                let offset = if curve == 0.0 {
                    0.0
                } else {
                    (0.5 * (a - c) / curve).clamp(-1.0, 1.0)
                };
                extrema.push(z1 + step * offset);
            }
        }
    }
    extrema.sort_by(Real::total_cmp);
    let containment = opts.containment;
    let measure = |b: Real, t: Real, c: Real| {
        let mut heights = vec![b, t];
        heights.extend(extrema.iter().copied().filter(|&z| z > b && z < t));
        let sections: Vec<Vec<(Real, Real)>> = heights.iter().map(|&z| roots_at(z)).collect();
        let count = sections.first().map_or(0, Vec::len);
        let (points, cut) = if count > 0 && sections.iter().all(|r| r.len() == count) {
            // The envelope: each root's farthest (excess, outward normal +x) or nearest
            // radius over the layer, and the reverse for a wall facing the axis.
            let walls = (0..count)
                .map(|i| {
                    let side = sections[0][i].1;
                    let outward = (containment == Containment::Excess) == (side > 0.0);
                    let radii = sections.iter().map(|r| r[i].0);
                    let x = if outward {
                        radii.fold(Real::NEG_INFINITY, Real::max)
                    } else {
                        radii.fold(Real::INFINITY, Real::min)
                    };
                    Vec3::new(x, 0.0, b)
                })
                .collect::<Vec<_>>();
            (walls, b)
        } else {
            let at_cut = roots_at(c);
            if at_cut.is_empty() {
                return (Real::INFINITY, Real::INFINITY);
            }
            let walls = at_cut
                .into_iter()
                .map(|(x, _)| Vec3::new(x, 0.0, c))
                .collect();
            (walls, c)
        };
        let walls = LayerWalls {
            bottom: b,
            top: t,
            slice_height: cut,
        };
        dense_deviation(surface, walls, &points, containment, opts.cusp)
    };
    // Envelope walls are the same for either cut; a changing root count takes the cut that
    // keeps the containment best.
    greedy_with_cuts(&measure, &|b, t| vec![b, t], range, opts)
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
