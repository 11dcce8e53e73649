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
use crate::options::SurfaceKind;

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
    /// Projects `x` onto the MLS surface: Amenta–Kil's energy minimisation along n(x), or
    /// for [`SurfaceKind::Apss`] the iterated projection onto the sphere fitted at the
    /// current point (Guennebaud & Gross 2007), whose fixed points are the roots of g.
    ///
    /// # Errors
    /// [`MlsError::NoSurfaceNearby`] where n(x) is undefined or the result lies where the
    /// weight sum is below [`MlsSurface::min_weight`] (a spurious, far-field zero);
    /// [`MlsError::ProjectionDidNotConverge`] past the iteration limit.
    pub fn project(&self, x: Vec3) -> Result<Projection> {
        if !x.is_finite() {
            return Err(MlsError::NonFiniteCoordinate { index: 0, value: x });
        }
        if self.options.kind == SurfaceKind::Apss {
            return self.project_apss(x);
        }
        let h = self.h;
        let tol = self.options.projection_tolerance * h;
        let cut2 = self.cutoff_radius * self.cutoff_radius;
        let c2 = self.options.cutoff * self.options.cutoff;
        let adaptive = self.adaptive;
        let mut current = x;
        let mut last_step = Real::INFINITY;
        for iteration in 1..=self.options.max_projection_iters {
            // Gather beyond the cutoff by as far as the line search may move: h on the first
            // iteration (Newton's trust region), a few times the last step after that, 2h
            // when Newton leaves the basin and the bracketing scan runs.
            let mut reach = if iteration == 1 {
                h
            } else {
                (4.0 * last_step).clamp(1e-3 * h, h)
            };
            let step = loop {
                let found = self.with_neighbors_radius(
                    current,
                    self.cutoff_radius + reach,
                    false,
                    |near| {
                        let mut m = Vec3::ZERO;
                        let mut weight_sum = 0.0;
                        for p in near {
                            let r2 = p.r.length_squared();
                            if r2 <= cut2 && (!adaptive || p.alpha * r2 <= c2) {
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
                        Ok((
                            line_minimum(near, n, Cut { cut2, c2, adaptive }, reach, 2.0 * h, tol),
                            n,
                            weight_sum,
                        ))
                    },
                )?;
                match found.0 {
                    LineStep::Done(t) => break (t, found.1, found.2),
                    LineStep::NeedsReach(r) => reach = r,
                }
            };
            let (t, n, weight_sum) = step;
            current += n * t;
            last_step = t.abs();
            // Amenta–Kil converges linearly; where it crawls (thin parts, strong curvature)
            // a step a hundred times the tolerance after 50 iterations is settled too.
            if last_step <= tol || (iteration >= 50 && last_step <= 100.0 * tol) {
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

/// Which neighbours count: within the cutoff radius and, for an adaptive scale, within
/// their own `cutoff × hᵢ` (αᵢ r² ≤ c²).
#[derive(Clone, Copy)]
struct Cut {
    cut2: Real,
    c2: Real,
    adaptive: bool,
}

/// What the line search needs next.
enum LineStep {
    /// The step t along n.
    Done(Real),
    /// The neighbours must be gathered this far beyond the cutoff first.
    NeedsReach(Real),
}

/// The local minimum of t ↦ e(x + t n, n) nearest 0, by safeguarded Newton on
/// e'(t) = Σ 2θ d (1 − αd²) (the directional derivative along fixed n).
///
/// `near` holds the points within the cutoff plus `reach`, so |t| ≤ `reach` is searched
/// exactly. Newton from t = 0 handles every start inside the basin of the surface's energy
/// well (about h from the surface). If it runs to the edge of the reach, the caller is
/// asked for a wider neighbourhood, up to `scan` (2h), where a bracketing scan of e' looks
/// for the nearest true minimum (a − to + sign change).
fn line_minimum(
    near: &[kernel::Near],
    n: Vec3,
    cut: Cut,
    reach: Real,
    scan: Real,
    tol: Real,
) -> LineStep {
    let derivatives = |t: Real| {
        let (mut f, mut df) = (0.0, 0.0);
        for p in near {
            let r = p.r + n * t;
            let r2 = r.length_squared();
            let alpha = p.alpha;
            if r2 > cut.cut2 || (cut.adaptive && alpha * r2 > cut.c2) {
                continue;
            }
            let theta = (-alpha * r2).exp();
            let d = r.dot(n);
            let ad2 = alpha * d * d;
            f += 2.0 * theta * d * (1.0 - ad2);
            df += 2.0 * theta * (1.0 - 5.0 * ad2 + 2.0 * ad2 * ad2);
        }
        (f, df)
    };
    let h_step = 0.5 * scan;
    let trust = reach.min(h_step);
    let mut t: Real = 0.0;
    for _ in 0..100 {
        let (f, df) = derivatives(t);
        let mut step = if df > 0.0 {
            -f / df
        } else {
            -f.signum() * 0.25 * h_step
        };
        step = step.clamp(-0.5 * h_step, 0.5 * h_step);
        let next = (t + step).clamp(-trust, trust);
        let moved = (next - t).abs();
        t = next;
        if moved <= 0.01 * tol {
            break;
        }
    }
    if t.abs() < 0.999 * trust {
        return LineStep::Done(t);
    }
    if reach < h_step {
        return LineStep::NeedsReach(h_step);
    }
    if reach < scan {
        return LineStep::NeedsReach(scan);
    }
    // Scan for the nearest bracketed minimum of e (e' going from − to +).
    const STEPS: usize = 16;
    let grid = |i: usize| -scan + 2.0 * scan * i as Real / STEPS as Real;
    let values: Vec<Real> = (0..=STEPS).map(|i| derivatives(grid(i)).0).collect();
    let best = (0..STEPS)
        .filter(|&i| values[i] < 0.0 && values[i + 1] >= 0.0)
        .min_by(|&i, &j| grid(i).abs().total_cmp(&grid(j).abs()));
    let Some(i) = best else {
        return LineStep::Done(t);
    };
    // Bisection keeps the bracket.
    let (mut lo, mut hi) = (grid(i), grid(i + 1));
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if derivatives(mid).0 < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 0.01 * tol {
            break;
        }
    }
    LineStep::Done(0.5 * (lo + hi))
}
