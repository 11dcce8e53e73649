//! The MLS field at a query point, as `mlsslice probe` reports it (DESIGN.md contract):
//! [`probe`] → [`ProbeReport`], which serialises to the contract's JSON object.

use mls_core::{MlsSurface, Real, Vec3};
use serde::Serialize;

/// What the field says at and near one query point. Serialised, the fields appear in
/// alphabetical order of their names (as the contract has always listed them).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProbeSample {
    /// g at the query point.
    pub g: Real,
    /// g at the projected point (≈ 0).
    pub g_projected: Real,
    /// Gaussian curvature at the projected point (closed form).
    pub gaussian_curvature: Option<Real>,
    /// ∇g at the query point.
    pub gradient: Vec3,
    /// The surface's Gaussian scale h.
    pub h: Real,
    /// The Hessian of g at the query point, row by row.
    pub hessian: [[Real; 3]; 3],
    /// Iterations of the projection.
    pub iterations: usize,
    /// Mean curvature at the projected point (closed form; convex is negative).
    pub mean_curvature: Option<Real>,
    /// Neighbours within the cutoff of the query point.
    pub neighbors: usize,
    /// Unit surface normal at the projected point (∇g normalised).
    pub normal: Option<Vec3>,
    /// The normal field n(x) at the query point.
    pub normal_field: Vec3,
    /// Principal curvatures `[k1, k2]` at the projected point.
    pub principal_curvatures: Option<[Real; 2]>,
    /// The query projected onto the surface.
    pub projected: Vec3,
    /// The query point.
    pub query: Vec3,
    /// Curvature of the section by the plane through the projected point normal to the
    /// axis (eq. 8), negative where convex.
    pub section_curvature: Option<Real>,
    /// The surface's typical weight sum.
    pub typical_weight: Real,
    /// Whether the projected point is a valid root (enough data, an energy minimum).
    pub valid_root: bool,
    /// Normal curvature of the vertical section at the projected point.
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
/// (unit).
#[must_use]
pub fn probe(surface: &MlsSurface, query: Vec3, axis: Vec3) -> ProbeReport {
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
    let curvature = on_surface.curvature();
    ProbeReport::Sample(Box::new(ProbeSample {
        g: field.g,
        g_projected: on_surface.g,
        gaussian_curvature: curvature.map(|c| c.gaussian),
        gradient: field.gradient,
        h: surface.h(),
        hessian: field.hessian.transpose().to_cols_array_2d(),
        iterations: p.iterations,
        mean_curvature: curvature.map(|c| c.mean),
        neighbors: field.neighbors,
        normal: on_surface.surface_normal(),
        normal_field: field.normal,
        principal_curvatures: curvature.map(|c| [c.k1, c.k2]),
        projected: p.point,
        query,
        section_curvature: on_surface.section_curvature(axis),
        typical_weight: surface.typical_weight(),
        valid_root: surface.is_valid_root(&on_surface),
        vertical_curvature: on_surface.vertical_curvature(axis),
        weight_sum: field.weight_sum,
    }))
}
