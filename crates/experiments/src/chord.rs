//! The chord error of a contour, measured independently of the marcher's own estimate.

use mls_core::{MlsSurface, Real, Vec3};

/// The chord error of a contour in the plane `axis · x = height`, measured independently:
/// 10 points evenly inside each segment (and the closing one of a closed contour), each
/// moved to the MLS section by a safeguarded Newton root of g along the in-plane gradient
/// direction at the point; the error is the length of that move (an upper bound of the
/// in-plane distance to the section). ∞ where no root is found within 10 × `chord`.
#[must_use]
pub fn chord_error_independent(
    surface: &MlsSurface,
    points: &[Vec3],
    closed: bool,
    axis: Vec3,
    chord: Real,
) -> Real {
    let n = points.len();
    let segments = if closed { n } else { n.saturating_sub(1) };
    let mut worst: Real = 0.0;
    for i in 0..segments {
        let (a, b) = (points[i], points[(i + 1) % n]);
        for k in 1..=10 {
            let x = a.lerp(b, Real::from(k) / 11.0);
            worst = worst.max(in_plane_root_distance(surface, x, axis, 10.0 * chord));
        }
    }
    worst
}

/// Distance from `x` to the root of g on the line through `x` along the in-plane gradient.
fn in_plane_root_distance(surface: &MlsSurface, x: Vec3, axis: Vec3, reach: Real) -> Real {
    let Ok(mls_core::FieldGradient { gradient: grad, .. }) = surface.gradient(x) else {
        return Real::INFINITY;
    };
    let d = (grad - axis * grad.dot(axis)).normalize_or_zero();
    if d == Vec3::ZERO {
        return Real::INFINITY;
    }
    let g = |t: Real| surface.implicit(x + d * t).map_or(Real::NAN, |v| v.g);
    let g0 = g(0.0);
    if g0 == 0.0 {
        return 0.0;
    }
    // Widen symmetric brackets until g changes sign; bisect every side that does and keep
    // the nearest root.
    let mut prev = [0.0, 0.0];
    let mut step = reach / 64.0;
    while step <= reach * (1.0 + 1e-9) {
        let mut found: Option<Real> = None;
        for (side, t) in [(0usize, step), (1, -step)] {
            let gt = g(t);
            if gt.is_finite() && gt != 0.0 && gt.signum() != g0.signum() {
                let (mut a, mut b) = (prev[side], t);
                for _ in 0..200 {
                    let m = 0.5 * (a + b);
                    let gm = g(m);
                    if gm.signum() == g0.signum() {
                        a = m;
                    } else {
                        b = m;
                    }
                    if (b - a).abs() <= 1e-15 * (1.0 + a.abs()) {
                        break;
                    }
                }
                let root = (0.5 * (a + b)).abs();
                found = Some(found.map_or(root, |f| f.min(root)));
            } else if gt == 0.0 {
                found = Some(found.map_or(t.abs(), |f| f.min(t.abs())));
            }
            prev[side] = t;
        }
        if let Some(f) = found {
            return f;
        }
        step *= 2.0;
    }
    Real::INFINITY
}
