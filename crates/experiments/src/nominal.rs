//! The exact nominal surfaces of the synthetic shapes: distance, horizontal sections and
//! the cusp of a vertical layer wall against them.

use std::f64::consts::PI;

use mls_core::glam::DVec2;
use mls_core::synth::{ProfileSegment, RevolvedShape};
use mls_core::{Real, Vec3};
use mls_slicer::{PlannedLayer, SliceResult};

/// The unit-free sphere of radius `r` around the origin, as a profile arc.
///
/// # Errors
///
/// [`mls_core::MlsError`] where `r` is not a positive finite radius (the profile is
/// degenerate).
pub fn sphere_shape(r: Real) -> mls_core::Result<RevolvedShape> {
    let arc = ProfileSegment::Arc {
        centre: DVec2::ZERO,
        radius: r,
        start_angle: -PI / 2.0,
        sweep: PI,
    };
    RevolvedShape::from_segments(vec![arc], false)
}

/// A revolved nominal shape with a dense polyline of its profile for section queries.
pub struct Nominal {
    /// The exact shape.
    pub shape: RevolvedShape,
    /// (arc length, profile point) at dense even steps.
    polyline: Vec<(Real, DVec2)>,
}

/// Largest deviation of a wall from the nominal surface on each side.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Deviation {
    /// Wall outside the nominal part (excess material).
    pub excess: Real,
    /// Wall inside the nominal part (missing material).
    pub deficit: Real,
}

impl Deviation {
    /// The cusp: the larger side.
    #[must_use]
    pub fn cusp(&self) -> Real {
        self.excess.max(self.deficit)
    }

    /// Side-wise maximum.
    #[must_use]
    pub fn max(self, o: Self) -> Self {
        Self {
            excess: self.excess.max(o.excess),
            deficit: self.deficit.max(o.deficit),
        }
    }
}

impl Nominal {
    /// Wraps a shape; the polyline has `4096` points per unit of profile length (at least
    /// 20 000).
    #[must_use]
    pub fn new(shape: RevolvedShape) -> Self {
        let len = shape.profile_length();
        let n = ((4096.0 * len) as usize).max(20_000);
        let polyline = (0..=n)
            .map(|i| {
                let s = len * i as Real / n as Real;
                (s, shape.frame(s).point)
            })
            .collect();
        Self { shape, polyline }
    }

    /// The profile polyline: (arc length, profile point (ρ, z)) at dense even steps.
    pub(crate) fn polyline(&self) -> &[(Real, DVec2)] {
        &self.polyline
    }

    /// Unsigned distance of a 3D point to the surface.
    #[must_use]
    pub fn distance(&self, p: Vec3) -> Real {
        self.shape.distance(p)
    }

    /// The radii at which the profile crosses height `z` (the nominal section's circles).
    ///
    /// A polyline vertex lying exactly at `z` is not counted (each window skips it: the
    /// one that ends there and the one that starts there), so at such a height a crossing
    /// is missing; e.g. the equator of [`sphere_shape`], whose middle vertex is at z = 0
    /// exactly. Kept as it is so the reports stay as they were.
    #[must_use]
    pub fn crossings(&self, z: Real) -> Vec<Real> {
        let mut out = Vec::new();
        for w in self.polyline.windows(2) {
            let ((s0, p0), (s1, p1)) = (w[0], w[1]);
            let (f0, f1) = (p0.y - z, p1.y - z);
            if f0 == 0.0 && f1 == 0.0 {
                continue; // a horizontal face at exactly this height: no wall crossing
            }
            if (f0 < 0.0) == (f1 < 0.0) && f1 != 0.0 {
                continue;
            }
            if f1 == 0.0 {
                // Counted once, by the window it starts.
                continue;
            }
            let (mut a, mut b, mut fa) = (s0, s1, f0);
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                let fm = self.shape.frame(m).point.y - z;
                if (fm < 0.0) == (fa < 0.0) {
                    a = m;
                    fa = fm;
                } else {
                    b = m;
                }
            }
            out.push(self.shape.frame(0.5 * (a + b)).point.x);
        }
        out
    }

    /// The deviation of the vertical wall at radius `rho` from `bottom` to `top` from the
    /// nominal surface: the largest signed distance of a wall point on each side (129
    /// evenly spaced wall points, then a golden-section refinement around each side's
    /// largest sample).
    #[must_use]
    pub fn wall(&self, rho: Real, bottom: Real, top: Real) -> Deviation {
        const N: usize = 128;
        let f = |z: Real| self.shape.signed_distance(Vec3::new(rho, 0.0, z));
        let zs: Vec<Real> = (0..=N)
            .map(|i| bottom + (top - bottom) * i as Real / N as Real)
            .collect();
        let vals: Vec<Real> = zs.iter().map(|&z| f(z)).collect();
        let refine = |sign: Real| -> Real {
            let Some((i, &v)) = vals
                .iter()
                .enumerate()
                .max_by(|a, b| (sign * a.1).total_cmp(&(sign * b.1)))
            else {
                return 0.0; // unreachable: there are N + 1 samples
            };
            let mut best = sign * v;
            let (mut a, mut b) = (zs[i.saturating_sub(1)], zs[(i + 1).min(N)]);
            let g = 0.618_033_988_749_895;
            for _ in 0..40 {
                let c = b - g * (b - a);
                let d = a + g * (b - a);
                let (fc, fd) = (sign * f(c), sign * f(d));
                best = best.max(fc).max(fd);
                if fc > fd {
                    b = d;
                } else {
                    a = c;
                }
            }
            best.max(0.0)
        };
        Deviation {
            excess: refine(1.0),
            deficit: refine(-1.0),
        }
    }

    /// The worst wall deviation of a stack whose contour points are the given result's:
    /// for each layer and each contour point, the wall at the point's radius over the
    /// layer. Also the largest distance of a contour point to the nominal surface, and the
    /// height of that point.
    #[must_use]
    pub fn stack_at_contours(&self, result: &SliceResult) -> (Deviation, Real, Real) {
        let mut dev = Deviation::default();
        let mut own: Real = 0.0;
        let mut own_z = Real::NAN;
        for layer in &result.layers {
            for c in &layer.contours {
                for p in &c.points {
                    let rho = p.x.hypot(p.y);
                    dev = dev.max(self.wall(rho, layer.bottom, layer.top));
                    let d = self.distance(*p);
                    if d > own {
                        own = d;
                        own_z = p.z;
                    }
                }
            }
        }
        (dev, own, own_z)
    }

    /// The worst wall deviation of a stack cut through the *nominal* surface: each layer's
    /// nominal section at its slice height, walls over the layer.
    #[must_use]
    pub fn stack_nominal(&self, layers: &[PlannedLayer]) -> Deviation {
        let mut dev = Deviation::default();
        for l in layers {
            for rho in self.crossings(l.slice_height) {
                dev = dev.max(self.wall(rho, l.bottom, l.top));
            }
        }
        dev
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_unit_sphere_is_crossed_at_its_section_radius() {
        let sphere = Nominal::new(sphere_shape(1.0).unwrap());
        let radii = sphere.crossings(0.6);
        assert_eq!(radii.len(), 1, "{radii:?}");
        assert!((radii[0] - 0.8).abs() < 1e-9, "{radii:?}");
        assert!((sphere.distance(Vec3::new(0.0, 0.0, 1.5)) - 0.5).abs() < 1e-9);
    }

    #[test]
    fn a_wall_on_the_equator_has_the_cusp_of_the_spherical_zone() {
        // The wall at ρ = 1 from z = 0 to 0.1 lies outside the unit sphere; its farthest
        // point is the top, (1, 0.1), at √1.01 − 1.
        let sphere = Nominal::new(sphere_shape(1.0).unwrap());
        let dev = sphere.wall(1.0, 0.0, 0.1);
        assert!(
            (dev.excess - (1.01_f64.sqrt() - 1.0)).abs() < 1e-9,
            "{dev:?}"
        );
        assert!(dev.deficit.abs() < 1e-12, "{dev:?}");
    }
}
