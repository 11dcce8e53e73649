//! The built layers measured against the MLS surface, restacked where the planner's model
//! was wrong, and split where their cusp still exceeds the bound: [`measure_and_split`];
//! the run's figures from them: [`summarise`].
//!
//! Every layer's walls are measured ([`crate::measure_layer`], independent of the
//! planner's curvature). Then:
//!
//! 1. **Restack.** Where the model put a layer at the bound and the measurement finds it
//!    well under (`SLACK`: an arc meeting a line, where a sample's osculating circle
//!    overstates the wall's deviation — a can's rim, a bottle's shoulder), or finds it over
//!    the bound (a layer that would be split: the outline of a containment over a crease,
//!    whose walls deviate more than the one cut the model knows), the run of such layers is
//!    stacked again by measuring: from its bottom, each layer the thickest whose measured
//!    cusp is within the bound (and, for excess and deficient, on the side asked), found in
//!    a few layers built and measured (a power law through the last measurements,
//!    bracketed). Stacks are compared by *cost*: their layers, each over the bound counted
//!    twice (it will be split). Past the run the new stack ends on an old layer's top as
//!    soon as that saves a layer, and gives up where it cannot (no higher than the old stack
//!    at the same cost, or after `PAST_TRIALS` layers built), where it falls more than a
//!    layer behind, or finds more open contours than the old layers (the data's gaps); all
//!    runs together build at most one trial layer per layer of the plan and
//!    `TRIAL_ALLOWANCE` more, and a stack that runs out of them while ahead of the old one
//!    ends on the top of the old layer its own top is in (or the next, where less than
//!    `layer_min` is left of it), keeping what it saved. A stack replaces the old layers
//!    only if it costs less and has no more open contours (a scan's gaps fall elsewhere at
//!    other heights). Runs are taken bottom-up (one run's stack may take in the next), and
//!    only those whose slack, or whose layers over the bound, could save a layer at all:
//!    each layer built costs a trace and a measurement. A run that starts among the old
//!    layers a stack passed before it gave up or was refused is not stacked again. With
//!    `--z-step` no boundary moves; with `--first-layer-height` the first layer stays.
//! 2. **Split.** A layer whose measured cusp is over the bound (by more than
//!    [`MEASURE_TOLERANCE`] of it) is split at its middle by the planner
//!    ([`crate::plan::Planner::split`], each half cut where the containment asks), the
//!    halves are traced and measured, and so on until every layer is within the bound or
//!    a half would be thinner than `layer_min` (uniform plans are never split). Those that
//!    remain over it are counted ([`SliceStats::cusp_violations`]) and warned about.
//!
//! 3. **Stretch.** What the first two leave — a sliver where a stack met the old layers
//!    just above its last top, halves of a split measured far under the bound, a sliver
//!    the planner left below a feature — is taken again, within a budget of one trial layer
//!    per [`STRETCH_SHARE`] layers (and [`STRETCH_ALLOWANCE`] more) for each of two passes:
//!    the runs of layers measured under `(1 − STRETCH_SLACK) δ` are restacked as in 1
//!    (whatever the model put them at, [`slack_layers`]), and those over the bound split as
//!    in 2; then each sliver ([`is_sliver`]) is spread over up to [`STRETCH_REACH`] layers
//!    on each side, one layer fewer as the measured cusps and the model predict it
//!    ([`stretch_slivers`]), kept where every new layer is measured within the bound.
//!
//! For excess and deficient, the layers measured are their containment outlines (the
//! union or intersection of the sections over the layer, [`crate::containment`], built by
//! [`LayerTracer::build`](crate::pipeline)), so what is restacked and split is what the
//! machine builds; [`SliceStats::containment_violations`] shows what remains on the
//! wrong side (open contours take no part in the booleans).

use mls_core::Real;
use rayon::prelude::*;

use crate::deviation::{LayerWalls, MeasuredDeviation, measure_layer};
use crate::model::{Containment, Layer, SliceStats};
use crate::options::Method;
use crate::options::PLAN_MARGIN;
pub use crate::options::Restack;
use crate::pipeline::layers::{Built, LayerTracer};
use crate::plan::{LayerDiagnostics, PlanOptions, PlannedLayer, Planner};
use crate::progress::Progress;

/// Relative allowance on the measured cusp and on the containment: a layer is over the
/// bound when its measured cusp exceeds `δ (1 + MEASURE_TOLERANCE)`, on the wrong side when
/// it lies there by more than `MEASURE_TOLERANCE × δ`. The distances themselves are found
/// to 10⁻⁴ δ ([`crate::measure_layer`]).
pub const MEASURE_TOLERANCE: Real = 1e-3;

/// Most rounds of splitting: each halves the violating layers, so 12 rounds take a layer
/// down to 1/4096 of its thickness.
const MAX_ROUNDS: usize = 12;

/// Most sections a contained layer takes beyond the planner's where the measurement finds
/// its walls on the wrong side, one at a time at the height of the farthest wall point
/// (the bunny under excess: 84 of 215 layers out by up to 1.8 % of δ with the planner's
/// sections alone).
const REFINE_ROUNDS: usize = 3;

/// The layers after measuring, restacking and splitting, and how many runs were restacked
/// and layers split.
pub(crate) struct Verified {
    pub layers: Vec<Built>,
    pub splits: usize,
    pub restacked: usize,
}

/// Which layers the measurement may split: a machine's adjustments fix some boundaries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SplitRule {
    /// Any layer over the bound.
    Any,
    /// Any but the first (its height was asked for: `--first-layer-height`).
    AllButFirst,
    /// None (every boundary is on a motor step: `--z-step`); the layers over the bound are
    /// reported.
    None,
}

/// Measures every layer; restacks (with `restack`) the runs of layers the measurement
/// finds well under the bound, then splits those still over the cusp bound `cusp` that
/// `rule` allows (see the module docs). The projection method's layers are not measured
/// (their points are not on the surface).
pub(crate) fn measure_and_split(
    tracer: &LayerTracer<'_>,
    planner: &Planner,
    layers: Vec<Built>,
    cusp: Real,
    rule: SplitRule,
    restack: Restack,
    progress: &dyn Progress,
) -> Verified {
    let measure = |b: Built| measure_built(tracer, planner, cusp, progress, b);
    let mut layers: Vec<Built> = layers
        .into_par_iter()
        .with_max_len(1) // one task per layer, as the traces (`crate::pipeline`)
        .map(|b| {
            let b = measure(b);
            progress.layer_done();
            b
        })
        .collect();
    let may_restack = |kind: Restack| {
        restack == kind
            && rule != SplitRule::None
            && tracer.method == Method::Mls
            && !progress.cancelled()
    };
    let mut restacked = 0;
    // Every layer found by measuring.
    if may_restack(Restack::All) {
        let build = |planned, diag| measure(tracer.build(planned, diag));
        if let Some(stacked) = greedy_measured(planner, &layers, cusp, rule, &build, &|| {
            progress.cancelled()
        }) {
            layers = stacked;
            restacked = 1;
        }
    }
    // The runs the planner's model got wrong, stacked again by measuring.
    if may_restack(Restack::Runs) {
        let build = |planned, diag| measure(tracer.build(planned, diag));
        (layers, restacked) = restack_runs(planner, layers, cusp, rule, &build, &|| {
            progress.cancelled()
        });
    }
    // Pairs of layers the measurement admits as one (slivers at a top, a flat end).
    if may_restack(Restack::Runs) {
        let build = |planned, diag| measure(tracer.build(planned, diag));
        let merged;
        (layers, merged) = merge_pairs(planner, layers, cusp, rule, &build, &|| {
            progress.cancelled()
        });
        restacked += merged;
    }
    let (mut layers, mut splits) = split_over(tracer, planner, layers, cusp, rule, progress);
    // The slack the restack and the splits left (a sliver where a stack met the old layers,
    // split halves under the bound), stacked again within a small budget, and split where
    // a closing layer is over the bound.
    if may_restack(Restack::Runs) {
        let build = |planned, diag| measure(tracer.build(planned, diag));
        let opts = planner.options();
        let off = slack_layers(&layers, opts, cusp, rule);
        let budget = layers.len() / STRETCH_SHARE + STRETCH_ALLOWANCE;
        let stretched;
        (layers, stretched) = restack_marked(
            planner,
            layers,
            &off,
            budget,
            cusp,
            &|layers, run| worth_stretching(layers, run, opts, cusp),
            &build,
            &|| progress.cancelled(),
        );
        if stretched > 0 {
            restacked += stretched;
            let more;
            (layers, more) = split_over(tracer, planner, layers, cusp, rule, progress);
            splits += more;
        }
        let budget = layers.len() / STRETCH_SHARE + STRETCH_ALLOWANCE;
        let stretched;
        (layers, stretched) = stretch_slivers(planner, layers, cusp, rule, budget, &build, &|| {
            progress.cancelled()
        });
        restacked += stretched;
    }
    Verified {
        layers,
        splits,
        restacked,
    }
}

/// A built layer measured against the surface ([`crate::measure_layer`]); a contained
/// layer within the cusp bound whose walls the measurement finds on the wrong side takes
/// the section where it found them farthest (up to `REFINE_ROUNDS` more), kept where that
/// brings them nearer. The projection method's layers are not measured.
pub(crate) fn measure_built(
    tracer: &LayerTracer<'_>,
    planner: &Planner,
    cusp: Real,
    progress: &dyn Progress,
    b: Built,
) -> Built {
    let measure_only = |mut b: Built| {
        if tracer.method == Method::Mls && !progress.cancelled() {
            let walls = LayerWalls {
                bottom: b.planned.bottom,
                top: b.planned.top,
                slice_height: b.planned.slice_height,
            };
            b.measured = Some(measure_layer(
                tracer.surface,
                tracer.frame,
                walls,
                b.lifted.as_deref().unwrap_or(&b.contours),
                cusp,
            ));
        }
        b
    };
    let containment = planner.options().containment;
    let wrong = |b: &Built| b.measured.map_or(0.0, |m| m.wrong_side(containment));
    let mut b = measure_only(b);
    for _ in 0..REFINE_ROUNDS {
        // (A layer over the cusp bound is split or refused anyway: its halves or the
        // layer taken instead are refined.)
        if wrong(&b) <= MEASURE_TOLERANCE * cusp || is_over(&b, cusp) || progress.cancelled() {
            break;
        }
        let Some(refined) = b
            .measured
            .and_then(|m| m.wrong_side_at(containment))
            .and_then(|height| tracer.refine_contained(&b, height))
        else {
            break;
        };
        let refined = measure_only(refined);
        if wrong(&refined) >= wrong(&b) {
            break;
        }
        b = refined;
    }
    b
}

/// Splits the layers over the cusp bound that `rule` allows at their middle, builds and
/// measures the halves, and again, up to `MAX_ROUNDS` rounds: the layers and how many
/// were split.
pub(crate) fn split_over(
    tracer: &LayerTracer<'_>,
    planner: &Planner,
    mut layers: Vec<Built>,
    cusp: Real,
    rule: SplitRule,
    progress: &dyn Progress,
) -> (Vec<Built>, usize) {
    let measure = |b: Built| measure_built(tracer, planner, cusp, progress, b);
    let mut splits = 0;
    let rounds = if rule == SplitRule::None {
        0
    } else {
        MAX_ROUNDS
    };
    for _ in 0..rounds {
        if progress.cancelled() {
            break;
        }
        let halves: Vec<(usize, [Built; 2])> = layers
            .iter()
            .enumerate()
            .filter(|(i, b)| is_over(b, cusp) && !(rule == SplitRule::AllButFirst && *i == 0))
            .filter_map(|(i, b)| planner.split(&b.planned).map(|h| (i, h)))
            .collect::<Vec<_>>()
            .into_par_iter()
            .with_max_len(1) // one task per split layer
            .map(|(i, [a, b])| {
                let build = |(planned, diag)| measure(tracer.build(planned, diag));
                (i, [build(a), build(b)])
            })
            .collect();
        if halves.is_empty() {
            break;
        }
        splits += halves.len();
        let mut next = Vec::with_capacity(layers.len() + halves.len());
        let mut halves = halves.into_iter().peekable();
        for (i, b) in layers.into_iter().enumerate() {
            match halves.next_if(|(j, _)| *j == i) {
                Some((_, [lower, upper])) => {
                    next.push(lower);
                    next.push(upper);
                }
                None => next.push(b),
            }
        }
        layers = next;
    }
    (layers, splits)
}

/// The runs of `layers` the planner's model got wrong ([`off_layers`]), stacked again by
/// measuring ([`stack_measured`], each layer built by `build`), bottom-up: the layers, and
/// how many runs were restacked. `cancelled` stops it between runs.
fn restack_runs(
    planner: &Planner,
    layers: Vec<Built>,
    cusp: Real,
    rule: SplitRule,
    build: &(dyn Fn(PlannedLayer, LayerDiagnostics) -> Built + Sync),
    cancelled: &dyn Fn() -> bool,
) -> (Vec<Built>, usize) {
    let off = off_layers(&layers, planner.options(), cusp, rule);
    // Every trial layer costs a trace and a measurement: the restack builds at most
    // as many as the plan has layers, and TRIAL_ALLOWANCE more (and the last layer's
    // trials: the budget is checked between layers).
    let budget = layers.len() + TRIAL_ALLOWANCE;
    restack_marked(
        planner,
        layers,
        &off,
        budget,
        cusp,
        &|layers, run| worth_restacking(layers, run, planner.options(), cusp),
        build,
        cancelled,
    )
}

/// [`restack_runs`] over the runs `off` marks, building at most `budget` trial layers
/// (and the last stack's: the budget is checked between layers), each run stacked when
/// `worth` says so.
#[allow(clippy::too_many_arguments)] // the restack's parts, shared by its two passes
fn restack_marked(
    planner: &Planner,
    mut layers: Vec<Built>,
    off: &[bool],
    budget: usize,
    cusp: Real,
    worth: &dyn Fn(&[Built], &std::ops::Range<usize>) -> bool,
    build: &(dyn Fn(PlannedLayer, LayerDiagnostics) -> Built + Sync),
    cancelled: &dyn Fn() -> bool,
) -> (Vec<Built>, usize) {
    let mut restacked = 0;
    let runs = runs_of(off);
    let trials = Trials::new(budget);
    // Bottom-up: a run's stack may take in the runs above it. Old indices: `covered`
    // is the first neither taken in nor passed by a stack that gave up; `added` and
    // `removed` map them to the current ones.
    let (mut covered, mut added, mut removed) = (0, 0, 0);
    for (r, run) in runs.iter().enumerate() {
        if cancelled() || trials.exhausted() {
            break;
        }
        if run.start < covered {
            continue;
        }
        // Where the run's layers are now (earlier stacks replaced layers below it).
        let start = run.start + added - removed;
        let now = start..start + run.len();
        if !worth(&layers, &now) {
            continue;
        }
        // The stack takes in the runs that follow within RUN_GAP layers (their slack
        // is the next layer saved), whether or not they are worth it alone.
        let mut end = run.end;
        for next in runs.iter().skip(r + 1) {
            if next.start > end + RUN_GAP {
                break;
            }
            end = next.end;
        }
        let Some(rest) = layers.get(start..) else {
            break;
        };
        trials.reached.set(0);
        let stacked = stack_measured(
            planner,
            rest,
            off.get(run.start..).unwrap_or_default(),
            end - run.start,
            cusp,
            &trials,
            build,
        );
        let kept = stacked.and_then(|(new, replaces)| {
            let old = rest.get(..replaces)?;
            // Kept if smaller, and no more open (the data's gaps fall elsewhere at
            // other heights: a machine cannot build an open contour).
            (cost(&new, cusp) < cost(old, cusp) && open_contours(&new) <= open_contours(old))
                .then_some((new, replaces))
        });
        match kept {
            Some((new, replaces)) => {
                covered = run.start + replaces;
                added += new.len();
                removed += replaces;
                restacked += 1;
                layers.splice(start..start + replaces, new);
            }
            // A stack that gave up or was refused has measured the old layers it
            // passed: a run starting among them is not stacked again (the merged
            // range scans: three stacks from runs inside one region, each refused
            // for an open contour, spent the whole budget).
            None => covered = covered.max(run.start + trials.reached.get()),
        }
    }
    (layers, restacked)
}

/// A greedy layer's top is bisected until the bracket is this share of its thickness.
pub const GREEDY_PRECISION: Real = 1e-3;

/// Most layers built to find one layer of [`Restack::All`]'s stack (from a bracket of
/// `layer_max`, shrinking by at least a tenth per trial: a step of 2⁻¹⁰ of it, and by
/// the power law much faster).
const GREEDY_TRIALS: usize = 24;

/// [`Restack::All`]: the stack from the first layer's bottom to the last one's top found by
/// measuring, each layer the thickest from its bottom whose measured cusp is within the
/// bound and on the side asked, by a bracketed search on its top (a power law through the
/// bracket's measurements, each step kept inside its middle four fifths; the ceiling
/// first, then where the planner's model puts the layer). A layer none of whose trials is
/// within is built where the model put it if only its containment failed (a thinner one
/// would not mend that), else at `layer_min` (and split, or reported, later). The first
/// layer stays when `rule` keeps it. `None` when cancelled, the plan is uniform or a layer
/// cannot advance.
fn greedy_measured(
    planner: &Planner,
    old: &[Built],
    cusp: Real,
    rule: SplitRule,
    build: &(dyn Fn(PlannedLayer, LayerDiagnostics) -> Built + Sync),
    cancelled: &dyn Fn() -> bool,
) -> Option<Vec<Built>> {
    let opts = planner.options();
    let containment = opts.containment;
    let hi = old.last()?.planned.top;
    let mut out = Vec::with_capacity(old.len());
    if rule == SplitRule::AllButFirst {
        out.push(old.first()?.clone());
    }
    let lo = old.first()?.planned.bottom;
    let eps = 1e-12 * (hi - lo).abs().max(Real::MIN_POSITIVE);
    // A layer holding the part's end is judged by its cusp alone: under deficient its
    // wall stands out by the depth its end face's section was traced at, whatever its
    // thickness (`LayerTracer::retrace_end_faces`), and a thinner layer would not mend it.
    let within_bound = |b: &Built| {
        let at_end = containment == Containment::Deficient
            && (b.planned.bottom <= lo + eps || b.planned.top >= hi - eps);
        measured_within(b, cusp, containment)
            || (at_end
                && b.measured
                    .is_some_and(|m| well_measured(&m) && !is_over(b, cusp)))
    };
    let trial = |bottom: Real, top: Real| {
        let (planned, diag) = planner.layer(bottom, top);
        build(planned, diag)
    };
    let mut bottom = out.last().map_or(lo, |b: &Built| b.planned.top);
    while bottom < hi - eps {
        if cancelled() {
            return None;
        }
        let floor = (bottom + opts.layer_min).min(hi);
        let ceiling = (bottom + opts.layer_max).min(hi);
        let (guess, _) = planner.next_layer(bottom, hi)?;
        // The thickest trial within the bound and its measured cusp; the thinnest top over
        // it and its measured cusp.
        let mut within: Option<(Built, Real)> = None;
        let mut over: Option<(Real, Real)> = None;
        let mut first: Option<Built> = None;
        let mut at_floor: Option<Built> = None;
        let mut top = ceiling;
        for k in 0..GREEDY_TRIALS {
            let built = trial(bottom, top);
            let measured = built.measured.map_or(Real::NAN, |m| m.cusp);
            if within_bound(&built) {
                if within.as_ref().is_none_or(|(w, _)| w.planned.top < top) {
                    within = Some((built, measured));
                }
            } else {
                if over.is_none_or(|(t, _)| top < t) {
                    over = Some((top, measured));
                }
                if top <= floor + eps {
                    at_floor = Some(built);
                } else if k == 1 && !is_over(&built, cusp) {
                    first = Some(built);
                }
            }
            let low = within.as_ref().map_or(bottom, |(w, _)| w.planned.top);
            let Some((high, high_cusp)) = over else {
                break; // the ceiling is within the bound
            };
            if within.is_none() && top <= floor + eps {
                break;
            }
            if high - low <= GREEDY_PRECISION * (low - bottom).max(opts.layer_min) {
                break;
            }
            // The second trial where the model puts the layer; then the power law through
            // the bracket's measurements (cusp ∝ thicknessᵖ; from the bottom's zero where
            // nothing is within yet), kept in the bracket's middle four fifths.
            let lower = low.max(floor);
            let predicted = if k == 0 {
                guess.top
            } else {
                let (t0, m0) = within
                    .as_ref()
                    .map_or((0.0, 0.0), |(w, m)| (w.planned.thickness(), *m));
                let (t1, m1) = (high - bottom, high_cusp);
                let power = if t0 > 0.0 && m0 > 0.0 && m1 > m0 {
                    ((m1 / m0).ln() / (t1 / t0).ln()).clamp(0.5, 4.0)
                } else {
                    2.0
                };
                if m1.is_finite() && m1 > 0.0 {
                    bottom + t1 * (cusp / m1).powf(1.0 / power)
                } else {
                    0.5 * (lower + high)
                }
            };
            let margin = 0.1 * (high - lower);
            top = if high - lower > 0.0 {
                predicted.clamp(lower + margin, high - margin)
            } else {
                lower
            };
            if within.is_none() && top < floor + eps {
                top = floor;
            }
        }
        let layer = match (within, first, at_floor) {
            (Some((w, _)), _, _) => w,
            (None, Some(f), _) => f,
            (None, None, Some(f)) => f,
            (None, None, None) => trial(bottom, floor),
        };
        let layer = no_sliver_below(layer, (bottom, hi), opts, &trial, &within_bound);
        if !(layer.planned.top > bottom) {
            return None;
        }
        bottom = layer.planned.top;
        out.push(layer);
    }
    Some(out)
}

/// `layer` (from `bottom`), or, where it would leave a sliver thinner than `layer_min`
/// below `hi`, the layer up to `hi` if that is within the bound (or the two would be
/// thinner than two `layer_min`), else one ending `layer_min` below `hi`.
fn no_sliver_below(
    layer: Built,
    (bottom, hi): (Real, Real),
    opts: &PlanOptions,
    trial: &dyn Fn(Real, Real) -> Built,
    within_bound: &dyn Fn(&Built) -> bool,
) -> Built {
    let top = layer.planned.top;
    if !(hi - top < opts.layer_min && top < hi) {
        return layer;
    }
    let whole = trial(bottom, hi);
    if within_bound(&whole) || hi - bottom < 2.0 * opts.layer_min {
        whole
    } else {
        let floor = (bottom + opts.layer_min).min(hi);
        trial(bottom, (hi - opts.layer_min).max(floor))
    }
}

/// Most trial layers [`merge_pairs`] builds.
const MERGE_TRIALS: usize = 16;

/// Adjacent layers merged where the measurement admits their union as one layer: bottom-up,
/// each pair of layers within the bound whose union is no thicker than `layer_max` and
/// predicted within `(1 − SLACK) δ` by the square law of a curved wall from one of the two
/// (its measured cusp times the square of the thickness ratio; the thicker layer's
/// prediction is the nearer where the thin one is a sliver at a flat end) is built as one
/// layer and measured; it replaces the
/// pair if within the bound (and on the side asked) with no more open contours, and is then
/// tried with the next. This takes what the restack leaves: layers the planner's model put
/// well under the bound itself (a bottle's lip, two slivers of 0.3 δ below the top where
/// one of 0.9 δ does), and the last layer. At most [`MERGE_TRIALS`] layers are built. The
/// first layer stays when `rule` keeps it. Returns the layers and how many pairs merged.
fn merge_pairs(
    planner: &Planner,
    mut layers: Vec<Built>,
    cusp: Real,
    rule: SplitRule,
    build: &(dyn Fn(PlannedLayer, LayerDiagnostics) -> Built + Sync),
    cancelled: &dyn Fn() -> bool,
) -> (Vec<Built>, usize) {
    let opts = planner.options();
    let containment = opts.containment;
    let predicted = |b: &Built, thickness: Real| {
        let t = b.planned.thickness();
        b.measured
            .filter(well_measured)
            .filter(|_| t > 0.0)
            .map(|m| m.cusp * (thickness / t).powi(2))
    };
    let mut i = usize::from(rule == SplitRule::AllButFirst);
    let (mut built, mut merged) = (0, 0);
    while i + 1 < layers.len() && built < MERGE_TRIALS && !cancelled() {
        let (a, b) = (&layers[i], &layers[i + 1]);
        let thickness = b.planned.top - a.planned.bottom;
        let admissible = measured_within(a, cusp, containment)
            && measured_within(b, cusp, containment)
            && thickness <= opts.layer_max * (1.0 + 1e-9)
            && predicted(a, thickness)
                .zip(predicted(b, thickness))
                .is_some_and(|(pa, pb)| pa.min(pb) <= (1.0 - SLACK) * cusp);
        if !admissible {
            i += 1;
            continue;
        }
        let (planned, diag) = planner.layer(a.planned.bottom, b.planned.top);
        let union = build(planned, diag);
        built += 1;
        let open = open_contours(layers.get(i..i + 2).unwrap_or_default());
        if measured_within(&union, cusp, containment)
            && open_contours(std::slice::from_ref(&union)) <= open
        {
            layers.splice(i..i + 2, [union]);
            merged += 1;
        } else {
            i += 1;
        }
    }
    (layers, merged)
}

/// A layer whose measured cusp is below `(1 − SLACK) δ`, where the planner's model put it
/// at the bound, has room to grow.
const SLACK: Real = 0.05;

/// Most layers built and measured to find one layer of a measured stack (the bottle of
/// docs/plans.md: 5 trials and a stop at 1 % of the aim gave 47 / 83 / 89 layers in its
/// three containments; 8 and 0.3 %, 46 / 80 / 83; 12 and 0.1 % no fewer).
const TRIALS: usize = 8;

/// Below this share of the aim, a trial layer whose measured cusp grew less than linearly
/// with its thickness doubles it for the next trial ([`stack_measured`]).
const NO_LAW: Real = 0.8;

/// A trial layer within the bound whose measured cusp is this close to the aim (as a
/// share of it) ends the search: no thicker layer is worth a trial.
const TIGHT: Real = 0.997;

/// Trial layers the restack may build beyond one per layer of the plan (its whole cost is
/// then at most about twice the trace and measure stages). The exact shapes of
/// docs/plans.md stay within it with their gains (the most: the cup at mid-height, 45 trial
/// layers of the 54 its 38 layers allow), while on noisy data, where the measurement finds
/// the noise, the stacks can build 4 per layer and save none (the seed's noisy can: 109
/// for 24, even with a stack giving up once it falls behind).
const TRIAL_ALLOWANCE: usize = 16;

/// The trial layers the restack has built, against its budget (shared by its runs).
struct Trials {
    spent: std::cell::Cell<usize>,
    budget: usize,
    /// The old layers the stack being built has passed (wholly below its top).
    reached: std::cell::Cell<usize>,
}

impl Trials {
    fn new(budget: usize) -> Self {
        Self {
            spent: std::cell::Cell::new(0),
            budget,
            reached: std::cell::Cell::new(0),
        }
    }

    /// One more layer built.
    fn spend(&self) {
        self.spent.set(self.spent.get() + 1);
    }

    fn spent(&self) -> usize {
        self.spent.get()
    }

    /// No trial left: no further run is started.
    fn exhausted(&self) -> bool {
        self.spent() >= self.budget
    }

    /// More built than the budget: the stack building gives up.
    fn overspent(&self) -> bool {
        self.spent() > self.budget
    }
}

/// The least share of a layer a run's slack must be expected to save (by the square-root
/// law of [`worth_restacking`], which underestimates it where the measured cusp hardly
/// grows with the thickness) for the run to be restacked: below it, the layers built to
/// find the new stack cost more than the layers it may save (on the bunny, runs of a few
/// layers at 0.94 δ expect under a fifth of a layer, and save none).
const WORTH: Real = 0.25;

/// A run's stack takes in the runs that start within this many layers of its end.
const RUN_GAP: usize = 3;

/// Most layers built and measured past the run before the stack meets the old one.
const PAST_TRIALS: usize = 16;

/// Whether the layer's measured cusp is over the bound.
pub(crate) fn is_over(b: &Built, cusp: Real) -> bool {
    b.measured
        .is_some_and(|m| m.cusp > cusp * (1.0 + MEASURE_TOLERANCE))
}

/// Whether all but one wall point in a hundred at least were measured.
fn well_measured(m: &MeasuredDeviation) -> bool {
    m.points > 0 && m.unmeasured * 100 <= m.points
}

/// Whether the layer is well measured, within the bound, and on the side `containment`
/// asks (to [`MEASURE_TOLERANCE`] of the bound).
fn measured_within(b: &Built, cusp: Real, containment: Containment) -> bool {
    b.measured.is_some_and(|m| {
        well_measured(&m)
            && m.cusp <= cusp * (1.0 + MEASURE_TOLERANCE)
            && m.wrong_side(containment) <= MEASURE_TOLERANCE * cusp
    })
}

/// What a run of layers will cost once built: its layers, and one more for each over the
/// bound (it will be split).
fn cost(layers: &[Built], cusp: Real) -> usize {
    layers.len() + layers.iter().filter(|b| is_over(b, cusp)).count()
}

/// The top of the old stack where it has cost `n` layers ([`cost`]: each over the bound
/// counted twice): of `old[j − 1]` for the largest `j` with `cost(old[..j]) ≤ n`; `None`
/// for `n = 0`.
fn top_at_cost(old: &[Built], n: usize, cusp: Real) -> Option<Real> {
    let mut spent = 0;
    let mut top = None;
    for b in old {
        spent += if is_over(b, cusp) { 2 } else { 1 };
        if spent > n {
            break;
        }
        top = Some(b.planned.top);
    }
    top
}

/// Which layers are worth stacking again by measuring: those where the planner's model
/// was wrong — it put the layer near the bound (at least half of it) and
/// the measurement finds it under `(1 − SLACK) δ` (and thinner than `layer_max`), or the
/// measurement finds it over δ (and thicker than `layer_min`); the last layer only when
/// over. The first layer stays when `rule` keeps it.
fn off_layers(layers: &[Built], opts: &PlanOptions, cusp: Real, rule: SplitRule) -> Vec<bool> {
    marked_layers(layers, opts, cusp, rule, SLACK, 0.5)
}

/// The second pass ([`measure_and_split`]) stacks again the runs of layers measured under
/// `(1 − STRETCH_SLACK) δ`, whatever the model put them at.
const STRETCH_SLACK: Real = 0.03;

/// The second pass builds at most one trial layer per this many layers of the stack …
const STRETCH_SHARE: usize = 10;

/// … and this many more.
const STRETCH_ALLOWANCE: usize = 4;

/// Which layers the second pass stacks again: those measured (well) under
/// `(1 − STRETCH_SLACK) δ` and thinner than `layer_max`, but the last, or over the bound and
/// thicker than `layer_min`; the first layer stays when `rule` keeps it. Unlike
/// [`off_layers`], whatever the planner's model put them at: the slivers a stack leaves
/// where it meets the old layers, and the halves of a split, are thin in the model too.
fn slack_layers(layers: &[Built], opts: &PlanOptions, cusp: Real, rule: SplitRule) -> Vec<bool> {
    marked_layers(layers, opts, cusp, rule, STRETCH_SLACK, 0.0)
}

/// The layers [`off_layers`] and [`slack_layers`] mark: well measured under
/// `(1 − slack) δ` where the planner's model put them at `model_share × δ` at least (and
/// thinner than `layer_max`, but the last one: what is left below the top, its slack no
/// one's to take), or over the bound and thicker than `layer_min`; never the first when
/// `rule` keeps it.
fn marked_layers(
    layers: &[Built],
    opts: &PlanOptions,
    cusp: Real,
    rule: SplitRule,
    slack: Real,
    model_share: Real,
) -> Vec<bool> {
    let marked = |i: usize, b: &Built| {
        if rule == SplitRule::AllButFirst && i == 0 {
            return false;
        }
        let Some(m) = b.measured.filter(well_measured) else {
            return false;
        };
        let thickness = b.planned.thickness();
        let under = m.cusp < (1.0 - slack) * cusp
            && b.diagnostics.cusp() >= model_share * cusp
            && thickness < opts.layer_max * (1.0 - 1e-9)
            && i + 1 < layers.len();
        under || (is_over(b, cusp) && thickness > opts.layer_min * (1.0 + 1e-9))
    };
    layers
        .iter()
        .enumerate()
        .map(|(i, b)| marked(i, b))
        .collect()
}

/// Whether the second pass stacks the run `run` again: where [`worth_restacking`] says so,
/// or where the run holds a sliver — a layer under half of δ and thinner than half of each
/// neighbour — whose whole thickness its neighbours' slack may take (the square-root law
/// gives a sliver at a fifth of δ barely its own thickness: the two tori of docs/plans.md
/// under excess, a layer of 0.2 δ and 0.19 of its neighbours between layers at 0.96 δ).
fn worth_stretching(
    layers: &[Built],
    run: &std::ops::Range<usize>,
    opts: &PlanOptions,
    cusp: Real,
) -> bool {
    let thickness = |i: usize| layers.get(i).map(|b| b.planned.thickness());
    let sliver = run.clone().any(|i| {
        let Some(b) = layers.get(i) else {
            return false;
        };
        let t = b.planned.thickness();
        let below = i.checked_sub(1).and_then(thickness);
        let above = thickness(i + 1);
        b.measured.is_some_and(|m| m.cusp < 0.5 * cusp)
            && below.is_some_and(|d| t < 0.5 * d)
            && above.is_some_and(|d| t < 0.5 * d)
    });
    sliver || worth_restacking(layers, run, opts, cusp)
}

/// Most layers on each side of a sliver that [`stretch_slivers`] spreads it over.
const STRETCH_REACH: usize = 3;

/// The measured cusp, as a share of δ, that [`stretch_slivers`] aims its layers at.
const STRETCH_AIM: Real = 0.997;

/// Whether layer `i` is a sliver worth spreading over its neighbours: well measured under
/// `(1 − 2 SLACK) δ` and thinner than half of a neighbour.
fn is_sliver(layers: &[Built], i: usize, cusp: Real) -> bool {
    let Some(b) = layers.get(i) else {
        return false;
    };
    let t = b.planned.thickness();
    let thicker = |j: Option<usize>| {
        j.and_then(|j| layers.get(j))
            .is_some_and(|n| t < 0.5 * n.planned.thickness())
    };
    b.measured
        .is_some_and(|m| well_measured(&m) && m.cusp < (1.0 - 2.0 * SLACK) * cusp)
        && (thicker(i.checked_sub(1)) || thicker(Some(i + 1)))
}

/// The heights of `window` without its layer `sliver`: one layer fewer over the same span,
/// each as thick as the prediction allows — the measured cusp of the old layer it takes
/// the place of, scaled by the planner's model from that layer to the new one (by the square
/// of the thickness ratio where the model has no cusp), within `aim` — the last one ending
/// at the window's top. `None` where the prediction puts the last one over `aim`.
fn predicted_stack(
    planner: &Planner,
    window: &[Built],
    sliver: usize,
    aim: Real,
) -> Option<Vec<(Real, Real)>> {
    let opts = planner.options();
    let lo = window.first()?.planned.bottom;
    let hi = window.last()?.planned.top;
    let others: Vec<&Built> = window
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != sliver)
        .map(|(_, b)| b)
        .collect();
    let predicted = |old: &Built, bottom: Real, top: Real| {
        let measured = old.measured.map_or(Real::INFINITY, |m| m.cusp);
        let model_old = old.diagnostics.cusp();
        let (_, diag) = planner.layer(bottom, top);
        let model_new = diag.cusp();
        let ratio = if model_old > 0.0 && model_new > 0.0 {
            model_new / model_old
        } else {
            ((top - bottom) / old.planned.thickness()).powi(2)
        };
        measured * ratio
    };
    let mut out = Vec::with_capacity(others.len());
    let mut bottom = lo;
    for (i, old) in others.iter().enumerate() {
        if i + 1 == others.len() {
            if hi - bottom > opts.layer_max * (1.0 + 1e-9) || predicted(old, bottom, hi) > aim {
                return None;
            }
            out.push((bottom, hi));
            break;
        }
        // The thickest top within the aim, bisected on the prediction.
        let (mut within, mut over) = (
            (bottom + opts.layer_min).min(hi),
            (bottom + opts.layer_max).min(hi),
        );
        if predicted(old, bottom, over) <= aim {
            within = over;
        } else {
            if predicted(old, bottom, within) > aim {
                return None;
            }
            for _ in 0..24 {
                let mid = 0.5 * (within + over);
                if predicted(old, bottom, mid) <= aim {
                    within = mid;
                } else {
                    over = mid;
                }
            }
        }
        if !(within > bottom) || within >= hi {
            return None;
        }
        out.push((bottom, within));
        bottom = within;
    }
    Some(out)
}

/// Slivers spread over their neighbours: a thin layer with room under the bound
/// ([`is_sliver`]: where a stack met the old layers just above its last top, or the
/// planner's remainder below a feature) is taken out, and the window of up to
/// [`STRETCH_REACH`] layers on each side of it built again as one layer fewer
/// ([`predicted_stack`]), kept where every new layer is measured within the bound (and on
/// the side asked) with no more open contours; else the next wider window. At most
/// `budget` layers are built. The first layer stays when `rule` keeps it; a uniform plan
/// is left as it is. Returns the layers and how many slivers were taken out.
fn stretch_slivers(
    planner: &Planner,
    mut layers: Vec<Built>,
    cusp: Real,
    rule: SplitRule,
    budget: usize,
    build: &(dyn Fn(PlannedLayer, LayerDiagnostics) -> Built + Sync),
    cancelled: &dyn Fn() -> bool,
) -> (Vec<Built>, usize) {
    let containment = planner.options().containment;
    // Uniform layers stay uniform (their last one is what is left below the top).
    if planner.options().uniform.is_some() {
        return (layers, 0);
    }
    let first = usize::from(rule == SplitRule::AllButFirst);
    let (mut spent, mut stretched) = (0, 0);
    let mut s = first;
    while s < layers.len() && spent < budget && !cancelled() {
        if !is_sliver(&layers, s, cusp) {
            s += 1;
            continue;
        }
        let mut replaced = None;
        for reach in 1..=STRETCH_REACH {
            let lo = s.saturating_sub(reach).max(first);
            let hi = (s + reach).min(layers.len() - 1);
            let Some(window) = layers.get(lo..=hi) else {
                break;
            };
            if window.len() < 2
                || !window
                    .iter()
                    .enumerate()
                    .all(|(j, b)| j + lo == s || measured_within(b, cusp, containment))
            {
                continue;
            }
            let Some(heights) = predicted_stack(planner, window, s - lo, STRETCH_AIM * cusp) else {
                continue;
            };
            if spent + heights.len() > budget {
                break;
            }
            spent += heights.len();
            let built: Vec<Built> = heights
                .into_par_iter()
                .with_max_len(1) // one task per layer
                .map(|(bottom, top)| {
                    let (planned, diag) = planner.layer(bottom, top);
                    build(planned, diag)
                })
                .collect();
            if built.iter().all(|b| measured_within(b, cusp, containment))
                && open_contours(&built) <= open_contours(window)
            {
                replaced = Some((lo..=hi, built));
                break;
            }
        }
        match replaced {
            Some((range, built)) => {
                s = range.start() + built.len();
                layers.splice(range, built);
                stretched += 1;
            }
            None => s += 1,
        }
    }
    (layers, stretched)
}

/// Open contours over `layers`.
fn open_contours(layers: &[Built]) -> usize {
    layers
        .iter()
        .map(|b| b.contours.iter().filter(|c| !c.closed).count())
        .sum()
}

/// Whether the run `run` of the old layers (not restacked yet: old indices) has slack
/// enough to save a layer: the thickness its layers would gain at the bound, each by the
/// factor `(δ/cusp)^½` its measured cusp asks (a curved wall's law; up to `layer_max`),
/// is at least [`WORTH`] of the thickness of the layer above it. A layer over the bound
/// (measured `m > δ`) would be split into two; layers of its thickness times `(δ/m)^½`
/// take it in `(m/δ)^½` of them, so it gives the difference as thickness,
/// `t (2 (δ/m)^½ − 1)` (none from `m ≥ 4δ`; the two tori of docs/plans.md under excess:
/// 23 layers split in the band of their creases, restacked in 16 fewer).
fn worth_restacking(
    layers: &[Built],
    run: &std::ops::Range<usize>,
    opts: &PlanOptions,
    cusp: Real,
) -> bool {
    let Some(run_layers) = layers.get(run.clone()) else {
        return false;
    };
    let gain: Real = run_layers
        .iter()
        .filter_map(|b| {
            let m = b.measured?.cusp;
            let t = b.planned.thickness();
            if is_over(b, cusp) {
                // Split, it will be two layers; stacked again, layers of t (δ/m)^½ take
                // its thickness in (m/δ)^½ of them: the difference, as thickness.
                return Some((t * (2.0 * (cusp / m).sqrt() - 1.0)).max(0.0));
            }
            let grown = if m > 0.0 {
                t * (cusp / m).sqrt()
            } else {
                opts.layer_max
            };
            Some(grown.min(opts.layer_max) - t)
        })
        .sum();
    let next = layers
        .get(run.end)
        .map_or(opts.layer_max, |b| b.planned.thickness());
    gain >= WORTH * next
}

/// The runs of consecutive `true` in `off`, ascending.
fn runs_of(off: &[bool]) -> Vec<std::ops::Range<usize>> {
    let mut runs: Vec<std::ops::Range<usize>> = Vec::new();
    for (i, _) in off.iter().enumerate().filter(|(_, o)| **o) {
        match runs.last_mut() {
            Some(last) if last.end == i => last.end = i + 1,
            _ => runs.push(i..i + 1),
        }
    }
    runs
}

/// The run `old[..run]` stacked again by measuring, and the layers above it as far as
/// needed to meet the old stack again: from each bottom, the thickest layer whose cusp
/// measured on the surface is within the bound, found in at most [`TRIALS`] layers built
/// and measured (`build`): the first where the planner's model puts it, the next where a
/// power law through the last measurements (cusp ∝ thicknessᵖ, p in [1, 3], 2 from one)
/// puts the aim (1 % under δ; to [`TIGHT`] of it), kept inside the bracket of the thickest
/// layer within the bound and the thinnest over it (bisected otherwise); before any trial
/// is over the bound, the ceiling (`layer_max`, or the top) where the law puts the aim
/// beyond it, and twice the thickness where the measured cusp, under [`NO_LAW`] of the
/// aim, grew less than linearly. A layer none of whose trials is within the bound is built
/// where the model put it if only its containment failed (a thinner one would not mend
/// that, `plan` module docs), else at `layer_min`.
///
/// Once past the run, a layer that can reach one of the old tops ends there, and the
/// stack with it, when that saves layers (against the old layers' [`cost`]) — but not on a
/// top below a layer `off` marks (the model got it wrong too: its slack is still to be
/// taken). The stack gives up where it is no higher than the old one at the same cost
/// ([`top_at_cost`]: it cannot save any) or after
/// [`PAST_TRIALS`] layers built past the run, or when it is more than a layer behind the
/// old stack's cost at its height, holds more open contours than the old layers of the run,
/// or the restack has built more trial layers than `trials` allows — then, if it is ahead
/// of the old stack, it ends on the top of the old layer its top is in, or the next where
/// less than `layer_min` of it is left (one more layer, when that still saves one; over
/// the bound, to be split, when that still saves one with it split). It records in
/// `trials` how many old layers it has passed.
/// Returns the new layers and how many old ones they replace; `None` when it gave up (or
/// the plan is uniform).
fn stack_measured(
    planner: &Planner,
    old: &[Built],
    off: &[bool],
    run: usize,
    cusp: Real,
    trials: &Trials,
    build: &(dyn Fn(PlannedLayer, LayerDiagnostics) -> Built + Sync),
) -> Option<(Vec<Built>, usize)> {
    let opts = planner.options();
    let containment = opts.containment;
    let within_bound = |b: &Built| measured_within(b, cusp, containment);
    let lo = old.first()?.planned.bottom;
    let hi = old.last()?.planned.top;
    let run_top = old.get(run.checked_sub(1)?)?.planned.top;
    // Height comparisons allow for rounding, absolutely (heights may be of either sign).
    let eps = 1e-12 * (hi - lo).abs().max(Real::MIN_POSITIVE);
    let aim = (1.0 - PLAN_MARGIN) * cusp;
    let trial = |bottom: Real, top: Real| {
        let (planned, diag) = planner.layer(bottom, top);
        trials.spend();
        build(planned, diag)
    };
    // Trials made once past the run, when the stack passed it.
    let mut past: Option<usize> = None;
    let mut out = Vec::new();
    let mut bottom = lo;
    while bottom < hi - eps {
        let floor = (bottom + opts.layer_min).min(hi);
        let ceiling = (bottom + opts.layer_max).min(hi);
        let (guess, _) = planner.next_layer(bottom, hi)?;
        let mut top = guess.top.clamp(floor, ceiling);
        let mut within: Option<Built> = None; // the thickest within the bound so far
        let mut over = Real::INFINITY; // the thinnest top over it so far
        let mut last: Option<(Real, Real)> = None; // (thickness, cusp) of the last trial
        let mut first: Option<Built> = None; // the model's layer, if only its containment failed
        for k in 0..TRIALS {
            let built = trial(bottom, top);
            let measured = built.measured.map_or(Real::NAN, |m| m.cusp);
            let thickness = top - bottom;
            let this_within = within_bound(&built);
            if k == 0 && !this_within && !is_over(&built, cusp) {
                first = Some(built.clone());
            }
            if this_within {
                // At the aim already: no thicker layer is worth a trial.
                let tight = measured >= TIGHT * aim;
                if within.as_ref().is_none_or(|w| w.planned.top < top) {
                    within = Some(built);
                }
                if tight {
                    break;
                }
            } else {
                over = over.min(top);
            }
            let low = within.as_ref().map_or(bottom, |w| w.planned.top);
            let high = over.min(ceiling);
            if low >= ceiling
                || (within.is_none() && over <= floor)
                || high - low <= 0.005 * (high - bottom)
            {
                break;
            }
            // The power law through the last two trials (its exponent before clamping).
            let fitted = match last {
                Some((t0, m0))
                    if m0 > 0.0 && measured > 0.0 && (thickness / t0 - 1.0).abs() > 1e-3 =>
                {
                    Some((measured / m0).ln() / (thickness / t0).ln())
                }
                _ => None,
            };
            let power = fitted.map_or(2.0, |p| p.clamp(1.0, 3.0));
            let predicted = if measured > 0.0 && measured.is_finite() {
                bottom + thickness * (aim / measured).powf(1.0 / power)
            } else {
                high
            };
            last = Some((thickness, measured));
            // With no trial over the bound yet: where the law puts the aim at or beyond the
            // ceiling, the ceiling is tried (bisecting towards it spent the trials creeping
            // up: the bottle's neck under deficient, 8 trials at a third of δ approaching
            // `layer_max` by halves). Where this trial is within the bound, under
            // `NO_LAW × aim`, and its measured cusp grew less than linearly from the last
            // one's (a wall whose deviation is set by a feature the layer holds whatever its
            // thickness, not by its curvature), the law's steps, a third at a time, would
            // not reach the aim in the trials left: the thickness is doubled (the bottle's
            // top under deficient: 82 → 81 layers). Near the aim the measurement's noise
            // makes such growth common on scans, and doubling there cost layers (the
            // bunny under deficient 225 → 227, the merged range scans 86 → 88).
            let no_law = fitted.is_some_and(|p| p < 1.0) && this_within && measured < NO_LAW * aim;
            let next = if over.is_infinite() && predicted >= high {
                ceiling
            } else if over.is_infinite() && no_law {
                (bottom + 2.0 * thickness).max(predicted).min(ceiling)
            } else if predicted > low && predicted < high {
                predicted
            } else {
                0.5 * (low.max(floor) + high)
            };
            top = next.clamp(floor, ceiling);
        }
        let layer = match (within, first) {
            (Some(w), _) => w,
            (None, Some(f)) => f,
            (None, None) => trial(bottom, floor),
        };
        let top = layer.planned.top;
        // Past the run: end on an old top, if that saves a layer (else go on: the old stack
        // is ahead there): the first above this layer's top if it is still under the
        // thinnest top found over the bound, else the highest below it. Not onto a layer
        // the model got wrong: its slack is still to be taken.
        if top >= run_top - eps {
            let up = old.iter().position(|b| b.planned.top > top);
            // (Not closer to the bottom than `layer_min`: a layer to a top just above it is
            // a sliver no machine builds, and it was how stacks "saved" layers: the bunny
            // under excess had three of 0.2–0.5 `layer_min`.)
            let down = old
                .iter()
                .rposition(|b| b.planned.top <= top && b.planned.top >= floor - eps);
            let ends = |k: &usize| {
                old.get(*k).is_some_and(|b| b.planned.top >= run_top)
                    && !off.get(k + 1).copied().unwrap_or(false)
                    && out.len() + 1 < cost(old.get(..=*k).unwrap_or(old), cusp)
            };
            let up = up.filter(|k| {
                old.get(*k)
                    .is_some_and(|b| b.planned.top < over.min(ceiling + eps))
            });
            for k in [up, down].into_iter().flatten().filter(ends) {
                let end = old.get(k)?.planned.top;
                if end == top {
                    out.push(layer);
                    return Some((out, k + 1));
                }
                let snapped = trial(bottom, end);
                if within_bound(&snapped) {
                    out.push(snapped);
                    return Some((out, k + 1));
                }
            }
        }
        let layer = no_sliver_below(layer, (bottom, hi), opts, &trial, &within_bound);
        if !(layer.planned.top > bottom) {
            return None;
        }
        bottom = layer.planned.top;
        out.push(layer);
        // More open contours than the old layers of the run, or those it overlaps and the
        // next RUN_GAP, have: the new heights find the data's gaps, and the stack will be
        // refused — give up now rather than build the rest (the merged range scans: three
        // of four stacks refused so, 374 layers built for them, 2.8× the run's time).
        let overlapped = old
            .iter()
            .position(|b| b.planned.bottom >= bottom - eps)
            .unwrap_or(old.len());
        trials.reached.set(overlapped);
        let reach = (overlapped + RUN_GAP).max(run).min(old.len());
        if open_contours(&out) > open_contours(old.get(..reach).unwrap_or(old)) {
            return None;
        }
        // More than a layer behind what the old stack costs up to here (its layers that
        // start below this height, each over the bound counted twice): the measured cusp
        // does not let the layers grow as the model's slack promised (noisy data, where
        // the measurement finds the noise), and the stack cannot win — give up (the seed's
        // noisy can: 61 layers built up to where the old stack had 23, 667 trial layers,
        // 30× the run's time).
        if out.len() > cost(old.get(..overlapped).unwrap_or(old), cusp) + 1 {
            return None;
        }
        // The restack's budget is spent: keep what the stack has gained so far where it is
        // ahead of the old one (by cost: each old layer over the bound counts twice),
        // ending it on the top of the old layer its top is in (one more layer, thinner than
        // that old one; or, where less than `layer_min` of it is left, on the next old
        // top) when that saves a layer; else give up (the merged range scans: a stack three
        // layers ahead after 20 was given up). The old layers that start below this height
        // are `old[..overlapped]`; the last of them ends here or holds this height. A
        // closing layer over the bound, on the side asked, will be split: it is kept when
        // the stack still saves a layer with it split (the two tori under excess: 33
        // layers for 28 old ones that, split, would cost 47).
        if trials.overspent() {
            let last = old.get(overlapped.checked_sub(1)?)?.planned;
            if last.top <= bottom + eps {
                let old_cost = cost(old.get(..overlapped)?, cusp);
                return (out.len() < old_cost).then_some((out, overlapped));
            }
            let ends = if last.top - bottom < opts.layer_min {
                overlapped + 1
            } else {
                overlapped
            };
            let end = old.get(ends - 1)?.planned.top;
            let old_cost = cost(old.get(..ends)?, cusp);
            if out.len() + 1 >= old_cost {
                return None;
            }
            let closing = trial(bottom, end);
            let split_later = is_over(&closing, cusp)
                && closing.measured.is_some_and(|m| {
                    well_measured(&m) && m.wrong_side(containment) <= MEASURE_TOLERANCE * cusp
                })
                && out.len() + 2 < old_cost;
            if !(within_bound(&closing) || split_later) {
                return None;
            }
            out.push(closing);
            return Some((out, ends));
        }
        // Past the run, a stack no higher than the old one at the same cost can save
        // none, and one that has not met the old one in PAST_TRIALS is not worth more:
        // give up.
        if bottom >= run_top {
            let since = *past.get_or_insert(trials.spent());
            if trials.spent() - since > PAST_TRIALS {
                return None;
            }
        }
        if bottom >= run_top
            && top_at_cost(old, out.len(), cusp).is_some_and(|top| bottom <= top + eps)
        {
            return None;
        }
    }
    // Reached the top of `old`.
    Some((out, old.len()))
}

/// Fills the measured figures of `stats` from the final layers: the overall deviation,
/// the layers over the cusp bound, on the forbidden side, with open contours.
pub(crate) fn summarise(stats: &mut SliceStats, layers: &[Layer], plan: &PlanOptions) {
    let cusp = plan.cusp;
    let mut overall: Option<MeasuredDeviation> = None;
    for layer in layers {
        if layer.contours.iter().any(|c| !c.closed) {
            stats.open_layers += 1;
        }
        let Some(m) = layer.measured else {
            continue;
        };
        overall = Some(overall.map_or(m, |o| o.max(m)));
        if m.cusp > cusp * (1.0 + MEASURE_TOLERANCE) {
            stats.cusp_violations += 1;
        }
        let wrong = m.wrong_side(plan.containment);
        if wrong > MEASURE_TOLERANCE * cusp {
            stats.containment_violations += 1;
            stats.max_wrong_side = stats.max_wrong_side.max(wrong);
        }
    }
    stats.measured = overall;
}

#[cfg(test)]
#[path = "verify_tests.rs"]
mod verify_tests;
