//! Unoriented normals by Gaussian-weighted PCA (paper §4.1).
//!
//! For each point q: its k nearest neighbours qᵢ, weights θᵢ = exp(−|q−qᵢ|²/h²), the
//! weighted centroid c = Σθᵢqᵢ / Σθᵢ (the paper's formula omits the division by Σθᵢ, which
//! shifts the centroid towards q whenever Σθᵢ ≠ 1), the weighted covariance
//! C = Σθᵢ(qᵢ−c)(qᵢ−c)ᵀ / Σθᵢ, and the eigenvector of C's smallest eigenvalue.

use rayon::prelude::*;

use crate::error::{MlsError, Result};
use crate::limits::Limits;
use crate::math::{Mat3, Real, Vec3, outer, symmetric_eigen};
use crate::spatial::{Neighbor, SpatialIndex};

/// Marks an unused slot of a neighbour list (clouds with fewer than k + 1 points).
pub(super) const NO_NEIGHBOR: u32 = u32::MAX;

/// The k-NN graph of a cloud: `k` neighbour indices per point, the point itself excluded,
/// nearest first, padded with [`NO_NEIGHBOR`].
#[derive(Debug, Clone)]
pub(super) struct KnnGraph {
    pub k: usize,
    pub neighbors: Vec<u32>,
}

impl KnnGraph {
    /// The neighbours of point `i`.
    pub fn of(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        self.neighbors
            .get(i * self.k..(i + 1) * self.k)
            .unwrap_or(&[])
            .iter()
            .take_while(|&&j| j != NO_NEIGHBOR)
            .map(|&j| j as usize)
    }
}

/// Checks the common arguments of the normal functions.
pub(super) fn check_arguments(
    positions: &[Vec3],
    index: &SpatialIndex,
    h: Real,
    k: usize,
) -> Result<()> {
    if positions.len() < 3 {
        return Err(MlsError::TooFewPoints {
            found: positions.len(),
            needed: 3,
        });
    }
    if index.len() != positions.len() {
        return Err(MlsError::invalid(
            "index",
            index.len(),
            format!(
                "the index must be built from the same {} positions",
                positions.len()
            ),
        ));
    }
    if !(h > 0.0 && h.is_finite()) {
        return Err(MlsError::invalid("h", h, "must be positive and finite"));
    }
    if k < 3 {
        return Err(MlsError::invalid(
            "normal_neighbors",
            k,
            "a tangent plane needs at least 3 neighbours; 16 is a good default",
        ));
    }
    check_neighbors(positions.len(), k, &Limits::default())
}

/// Bytes the k-NN graph and the orientation's edge list take per point and neighbour.
pub(crate) const GRAPH_BYTES_PER_EDGE: u64 = 16;

/// Refuses a neighbour count `k` that the cloud of `n` points cannot give (`k ≥ n`, beyond
/// the default 16, which a small cloud simply gives fewer of) or whose k-NN graph would not
/// fit `limits`, before anything is allocated.
///
/// # Errors
/// [`MlsError::InvalidParameter`] naming `normal_neighbors`.
pub(crate) fn check_neighbors(n: usize, k: usize, limits: &Limits) -> Result<()> {
    if k >= n && k > crate::SurfaceOptions::DEFAULT_NORMAL_NEIGHBORS {
        return Err(MlsError::invalid(
            "normal_neighbors",
            k,
            format!(
                "the cloud has only {} other points to be neighbours; 16 is a good default",
                n.saturating_sub(1)
            ),
        ));
    }
    let bytes = (n as u64)
        .saturating_mul(k.min(n) as u64)
        .saturating_mul(GRAPH_BYTES_PER_EDGE);
    if bytes > limits.max_memory {
        return Err(MlsError::invalid(
            "normal_neighbors",
            k,
            format!(
                "the neighbour graph of {n} points × {k} neighbours needs {}, more than the \
                 memory limit of {} (max_memory, --max-memory); 16 is a good default",
                crate::error::human_bytes(bytes),
                crate::error::human_bytes(limits.max_memory)
            ),
        ));
    }
    Ok(())
}

/// Point indices sorted along a Z-order (Morton) curve over the bounding box.
fn morton_order(positions: &[Vec3]) -> Vec<u32> {
    let (lo, hi) = positions.iter().fold(
        (Vec3::splat(Real::INFINITY), Vec3::splat(Real::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let scale = 1023.0 / (hi - lo).max_element().max(Real::MIN_POSITIVE);
    // Spreads the 10 low bits of v to every third bit.
    let spread = |v: u64| {
        let mut x = v & 0x3ff;
        x = (x | (x << 16)) & 0x0300_00ff;
        x = (x | (x << 8)) & 0x0300_f00f;
        x = (x | (x << 4)) & 0x030c_30c3;
        (x | (x << 2)) & 0x0924_9249
    };
    let mut keyed: Vec<(u64, u32)> = positions
        .par_iter()
        .enumerate()
        .map(|(i, p)| {
            let c = ((*p - lo) * scale).max(Vec3::ZERO);
            let key = spread(c.x as u64) | (spread(c.y as u64) << 1) | (spread(c.z as u64) << 2);
            (key, u32::try_from(i).unwrap_or(u32::MAX))
        })
        .collect();
    keyed.par_sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

/// The PCA normal of one neighbourhood and its surface variation λ₀/(λ₀+λ₁+λ₂) (0 on a
/// plane, 1/3 for isotropic scatter), or `None` if the neighbours span no plane (all
/// coincide, or lie on a line).
pub(crate) fn pca_normal(
    p: Vec3,
    neighbors: &[Neighbor],
    positions: &[Vec3],
    inv_h2: Real,
) -> Option<(Vec3, Real)> {
    // Work relative to p: the covariance of far-from-origin clouds keeps its precision.
    let mut weight_sum = 0.0;
    let mut first = Vec3::ZERO;
    for nb in neighbors {
        let w = (-nb.dist2 * inv_h2).exp();
        weight_sum += w;
        first += (*positions.get(nb.index)? - p) * w;
    }
    if weight_sum.is_nan() || weight_sum <= 0.0 {
        return None;
    }
    let centroid = first / weight_sum;
    let mut cov = Mat3::ZERO;
    for nb in neighbors {
        let w = (-nb.dist2 * inv_h2).exp();
        let d = *positions.get(nb.index)? - p - centroid;
        cov += outer(d, d) * w;
    }
    let cov = cov * (1.0 / weight_sum);
    let (values, vectors) = symmetric_eigen(&cov);
    // Degenerate: no second direction of spread (collinear or coincident neighbours).
    if values[2].is_nan() || values[2] <= 0.0 || values[1] <= 1e-12 * values[2] {
        return None;
    }
    let n = vectors[0];
    let variation = values[0].max(0.0) / (values[0].max(0.0) + values[1] + values[2]);
    (n.length_squared() > 0.5).then_some((n, variation))
}

/// PCA normals (unit, sign arbitrary; `Vec3::ZERO` where a neighbourhood is degenerate)
/// and the k-NN graph they were computed on.
pub(super) fn estimate_with_graph(
    positions: &[Vec3],
    index: &SpatialIndex,
    h: Real,
    k: usize,
    smoothing: Option<usize>,
) -> Result<(Vec<Vec3>, KnnGraph)> {
    check_arguments(positions, index, h, k)?;
    let inv_h2 = 1.0 / (h * h);
    // Visit the points in Morton (Z-curve) order: scans and random samples come in any
    // order, and nearby queries one after the other keep the tree and the neighbours in
    // cache (about 2× faster on a shuffled million).
    let order = morton_order(positions);
    let chunks: Vec<(Vec3, Real, Vec<u32>)> = order
        .par_iter()
        .map_init(
            || Vec::with_capacity(k + 1),
            |buf, &i| {
                let i = i as usize;
                let p = positions[i];
                // k + 1: the point is its own nearest neighbour.
                index.k_nearest(p, k + 1, buf);
                let (normal, variation) =
                    pca_normal(p, buf, positions, inv_h2).unwrap_or((Vec3::ZERO, Real::NAN));
                let mut list = vec![NO_NEIGHBOR; k];
                let others = buf.iter().filter(|nb| nb.index != i).take(k);
                for (slot, nb) in list.iter_mut().zip(others) {
                    // Indices fit u32: SpatialIndex refuses larger clouds.
                    *slot = u32::try_from(nb.index).unwrap_or(NO_NEIGHBOR);
                }
                (normal, variation, list)
            },
        )
        .collect();
    let mut neighbors = vec![NO_NEIGHBOR; positions.len() * k];
    let mut normals = vec![Vec3::ZERO; positions.len()];
    let mut variations: Vec<Real> = Vec::with_capacity(positions.len());
    for (&i, (normal, variation, list)) in order.iter().zip(chunks) {
        let i = i as usize;
        normals[i] = normal;
        if variation.is_finite() {
            variations.push(variation);
        }
        neighbors[i * k..(i + 1) * k].copy_from_slice(&list);
    }
    let graph = KnnGraph { k, neighbors };
    let smoothing = smoothing.unwrap_or_else(|| auto_smoothing(&mut variations));
    for _ in 0..smoothing {
        normals = smooth_axes(positions, &normals, &graph, inv_h2, &order);
    }
    Ok((normals, graph))
}

/// Default passes of sign-invariant normal smoothing after the PCA (see
/// [`crate::compute_normals_with`]).
pub const DEFAULT_SMOOTHING_PASSES: usize = 2;

/// Median surface variation above which the automatic choice smooths (see
/// [`crate::compute_normals_with`] with `None`). Measured medians: the Stanford bunny's zippered mesh 0.0025 and
/// its raw range scans 0.0023–0.0027; the can at 2500 points with normal noise σ = 0.005,
/// 0.01, 0.02: 0.0028, 0.0076, 0.025; a 20k-point unit sphere with σ = 0.005: 0.015.
pub const NOISY_VARIATION: Real = 0.005;

/// The automatic number of smoothing passes: [`DEFAULT_SMOOTHING_PASSES`] when the median
/// PCA surface variation λ₀/Σλ shows noise (above [`NOISY_VARIATION`]), else 0, which keeps
/// the rims of sheets thinner than the neighbourhood (the bunny's ears) sharp.
fn auto_smoothing(variations: &mut [Real]) -> usize {
    if variations.is_empty() {
        return DEFAULT_SMOOTHING_PASSES;
    }
    let mid = variations.len() / 2;
    let (_, median, _) = variations.select_nth_unstable_by(mid, Real::total_cmp);
    if *median > NOISY_VARIATION {
        DEFAULT_SMOOTHING_PASSES
    } else {
        0
    }
}

/// One pass of sign-invariant smoothing of unoriented normals over the k-NN graph:
/// nᵢ ← normalize(Σⱼ θᵢⱼ sign(nᵢ·nⱼ) nⱼ) over i and its neighbours.
///
/// With k = 16 the PCA sees a disc of about 2.3 point spacings, too small to average
/// out noise of the order of the spacing (on random sampling a few per cent of those
/// normals are off by more than 60°). Each pass widens the support by one ring of the
/// graph, without mixing the two sheets of a thin wall: their normals share one axis.
/// Degenerate (zero) normals stay zero and do not contribute.
fn smooth_axes(
    positions: &[Vec3],
    normals: &[Vec3],
    graph: &KnnGraph,
    inv_h2: Real,
    order: &[u32],
) -> Vec<Vec3> {
    let smoothed: Vec<Vec3> = order
        .par_iter()
        .map(|&i| {
            let i = i as usize;
            let own = normals[i];
            if own == Vec3::ZERO {
                return own;
            }
            let mut sum = own;
            for j in graph.of(i) {
                let nj = normals[j];
                let w = (-(positions[j] - positions[i]).length_squared() * inv_h2).exp();
                sum += if nj.dot(own) >= 0.0 { nj * w } else { -nj * w };
            }
            sum.try_normalize().unwrap_or(own)
        })
        .collect();
    let mut out = vec![Vec3::ZERO; normals.len()];
    for (&i, n) in order.iter().zip(smoothed) {
        out[i as usize] = n;
    }
    out
}

/// The k-NN graph alone (for orienting normals that came from elsewhere).
pub(super) fn knn_graph(positions: &[Vec3], index: &SpatialIndex, k: usize) -> KnnGraph {
    let mut neighbors = vec![NO_NEIGHBOR; positions.len() * k];
    neighbors.par_chunks_mut(k).enumerate().for_each_init(
        || Vec::with_capacity(k + 1),
        |buf, (i, list)| {
            index.k_nearest(positions[i], k + 1, buf);
            let others = buf.iter().filter(|nb| nb.index != i).take(k);
            for (slot, nb) in list.iter_mut().zip(others) {
                *slot = u32::try_from(nb.index).unwrap_or(NO_NEIGHBOR);
            }
        },
    );
    KnnGraph { k, neighbors }
}

/// Unoriented normals by Gaussian-weighted PCA over each point's `k` nearest neighbours
/// (paper §4.1, with the centroid normalised by Σθ).
///
/// The sign of each normal is arbitrary; see [`crate::orient_normals`]. Where the
/// neighbours span no plane (all coincide or are collinear) the normal is `Vec3::ZERO`.
///
/// # Errors
/// [`MlsError::TooFewPoints`] below 3 points; [`MlsError::InvalidParameter`] if `h` is not
/// positive and finite, `k < 3`, or `index` was built from other positions.
pub fn estimate_unoriented(
    positions: &[Vec3],
    index: &SpatialIndex,
    h: Real,
    k: usize,
) -> Result<Vec<Vec3>> {
    estimate_with_graph(positions, index, h, k, Some(DEFAULT_SMOOTHING_PASSES))
        .map(|(normals, _)| normals)
}
