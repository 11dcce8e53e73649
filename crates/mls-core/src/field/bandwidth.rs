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
use crate::math::Real;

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
    /// They count as h in `rms`.
    pub failed: usize,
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
                .map(|&j| self.left_out_distance(j, alpha, radius))
                .collect()
        };
        let mut sum = 0.0;
        let mut failed = 0;
        for r in &residuals {
            match r {
                Some(d) if *d <= h => sum += d * d,
                _ => {
                    failed += 1;
                    sum += h * h;
                }
            }
        }
        LeaveOneOut {
            h,
            rms: (sum / residuals.len().max(1) as Real).sqrt(),
            failed,
            points: residuals.len(),
        }
    }

    /// |g₋ⱼ(qⱼ)| / |∇g₋ⱼ(qⱼ)| at scale α = 1/h², `None` where undefined.
    fn left_out_distance(&self, j: usize, alpha: Real, radius: Real) -> Option<Real> {
        let x = *self.positions.get(j)?;
        let mut found = Vec::new();
        self.index.within_radius(x, radius, &mut found);
        let near: Vec<Near> = found
            .iter()
            .filter(|nb| nb.index != j && nb.dist2 > 0.0)
            .map(|nb| Near {
                r: x - self.positions[nb.index],
                theta: (-alpha * nb.dist2).exp(),
                v: self.normals[nb.index],
                alpha,
            })
            .collect();
        if near.len() < 6 {
            return None;
        }
        let f = self.gradient_near(&near, x).ok()?;
        let len = f.gradient.length();
        (len > 0.0 && f.g.is_finite()).then(|| f.g.abs() / len)
    }
}
