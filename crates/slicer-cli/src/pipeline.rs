//! The slicing pipeline: surface samples → layer plan → contours (in parallel) → result.
//!
//! This is where rayon runs (besides the plan's per-sample thickness bounds, a pure map
//! collected in sample order). Each layer's contours are computed by a pure, sequential
//! function of the surface and the plane, and the planning samples in blocks collected in
//! sample order, so the result is the same for any number of threads, byte for byte.

use std::time::Instant;

use mls_core::{CurvatureEstimator, CurvatureField, MlsSurface, Real, Vec3};
use rayon::prelude::*;

use crate::containment::contain;
use crate::contour::{
    ContourOptions, Seed, projection_contours, seeds_near, surface_seeds, trace_slice_with,
};
use crate::deviation::MeasuredDeviation;
use crate::error::Error;
use crate::field::Field;
use crate::model::{
    Containment, Contour, Layer, LayerFrame, MethodParam, ResultParams, SliceResult, SliceStats,
    StageSeconds,
};
use crate::plan::{
    LayerDiagnostics, LayerPlan, PlanOptions, PlannedLayer, Planner, SurfaceSample, adjust,
    positive_length,
};
use crate::polygon::{Point2, signed_area};
use crate::process::{
    Cover, LayerToolpaths, ProcessOptions, ProcessStats, Section, Slab, Toolpaths, cover, order,
    slm_layer,
};
use crate::verify::Restack;
use crate::{verify, warnings};

/// How far below the cusp bound the pipeline's plan aims, as a fraction of it: the layers
/// are then measured against the surface, and those over the bound split. On exact shapes
/// the planner's model (each sample's osculating circle, with the estimated curvature)
/// and the measurement agree to about 0.5% (`docs/accuracy.md`).
pub const PLAN_MARGIN: Real = 0.01;

/// How contours are made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Intersect the plane with the MLS surface (the seed's method).
    Mls,
    /// The projection baseline: points within `band` of the plane, projected and chained.
    Projection {
        /// Half-width Δd of the band.
        band: Real,
    },
}

/// Everything the pipeline needs besides the surface: plain data, checked by
/// [`SliceOptions::validate`] (which [`slice()`] calls). Build it from a user's choices with
/// [`crate::SliceSettings::resolve`], which fills in the defaults for the part.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SliceOptions {
    /// Unit build axis.
    pub axis: Vec3,
    /// Layer planning (cusp, containment, limits, uniform).
    pub plan: PlanOptions,
    /// Contour tracing (chord bound, gap bridging, hole threshold, step limits).
    pub contour: ContourOptions,
    /// Contour method.
    pub method: Method,
    /// Planning samples are the input points thinned to one per cube of this edge (in units
    /// of h). Default: [`SliceOptions::DEFAULT_SAMPLE_CELL`].
    pub sample_cell: Real,
    /// The process stage after the contours ([`toolpaths`]). Default:
    /// [`ProcessOptions::Contours`] (none).
    pub process: ProcessOptions,
    /// Size of one input unit in mm, for the process stage. Default: 1.
    pub units_mm: Real,
    /// The first layer is made this thick (input units; adhesion on an FDM bed), the
    /// planned layers above it adjusted within the layer limits. Default: `None`.
    pub first_layer: Option<Real>,
    /// Layer boundaries are rounded to whole multiples of this motor step (input units),
    /// within the layer limits. Default: `None`.
    pub z_step: Option<Real>,
    /// Which layers are stacked again by measuring on the surface ([`Restack`]): by
    /// default the runs the planner's model got wrong (fewer layers where an arc meets a
    /// line, or than splitting would leave, at the cost of the layers built to find
    /// them). Default: [`Restack::Runs`].
    pub restack: Restack,
}

impl SliceOptions {
    /// Default planning-sample grid, in units of h.
    pub const DEFAULT_SAMPLE_CELL: Real = 0.75;

    /// Options with the given axis, plan and chord; no gap bridging, MLS method.
    #[must_use]
    pub const fn new(axis: Vec3, plan: PlanOptions, chord: Real) -> Self {
        Self {
            axis,
            plan,
            contour: ContourOptions::new(chord),
            method: Method::Mls,
            sample_cell: Self::DEFAULT_SAMPLE_CELL,
            process: ProcessOptions::Contours,
            units_mm: 1.0,
            first_layer: None,
            z_step: None,
            restack: Restack::Runs,
        }
    }

    /// Checks every option: a non-zero finite axis, the plan ([`PlanOptions::validate`]),
    /// a positive chord, gap length ≥ 0, hole threshold in [0, 1), positive `r_max`, band
    /// and sample cell, the data-edge test ([`mls_core::DataEdge::validate`]).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the field, [`Error::Plan`], or
    /// [`Error::Surface`] for the data-edge test.
    pub fn validate(&self) -> Result<(), Error> {
        if !(self.axis.is_finite() && self.axis.length() > 1e-12) {
            return Err(Error::InvalidValue {
                field: Field::Axis,
                value: self.axis.length(),
                expected: "the build axis has zero length; give a direction such as 0,0,1".into(),
            });
        }
        self.plan.validate()?;
        positive_length(Field::Chord, self.contour.chord)?;
        if let Some(r_max) = self.contour.r_max {
            positive_length(Field::RMax, r_max)?;
        }
        if let Method::Projection { band } = self.method {
            positive_length(Field::Band, band)?;
        }
        positive_length(Field::SampleCell, self.sample_cell)?;
        positive_length(Field::Units, self.units_mm)?;
        if let Some(h) = self.first_layer {
            positive_length(Field::FirstLayerHeight, h)?;
        }
        if let Some(step) = self.z_step {
            positive_length(Field::ZStep, step)?;
        }
        if let Some(edge) = &self.contour.data_edge {
            edge.validate()?;
        }
        check_contour_fractions(self.contour.close_gaps, self.contour.hole_weight_ratio)
    }
}

/// The checks of the gap length (≥ 0) and the hole threshold (a fraction in [0, 1)).
pub(crate) fn check_contour_fractions(
    close_gaps: Real,
    hole_weight_ratio: Real,
) -> Result<(), Error> {
    if !(close_gaps.is_finite() && close_gaps >= 0.0) {
        return Err(Error::InvalidValue {
            field: Field::CloseGaps,
            value: close_gaps,
            expected: "must be a length ≥ 0".into(),
        });
    }
    if !(hole_weight_ratio.is_finite() && (0.0..1.0).contains(&hole_weight_ratio)) {
        return Err(Error::InvalidValue {
            field: Field::HoleWeightRatio,
            value: hole_weight_ratio,
            expected: "must be a fraction in [0, 1)".into(),
        });
    }
    Ok(())
}

/// A stage of a [`crate::Job`], for progress reporting.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Stage {
    /// Reading the input (or generating it).
    Read,
    /// Building the MLS surface: the k-d index, the normals when estimated, h.
    Surface {
        /// Whether normals are estimated (none given, or recomputed).
        estimating_normals: bool,
    },
    /// Evaluating the surface at the planning samples.
    Samples,
    /// Planning layers.
    Plan,
    /// Tracing contours; `total` layers.
    Contours {
        /// Number of layers.
        total: usize,
    },
    /// Measuring the `total` layers against the surface, then splitting (and tracing again)
    /// those over the cusp bound; [`Progress::layer_done`] counts the measured layers.
    Measure {
        /// Number of layers to measure (before splits).
        total: usize,
    },
    /// The process stage: toolpaths of every layer.
    Process,
}

impl Stage {
    /// A short name: `read`, `surface`, `samples`, `plan`, `contours`, `measure`,
    /// `process`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Stage::Read => "read",
            Stage::Surface { .. } => "surface",
            Stage::Samples => "samples",
            Stage::Plan => "plan",
            Stage::Contours { .. } => "contours",
            Stage::Measure { .. } => "measure",
            Stage::Process => "process",
        }
    }
}

/// Receives progress: a stage starting, and layers finished during [`Stage::Contours`].
pub trait Progress: Sync {
    /// A stage begins.
    fn stage(&self, _stage: Stage) {}
    /// One more layer's contours are done.
    fn layer_done(&self) {}
    /// Whether the caller wants the run stopped. [`slice()`] asks between stages and before
    /// each layer; once it answers `true`, the remaining layers are skipped and [`slice()`]
    /// returns [`Error::Cancelled`]. Default: never.
    fn cancelled(&self) -> bool {
        false
    }
    /// During [`Stage::Samples`]: `done` of `total` planning samples evaluated (called
    /// every few thousand samples, from any worker thread, `done` not always increasing).
    fn samples_done(&self, _done: usize, _total: usize) {}
    /// A warning for the person running the job, as soon as it is known (a part whose
    /// size says the unit is wrong).
    fn notice(&self, _message: &str) {}
}

/// No progress reporting.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {}

/// The planning samples: input points thinned on a grid of `cell`, moved onto the surface
/// by two Newton steps along ∇g, with the exact normal there and the vertical curvature by
/// the surface's estimator ([`MlsSurface::curvature_estimator`]).
/// Samples that moved more than h/2, or are not within 10⁻³ h of the surface after the
/// steps, are dropped.
///
/// The extreme points along the axis are always kept, so the plan covers the whole part.
#[must_use]
pub fn surface_samples(surface: &MlsSurface, axis: Vec3, cell: Real) -> Vec<(Vec3, SurfaceSample)> {
    surface_samples_and_field(surface, axis, cell).0
}

/// [`surface_samples`], and the [`CurvatureField`] their curvature came from (`None` for
/// the closed form, evaluated at each sample), for the march to reuse.
#[must_use]
pub fn surface_samples_and_field(
    surface: &MlsSurface,
    axis: Vec3,
    cell: Real,
) -> (Vec<(Vec3, SurfaceSample)>, Option<CurvatureField>) {
    let (samples, field, _) = surface_samples_reporting(surface, axis, cell, &Silent);
    (samples, field)
}

/// Edge of the blocks of planning samples that share one neighbour query, in units of h.
const SAMPLE_BLOCK: Real = 2.0;

/// The most share of the nearest section's area a deficient layer's end section may hold
/// and still be taken for the face itself (empty, or specks where the MLS face is not
/// quite plane): only then is it traced again (`LayerTracer::retrace_end_faces`). A layer
/// near a pole has its bottom section's area about half its top's.
const FACE_SPECKS: Real = 0.01;

/// The least share of the nearest section's area an end section of a deficient layer must
/// hold (`LayerTracer::retrace_end_faces`): a flat face's edge holds nearly all of it
/// (the can's cap, 0.8 of the radius 0.88 one layer up: 0.82), a pole's section a
/// vanishing share.
const FLAT_FACE_AREA: Real = 0.5;

/// The deepest a deficient layer's end section is traced again inside the layer, as a
/// share of its thickness (`LayerTracer::retrace_end_faces`): a rounded end's section
/// grows like the height from it (a pole) or its square root (a torus's bottom), so there
/// it holds at most a twentieth (a fifth) of the area one layer up, never
/// [`FLAT_FACE_AREA`] of it.
const END_FACE_DEPTH: Real = 0.05;

/// Where a deficient layer's end section is the part's flat bottom or top face, the
/// shares of the cusp inside the layer's end (at most [`END_FACE_DEPTH`]) at which the
/// section is traced again (`LayerTracer::retrace_end_faces`). The nearer the face the
/// better: where the face meets a rounded edge, the wall below the section's height
/// stands outside the part by about that height; the MLS face is plane only to its own
/// error, so farther shares follow.
pub(crate) const END_FACE_SHARES: [Real; 3] = [1e-3, 1e-2, 1e-1];

/// The area the closed contours enclose on the layer plane, holes taken away.
fn closed_area(frame: LayerFrame, contours: &[Contour]) -> Real {
    contours
        .iter()
        .filter(|c| c.closed)
        .map(|c| {
            let ring: Vec<Point2> = c.points.iter().map(|&p| frame.to_layer(p)).collect();
            let area = signed_area(&ring).abs();
            if c.hole { -area } else { area }
        })
        .sum()
}

/// A cell of a cubic grid ([`mls_core::grid_cell`]).
type Cell = (i64, i64, i64);

/// [`surface_samples_and_field`], telling `progress` how many samples are done; also the
/// number of thinned points tried (those that did not become samples were dropped).
fn surface_samples_reporting(
    surface: &MlsSurface,
    axis: Vec3,
    cell: Real,
    progress: &dyn Progress,
) -> (Vec<(Vec3, SurfaceSample)>, Option<CurvatureField>, usize) {
    /// Samples between two progress reports.
    const REPORT_EVERY: usize = 4096;
    let positions = surface.positions();
    let mut indices = mls_core::thin_on_grid(positions, cell);
    let by_height =
        |a: &usize, b: &usize| positions[*a].dot(axis).total_cmp(&positions[*b].dot(axis));
    if let (Some(lo), Some(hi)) = (
        (0..positions.len()).min_by(by_height),
        (0..positions.len()).max_by(by_height),
    ) {
        indices.push(lo);
        indices.push(hi);
    }
    indices.sort_unstable();
    indices.dedup();
    let total = indices.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    // A robust estimator gives the curvature below; the first pass then needs only g and
    // ∇g at the sample (its normal and validity), not the Hessian.
    let robust = matches!(
        surface.curvature_estimator(),
        CurvatureEstimator::Quadric { .. } | CurvatureEstimator::Smoothed { .. }
    );
    // Samples are evaluated in blocks of nearby samples sharing one neighbour query (a
    // patch around the block: every evaluation within reach sees exactly the neighbours a
    // fresh query would), in the order of `indices` whatever the threads.
    let block = SAMPLE_BLOCK * surface.h();
    let mut by_block: Vec<(Cell, usize)> = indices
        .iter()
        .map(|&i| (mls_core::grid_cell(positions[i], block), i))
        .collect();
    by_block.sort_unstable();
    let groups: Vec<&[(Cell, usize)]> = by_block.chunk_by(|a, b| a.0 == b.0).collect();
    // The block's centre is within half a diagonal of its points, which move by at most h/2.
    let reach = (0.5 * 3.0f64.sqrt() * block) + 0.5 * surface.h();
    let one_sample = |patch: &mut mls_core::Patch<'_>, i: usize| -> Option<(Vec3, SurfaceSample)> {
        let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        if n.is_multiple_of(REPORT_EVERY) {
            progress.samples_done(n, total);
        }
        let mut x = positions[i];
        for _ in 0..2 {
            let mls_core::FieldGradient {
                g, gradient: grad, ..
            } = patch.gradient(x).ok()?;
            let len2 = grad.length_squared();
            if !(len2 > 0.0) {
                return None;
            }
            x -= grad * (g / len2);
        }
        // A sample that ran far from its point (near a scan's edge the field's slope
        // fades) is not a surface sample of this point.
        if x.distance(positions[i]) > 0.5 * surface.h() {
            return None;
        }
        let (normal, kappa) = if robust {
            let s = patch.gradient(x).ok()?;
            if !surface.is_valid_gradient_root(&s)
                || s.g.abs() > 1e-3 * surface.h() * s.gradient.length()
            {
                return None;
            }
            let len = s.gradient.length();
            if !(len > 0.0 && len.is_finite()) {
                return None;
            }
            (s.gradient / len, Real::NAN)
        } else {
            let s = patch.sample(x).ok()?;
            if !surface.is_valid_root(&s) || s.g.abs() > 1e-3 * surface.h() * s.gradient.length() {
                return None;
            }
            let kappa = s.vertical_curvature(axis)?;
            if !kappa.is_finite() {
                return None;
            }
            (s.surface_normal()?, kappa)
        };
        Some((
            x,
            SurfaceSample {
                height: x.dot(axis),
                normal,
                vertical_curvature: kappa,
            },
        ))
    };
    // First the points on the surface, with the closed-form curvature (NaN for now with a
    // robust estimator).
    let mut numbered: Vec<(usize, (Vec3, SurfaceSample))> = groups
        .par_iter()
        // One task per block (their costs vary with the points they hold).
        .with_max_len(1)
        .flat_map_iter(|group| {
            let (cell, _) = group[0];
            let corner = Vec3::new(cell.0 as Real, cell.1 as Real, cell.2 as Real) * block;
            let mut patch = surface.patch(corner + Vec3::splat(0.5 * block), reach);
            group
                .iter()
                .filter_map(|&(_, i)| one_sample(&mut patch, i).map(|s| (i, s)))
                .collect::<Vec<_>>()
        })
        .collect();
    drop(groups);
    drop(by_block);
    numbered.sort_unstable_by_key(|(i, _)| *i);
    let mut samples: Vec<(Vec3, SurfaceSample)> = numbered.into_iter().map(|(_, s)| s).collect();
    // Then, for a robust estimator, its curvature: sampled once on a coarser grid (at the
    // samples, whose normals are known) and transported to each sample (evaluated at the
    // sample itself where the field cannot answer; the closed form where the fit is
    // degenerate).
    let field = if robust {
        let points: Vec<Vec3> = samples.iter().map(|(x, _)| *x).collect();
        let normals: Vec<Vec3> = samples.iter().map(|(_, s)| s.normal).collect();
        CurvatureField::for_surface_with_normals(surface, &points, &normals)
    } else {
        None
    };
    if let Some(field) = &field {
        samples.par_iter_mut().for_each(|(x, sample)| {
            let kappa = match field.at(*x, sample.normal) {
                Some(c) => c.vertical_curvature(axis),
                None => surface.sample(*x).ok().and_then(|s| {
                    field
                        .curvature(surface, &s)
                        .and_then(|c| c.vertical_curvature(axis))
                        .filter(|k| k.is_finite())
                        .or_else(|| s.vertical_curvature(axis))
                }),
            };
            if let Some(kappa) = kappa.filter(|k| k.is_finite()) {
                sample.vertical_curvature = kappa;
            }
        });
        // A sample with no finite curvature at all (pathological) is dropped, as the first
        // pass drops it for the closed form.
        samples.retain(|(_, s)| s.vertical_curvature.is_finite());
    }
    (samples, field, total)
}

/// Slices the surface. `points_in` is reported in the stats.
///
/// # Errors
/// Invalid options ([`SliceOptions::validate`]); planning errors (too many layers, …),
/// with their explanation; [`Error::NoSurfaceSamples`] when no point reaches the
/// surface; [`Error::Cancelled`] when `progress` asked to stop.
pub fn slice(
    surface: &MlsSurface,
    opts: &SliceOptions,
    progress: &dyn Progress,
) -> Result<(SliceResult, LayerPlan), Error> {
    opts.validate()?;
    let mut seconds = StageSeconds::default();
    let frame = LayerFrame::from_axis(opts.axis);
    let axis = frame.axis;

    progress.stage(Stage::Samples);
    let t = Instant::now();
    let (samples, field, thinned) =
        surface_samples_reporting(surface, axis, opts.sample_cell * surface.h(), progress);
    if samples.is_empty() {
        return Err(Error::NoSurfaceSamples);
    }
    let sample_counts = (samples.len(), thinned - samples.len());
    seconds.samples = Some(t.elapsed().as_secs_f64());
    if progress.cancelled() {
        return Err(Error::Cancelled);
    }

    progress.stage(Stage::Plan);
    let t = Instant::now();
    let heights = samples.iter().map(|(_, s)| s.height);
    let range = heights.fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), h| {
        (lo.min(h), hi.max(h))
    });
    let plan_samples: Vec<SurfaceSample> = samples.iter().map(|(_, s)| *s).collect();
    // The samples are not needed past here, nor their copy once the planner has prepared
    // its own: free them before the seeds are made (10 M points: about 240 + 150 MB). The
    // planner's prepared samples stay, to re-plan the layers the measurement splits.
    drop(samples);
    // The plan aims a little below the bound: the measurement against the surface then
    // seldom finds its model (osculating circles) short and splits a layer.
    let aim = opts.plan.with_cusp(opts.plan.cusp * (1.0 - PLAN_MARGIN));
    let planner = Planner::new(&plan_samples, axis, range, &aim)?;
    drop(plan_samples);
    let mut plan = planner.plan()?;
    let (layer_min, layer_max) = (opts.plan.layer_min, opts.plan.layer_max);
    if let Some(h) = opts.first_layer {
        adjust::with_first_layer(&mut plan, h, layer_min, layer_max);
    }
    if let Some(step) = opts.z_step {
        adjust::snap_to_steps(&mut plan, step, layer_min, layer_max);
    }
    seconds.plan = Some(t.elapsed().as_secs_f64());
    if progress.cancelled() {
        return Err(Error::Cancelled);
    }

    progress.stage(Stage::Contours {
        total: plan.layers.len(),
    });
    let t = Instant::now();
    let copts = &opts.contour;
    let seeds = surface_seeds(surface, axis);
    // Only the projection baseline uses the bare points (10 M points: 240 MB).
    let sorted_points: Vec<Vec3> = match opts.method {
        Method::Projection { .. } => seeds.iter().map(|s| s.point).collect(),
        Method::Mls => Vec::new(),
    };
    let tracer = LayerTracer {
        surface,
        frame,
        seeds: &seeds,
        seed_band: copts.seed_band_for(surface),
        contour: copts,
        field: field.as_ref(),
        method: opts.method,
        sorted_points: &sorted_points,
        containment: opts.plan.containment,
        planner: &planner,
        sections: SectionCache::default(),
    };
    let traced: Vec<Built> = plan
        .layers
        .par_iter()
        .zip(&plan.diagnostics)
        // One task per layer: traces are long and unequal, and rayon's default split into
        // a few runs of layers per thread left one thread idle for the last third (bunny:
        // 0.166 s of traces on one thread, 0.107 s on the other; one per layer: 0.14 and
        // 0.13 s).
        .with_max_len(1)
        .map(|(planned, diag)| {
            // Cancelled: skip the work; the result is dropped below.
            let built = if progress.cancelled() {
                Built::new(*planned, *diag, Vec::new(), 0.0)
            } else {
                tracer.build(*planned, *diag)
            };
            progress.layer_done();
            built
        })
        .collect();
    seconds.contours = Some(t.elapsed().as_secs_f64());
    if progress.cancelled() {
        return Err(Error::Cancelled);
    }

    progress.stage(Stage::Measure {
        total: traced.len(),
    });
    let t = Instant::now();
    let rule = if opts.z_step.is_some() {
        verify::SplitRule::None
    } else if opts.first_layer.is_some() {
        verify::SplitRule::AllButFirst
    } else {
        verify::SplitRule::Any
    };
    let verified = verify::measure_and_split(
        &tracer,
        &planner,
        traced,
        opts.plan.cusp,
        rule,
        opts.restack,
        progress,
    );
    seconds.measure = Some(t.elapsed().as_secs_f64());
    if progress.cancelled() {
        return Err(Error::Cancelled);
    }
    let plan = planner.finish(
        verified
            .layers
            .iter()
            .map(|b| (b.planned, b.diagnostics))
            .collect(),
        plan.greedy_layers,
        plan.splits,
    );

    let uncontained_contours = verified.layers.iter().map(|b| b.uncontained).sum();
    let max_chord_error = verified
        .layers
        .iter()
        .map(|b| b.chord_error)
        .fold(0.0, Real::max);
    let layers: Vec<Layer> = verified
        .layers
        .into_iter()
        .enumerate()
        .map(|(index, b)| Layer {
            index,
            bottom: b.planned.bottom,
            top: b.planned.top,
            thickness: b.planned.top - b.planned.bottom,
            slice_height: b.planned.slice_height,
            measured: b.measured,
            contours: b.contours,
        })
        .collect();
    let contours = layers.iter().map(|l| l.contours.len()).sum();
    let open_contours = layers
        .iter()
        .flat_map(|l| &l.contours)
        .filter(|c| !c.closed)
        .count();
    let contour_points = layers
        .iter()
        .flat_map(|l| &l.contours)
        .map(|c| c.points.len())
        .sum();
    let params = ResultParams {
        chord: copts.chord,
        close_gaps: copts.close_gaps,
        containment: opts.plan.containment,
        cusp: opts.plan.cusp,
        cutoff: surface.options().cutoff,
        h: surface.h(),
        layer_max: opts.plan.layer_max,
        layer_min: opts.plan.layer_min,
        method: match opts.method {
            Method::Mls => MethodParam::Mls,
            Method::Projection { band } => MethodParam::Projection { band },
        },
        uniform: opts.plan.uniform,
    };
    let mut stats = SliceStats {
        points_in: surface.positions().len(),
        layers: layers.len(),
        contours,
        open_contours,
        contour_points,
        max_chord_error,
        max_cusp: plan.max_cusp,
        splits: verified.splits,
        restacked: verified.restacked,
        samples: sample_counts.0,
        samples_dropped: sample_counts.1,
        uncontained_contours,
        seconds,
        ..SliceStats::default()
    };
    verify::summarise(&mut stats, &layers, &opts.plan);
    stats.warnings = warnings::collect(surface, &stats, &params);
    let result = SliceResult {
        version: 1,
        axis,
        params,
        stats,
        layers,
    };
    Ok((result, plan))
}

/// What one layer needs to trace its contours, shared by all layers.
pub(crate) struct LayerTracer<'a> {
    pub surface: &'a MlsSurface,
    pub frame: LayerFrame,
    seeds: &'a [Seed],
    seed_band: Real,
    contour: &'a ContourOptions,
    field: Option<&'a CurvatureField>,
    pub method: Method,
    sorted_points: &'a [Vec3],
    /// The containment asked for, and the planner that gives each layer's section heights.
    containment: Containment,
    planner: &'a Planner,
    /// The sections a containment outline has traced, by height (see [`SectionCache`]).
    sections: SectionCache,
}

/// Sections traced for containment outlines, by the bits of their height: adjacent layers
/// share the section at their common boundary, and a restack's trial layers from one bottom
/// share the bottom's (the bunny under excess traced most sections two to four times). A
/// section is a pure function of its height, so what the cache returns is what a trace
/// would, whichever thread filled it. At most [`SectionCache::CAPACITY`] sections are kept
/// (later ones are traced every time).
#[derive(Default)]
struct SectionCache {
    traced: std::sync::Mutex<std::collections::HashMap<u64, (Vec<Contour>, Real)>>,
}

impl SectionCache {
    /// Most sections kept: a few per layer of a large plan (each a few kB of contours).
    const CAPACITY: usize = 1 << 14;

    /// The section at `height`, from the cache or from `trace` (and then kept).
    fn get_or_trace(
        &self,
        height: Real,
        trace: impl FnOnce() -> (Vec<Contour>, Real),
    ) -> (Vec<Contour>, Real) {
        let key = height.to_bits();
        // (A poisoned lock only means another thread panicked while holding it; the map
        // holds whole entries either way.)
        let lock = || {
            self.traced
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner)
        };
        if let Some(hit) = lock().get(&key) {
            return hit.clone();
        }
        let traced = trace();
        let mut map = lock();
        if map.len() < Self::CAPACITY {
            map.entry(key).or_insert_with(|| traced.clone());
        }
        traced
    }
}

/// One layer as built: its plan, its contours and, once measured, its deviation.
#[derive(Debug, Clone)]
pub(crate) struct Built {
    pub planned: PlannedLayer,
    pub diagnostics: LayerDiagnostics,
    pub contours: Vec<Contour>,
    pub chord_error: Real,
    pub measured: Option<MeasuredDeviation>,
    /// A containment outline's contours lifted onto their sections (what its walls are
    /// measured from); `None` for a plain slice contour.
    pub lifted: Option<Vec<Contour>>,
    /// Open contours the containment outline could not take in.
    pub uncontained: usize,
    /// A containment outline's sections (height, contours), kept so that one more can be
    /// added ([`LayerTracer::refine_contained`]); empty for a plain slice contour.
    pub sections: Vec<(Real, Vec<Contour>)>,
}

impl Built {
    pub(crate) fn new(
        planned: PlannedLayer,
        diagnostics: LayerDiagnostics,
        contours: Vec<Contour>,
        chord_error: Real,
    ) -> Self {
        Self {
            planned,
            diagnostics,
            contours,
            chord_error,
            measured: None,
            lifted: None,
            uncontained: 0,
            sections: Vec::new(),
        }
    }
}

impl LayerTracer<'_> {
    /// The contours of one planned layer (not measured yet).
    pub fn build(&self, planned: PlannedLayer, diagnostics: LayerDiagnostics) -> Built {
        let height = planned.slice_height;
        let (contours, chord_error) = match self.method {
            Method::Mls if self.containment != Containment::Mid => {
                return self.build_contained(planned, diagnostics);
            }
            Method::Mls => self.trace(height),
            Method::Projection { band } => {
                let link = 3.0 * self.surface.spacing().max(band);
                (
                    projection_contours(self.sorted_points, self.frame, height, band, link),
                    0.0,
                )
            }
        };
        Built::new(planned, diagnostics, contours, chord_error)
    }

    /// The MLS section at `height`: its contours and largest chord error.
    fn trace(&self, height: Real) -> (Vec<Contour>, Real) {
        let near = seeds_near(self.seeds, height, self.seed_band);
        let out = trace_slice_with(
            self.surface,
            self.frame,
            height,
            &near,
            self.contour,
            self.field,
        );
        (out.contours, out.max_chord_error)
    }

    /// The MLS section at `height` for a containment outline, traced once
    /// ([`SectionCache`]).
    fn section(&self, height: Real) -> (Vec<Contour>, Real) {
        self.sections.get_or_trace(height, || self.trace(height))
    }

    /// A layer holding the part's flat bottom or top face: the section at its end plane
    /// (the face itself) is empty, or specks where the MLS face is not quite plane, but the
    /// part over the layer is bounded by the section just inside it (the sections over the
    /// open layer meet there). Under deficient the empty one would leave the layer empty
    /// (the bottle of docs/plans.md lost its first and last layers so). Such an end section
    /// of `sections`, holding less than [`FACE_SPECKS`] of the area of the nearest other
    /// section, is traced again at [`END_FACE_SHARES`] of the cusp inside the layer, and
    /// the first that holds [`FLAT_FACE_AREA`] of that area replaces it. A rounded end (a
    /// pole, a torus's bottom) has sections that shrink to nothing towards it and keeps its
    /// own (see [`END_FACE_DEPTH`]). Where the face meets a rounded edge the wall below the
    /// new height stands outside the part by about that height, which the measurement finds
    /// and reports.
    fn retrace_end_faces(
        &self,
        planned: &PlannedLayer,
        sections: &mut [(Real, Vec<Contour>)],
        chord_error: &mut Real,
    ) {
        let area = |contours: &[Contour]| closed_area(self.frame, contours);
        let same_height = |a: Real, b: Real| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
        let cusp = self.planner.options().cusp;
        let mut areas: Vec<Real> = sections.iter().map(|(_, c)| area(c)).collect();
        for k in 0..sections.len() {
            let height = sections[k].0;
            let inwards = if same_height(height, planned.bottom) {
                1.0
            } else if same_height(height, planned.top) {
                -1.0
            } else {
                continue;
            };
            // The nearest other section with an area: what the face's edge should hold.
            let Some(expected) = sections
                .iter()
                .zip(&areas)
                .filter(|((h, _), a)| !same_height(*h, height) && **a > 0.0)
                .min_by(|a, b| (a.0.0 - height).abs().total_cmp(&(b.0.0 - height).abs()))
                .map(|(_, a)| *a)
            else {
                return;
            };
            if areas[k] >= FACE_SPECKS * expected {
                continue;
            }
            for share in END_FACE_SHARES {
                let step = (share * cusp).min(END_FACE_DEPTH * planned.thickness());
                let inside = height + inwards * step;
                let (retraced, chord) = self.section(inside);
                let retraced_area = area(&retraced);
                if retraced_area >= FLAT_FACE_AREA * expected {
                    *chord_error = chord_error.max(chord);
                    sections[k] = (inside, retraced);
                    areas[k] = retraced_area;
                    break;
                }
            }
        }
    }

    /// A layer under excess or deficient containment: the union or intersection of its
    /// sections at the planner's section heights (the cut's reused), see
    /// [`crate::containment`]; the cut contour alone where the booleans refuse it.
    fn build_contained(&self, planned: PlannedLayer, diagnostics: LayerDiagnostics) -> Built {
        let cut = planned.slice_height;
        let same = |h: Real| (h - cut).abs() <= 1e-12 * (1.0 + cut.abs());
        let mut heights = vec![cut];
        heights.extend(
            self.planner
                .section_heights(&planned)
                .into_iter()
                .filter(|h| !same(*h)),
        );
        // The sections are independent traces: in parallel (a restack's trial layers are
        // built one after another, so this is where their second core comes from), in
        // order, so the outline does not depend on the threads.
        let traced: Vec<(Real, (Vec<Contour>, Real))> = heights
            .into_par_iter()
            .with_max_len(1) // each section its own task
            .map(|h| (h, self.section(h)))
            .collect();
        let mut chord_error: Real = 0.0;
        let mut sections = Vec::with_capacity(traced.len());
        for (h, (contours, chord)) in traced {
            chord_error = chord_error.max(chord);
            sections.push((h, contours));
        }
        // A flat bottom or top face's empty end section would leave a deficient layer empty.
        if self.containment == Containment::Deficient {
            self.retrace_end_faces(&planned, &mut sections, &mut chord_error);
        }
        self.combine(planned, diagnostics, sections, chord_error)
    }

    /// The layer's outline from its `sections` (the cut's first), see
    /// [`Self::build_contained`].
    fn combine(
        &self,
        planned: PlannedLayer,
        diagnostics: LayerDiagnostics,
        sections: Vec<(Real, Vec<Contour>)>,
        chord_error: Real,
    ) -> Built {
        let cut = planned.slice_height;
        match contain(
            self.surface,
            self.frame,
            self.containment,
            cut,
            &sections,
            self.contour.chord,
        ) {
            Some(c) => {
                let mut b = Built::new(planned, diagnostics, c.contours, chord_error);
                b.lifted = Some(c.lifted);
                b.uncontained = c.uncontained;
                b.sections = sections;
                b
            }
            None => {
                let contours = sections.into_iter().next().map(|s| s.1).unwrap_or_default();
                let uncontained = contours.len();
                let mut b = Built::new(planned, diagnostics, contours, chord_error);
                b.uncontained = uncontained;
                b
            }
        }
    }

    /// The contained layer `b` with one more section, at `height` (inside the layer): where
    /// the measurement found its walls on the wrong side, the surface bulges past the
    /// sections it has (an extremum the planning samples did not predict: a scan's
    /// ripples). `None` for mid, a layer without sections, or a height outside it or at
    /// one of its sections already.
    pub(crate) fn refine_contained(&self, b: &Built, height: Real) -> Option<Built> {
        let (bottom, top) = (b.planned.bottom, b.planned.top);
        let apart = 1e-9 * (top - bottom);
        let inside = height > bottom + apart && height < top - apart;
        if self.containment == Containment::Mid
            || b.sections.is_empty()
            || !inside
            || b.sections.iter().any(|(h, _)| (h - height).abs() <= apart)
        {
            return None;
        }
        let (contours, chord) = self.section(height);
        let mut sections = b.sections.clone();
        sections.push((height, contours));
        Some(self.combine(b.planned, b.diagnostics, sections, b.chord_error.max(chord)))
    }
}

/// The process stage: the toolpaths of every layer of `result` for `process`, in mm
/// (`units_mm` per input unit), heights above the lowest layer bottom. Sections and layers
/// in parallel, each layer's travel order starting at the corner of the part's box. The
/// result is the same for any number of threads.
///
/// With [`ProcessOptions::Contours`] there is no stage: the result has no layers.
///
/// # Errors
/// [`Error::Polygon`] for a non-finite contour point; [`Error::InvalidValue`]
/// for a non-positive `units_mm`.
pub fn toolpaths(
    result: &SliceResult,
    process: &ProcessOptions,
    units_mm: Real,
) -> Result<Toolpaths, Error> {
    let mut out = layer_toolpaths(result, process, units_mm)?;
    // Print quality across layers: paths at the machine's resolution, seams aligned from
    // layer to layer, the skirt and brim on the first layer (one layer after the other:
    // the same for any thread count).
    if let ProcessOptions::Fdm(o) = process {
        crate::process::finish_toolpaths(&mut out, &o.quality, o)?;
    }
    Ok(out)
}

/// [`toolpaths`] as the per-layer stage makes them, before the finishing across layers
/// (simplification, seams, skirt).
pub(crate) fn layer_toolpaths(
    result: &SliceResult,
    process: &ProcessOptions,
    units_mm: Real,
) -> Result<Toolpaths, Error> {
    positive_length(Field::Units, units_mm)?;
    let frame = LayerFrame::from_axis(result.axis);
    let base = result
        .layers
        .iter()
        .map(|l| l.bottom)
        .reduce(Real::min)
        .unwrap_or(0.0);
    let mut out = Toolpaths {
        process: process.process(),
        units_mm,
        base,
        layers: Vec::new(),
        stats: ProcessStats::default(),
    };
    if matches!(process, ProcessOptions::Contours) {
        return Ok(out);
    }
    let sections: Vec<Section> = result
        .layers
        .par_iter()
        .map(|l| Section::of_layer(l, &frame, units_mm))
        .collect::<Result<_, _>>()?;
    let slabs: Vec<Slab> = result
        .layers
        .iter()
        .map(|l| Slab {
            bottom: (l.bottom - base) * units_mm,
            top: (l.top - base) * units_mm,
        })
        .collect();
    let regions: Vec<_> = sections.iter().map(|s| s.region.clone()).collect();
    // Every layer's travel starts at the corner of the part's box (so layers order in
    // parallel, and seams start on the same side layer after layer).
    let corner: Point2 =
        crate::polygon::bounds_of(sections.iter().filter_map(|s| s.region.bounds()).flatten())
            .map_or([0.0, 0.0], |[lo, _]| lo);
    let layers = (0..sections.len())
        .into_par_iter()
        .map(|i| {
            let height = slabs[i].top - slabs[i].bottom;
            let work = match process {
                ProcessOptions::Fdm(o) => {
                    let c = if o.infill >= 1.0 {
                        // Solid everywhere: no skin needed.
                        Cover::Everything
                    } else {
                        cover(&regions, &slabs, i, o.top_thickness, o.bottom_thickness)
                    };
                    crate::process::fdm_layer_with(&sections[i], &c, height, i, o, &o.quality)
                }
                ProcessOptions::Slm(o) => slm_layer(&sections[i], i, o),
                ProcessOptions::Contours => Ok(crate::process::LayerWork::default()),
            }?;
            let (paths, _) = order(work.islands, corner);
            Ok::<_, Error>((work.stats, paths))
        })
        .collect::<Result<Vec<_>, _>>()?;
    for (((w, paths), slab), layer) in layers.into_iter().zip(&slabs).zip(&result.layers) {
        let s = &mut out.stats;
        s.islands += w.islands;
        s.dropped_features += w.dropped_features;
        s.dropped_area += w.dropped_area;
        s.open_lines += w.open_lines;
        s.skin_area += w.skin_area;
        s.fill_area += w.fill_area;
        s.hatches += w.hatches;
        s.path_length += paths
            .iter()
            .map(crate::process::Toolpath::length)
            .sum::<Real>();
        if paths.is_empty() {
            s.empty_layers += 1;
        }
        out.layers.push(LayerToolpaths {
            index: layer.index,
            bottom: slab.bottom,
            top: slab.top,
            height: slab.top - slab.bottom,
            paths,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::{AtomicUsize, Ordering};

    use mls_core::{SurfaceOptions, synth};

    use super::*;

    /// Cancels once `after` layers are done; counts the layers traced.
    struct CancelAfter {
        after: usize,
        done: AtomicUsize,
    }

    impl Progress for CancelAfter {
        fn layer_done(&self) {
            self.done.fetch_add(1, Ordering::SeqCst);
        }
        fn cancelled(&self) -> bool {
            self.done.load(Ordering::SeqCst) >= self.after
        }
    }

    fn sphere() -> (MlsSurface, SliceOptions) {
        let cloud = synth::sphere(3000, 1.0, synth::Sampling::QuasiUniform);
        let surface = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.15)).unwrap();
        let plan = PlanOptions::default()
            .with_cusp(0.01)
            .with_layer_limits(0.02, 0.2);
        (surface, SliceOptions::new(Vec3::Z, plan, 0.005))
    }

    #[test]
    fn the_section_cache_traces_each_height_once_and_returns_its_own() {
        let cache = SectionCache::default();
        let traces = AtomicUsize::new(0);
        let trace = |h: Real| {
            traces.fetch_add(1, Ordering::SeqCst);
            let contour = Contour {
                closed: true,
                hole: false,
                points: vec![Vec3::new(h, 0.0, h)],
            };
            (vec![contour], h)
        };
        let heights = [0.25, -0.5, 0.25, 0.25 + 1e-15, -0.5];
        for h in heights {
            let (contours, chord) = cache.get_or_trace(h, || trace(h));
            assert_eq!(
                chord.to_bits(),
                h.to_bits(),
                "the section of {h} is its own"
            );
            assert_eq!(contours[0].points[0].x.to_bits(), h.to_bits());
        }
        // 0.25, −0.5 and 0.25 + 1e-15 (a different height, however near) once each.
        assert_eq!(traces.load(Ordering::SeqCst), 3);
    }

    #[test]
    fn cancelled_before_the_contours_returns_cancelled() {
        let (surface, opts) = sphere();
        let progress = CancelAfter {
            after: 0,
            done: AtomicUsize::new(0),
        };
        let err = slice(&surface, &opts, &progress).unwrap_err();
        assert!(matches!(err, Error::Cancelled), "{err:#}");
        assert_eq!(progress.done.load(Ordering::SeqCst), 0);
    }

    #[test]
    fn cancelled_during_the_contours_skips_the_rest() {
        let (surface, opts) = sphere();
        let (full, _) = slice(&surface, &opts, &Silent).unwrap();
        assert!(full.layers.len() > 10, "{} layers", full.layers.len());
        let progress = CancelAfter {
            after: 3,
            done: AtomicUsize::new(0),
        };
        let err = slice(&surface, &opts, &progress).unwrap_err();
        assert!(matches!(err, Error::Cancelled), "{err:#}");
        // Every layer still reports done (skipped ones quickly), but the run stopped.
        assert_eq!(progress.done.load(Ordering::SeqCst), full.layers.len());
    }
}
