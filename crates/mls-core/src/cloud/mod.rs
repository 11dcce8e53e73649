//! The point cloud, its validation, and its readers and writers.
//!
//! [`PointCloud`] is plain data: positions and, when the scan has them, one normal per
//! point. [`PointCloud::validate`] is the one place where non-finite values and degenerate
//! clouds are caught, so that everything downstream may assume a usable cloud.

mod io;

pub use io::{
    InputFormat, MAX_LINE_BYTES, PlyEncoding, read_cloud, read_cloud_from, write_ply,
    write_ply_file,
};

use crate::error::{MlsError, Result};
use crate::math::{Real, Vec3, outer, symmetric_eigen};

/// An axis-aligned bounding box.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Aabb {
    /// Smallest coordinates.
    pub min: Vec3,
    /// Largest coordinates.
    pub max: Vec3,
}

impl Aabb {
    /// The box's extent along each axis.
    #[must_use]
    pub fn size(&self) -> Vec3 {
        self.max - self.min
    }

    /// Length of the box's diagonal: the model size used for relative tolerances.
    #[must_use]
    pub fn diagonal(&self) -> Real {
        self.size().length()
    }

    /// The box's centre.
    #[must_use]
    pub fn center(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }
}

/// A point cloud: positions and optional per-point normals.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PointCloud {
    /// Point positions, in input units.
    pub positions: Vec<Vec3>,
    /// One normal per point when known (unit length after [`PointCloud::validate`]).
    pub normals: Option<Vec<Vec3>>,
}

impl PointCloud {
    /// A cloud of positions without normals.
    #[must_use]
    pub fn new(positions: Vec<Vec3>) -> Self {
        Self {
            positions,
            normals: None,
        }
    }

    /// A cloud with one normal per position.
    ///
    /// # Errors
    /// [`MlsError::InvalidParameter`] when the two lists differ in length.
    pub fn with_normals(positions: Vec<Vec3>, normals: Vec<Vec3>) -> Result<Self> {
        if positions.len() != normals.len() {
            return Err(MlsError::invalid(
                "normals",
                normals.len(),
                format!(
                    "need exactly one normal per point ({} points)",
                    positions.len()
                ),
            ));
        }
        Ok(Self {
            positions,
            normals: Some(normals),
        })
    }

    /// Number of points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether the cloud has no points.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// The bounding box, or `None` for an empty cloud.
    #[must_use]
    pub fn bbox(&self) -> Option<Aabb> {
        let first = *self.positions.first()?;
        let (min, max) = self
            .positions
            .iter()
            .fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        Some(Aabb { min, max })
    }

    /// Checks that the cloud can carry a surface, and normalises its normals.
    ///
    /// Catches: no points or fewer than `min_points`; NaN or infinite coordinates or normals;
    /// all points identical; all points on one line. Normals of zero length are an error
    /// too (they carry no direction). A planar cloud is accepted: it is a valid surface.
    ///
    /// # Errors
    /// [`MlsError::TooFewPoints`], [`MlsError::NonFiniteCoordinate`],
    /// [`MlsError::DegenerateCloud`].
    pub fn validate(&mut self, min_points: usize) -> Result<()> {
        if self.positions.len() < min_points.max(1) {
            return Err(MlsError::TooFewPoints {
                found: self.positions.len(),
                needed: min_points.max(1),
            });
        }
        if let Some(index) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(MlsError::NonFiniteCoordinate {
                index,
                value: self.positions[index],
            });
        }
        if let Some(normals) = &mut self.normals {
            for (index, n) in normals.iter_mut().enumerate() {
                let len = n.length();
                if !len.is_finite() || len == 0.0 {
                    return Err(MlsError::NonFiniteCoordinate { index, value: *n });
                }
                *n /= len;
            }
        }
        let bbox = self.bbox().ok_or(MlsError::TooFewPoints {
            found: 0,
            needed: 1,
        })?;
        let size = bbox.diagonal();
        let largest = bbox.min.abs().max(bbox.max.abs()).max_element();
        if size <= largest * 1e-12 || size == 0.0 {
            return Err(MlsError::DegenerateCloud {
                reason: format!(
                    "all {} points are at the same place ({})",
                    self.positions.len(),
                    bbox.min
                ),
            });
        }
        // Distance from the principal axis: zero when all points are on one line. Measured
        // on the points, not as an eigenvalue ratio: two small clusters far apart have a
        // second eigenvalue below any fixed fraction of the first, yet are not a line.
        let center = bbox.center();
        let (_, vectors) = symmetric_eigen(&self.covariance(center));
        let axis = vectors[2];
        let off_axis = self
            .positions
            .iter()
            .map(|p| {
                let d = *p - center;
                (d - axis * d.dot(axis)).length()
            })
            .fold(0.0, Real::max);
        if !(off_axis > 1e-9 * size) {
            return Err(MlsError::DegenerateCloud {
                reason: "all points lie on one straight line; a surface needs a 2D spread"
                    .to_string(),
            });
        }
        Ok(())
    }

    fn covariance(&self, about: Vec3) -> crate::math::Mat3 {
        let n = self.positions.len().max(1) as Real;
        let mut c = crate::math::Mat3::ZERO;
        for p in &self.positions {
            let d = *p - about;
            c += outer(d, d);
        }
        c * (1.0 / n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validate_rejects_bad_clouds() {
        let mut empty = PointCloud::default();
        assert!(matches!(
            empty.validate(1),
            Err(MlsError::TooFewPoints { found: 0, .. })
        ));
        let mut nan = PointCloud::new(vec![Vec3::ZERO, Vec3::new(f64::NAN, 0.0, 0.0)]);
        assert!(matches!(
            nan.validate(1),
            Err(MlsError::NonFiniteCoordinate { index: 1, .. })
        ));
        let mut same = PointCloud::new(vec![Vec3::ONE; 10]);
        assert!(matches!(
            same.validate(1),
            Err(MlsError::DegenerateCloud { .. })
        ));
        let mut line = PointCloud::new((0..10).map(|i| Vec3::splat(f64::from(i))).collect());
        assert!(matches!(
            line.validate(1),
            Err(MlsError::DegenerateCloud { .. })
        ));
        let mut plane = PointCloud::new(
            (0..100)
                .map(|i| Vec3::new(f64::from(i % 10), f64::from(i / 10), 0.0))
                .collect(),
        );
        assert!(plane.validate(1).is_ok());
        // Two small clusters far apart: a second eigenvalue of 1e-13 times the first, but
        // a real 3D spread (a regression: this was refused as a line).
        let mut far: Vec<Vec3> = Vec::new();
        for offset in [Vec3::ZERO, Vec3::splat(1e6)] {
            far.extend([Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z].map(|p| p + offset));
        }
        assert!(PointCloud::new(far).validate(1).is_ok());
        let mut far_line = PointCloud::new(
            (0..20)
                .map(|i| Vec3::new(1.0, 2.0, 3.0) * (f64::from(i % 2) * 1e6 + f64::from(i)))
                .collect(),
        );
        assert!(matches!(
            far_line.validate(1),
            Err(MlsError::DegenerateCloud { .. })
        ));
    }

    #[test]
    fn validate_normalises_normals() {
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
        let mut cloud = PointCloud::with_normals(positions, vec![Vec3::Z * 3.0; 3]).unwrap();
        cloud.validate(3).unwrap();
        assert!(
            cloud
                .normals
                .unwrap()
                .iter()
                .all(|n| (*n - Vec3::Z).length() < 1e-15)
        );
    }
}
