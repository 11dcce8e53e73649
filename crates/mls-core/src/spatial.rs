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

    /// Bytes the tree holds, as kiddo lays it out: each point's coordinates and its `u32`
    /// index in the leaves, and one split value a bucket of 32 (kiddo does not report its
    /// allocations; this is its layout's size, not a measurement).
    #[must_use]
    pub const fn memory_bytes(&self) -> usize {
        self.len * (std::mem::size_of::<[Real; 3]>() + std::mem::size_of::<u32>())
            + (self.len / 32 + 1) * std::mem::size_of::<Real>()
    }

    /// Builds the tree. Positions must be finite (see `PointCloud::validate`).
    ///
    /// # Errors
    /// [`crate::MlsError::TooFewPoints`] for an empty slice and
    /// [`crate::MlsError::InvalidParameter`] past [`Self::MAX_POINTS`].
    pub fn new(positions: &[Vec3]) -> crate::Result<Self> {
        Self::check_len(positions.len())?;
        let raw: Vec<[Real; 3]> = positions.iter().map(Vec3::to_array).collect();
        Ok(Self {
            tree: ImmutableKdTree::new_from_slice(&raw),
            len: positions.len(),
        })
    }

    /// [`SpatialIndex::new`] over positions the caller gives up and gets back, unchanged:
    /// without the copy of every position `new` makes for kiddo (24 bytes a point, 240 MB
    /// at 10 M points, alive while the tree is built). The vector is re-typed in place to
    /// kiddo's `[f64; 3]` and back (the same layout: the standard library reuses the
    /// allocation), so the only memory added is the tree's own.
    ///
    /// # Errors
    /// As [`SpatialIndex::new`].
    pub fn from_positions(positions: Vec<Vec3>) -> crate::Result<(Self, Vec<Vec3>)> {
        Self::check_len(positions.len())?;
        let len = positions.len();
        let raw: Vec<[Real; 3]> = positions.into_iter().map(|p| p.to_array()).collect();
        let tree = ImmutableKdTree::new_from_slice(&raw);
        let positions = raw.into_iter().map(Vec3::from_array).collect();
        Ok((Self { tree, len }, positions))
    }

    fn check_len(len: usize) -> crate::Result<()> {
        if len == 0 {
            return Err(crate::MlsError::TooFewPoints {
                found: 0,
                needed: 1,
            });
        }
        if len > Self::MAX_POINTS {
            return Err(crate::MlsError::invalid(
                "points",
                len,
                "at most 4 294 967 295 points per cloud; subsample the scan",
            ));
        }
        Ok(())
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
    thin_on_grid_by(points.len(), &|i| points[i], cell)
}

/// [`thin_on_grid`] over the `count` points `point(0)`, `point(1)`, …
pub(crate) fn thin_on_grid_by(
    count: usize,
    point: &(dyn Fn(usize) -> Vec3 + Sync),
    cell: Real,
) -> Vec<usize> {
    // The cells packed into one u64 when the grid spans fewer than 2²¹ cells a side (any
    // cloud of fewer than about 10¹³ occupied cells): a third of the bytes of the three
    // i64s per entry of the set (10 M points: 75 instead of 210 MB), the same cells.
    let mut kept: Vec<usize> = match CellKey::for_points(count, point, cell) {
        Some(key) => {
            let mut seen = std::collections::HashSet::new();
            (0..count)
                .filter(|&i| seen.insert(key.of(point(i))))
                .collect()
        }
        None => {
            let mut seen = std::collections::HashSet::new();
            (0..count)
                .filter(|&i| seen.insert(grid_cell(point(i), cell)))
                .collect()
        }
    };
    kept.shrink_to_fit();
    kept
}

/// Grid cells of one cloud packed into a `u64` (21 bits an axis, from the lowest cell), in
/// the order of the cells' `(x, y, z)` tuples.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CellKey {
    cell: Real,
    lowest: (i64, i64, i64),
}

impl CellKey {
    const BITS: u32 = 21;

    /// The packing for `points` on a grid of side `cell`, or `None` when their cells span
    /// 2²¹ or more along an axis (or no points).
    pub(crate) fn for_points(
        count: usize,
        point: &(dyn Fn(usize) -> Vec3 + Sync),
        cell: Real,
    ) -> Option<Self> {
        if count == 0 {
            return None;
        }
        let first = grid_cell(point(0), cell);
        let (lo, hi) = (0..count).fold((first, first), |(lo, hi), i| {
            let c = grid_cell(point(i), cell);
            (
                (lo.0.min(c.0), lo.1.min(c.1), lo.2.min(c.2)),
                (hi.0.max(c.0), hi.1.max(c.1), hi.2.max(c.2)),
            )
        });
        let fits = |a: i64, b: i64| b.checked_sub(a).is_some_and(|d| d < 1 << Self::BITS);
        (fits(lo.0, hi.0) && fits(lo.1, hi.1) && fits(lo.2, hi.2))
            .then_some(Self { cell, lowest: lo })
    }

    /// The key of the cell holding `p` (a point of the cloud the packing was made for).
    pub(crate) fn of(&self, p: Vec3) -> u64 {
        let c = grid_cell(p, self.cell);
        // Within [0, 2²¹) for the cloud's points (checked in `for_points`).
        let part = |v: i64, lo: i64| v.wrapping_sub(lo) as u64;
        (part(c.0, self.lowest.0) << (2 * Self::BITS))
            | (part(c.1, self.lowest.1) << Self::BITS)
            | part(c.2, self.lowest.2)
    }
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
