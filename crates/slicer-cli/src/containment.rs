//! The containment outline of a layer: for `excess` the union, for `deficient` the
//! intersection of the surface's sections over the layer ([`contain`]).
//!
//! One slice contour contains the part over its layer only where the part widens (excess)
//! or narrows (deficient) monotonically towards the cut. Where a layer holds a bulge, a
//! neck, an overhang or a thin wall leaning out, the section at another height reaches
//! further. The outline here is built from the sections at the heights
//! [`crate::plan::Planner::section_heights`] gives: the layer's bottom, its top, and every
//! extremum of the surface inside it (where its normal turns horizontal, predicted from the
//! planning samples). Between those heights every section's boundary moves monotonically, so
//! the union of these sections holds every section of the layer (excess) and their
//! intersection lies inside every one (deficient), up to the chord tolerance and the
//! extrema's prediction. The booleans are [`crate::polygon::Region`]'s (i_overlay).
//!
//! Where the surface bulges between those heights without the samples predicting it (a
//! scan's ripples, noise), the measurement finds the layer's walls on the wrong side; the
//! layer then takes the section at the height of the farthest wall point too, up to three
//! more (`verify::REFINE_ROUNDS`, `LayerTracer::refine_contained`): the bunny under excess
//! goes from 84 layers out by up to 1.8 % of δ to 17 out by up to 0.7 % among those with
//! only closed contours.
//!
//! Two cases the sections alone get wrong under deficient. A layer holding the part's flat
//! bottom or top face has the face itself as its end section (empty, or specks): the
//! pipeline traces that section again just inside the layer, where the part's section is
//! (`LayerTracer::retrace_end_faces`; a rounded end keeps its own, which shrinks to nothing
//! as the part does). And where thin sections at different heights barely overlap (a
//! rounded rim's top layer), the intersection leaves crumbs below the chord tolerance,
//! which [`contain`] drops.
//!
//! Open contours (a scan's holes or edges) bound no area and take no part in the booleans:
//! the cut section's open contours are kept as they are, and counted as uncontained
//! ([`crate::SliceStats::uncontained_contours`]).
//!
//! The sections are polygons, within the chord tolerance of the surface: a narrower
//! section's vertex can poke out between a wider one's vertices, and the crossings the
//! booleans add lie on chords. Each outline vertex is therefore moved onto the smooth
//! section that bounds the layer there (the one it lies deepest inside for excess, farthest
//! outside for deficient), without crossing another, so that, vertex by vertex, the
//! outline is on the right side of every section and no farther from the surface than
//! they ask. The measurement ([`crate::measure_layer`]) then measures the outline's
//! walls from each vertex at that section's height ([`Contained::lifted`]), where it is on
//! the surface as a plain slice contour's points are.

use mls_core::{MlsSurface, Patch, Real, Vec3};
use rayon::prelude::*;

use crate::model::{Containment, Contour, LayerFrame};
use crate::polygon::{FillRule, Point2, Region};

/// A layer's containment outline.
#[derive(Debug, Clone, Default)]
pub(crate) struct Contained {
    /// The outline on the slice plane: closed contours (outer counter-clockwise, holes
    /// clockwise), then the cut section's open contours unchanged.
    pub contours: Vec<Contour>,
    /// The same contours with each point at the height of the section it lies on (on the
    /// surface): what the measurement starts its walls from.
    pub lifted: Vec<Contour>,
    /// Open contours that could not be contained: the most of any one section.
    pub uncontained: usize,
}

/// The union (`excess`) or intersection (`deficient`) of the closed contours of `sections`
/// (each a height and the section's contours there), placed on the plane at
/// `slice_height`; the open contours of the section at `slice_height` (the cut) are added
/// as they are. Under deficient, pieces of the intersection smaller than a disc of radius
/// `chord` (the chord tolerance the sections are traced to) are dropped: crumbs where thin
/// sections at different heights barely overlap (a rounded rim's top layer), below what
/// the contours resolve, and inside the part either way. `None` for `mid` or when a
/// section's coordinates are refused by the polygon library (non-finite; the caller keeps
/// the cut contour).
pub(crate) fn contain(
    surface: &MlsSurface,
    frame: LayerFrame,
    containment: Containment,
    slice_height: Real,
    sections: &[(Real, Vec<Contour>)],
    chord: Real,
) -> Option<Contained> {
    if containment == Containment::Mid || sections.is_empty() {
        return None;
    }
    let mut regions = Vec::with_capacity(sections.len());
    let mut uncontained = 0;
    for (_, contours) in sections {
        let rings: Vec<Vec<Point2>> = contours
            .iter()
            .filter(|c| c.closed)
            .map(|c| c.points.iter().map(|&p| frame.to_layer(p)).collect())
            .collect();
        uncontained = uncontained.max(contours.iter().filter(|c| !c.closed).count());
        regions.push(Region::from_rings(&rings, FillRule::EvenOdd).ok()?);
    }
    let outline = match containment {
        Containment::Excess => Region::union_all(&regions),
        Containment::Deficient => Region::intersection_all(&regions).unwrap_or_default(),
        Containment::Mid => return None,
    };
    let heights: Vec<Real> = sections.iter().map(|(h, _)| *h).collect();
    let mut out = Contained {
        uncontained,
        ..Contained::default()
    };
    let crumb = std::f64::consts::PI * chord * chord;
    // Each vertex's evaluations (one per section, then the Newton steps) share one
    // neighbour query, centred on the vertex at the middle of the sections' heights and
    // reaching every section and a little beyond (the steps are short).
    let (low, high) = heights
        .iter()
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(l, h), &z| {
            (l.min(z), h.max(z))
        });
    let middle = 0.5 * (low + high);
    let on_section = ON_SECTION * surface.h();
    let reach = 0.5 * (high - low) + 0.35 * surface.h();
    for polygon in outline.polygons() {
        if containment == Containment::Deficient && polygon.area().abs() < crumb {
            continue;
        }
        for (k, ring) in polygon.rings().enumerate() {
            // In tasks of a fixed number of vertices (a restack's single trial layer uses
            // every thread); each vertex's patch is centred on it, so the result does not
            // depend on the tasks.
            let moved: Vec<(Vec3, Vec3)> = ring
                .par_chunks(VERTICES_PER_TASK)
                .flat_map_iter(|chunk| {
                    let heights = &heights;
                    let mut patch: Option<Patch<'_>> = None;
                    chunk.iter().map(move |&uv| {
                        let center = frame.to_world(uv, middle);
                        let patch = match patch.as_mut() {
                            Some(p) => {
                                p.recenter(center);
                                p
                            }
                            None => patch.insert(surface.patch(center, reach)),
                        };
                        let (uv, h) = onto_bounding_section(
                            patch,
                            frame,
                            containment,
                            uv,
                            heights,
                            on_section,
                        );
                        (frame.to_world(uv, slice_height), frame.to_world(uv, h))
                    })
                })
                .collect();
            let (flat, lifted): (Vec<Vec3>, Vec<Vec3>) = moved.into_iter().unzip();
            out.contours.push(Contour {
                closed: true,
                hole: k > 0,
                points: flat,
            });
            out.lifted.push(Contour {
                closed: true,
                hole: k > 0,
                points: lifted,
            });
        }
    }
    // The cut section's open contours, as traced (on the slice plane already).
    let cut = sections.iter().min_by(|a, b| {
        (a.0 - slice_height)
            .abs()
            .total_cmp(&(b.0 - slice_height).abs())
    });
    if let Some((_, contours)) = cut {
        for c in contours.iter().filter(|c| !c.closed) {
            out.contours.push(c.clone());
            out.lifted.push(c.clone());
        }
    }
    Some(out)
}

/// A vertex this close to its bounding section (in units of h) is on it: the sections'
/// own vertices are traced onto the surface far more tightly.
const ON_SECTION: Real = 1e-9;

/// Outline vertices per task of [`contain`].
const VERTICES_PER_TASK: usize = 16;

/// The outline vertex `uv` moved in the plane onto the section that bounds the layer
/// there, and that section's height: of `heights`, the one where `uv` lies deepest inside
/// the surface (excess) or farthest outside (deficient), by the first-order distance
/// |g|/|∇g| signed by g. A vertex of the outermost (innermost) section stays where it is
/// (to [`ON_SECTION`]); one of another section, which the polygons' chords let through,
/// and a crossing the boolean added (on a chord of two sections, inside both by up to the
/// chord tolerance) move onto it, by Newton steps on g along its in-plane gradient. A
/// vertex on the wrong side of a section moves onto the one it is deepest on the wrong
/// side of, then, where sections cross (a leaning wall's), onto the next it is still on
/// the wrong side of, up to [`ROUNDS`]. A vertex on the right side of every section but
/// off the bounding one moves onto it too (a deficient intersection's crossings: inside
/// every section, but up to a chord's sag deeper in the part than the sections ask — the
/// bottle of docs/plans.md, 81 layers before, 80 now), but no further than keeps it on the
/// right side of every other ([`BACK_STEPS`]). Where the
/// surface is nearly horizontal (in-plane gradient under a tenth of the whole) or the field
/// cannot be evaluated, the vertex stays, at the height of its nearest section.
fn onto_bounding_section(
    surface: &mut Patch<'_>,
    frame: LayerFrame,
    containment: Containment,
    uv: Point2,
    heights: &[Real],
    on_section: Real,
) -> (Point2, Real) {
    /// Newton steps onto the section.
    const STEPS: usize = 3;
    let sign = if containment == Containment::Deficient {
        -1.0
    } else {
        1.0
    };
    // At a point: (signed distance × sign, height) of the bounding section, the smallest
    // first, and (|signed distance|, height) of the nearest, the smallest first.
    let assess = |surface: &mut Patch<'_>, at: Point2| {
        let mut bounding: Option<(Real, Real)> = None;
        let mut nearest: Option<(Real, Real)> = None;
        for &h in heights {
            let Ok(f) = surface.gradient(frame.to_world(at, h)) else {
                continue;
            };
            let slope = f.gradient.length();
            if !(slope > 0.0 && slope.is_finite()) {
                continue;
            }
            let d = f.g / slope;
            if bounding.is_none_or(|(b, _)| sign * d < b) {
                bounding = Some((sign * d, h));
            }
            if nearest.is_none_or(|(n, _)| d.abs() < n) {
                nearest = Some((d.abs(), h));
            }
        }
        (bounding, nearest)
    };
    let (bounding, nearest) = assess(surface, uv);
    let (Some((depth, h)), Some((_, own))) = (bounding, nearest) else {
        return (uv, heights.first().copied().unwrap_or(0.0));
    };
    if depth.abs() <= on_section {
        // On the bounding section already (a vertex of the outermost section under
        // excess, of the innermost under deficient).
        return (uv, own);
    }
    // Newton steps on g at height `h` from `from`, along its in-plane gradient; `None`
    // where the surface is nearly horizontal or the field cannot be evaluated.
    let onto = |surface: &mut Patch<'_>, from: Point2, h: Real| {
        let mut moved = from;
        for _ in 0..STEPS {
            let f = surface.gradient(frame.to_world(moved, h)).ok()?;
            let [gu, gv] = frame.to_layer(f.gradient);
            let in_plane = gu.hypot(gv);
            if !(in_plane > 0.1 * f.gradient.length()) {
                return None;
            }
            let step = f.g / (in_plane * in_plane);
            moved = [moved[0] - step * gu, moved[1] - step * gv];
        }
        Some(moved)
    };
    let right_side = |b: Option<(Real, Real)>| b.is_some_and(|(d, _)| d >= -on_section);
    if depth < 0.0 {
        // On the wrong side of a section: onto the one it is deepest on the wrong side of;
        // where the sections cross, that can leave it on the wrong side of another, which
        // it then moves onto in turn (further out under excess, further in under deficient).
        let (mut at, mut h) = (uv, h);
        for _ in 0..ROUNDS {
            let Some(moved) = onto(surface, at, h) else {
                return if at == uv { (uv, own) } else { (at, h) };
            };
            match assess(surface, moved).0 {
                Some((d, next)) if d < -on_section => (at, h) = (moved, next),
                _ => return (moved, h),
            }
        }
        return (at, h);
    }
    // On the right side of every section but off the bounding one (a crossing of a
    // deficient intersection, inside both sections by a chord's sag): onto it, but where
    // the sections cross the move can leave another; then only as far as keeps the vertex
    // on the right side of all, by bisection.
    let Some(moved) = onto(surface, uv, h) else {
        return (uv, own);
    };
    if right_side(assess(surface, moved).0) {
        return (moved, h);
    }
    let along = |t: Real| {
        [
            uv[0] + t * (moved[0] - uv[0]),
            uv[1] + t * (moved[1] - uv[1]),
        ]
    };
    let (mut ok, mut bad) = (0.0, 1.0);
    for _ in 0..BACK_STEPS {
        let t = 0.5 * (ok + bad);
        if right_side(assess(surface, along(t)).0) {
            ok = t;
        } else {
            bad = t;
        }
    }
    let at = along(ok);
    let height = assess(surface, at).1.map_or(own, |(_, h)| h);
    (at, height)
}

/// Sections a vertex on their wrong side is moved onto in turn, at most
/// ([`onto_bounding_section`]).
const ROUNDS: usize = 3;

/// Bisection steps back towards a vertex's place when moving it onto its bounding section
/// would put it on the wrong side of another ([`onto_bounding_section`]): to 1/256 of the
/// move.
const BACK_STEPS: usize = 8;

#[cfg(test)]
#[path = "containment_tests.rs"]
mod containment_tests;
