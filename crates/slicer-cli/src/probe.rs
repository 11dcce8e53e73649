//! The MLS field at a query point, as `mlsslice probe` reports it (DESIGN.md contract):
//! [`probe`] → [`ProbeReport`], which serialises to the contract's JSON object.
//!
//! The curvatures come from a [`CurvatureEstimator`]: the surface's own ([`probe`], what
//! the slicer uses: `--curvature`, default `auto`) or one given ([`probe_with`]); the report
//! names it (`curvature_estimator`) and gives the closed formula's values beside
//! (`closed_form`), the exact derivatives of the field.

use mls_core::{Curvature, CurvatureEstimator, FieldSample, MlsSurface, Real, Vec3};
use serde::Serialize;

/// Curvatures at the projected point by one estimator. Serialised in the alphabetical
/// order of the names.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ProbeCurvature {
    /// Gaussian curvature.
    pub gaussian_curvature: Option<Real>,
    /// Mean curvature (convex is negative).
    pub mean_curvature: Option<Real>,
    /// Principal curvatures `[k1, k2]`.
    pub principal_curvatures: Option<[Real; 2]>,
    /// Curvature of the section by the plane through the point normal to the axis (eq. 8),
    /// negative where convex.
    pub section_curvature: Option<Real>,
    /// Normal curvature of the vertical section.
    pub vertical_curvature: Option<Real>,
}

impl ProbeCurvature {
    fn closed_form(s: &FieldSample, axis: Vec3) -> Self {
        let c = s.curvature();
        Self {
            gaussian_curvature: c.map(|c| c.gaussian),
            mean_curvature: c.map(|c| c.mean),
            principal_curvatures: c.map(|c| [c.k1, c.k2]),
            section_curvature: s.section_curvature(axis),
            vertical_curvature: s.vertical_curvature(axis),
        }
    }
}

/// What the field says at and near one query point. Serialised, the fields appear in
/// alphabetical order of their names (as the contract has always listed them).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProbeSample {
    /// The curvatures of the closed formula (the field's exact Hessian), whatever
    /// `curvature_estimator` is.
    pub closed_form: ProbeCurvature,
    /// The estimator of `gaussian_curvature`, `mean_curvature`, `principal_curvatures`,
    /// `section_curvature` and `vertical_curvature` ([`CurvatureEstimator::name`] of the
    /// concrete one), or the closed form with why the estimator could not answer.
    pub curvature_estimator: String,
    /// g at the query point.
    pub g: Real,
    /// g at the projected point (≈ 0).
    pub g_projected: Real,
    /// Gaussian curvature at the projected point, by `curvature_estimator`.
    pub gaussian_curvature: Option<Real>,
    /// ∇g at the query point.
    pub gradient: Vec3,
    /// The surface's Gaussian scale h.
    pub h: Real,
    /// The Hessian of g at the query point, row by row.
    pub hessian: [[Real; 3]; 3],
    /// Iterations of the projection.
    pub iterations: usize,
    /// Mean curvature at the projected point, by `curvature_estimator` (convex is negative).
    pub mean_curvature: Option<Real>,
    /// Neighbours within the cutoff of the query point.
    pub neighbors: usize,
    /// Unit surface normal at the projected point (∇g normalised).
    pub normal: Option<Vec3>,
    /// The normal field n(x) at the query point.
    pub normal_field: Vec3,
    /// Principal curvatures `[k1, k2]` at the projected point, by `curvature_estimator`.
    pub principal_curvatures: Option<[Real; 2]>,
    /// The query projected onto the surface.
    pub projected: Vec3,
    /// The query point.
    pub query: Vec3,
    /// Curvature of the section by the plane through the projected point normal to the
    /// axis (eq. 8), by `curvature_estimator`, negative where convex.
    pub section_curvature: Option<Real>,
    /// The surface's typical weight sum.
    pub typical_weight: Real,
    /// Whether the projected point is a valid root (enough data, an energy minimum).
    pub valid_root: bool,
    /// Normal curvature of the vertical section at the projected point, by
    /// `curvature_estimator`.
    pub vertical_curvature: Option<Real>,
    /// Σ θᵢ at the query point.
    pub weight_sum: Real,
}

/// The report of one query: the field, or why it could not be evaluated there.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ProbeReport {
    /// The field at and near the query.
    Sample(Box<ProbeSample>),
    /// The query could not be evaluated or projected.
    Failed {
        /// Why.
        error: String,
        /// The query point.
        query: Vec3,
    },
}

impl ProbeReport {
    /// Whether the query failed.
    #[must_use]
    pub fn is_failed(&self) -> bool {
        matches!(self, ProbeReport::Failed { .. })
    }
}

/// Evaluates the field at `query` and at its projection; sections are normal to `axis`
/// (unit). The curvatures are the surface's estimator's
/// ([`MlsSurface::curvature_estimator`], what the slicer uses).
#[must_use]
pub fn probe(surface: &MlsSurface, query: Vec3, axis: Vec3) -> ProbeReport {
    probe_with(surface, query, axis, surface.curvature_estimator())
}

/// [`probe`] with the curvatures by `estimator` ([`CurvatureEstimator::Auto`] resolved as
/// the surface resolves it). Where the estimator cannot answer (a degenerate fit), the
/// closed form's values are reported and `curvature_estimator` says why.
#[must_use]
pub fn probe_with(
    surface: &MlsSurface,
    query: Vec3,
    axis: Vec3,
    estimator: CurvatureEstimator,
) -> ProbeReport {
    let failed = |e: mls_core::MlsError| ProbeReport::Failed {
        error: e.to_string(),
        query,
    };
    let field = match surface.sample(query) {
        Ok(f) => f,
        Err(e) => return failed(e),
    };
    let p = match surface.project(query) {
        Ok(p) => p,
        Err(e) => return failed(e),
    };
    let on_surface = match surface.sample(p.point) {
        Ok(s) => s,
        Err(e) => return failed(e),
    };
    let closed_form = ProbeCurvature::closed_form(&on_surface, axis);
    let estimator = estimator.resolve(surface.normals_computed());
    let (estimated, curvature_estimator) =
        match surface.curvature_from_sample(&on_surface, estimator) {
            Ok(local) => {
                let c: Curvature = local.principal();
                (
                    ProbeCurvature {
                        gaussian_curvature: Some(c.gaussian),
                        mean_curvature: Some(c.mean),
                        principal_curvatures: Some([c.k1, c.k2]),
                        section_curvature: local.section_curvature(axis),
                        vertical_curvature: local.vertical_curvature(axis),
                    },
                    estimator.name(),
                )
            }
            Err(e) => (
                closed_form,
                format!("closed form ({} could not answer: {e})", estimator.name()),
            ),
        };
    ProbeReport::Sample(Box::new(ProbeSample {
        closed_form,
        curvature_estimator,
        g: field.g,
        g_projected: on_surface.g,
        gaussian_curvature: estimated.gaussian_curvature,
        gradient: field.gradient,
        h: surface.h(),
        hessian: field.hessian.transpose().to_cols_array_2d(),
        iterations: p.iterations,
        mean_curvature: estimated.mean_curvature,
        neighbors: field.neighbors,
        normal: on_surface.surface_normal(),
        normal_field: field.normal,
        principal_curvatures: estimated.principal_curvatures,
        projected: p.point,
        query,
        section_curvature: estimated.section_curvature,
        typical_weight: surface.typical_weight(),
        valid_root: surface.is_valid_root(&on_surface),
        vertical_curvature: estimated.vertical_curvature,
        weight_sum: field.weight_sum,
    }))
}
