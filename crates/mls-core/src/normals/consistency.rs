//! Whether given normals agree with their neighbours: a cloud whose normals point in and
//! out at random (a bad export, every other scan line flipped) makes an MLS surface with
//! no closed section, slowly.
//!
//! One k-NN pass (over at most `MAX_CHECKED_POINTS` points spread over the cloud) counts
//! the neighbour pairs whose normals point clearly opposite ways (nᵢ·nⱼ < −½) although the
//! two points are on one sheet. The two sides of a thin wall (a bunny's ear, a glass) are
//! close together with opposite normals too, legitimately; they are told apart by where
//! each point lies relative to the other's normal: outward normals of a wall point away
//! from each other, so the offset d = pⱼ − pᵢ runs against both,
//! d·(nᵢ − nⱼ) < −`GAP_RATIO`·|d|·|nᵢ − nⱼ|. Two neighbours on one smooth sheet, one of
//! them flipped, have d·(nᵢ − nⱼ) ≈ 0 (exactly 0 on a sphere), and count as disagreeing.

use rayon::prelude::*;

use crate::math::{Real, Vec3};
use crate::spatial::SpatialIndex;

/// Neighbours per point of the check.
pub const CHECK_NEIGHBORS: usize = 8;

/// Most points whose neighbours are checked (evenly strided over larger clouds).
pub const MAX_CHECKED_POINTS: usize = 50_000;

/// Fraction of disagreeing neighbour pairs above which the normals are re-oriented: 10%.
/// Clean scans measure well under 1% (sharp edges, noise); randomly flipped normals 50%.
pub const INCONSISTENT_FRACTION: Real = 0.1;

/// How clearly a pair of opposite normals must face away from each other to be taken for
/// the two sides of a gap (see the module docs).
pub const GAP_RATIO: Real = 0.2;

/// What the normal check found and did: see [`crate::MlsSurface::normals_reoriented`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalsReport {
    /// Fraction of the neighbour pairs checked whose normals disagree (0 to 1).
    pub disagreeing: Real,
    /// Neighbour pairs checked.
    pub pairs: usize,
    /// Normals whose sign the re-orientation flipped.
    pub flipped: usize,
}

impl NormalsReport {
    /// A one-line warning for a user: what was found, what was done, what to do.
    #[must_use]
    pub fn message(&self) -> String {
        format!(
            "the input's normals are inconsistent: {:.0}% of neighbouring points have normals \
             pointing opposite ways; they were re-oriented along a spanning tree ({} flipped). \
             Check the export, or recompute them from the points (--recompute-normals)",
            100.0 * self.disagreeing,
            self.flipped
        )
    }
}

/// The fraction of neighbour pairs whose normals disagree (see the module docs), and the
/// number of pairs checked. `normals` must be unit and `index` built from `positions`.
pub(crate) fn disagreement(
    positions: &[Vec3],
    normals: &[Vec3],
    index: &SpatialIndex,
) -> (Real, usize) {
    let n = positions.len().min(normals.len());
    if n < 2 {
        return (0.0, 0);
    }
    let stride = n.div_ceil(MAX_CHECKED_POINTS).max(1);
    let (bad, pairs) = (0..n)
        .into_par_iter()
        .step_by(stride)
        .map_init(Vec::new, |found, i| {
            let (Some(&p), Some(&ni)) = (positions.get(i), normals.get(i)) else {
                return (0usize, 0usize);
            };
            index.k_nearest(p, CHECK_NEIGHBORS + 1, found);
            let mut bad = 0;
            let mut pairs = 0;
            for nb in found.iter().filter(|nb| nb.index != i) {
                let (Some(&q), Some(&nj)) = (positions.get(nb.index), normals.get(nb.index)) else {
                    continue;
                };
                pairs += 1;
                if ni.dot(nj) >= -0.5 {
                    continue;
                }
                let d = q - p;
                let dn = ni - nj;
                let gap = d.dot(dn) < -GAP_RATIO * d.length() * dn.length();
                if !gap {
                    bad += 1;
                }
            }
            (bad, pairs)
        })
        .reduce(|| (0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
    if pairs == 0 {
        return (0.0, 0);
    }
    #[allow(clippy::cast_precision_loss)] // a fraction
    let fraction = bad as Real / pairs as Real;
    (fraction, pairs)
}
