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
    near.sort_by(|a, b| {
        (a.height - height)
            .abs()
            .total_cmp(&(b.height - height).abs())
            .then(a.point.x.total_cmp(&b.point.x))
            .then(a.point.y.total_cmp(&b.point.y))
            .then(a.point.z.total_cmp(&b.point.z))
    });
    near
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
