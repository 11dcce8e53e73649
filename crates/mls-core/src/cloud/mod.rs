//! The point cloud, its validation, and its readers and writers.
//!
//! [`PointCloud`] is plain data: positions and, when the scan has them, one normal per
//! point. [`PointCloud::validate`] is the one place where non-finite values and degenerate
//! clouds are caught, so that everything downstream may assume a usable cloud.

mod io;

pub use io::{
    Band, BandRead, InputFormat, MAX_LINE_BYTES, PlyEncoding, filter_whole, read_cloud,
    read_cloud_from, read_cloud_from_with, read_cloud_in_band, read_cloud_with,
    read_conf_in_memory, write_ply, write_ply_file,
};

use crate::error::{MlsError, Result};
use crate::math::{Real, Vec3, outer, short, short_vec, symmetric_eigen};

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
            let extent = (bbox.max - bbox.min).max_element();
            let reason = if extent > 0.0 {
                // Distinct, but the differences are lost in squares and products (1e-300
                // apart: the squared distances underflow) or in the coordinates' own
                // rounding.
                format!(
                    "the {} points are distinct but all within {} of each other (around {}), \
                     closer than the floating-point resolution allows the surface to use; \
                     scale the cloud (e.g. to millimetres) or check the export's units",
                    self.positions.len(),
                    short(extent),
                    short_vec(bbox.min)
                )
            } else {
                format!(
                    "all {} points are at the same place ({})",
                    self.positions.len(),
                    short_vec(bbox.min)
                )
            };
            return Err(MlsError::DegenerateCloud { reason });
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

    /// Merges exact duplicates (the same position, bit for bit; −0 and +0 alike) into the
    /// first of each in input order, which takes the mean of their normals (its own where
    /// they cancel). Returns how many points were removed.
    ///
    /// Duplicates carry no geometry, but they fool every estimate made from the nearest
    /// neighbours: on a sphere whose points were each written three times, the 16 nearest
    /// are about 5 distinct ones, the spacing reads 0.55 of the true one, the automatic h
    /// falls below the spacing and 160 of 164 contours came out open. Scans merged without
    /// care and meshes exported vertex per face have them.
    pub fn remove_duplicates(&mut self) -> usize {
        use rayon::prelude::*;
        let key = |p: Vec3| {
            // +0.0 makes −0 and +0 one key.
            let [x, y, z] = [p.x + 0.0, p.y + 0.0, p.z + 0.0].map(f64::to_bits);
            [x, y, z]
        };
        let hash = |k: [u64; 3]| {
            k.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
                (h ^ b).wrapping_mul(0x0100_0000_01b3).rotate_left(29)
            })
        };
        let n = self.positions.len();
        let Ok(count) = u32::try_from(n) else {
            return 0; // (clouds this large are refused by the spatial index anyway)
        };
        let mut order: Vec<(u64, u32)> = (0..count)
            .into_par_iter()
            .map(|i| (hash(key(self.positions[i as usize])), i))
            .collect();
        order.par_sort_unstable();
        // Within a run of equal hashes, the points of equal keys join the first (the
        // lowest index: the runs are sorted by index).
        let mut first_of: Vec<u32> = Vec::new();
        let mut removed = 0;
        for run in order.chunk_by(|a, b| a.0 == b.0).filter(|r| r.len() > 1) {
            for (j, &(_, i)) in run.iter().enumerate() {
                let k = key(self.positions[i as usize]);
                let Some(&(_, first)) = run
                    .get(..j)
                    .unwrap_or_default()
                    .iter()
                    .find(|(_, f)| key(self.positions[*f as usize]) == k)
                else {
                    continue;
                };
                if first_of.is_empty() {
                    first_of = (0..count).collect();
                }
                // `first` is a first of its key (an earlier match would have been found).
                first_of[i as usize] = first;
                removed += 1;
            }
        }
        if removed == 0 {
            return 0;
        }
        let kept = |i: usize| first_of.get(i).is_none_or(|&f| f as usize == i);
        if let Some(normals) = &mut self.normals {
            // Each first copy sums its copies' normals (which stay as they were).
            let own = normals.clone();
            for (i, &f) in first_of.iter().enumerate() {
                if f as usize != i {
                    normals[f as usize] += own[i];
                }
            }
            for (i, n) in normals.iter_mut().enumerate().filter(|(i, _)| kept(*i)) {
                *n = n.try_normalize().unwrap_or(own[i]);
            }
            let mut i = 0;
            normals.retain(|_| {
                i += 1;
                kept(i - 1)
            });
        }
        let mut i = 0;
        self.positions.retain(|_| {
            i += 1;
            kept(i - 1)
        });
        removed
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
    fn exact_duplicates_merge_into_their_first_copy() {
        let (a, b, c) = (
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(0.0, -0.0, 5.0),
        );
        let near = Vec3::new(1.0, 2.0, 3.0 + 1e-15);
        let positions = vec![a, b, a, near, Vec3::new(0.0, 0.0, 5.0), a, c];
        let normals = vec![
            Vec3::X,
            Vec3::Z,
            Vec3::Y,
            Vec3::Z,
            Vec3::X,
            Vec3::Y,
            Vec3::Z,
        ];
        let mut cloud = PointCloud::with_normals(positions, normals).unwrap();
        // a three times, c twice (−0 and +0 alike); `near` differs in the last bit: kept.
        assert_eq!(cloud.remove_duplicates(), 3);
        assert_eq!(cloud.positions, vec![a, b, near, Vec3::new(0.0, 0.0, 5.0)]);
        let normals = cloud.normals.as_ref().unwrap();
        // a: the mean of X, Y, Y; c: of X and Z.
        let mean = (Vec3::X + 2.0 * Vec3::Y).normalize();
        assert!((normals[0] - mean).length() < 1e-15, "{}", normals[0]);
        assert_eq!(normals[1], Vec3::Z);
        assert_eq!(normals[2], Vec3::Z);
        assert!((normals[3] - (Vec3::X + Vec3::Z).normalize()).length() < 1e-15);
        // Nothing to merge: nothing changes.
        let before = cloud.clone();
        assert_eq!(cloud.remove_duplicates(), 0);
        assert_eq!(cloud, before);
        // Opposite normals cancel: the first keeps its own.
        let mut opposite = PointCloud::with_normals(vec![a, a], vec![Vec3::X, -Vec3::X]).unwrap();
        assert_eq!(opposite.remove_duplicates(), 1);
        assert_eq!(opposite.normals.unwrap(), vec![Vec3::X]);
    }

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
