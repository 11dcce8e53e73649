//! [`CurvatureField`]: a robust curvature estimate sampled once over the surface and
//! transported to nearby points.
//!
//! The robust estimators (a quadric fit over a few h) cost 3–5 closed-form evaluations
//! each, and their result varies on the scale of the fit's width, not of the point
//! spacing. A slicer asks for curvature at every planning sample and at every march
//! station, points much closer together than that width; evaluating the fit at each of them
//! spends most of its time recomputing nearly the same tensor. The field evaluates the
//! estimator at surface points thinned on a grid of a fraction of the fit's width, and
//! answers a query with the tensor of the nearest of them, turned into the query's tangent
//! plane by the minimal rotation taking its normal to the query's (as the smoothed estimator
//! does with its stencil).

use glam::DQuat;
use rayon::prelude::*;

use super::robust::LocalCurvature;
use super::{FieldSample, MlsSurface};
use crate::math::{Mat3, Real, Vec3, outer};
use crate::options::CurvatureEstimator;
use crate::spatial::{SpatialIndex, thin_on_grid_by};

/// One sampled tensor of a [`CurvatureField`]: the normal and the six entries of the
/// symmetric shape of a [`LocalCurvature`] (72 bytes; its point is in the field's index).
#[derive(Debug, Clone, Copy)]
struct Tensor {
    normal: Vec3,
    /// (xx, yx, zx, yy, zy, zz) of the shape.
    upper: [Real; 6],
}

impl Tensor {
    /// The tensor of `normal` and `shape`, and whether the shape is symmetric bit for bit
    /// (the quadric's and the smoothed estimate's are by construction); if not, the shape
    /// must be kept whole beside it (the field's `unsymmetric`).
    fn pack(normal: Vec3, shape: &Mat3) -> (Self, bool) {
        let (c0, c1, c2) = (shape.x_axis, shape.y_axis, shape.z_axis);
        let same = |a: Real, b: Real| a.to_bits() == b.to_bits();
        let symmetric = same(c0.y, c1.x) && same(c0.z, c2.x) && same(c1.z, c2.y);
        let upper = [c0.x, c0.y, c0.z, c1.y, c1.z, c2.z];
        (Self { normal, upper }, symmetric)
    }

    /// The shape (symmetric), bit for bit the one packed.
    fn shape(&self) -> Mat3 {
        let [xx, yx, zx, yy, zy, zz] = self.upper;
        Mat3::from_cols(
            Vec3::new(xx, yx, zx),
            Vec3::new(yx, yy, zy),
            Vec3::new(zx, zy, zz),
        )
    }
}

/// A curvature estimate sampled on a grid of surface points; see the module docs.
#[derive(Debug)]
pub struct CurvatureField {
    index: Option<SpatialIndex>,
    /// The sampled tensors, in the index's numbering (their points are the index's).
    tensors: Vec<Tensor>,
    /// The shapes that are not symmetric bit for bit, whole, by tensor index (increasing;
    /// none from the quadric and smoothed estimators).
    unsymmetric: Vec<(u32, Mat3)>,
    /// max(|k₁|, |k₂|) of each tensor, computed once (every lookup tests it).
    kappas: Vec<Real>,
    cell: Real,
    estimator: CurvatureEstimator,
}

impl CurvatureField {
    /// Grid cell of [`CurvatureField::for_surface`], as a fraction of the fit width
    /// (`scale × h` for the quadric, `radius × h` for the smoothed form).
    pub const CELL_OF_WIDTH: Real = 0.75;
    /// A sampled tensor answers for points up to this fraction of its radius of curvature
    /// away.
    pub const TRANSPORT_FRACTION: Real = 0.5;

    /// Samples the surface's estimator ([`MlsSurface::curvature_estimator`]) at the points
    /// of `surface_points` (points on the surface, e.g. planning samples) thinned on a grid
    /// of [`Self::CELL_OF_WIDTH`] × the estimator's width. `None` for the closed form,
    /// which is exact and cheap at every point (evaluate it there instead).
    #[must_use]
    pub fn for_surface(surface: &MlsSurface, surface_points: &[Vec3]) -> Option<Self> {
        let estimator = surface.curvature_estimator();
        let cell = Self::default_cell(surface, estimator)?;
        Some(Self::new(surface, surface_points, cell, estimator))
    }

    /// [`CurvatureField::for_surface`] for surface points whose unit outward normals are
    /// known (`normals[i]` at `surface_points[i]`, e.g. the gradient directions of the
    /// planning samples): the quadric fit then needs no exact sample at each point
    /// ([`MlsSurface::curvature_with_normal`]).
    #[must_use]
    pub fn for_surface_with_normals(
        surface: &MlsSurface,
        surface_points: &[Vec3],
        normals: &[Vec3],
    ) -> Option<Self> {
        let estimator = surface.curvature_estimator();
        let cell = Self::default_cell(surface, estimator)?;
        let at = |i: usize| (surface_points[i], normals.get(i).copied());
        Some(Self::build(
            surface,
            surface_points.len(),
            &at,
            cell,
            estimator,
        ))
    }

    /// [`CurvatureField::for_surface_with_normals`] for `count` surface points given one at
    /// a time by `point_and_normal(i)` (a point and its unit outward normal), so that the
    /// caller need not copy them into two arrays first (10 M planning samples: 170 MB).
    #[must_use]
    pub fn for_surface_points_with_normals(
        surface: &MlsSurface,
        count: usize,
        point_and_normal: &(dyn Fn(usize) -> (Vec3, Vec3) + Sync),
    ) -> Option<Self> {
        let estimator = surface.curvature_estimator();
        let cell = Self::default_cell(surface, estimator)?;
        let at = |i: usize| {
            let (p, n) = point_and_normal(i);
            (p, Some(n))
        };
        Some(Self::build(surface, count, &at, cell, estimator))
    }

    /// The grid cell of [`CurvatureField::for_surface`]; `None` for the closed form.
    fn default_cell(surface: &MlsSurface, estimator: CurvatureEstimator) -> Option<Real> {
        let width = match estimator {
            CurvatureEstimator::Quadric { scale, .. } => scale,
            CurvatureEstimator::Smoothed { radius, .. } => radius,
            CurvatureEstimator::ClosedForm | CurvatureEstimator::Auto => return None,
        } * surface.h();
        Some(Self::CELL_OF_WIDTH * width)
    }

    /// Samples `estimator` at `surface_points` thinned on a grid of `cell` (the first point
    /// of each occupied cell, in the given order, so the result does not depend on threads).
    /// Points where the estimate fails (a degenerate fit at a scan's edge) are left out.
    #[must_use]
    pub fn new(
        surface: &MlsSurface,
        surface_points: &[Vec3],
        cell: Real,
        estimator: CurvatureEstimator,
    ) -> Self {
        let at = |i: usize| (surface_points[i], None);
        Self::build(surface, surface_points.len(), &at, cell, estimator)
    }

    /// [`CurvatureField::new`], with the points' normals when known.
    fn build(
        surface: &MlsSurface,
        count: usize,
        point_and_normal: &(dyn Fn(usize) -> (Vec3, Option<Vec3>) + Sync),
        cell: Real,
        estimator: CurvatureEstimator,
    ) -> Self {
        /// Estimates computed at once: their results wait in a list of this length before
        /// they join the field, which is reserved once (no doubling, no second copy).
        const BATCH: usize = 1 << 14;
        let chosen = thin_on_grid_by(count, &|i| point_and_normal(i).0, cell);
        let mut tensors: Vec<Tensor> = Vec::with_capacity(chosen.len());
        let mut points: Vec<Vec3> = Vec::with_capacity(chosen.len());
        let mut kappas: Vec<Real> = Vec::with_capacity(chosen.len());
        let mut unsymmetric = Vec::new();
        for batch in chosen.chunks(BATCH) {
            let found: Vec<Option<LocalCurvature>> = batch
                .par_iter()
                .map(|&i| {
                    let (p, normal) = point_and_normal(i);
                    match normal {
                        Some(n) => surface.curvature_with_normal(p, n, estimator),
                        None => surface.curvature_at(p, estimator),
                    }
                    .ok()
                    .filter(|c| c.shape.is_finite() && c.normal.is_finite())
                })
                .collect();
            for c in found.into_iter().flatten() {
                let k = c.principal();
                kappas.push(k.k1.abs().max(k.k2.abs()));
                points.push(c.point);
                let (tensor, symmetric) = Tensor::pack(c.normal, &c.shape);
                if !symmetric {
                    // Fewer tensors than points, which are at most u32::MAX.
                    let at = u32::try_from(tensors.len()).unwrap_or(u32::MAX);
                    unsymmetric.push((at, c.shape));
                }
                tensors.push(tensor);
            }
        }
        drop(chosen);
        tensors.shrink_to_fit();
        kappas.shrink_to_fit();
        points.shrink_to_fit();
        // An empty field (no estimate succeeded) answers nothing; callers fall back. The
        // tree keeps its own copy of the points; ours goes.
        let index = SpatialIndex::from_positions(points)
            .ok()
            .map(|(index, _)| index);
        Self {
            index,
            tensors,
            unsymmetric,
            kappas,
            cell,
            estimator,
        }
    }

    /// The shape of tensor `i`.
    fn shape(&self, i: usize, tensor: &Tensor) -> Mat3 {
        if !self.unsymmetric.is_empty()
            && let Ok(at) = self
                .unsymmetric
                .binary_search_by_key(&i, |&(j, _)| j as usize)
        {
            return self.unsymmetric[at].1;
        }
        tensor.shape()
    }

    /// Bytes held: the tensors, their curvatures and their index.
    #[must_use]
    pub fn memory_bytes(&self) -> usize {
        self.tensors.capacity() * std::mem::size_of::<Tensor>()
            + self.unsymmetric.capacity() * std::mem::size_of::<(u32, Mat3)>()
            + self.kappas.capacity() * std::mem::size_of::<Real>()
            + self.index.as_ref().map_or(0, SpatialIndex::memory_bytes)
    }

    /// The estimator sampled.
    #[must_use]
    pub const fn estimator(&self) -> CurvatureEstimator {
        self.estimator
    }

    /// Number of sampled tensors.
    #[must_use]
    pub fn len(&self) -> usize {
        self.tensors.len()
    }

    /// Whether no tensor was sampled.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.tensors.is_empty()
    }

    /// The curvature at `point`, a surface point with unit normal `normal`: the nearest
    /// sampled tensor, rotated into the tangent plane of `normal`. `None` where the field
    /// cannot answer: the nearest sample is more than two cells away (no estimate there),
    /// faces away from `normal` (another sheet), or is farther than [`Self::TRANSPORT_FRACTION`]
    /// of its own radius of curvature (where curvature may vary faster than the grid
    /// resolves; the caller should evaluate the estimator at the point, as
    /// [`CurvatureField::curvature`] does).
    #[must_use]
    pub fn at(&self, point: Vec3, normal: Vec3) -> Option<LocalCurvature> {
        let index = self.index.as_ref()?;
        let nearest = index.nearest(point);
        if !(nearest.dist2 <= 4.0 * self.cell * self.cell) {
            return None;
        }
        let sample = self.tensors.get(nearest.index)?;
        if !(sample.normal.dot(normal) > 0.5) {
            return None;
        }
        let kappa = *self.kappas.get(nearest.index)?;
        if !(nearest.dist2 * kappa * kappa <= Self::TRANSPORT_FRACTION * Self::TRANSPORT_FRACTION) {
            return None;
        }
        let r = Mat3::from_quat(DQuat::from_rotation_arc(sample.normal, normal));
        let p = Mat3::IDENTITY - outer(normal, normal);
        let shape = self.shape(nearest.index, sample);
        let moved = p * (r * shape * r.transpose()) * p;
        Some(LocalCurvature {
            point,
            normal,
            shape: (moved + moved.transpose()) * 0.5,
        })
    }

    /// The curvature at the surface sample `s`: from the field where it can answer
    /// ([`CurvatureField::at`]), else the estimator evaluated at the point, else (a
    /// degenerate fit) the closed form. `None` only where the gradient vanishes.
    #[must_use]
    pub fn curvature(&self, surface: &MlsSurface, s: &FieldSample) -> Option<LocalCurvature> {
        let base = LocalCurvature::from_sample(s)?;
        self.at(s.point, base.normal)
            .or_else(|| surface.curvature_from_sample(s, self.estimator).ok())
            .or(Some(base))
    }
}
