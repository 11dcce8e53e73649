//! Curvature estimates that are robust to irregular sampling: [`LocalCurvature`] and
//! [`MlsSurface::curvature_at`].
//!
//! Every estimator returns the same thing: a unit normal N and a symmetric *shape tensor*
//! S on the tangent plane (S N = 0) such that the normal curvature in a unit tangent
//! direction u is κₙ(u) = uᵀ S u. Convex is negative, as everywhere in this crate (a sphere
//! of radius r has S = −(I − N Nᵀ)/r). From S follow:
//!
//! - the normal curvature of any direction (projected onto the tangent plane);
//! - the section curvature of a plane with unit normal a, by Meusnier's theorem: the
//!   section's tangent is t = a × N normalised, and k = κₙ(t) / |N − (N·a) a| (the
//!   sine of the angle between a and N) — the same value as the closed formula
//!   k = −tᵀHt / |∇g − (∇g·a)a| when S comes from the Hessian H of g;
//! - the vertical curvature for a build axis (the normal curvature across the contour);
//! - principal curvatures and directions ([`Curvature`]).
//!
//! The estimators ([`CurvatureEstimator`]):
//!
//! - `ClosedForm`: S = −P H P / |∇g| from the exact Hessian ([`FieldSample`]).
//! - `Smoothed`: the closed-form S averaged over a Gaussian disc of the surface, each
//!   stencil point's tensor rotated into the centre's tangent plane by the minimal rotation
//!   taking its normal to the centre's.
//! - `Quadric`: a height field fitted to the input points and normals in the tangent frame
//!   of the MLS surface; S is its second fundamental form at the foot of the query.

use std::cell::RefCell;
use std::f64::consts::TAU;

use super::{FieldSample, MlsSurface, Near};
use crate::error::{MlsError, Result};
use crate::math::{Mat3, Real, Vec3, any_perpendicular, bilinear, exp_weights, outer};
use crate::options::CurvatureEstimator;

use super::curvature::Curvature;

/// The curvature of the surface at one point, as estimated by a [`CurvatureEstimator`]; see
/// the module docs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalCurvature {
    /// The point the estimate is for.
    pub point: Vec3,
    /// The unit outward surface normal N.
    pub normal: Vec3,
    /// The shape tensor S: symmetric, S N = 0, and κₙ(u) = uᵀ S u for unit tangent u.
    pub shape: Mat3,
}

impl LocalCurvature {
    /// The closed-form estimate from an exact sample: S = −P H P / |∇g|.
    /// `None` where the gradient vanishes.
    #[must_use]
    pub fn from_sample(s: &FieldSample) -> Option<Self> {
        let len = s.gradient.length();
        if !(len > 0.0 && len.is_finite()) {
            return None;
        }
        let normal = s.gradient / len;
        let p = Mat3::IDENTITY - outer(normal, normal);
        Some(Self {
            point: s.point,
            normal,
            shape: (p * s.hessian * p) * (-1.0 / len),
        })
    }

    /// Unit tangent of the section by the plane with unit normal `plane_normal`
    /// (t = a × N normalised, as [`FieldSample::section_tangent`]). `None` where the plane
    /// is tangent to the surface.
    #[must_use]
    pub fn section_tangent(&self, plane_normal: Vec3) -> Option<Vec3> {
        let t = plane_normal.cross(self.normal);
        let len = t.length();
        (len > 1e-12).then(|| t / len)
    }

    /// Curvature of the section by the plane through the point with unit normal
    /// `plane_normal`, signed against the in-plane surface normal (convex negative):
    /// κₙ(t) / |N − (N·a)a|. `None` where the plane is tangent.
    #[must_use]
    pub fn section_curvature(&self, plane_normal: Vec3) -> Option<Real> {
        let t = self.section_tangent(plane_normal)?;
        let in_plane = self.normal - plane_normal * self.normal.dot(plane_normal);
        Some(bilinear(t, &self.shape, t) / in_plane.length())
    }

    /// Normal curvature in the tangent direction nearest to `direction` (projected onto the
    /// tangent plane). `None` if `direction` is normal to the surface.
    #[must_use]
    pub fn normal_curvature(&self, direction: Vec3) -> Option<Real> {
        let u = direction - self.normal * direction.dot(self.normal);
        let len = u.length();
        if !(len > 1e-12 * direction.length()) {
            return None;
        }
        let u = u / len;
        Some(bilinear(u, &self.shape, u))
    }

    /// Normal curvature across the slice contour for the build axis `axis` (unit), in the
    /// direction N × t of steepest ascent; where the surface is horizontal, the principal
    /// curvature of larger magnitude (as [`FieldSample::vertical_curvature`]).
    #[must_use]
    pub fn vertical_curvature(&self, axis: Vec3) -> Option<Real> {
        match self.section_tangent(axis) {
            Some(t) => self.normal_curvature(self.normal.cross(t)),
            None => {
                let c = self.principal();
                Some(if c.k1.abs() >= c.k2.abs() { c.k1 } else { c.k2 })
            }
        }
    }

    /// Principal curvatures and directions (eigen-decomposition of S on the tangent plane).
    #[must_use]
    pub fn principal(&self) -> Curvature {
        Curvature::of_form(self.normal, &self.shape, 1.0)
    }
}

impl MlsSurface {
    /// The curvature at `x` (a point on or very near the surface) by the estimator chosen in
    /// the surface's options ([`crate::SurfaceOptions::curvature`]).
    ///
    /// # Errors
    /// As [`MlsSurface::curvature_at`].
    pub fn curvature(&self, x: Vec3) -> Result<LocalCurvature> {
        self.curvature_at(x, self.options.curvature)
    }

    /// The concrete estimator this surface uses for [`MlsSurface::curvature`]: the options'
    /// choice, with [`CurvatureEstimator::Auto`] resolved by where the normals came from.
    #[must_use]
    pub fn curvature_estimator(&self) -> CurvatureEstimator {
        self.options.curvature.resolve(self.normals_computed())
    }

    /// The curvature at `x` (a point on or very near the surface) by `estimator`.
    ///
    /// # Errors
    /// [`MlsError::NoSurfaceNearby`] where the field is undefined at `x`;
    /// [`MlsError::CurvatureUndefined`] where the gradient vanishes or a fit is degenerate
    /// (too few points); [`MlsError::InvalidParameter`] for estimator parameters out of
    /// range.
    pub fn curvature_at(&self, x: Vec3, estimator: CurvatureEstimator) -> Result<LocalCurvature> {
        let s = self.sample(x)?;
        self.curvature_from_sample(&s, estimator)
    }

    /// As [`MlsSurface::curvature_at`], reusing a sample already taken at the point (the
    /// closed form then costs nothing more).
    ///
    /// # Errors
    /// As [`MlsSurface::curvature_at`].
    pub fn curvature_from_sample(
        &self,
        s: &FieldSample,
        estimator: CurvatureEstimator,
    ) -> Result<LocalCurvature> {
        let undefined = |reason: &str| MlsError::CurvatureUndefined {
            point: s.point,
            reason: reason.to_string(),
        };
        let base = LocalCurvature::from_sample(s).ok_or_else(|| undefined("∇g vanishes"))?;
        match estimator.resolve(self.normals_computed()) {
            CurvatureEstimator::ClosedForm => Ok(base),
            CurvatureEstimator::Auto => Err(MlsError::Internal(
                "CurvatureEstimator::resolve left Auto unresolved".into(),
            )),
            CurvatureEstimator::Smoothed { radius, rings } => {
                if !(radius.is_finite() && radius > 0.0 && radius <= 5.0) {
                    return Err(MlsError::invalid(
                        "radius",
                        radius,
                        "in units of h, in (0, 5]; 1 is usual",
                    ));
                }
                if !(1..=4).contains(&rings) {
                    return Err(MlsError::invalid("rings", rings, "1 to 4 rings"));
                }
                Ok(self.smoothed(&base, radius * self.h, rings))
            }
            CurvatureEstimator::Quadric {
                scale,
                normal_weight,
            } => self.quadric(&base, scale, normal_weight),
        }
    }

    /// As [`MlsSurface::curvature_at`] at a surface point `x` whose unit outward normal is
    /// already known (e.g. from a [`crate::FieldGradient`] taken there): the quadric fit
    /// needs only the tangent frame, so it then costs one neighbour query and no exact
    /// sample. Other estimators evaluate the sample at `x` as [`MlsSurface::curvature_at`].
    ///
    /// # Errors
    /// As [`MlsSurface::curvature_at`].
    pub fn curvature_with_normal(
        &self,
        x: Vec3,
        normal: Vec3,
        estimator: CurvatureEstimator,
    ) -> Result<LocalCurvature> {
        match estimator.resolve(self.normals_computed()) {
            CurvatureEstimator::Quadric {
                scale,
                normal_weight,
            } if normal.is_finite() && normal.length_squared() > 0.0 => {
                let base = LocalCurvature {
                    point: x,
                    normal: normal.normalize(),
                    shape: Mat3::ZERO,
                };
                self.quadric(&base, scale, normal_weight)
            }
            _ => self.curvature_at(x, estimator),
        }
    }

    /// The quadric estimate at `base.point` in the tangent frame of `base.normal` (the
    /// closed-form shape of `base` is not used).
    fn quadric(
        &self,
        base: &LocalCurvature,
        scale: Real,
        normal_weight: Real,
    ) -> Result<LocalCurvature> {
        let undefined = |reason: &str| MlsError::CurvatureUndefined {
            point: base.point,
            reason: reason.to_string(),
        };
        if !(scale.is_finite() && scale > 0.0 && scale <= 5.0) {
            return Err(MlsError::invalid(
                "scale",
                scale,
                "in units of h, in (0, 5]; 1 is usual",
            ));
        }
        if !(normal_weight.is_finite() && normal_weight >= 0.0) {
            return Err(MlsError::invalid(
                "normal_weight",
                normal_weight,
                "must be ≥ 0; 1 is usual",
            ));
        }
        let degenerate = || undefined("the quadric fit is degenerate (too few points)");
        let width = scale * self.h;
        // One neighbour query for both fits: the narrower one uses a subset.
        // The fit weighs the points itself (θ of the Near list is not read).
        self.with_points_within(base.point, FIT_RADIUS * width, |near| {
            let first = quadric_fit(near, base, width, normal_weight)?;
            let c = first.principal();
            let kappa = c.k1.abs().max(c.k2.abs());
            if kappa * width <= FEATURE_FRACTION {
                return Some(first);
            }
            let narrow = (FEATURE_FRACTION / kappa).max(0.5 * self.h).min(width);
            quadric_fit(near, base, narrow, normal_weight)
        })
        .ok_or_else(degenerate)
    }

    /// The closed-form tensor averaged over a disc of radius `radius` (see the module docs).
    fn smoothed(&self, base: &LocalCurvature, radius: Real, rings: usize) -> LocalCurvature {
        let n = base.normal;
        let e1 = any_perpendicular(n);
        let e2 = n.cross(e1);
        let mut patch = self.patch(base.point, radius + 0.5 * self.h);
        let mut sum = base.shape;
        let mut weights = 1.0;
        for k in 1..=rings {
            let rho = radius * k as Real / rings as Real;
            let w = (-(rho / radius).powi(2)).exp();
            let count = 6 * k;
            for j in 0..count {
                // Alternate rings are turned by half a step, for a hexagonal stencil.
                let angle = TAU * (j as Real + 0.5 * (k % 2) as Real) / count as Real;
                let mut y = base.point + (e1 * angle.cos() + e2 * angle.sin()) * rho;
                let Ok(super::FieldGradient {
                    g, gradient: grad, ..
                }) = patch.gradient(y)
                else {
                    continue;
                };
                let len2 = grad.length_squared();
                if !(len2 > 0.0) {
                    continue;
                }
                y -= grad * (g / len2);
                let Some(local) = patch
                    .sample(y)
                    .ok()
                    .filter(|s| {
                        self.is_valid_root(s) && s.g.abs() <= 0.05 * self.h * s.gradient.length()
                    })
                    .and_then(|s| LocalCurvature::from_sample(&s))
                    .filter(|l| l.normal.dot(n) > 0.5)
                else {
                    continue;
                };
                // Minimal rotation taking the stencil normal to the centre's.
                let r = Mat3::from_quat(glam::DQuat::from_rotation_arc(local.normal, n));
                let moved = r * local.shape * r.transpose();
                let p = Mat3::IDENTITY - outer(n, n);
                sum += (p * moved * p) * w;
                weights += w;
            }
        }
        let shape = sum * (1.0 / weights);
        LocalCurvature {
            point: base.point,
            normal: n,
            shape: (shape + shape.transpose()) * 0.5,
        }
    }
}

/// Terms of the fitted height field, as exponents (a, b) of uᵃvᵇ: u², uv, v², u, v, 1,
/// then the cubic and quartic monomials, which absorb the deviation of a curved surface from
/// its osculating paraboloid (−ρ⁴/8r³ on a sphere; a curvature varying across the fit) so
/// that it does not bias the quadratic terms.
const EXPONENTS: [(usize, usize); TERMS] = [
    (2, 0),
    (1, 1),
    (0, 2),
    (1, 0),
    (0, 1),
    (0, 0),
    (3, 0),
    (2, 1),
    (1, 2),
    (0, 3),
    (4, 0),
    (3, 1),
    (2, 2),
    (1, 3),
    (0, 4),
];

/// Number of terms of the fitted height field.
const TERMS: usize = 15;

/// Highest degree of the terms.
const DEGREE: usize = 4;

/// Points within this many fit widths enter the fit (Gaussian weight e^{−6.25} ≈ 0.002
/// there).
const FIT_RADIUS: Real = 2.5;

/// Weighted moments Σ w uᵃ vᵇ (a + b ≤ 2·[`DEGREE`]), indexed `[a][b]`.
type Moments = [[Real; 2 * DEGREE + 1]; 2 * DEGREE + 1];

/// Σ aᵢ bᵢ with four partial sums, so the loop vectorises (a fixed order: the result does
/// not depend on threads).
#[inline]
fn dot(a: &[Real], b: &[Real]) -> Real {
    let mut acc = [0.0; 4];
    let (a4, a_rest) = a.as_chunks::<4>();
    let (b4, b_rest) = b.as_chunks::<4>();
    for (x, y) in a4.iter().zip(b4) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let mut tail = 0.0;
    for (x, y) in a_rest.iter().zip(b_rest) {
        tail += x * y;
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// Σ aᵢ with four partial sums (as [`dot`]).
#[inline]
fn sum(a: &[Real]) -> Real {
    let mut acc = [0.0; 4];
    let (a4, rest) = a.as_chunks::<4>();
    for x in a4 {
        for k in 0..4 {
            acc[k] += x[k];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + rest.iter().sum::<Real>()
}

/// The points of one fit as columns (structure of arrays), kept per thread so that fits
/// allocate nothing: every moment Σ weight uᵃ vᵇ is then one vectorised [`dot`] of a row
/// weight × uᵃ ([`FitScratch::weighted`]) and a row vᵇ ([`FitScratch::v_powers`]).
#[derive(Debug, Default)]
struct FitScratch {
    u: Vec<Real>,
    v: Vec<Real>,
    w: Vec<Real>,
    theta: Vec<Real>,
    /// The slope equations' weight θₙ / θ (0 where the normal is too oblique) and the
    /// slopes times it.
    slope_w: Vec<Real>,
    slope_wu: Vec<Real>,
    slope_wv: Vec<Real>,
    /// Row b − 1 is vᵇ, b = 1 … 2·[`DEGREE`].
    v_powers: Vec<Real>,
    /// Row a is weight × uᵃ.
    weighted: Vec<Real>,
    weights: Vec<Real>,
}

thread_local! {
    static FIT: RefCell<FitScratch> = RefCell::new(FitScratch::default());
}

/// Rows 0 … rows − 1 of `out` (row-major, `first.len()` columns): `first` × uᵃ.
fn fill_powers(out: &mut Vec<Real>, first: &[Real], u: &[Real], rows: usize) {
    let len = first.len();
    out.clear();
    out.extend_from_slice(first);
    for a in 1..rows {
        out.extend_from_within((a - 1) * len..a * len);
        for (x, ui) in out[a * len..].iter_mut().zip(u) {
            *x *= ui;
        }
    }
}

impl FitScratch {
    /// Moments Σ wᵢ uᵢᵃ vᵢᵇ for a + b ≤ `degree` with weights `weights`.
    fn moments(&mut self, degree: usize) -> Moments {
        let len = self.u.len();
        fill_powers(&mut self.weighted, &self.weights, &self.u, degree + 1);
        let mut m = [[0.0; 2 * DEGREE + 1]; 2 * DEGREE + 1];
        for (a, row) in m.iter_mut().enumerate().take(degree + 1) {
            let wa = &self.weighted[a * len..(a + 1) * len];
            row[0] = sum(wa);
            for (b, entry) in row.iter_mut().enumerate().take(degree + 1 - a).skip(1) {
                *entry = dot(wa, &self.v_powers[(b - 1) * len..b * len]);
            }
        }
        m
    }
}

/// `out` = `a` × `b`, element by element.
fn product(out: &mut Vec<Real>, a: &[Real], b: &[Real]) {
    out.clear();
    out.extend(a.iter().zip(b).map(|(x, y)| x * y));
}

/// The quadric height-field fit of width `width` to the points `near` (see the module
/// docs). `None` where the normal equations are singular.
///
/// Every entry of the least-squares normal equations is a weighted moment of the scaled
/// tangent coordinates (u, v): the position equations give Σθ uᵃvᵇ (degree ≤ 8) and
/// Σθ w uᵃvᵇ, the slope equations Σθₙ uᵃvᵇ (degree ≤ 6) and Σθₙ s uᵃvᵇ. Accumulating the
/// 45 + 15 (+ 28 + 20) moments instead of the 15 × 15 outer products of the rows does the
/// same sums in a third of the work; computing them as dot products of power columns
/// ([`FitScratch`]) lets them vectorise.
fn quadric_fit(
    near: &[Near],
    base: &LocalCurvature,
    width: Real,
    normal_weight: Real,
) -> Option<LocalCurvature> {
    FIT.with(|cell| match cell.try_borrow_mut() {
        Ok(mut scratch) => quadric_fit_in(&mut scratch, near, base, width, normal_weight),
        Err(_) => quadric_fit_in(&mut FitScratch::default(), near, base, width, normal_weight),
    })
}

/// [`quadric_fit`] with its scratch columns.
fn quadric_fit_in(
    f: &mut FitScratch,
    near: &[Near],
    base: &LocalCurvature,
    width: Real,
    normal_weight: Real,
) -> Option<LocalCurvature> {
    let n = base.normal;
    let e1 = any_perpendicular(n);
    let e2 = n.cross(e1);
    let inv_w = 1.0 / width;
    let reach2 = FIT_RADIUS * FIT_RADIUS;
    let use_slopes = normal_weight > 0.0;
    for col in [
        &mut f.u,
        &mut f.v,
        &mut f.w,
        &mut f.theta,
        &mut f.slope_w,
        &mut f.slope_wu,
        &mut f.slope_wv,
    ] {
        col.clear();
    }
    for p in near {
        // Scaled local coordinates of the point qᵢ = x − rᵢ.
        let d = -p.r;
        let (u, v, w) = (d.dot(e1) * inv_w, d.dot(e2) * inv_w, d.dot(n) * inv_w);
        let r2 = u * u + v * v + w * w;
        if !(r2 <= reach2) {
            continue;
        }
        // A point whose normal faces away belongs to another sheet (the other side of a
        // thin wall): it must not pull the fit, whatever its distance.
        let vn = p.v.dot(n);
        if !(vn > 0.0) {
            continue;
        }
        f.u.push(u);
        f.v.push(v);
        f.w.push(w);
        f.theta.push(-r2);
        if use_slopes {
            // The graph's normal is ∝ (−w_u, −w_v, 1): its slopes.
            let (wn, su, sv) = if vn > 0.2 {
                (normal_weight, -p.v.dot(e1) / vn, -p.v.dot(e2) / vn)
            } else {
                (0.0, 0.0, 0.0)
            };
            f.slope_w.push(wn);
            f.slope_wu.push(wn * su);
            f.slope_wv.push(wn * sv);
        }
    }
    let count = f.u.len();
    if count < TERMS {
        return None;
    }
    exp_weights(&mut f.theta);
    fill_powers(&mut f.v_powers, &f.v, &f.v, 2 * DEGREE);
    f.weights.clear();
    f.weights.extend_from_slice(&f.theta);
    let pos = f.moments(2 * DEGREE); // Σ θ uᵃvᵇ
    product(&mut f.weights, &f.theta, &f.w);
    let pos_w = f.moments(DEGREE); // Σ θ w uᵃvᵇ
    let mut slope = [[0.0; 2 * DEGREE + 1]; 2 * DEGREE + 1];
    let (mut slope_u, mut slope_v) = (slope, slope);
    if use_slopes {
        product(&mut f.weights, &f.theta, &f.slope_w);
        slope = f.moments(2 * DEGREE - 2); // Σ θₙ uᵃvᵇ
        product(&mut f.weights, &f.theta, &f.slope_wu);
        slope_u = f.moments(DEGREE - 1); // Σ θₙ s_u uᵃvᵇ
        product(&mut f.weights, &f.theta, &f.slope_wv);
        slope_v = f.moments(DEGREE - 1); // Σ θₙ s_v uᵃvᵇ
    }
    let mut ata = [[0.0; TERMS]; TERMS];
    let mut atb = [0.0; TERMS];
    for (i, &(ai, bi)) in EXPONENTS.iter().enumerate() {
        atb[i] = pos_w[ai][bi];
        if ai > 0 {
            atb[i] += ai as Real * slope_u[ai - 1][bi];
        }
        if bi > 0 {
            atb[i] += bi as Real * slope_v[ai][bi - 1];
        }
        for (j, &(aj, bj)) in EXPONENTS.iter().enumerate() {
            let mut sum = pos[ai + aj][bi + bj];
            if ai > 0 && aj > 0 {
                sum += (ai * aj) as Real * slope[ai + aj - 2][bi + bj];
            }
            if bi > 0 && bj > 0 {
                sum += (bi * bj) as Real * slope[ai + aj][bi + bj - 2];
            }
            ata[i][j] = sum;
        }
    }
    let c = solve_spd(ata, atb)?;
    // Back to unscaled units: w_uu = 2a/width etc., slopes unchanged.
    let (huu, huv, hvv) = (2.0 * c[0] * inv_w, c[1] * inv_w, 2.0 * c[2] * inv_w);
    let (du, dv) = (c[3], c[4]);
    // The graph at (0, 0): tangents Tu = e1 + du N, Tv = e2 + dv N, unit normal
    // (N − du e1 − dv e2)/√(1 + du² + dv²), second fundamental form
    // II = [[huu, huv], [huv, hvv]] / √(1 + du² + dv²).
    let root = (1.0 + du * du + dv * dv).sqrt();
    let normal = (n - e1 * du - e2 * dv) / root;
    let tu = e1 + n * du;
    let tv = e2 + n * dv;
    // Dual basis D = (JᵀJ)⁻¹ Jᵀ maps a tangent vector to its (α, β) in (Tu, Tv).
    let (g11, g12, g22) = (tu.dot(tu), tu.dot(tv), tv.dot(tv));
    let det = g11 * g22 - g12 * g12;
    if !(det > 0.0) {
        return None;
    }
    let du_row = (tu * g22 - tv * g12) / det;
    let dv_row = (tv * g11 - tu * g12) / det;
    let (l, m, nn) = (huu / root, huv / root, hvv / root);
    let shape = outer(du_row, du_row) * l
        + (outer(du_row, dv_row) + outer(dv_row, du_row)) * m
        + outer(dv_row, dv_row) * nn;
    shape.is_finite().then_some(LocalCurvature {
        point: base.point,
        normal,
        shape,
    })
}

/// The quadric fit keeps its width below this fraction of the radius of curvature it
/// finds (a first fit at the full width measures it), but not below half of h.
pub(crate) const FEATURE_FRACTION: Real = 0.25;

/// Solves the symmetric positive definite system `a x = b` by Cholesky, with a ridge of
/// 1e-12 × the trace against rounding. `None` if it is not positive definite.
#[allow(clippy::needless_range_loop)] // Cholesky reads best with indices
fn solve_spd<const N: usize>(mut a: [[Real; N]; N], mut b: [Real; N]) -> Option<[Real; N]> {
    let trace: Real = (0..N).map(|i| a[i][i]).sum();
    if !(trace > 0.0 && trace.is_finite()) {
        return None;
    }
    for (i, row) in a.iter_mut().enumerate() {
        row[i] += 1e-12 * trace;
    }
    // In place: the lower triangle becomes L.
    for j in 0..N {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if !(d > 1e-14 * trace) {
            return None;
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in j + 1..N {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s / d;
        }
    }
    for i in 0..N {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i][k] * b[k];
        }
        b[i] = s / a[i][i];
    }
    for i in (0..N).rev() {
        let mut s = b[i];
        for k in i + 1..N {
            s -= a[k][i] * b[k];
        }
        b[i] = s / a[i][i];
    }
    Some(b)
}
