//! Curvature of the MLS surface from the exact gradient and Hessian of g.
//!
//! Sign convention (DESIGN.md): with outward normals g grows outward, and a curvature is
//! negative where the surface (or section) is convex. On a sphere of radius r every
//! curvature is −1/r.
//!
//! - Section by a plane with unit normal a (eq. 7–8 in 3D form): tangent
//!   t = normalize(a × ∇g), k = −tᵀHt / |∇g − (∇g·a)a|.
//! - Normal curvature in a tangent direction u: κ = −uᵀHu / |∇g|.
//! - Vertical curvature for a build axis a: the normal section across the contour,
//!   u = normalize(N × t), N = ∇g/|∇g|.

use super::FieldSample;
use crate::math::{Mat3, Real, Vec3, any_perpendicular, bilinear};

/// Principal curvatures and directions at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Curvature {
    /// Mean curvature (k1 + k2)/2 (negative on convex).
    pub mean: Real,
    /// Gaussian curvature k1·k2.
    pub gaussian: Real,
    /// The larger principal curvature.
    pub k1: Real,
    /// The smaller principal curvature.
    pub k2: Real,
    /// Unit tangent direction of k1.
    pub dir1: Vec3,
    /// Unit tangent direction of k2.
    pub dir2: Vec3,
    /// Unit surface normal ∇g/|∇g|.
    pub normal: Vec3,
}

impl FieldSample {
    /// The unit surface normal ∇g/|∇g|, if the gradient does not vanish.
    #[must_use]
    pub fn surface_normal(&self) -> Option<Vec3> {
        let len = self.gradient.length();
        (len > 0.0 && len.is_finite()).then(|| self.gradient / len)
    }

    /// Unit tangent of the section by the plane with unit normal `plane_normal`
    /// (t = a × ∇g normalised, counter-clockwise around an outward normal seen from +a).
    /// `None` where the plane is tangent to the surface.
    #[must_use]
    pub fn section_tangent(&self, plane_normal: Vec3) -> Option<Vec3> {
        let t = plane_normal.cross(self.gradient);
        let len = t.length();
        (len > 1e-12 * self.gradient.length()).then(|| t / len)
    }

    /// Curvature of the curve cut from the surface by the plane through this point with unit
    /// normal `plane_normal` (eq. 8). `None` where the plane is tangent.
    #[must_use]
    pub fn section_curvature(&self, plane_normal: Vec3) -> Option<Real> {
        let t = self.section_tangent(plane_normal)?;
        let in_plane = self.gradient - plane_normal * self.gradient.dot(plane_normal);
        Some(-bilinear(t, &self.hessian, t) / in_plane.length())
    }

    /// Normal curvature in the tangent direction nearest to `direction` (it is projected
    /// onto the tangent plane). `None` if the gradient vanishes or `direction` is normal.
    #[must_use]
    pub fn normal_curvature(&self, direction: Vec3) -> Option<Real> {
        let normal = self.surface_normal()?;
        let u = direction - normal * direction.dot(normal);
        let len = u.length();
        if !(len > 1e-12 * direction.length()) {
            return None;
        }
        let u = u / len;
        Some(-bilinear(u, &self.hessian, u) / self.gradient.length())
    }

    /// Normal curvature of the vertical section across the slice contour, for the build
    /// axis `axis` (unit): the direction u = N × t of steepest ascent in the tangent plane.
    /// Where the surface is horizontal (N ∥ axis) any tangent direction is vertical; the
    /// larger |κ| over the tangent plane is returned then.
    #[must_use]
    pub fn vertical_curvature(&self, axis: Vec3) -> Option<Real> {
        let normal = self.surface_normal()?;
        match self.section_tangent(axis) {
            Some(t) => self.normal_curvature(normal.cross(t)),
            None => {
                let c = self.curvature()?;
                Some(if c.k1.abs() >= c.k2.abs() { c.k1 } else { c.k2 })
            }
        }
    }

    /// Principal curvatures and directions (the shape operator −PHP/|∇g| on the tangent
    /// plane).
    #[must_use]
    pub fn curvature(&self) -> Option<Curvature> {
        let normal = self.surface_normal()?;
        Some(Curvature::of_form(
            normal,
            &self.hessian,
            -1.0 / self.gradient.length(),
        ))
    }
}

impl Curvature {
    /// Principal curvatures and directions of the symmetric form `scale × form` restricted
    /// to the plane normal to the unit `normal` (the eigen-decomposition of its 2 × 2 matrix
    /// in a tangent basis): for the closed form `form` = H and `scale` = −1/|∇g|, for an
    /// estimated shape tensor `form` = S and `scale` = 1.
    pub(crate) fn of_form(normal: Vec3, form: &Mat3, scale: Real) -> Self {
        let e1 = any_perpendicular(normal);
        let e2 = normal.cross(e1);
        let a = bilinear(e1, form, e1) * scale;
        let b = bilinear(e1, form, e2) * scale;
        let c = bilinear(e2, form, e2) * scale;
        let mean = 0.5 * (a + c);
        let disc = (0.25 * (a - c) * (a - c) + b * b).sqrt();
        let (k1, k2) = (mean + disc, mean - disc);
        // Eigenvector of [[a, b], [b, c]] for k1.
        let angle = 0.5 * (2.0 * b).atan2(a - c);
        let dir1 = e1 * angle.cos() + e2 * angle.sin();
        let dir2 = normal.cross(dir1);
        Self {
            mean,
            gaussian: k1 * k2,
            k1,
            k2,
            dir1,
            dir2,
            normal,
        }
    }
}
