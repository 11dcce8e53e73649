//! [`SpatialIndex`]: our k-d tree, a thin wrapper over kiddo's immutable tree.
//!
//! No kiddo type appears in the public API, so a kiddo upgrade touches this file only.
//! Queries write into a caller-owned buffer so hot loops do not allocate per call.

use std::num::NonZeroUsize;

use kiddo::SquaredEuclidean;
use kiddo::immutable::float::kdtree::ImmutableKdTree;
use rayon::prelude::*;

use crate::math::{Real, Vec3};

/// A neighbour found by a query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neighbor {
    /// Index of the point in the cloud the index was built from.
    pub index: usize,
    /// Squared distance from the query point.
    pub dist2: Real,
}

/// A k-d tree over a fixed set of positions.
pub struct SpatialIndex {
    tree: ImmutableKdTree<Real, u32, 3, 32>,
    len: usize,
}

impl std::fmt::Debug for SpatialIndex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpatialIndex")
            .field("len", &self.len)
            .finish_non_exhaustive()
    }
}

impl SpatialIndex {
    /// Largest number of points one index holds (indices are stored as `u32`).
    pub const MAX_POINTS: usize = u32::MAX as usize;

    /// Builds the tree. Positions must be finite (see `PointCloud::validate`).
    ///
    /// # Errors
    /// [`crate::MlsError::TooFewPoints`] for an empty slice and
    /// [`crate::MlsError::InvalidParameter`] past [`Self::MAX_POINTS`].
    pub fn new(positions: &[Vec3]) -> crate::Result<Self> {
        if positions.is_empty() {
            return Err(crate::MlsError::TooFewPoints {
                found: 0,
                needed: 1,
            });
        }
        if positions.len() > Self::MAX_POINTS {
            return Err(crate::MlsError::invalid(
                "points",
                positions.len(),
                "at most 4 294 967 295 points per cloud; subsample the scan",
            ));
        }
        let raw: Vec<[Real; 3]> = positions.iter().map(Vec3::to_array).collect();
        Ok(Self {
            tree: ImmutableKdTree::new_from_slice(&raw),
            len: positions.len(),
        })
    }

    /// Number of indexed points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the index is empty (never, once built).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The `k` nearest points to `p`, nearest first, written into `out` (cleared first).
    pub fn k_nearest(&self, p: Vec3, k: usize, out: &mut Vec<Neighbor>) {
        out.clear();
        let Some(k) = NonZeroUsize::new(k.min(self.len)) else {
            return;
        };
        let found = self.tree.nearest_n::<SquaredEuclidean>(&p.to_array(), k);
        out.extend(found.into_iter().map(|n| Neighbor {
            index: n.item as usize,
            dist2: n.distance,
        }));
    }

    /// All points within distance `radius` of `p`, in no particular order, written into
    /// `out` (cleared first).
    pub fn within_radius(&self, p: Vec3, radius: Real, out: &mut Vec<Neighbor>) {
        out.clear();
        let found = self
            .tree
            .within_unsorted::<SquaredEuclidean>(&p.to_array(), radius * radius);
        out.extend(found.into_iter().map(|n| Neighbor {
            index: n.item as usize,
            dist2: n.distance,
        }));
    }

    /// The nearest point to `p`.
    #[must_use]
    pub fn nearest(&self, p: Vec3) -> Neighbor {
        let n = self.tree.nearest_one::<SquaredEuclidean>(&p.to_array());
        Neighbor {
            index: n.item as usize,
            dist2: n.distance,
        }
    }
}

/// Typical point spacing: the median distance from a point to its nearest other point,
/// over an evenly spread subset of at most `max_samples` points.
///
/// The median, not the mean, so that duplicate points and far outliers do not move it.
/// Returns 0 only if every sampled point has a duplicate.
#[must_use]
pub fn point_spacing(index: &SpatialIndex, positions: &[Vec3], max_samples: usize) -> Real {
    let stride = (positions.len() / max_samples.max(1)).max(1);
    // In parallel: the median of the same set, whatever the order collected.
    let mut dists: Vec<Real> = positions
        .par_iter()
        .step_by(stride)
        .map_init(
            || Vec::with_capacity(2),
            |buf, p| {
                index.k_nearest(*p, 2, buf);
                buf.get(1).map(|n| n.dist2.sqrt())
            },
        )
        .flatten()
        .collect();
    if dists.is_empty() {
        return 0.0;
    }
    let mid = dists.len() / 2;
    let (_, median, _) = dists.select_nth_unstable_by(mid, Real::total_cmp);
    *median
}

/// Spacing from local density: `sqrt(π r_k² / k)` with `r_k` the distance to the `k`-th
/// nearest neighbour, i.e. the side of the square of surface each point owns; the median
/// over an evenly spread subset of at most `max_samples` points.
///
/// Unlike the nearest-neighbour distance ([`point_spacing`]) this does not shrink on
/// random (clumpy) sampling: on a plane of density ρ it is `1/√ρ` whatever the pattern.
#[must_use]
pub fn density_spacing(
    index: &SpatialIndex,
    positions: &[Vec3],
    k: usize,
    max_samples: usize,
) -> Real {
    let k = k.clamp(2, index.len().max(2));
    let stride = (positions.len() / max_samples.max(1)).max(1);
    // In parallel: the median of the same set, whatever the order collected.
    let mut spacings: Vec<Real> = positions
        .par_iter()
        .step_by(stride)
        .map_init(
            || Vec::with_capacity(k + 1),
            |buf, p| {
                // k + 1 because the point itself is its own nearest neighbour.
                index.k_nearest(*p, k + 1, buf);
                let found = buf.len().checked_sub(1)?;
                let last = buf.last()?;
                (found > 0).then(|| (std::f64::consts::PI * last.dist2 / found as Real).sqrt())
            },
        )
        .flatten()
        .collect();
    if spacings.is_empty() {
        return 0.0;
    }
    let mid = spacings.len() / 2;
    let (_, median, _) = spacings.select_nth_unstable_by(mid, Real::total_cmp);
    *median
}

/// The cell of the cubic grid of side `cell` that holds `p`.
#[must_use]
pub fn grid_cell(p: Vec3, cell: Real) -> (i64, i64, i64) {
    (
        (p.x / cell).floor() as i64,
        (p.y / cell).floor() as i64,
        (p.z / cell).floor() as i64,
    )
}

/// Thins `points` on a cubic grid of side `cell`: the index of the first point of each
/// occupied cell, in increasing order (so the result does not depend on threads).
#[must_use]
pub fn thin_on_grid(points: &[Vec3], cell: Real) -> Vec<usize> {
    let mut seen = std::collections::HashSet::new();
    (0..points.len())
        .filter(|&i| seen.insert(grid_cell(points[i], cell)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize, step: Real) -> Vec<Vec3> {
        (0..n * n)
            .map(|i| Vec3::new((i % n) as Real * step, (i / n) as Real * step, 0.0))
            .collect()
    }

    #[test]
    fn radius_query_matches_brute_force() {
        let pts = grid(30, 0.1);
        let index = SpatialIndex::new(&pts).unwrap();
        let q = Vec3::new(1.23, 1.71, 0.05);
        let mut out = Vec::new();
        index.within_radius(q, 0.35, &mut out);
        let mut got: Vec<usize> = out.iter().map(|n| n.index).collect();
        got.sort_unstable();
        let want: Vec<usize> = (0..pts.len())
            .filter(|&i| pts[i].distance(q) <= 0.35)
            .collect();
        assert_eq!(got, want);
        for n in &out {
            assert!((n.dist2 - pts[n.index].distance_squared(q)).abs() < 1e-12);
        }
    }

    #[test]
    fn k_nearest_is_sorted_and_exact() {
        let pts = grid(20, 1.0);
        let index = SpatialIndex::new(&pts).unwrap();
        let mut out = Vec::new();
        index.k_nearest(Vec3::new(5.2, 5.1, 0.0), 5, &mut out);
        assert_eq!(out.len(), 5);
        assert_eq!(out[0].index, 5 * 20 + 5);
        assert!(out.windows(2).all(|w| w[0].dist2 <= w[1].dist2));
        index.k_nearest(Vec3::ZERO, 1000, &mut out);
        assert_eq!(out.len(), 400);
    }

    #[test]
    fn density_spacing_of_a_grid_and_of_random_points() {
        let pts = grid(100, 0.01);
        let index = SpatialIndex::new(&pts).unwrap();
        let s = density_spacing(&index, &pts, 16, 1000);
        assert!((s - 0.01).abs() < 0.0015, "{s}");
        // Random points of the same density: nearest-neighbour spacing halves, this not.
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as Real / (1u64 << 53) as Real
        };
        let pts: Vec<Vec3> = (0..10_000)
            .map(|_| Vec3::new(next(), next(), 0.0))
            .collect();
        let index = SpatialIndex::new(&pts).unwrap();
        let s = density_spacing(&index, &pts, 16, 2000);
        assert!((s - 0.01).abs() < 0.0015, "{s}");
        assert!(point_spacing(&index, &pts, 2000) < 0.6 * s);
    }

    #[test]
    fn spacing_of_a_grid() {
        let pts = grid(50, 0.02);
        let index = SpatialIndex::new(&pts).unwrap();
        assert!((point_spacing(&index, &pts, 1000) - 0.02).abs() < 1e-12);
    }
}
