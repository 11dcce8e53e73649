//! The Amenta–Kil projection ψ(x) onto the MLS surface.
//!
//! From x, take the normal direction n(x) and move to the local minimum of the energy
//! e(x + t n, n) (eq. 4) nearest to t = 0; repeat until the move is below tolerance. At the
//! fixed point the energy along n(x) is stationary at t = 0, which is exactly g(x) = 0
//! (eq. 5): the same neighbour set (the points within the cutoff) is used for both, so the
//! projected point is a root of [`MlsSurface::implicit`] to rounding.

use super::{MlsSurface, kernel};
use crate::error::{MlsError, Result};
use crate::math::{Real, Vec3};

/// The result of projecting a point onto the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// ψ(x): the point on the surface.
    pub point: Vec3,
    /// n(ψ(x)): the normal field there, unit and outward.
    pub normal: Vec3,
    /// Outer iterations taken.
    pub iterations: usize,
    /// Weight sum at the projected point (how much data supports it).
    pub weight_sum: Real,
}

impl MlsSurface {
    /// Projects `x` onto the MLS surface (Amenta–Kil).
    ///
    /// # Errors
    /// [`MlsError::NoSurfaceNearby`] where n(x) is undefined or the result lies where the
    /// weight sum is below [`MlsSurface::min_weight`] (a spurious, far-field zero);
    /// [`MlsError::ProjectionDidNotConverge`] past the iteration limit.
    pub fn project(&self, x: Vec3) -> Result<Projection> {
        if !x.is_finite() {
            return Err(MlsError::NonFiniteCoordinate { index: 0, value: x });
        }
        let h = self.h;
        let tol = self.options.projection_tolerance * h;
        let cut2 = self.cutoff_radius * self.cutoff_radius;
        let alpha = self.alpha;
        let mut current = x;
        let mut last_step = Real::INFINITY;
        for iteration in 1..=self.options.max_projection_iters {
            // Gather a little beyond the cutoff, so the line search may move up to h.
            let step = self.with_neighbors_radius(current, self.cutoff_radius + h, |near| {
                let mut m = Vec3::ZERO;
                let mut weight_sum = 0.0;
                for p in near {
                    if p.r.length_squared() <= cut2 {
                        m += p.v * p.theta;
                        weight_sum += p.theta;
                    }
                }
                let len = m.length();
                if !(len > 0.0) {
                    return Err(MlsError::NoSurfaceNearby {
                        point: current,
                        weight_sum,
                    });
                }
                let n = m / len;
                Ok((line_minimum(near, n, alpha, cut2, h, tol), n, weight_sum))
            })?;
            let (t, n, weight_sum) = step;
            current += n * t;
            last_step = t.abs();
            if last_step <= tol {
                if weight_sum < self.min_weight {
                    return Err(MlsError::NoSurfaceNearby {
                        point: x,
                        weight_sum,
                    });
                }
                return Ok(Projection {
                    point: current,
                    normal: n,
                    iterations: iteration,
                    weight_sum,
                });
            }
        }
        Err(MlsError::ProjectionDidNotConverge {
            point: x,
            iterations: self.options.max_projection_iters,
            residual: last_step,
        })
    }
}

/// The local minimum of t ↦ e(x + t n, n) nearest 0, within |t| ≤ h, by safeguarded
/// Newton on e'(t) = Σ 2θ d (1 − αd²) (the directional derivative along fixed n).
fn line_minimum(
    near: &[kernel::Near],
    n: Vec3,
    alpha: Real,
    cut2: Real,
    h: Real,
    tol: Real,
) -> Real {
    let mut t: Real = 0.0;
    for _ in 0..100 {
        let (mut f, mut df) = (0.0, 0.0);
        for p in near {
            let r = p.r + n * t;
            let r2 = r.length_squared();
            if r2 > cut2 {
                continue;
            }
            let theta = (-alpha * r2).exp();
            let d = r.dot(n);
            let ad2 = alpha * d * d;
            f += 2.0 * theta * d * (1.0 - ad2);
            df += 2.0 * theta * (1.0 - 5.0 * ad2 + 2.0 * ad2 * ad2);
        }
        let mut step = if df > 0.0 {
            -f / df
        } else {
            -f.signum() * 0.25 * h
        };
        step = step.clamp(-0.5 * h, 0.5 * h);
        let next = (t + step).clamp(-h, h);
        let moved = (next - t).abs();
        t = next;
        if moved <= 0.01 * tol {
            break;
        }
    }
    t
}
