//! Normals for clouds that have none: Gaussian-weighted PCA (paper §4.1), then a
//! consistent outward orientation along a minimum spanning tree (Hoppe 1992).
//!
//! - [`compute_normals`]: both steps, sharing one k-NN graph; what `MlsSurface::new` calls.
//! - [`estimate_unoriented`]: the PCA normals alone (arbitrary signs), in `estimate.rs`.
//! - [`orient_normals`]: orientation of given unoriented normals, in `orient.rs`.
//! - [`NormalsReport`]: the check of given normals against their neighbours (one k-NN
//!   pass; `consistency.rs`), which `MlsSurface::new` runs and acts on.
//!
//! Plain nearest-neighbour flooding (the paper's sketch) flips across thin parts; the
//! spanning tree propagates along the most reliable edges first, and its edge cost also
//! penalises edges that leave the tangent plane (`orient::TANGENT_WEIGHT`), which
//! keeps the two sheets of a thin wall apart. Measured accuracy: `docs/normals.md`.

use crate::error::Result;
use crate::math::{Real, Vec3};
use crate::spatial::SpatialIndex;

/// Whether given normals agree with their neighbours.
mod consistency;
/// Gaussian-weighted PCA normals.
mod estimate;
/// Minimum-spanning-tree orientation.
mod orient;

pub(crate) use consistency::disagreement;
pub use consistency::{INCONSISTENT_FRACTION, NormalsReport};
pub use estimate::estimate_unoriented;
pub(crate) use estimate::{check_neighbors, pca_normal};
pub use orient::{DisjointSets, Orientation};

/// Oriented normals and what the orientation found.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalEstimate {
    /// One unit normal per point, oriented outward.
    pub normals: Vec<Vec3>,
    /// Connected components of the k-NN graph, each oriented from its own seed.
    pub components: usize,
    /// The seed point of each component (its largest-x point).
    pub seeds: Vec<usize>,
    /// PCA normals whose sign the orientation flipped.
    pub flipped: usize,
    /// Points whose neighbours span no plane (coincident or collinear): they took the
    /// normal of their spanning-tree parent.
    pub degenerate: usize,
}

/// Estimates normals by Gaussian-weighted PCA over each point's `k` nearest neighbours
/// (weights exp(−d²/h²)) and orients them outward along a minimum spanning tree of the
/// k-NN graph, each connected component from its own seed.
///
/// `index` must be built from `positions`. Typical values: `k` = 16
/// ([`crate::SurfaceOptions::DEFAULT_NORMAL_NEIGHBORS`]), `h` = the MLS scale.
///
/// # Errors
/// [`crate::MlsError::TooFewPoints`] below 3 points; [`crate::MlsError::InvalidParameter`]
/// if `h` is not positive and finite, `k < 3`, or `index` does not match `positions`.
pub fn compute_normals(
    positions: &[Vec3],
    index: &SpatialIndex,
    h: Real,
    k: usize,
) -> Result<NormalEstimate> {
    compute_normals_with(positions, index, h, k, Some(DEFAULT_SMOOTHING_PASSES))
}

/// [`compute_normals`] with `smoothing` passes of sign-invariant smoothing of the PCA axes
/// over the k-NN graph before orientation ([`compute_normals`] uses
/// [`DEFAULT_SMOOTHING_PASSES`] = 2). Smoothing halves the angular error under noise of the
/// order of the spacing; on clean scans with sheets thinner than the neighbourhood (the
/// bunny's ears) it tilts the rim normals, and 0 passes keeps the MLS surface closed there.
/// `None` chooses from the data: 2 passes when the median PCA surface variation exceeds
/// [`NOISY_VARIATION`], else 0.
///
/// # Errors
/// As [`compute_normals`].
pub fn compute_normals_with(
    positions: &[Vec3],
    index: &SpatialIndex,
    h: Real,
    k: usize,
    smoothing: Option<usize>,
) -> Result<NormalEstimate> {
    let (mut normals, graph) = estimate::estimate_with_graph(positions, index, h, k, smoothing)?;
    let orientation = orient::orient_with_graph(positions, &mut normals, &graph)?;
    Ok(NormalEstimate {
        normals,
        components: orientation.components,
        seeds: orientation.seeds,
        flipped: orientation.flipped,
        degenerate: orientation.filled,
    })
}

/// Orients given unit normals (signs arbitrary) consistently outward over the `k`-NN graph
/// of `positions`; see [`compute_normals`]. Zero normals take their tree parent's.
///
/// # Errors
/// As [`compute_normals`] (`h` is not used), and [`crate::MlsError::InvalidParameter`] if
/// `normals` and `positions` differ in length.
pub fn orient_normals(
    positions: &[Vec3],
    index: &SpatialIndex,
    normals: &mut [Vec3],
    k: usize,
) -> Result<Orientation> {
    estimate::check_arguments(positions, index, 1.0, k)?;
    let graph = estimate::knn_graph(positions, index, k);
    orient::orient_with_graph(positions, normals, &graph)
}

pub use estimate::{DEFAULT_SMOOTHING_PASSES, NOISY_VARIATION};

#[cfg(test)]
mod consistency_tests;
#[cfg(test)]
mod tests;
