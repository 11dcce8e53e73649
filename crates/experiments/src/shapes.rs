//! Exact revolved test shapes beyond mls-core's built-in ones: a bottle with a
//! shoulder and a neck, a thin-walled cup, and two overlapping tori (their union), each a
//! [`RevolvedShape`] so that [`crate::Nominal`] knows its exact distance and sections.

use std::f64::consts::PI;

use mls_core::Real;
use mls_core::glam::DVec2;
use mls_core::synth::{ProfileSegment, RevolvedShape};

/// A solid bottle 3 high (z ∈ [0, 3]): a body of radius 1 (bottom rim filleted, radius
/// 0.15), a shoulder that narrows along a cone (fillets of radius 0.5 and 0.3) to a neck of
/// radius 0.35 from z ≈ 2.4 to the top, a lip (a bulge of radius 0.05 to ρ = 0.42) just
/// below the flat top. Up-facing (shoulder), down-facing (under the lip), convex and concave
/// (the neck's fillet) parts.
///
/// # Errors
/// Never for these constants (the profile is checked by [`RevolvedShape`]).
pub fn bottle() -> mls_core::Result<RevolvedShape> {
    let v = [
        DVec2::new(0.0, 0.0),
        DVec2::new(1.0, 0.0),
        DVec2::new(1.0, 1.6),
        DVec2::new(0.35, 2.3),
        DVec2::new(0.35, 2.8),
        DVec2::new(0.42, 2.85),
        DVec2::new(0.42, 3.0),
        DVec2::new(0.0, 3.0),
    ];
    let r = [0.0, 0.15, 0.5, 0.3, 0.03, 0.02, 0.02, 0.0];
    RevolvedShape::filleted_polygon(&v, &r, false)
}

/// Wall thickness of [`cup`].
pub const CUP_WALL: Real = 0.08;

/// A thin-walled cup 1.6 high: a flat base of radius 0.7, walls [`CUP_WALL`] thick that
/// flare out to a rounded rim of outer radius 0.95 at z = 1.6 (the outer wall is an overhang,
/// the inner one faces up), a base [`CUP_WALL`] thick. The profile runs from the base's
/// centre outside, over the rim, down the inside to the centre of the inner floor.
///
/// # Errors
/// Never for these constants.
pub fn cup() -> mls_core::Result<RevolvedShape> {
    let t = CUP_WALL;
    let base = DVec2::new(0.7, 0.0);
    let rim = DVec2::new(0.95, 1.6);
    let wall = (rim - base).normalize();
    // The inner wall: the outer one moved inward (to the left of travel) by t.
    let inward = DVec2::new(-wall.y, wall.x);
    // The inner wall: the outer one moved inward (to the left of travel) by t.
    let on_inner = base + inward * t;
    let inner_at = |z: Real| on_inner + wall * ((z - on_inner.y) / wall.y);
    let (inner_rim, inner_base) = (inner_at(1.6), inner_at(t));
    let v = [
        DVec2::new(0.0, 0.0),
        base,
        rim,
        inner_rim,
        inner_base,
        DVec2::new(0.0, t),
    ];
    let r = [0.0, 0.12, 0.03, 0.03, 0.12 - t, 0.0];
    RevolvedShape::filleted_polygon(&v, &r, false)
}

/// Two coaxial tori of tube radius 0.35 around centre lines of radius 1 at z = ±0.2,
/// merged: the surface of their union, a closed profile of two arcs meeting at z = 0 in
/// two concave creases (a neck between the two bodies, inside and outside).
///
/// # Errors
/// Never for these constants.
pub fn two_tori() -> mls_core::Result<RevolvedShape> {
    let (r, c) = (0.35_f64, 0.2_f64);
    let half = (r * r - c * c).sqrt();
    let a = (-c).atan2(half); // angle of the outer crease seen from the upper centre
    let sweep = 2.0 * PI - 2.0 * (PI / 2.0 + a); // the arc outside the other circle
    let upper = ProfileSegment::Arc {
        centre: DVec2::new(1.0, c),
        radius: r,
        start_angle: a,
        sweep,
    };
    let lower = ProfileSegment::Arc {
        centre: DVec2::new(1.0, -c),
        radius: r,
        start_angle: PI + a,
        sweep,
    };
    RevolvedShape::from_segments(vec![upper, lower], true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::torus_shape;

    #[test]
    fn the_shapes_are_valid_and_have_their_sizes() {
        for (shape, rho, lo, hi) in [
            (bottle().unwrap(), 1.0, 0.0, 3.0),
            // The rim's corner (0.95, 1.6) is filleted (radius 0.03): the widest point is
            // on the fillet, 0.945 from the axis.
            (cup().unwrap(), 0.945, 0.0, 1.6),
            (two_tori().unwrap(), 1.35, -0.55, 0.55),
            (torus_shape(1.0, 0.35).unwrap(), 1.35, -0.35, 0.35),
        ] {
            let (r, z0, z1) = shape.extent();
            assert!((r - rho).abs() < 2e-3, "{r} vs {rho}");
            assert!(
                (z0 - lo).abs() < 1e-3 && (z1 - hi).abs() < 1e-3,
                "{z0} {z1}"
            );
        }
        // The cup's wall is CUP_WALL thick: a point on the outer wall's middle is that far
        // from the inner wall's surface through the material.
        let cup = cup().unwrap();
        let p = mls_core::Vec3::new(0.825 - CUP_WALL * 0.5, 0.0, 0.8);
        assert!(
            (cup.distance(p) - 0.5 * CUP_WALL).abs() < 2e-3,
            "{}",
            cup.distance(p)
        );
    }
}
