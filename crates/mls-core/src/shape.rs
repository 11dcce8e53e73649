//! Does a cloud look like a surface? [`MlsSurface::cloud_shape`] → [`CloudShape`].
//!
//! Two cheap figures that tell a slicer its input cannot be a part:
//!
//! - the PCA *surface variation* λ₀/(λ₀+λ₁+λ₂) of each point's neighbourhood (its k nearest
//!   neighbours, Gaussian-weighted with h, as for the normals): about 0 where the points lie
//!   on a surface, 1/3 for isotropic scatter. Measured medians: the Stanford bunny 0.0025,
//!   the can with normal noise σ = 0.02 at 2500 points 0.025 (`normals::NOISY_VARIATION`);
//!   a 500-point 3D Gaussian blob about 0.2 (`shape` tests). A cloud whose neighbourhoods
//!   are above [`SCATTERED_VARIATION`] nearly everywhere is a blob, not a surface;
//! - the largest distance of a point from the cloud's best-fit plane (the smallest
//!   principal axis of all points), in point spacings: about 0 for a flat patch, a sheet
//!   with no inside.

use crate::field::MlsSurface;
use crate::math::{Mat3, Real, Vec3, outer, symmetric_eigen};
use crate::normals::pca_normal;

/// Surface variation above which a neighbourhood is counted as scattered rather than on a
/// surface: four times the noisiest real surface measured (the noisy can, 0.025).
pub const SCATTERED_VARIATION: Real = 0.1;

/// What [`MlsSurface::cloud_shape`] measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CloudShape {
    /// Neighbourhoods measured (every point, or an even subsample of 2000).
    pub sampled: usize,
    /// Median surface variation of those neighbourhoods.
    pub median_variation: Real,
    /// Fraction of them with variation above [`SCATTERED_VARIATION`].
    pub scattered_fraction: Real,
    /// Largest distance of a point from the cloud's best-fit plane, in units of the point
    /// spacing ([`MlsSurface::spacing`]).
    pub plane_deviation: Real,
}

impl MlsSurface {
    /// How much the cloud looks like a surface; see the module docs. Costs one k-NN query
    /// and a 3×3 eigen-decomposition for each of at most 2000 points, and one pass over all.
    #[must_use]
    pub fn cloud_shape(&self) -> CloudShape {
        const MAX_SAMPLES: usize = 2000;
        let positions = self.positions();
        let n = positions.len();
        let stride = n.div_ceil(MAX_SAMPLES).max(1);
        let k = self.options().normal_neighbors.max(3);
        let inv_h2 = 1.0 / (self.h() * self.h());
        let mut buf = Vec::with_capacity(k + 1);
        let mut variations: Vec<Real> = Vec::with_capacity(n / stride + 1);
        for p in positions.iter().step_by(stride) {
            self.index().k_nearest(*p, k + 1, &mut buf);
            if let Some((_, v)) = pca_normal(*p, &buf, positions, inv_h2)
                && v.is_finite()
            {
                variations.push(v);
            }
        }
        let sampled = variations.len();
        variations.sort_by(Real::total_cmp);
        let median_variation = variations.get(sampled / 2).copied().unwrap_or(Real::NAN);
        #[allow(clippy::cast_precision_loss)] // counts far below 2^52
        let scattered_fraction = if sampled == 0 {
            Real::NAN
        } else {
            variations
                .iter()
                .filter(|v| **v > SCATTERED_VARIATION)
                .count() as Real
                / sampled as Real
        };
        CloudShape {
            sampled,
            median_variation,
            scattered_fraction,
            plane_deviation: plane_deviation(positions) / self.spacing(),
        }
    }
}

/// Largest distance of a point from the least-squares plane of all points.
fn plane_deviation(positions: &[Vec3]) -> Real {
    let Some(&origin) = positions.first() else {
        return 0.0;
    };
    #[allow(clippy::cast_precision_loss)]
    let count = positions.len() as Real;
    // Relative to the first point: the covariance of far-from-origin clouds keeps its
    // precision.
    let centroid = positions.iter().map(|p| *p - origin).sum::<Vec3>() / count;
    let mut cov = Mat3::ZERO;
    for p in positions {
        let d = *p - origin - centroid;
        cov += outer(d, d);
    }
    let (_, axes) = symmetric_eigen(&(cov * (1.0 / count)));
    let normal = axes[0];
    positions
        .iter()
        .map(|p| (*p - origin - centroid).dot(normal).abs())
        .fold(0.0, Real::max)
}

#[cfg(test)]
mod tests {
    use rand::{Rng as _, SeedableRng as _};
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution as _, StandardNormal};

    use crate::synth::{self, Sampling};
    use crate::{MlsSurface, PointCloud, SurfaceOptions, Vec3};

    #[test]
    fn a_sphere_is_a_surface_a_blob_is_not_a_plane_is_flat() {
        let sphere = MlsSurface::new(
            synth::sphere(5000, 1.0, Sampling::Random(3)),
            &SurfaceOptions::default(),
        )
        .unwrap();
        let s = sphere.cloud_shape();
        assert!(s.median_variation < 0.01, "{s:?}");
        assert!(s.scattered_fraction < 0.01, "{s:?}");
        assert!(s.plane_deviation > 10.0, "{s:?}");

        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let blob: Vec<Vec3> = (0..500)
            .map(|_| {
                let mut c = || -> f64 { StandardNormal.sample(&mut rng) };
                Vec3::new(c(), c(), c())
            })
            .collect();
        let blob = MlsSurface::new(PointCloud::new(blob), &SurfaceOptions::default()).unwrap();
        let b = blob.cloud_shape();
        assert!(b.median_variation > 0.15, "{b:?}");
        assert!(b.scattered_fraction > 0.9, "{b:?}");

        // 400 coplanar points on a tilted plane.
        let (u, v) = (Vec3::new(1.0, 0.0, 1.0).normalize(), Vec3::Y);
        let plane: Vec<Vec3> = (0..400)
            .map(|_| u * rng.random_range(-1.0..1.0) + v * rng.random_range(-1.0..1.0))
            .collect();
        let plane = MlsSurface::new(PointCloud::new(plane), &SurfaceOptions::default()).unwrap();
        let p = plane.cloud_shape();
        assert!(p.plane_deviation < 1e-6, "{p:?}");
        assert!(p.median_variation < 1e-6, "{p:?}");
    }
}
