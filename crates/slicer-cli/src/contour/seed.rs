//! Seeds: surface samples near a slice plane.

use mls_core::{MlsSurface, Real, Vec3};

/// A point on (or near) the surface with its outward normal, used to start a march.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seed {
    /// The point (typically an input point projected onto the MLS surface).
    pub point: Vec3,
    /// Its unit outward normal.
    pub normal: Vec3,
    /// Its height along the build axis.
    pub height: Real,
}

/// The seeds of a surface: its input points with their normals, sorted by height along the
/// unit `axis` (the order [`seeds_near`] needs).
#[must_use]
pub fn surface_seeds(surface: &MlsSurface, axis: Vec3) -> Vec<Seed> {
    let mut seeds: Vec<Seed> = surface
        .positions()
        .iter()
        .zip(surface.point_normals())
        .map(|(p, n)| Seed {
            point: *p,
            normal: *n,
            height: p.dot(axis),
        })
        .collect();
    seeds.sort_by(|a, b| a.height.total_cmp(&b.height));
    seeds
}

/// The seeds within `band` of `height`, nearest the plane first. `sorted` must be sorted
/// by height.
#[must_use]
pub fn seeds_near(sorted: &[Seed], height: Real, band: Real) -> Vec<Seed> {
    let lo = sorted.partition_point(|s| s.height < height - band);
    let hi = sorted.partition_point(|s| s.height <= height + band);
    let mut near: Vec<Seed> = sorted.get(lo..hi).map(<[Seed]>::to_vec).unwrap_or_default();
    nearest_first(&mut near, height);
    near
}

/// The seeds of a surface as [`surface_seeds`] makes them, held as the indices of its
/// points in the order of their heights (4 bytes a point instead of a 56-byte copy of each
/// point and normal: 10 M points, 40 instead of 560 MB); [`SeedOrder::near`] is
/// [`seeds_near`] over [`surface_seeds`], the same seeds in the same order.
#[derive(Debug)]
pub struct SeedOrder<'a> {
    surface: &'a MlsSurface,
    axis: Vec3,
    /// The point indices sorted by height, ties in index order (a stable sort, as
    /// [`surface_seeds`]'s).
    order: Vec<u32>,
}

impl<'a> SeedOrder<'a> {
    /// The points of `surface` in the order of their heights along the unit `axis`.
    #[must_use]
    pub fn new(surface: &'a MlsSurface, axis: Vec3) -> Self {
        let positions = surface.positions();
        // A surface holds at most u32::MAX points (its spatial index numbers them so).
        let count = u32::try_from(positions.len()).unwrap_or(u32::MAX);
        let mut order: Vec<u32> = (0..count).collect();
        let height = |i: u32| positions[i as usize].dot(axis);
        order.sort_by(|&a, &b| height(a).total_cmp(&height(b)));
        Self {
            surface,
            axis,
            order,
        }
    }

    fn height(&self, i: u32) -> Real {
        self.surface.positions()[i as usize].dot(self.axis)
    }

    /// The seeds within `band` of `height`, nearest the plane first ([`seeds_near`]).
    #[must_use]
    pub fn near(&self, height: Real, band: Real) -> Vec<Seed> {
        let lo = self
            .order
            .partition_point(|&i| self.height(i) < height - band);
        let hi = self
            .order
            .partition_point(|&i| self.height(i) <= height + band);
        let (positions, normals) = (self.surface.positions(), self.surface.point_normals());
        let mut near: Vec<Seed> = self
            .order
            .get(lo..hi)
            .unwrap_or_default()
            .iter()
            .map(|&i| {
                let p = positions[i as usize];
                Seed {
                    point: p,
                    normal: normals[i as usize],
                    height: p.dot(self.axis),
                }
            })
            .collect();
        nearest_first(&mut near, height);
        near
    }

    /// The points in height order (the projection baseline's input).
    #[must_use]
    pub fn points(&self) -> Vec<Vec3> {
        let positions = self.surface.positions();
        self.order.iter().map(|&i| positions[i as usize]).collect()
    }

    /// Bytes held (the order: 4 a point).
    #[must_use]
    pub fn memory_bytes(&self) -> usize {
        self.order.capacity() * std::mem::size_of::<u32>()
    }
}

/// Sorts seeds nearest the plane at `height` first (ties by position).
fn nearest_first(near: &mut [Seed], height: Real) {
    near.sort_by(|a, b| {
        (a.height - height)
            .abs()
            .total_cmp(&(b.height - height).abs())
            .then(a.point.x.total_cmp(&b.point.x))
            .then(a.point.y.total_cmp(&b.point.y))
            .then(a.point.z.total_cmp(&b.point.z))
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_selection_is_sorted_by_distance() {
        let seeds: Vec<Seed> = (0..100)
            .map(|i| {
                let z = f64::from(i) * 0.1;
                Seed {
                    point: Vec3::new(0.0, 0.0, z),
                    normal: Vec3::X,
                    height: z,
                }
            })
            .collect();
        let near = seeds_near(&seeds, 5.02, 0.25);
        let heights: Vec<Real> = near.iter().map(|s| s.height).collect();
        assert_eq!(heights.len(), 5);
        assert!((heights[0] - 5.0).abs() < 1e-12);
        assert!(heights.iter().all(|h| (h - 5.02).abs() <= 0.25));
    }
}
