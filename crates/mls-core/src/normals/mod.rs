//! Normals for clouds that have none: Gaussian-weighted PCA (paper §4.1), then a
//! consistent outward orientation along a minimum spanning tree (Hoppe 1992).

use crate::error::{MlsError, Result};
use crate::math::{Real, Vec3};
use crate::spatial::SpatialIndex;

/// Oriented normals and what the orientation found.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalEstimate {
    /// One unit normal per point, oriented outward.
    pub normals: Vec<Vec3>,
    /// Connected components of the k-NN graph, each oriented from its own seed.
    pub components: usize,
}

/// Estimates and orients normals.
///
/// # Errors
/// Placeholder until the normals module lands.
pub fn compute_normals(
    positions: &[Vec3],
    _index: &SpatialIndex,
    _h: Real,
    _k: usize,
) -> Result<NormalEstimate> {
    Err(MlsError::Internal(format!(
        "normal estimation for {} points is not implemented yet",
        positions.len()
    )))
}
