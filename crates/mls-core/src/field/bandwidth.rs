//! Choosing h from the data: the leave-one-out error of the surface at a trial scale.
//!
//! For a trial h and an input point qⱼ, the surface is evaluated at qⱼ from all the other
//! points (qⱼ left out of the sums) and the point's distance to it is estimated to first
//! order, |g₋ⱼ(qⱼ)| / |∇g₋ⱼ(qⱼ)|. Over many points, the mean square of that distance is
//! the noise variance plus the surface's own error at that h (bias² from smoothing features
//! away, variance from averaging too few noisy points): the classical cross-validation
//! estimate of a smoother's error (Stone 1974; for kernel regression, Härdle 1990). Its
//! minimum over h is the scale where the two balance: large on noisy data, small on clean
//! data with fine features.

use super::MlsSurface;
use super::kernel::Near;
use crate::error::{MlsError, Result};
use crate::math::{Real, Vec3};
use crate::options::SurfaceOptions;

/// The leave-one-out error of the surface at one trial scale
/// ([`MlsSurface::leave_one_out`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeaveOneOut {
    /// The trial scale h.
    pub h: Real,
    /// Root mean square of the left-out points' distances to the surface of the others
    /// (first order: |g| / |∇g|), over the points where the field is defined.
    pub rms: Real,
    /// Points where the field of the others is undefined (too few neighbours) or the
    /// distance exceeds h (a point off the data: an outlier, or a sheet thinner than h).
    /// They count as h in `rms` and `median`.
    pub failed: usize,
    /// Median of the left-out points' distances (robust to the few points at features
    /// the trial h smooths away).
    pub median: Real,
    /// Points evaluated.
    pub points: usize,
}

impl MlsSurface {
    /// The leave-one-out error at the trial scale `h` (a fixed Gaussian scale, cut off at
    /// the surface's cutoff × `h`), over at most `max_points` input points spread evenly over
    /// the cloud; see the module docs. The normals are the surface's.
    #[must_use]
    pub fn leave_one_out(&self, h: Real, max_points: usize) -> LeaveOneOut {
        let n = self.positions.len();
        let stride = (n / max_points.max(1)).max(1);
        let alpha = 1.0 / (h * h);
        let radius = self.options.cutoff * h;
        let indices: Vec<usize> = (0..n).step_by(stride).collect();
        let residuals: Vec<Option<Real>> = {
            use rayon::prelude::*;
            indices
                .par_iter()
                .map_init(
                    || (Vec::new(), Vec::new()),
                    |(found, near), &j| self.left_out_distance(j, alpha, radius, found, near),
                )
                .collect()
        };
        let mut sum = 0.0;
        let mut failed = 0;
        let mut sorted = Vec::with_capacity(residuals.len());
        for r in &residuals {
            let d = match r {
                Some(d) if *d <= h => *d,
                _ => {
                    failed += 1;
                    h
                }
            };
            sum += d * d;
            sorted.push(d);
        }
        sorted.sort_unstable_by(Real::total_cmp);
        LeaveOneOut {
            h,
            rms: (sum / residuals.len().max(1) as Real).sqrt(),
            failed,
            median: sorted.get(sorted.len() / 2).copied().unwrap_or(Real::NAN),
            points: residuals.len(),
        }
    }

    /// |g₋ⱼ(qⱼ)| / |∇g₋ⱼ(qⱼ)| at scale α = 1/h², `None` where undefined (`found` and
    /// `near` are scratch buffers, reused across the points of one thread).
    fn left_out_distance(
        &self,
        j: usize,
        alpha: Real,
        radius: Real,
        found: &mut Vec<crate::spatial::Neighbor>,
        near: &mut Vec<Near>,
    ) -> Option<Real> {
        let x = *self.positions.get(j)?;
        self.index.within_radius(x, radius, found);
        if !self.others_into(j, x, found, alpha, radius, near) {
            return None;
        }
        let f = self.gradient_near(near, x).ok()?;
        let len = f.gradient.length();
        (len > 0.0 && f.g.is_finite()).then(|| f.g.abs() / len)
    }

    /// The neighbours of input point `j` at `x` among `found`, without `j` itself (nor its
    /// duplicates: a copy of the point is no other data) and within `radius`, weighted at
    /// the fixed scale α; `None` for fewer than six.
    fn others(
        &self,
        j: usize,
        x: Vec3,
        found: &[crate::spatial::Neighbor],
        alpha: Real,
        radius: Real,
    ) -> Option<Vec<Near>> {
        let mut near = Vec::new();
        self.others_into(j, x, found, alpha, radius, &mut near)
            .then_some(near)
    }

    /// [`MlsSurface::others`] into `near` (cleared first); whether there are six or more.
    fn others_into(
        &self,
        j: usize,
        x: Vec3,
        found: &[crate::spatial::Neighbor],
        alpha: Real,
        radius: Real,
        near: &mut Vec<Near>,
    ) -> bool {
        near.clear();
        near.extend(
            found
                .iter()
                .filter(|nb| nb.index != j && nb.dist2 > 0.0 && nb.dist2 <= radius * radius)
                .map(|nb| Near {
                    r: x - self.positions[nb.index],
                    theta: (-alpha * nb.dist2).exp(),
                    v: self.normals[nb.index],
                    alpha,
                }),
        );
        near.len() >= 6
    }
}

/// The surface's offset from a point at one trial scale, with the spread of the weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScaleOffset {
    /// The trial scale.
    pub h: Real,
    /// The signed first-order distance g/|∇g| from the point to the surface of the other
    /// points at that scale.
    pub offset: Real,
    /// √(Σθ²)/Σθ: the noise of a weighted mean of the neighbours, per unit of noise.
    pub spread: Real,
}

impl MlsSurface {
    /// The offsets of input point `j` from the surface of the other points at each trial
    /// scale of `hs` (ascending), `None` where undefined (one neighbour query at the largest
    /// scale).
    #[must_use]
    pub fn offsets_at_scales(&self, j: usize, hs: &[Real]) -> Vec<Option<ScaleOffset>> {
        let Some(&x) = self.positions.get(j) else {
            return vec![None; hs.len()];
        };
        let h_max = hs.iter().copied().fold(0.0, Real::max);
        let mut found = Vec::new();
        self.index
            .within_radius(x, self.options.cutoff * h_max, &mut found);
        hs.iter()
            .map(|&h| {
                let near = self.others(j, x, &found, 1.0 / (h * h), self.options.cutoff * h)?;
                let f = self.gradient_near(&near, x).ok()?;
                let len = f.gradient.length();
                let (w, w2) = near
                    .iter()
                    .fold((0.0, 0.0), |(a, b), n| (a + n.theta, b + n.theta * n.theta));
                (len > 0.0 && f.g.is_finite() && w > 0.0).then(|| ScaleOffset {
                    h,
                    offset: f.g / len,
                    spread: w2.sqrt() / w,
                })
            })
            .collect()
    }
}

impl MlsSurface {
    /// Most input points at which the data-driven scale is chosen ([`crate::Scale::FromData`]).
    const DATA_SCALE_SAMPLES: usize = 20_000;
    /// Each input point takes the mean chosen scale of this many nearest of them.
    const DATA_SCALE_NEIGHBORS: usize = 16;

    /// The ladder of trial scales of [`crate::Scale::FromData`]: from `min_factor` to
    /// `max_factor` spacings in steps of half a spacing up to 4, then of one.
    fn scale_ladder(&self, min_factor: Real, max_factor: Real) -> Vec<Real> {
        let mut factors = Vec::new();
        let mut f = min_factor;
        while f < max_factor - 1e-9 {
            factors.push(f);
            f += if f < 4.0 { 0.5 } else { 1.0 };
        }
        factors.push(max_factor);
        factors.into_iter().map(|f| f * self.spacing).collect()
    }

    /// The largest scale of `ladder` at input point `j` whose offset agrees with those of
    /// every smaller scale within `confidence` noise widths (σ̂ = `noise`): the
    /// intersection of confidence intervals. At least the first scale.
    fn intersection_of_confidence_intervals(
        &self,
        j: usize,
        ladder: &[Real],
        noise: Real,
        confidence: Real,
    ) -> Real {
        let (mut lo, mut hi) = (Real::NEG_INFINITY, Real::INFINITY);
        let mut chosen = ladder.first().copied().unwrap_or(self.h);
        for offset in self.offsets_at_scales(j, ladder) {
            let Some(o) = offset else { break };
            // The noise of the fitted surface's position, a weighted mean of noisy points:
            // σ̂ √Σθ² / Σθ; a sphere fit's is about twice that of a mean (measured on the
            // noisy cans), which the factor 2 allows for.
            let half = confidence * 2.0 * noise * o.spread;
            lo = lo.max(o.offset - half);
            hi = hi.min(o.offset + half);
            if lo > hi {
                break;
            }
            chosen = o.h;
        }
        chosen
    }

    /// Replaces the surface's scale by the data-driven one of [`crate::Scale::FromData`]: per-point
    /// hᵢ (αᵢ = 1/hᵢ²), the reported h their median, the cutoff at the largest.
    pub(super) fn adopt_data_scale(
        &mut self,
        min_factor: Real,
        max_factor: Real,
        confidence: Real,
    ) {
        use rayon::prelude::*;
        let ladder = self.scale_ladder(min_factor, max_factor);
        let noise = self.leave_one_out(2.0 * self.spacing, 4000).rms;
        let n = self.positions.len();
        let stride = n.div_ceil(Self::DATA_SCALE_SAMPLES).max(1);
        let samples: Vec<usize> = (0..n).step_by(stride).collect();
        let chosen: Vec<Real> = samples
            .par_iter()
            .map(|&j| self.intersection_of_confidence_intervals(j, &ladder, noise, confidence))
            .collect();
        let sample_points: Vec<Vec3> = samples.iter().map(|&j| self.positions[j]).collect();
        let Ok(index) = crate::spatial::SpatialIndex::new(&sample_points) else {
            return;
        };
        let (hs, median, h_max) = self.smoothed_scales(&index, Self::DATA_SCALE_NEIGHBORS, &chosen);
        if !(median > 0.0 && h_max.is_finite()) {
            return;
        }
        self.alphas = super::Alphas::PerPoint(hs.iter().map(|h| 1.0 / (h * h)).collect());
        self.adaptive = true;
        self.h = median;
        self.cutoff_radius = self.options.cutoff * h_max;
    }
}

impl MlsSurface {
    /// The noise of the cloud: the leave-one-out error at 2 × spacing (see the module docs;
    /// at that scale the surface's own error is small against the noise of scans).
    #[must_use]
    pub fn noise_estimate(&self) -> Real {
        self.leave_one_out(2.0 * self.spacing, 4000).rms
    }

    /// The h of [`crate::Scale::FromNoise`]: clamp(2.5 (σ̂ / (reference × s))^⅓, min, max) × s.
    pub(super) fn noise_scale(&self, reference: Real, min_factor: Real, max_factor: Real) -> Real {
        let ratio = self.noise_estimate() / (reference * self.spacing);
        let factor = SurfaceOptions::DEFAULT_AUTO_FACTOR * ratio.max(0.0).cbrt();
        // Not above the largest h a surface accepts (half the model's size).
        (factor.clamp(min_factor, max_factor) * self.spacing).min(0.5 * self.bbox.diagonal())
    }

    /// Each point's h, the mean of the `k` nearest samples' (`index` is over the samples,
    /// `sample_h` their h), and the median and the largest of them (NaN and 0 for no
    /// points): how both adaptive rules spread the h found at samples over the cloud.
    fn smoothed_scales(
        &self,
        index: &crate::spatial::SpatialIndex,
        k: usize,
        sample_h: &[Real],
    ) -> (Vec<Real>, Real, Real) {
        use rayon::prelude::*;
        let hs: Vec<Real> = self
            .positions
            .par_iter()
            .map_init(Vec::new, |found, p| {
                index.k_nearest(*p, k, found);
                let sum: Real = found.iter().filter_map(|nb| sample_h.get(nb.index)).sum();
                sum / found.len().max(1) as Real
            })
            .collect();
        let mut sorted = hs.clone();
        let mid = sorted.len() / 2;
        let median = if sorted.is_empty() {
            Real::NAN
        } else {
            *sorted.select_nth_unstable_by(mid, Real::total_cmp).1
        };
        let h_max = hs.iter().copied().fold(0.0, Real::max);
        (hs, median, h_max)
    }

    /// One scale h for every point.
    pub(super) fn set_uniform_scale(&mut self, h: Real) {
        self.alphas = super::Alphas::uniform(h, self.positions.len());
        self.adaptive = false;
        self.h = h;
        self.cutoff_radius = self.options.cutoff * h;
    }
}

impl MlsSurface {
    /// Most input points at which the local error is measured ([`crate::Scale::Local`]).
    const LOCAL_SAMPLES: usize = 20_000;
    /// The local error is the root mean square over this many nearest of those points.
    const LOCAL_ERROR_NEIGHBORS: usize = 32;
    /// Each input point takes the mean scale of this many nearest of those points.
    const LOCAL_SCALE_NEIGHBORS: usize = 16;

    /// The ladder of [`crate::Scale::Local`], in local spacings: from `min_factor` to
    /// `max_factor` in steps of ¼ up to 2, then of ½.
    fn local_ladder(min_factor: Real, max_factor: Real) -> Vec<Real> {
        let mut factors = Vec::new();
        let mut f = min_factor;
        while f < max_factor - 1e-9 {
            factors.push(f);
            f += if f < 2.0 - 1e-9 { 0.25 } else { 0.5 };
        }
        factors.push(max_factor);
        factors
    }

    /// The left-out distance of input point `j` at each scale of `hs` (ascending), the scale
    /// itself where the others do not define the surface or the distance exceeds it (as in
    /// [`MlsSurface::leave_one_out`]).
    fn left_out_distances(&self, j: usize, hs: &[Real]) -> Vec<Real> {
        self.offsets_at_scales(j, hs)
            .iter()
            .zip(hs)
            .map(|(o, &h)| o.map_or(h, |o| o.offset.abs().min(h)))
            .collect()
    }

    /// Replaces the surface's scale by the local cross-validated one of
    /// [`crate::Scale::Local`]: per-point hᵢ (αᵢ = 1/hᵢ²), the reported h their median, the
    /// cutoff at the largest.
    ///
    /// # Errors
    /// [`MlsError::DegenerateCloud`] when the local spacing cannot be measured or the
    /// scales are not finite.
    pub(super) fn adopt_local_scale(
        &mut self,
        min_factor: Real,
        max_factor: Real,
        tolerance: Real,
    ) -> Result<()> {
        use rayon::prelude::*;
        let spacings = super::local_spacings(&self.index, &self.positions);
        let ladder = Self::local_ladder(min_factor, max_factor);
        let n = self.positions.len();
        let stride = n.div_ceil(Self::LOCAL_SAMPLES).max(1);
        let samples: Vec<usize> = (0..n)
            .step_by(stride)
            .filter(|&j| spacings[j] > 0.0 && spacings[j].is_finite())
            .collect();
        if samples.is_empty() {
            return Err(MlsError::DegenerateCloud {
                reason: "cannot measure the local spacing for a local h".to_string(),
            });
        }
        // dⱼ(f) / sⱼ: the left-out distances in local spacings, so that neighbours of
        // different density compare.
        let distances: Vec<Vec<Real>> = samples
            .par_iter()
            .map(|&j| {
                let s = spacings[j];
                let hs: Vec<Real> = ladder.iter().map(|f| f * s).collect();
                self.left_out_distances(j, &hs)
                    .into_iter()
                    .map(|d| d / s)
                    .collect()
            })
            .collect();
        let sample_points: Vec<Vec3> = samples.iter().map(|&j| self.positions[j]).collect();
        let index = crate::spatial::SpatialIndex::new(&sample_points)?;
        let sample_h: Vec<Real> = samples
            .par_iter()
            .zip(sample_points.par_iter())
            .map_init(Vec::new, |found, (&j, p)| {
                index.k_nearest(*p, Self::LOCAL_ERROR_NEIGHBORS, found);
                let errors: Vec<Real> = (0..ladder.len())
                    .map(|k| {
                        let sum: Real = found
                            .iter()
                            .filter_map(|nb| distances.get(nb.index)?.get(k))
                            .map(|d| d * d)
                            .sum();
                        sum / found.len().max(1) as Real
                    })
                    .collect();
                let best = errors.iter().copied().fold(Real::INFINITY, Real::min);
                // Errors are mean squares: the rms bound (1 + τ) squared.
                let bound = best * (1.0 + tolerance) * (1.0 + tolerance);
                let chosen = ladder
                    .iter()
                    .zip(&errors)
                    .filter(|&(_, e)| *e <= bound)
                    .map(|(f, _)| *f)
                    .fold(min_factor, Real::max);
                chosen * spacings[j]
            })
            .collect();
        let (hs, median, h_max) =
            self.smoothed_scales(&index, Self::LOCAL_SCALE_NEIGHBORS, &sample_h);
        let h_min = hs.iter().copied().fold(Real::INFINITY, Real::min);
        if !(h_min > 0.0 && h_max.is_finite()) {
            return Err(MlsError::DegenerateCloud {
                reason: format!(
                    "the local h is not a positive length (from {h_min:e} to {h_max:e})"
                ),
            });
        }
        // Not above the largest h a surface accepts (half the model's size).
        let cap = 0.5 * self.bbox.diagonal();
        self.alphas = super::Alphas::PerPoint(
            hs.iter()
                .map(|h| {
                    let h = h.min(cap);
                    1.0 / (h * h)
                })
                .collect(),
        );
        self.adaptive = true;
        self.h = median.min(cap);
        self.cutoff_radius = self.options.cutoff * h_max.min(cap);
        Ok(())
    }
}
