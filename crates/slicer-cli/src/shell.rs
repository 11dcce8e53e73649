//! One-sided scans as shells (`--shell MM`): a scan seen from one side (one depth-camera
//! view, a face, a relief) has no inside, and no hole filling makes one; its sections are
//! open lines. As a shell, the open surface is built as a solid `thickness` thick: the
//! band of the points whose distance to the MLS surface is within ±thickness/2, ended at
//! the data's edge. Its section in a layer's plane is the band around the surface's
//! section, as wide in the plane as the band is thick along the surface's normal: at a
//! contour point whose unit normal n has the in-plane part n∥, half-width
//! (thickness/2) / |n∥| (the normal distance across a wall tilted from the axis; limited to
//! [`MAX_WIDENING`] × thickness/2 where the surface lies nearly across the plane). The band
//! is the union of one quadrilateral per contour segment (the two points offset either
//! way along the contour's in-plane normal), so its outline is closed loops: outer
//! counter-clockwise, holes clockwise, as every section.

use mls_core::{MlsSurface, Real, Vec3};

use crate::model::{Contour, LayerFrame};
use crate::polygon::{FillRule, Point2, PolygonError, Region, signed_area};

/// The most a band's in-plane half-width grows over thickness/2 where the surface lies
/// nearly across the plane (|n∥| below its inverse, 0.25: 76° from the wall's upright).
pub const MAX_WIDENING: Real = 4.0;

/// The band of `thickness` around `contours` (a layer's section at `height`, 3D points on
/// the plane) as closed contours on the same plane, see the module docs.
///
/// # Errors
/// [`PolygonError`] for non-finite points.
pub fn shell_contours(
    surface: &MlsSurface,
    frame: LayerFrame,
    height: Real,
    contours: &[Contour],
    thickness: Real,
) -> Result<Vec<Contour>, PolygonError> {
    let half = 0.5 * thickness;
    let mut quads: Vec<Vec<Point2>> = Vec::new();
    for c in contours {
        let n = c.points.len();
        if n < 2 {
            continue;
        }
        let uv: Vec<Point2> = c.points.iter().map(|&p| frame.to_layer(p)).collect();
        let widths: Vec<Real> = c
            .points
            .iter()
            .map(|&p| half * widening(surface, frame.axis, p))
            .collect();
        let normals = curve_normals(&uv, c.closed);
        let side = |i: usize, s: Real| -> Point2 {
            let m = normals[i];
            [
                uv[i][0] + s * widths[i] * m[0],
                uv[i][1] + s * widths[i] * m[1],
            ]
        };
        let segments = if c.closed { n } else { n - 1 };
        for i in 0..segments {
            let j = (i + 1) % n;
            let mut quad = vec![side(i, -1.0), side(j, -1.0), side(j, 1.0), side(i, 1.0)];
            let area = signed_area(&quad);
            if !(area.abs() > 0.0) {
                continue;
            }
            if area < 0.0 {
                quad.reverse();
            }
            quads.push(quad);
        }
        // (One normal per point: consecutive quads share their edge there, so no gap
        // opens at a bend.)
    }
    let region = Region::from_rings(&quads, FillRule::NonZero)?;
    let mut out = Vec::new();
    for polygon in region.polygons() {
        let lift = |ring: &[Point2]| -> Vec<Vec3> {
            ring.iter().map(|&p| frame.to_world(p, height)).collect()
        };
        out.push(Contour {
            closed: true,
            hole: false,
            points: lift(&polygon.outer),
        });
        out.extend(polygon.holes.iter().map(|h| Contour {
            closed: true,
            hole: true,
            points: lift(h),
        }));
    }
    Ok(out)
}

/// 1 / |n∥| at the surface point `p` (n the unit normal of g there, n∥ its part across the
/// unit `axis`), within [1, [`MAX_WIDENING`]]; 1 where the field cannot say.
fn widening(surface: &MlsSurface, axis: Vec3, p: Vec3) -> Real {
    let Ok(s) = surface.gradient(p) else {
        return 1.0;
    };
    let len = s.gradient.length();
    if !(len > 0.0 && len.is_finite()) {
        return 1.0;
    }
    let n = s.gradient / len;
    let across = (n - axis * n.dot(axis)).length();
    if across > 0.0 {
        (1.0 / across).clamp(1.0, MAX_WIDENING)
    } else {
        MAX_WIDENING
    }
}

/// The unit in-plane normal of the polyline `uv` at each point (the average of its
/// segments' left normals; a closed loop wraps).
fn curve_normals(uv: &[Point2], closed: bool) -> Vec<Point2> {
    let n = uv.len();
    let left = |a: Point2, b: Point2| -> Option<Point2> {
        let (du, dv) = (b[0] - a[0], b[1] - a[1]);
        let len = du.hypot(dv);
        (len > 0.0).then(|| [-dv / len, du / len])
    };
    (0..n)
        .map(|i| {
            let before = if i > 0 {
                left(uv[i - 1], uv[i])
            } else if closed {
                left(uv[n - 1], uv[0])
            } else {
                None
            };
            let after = if i + 1 < n {
                left(uv[i], uv[i + 1])
            } else if closed {
                left(uv[n - 1], uv[0])
            } else {
                None
            };
            let sum = match (before, after) {
                (Some(a), Some(b)) => [a[0] + b[0], a[1] + b[1]],
                (Some(a), None) | (None, Some(a)) => a,
                (None, None) => [0.0, 0.0],
            };
            let len = sum[0].hypot(sum[1]);
            if len > 1e-12 {
                [sum[0] / len, sum[1] / len]
            } else {
                before.or(after).unwrap_or([0.0, 0.0])
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use mls_core::{PointCloud, SurfaceOptions};

    use super::*;

    /// A vertical half cylinder of radius 1 (x ≥ 0), its normals outward: a scan from one
    /// side.
    fn half_cylinder() -> MlsSurface {
        let mut points = Vec::new();
        let mut normals = Vec::new();
        for k in 0..40 {
            for i in 0..=60 {
                let a = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * Real::from(i) / 60.0;
                let z = Real::from(k) * 0.05;
                points.push(Vec3::new(a.cos(), a.sin(), z));
                normals.push(Vec3::new(a.cos(), a.sin(), 0.0));
            }
        }
        let cloud = PointCloud::with_normals(points, normals).unwrap();
        MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.12)).unwrap()
    }

    #[test]
    fn an_open_arc_becomes_one_closed_band_as_wide_as_the_shell() {
        let surface = half_cylinder();
        let frame = LayerFrame::from_axis(Vec3::Z);
        let arc: Vec<Vec3> = (0..=50)
            .map(|i| {
                let a = -1.4 + 2.8 * Real::from(i) / 50.0;
                Vec3::new(a.cos(), a.sin(), 1.0)
            })
            .collect();
        let open = Contour {
            closed: false,
            hole: false,
            points: arc,
        };
        let band = shell_contours(&surface, frame, 1.0, &[open], 0.1).unwrap();
        assert_eq!(band.len(), 1, "{band:?}");
        assert!(band[0].closed && !band[0].hole);
        let ring: Vec<Point2> = band[0].points.iter().map(|&p| frame.to_layer(p)).collect();
        // The annular sector between radii 0.95 and 1.05 over 2.8 rad: area 2.8 × 0.1.
        let area = signed_area(&ring);
        assert!((area - 0.28).abs() < 0.01, "{area}");
        for p in &ring {
            let r = p[0].hypot(p[1]);
            assert!((0.945..=1.055).contains(&r), "{p:?} at {r}");
        }
    }
}
