//! The MLS surface: [`MlsSurface`] and the quantities it evaluates.
//!
//! - [`MlsSurface::normal_field`]: n(x), eq. 2
//! - [`MlsSurface::energy`]: e(y, a), eq. 4
//! - [`MlsSurface::implicit`]: g(x), eq. 5/9, value only
//! - [`MlsSurface::sample`]: g, exact ∇g and Hessian ([`FieldSample`])
//! - [`MlsSurface::project`]: the Amenta–Kil projection ψ ([`Projection`])
//! - curvature: [`FieldSample::section_curvature`], [`FieldSample::normal_curvature`],
//!   [`FieldSample::vertical_curvature`], [`FieldSample::curvature`] ([`Curvature`])
//! - [`MlsSurface::patch`]: many evaluations near one place with one neighbour query
//!   ([`Patch`])
//! - robust curvature: [`MlsSurface::curvature_at`] with a [`crate::CurvatureEstimator`]
//!   ([`LocalCurvature`])
//! - where the data stops: [`MlsSurface::data_coverage`], [`MlsSurface::is_within_data`]
//!   ([`DataEdge`])
//! - the data-driven scale: [`MlsSurface::leave_one_out`] ([`LeaveOneOut`])

mod apss;
mod bandwidth;
mod boundary;
mod cached;
mod curvature;
mod kernel;
mod patch;
mod projection;
mod robust;

pub use bandwidth::{LeaveOneOut, ScaleOffset};
pub use boundary::{DataCoverage, DataEdge};
pub use cached::CurvatureField;
pub use curvature::Curvature;
pub use patch::Patch;
pub use projection::Projection;
pub use robust::LocalCurvature;

use std::cell::RefCell;

use kernel::Near;

use crate::cloud::{Aabb, PointCloud};
use crate::error::{MlsError, Result};
use crate::math::{Mat3, Real, Vec3, exp_weight};
use crate::normals::{NormalsReport, compute_normals_with};
use crate::options::{Scale, SurfaceKind, SurfaceOptions};
use crate::spatial::{Neighbor, SpatialIndex, density_spacing, point_spacing};

/// g and its exact derivatives at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldSample {
    /// The query point.
    pub point: Vec3,
    /// g(x), eq. 9. Zero on the surface, growing outward (with outward normals).
    pub g: Real,
    /// ∇g(x), exact.
    pub gradient: Vec3,
    /// The Hessian of g at x, exact (symmetric).
    pub hessian: Mat3,
    /// The normal field n(x) (eq. 2), unit.
    pub normal: Vec3,
    /// Σ θᵢ over the neighbours within the cutoff: how much data supports x.
    pub weight_sum: Real,
    /// Number of neighbours within the cutoff.
    pub neighbors: usize,
}

/// The normal field n(x) of eq. 2 at one point ([`MlsSurface::normal_field`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalFieldValue {
    /// n(x), unit.
    pub normal: Vec3,
    /// Σ θᵢ over the neighbours within the cutoff: how much data supports x.
    pub weight_sum: Real,
}

/// g(x) without derivatives ([`MlsSurface::implicit`], [`Patch::implicit`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldValue {
    /// g(x), eq. 9. Zero on the surface, growing outward (with outward normals).
    pub g: Real,
    /// Σ θᵢ over the neighbours within the cutoff.
    pub weight_sum: Real,
}

/// g(x) with its exact gradient, without the Hessian ([`MlsSurface::gradient`],
/// [`Patch::gradient`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldGradient {
    /// g(x), eq. 9.
    pub g: Real,
    /// ∇g(x), exact.
    pub gradient: Vec3,
    /// The normal field n(x) (eq. 2), unit.
    pub normal: Vec3,
    /// Σ θᵢ over the neighbours within the cutoff.
    pub weight_sum: Real,
}

/// The moving-least-squares surface of a point cloud.
///
/// Built once by [`MlsSurface::new`], which validates the cloud and options, computes
/// normals if needed and chooses `h`. Every query takes `&self` and may run on many threads.
#[derive(Debug)]
pub struct MlsSurface {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    index: SpatialIndex,
    h: Real,
    /// αᵢ = 1/hᵢ² per point (all equal unless the scale is adaptive).
    alphas: Alphas,
    /// Whether the αᵢ differ (then each neighbour is cut off at its own `cutoff × hᵢ`).
    adaptive: bool,
    cutoff_radius: Real,
    spacing: Real,
    nn_spacing: Real,
    typical_weight: Real,
    min_weight: Real,
    bbox: Aabb,
    normals_computed: bool,
    components: usize,
    /// Exact duplicate points merged before anything else ([`PointCloud::remove_duplicates`]).
    duplicates: usize,
    /// What the check of the given normals found, when it re-oriented them.
    normals_report: Option<NormalsReport>,
    options: SurfaceOptions,
    /// The local spacing of [`MlsSurface::data_coverage`] at each input point, found the
    /// first time a point is the nearest one (see `boundary.rs`).
    local_spacings: boundary::LocalSpacings,
}

/// The αᵢ = 1/hᵢ² of the points: one value for all (the usual, fixed scale: no array of
/// 8 bytes a point) or one per point (an adaptive scale).
#[derive(Debug, Clone)]
enum Alphas {
    /// The same α for the `len` points.
    Uniform { alpha: Real, len: usize },
    /// One α per point.
    PerPoint(Vec<Real>),
}

impl Alphas {
    /// 1/h² for `len` points.
    fn uniform(h: Real, len: usize) -> Self {
        Self::Uniform {
            alpha: 1.0 / (h * h),
            len,
        }
    }

    /// αᵢ of point `i`, `None` past the end.
    #[inline]
    fn get(&self, i: usize) -> Option<Real> {
        match self {
            Self::Uniform { alpha, len } => (i < *len).then_some(*alpha),
            Self::PerPoint(alphas) => alphas.get(i).copied(),
        }
    }

    /// αᵢ of point `i`, an index the spatial index returned (so within the points; the
    /// uniform α whatever `i`, 0 past the end of a per-point array, never a panic).
    #[inline]
    fn at(&self, i: usize) -> Real {
        match self {
            Self::Uniform { alpha, .. } => *alpha,
            Self::PerPoint(alphas) => alphas.get(i).copied().unwrap_or(0.0),
        }
    }
}

thread_local! {
    static SCRATCH: RefCell<(Vec<Neighbor>, Vec<Near>)> = const { RefCell::new((Vec::new(), Vec::new())) };
}

/// How many points of a cloud at least: fewer cannot define a surface patch.
pub const MIN_POINTS: usize = 4;

/// Checks given normals against their neighbours ([`crate::normals`]' consistency check, one
/// k-NN pass) and re-orients them along the spanning tree when too many disagree.
fn reorient_if_inconsistent(
    positions: &[Vec3],
    normals: &mut [Vec3],
    index: &SpatialIndex,
    options: &SurfaceOptions,
    limits: &crate::limits::Limits,
) -> Result<Option<NormalsReport>> {
    let (disagreeing, pairs) = crate::normals::disagreement(positions, normals, index);
    if disagreeing <= crate::normals::INCONSISTENT_FRACTION {
        return Ok(None);
    }
    crate::normals::check_neighbors(positions.len(), options.normal_neighbors, limits)?;
    let k = options
        .normal_neighbors
        .min(positions.len().saturating_sub(1));
    let orientation = crate::normals::orient_normals(positions, index, normals, k)?;
    Ok(Some(NormalsReport {
        disagreeing,
        pairs,
        flipped: orientation.flipped,
    }))
}

impl MlsSurface {
    /// Builds the surface: validates the cloud, indexes it, picks `h`, computes and orients
    /// normals when absent (or when asked), and measures the typical weight sum.
    ///
    /// # Errors
    /// Invalid clouds ([`PointCloud::validate`]), invalid options, and an `h` that does not
    /// fit the cloud: so small that points see no neighbour, or so large that it spans the
    /// whole model ([`MlsError::InvalidParameter`] with a hint naming the suggested `h`).
    pub fn new(mut cloud: PointCloud, options: &SurfaceOptions) -> Result<Self> {
        cloud.validate(MIN_POINTS)?;
        // Exact copies first: they fool every nearest-neighbour estimate (the spacing, h,
        // the normals); what is left must still be a surface.
        let duplicates = cloud.remove_duplicates();
        if duplicates > 0 {
            cloud.validate(MIN_POINTS)?;
        }
        if !(options.cutoff.is_finite() && options.cutoff >= 1.0 && options.cutoff <= 10.0) {
            return Err(MlsError::invalid(
                "cutoff",
                options.cutoff,
                "the Gaussian cutoff is in units of h and must be in [1, 10]; 3 is usual",
            ));
        }
        if !(options.min_weight_ratio.is_finite() && (0.0..1.0).contains(&options.min_weight_ratio))
        {
            return Err(MlsError::invalid(
                "min_weight_ratio",
                options.min_weight_ratio,
                "must be in [0, 1)",
            ));
        }
        if !(options.projection_tolerance > 0.0 && options.projection_tolerance < 1e-2) {
            return Err(MlsError::invalid(
                "projection_tolerance",
                options.projection_tolerance,
                "must be in (0, 0.01) (units of h)",
            ));
        }
        let bbox = cloud.bbox().ok_or(MlsError::TooFewPoints {
            found: 0,
            needed: MIN_POINTS,
        })?;
        // The tree is built over the cloud's own positions (no copy of them for kiddo).
        let (index, positions) =
            SpatialIndex::from_positions(std::mem::take(&mut cloud.positions))?;
        cloud.positions = positions;
        let spacing = density_spacing(&index, &cloud.positions, 16, 4096);
        let nn_spacing = point_spacing(&index, &cloud.positions, 4096);
        let h = choose_h(options.scale, spacing, &bbox)?;
        let (alphas, adaptive, h, h_max) = match options.scale {
            Scale::Adaptive { factor } => {
                let hs: Vec<Real> = local_spacings(&index, &cloud.positions)
                    .into_iter()
                    .map(|s| factor * s)
                    .collect();
                let mut sorted = hs.clone();
                let mid = sorted.len() / 2;
                let (_, median, _) = sorted.select_nth_unstable_by(mid, Real::total_cmp);
                let median = *median;
                if !(median > 0.0 && median.is_finite()) {
                    return Err(MlsError::DegenerateCloud {
                        reason: "cannot estimate the local spacing for an adaptive h".to_string(),
                    });
                }
                let hs: Vec<Real> = hs
                    .into_iter()
                    .map(|hi| hi.clamp(0.5 * median, 2.0 * median))
                    .collect();
                let h_max = hs.iter().copied().fold(0.0, Real::max);
                let alphas = Alphas::PerPoint(hs.iter().map(|hi| 1.0 / (hi * hi)).collect());
                choose_h(Scale::Fixed(median), spacing, &bbox)?;
                (alphas, true, median, h_max)
            }
            _ => (Alphas::uniform(h, cloud.positions.len()), false, h, h),
        };
        let cutoff_radius = options.cutoff * h_max;

        let limits = options.limits.unwrap_or_default();
        let mut normals_report = None;
        let (normals, normals_computed, components) = match cloud.normals.take() {
            Some(mut normals) if !options.recompute_normals => {
                if options.check_normals {
                    normals_report = reorient_if_inconsistent(
                        &cloud.positions,
                        &mut normals,
                        &index,
                        options,
                        &limits,
                    )?;
                }
                (normals, false, 0)
            }
            _ => {
                // The neighbour count before anything is allocated for it.
                crate::normals::check_neighbors(
                    cloud.positions.len(),
                    options.normal_neighbors,
                    &limits,
                )?;
                let estimate = compute_normals_with(
                    &cloud.positions,
                    &index,
                    h,
                    options.normal_neighbors,
                    options.normal_smoothing,
                )?;
                (estimate.normals, true, estimate.components)
            }
        };

        let mut surface = Self {
            positions: cloud.positions,
            normals,
            index,
            h,
            alphas,
            adaptive,
            cutoff_radius,
            spacing,
            nn_spacing,
            typical_weight: 0.0,
            min_weight: 0.0,
            bbox,
            normals_computed,
            components,
            duplicates,
            normals_report,
            options: *options,
            local_spacings: boundary::LocalSpacings::default(),
        };
        surface.typical_weight = surface.measure_typical_weight();
        if !(surface.typical_weight > 1.0 + 1e-9) {
            return Err(MlsError::invalid(
                "h",
                h,
                format!(
                    "h is too small for this cloud: a point sees (almost) no neighbour within {} h \
                     (typical weight sum {:.3}). The point spacing is {spacing:.4e}; try h ≥ {:.4e}",
                    options.cutoff,
                    surface.typical_weight,
                    SurfaceOptions::DEFAULT_AUTO_FACTOR * spacing
                ),
            ));
        }
        if let Scale::FromData {
            min_factor,
            max_factor,
            confidence,
        } = options.scale
        {
            surface.adopt_data_scale(min_factor, max_factor, confidence);
            surface.typical_weight = surface.measure_typical_weight();
        }
        if let Scale::FromNoise {
            reference,
            min_factor,
            max_factor,
        } = options.scale
        {
            // The normals stay those of the usual automatic h: estimated again at the
            // larger h of a noisy cloud, they made no difference on the noisy cans and
            // were worse on the merged range scans (docs/accuracy.md), at twice the cost.
            let h = surface.noise_scale(reference, min_factor, max_factor);
            surface.set_uniform_scale(h);
            surface.typical_weight = surface.measure_typical_weight();
        }
        if let Scale::Local {
            min_factor,
            max_factor,
            tolerance,
        } = options.scale
        {
            // The normals stay those of the usual automatic h, as for the noise rule.
            surface.adopt_local_scale(min_factor, max_factor, tolerance)?;
            surface.typical_weight = surface.measure_typical_weight();
        }
        surface.min_weight = options.min_weight_ratio * surface.typical_weight;
        Ok(surface)
    }

    fn measure_typical_weight(&self) -> Real {
        use rayon::prelude::*;
        let stride = (self.positions.len() / 2048).max(1);
        // In parallel (the surface stage is otherwise sequential here); the median of the
        // collected sums does not depend on the threads.
        let mut weights: Vec<Real> = self
            .positions
            .par_iter()
            .step_by(stride)
            .map(|p| self.with_neighbors(*p, |near| near.iter().map(|n| n.theta).sum::<Real>()))
            .collect();
        let mid = weights.len() / 2;
        if weights.is_empty() {
            return 0.0;
        }
        let (_, median, _) = weights.select_nth_unstable_by(mid, Real::total_cmp);
        *median
    }

    /// Runs `f` on the neighbours of `x` within the cutoff, with rᵢ and θᵢ filled in.
    fn with_neighbors<T>(&self, x: Vec3, f: impl FnOnce(&[Near]) -> T) -> T {
        self.with_neighbors_radius(x, self.cutoff_radius, true, f)
    }

    /// Runs `f` on the points within `radius` of `x`; with `cutoff`, only on those within
    /// their own cutoff (`cutoff × hᵢ`, which matters for an adaptive scale).
    fn with_neighbors_radius<T>(
        &self,
        x: Vec3,
        radius: Real,
        cutoff: bool,
        f: impl FnOnce(&[Near]) -> T,
    ) -> T {
        with_scratch(|found, near| {
            self.index.within_radius(x, radius, found);
            near.clear();
            let c2 = self.options.cutoff * self.options.cutoff;
            let filter = cutoff && self.adaptive;
            near.extend(found.iter().filter_map(|nb| {
                let alpha = self.alphas.at(nb.index);
                (!filter || alpha * nb.dist2 <= c2).then(|| Near {
                    r: x - self.positions[nb.index],
                    theta: exp_weight(-alpha * nb.dist2),
                    v: self.normals[nb.index],
                    alpha,
                })
            }));
            f(near)
        })
    }

    /// Runs `f` on every point within `radius` of `x` with rᵢ, vᵢ and αᵢ filled in and no
    /// weight (θᵢ = 0): for callers that weigh the points themselves (the quadric fit),
    /// which then pay for no exp per point.
    fn with_points_within<T>(&self, x: Vec3, radius: Real, f: impl FnOnce(&[Near]) -> T) -> T {
        with_scratch(|found, near| {
            self.index.within_radius(x, radius, found);
            near.clear();
            near.extend(found.iter().map(|nb| Near {
                r: x - self.positions[nb.index],
                theta: 0.0,
                v: self.normals[nb.index],
                alpha: self.alphas.at(nb.index),
            }));
            f(near)
        })
    }

    /// The Gaussian scale `h` (the median hᵢ for an adaptive scale).
    #[must_use]
    pub fn h(&self) -> Real {
        self.h
    }

    /// The Gaussian scale hᵢ of input point `i` (`h` unless the scale is adaptive).
    /// `None` past the end.
    #[must_use]
    pub fn point_h(&self, i: usize) -> Option<Real> {
        self.alphas.get(i).map(|a| 1.0 / a.sqrt())
    }

    /// Whether the scale is per point ([`Scale::Adaptive`]).
    #[must_use]
    pub fn is_adaptive(&self) -> bool {
        self.adaptive
    }

    /// The neighbour query radius: `c·h` (`c·max hᵢ` for an adaptive scale).
    #[must_use]
    pub fn cutoff_radius(&self) -> Real {
        self.cutoff_radius
    }

    /// The point spacing from local density (see [`crate::density_spacing`]).
    #[must_use]
    pub fn spacing(&self) -> Real {
        self.spacing
    }

    /// The median nearest-neighbour distance.
    #[must_use]
    pub fn nearest_neighbor_spacing(&self) -> Real {
        self.nn_spacing
    }

    /// The median weight sum Σθ at the input points.
    #[must_use]
    pub fn typical_weight(&self) -> Real {
        self.typical_weight
    }

    /// The weight sum below which a root of g is not accepted.
    #[must_use]
    pub fn min_weight(&self) -> Real {
        self.min_weight
    }

    /// The input's bounding box.
    #[must_use]
    pub fn bbox(&self) -> Aabb {
        self.bbox
    }

    /// The input positions.
    #[must_use]
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    /// The per-point normals used (given or computed), unit and outward.
    #[must_use]
    pub fn point_normals(&self) -> &[Vec3] {
        &self.normals
    }

    /// How many exact duplicate points were merged into their first copy before the
    /// surface was built ([`PointCloud::remove_duplicates`]); [`MlsSurface::positions`]
    /// holds the points kept.
    #[must_use]
    pub fn duplicates_removed(&self) -> usize {
        self.duplicates
    }

    /// Whether the normals were computed here (rather than read from the input).
    #[must_use]
    pub fn normals_computed(&self) -> bool {
        self.normals_computed
    }

    /// `Some` when the input's normals disagreed with their neighbours (more than
    /// [`crate::INCONSISTENT_NORMALS_FRACTION`] of neighbour pairs pointing opposite ways, on
    /// one sheet) and were re-oriented along a spanning tree before the surface was built:
    /// the caller should warn ([`NormalsReport::message`]) and suggest recomputing them.
    /// `None` when they were consistent, computed here, or not checked
    /// ([`SurfaceOptions::check_normals`]).
    #[must_use]
    pub fn normals_reoriented(&self) -> Option<NormalsReport> {
        self.normals_report
    }

    /// Connected components found when orienting computed normals (0 if given).
    #[must_use]
    pub fn normal_components(&self) -> usize {
        self.components
    }

    /// The k-d tree over the input.
    #[must_use]
    pub fn index(&self) -> &SpatialIndex {
        &self.index
    }

    /// The options the surface was built with.
    #[must_use]
    pub fn options(&self) -> &SurfaceOptions {
        &self.options
    }

    /// The normal field n(x) of eq. 2 and the weight sum there.
    ///
    /// # Errors
    /// [`MlsError::NoSurfaceNearby`] where no point is within the cutoff or the weighted
    /// normals cancel.
    pub fn normal_field(&self, x: Vec3) -> Result<NormalFieldValue> {
        self.with_neighbors(x, |near| {
            let sum = kernel::normal_sum(near);
            let len = sum.m.length();
            if len > 0.0 && sum.weight_sum > 0.0 {
                Ok(NormalFieldValue {
                    normal: sum.m / len,
                    weight_sum: sum.weight_sum,
                })
            } else {
                Err(MlsError::NoSurfaceNearby {
                    point: x,
                    weight_sum: sum.weight_sum,
                })
            }
        })
    }

    /// The energy e(y, a) of eq. 4: Σ ((y − qᵢ)·a)² θ(y, qᵢ), for a unit direction `a`.
    #[must_use]
    pub fn energy(&self, y: Vec3, a: Vec3) -> Real {
        self.with_neighbors(y, |near| {
            near.iter()
                .map(|p| {
                    let d = p.r.dot(a);
                    d * d * p.theta
                })
                .sum()
        })
    }

    /// g(x) (eq. 9) and the weight sum there, without derivatives.
    ///
    /// # Errors
    /// [`MlsError::NoSurfaceNearby`] where n(x) is undefined.
    pub fn implicit(&self, x: Vec3) -> Result<FieldValue> {
        self.with_neighbors(x, |near| self.value_near(near, x))
    }

    /// g, its exact gradient, the normal field n(x) and the weight sum, without the
    /// Hessian (about half the cost of [`MlsSurface::sample`]).
    ///
    /// # Errors
    /// [`MlsError::NoSurfaceNearby`] where n(x) is undefined.
    pub fn gradient(&self, x: Vec3) -> Result<FieldGradient> {
        self.with_neighbors(x, |near| self.gradient_near(near, x))
    }

    /// g with its exact gradient and Hessian at `x`.
    ///
    /// # Errors
    /// [`MlsError::NoSurfaceNearby`] where n(x) is undefined.
    pub fn sample(&self, x: Vec3) -> Result<FieldSample> {
        self.with_neighbors(x, |near| self.sample_near(near, x))
    }

    /// Which MLS surface this is ([`SurfaceOptions::kind`]).
    #[must_use]
    pub fn kind(&self) -> SurfaceKind {
        self.options.kind
    }

    /// g of one neighbourhood of `x`, by the surface's definition (the one place
    /// [`MlsSurface::implicit`] and [`Patch::implicit`] choose it).
    fn value_near(&self, near: &[Near], x: Vec3) -> Result<FieldValue> {
        let value = match self.options.kind {
            SurfaceKind::AmentaKil => {
                let sum = kernel::normal_sum(near);
                let len = sum.m.length();
                (len > 0.0).then(|| FieldValue {
                    g: kernel::implicit_value(near, sum.m / len),
                    weight_sum: sum.weight_sum,
                })
            }
            SurfaceKind::Apss => apss::value(near),
        };
        value.ok_or_else(|| MlsError::NoSurfaceNearby {
            point: x,
            weight_sum: near.iter().map(|n| n.theta).sum(),
        })
    }

    /// g and ∇g of one neighbourhood of `x`, by the surface's definition.
    fn gradient_near(&self, near: &[Near], x: Vec3) -> Result<FieldGradient> {
        match self.options.kind {
            SurfaceKind::AmentaKil => kernel::value_gradient(near),
            SurfaceKind::Apss => apss::value_gradient(near),
        }
        .ok_or(MlsError::NoSurfaceNearby {
            point: x,
            weight_sum: 0.0,
        })
    }

    /// The full [`FieldSample`] of one neighbourhood of `x`, by the surface's definition.
    fn sample_near(&self, near: &[Near], x: Vec3) -> Result<FieldSample> {
        match self.options.kind {
            SurfaceKind::AmentaKil => field_sample(near, x),
            SurfaceKind::Apss => apss::jet(near)
                .map(|j| FieldSample {
                    point: x,
                    g: j.g,
                    gradient: j.gradient,
                    hessian: j.hessian,
                    normal: j.normal,
                    weight_sum: j.weight_sum,
                    neighbors: near.len(),
                })
                .ok_or(MlsError::NoSurfaceNearby {
                    point: x,
                    weight_sum: 0.0,
                }),
        }
    }

    /// Whether a zero of g at this sample is a true surface point rather than a spurious
    /// zero (DESIGN.md): enough data nearby, and g increasing along n (an energy minimum,
    /// not a maximum between two sheets).
    #[must_use]
    pub fn is_valid_root(&self, s: &FieldSample) -> bool {
        s.weight_sum >= self.min_weight && s.gradient.dot(s.normal) > 0.0
    }

    /// [`MlsSurface::is_valid_root`] for a [`FieldGradient`] (the same test: it needs no
    /// Hessian).
    #[must_use]
    pub fn is_valid_gradient_root(&self, s: &FieldGradient) -> bool {
        s.weight_sum >= self.min_weight && s.gradient.dot(s.normal) > 0.0
    }
}

/// The full [`FieldSample`] of one neighbourhood (shared by the surface and [`Patch`]).
fn field_sample(near: &[Near], x: Vec3) -> Result<FieldSample> {
    kernel::jet(near)
        .map(|j| FieldSample {
            point: x,
            g: j.g,
            gradient: j.gradient,
            hessian: j.hessian,
            normal: j.normal.n,
            weight_sum: j.weight_sum,
            neighbors: near.len(),
        })
        .ok_or(MlsError::NoSurfaceNearby {
            point: x,
            weight_sum: 0.0,
        })
}

/// Runs `f` on this thread's neighbour buffers. A re-entrant call (f querying the surface
/// again) would find them borrowed; it gets fresh buffers then.
fn with_scratch<T>(f: impl FnOnce(&mut Vec<Neighbor>, &mut Vec<Near>) -> T) -> T {
    SCRATCH.with(|cell| {
        let mut fresh = (Vec::new(), Vec::new());
        let mut guard = cell.try_borrow_mut();
        let (found, near) = match guard.as_deref_mut() {
            Ok(bufs) => (&mut bufs.0, &mut bufs.1),
            Err(_) => (&mut fresh.0, &mut fresh.1),
        };
        f(found, near)
    })
}

fn choose_h(scale: Scale, spacing: Real, bbox: &Aabb) -> Result<Real> {
    let size = bbox.diagonal();
    let h = match scale {
        Scale::Auto { factor } | Scale::Adaptive { factor } => {
            positive(
                "factor",
                factor,
                "the automatic h is factor × spacing; the factor must be positive (4 is usual)",
            )?;
            if !(spacing > 0.0) {
                return Err(MlsError::DegenerateCloud {
                    reason: "every point has duplicates at the same place; cannot estimate spacing"
                        .to_string(),
                });
            }
            factor * spacing
        }
        Scale::Fixed(h) => h,
        Scale::FromNoise {
            reference,
            min_factor,
            max_factor,
        } => {
            positive(
                "reference",
                reference,
                "the noise (in spacings) at which h is 2.5 spacings; 0.1 is usual",
            )?;
            data_scale_start(min_factor, max_factor, spacing, "2.5 and 4")?
        }
        Scale::Local {
            min_factor,
            max_factor,
            tolerance,
        } => {
            positive(
                "tolerance",
                tolerance,
                "the share by which the local error of the scale kept may exceed the \
                 smallest; 0.1 is usual",
            )?;
            data_scale_start(min_factor, max_factor, spacing, "1.25 and 4")?
        }
        Scale::FromData {
            min_factor,
            max_factor,
            confidence,
        } => {
            positive(
                "confidence",
                confidence,
                "the half-width of the confidence intervals, in noise widths; 1 is usual",
            )?;
            data_scale_start(min_factor, max_factor, spacing, "2 and 6")?
        }
    };
    positive("h", h, "h must be a positive length in input units")?;
    if h > 0.5 * size && !matches!(scale, Scale::Fixed(_)) {
        // No h was given: the points are too far apart for any (an h below the spacing
        // sees no neighbours), and suggesting the automatic h again would say nothing.
        return Err(MlsError::DegenerateCloud {
            reason: format!(
                "the points are too sparse to define a surface: at their spacing \
                 ({spacing:.4e}) the automatic h ({h:.4e}) would span more than half the \
                 model ({size:.4e}), and a smaller h sees no neighbours. A surface needs \
                 many more points than this cloud has"
            ),
        });
    }
    if h > 0.5 * size {
        return Err(MlsError::invalid(
            "h",
            h,
            format!(
                "h is so large that the surface blurs away: it exceeds half the model size \
                 ({size:.4e}). The point spacing is {spacing:.4e}; try h ≈ {:.4e}, the automatic h",
                SurfaceOptions::DEFAULT_AUTO_FACTOR * spacing
            ),
        ));
    }
    Ok(h)
}

/// `value` if it is finite and positive, else [`MlsError::InvalidParameter`] naming it.
fn positive(name: &'static str, value: Real, hint: &'static str) -> Result<Real> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(MlsError::invalid(name, value, hint))
    }
}

/// The h the data-driven scales start from (for the normals and the noise estimate): the
/// usual automatic h within [`min_factor`, `max_factor`] × spacing, once the range is
/// checked (`usual` names the usual bounds in the message).
fn data_scale_start(
    min_factor: Real,
    max_factor: Real,
    spacing: Real,
    usual: &str,
) -> Result<Real> {
    if !(min_factor.is_finite()
        && min_factor > 0.0
        && max_factor.is_finite()
        && max_factor >= min_factor
        && max_factor <= 20.0)
    {
        return Err(MlsError::invalid(
            "max_factor",
            max_factor,
            format!(
                "the data-driven h ranges over [min_factor, max_factor] × spacing: \
                 0 < min_factor ≤ max_factor ≤ 20 ({usual} are usual)"
            ),
        ));
    }
    if !(spacing > 0.0) {
        return Err(MlsError::DegenerateCloud {
            reason: "every point has duplicates at the same place; cannot estimate spacing"
                .to_string(),
        });
    }
    Ok(SurfaceOptions::DEFAULT_AUTO_FACTOR.clamp(min_factor, max_factor) * spacing)
}

/// The local density spacing `sqrt(π r_k² / k)` (k = 16) at every point, averaged over the
/// point's k nearest neighbours to steady it (see [`Scale::Adaptive`]).
fn local_spacings(index: &SpatialIndex, positions: &[Vec3]) -> Vec<Real> {
    use rayon::prelude::*;
    const K: usize = 16;
    let k = K.min(positions.len().saturating_sub(1)).max(1);
    let raw_and_near: Vec<(Real, Vec<usize>)> = positions
        .par_iter()
        .map_init(Vec::new, |buf, p| {
            index.k_nearest(*p, k + 1, buf);
            let found = buf.len().saturating_sub(1).max(1);
            let r2 = buf.last().map_or(0.0, |n| n.dist2);
            (
                (std::f64::consts::PI * r2 / found as Real).sqrt(),
                buf.iter().map(|n| n.index).collect(),
            )
        })
        .collect();
    raw_and_near
        .par_iter()
        .map(|(_, near)| {
            let sum: Real = near.iter().map(|&j| raw_and_near[j].0).sum();
            sum / near.len().max(1) as Real
        })
        .collect()
}

#[cfg(test)]
mod apss_tests;
#[cfg(test)]
mod bandwidth_tests;
#[cfg(test)]
mod boundary_tests;
#[cfg(test)]
mod tests;
