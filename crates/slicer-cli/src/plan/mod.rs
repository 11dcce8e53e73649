//! Layer planning: where to put the slices, from surface samples and a cusp bound.
//!
//! Entry point: [`plan_layers`] (samples, build axis, height range, [`PlanOptions`]) →
//! [`LayerPlan`]. The pieces:
//! - [`cusp`]: the exact cusp of one layer wall against the osculating circle
//!   ([`cusp_height`], [`wall_deviation`], [`layer_deviation`]) and its inverse
//!   ([`max_thickness`]); every case is derived in the module docs and `docs/cusp.md`.
//! - `adaptive`: the greedy bottom-up stack and the exact post-check that splits a violating
//!   layer; [`fewest_layers`] for the optimum of a thickness function.
//! - `uniform`: a fixed thickness.
//!
//! # What the planner guarantees, and what it cannot
//!
//! *Cusp.* Every sample is first given an admissible thickness `d_s`: the largest thickness
//! whose cusp against the sample's osculating circle is within the bound wherever the sample
//! sits in the layer (bottom, middle or top, relative to the cut its facing asks for; the
//! closed form [`max_thickness`] at the cut, bisected down where another position is worse),
//! clamped to `[layer_min, layer_max]`. Layers are stacked greedily so that no layer is
//! thicker than any sample inside it allows: a bump between two slices still limits its
//! layer. Then every layer is checked with the position-aware [`layer_deviation`] of every
//! sample inside it (the sample's circle, cut at the layer's real slice height) and split
//! while it exceeds the cusp. Only `layer_min` can stop a split; such layers are counted in
//! [`LayerPlan::cusp_violations`]. Layers are half-open `[bottom, top)` for the stack (a
//! sample exactly on a boundary limits the layer above), closed for the check.
//!
//! *Containment.* One slice per layer extruded over the layer gives excess on up-facing and
//! deficit on down-facing surfaces when cut at the bottom, and the reverse when cut at the
//! top. Where a layer holds both (a sphere's equator, two bodies, an overhang beside a
//! dome) no single cut contains the nominal part: true containment needs the union
//! (excess) or intersection (deficient) of the top and bottom sections, which this planner
//! does not build. For [`Containment::Excess`] / [`Containment::Deficient`] it picks, per
//! layer, the end (bottom or top) whose wall deviates least on the forbidden side, and
//! reports that deviation ([`LayerDiagnostics::wrong_side`], never above the cusp) and
//! [`LayerPlan::containment_violations`]. [`Containment::Mid`] cuts at mid-height.

pub mod cusp;

mod adaptive;
pub(crate) mod adjust;
mod uniform;

use mls_core::{Real, Vec3};
use rayon::prelude::*;

use crate::field::Field;
use crate::model::Containment;

pub use adaptive::fewest_layers;
pub use cusp::{CutAt, WallDeviation, cusp_height, layer_deviation, max_thickness, wall_deviation};

/// A point on the surface with what the planner needs; the pipeline makes these by
/// projecting input points onto the MLS surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceSample {
    /// Height along the build axis.
    pub height: Real,
    /// Unit outward surface normal.
    pub normal: Vec3,
    /// Normal curvature of the vertical section (the normal section through the normal and
    /// the axis), negative where convex. Its inverse magnitude is the osculating radius ρ.
    pub vertical_curvature: Real,
}

/// How to plan the layers. Plain data; [`plan_layers`] validates it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct PlanOptions {
    /// Largest allowed cusp height δ, in model units. Default: [`PlanOptions::DEFAULT_CUSP`].
    pub cusp: Real,
    /// Which side of the nominal surface the layered part may lie on.
    /// Default: [`Containment::Mid`].
    pub containment: Containment,
    /// Thinnest layer the machine can build. Wins over the cusp bound: a layer that would
    /// need to be thinner is built at `layer_min` and reported. Default:
    /// [`PlanOptions::DEFAULT_LAYER_MIN`].
    pub layer_min: Real,
    /// Thickest layer the machine can build. Default: [`PlanOptions::DEFAULT_LAYER_MAX`].
    pub layer_max: Real,
    /// A fixed layer thickness instead of adaptive layers. Default: `None`.
    pub uniform: Option<Real>,
    /// Smallest osculating radius believed; smaller radii (noise, sharp creases) are raised
    /// to it. Default: 0 (no limit).
    pub rho_min: Real,
    /// Largest osculating radius believed for a curved sample; larger ones are lowered to it
    /// (a sample with curvature exactly 0 stays flat). Default: ∞ (no limit).
    pub rho_max: Real,
    /// Most layers a plan may have before it is refused as a mistake.
    /// Default: [`PlanOptions::DEFAULT_MAX_LAYERS`].
    pub max_layers: usize,
}

impl PlanOptions {
    /// Default cusp height.
    pub const DEFAULT_CUSP: Real = 0.05;
    /// Default thinnest layer.
    pub const DEFAULT_LAYER_MIN: Real = 0.05;
    /// Default thickest layer.
    pub const DEFAULT_LAYER_MAX: Real = 0.3;
    /// Default layer-count limit.
    pub const DEFAULT_MAX_LAYERS: usize = 1_000_000;

    /// Set the cusp height.
    #[must_use]
    pub const fn with_cusp(mut self, cusp: Real) -> Self {
        self.cusp = cusp;
        self
    }

    /// Set the containment.
    #[must_use]
    pub const fn with_containment(mut self, containment: Containment) -> Self {
        self.containment = containment;
        self
    }

    /// Set the layer limits.
    #[must_use]
    pub const fn with_layer_limits(mut self, layer_min: Real, layer_max: Real) -> Self {
        self.layer_min = layer_min;
        self.layer_max = layer_max;
        self
    }

    /// Use a uniform thickness (or adaptive layers with `None`).
    #[must_use]
    pub const fn with_uniform(mut self, uniform: Option<Real>) -> Self {
        self.uniform = uniform;
        self
    }

    /// Set the limits of the osculating radius.
    #[must_use]
    pub const fn with_rho_limits(mut self, rho_min: Real, rho_max: Real) -> Self {
        self.rho_min = rho_min;
        self.rho_max = rho_max;
        self
    }

    /// Set the layer-count limit.
    #[must_use]
    pub const fn with_max_layers(mut self, max_layers: usize) -> Self {
        self.max_layers = max_layers;
        self
    }
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self {
            cusp: Self::DEFAULT_CUSP,
            containment: Containment::Mid,
            layer_min: Self::DEFAULT_LAYER_MIN,
            layer_max: Self::DEFAULT_LAYER_MAX,
            uniform: None,
            rho_min: 0.0,
            rho_max: Real::INFINITY,
            max_layers: Self::DEFAULT_MAX_LAYERS,
        }
    }
}

/// One planned layer: the slab `[bottom, top]` and the height to cut its contour at.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlannedLayer {
    /// Lower bound of the slab along the axis.
    pub bottom: Real,
    /// Upper bound of the slab.
    pub top: Real,
    /// Where the contour should be cut (bottom, top or middle; see [`LayerDiagnostics::cut`]).
    pub slice_height: Real,
}

impl PlannedLayer {
    /// `top − bottom`.
    #[must_use]
    pub fn thickness(&self) -> Real {
        self.top - self.bottom
    }
}

/// What the planner measured for one layer, against the samples inside it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LayerDiagnostics {
    /// Where the contour is cut.
    pub cut: CutAt,
    /// Input index of the sample with the smallest admissible thickness in the layer.
    pub limiting_sample: Option<usize>,
    /// That sample's admissible thickness (clamped to the layer limits); `layer_max` when
    /// the layer holds no sample.
    pub admissible_thickness: Real,
    /// Measured wall deviation (largest over the samples, position-aware).
    pub deviation: WallDeviation,
    /// Input index of the sample with the largest measured cusp.
    pub worst_sample: Option<usize>,
    /// Deviation on the side the containment forbids (0 for mid, or when contained).
    pub wrong_side: Real,
    /// Whether the layer holds both up- and down-facing samples (a single cut cannot give
    /// true containment for both).
    pub mixed_facing: bool,
}

impl LayerDiagnostics {
    /// The measured cusp height of the layer.
    #[must_use]
    pub fn cusp(&self) -> Real {
        self.deviation.cusp()
    }
}

/// The plan: layers bottom-up, covering the height range exactly, and what was measured.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LayerPlan {
    /// The layers, bottom-up; the first starts at the range's minimum, the last ends at
    /// its maximum, each starts where the previous ends.
    pub layers: Vec<PlannedLayer>,
    /// Per layer, what was measured.
    pub diagnostics: Vec<LayerDiagnostics>,
    /// The cusp bound planned for.
    pub cusp: Real,
    /// The containment asked for.
    pub containment: Containment,
    /// Largest measured cusp over all layers (the achieved cusp).
    pub max_cusp: Real,
    /// Largest deviation on the forbidden side over all layers.
    pub max_wrong_side: Real,
    /// Layers whose measured cusp exceeds the bound (only where `layer_min`, or a uniform
    /// thickness, forces it).
    pub cusp_violations: usize,
    /// Layers on which the single slice cannot give the asked containment.
    pub containment_violations: usize,
    /// Layers of the greedy stack before the exact post-check.
    pub greedy_layers: usize,
    /// Layers split by the post-check.
    pub splits: usize,
    /// Samples used (inside the height range).
    pub samples_used: usize,
    /// Samples outside the height range, ignored.
    pub samples_outside_range: usize,
}

/// Why a plan could not be made. Every variant is the caller's input, named, with a fix.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// An option is not a positive finite length (the cusp, a layer limit, the uniform
    /// thickness).
    ///
    /// How to fix: give a positive length in model units.
    #[error("{field} = {value}: {expected}")]
    InvalidValue {
        /// The option.
        field: Field,
        /// The value given.
        value: Real,
        /// What it must be.
        expected: &'static str,
    },
    /// `layer_min > layer_max`.
    ///
    /// How to fix: swap them, or lower `layer_min` / raise `layer_max`.
    #[error(
        "layer_min {layer_min} is larger than layer_max {layer_max}: the thinnest layer cannot be thicker than the thickest"
    )]
    ContradictoryLayerLimits {
        /// The thinnest layer asked for.
        layer_min: Real,
        /// The thickest layer asked for.
        layer_max: Real,
    },
    /// A thickness function given to [`fewest_layers`] returned a value that is not a
    /// positive finite length.
    #[error("the admissible thickness at height {height} is {value}, not a positive length")]
    InvalidThickness {
        /// Where.
        height: Real,
        /// The value returned.
        value: Real,
    },
    /// The osculating-radius limits are negative, NaN, or `rho_min > rho_max`.
    #[error(
        "osculating radius limits must satisfy 0 <= rho_min <= rho_max, got rho_min {rho_min}, rho_max {rho_max}"
    )]
    InvalidRadiusLimits {
        /// The smallest radius given.
        rho_min: Real,
        /// The largest radius given.
        rho_max: Real,
    },
    /// The build axis is zero or not finite.
    #[error("build axis must be a finite non-zero vector, got {axis}")]
    InvalidAxis {
        /// The axis given.
        axis: Vec3,
    },
    /// The height range is not finite or empty.
    ///
    /// How to fix: the range is the model's (min, max) height along the axis; a flat model
    /// has nothing to layer.
    #[error("height range must be finite with min < max, got ({min}, {max})")]
    InvalidRange {
        /// Lower end given.
        min: Real,
        /// Upper end given.
        max: Real,
    },
    /// No surface samples: adaptive planning needs them (and measuring any plan does).
    #[error("no surface samples to plan layers from; is the point cloud empty?")]
    NoSamples,
    /// A sample has a NaN or infinite field, or a zero normal.
    #[error("surface sample {index} has a non-finite or zero {field}")]
    InvalidSample {
        /// Index of the sample in the input.
        index: usize,
        /// `height`, `normal` or `vertical_curvature`.
        field: &'static str,
    },
    /// The plan would have more layers than allowed.
    ///
    /// How to fix: raise the cusp height, `layer_min` or the uniform thickness; check the
    /// model's units.
    #[error(
        "plan needs more than {limit} layers over a height of {height} ({reason}); \
         raise the cusp height or the layer thickness, or check the model's units"
    )]
    TooManyLayers {
        /// The limit.
        limit: usize,
        /// The model's height.
        height: Real,
        /// What makes the layers thin.
        reason: &'static str,
    },
    /// Heights are so large relative to the layer thickness that layers cannot advance in
    /// floating point.
    #[error("layer at height {height} cannot advance by {thickness} in floating point")]
    Precision {
        /// Where it happened.
        height: Real,
        /// The thickness that did not advance.
        thickness: Real,
    },
}

/// Relative allowance on the cusp bound for rounding: a layer whose measured cusp is within
/// `δ (1 + CUSP_TOLERANCE)` meets the bound.
pub const CUSP_TOLERANCE: Real = 1e-6;

/// A sample ready for planning: sorted by height, normal projected on the axis, curvature
/// clamped, admissible thickness computed.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Prepared {
    pub height: Real,
    pub normal_z: Real,
    pub kappa: Real,
    /// Admissible thickness wherever the sample sits in its layer (clamped to the layer
    /// limits): the per-sample greedy's bound.
    pub admissible: Real,
    /// Index in the caller's slice.
    pub index: usize,
}

/// The validated inputs shared by the planners.
#[derive(Debug)]
pub(crate) struct Problem {
    pub samples: Vec<Prepared>,
    pub range: (Real, Real),
    pub opts: PlanOptions,
    pub outside: usize,
}

/// Plan layers over `range` (the model's min and max height along `axis`) so that the cusp
/// measured against `samples` is at most `opts.cusp`.
///
/// Adaptive by default, uniform with `opts.uniform`. See the module docs for what is
/// guaranteed.
///
/// # Errors
/// [`PlanError`] for invalid options, samples, axis or range, or a plan with more than
/// `opts.max_layers` layers.
pub fn plan_layers(
    samples: &[SurfaceSample],
    axis: Vec3,
    range: (Real, Real),
    opts: &PlanOptions,
) -> Result<LayerPlan, PlanError> {
    Planner::new(samples, axis, range, opts)?.plan()
}

/// The samples of a plan, validated and prepared once: it plans ([`Planner::plan`], what
/// [`plan_layers`] does) and re-plans single layers afterwards ([`Planner::split`]), as the
/// pipeline does for a layer whose cusp measured against the surface exceeds the bound.
#[derive(Debug)]
pub struct Planner {
    problem: Problem,
}

impl Planner {
    /// Validates the options, axis, range and samples, and prepares the samples (sorted by
    /// height, each with its admissible thickness).
    ///
    /// # Errors
    /// As [`plan_layers`].
    pub fn new(
        samples: &[SurfaceSample],
        axis: Vec3,
        range: (Real, Real),
        opts: &PlanOptions,
    ) -> Result<Self, PlanError> {
        Ok(Self {
            problem: Problem::new(samples, axis, range, opts)?,
        })
    }

    /// [`Planner::new`] over samples it takes: each is prepared in its own slot (a sample
    /// and its prepared form are the same size), so no second array of the samples is
    /// made (10 M points: 147 MB, and as much again for the parallel collection). The
    /// same planner as [`Planner::new`] of the same samples.
    ///
    /// # Errors
    /// As [`plan_layers`].
    pub fn from_samples(
        samples: Vec<SurfaceSample>,
        axis: Vec3,
        range: (Real, Real),
        opts: &PlanOptions,
    ) -> Result<Self, PlanError> {
        Ok(Self {
            problem: Problem::from_samples(samples, axis, range, opts)?,
        })
    }

    /// The options planned for.
    #[must_use]
    pub fn options(&self) -> &PlanOptions {
        &self.problem.opts
    }

    /// The plan: adaptive, or uniform with `opts.uniform` (see the module docs).
    ///
    /// # Errors
    /// [`PlanError::TooManyLayers`] or [`PlanError::Precision`].
    pub fn plan(&self) -> Result<LayerPlan, PlanError> {
        match self.problem.opts.uniform {
            Some(thickness) => uniform::plan(&self.problem, thickness),
            None => adaptive::plan(&self.problem),
        }
    }

    /// The layer `[bottom, top]` split at its middle into two, each cut where the planner
    /// cuts (the middle for mid, the better end for excess and deficient) and measured
    /// against its samples. `None` for a uniform plan (its layers are never split) or when
    /// a half would be thinner than `layer_min`.
    #[must_use]
    pub fn split(&self, layer: &PlannedLayer) -> Option<[(PlannedLayer, LayerDiagnostics); 2]> {
        let opts = &self.problem.opts;
        let (bottom, top) = (layer.bottom, layer.top);
        let middle = 0.5 * (bottom + top);
        if opts.uniform.is_some() || !(middle - bottom >= opts.layer_min && middle < top) {
            return None;
        }
        let half = |b: Real, t: Real| self.problem.layer(b, t);
        Some([half(bottom, middle), half(middle, top)])
    }

    /// The layer `[bottom, top]`, cut where the planner cuts it (the middle for mid, the
    /// better end for excess and deficient) and measured against its samples.
    #[must_use]
    pub fn layer(&self, bottom: Real, top: Real) -> (PlannedLayer, LayerDiagnostics) {
        self.problem.layer(bottom, top)
    }

    /// The layer the planner puts at `bottom` when the stack must end at `hi`: the thickest
    /// its model admits (no thicker than `layer_max`, no thinner than `layer_min`, no
    /// sliver left below `hi`). `None` for a uniform plan or when the layer cannot advance
    /// in floating point.
    #[must_use]
    pub fn next_layer(&self, bottom: Real, hi: Real) -> Option<(PlannedLayer, LayerDiagnostics)> {
        if self.problem.opts.uniform.is_some() || !(bottom < hi) {
            return None;
        }
        adaptive::next_layer(&self.problem, bottom, hi)
            .ok()
            .map(|(layer, _)| layer)
    }

    /// Assembles a plan from measured layers (bottom-up, each starting where the previous
    /// one ends), as [`Planner::plan`] does: after [`Planner::split`], the plan of the
    /// layers that were finally built. `greedy_layers` and `splits` are reported as given.
    #[must_use]
    pub fn finish(
        &self,
        layers: Vec<(PlannedLayer, LayerDiagnostics)>,
        greedy_layers: usize,
        splits: usize,
    ) -> LayerPlan {
        self.problem.finish(layers, greedy_layers, splits)
    }

    /// The heights whose sections bound the surface over the layer `[bottom, top]`: the
    /// bottom, the top, and the extrema in between, where the surface turns from facing up
    /// to facing down or back (its normal horizontal), as the samples inside the layer
    /// predict them, those within `layer_max` of the layer included (each sample's
    /// osculating circle: the normal's axis component
    /// `n_z − κ (z' − z)` vanishes at `z' = z + n_z/κ`), merged within an eighth of the
    /// layer's thickness; only samples curved enough for their section to bulge past the
    /// ends' by more than a hundredth of the cusp count. Bottom-up, without duplicates.
    ///
    /// These are the sections whose union (excess) or intersection (deficient) is the
    /// outline that contains the part over the whole layer (DESIGN.md, "Containment"),
    /// built by the pipeline (`containment.rs`).
    #[must_use]
    pub fn section_heights(&self, layer: &PlannedLayer) -> Vec<Real> {
        let (bottom, top) = (layer.bottom, layer.top);
        let thickness = top - bottom;
        // Samples a little beyond the layer predict extrema inside it too: a layer thinner
        // than the samples' spacing may hold none of its own (an extra section is never
        // wrong, only work).
        let margin = self.problem.opts.layer_max;
        let mut inside: Vec<Real> = self
            .problem
            .samples_in(bottom - margin, top + margin)
            .iter()
            // A section bulges past the ends' only where the surface is curved enough to
            // matter over the layer: by more than a hundredth of the cusp.
            .filter(|s| 0.5 * s.kappa.abs() * thickness * thickness > 0.01 * self.problem.opts.cusp)
            .map(|s| s.height + s.normal_z / s.kappa)
            .filter(|z| *z > bottom + 1e-9 * thickness && *z < top - 1e-9 * thickness)
            .collect();
        inside.sort_by(Real::total_cmp);
        let mut heights = vec![bottom];
        let mut cluster: Vec<Real> = Vec::new();
        let flush = |cluster: &mut Vec<Real>, heights: &mut Vec<Real>| {
            if !cluster.is_empty() {
                #[allow(clippy::cast_precision_loss)] // a count of samples
                heights.push(cluster.iter().sum::<Real>() / cluster.len() as Real);
                cluster.clear();
            }
        };
        for z in inside {
            if cluster
                .last()
                .is_some_and(|last| z - last > thickness / 8.0)
            {
                flush(&mut cluster, &mut heights);
            }
            cluster.push(z);
        }
        flush(&mut cluster, &mut heights);
        heights.push(top);
        heights
    }
}

/// The one check of a length option: positive and finite.
pub(crate) fn positive_length(field: Field, value: Real) -> Result<Real, PlanError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(PlanError::InvalidValue {
            field,
            value,
            expected: "must be a positive length in input units",
        })
    }
}

impl PlanOptions {
    /// Checks the options on their own (positive lengths, ordered limits, radius limits).
    ///
    /// # Errors
    /// [`PlanError::InvalidValue`], [`PlanError::ContradictoryLayerLimits`],
    /// [`PlanError::InvalidRadiusLimits`].
    pub fn validate(&self) -> Result<(), PlanError> {
        positive_length(Field::Cusp, self.cusp)?;
        positive_length(Field::LayerMin, self.layer_min)?;
        positive_length(Field::LayerMax, self.layer_max)?;
        if self.layer_min > self.layer_max {
            return Err(PlanError::ContradictoryLayerLimits {
                layer_min: self.layer_min,
                layer_max: self.layer_max,
            });
        }
        if let Some(value) = self.uniform {
            positive_length(Field::Uniform, value)?;
        }
        if !(self.rho_min >= 0.0 && self.rho_max > 0.0 && self.rho_min <= self.rho_max) {
            return Err(PlanError::InvalidRadiusLimits {
                rho_min: self.rho_min,
                rho_max: self.rho_max,
            });
        }
        Ok(())
    }
}

impl PlanError {
    /// The option the error is about, if any.
    #[must_use]
    pub fn field(&self) -> Option<Field> {
        match self {
            PlanError::InvalidValue { field, .. } => Some(*field),
            PlanError::ContradictoryLayerLimits { .. } => Some(Field::LayerMin),
            PlanError::InvalidAxis { .. } | PlanError::InvalidRange { .. } => Some(Field::Axis),
            _ => None,
        }
    }
}

fn validate(axis: Vec3, range: (Real, Real), opts: &PlanOptions) -> Result<(), PlanError> {
    opts.validate()?;
    if !(axis.is_finite() && axis.length() > 0.0) {
        return Err(PlanError::InvalidAxis { axis });
    }
    let (min, max) = range;
    if !(min.is_finite() && max.is_finite() && min < max) {
        return Err(PlanError::InvalidRange { min, max });
    }
    let height = max - min;
    let thickest = opts.uniform.unwrap_or(opts.layer_max);
    #[allow(clippy::cast_precision_loss)] // a layer count; exact far beyond the limit
    if height / thickest > opts.max_layers as Real {
        return Err(PlanError::TooManyLayers {
            limit: opts.max_layers,
            height,
            reason: if opts.uniform.is_some() {
                "uniform thickness too small for this model height"
            } else {
                "layer_max too small for this model height"
            },
        });
    }
    Ok(())
}

/// `kappa` with its radius clamped to `[rho_min, rho_max]`; 0 stays 0.
fn clamp_curvature(kappa: Real, rho_min: Real, rho_max: Real) -> Real {
    if kappa == 0.0 {
        return 0.0;
    }
    let k_max = if rho_min > 0.0 {
        1.0 / rho_min
    } else {
        Real::INFINITY
    };
    let k_min = 1.0 / rho_max; // 0 for an infinite rho_max
    kappa.signum() * kappa.abs().clamp(k_min, k_max)
}

/// A sample's admissible thickness with the sample at the cut, clamped to the layer limits.
fn thickness_at_cut(normal_z: Real, kappa: Real, opts: &PlanOptions) -> Real {
    let cut = CutAt::for_containment(opts.containment, normal_z);
    max_thickness(normal_z, kappa, opts.cusp, Containment::Mid, cut)
        .clamp(opts.layer_min, opts.layer_max)
}

/// A sample's admissible thickness, clamped to the layer limits: the largest thickness whose
/// cusp, against the sample's osculating circle, is within the bound wherever the sample sits
/// in the layer (at the bottom, the middle or the top; the cut is the one its facing asks
/// for).
///
/// The sample at the cut is [`max_thickness`] in closed form, the exact bound there and the
/// worst position on convex surfaces. On concave surfaces the contour point below (or above)
/// the sample is flatter and the cusp there is larger, so the other positions are checked
/// with [`layer_deviation`] and the thickness is bisected down when needed. Either side
/// counts, each within the cusp: one cut per layer cannot promise containment for every
/// sample (module docs); the layer's cut is chosen, and its side measured, afterwards.
fn admissible_thickness(normal_z: Real, kappa: Real, opts: &PlanOptions) -> Real {
    let at_cut = thickness_at_cut(normal_z, kappa, opts);
    let cut = CutAt::for_containment(opts.containment, normal_z);
    let worst = |d: Real| {
        [0.0, 0.5 * d, d]
            .into_iter()
            .map(|above_bottom| {
                let (bottom, top) = (-above_bottom, d - above_bottom);
                layer_deviation(normal_z, kappa, bottom, top, cut.height(bottom, top)).cusp()
            })
            .fold(0.0, Real::max)
    };
    let limit = opts.cusp * (1.0 + 1e-9);
    let hi = at_cut;
    if hi <= opts.layer_min || worst(hi) <= limit {
        return hi;
    }
    if worst(opts.layer_min) > limit {
        return opts.layer_min;
    }
    let (mut lo, mut hi) = (opts.layer_min, hi);
    for _ in 0..32 {
        let mid = 0.5 * (lo + hi);
        if worst(mid) <= limit {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

impl Problem {
    /// [`Problem::new`] over samples it takes, prepared in place (see
    /// [`Planner::from_samples`]).
    fn from_samples(
        samples: Vec<SurfaceSample>,
        axis: Vec3,
        range: (Real, Real),
        opts: &PlanOptions,
    ) -> Result<Self, PlanError> {
        let (axis, outside) = Self::check(&samples, axis, range, opts)?;
        let inside = |s: &SurfaceSample| s.height >= range.0 && s.height <= range.1;
        // The standard library re-types the vector in place (the same size and alignment).
        let mut prepared: Vec<Prepared> = samples
            .into_iter()
            .enumerate()
            .filter(|(_, s)| inside(s))
            .map(|(index, s)| Prepared {
                height: s.height,
                normal_z: (s.normal.dot(axis) / s.normal.length()).clamp(-1.0, 1.0),
                kappa: clamp_curvature(s.vertical_curvature, opts.rho_min, opts.rho_max),
                admissible: Real::NAN,
                index,
            })
            .collect();
        // The allocation kept its former size (the caller's may have been larger, e.g. a
        // re-typed list of (point, sample)): give back what the prepared samples do not use.
        prepared.shrink_to_fit();
        // Each sample's admissible thickness, a pure function of the sample, in parallel.
        prepared
            .par_iter_mut()
            .for_each(|p| p.admissible = admissible_thickness(p.normal_z, p.kappa, opts));
        // By height, ties in sample order: what `Problem::new`'s stable sort gives (the
        // indices are distinct and increasing in sample order), in place.
        prepared.sort_unstable_by(|a, b| a.height.total_cmp(&b.height).then(a.index.cmp(&b.index)));
        Ok(Self {
            samples: prepared,
            range,
            opts: *opts,
            outside,
        })
    }

    /// The checks of [`Problem::new`]: the unit axis and the number of samples outside
    /// `range`.
    fn check(
        samples: &[SurfaceSample],
        axis: Vec3,
        range: (Real, Real),
        opts: &PlanOptions,
    ) -> Result<(Vec3, usize), PlanError> {
        validate(axis, range, opts)?;
        if samples.is_empty() {
            return Err(PlanError::NoSamples);
        }
        let axis = axis.normalize();
        // Check every sample first (the first invalid one is reported, as in a plain loop).
        for (index, s) in samples.iter().enumerate() {
            if !s.height.is_finite() {
                return Err(PlanError::InvalidSample {
                    index,
                    field: "height",
                });
            }
            let len = s.normal.length();
            if !(len.is_finite() && len > 0.0) {
                return Err(PlanError::InvalidSample {
                    index,
                    field: "normal",
                });
            }
            if !s.vertical_curvature.is_finite() {
                return Err(PlanError::InvalidSample {
                    index,
                    field: "vertical_curvature",
                });
            }
        }
        let inside = |s: &SurfaceSample| s.height >= range.0 && s.height <= range.1;
        let outside = samples.iter().filter(|s| !inside(s)).count();
        Ok((axis, outside))
    }

    fn new(
        samples: &[SurfaceSample],
        axis: Vec3,
        range: (Real, Real),
        opts: &PlanOptions,
    ) -> Result<Self, PlanError> {
        let (axis, outside) = Self::check(samples, axis, range, opts)?;
        let inside = |s: &SurfaceSample| s.height >= range.0 && s.height <= range.1;
        // Each sample's admissible thickness is a pure function of the sample (a bisection
        // of up to 32 steps): computed in parallel, collected in sample order, so the plan
        // does not depend on the threads. (The stack itself stays sequential.)
        let mut prepared: Vec<Prepared> = samples
            .par_iter()
            .enumerate()
            .filter(|(_, s)| inside(s))
            .map(|(index, s)| {
                let normal_z = (s.normal.dot(axis) / s.normal.length()).clamp(-1.0, 1.0);
                let kappa = clamp_curvature(s.vertical_curvature, opts.rho_min, opts.rho_max);
                Prepared {
                    height: s.height,
                    normal_z,
                    kappa,
                    admissible: admissible_thickness(normal_z, kappa, opts),
                    index,
                }
            })
            .collect();
        prepared.sort_by(|a, b| a.height.total_cmp(&b.height));
        Ok(Self {
            samples: prepared,
            range,
            opts: *opts,
            outside,
        })
    }

    /// The samples with height in `[bottom, top]`.
    fn samples_in(&self, bottom: Real, top: Real) -> &[Prepared] {
        let lo = self.samples.partition_point(|s| s.height < bottom);
        let hi = self.samples.partition_point(|s| s.height <= top);
        self.samples.get(lo..hi.max(lo)).unwrap_or(&[])
    }

    /// Measure the layer `[bottom, top]` cut `cut` against its samples.
    fn measure(&self, bottom: Real, top: Real, cut: CutAt) -> LayerDiagnostics {
        let h = cut.height(bottom, top);
        let mut diag = LayerDiagnostics {
            cut,
            limiting_sample: None,
            admissible_thickness: self.opts.layer_max,
            deviation: WallDeviation::default(),
            worst_sample: None,
            wrong_side: 0.0,
            mixed_facing: false,
        };
        let (mut up, mut down) = (false, false);
        let mut worst = -1.0;
        for s in self.samples_in(bottom, top) {
            if diag.limiting_sample.is_none() || s.admissible < diag.admissible_thickness {
                diag.admissible_thickness = s.admissible;
                diag.limiting_sample = Some(s.index);
            }
            up |= s.normal_z > 0.0;
            down |= s.normal_z < 0.0;
            let dev = layer_deviation(
                s.normal_z,
                s.kappa,
                bottom - s.height,
                top - s.height,
                h - s.height,
            );
            if dev.cusp() > worst {
                worst = dev.cusp();
                diag.worst_sample = Some(s.index);
            }
            diag.deviation = diag.deviation.max(dev);
        }
        diag.mixed_facing = up && down;
        diag.wrong_side = diag.deviation.wrong_side(self.opts.containment);
        diag
    }

    /// Choose the cut of the layer `[bottom, top]` for the asked containment and measure it.
    ///
    /// Mid: the middle. Excess / deficient: the bottom or the top, whichever keeps the cusp
    /// within the bound (if either does) and then deviates least on the forbidden side.
    /// The layer `[bottom, top]` cut where the planner cuts it, with its diagnostics.
    fn layer(&self, bottom: Real, top: Real) -> (PlannedLayer, LayerDiagnostics) {
        let diag = self.measure_best(bottom, top);
        (
            PlannedLayer {
                bottom,
                top,
                slice_height: diag.cut.height(bottom, top),
            },
            diag,
        )
    }

    fn measure_best(&self, bottom: Real, top: Real) -> LayerDiagnostics {
        match self.opts.containment {
            Containment::Mid => self.measure(bottom, top, CutAt::Middle),
            Containment::Excess | Containment::Deficient => {
                let a = self.measure(bottom, top, CutAt::Bottom);
                let b = self.measure(bottom, top, CutAt::Top);
                // Containment first: a cut that keeps it but exceeds the cusp is split by
                // the caller rather than traded for the other cut.
                let key = |d: &LayerDiagnostics| {
                    (
                        self.violates_containment(d.wrong_side),
                        !self.within_cusp(d.cusp()),
                        (d.wrong_side, d.cusp()),
                    )
                };
                let (ka, kb) = (key(&a), key(&b));
                let a_better = match (ka.0, ka.1).cmp(&(kb.0, kb.1)) {
                    std::cmp::Ordering::Less => true,
                    std::cmp::Ordering::Greater => false,
                    std::cmp::Ordering::Equal => {
                        ka.2.partial_cmp(&kb.2)
                            .is_none_or(|o| o != std::cmp::Ordering::Greater)
                    }
                };
                if a_better { a } else { b }
            }
        }
    }

    /// Whether a measured cusp meets the bound (with a relative rounding allowance).
    fn within_cusp(&self, cusp: Real) -> bool {
        cusp <= self.opts.cusp * (1.0 + CUSP_TOLERANCE)
    }

    /// Whether a wrong-side deviation counts as a containment violation.
    fn violates_containment(&self, wrong_side: Real) -> bool {
        wrong_side > self.opts.cusp * 1e-9
    }

    /// Assemble the plan from measured layers.
    fn finish(
        &self,
        measured: Vec<(PlannedLayer, LayerDiagnostics)>,
        greedy_layers: usize,
        splits: usize,
    ) -> LayerPlan {
        let mut plan = LayerPlan {
            layers: Vec::with_capacity(measured.len()),
            diagnostics: Vec::with_capacity(measured.len()),
            cusp: self.opts.cusp,
            containment: self.opts.containment,
            max_cusp: 0.0,
            max_wrong_side: 0.0,
            cusp_violations: 0,
            containment_violations: 0,
            greedy_layers,
            splits,
            samples_used: self.samples.len(),
            samples_outside_range: self.outside,
        };
        for (layer, diag) in measured {
            plan.max_cusp = plan.max_cusp.max(diag.cusp());
            plan.max_wrong_side = plan.max_wrong_side.max(diag.wrong_side);
            if !self.within_cusp(diag.cusp()) {
                plan.cusp_violations += 1;
            }
            if self.violates_containment(diag.wrong_side) {
                plan.containment_violations += 1;
            }
            plan.layers.push(layer);
            plan.diagnostics.push(diag);
        }
        plan
    }
}

#[cfg(test)]
#[path = "plan_tests.rs"]
mod plan_tests;
