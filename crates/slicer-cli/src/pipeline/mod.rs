//! The slicing pipeline: surface samples → layer plan → contours (in parallel) → result,
//! then the process stage. One file a stage: `samples.rs` (the planning samples),
//! `layers.rs` (building one layer: its sections, containment outline, measurement),
//! this file ([`slice()`]: plan, build the layers, measure and restack, the stats) and
//! `toolpaths.rs` (the process stage over the layers).
//!
//! This is where rayon runs (besides the plan's per-sample thickness bounds, a pure map
//! collected in sample order). Each layer's contours are computed by a pure, sequential
//! function of the surface and the plane, and the planning samples in blocks collected in
//! sample order, so the result is the same for any number of threads, byte for byte.

mod extremes;
pub(crate) mod layers;
mod samples;
mod toolpaths;
mod uniform;

use std::time::Instant;

use mls_core::{CurvatureEstimator, CurvatureField, MlsSurface, Real, Vec3};
use rayon::prelude::*;

use crate::containment::contain;
use crate::contour::{ContourOptions, SeedOrder, projection_contours, trace_slice_with};
use crate::deviation::MeasuredDeviation;
use crate::error::Error;
use crate::field::Field;
use crate::model::{
    Containment, Contour, Layer, LayerFrame, MethodParam, ResultParams, SliceResult, SliceStats,
    StageSeconds,
};
use crate::plan::{
    LayerDiagnostics, LayerPlan, PlannedLayer, Planner, SurfaceSample, adjust, positive_length,
};
use crate::polygon::{Point2, signed_area};
use crate::process::{
    Closed, Cover, LayerToolpaths, ProcessOptions, ProcessStats, Section, Slab, Toolpaths, cover,
    order, slm_layer,
};
use crate::{verify, warnings};

pub use crate::options::{Method, PLAN_MARGIN, SliceOptions};
pub use crate::progress::{Progress, Silent, Stage};
pub(crate) use layers::*;
pub(crate) use samples::*;
pub use samples::{surface_samples, surface_samples_and_field};
#[cfg(test)]
pub(crate) use toolpaths::layer_toolpaths;
pub use toolpaths::toolpaths;
pub use uniform::{UniformStack, uniform_for_bound};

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
    let (mut samples, field, thinned) =
        surface_samples_reporting(surface, axis, opts.sample_cell * surface.h(), progress);
    let mut dropped = thinned - samples.len();
    if let Some(window) = &opts.window {
        // A slab: only its own samples plan its layers (its halo's belong to its
        // neighbours). Its dropped samples are counted in the share of the samples it
        // keeps (where a dropped one was is not known), so that the halos do not count
        // them again.
        let before = samples.len().max(1);
        samples.retain(|(_, s)| window.contains(s.height));
        dropped = dropped * samples.len() / before;
    }
    if samples.is_empty() {
        return Err(Error::NoSurfaceSamples);
    }
    let sample_counts = (samples.len(), dropped);
    seconds.samples = Some(t.elapsed().as_secs_f64());
    if progress.cancelled() {
        return Err(Error::Cancelled);
    }

    progress.stage(Stage::Plan);
    let t = Instant::now();
    let heights = samples.iter().map(|(_, s)| s.height);
    let mut range = heights.fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), h| {
        (lo.min(h), hi.max(h))
    });
    // A part to build spans the surface's own extremes, found by climbing from the
    // extreme samples: its first layer starts at the lowest point (the G-code's z = 0), its
    // last ends at the highest. The contours alone keep the samples' range.
    let solid = !matches!(opts.process, ProcessOptions::Contours);
    let mut extent = None;
    // The climb stays within the data (the default edge test where the contours have
    // none): past a scan's edge the surface is only extrapolated.
    let climb_edge = opts
        .contour
        .data_edge
        .unwrap_or(mls_core::DataEdge::DEFAULT);
    if solid && let Some(e) = extremes::extremes(surface, axis, &samples, Some(&climb_edge)) {
        range = (range.0.min(e.lowest.0), range.1.max(e.highest.0));
        extent = Some(e);
    }
    // A slab's plan starts at its bottom and ends at its top, but at the part's ends.
    if let Some(window) = &opts.window {
        range = (
            window.bottom.unwrap_or(range.0),
            window.top.unwrap_or(range.1),
        );
    }
    // The samples are not needed past here, nor their copy once the planner has prepared
    // its own: free them before the seeds are made (10 M points: about 240 + 150 MB). The
    // planner's prepared samples stay, to re-plan the layers the measurement splits. (The
    // standard library re-types the vector in place: no second array while both live.)
    let plan_samples: Vec<SurfaceSample> = samples.into_iter().map(|(_, s)| s).collect();
    // The plan aims a little below the bound: the measurement against the surface then
    // seldom finds its model (osculating circles) short and splits a layer.
    let aim = opts.plan.with_cusp(opts.plan.cusp * (1.0 - PLAN_MARGIN));
    let planner = Planner::from_samples(plan_samples, axis, range, &aim)?;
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
    let seeds = SeedOrder::new(surface, axis);
    // Only the projection baseline uses the bare points (10 M points: 240 MB).
    let sorted_points: Vec<Vec3> = match opts.method {
        Method::Projection { .. } => seeds.points(),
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
    let mut verified = verify::measure_and_split(
        &tracer,
        &planner,
        traced,
        opts.plan.cusp,
        rule,
        opts.restack,
        progress,
    );
    let mut smoothing = (0, 0);
    if let Some(step) = opts.layer_step
        && rule != verify::SplitRule::None
        && opts.method == Method::Mls
        && opts.plan.uniform.is_none()
    {
        let before = verified.layers.len();
        let smoothed = crate::smooth::smooth_steps(
            &tracer,
            &planner,
            std::mem::take(&mut verified.layers),
            opts.plan.cusp,
            step,
            progress,
        );
        verified.layers = smoothed.layers;
        smoothing = (before, smoothed.steps_over);
    }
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
    let mut layers: Vec<Layer> = verified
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
    // The layers' open figures before a shell closes them: a run mostly open warns.
    let open_layers_traced = layers
        .iter()
        .filter(|l| l.contours.iter().any(|c| !c.closed))
        .count();
    if let Some(thickness) = opts.shell {
        layers.par_iter_mut().try_for_each(|l| {
            l.contours = crate::shell::shell_contours(
                surface,
                frame,
                l.slice_height,
                &l.contours,
                thickness,
            )?;
            Ok::<_, Error>(())
        })?;
    }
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
        unsmoothed_layers: smoothing.0,
        layer_steps_over: smoothing.1,
        seconds,
        extremes: extent.map(|e| [e.lowest.0, e.highest.0]),
        data_extremes: extent.map(|_| {
            surface
                .positions()
                .iter()
                .map(|p| p.dot(axis))
                .fold([Real::INFINITY, Real::NEG_INFINITY], |[lo, hi], z| {
                    [lo.min(z), hi.max(z)]
                })
        }),
        ..SliceStats::default()
    };
    verify::summarise(&mut stats, &layers, &opts.plan);
    stats.warnings = warnings::collect(surface, &stats, &params);
    if solid && opts.shell.is_none() {
        warnings::one_sided(&mut stats, open_layers_traced);
    }
    let result = SliceResult {
        version: 1,
        axis,
        params,
        stats,
        layers,
    };
    Ok((result, plan))
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::{AtomicUsize, Ordering};

    use mls_core::{SurfaceOptions, synth};

    use super::*;
    use crate::plan::PlanOptions;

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
