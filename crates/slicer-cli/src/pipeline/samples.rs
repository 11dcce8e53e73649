//! The planning samples: input points thinned on a grid, moved onto the surface, with
//! their normal and vertical curvature.

use super::*;

/// The planning samples: input points thinned on a grid of `cell`, moved onto the surface
/// by two Newton steps along ∇g, with the exact normal there and the vertical curvature by
/// the surface's estimator ([`MlsSurface::curvature_estimator`]).
/// Samples that moved more than h/2, or are not within 10⁻³ h of the surface after the
/// steps, are dropped.
///
/// The extreme points along the axis are always kept, so the plan covers the whole part.
#[must_use]
pub fn surface_samples(surface: &MlsSurface, axis: Vec3, cell: Real) -> Vec<(Vec3, SurfaceSample)> {
    surface_samples_and_field(surface, axis, cell).0
}

/// [`surface_samples`], and the [`CurvatureField`] their curvature came from (`None` for
/// the closed form, evaluated at each sample), for the march to reuse.
#[must_use]
pub fn surface_samples_and_field(
    surface: &MlsSurface,
    axis: Vec3,
    cell: Real,
) -> (Vec<(Vec3, SurfaceSample)>, Option<CurvatureField>) {
    let (samples, field, _) = surface_samples_reporting(surface, axis, cell, &Silent);
    (samples, field)
}

/// Edge of the blocks of planning samples that share one neighbour query, in units of h.
pub(crate) const SAMPLE_BLOCK: Real = 2.0;

/// [`surface_samples_and_field`], telling `progress` how many samples are done; also the
/// number of thinned points tried (those that did not become samples were dropped).
pub(crate) fn surface_samples_reporting(
    surface: &MlsSurface,
    axis: Vec3,
    cell: Real,
    progress: &dyn Progress,
) -> (Vec<(Vec3, SurfaceSample)>, Option<CurvatureField>, usize) {
    /// Samples between two progress reports.
    const REPORT_EVERY: usize = 4096;
    let positions = surface.positions();
    let mut indices = mls_core::thin_on_grid(positions, cell);
    let by_height =
        |a: &usize, b: &usize| positions[*a].dot(axis).total_cmp(&positions[*b].dot(axis));
    if let (Some(lo), Some(hi)) = (
        (0..positions.len()).min_by(by_height),
        (0..positions.len()).max_by(by_height),
    ) {
        indices.push(lo);
        indices.push(hi);
    }
    indices.sort_unstable();
    indices.dedup();
    let total = indices.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    // A robust estimator gives the curvature below; the first pass then needs only g and
    // ∇g at the sample (its normal and validity), not the Hessian.
    let robust = matches!(
        surface.curvature_estimator(),
        CurvatureEstimator::Quadric { .. } | CurvatureEstimator::Smoothed { .. }
    );
    // Samples are evaluated in blocks of nearby samples sharing one neighbour query (a
    // patch around the block: every evaluation within reach sees exactly the neighbours a
    // fresh query would), in the order of `indices` whatever the threads.
    let block = SAMPLE_BLOCK * surface.h();
    // The samples by block: their slots in `indices` (4 bytes each, the block recomputed
    // where needed, not stored), sorted by (block, slot): as (block, point index), since
    // `indices` is increasing.
    let block_of = |k: u32| mls_core::grid_cell(positions[indices[k as usize]], block);
    // `indices` holds at most one entry a point, and the points are at most u32::MAX.
    let slots = u32::try_from(total).unwrap_or(u32::MAX);
    let mut by_block: Vec<u32> = (0..slots).collect();
    by_block.sort_unstable_by(|&a, &b| block_of(a).cmp(&block_of(b)).then(a.cmp(&b)));
    let groups: Vec<&[u32]> = by_block
        .chunk_by(|&a, &b| block_of(a) == block_of(b))
        .collect();
    // The block's centre is within half a diagonal of its points, which move by at most h/2.
    let reach = (0.5 * 3.0f64.sqrt() * block) + 0.5 * surface.h();
    let one_sample = |patch: &mut mls_core::Patch<'_>, i: usize| -> Option<(Vec3, SurfaceSample)> {
        let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        if n.is_multiple_of(REPORT_EVERY) {
            progress.samples_done(n, total);
        }
        let mut x = positions[i];
        for _ in 0..2 {
            let mls_core::FieldGradient {
                g, gradient: grad, ..
            } = patch.gradient(x).ok()?;
            let len2 = grad.length_squared();
            if !(len2 > 0.0) {
                return None;
            }
            x -= grad * (g / len2);
        }
        // A sample that ran far from its point (near a scan's edge the field's slope
        // fades) is not a surface sample of this point.
        if x.distance(positions[i]) > 0.5 * surface.h() {
            return None;
        }
        let (normal, kappa) = if robust {
            let s = patch.gradient(x).ok()?;
            if !surface.is_valid_gradient_root(&s)
                || s.g.abs() > 1e-3 * surface.h() * s.gradient.length()
            {
                return None;
            }
            let len = s.gradient.length();
            if !(len > 0.0 && len.is_finite()) {
                return None;
            }
            (s.gradient / len, Real::NAN)
        } else {
            let s = patch.sample(x).ok()?;
            if !surface.is_valid_root(&s) || s.g.abs() > 1e-3 * surface.h() * s.gradient.length() {
                return None;
            }
            let kappa = s.vertical_curvature(axis)?;
            if !kappa.is_finite() {
                return None;
            }
            (s.surface_normal()?, kappa)
        };
        Some((
            x,
            SurfaceSample {
                height: x.dot(axis),
                normal,
                vertical_curvature: kappa,
            },
        ))
    };
    // First the points on the surface, with the closed-form curvature (NaN for now with a
    // robust estimator). Each sample goes to its slot in one array of the samples (made
    // once, at its size): the blocks run in batches of about BATCH samples, whose results
    // wait in short lists until they are put in place (no list of all the samples with
    // their indices, which the sort then copied: 10 M points, 530 MB at once).
    const BATCH: usize = 1 << 16;
    let unset = (
        Vec3::ZERO,
        SurfaceSample {
            height: 0.0,
            normal: Vec3::ZERO,
            vertical_curvature: 0.0,
        },
    );
    let mut samples: Vec<(Vec3, SurfaceSample)> = vec![unset; total];
    let mut found = vec![false; total];
    let mut rest: &[&[u32]] = &groups;
    while !rest.is_empty() {
        let mut take = 0;
        let mut held = 0;
        while take < rest.len() && (take == 0 || held + rest[take].len() <= BATCH) {
            held += rest[take].len();
            take += 1;
        }
        let (batch, later) = rest.split_at(take);
        rest = later;
        let done: Vec<Vec<(u32, (Vec3, SurfaceSample))>> = batch
            .par_iter()
            // One task per block (their costs vary with the points they hold).
            .with_max_len(1)
            .map(|group| {
                let Some(&first) = group.first() else {
                    return Vec::new();
                };
                let cell = block_of(first);
                let corner = Vec3::new(cell.0 as Real, cell.1 as Real, cell.2 as Real) * block;
                let mut patch = surface.patch(corner + Vec3::splat(0.5 * block), reach);
                group
                    .iter()
                    .filter_map(|&k| one_sample(&mut patch, indices[k as usize]).map(|s| (k, s)))
                    .collect()
            })
            .collect();
        for (k, sample) in done.into_iter().flatten() {
            samples[k as usize] = sample;
            found[k as usize] = true;
        }
    }
    drop(groups);
    drop(by_block);
    drop(indices);
    // The samples kept, in the order of their points.
    let mut k = 0;
    samples.retain(|_| {
        k += 1;
        found[k - 1]
    });
    drop(found);
    samples.shrink_to_fit();
    // Then, for a robust estimator, its curvature: sampled once on a coarser grid (at the
    // samples, whose normals are known) and transported to each sample (evaluated at the
    // sample itself where the field cannot answer; the closed form where the fit is
    // degenerate).
    let field = if robust {
        let at = |i: usize| (samples[i].0, samples[i].1.normal);
        CurvatureField::for_surface_points_with_normals(surface, samples.len(), &at)
    } else {
        None
    };
    if let Some(field) = &field {
        samples.par_iter_mut().for_each(|(x, sample)| {
            let kappa = match field.at(*x, sample.normal) {
                Some(c) => c.vertical_curvature(axis),
                None => surface.sample(*x).ok().and_then(|s| {
                    field
                        .curvature(surface, &s)
                        .and_then(|c| c.vertical_curvature(axis))
                        .filter(|k| k.is_finite())
                        .or_else(|| s.vertical_curvature(axis))
                }),
            };
            if let Some(kappa) = kappa.filter(|k| k.is_finite()) {
                sample.vertical_curvature = kappa;
            }
        });
        // A sample with no finite curvature at all (pathological) is dropped, as the first
        // pass drops it for the closed form.
        samples.retain(|(_, s)| s.vertical_curvature.is_finite());
    }
    (samples, field, total)
}
