//! Statistical outlier removal: drop the points that are far from their neighbours.
//!
//! For each point, the mean distance to its `k` nearest neighbours; over the cloud, the
//! mean μ and standard deviation σ of those; a point whose mean distance exceeds
//! μ + n·σ is dropped (PCL's `StatisticalOutlierRemoval`), and μ and σ are estimated again
//! over the points kept, for [`OutlierFilter::rounds`] rounds (far outliers inflate σ in
//! the first round).
//!
//! Measured (k = 16, n = 3; `mlsslice info FILE --outliers`): a 3000-point unit sphere with
//! 300 uniform outliers in a 6-unit cube: 273 outliers removed in 2 rounds (161 in 1, 299
//! in 4), no sphere point; the clean sphere: none; an i.i.d. random noisy sphere of 20 000:
//! 71 (0.4%); the bunny's `bun_zipper.ply`: 832 of 35 947 (2.3%; 543 in 1 round) and the
//! range scan `bun000.ply`: 1463 of 40 256 (3.6%; 659 in 1 round), mostly sparse borders. Isolated returns (spray, dust,
//! multipath) have large neighbour distances and go; points on the surface, whose
//! neighbours are about one spacing away, stay. Optional: the MLS surface itself tolerates
//! noise, but an outlier far from the data makes a tiny spurious surface patch of its own.
//!
//! Caveats: a scan's border points have somewhat larger distances than interior points and
//! are the first good points to go when n is small; a dense *cluster* of outliers is not
//! isolated and stays.

use rayon::prelude::*;

use crate::cloud::PointCloud;
use crate::error::{MlsError, Result};
use crate::math::Real;
use crate::spatial::SpatialIndex;

/// Parameters of [`remove_outliers`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutlierFilter {
    /// Neighbours per point for the mean distance (k).
    pub neighbors: usize,
    /// Threshold in standard deviations above the mean (n).
    pub std_ratio: Real,
    /// Estimates of μ and σ (at least 1): the first over every point, each further one
    /// over the points the previous cut kept. More rounds remove more of a heavy outlier
    /// fraction, and more of a real scan's sparse borders.
    pub rounds: usize,
}

impl OutlierFilter {
    /// Default k: 16 neighbours.
    pub const DEFAULT_NEIGHBORS: usize = 16;
    /// Most neighbours accepted: far above any useful count, low enough that the per-thread
    /// neighbour lists stay small whatever the option says.
    pub const MAX_NEIGHBORS: usize = 10_000;
    /// Default n: 3 standard deviations.
    pub const DEFAULT_STD_RATIO: Real = 3.0;
    /// Default rounds: 2.
    pub const DEFAULT_ROUNDS: usize = 2;
}

impl Default for OutlierFilter {
    fn default() -> Self {
        Self {
            neighbors: Self::DEFAULT_NEIGHBORS,
            std_ratio: Self::DEFAULT_STD_RATIO,
            rounds: Self::DEFAULT_ROUNDS,
        }
    }
}

/// What [`remove_outliers`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutlierReport {
    /// Points kept.
    pub kept: usize,
    /// Points dropped.
    pub removed: usize,
    /// Mean of the mean neighbour distance over the points kept (μ, last round).
    pub mean: Real,
    /// Its standard deviation (σ).
    pub std_dev: Real,
    /// The cut: μ + n·σ.
    pub threshold: Real,
}

/// Drops the points whose mean distance to their `k` nearest neighbours exceeds μ + n·σ
/// (see the module docs). Normals, when present, are kept with their points.
///
/// # Errors
/// [`MlsError::InvalidParameter`] for `neighbors` = 0 or `std_ratio` not a positive finite
/// number; [`MlsError::TooFewPoints`] for a cloud of at most `neighbors` points;
/// [`MlsError::NonFiniteCoordinate`] for a NaN or infinite position.
pub fn remove_outliers(
    cloud: &PointCloud,
    filter: &OutlierFilter,
) -> Result<(PointCloud, OutlierReport)> {
    let k = filter.neighbors;
    if k == 0 {
        return Err(MlsError::invalid(
            "neighbors",
            k,
            "give at least 1 neighbour (16 is typical)",
        ));
    }
    if !(filter.std_ratio.is_finite() && filter.std_ratio > 0.0) {
        return Err(MlsError::invalid(
            "std_ratio",
            filter.std_ratio,
            "the threshold is a positive number of standard deviations (2 to 3 is typical)",
        ));
    }
    if k > OutlierFilter::MAX_NEIGHBORS {
        return Err(MlsError::invalid(
            "neighbors",
            k,
            format!(
                "at most {} neighbours are used for the outlier statistics; 16 is typical",
                OutlierFilter::MAX_NEIGHBORS
            ),
        ));
    }
    let positions = &cloud.positions;
    if positions.len() <= k {
        return Err(MlsError::TooFewPoints {
            found: positions.len(),
            needed: k + 1,
        });
    }
    if let Some(index) = positions.iter().position(|p| !p.is_finite()) {
        return Err(MlsError::NonFiniteCoordinate {
            index,
            value: positions[index],
        });
    }
    let index = SpatialIndex::new(positions)?;
    let distances: Vec<Real> = positions
        .par_iter()
        .enumerate()
        .map_init(Vec::new, |found, (i, p)| {
            index.k_nearest(*p, k + 1, found);
            let sum: Real = found
                .iter()
                .filter(|n| n.index != i)
                .take(k)
                .map(|n| n.dist2.sqrt())
                .sum();
            sum / k as Real
        })
        .collect();
    // The outliers inflate σ (10% of far points can double it), which lets many of them
    // pass: recompute μ and σ over the points kept so far, a few rounds, until the cut
    // settles.
    let mut keep = vec![true; distances.len()];
    let (mut mean, mut std_dev, mut threshold) = (0.0, 0.0, Real::INFINITY);
    for _ in 0..filter.rounds.max(1) {
        let kept: Vec<Real> = distances
            .iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(d, _)| *d)
            .collect();
        let n = kept.len().max(1) as Real;
        mean = kept.iter().sum::<Real>() / n;
        std_dev = (kept.iter().map(|d| (d - mean).powi(2)).sum::<Real>() / n).sqrt();
        let cut = mean + filter.std_ratio * std_dev;
        let settled = cut >= threshold;
        threshold = cut.min(threshold);
        if settled {
            break;
        }
        keep = distances.iter().map(|d| *d <= threshold).collect();
    }
    let pick = |values: &[crate::math::Vec3]| {
        values
            .iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(v, _)| *v)
            .collect::<Vec<_>>()
    };
    let filtered = PointCloud {
        positions: pick(positions),
        normals: cloud.normals.as_deref().map(pick),
    };
    let kept = filtered.positions.len();
    Ok((
        filtered,
        OutlierReport {
            kept,
            removed: positions.len() - kept,
            mean,
            std_dev,
            threshold,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;
    use crate::synth;

    #[test]
    fn far_points_go_surface_points_stay() {
        let mut cloud = synth::sphere(3000, 1.0, synth::Sampling::QuasiUniform);
        let clean = cloud.len();
        let far: Vec<Vec3> = (0..300)
            .map(|i| {
                let t = f64::from(i);
                Vec3::new((t * 0.37).sin(), (t * 0.71).cos(), (t * 0.13).sin()) * 3.0
            })
            .filter(|p| p.length() > 1.3)
            .collect();
        let outliers = far.len();
        cloud.positions.extend(&far);
        if let Some(normals) = &mut cloud.normals {
            normals.extend(std::iter::repeat_n(Vec3::Z, outliers));
        }
        let (kept, report) = remove_outliers(&cloud, &OutlierFilter::default()).unwrap();
        assert_eq!(report.kept + report.removed, clean + outliers);
        // Every sphere point stays; most outliers go.
        let on_sphere = kept
            .positions
            .iter()
            .filter(|p| (p.length() - 1.0).abs() < 1e-9)
            .count();
        assert_eq!(on_sphere, clean);
        assert!(
            report.removed * 10 >= outliers * 8,
            "{report:?} of {outliers}"
        );
        assert_eq!(kept.normals.as_ref().map(Vec::len), Some(kept.len()));
    }

    #[test]
    fn bad_parameters_are_typed_errors() {
        let cloud = synth::sphere(100, 1.0, synth::Sampling::QuasiUniform);
        let f = |neighbors, std_ratio| OutlierFilter {
            neighbors,
            std_ratio,
            ..OutlierFilter::default()
        };
        assert!(matches!(
            remove_outliers(&cloud, &f(0, 3.0)),
            Err(MlsError::InvalidParameter { .. })
        ));
        for bad in [0.0, -1.0, Real::NAN, Real::INFINITY] {
            assert!(matches!(
                remove_outliers(&cloud, &f(16, bad)),
                Err(MlsError::InvalidParameter { .. })
            ));
        }
        assert!(matches!(
            remove_outliers(&cloud, &f(100, 3.0)),
            Err(MlsError::TooFewPoints { .. })
        ));
        let mut nan = cloud.clone();
        nan.positions[5].x = Real::NAN;
        assert!(matches!(
            remove_outliers(&nan, &f(16, 3.0)),
            Err(MlsError::NonFiniteCoordinate { index: 5, .. })
        ));
    }

    #[test]
    fn absurd_neighbour_counts_are_refused_before_allocating() {
        let cloud = synth::sphere(100, 1.0, synth::Sampling::QuasiUniform);
        let filter = OutlierFilter {
            neighbors: 1_000_000_000,
            ..OutlierFilter::default()
        };
        let err = remove_outliers(&cloud, &filter).unwrap_err();
        assert!(
            matches!(
                err,
                MlsError::InvalidParameter {
                    name: "neighbors",
                    ..
                }
            ),
            "{err}"
        );
        assert!(err.to_string().contains("at most 10000"), "{err}");
    }
}
