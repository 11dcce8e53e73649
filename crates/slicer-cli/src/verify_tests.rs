//! The measured restack on a planner whose model is wrong by a known factor: the
//! measurement is faked as the model's cusp times that factor, so the thickest layers the
//! measurement admits are known.

use mls_core::Vec3;

use super::*;
use crate::model::{Containment, Contour};
use crate::plan::{LayerDiagnostics, PlanOptions, PlannedLayer, Planner, SurfaceSample};

const CUSP: Real = 0.01;

/// A unit sphere's meridian, sampled uniformly in latitude: z = sin φ, κ = −1; layers up
/// to 0.3.
fn sphere_planner() -> Planner {
    sphere_planner_up_to(0.3)
}

/// The unit sphere's planner (its meridian sampled uniformly in latitude: z = sin φ,
/// κ = −1) with layers up to `layer_max` thick.
fn sphere_planner_up_to(layer_max: Real) -> Planner {
    sphere_planner_limits(0.001, layer_max)
}

/// The unit sphere's planner with layers from `layer_min` to `layer_max` thick.
fn sphere_planner_limits(layer_min: Real, layer_max: Real) -> Planner {
    let n = 2000;
    let samples: Vec<SurfaceSample> = (0..n)
        .map(|i| {
            let phi = -std::f64::consts::FRAC_PI_2
                + std::f64::consts::PI * (f64::from(i) + 0.5) / f64::from(n);
            let azimuth = f64::from(i) * 2.399_963;
            SurfaceSample {
                height: phi.sin(),
                normal: Vec3::new(
                    phi.cos() * azimuth.cos(),
                    phi.cos() * azimuth.sin(),
                    phi.sin(),
                ),
                vertical_curvature: -1.0,
            }
        })
        .collect();
    let opts = PlanOptions::default()
        .with_cusp(CUSP * (1.0 - PLAN_MARGIN))
        .with_containment(Containment::Mid)
        .with_layer_limits(layer_min, layer_max);
    Planner::new(&samples, Vec3::Z, (-1.0, 1.0), &opts).expect("valid sphere samples")
}

/// A layer "measured" as its model's cusp times `factor`.
fn fake(planned: PlannedLayer, diag: LayerDiagnostics, factor: Real) -> Built {
    measured_at(planned, diag, diag.cusp() * factor)
}

/// A layer "measured" at `cusp`, in excess.
fn measured_at(planned: PlannedLayer, diag: LayerDiagnostics, cusp: Real) -> Built {
    let mut b = Built::new(planned, diag, Vec::new(), 0.0);
    b.measured = Some(MeasuredDeviation {
        cusp,
        excess: cusp,
        deficit: 0.0,
        points: 100,
        unmeasured: 0,
        ..MeasuredDeviation::default()
    });
    b
}

fn plan_with(planner: &Planner, factor: &(dyn Fn(Real, Real) -> Real + Sync)) -> Vec<Built> {
    let plan = planner.plan().expect("the sphere plans");
    plan.layers
        .iter()
        .zip(&plan.diagnostics)
        .map(|(p, d)| fake(*p, *d, factor(p.bottom, p.top)))
        .collect()
}

/// The sphere's plan with its layers measured at `factor(bottom, top)` × their model's
/// cusp, which layers the restack marks, and their first run.
struct FirstRun {
    planner: Planner,
    old: Vec<Built>,
    off: Vec<bool>,
    run: std::ops::Range<usize>,
}

impl FirstRun {
    fn new(factor: &(dyn Fn(Real, Real) -> Real + Sync)) -> Self {
        let planner = sphere_planner();
        let old = plan_with(&planner, factor);
        let off = off_layers(&old, planner.options(), CUSP, SplitRule::Any);
        let run = runs_of(&off).into_iter().next().expect("a run");
        Self {
            planner,
            old,
            off,
            run,
        }
    }

    /// The old layers from the run's start.
    fn rest(&self) -> &[Built] {
        &self.old[self.run.start..]
    }

    /// The run stacked again by [`stack_measured`], its layers built by `build`.
    fn stack(
        &self,
        max_trials: usize,
        build: &(dyn Fn(PlannedLayer, LayerDiagnostics) -> Built + Sync),
    ) -> Option<(Vec<Built>, usize)> {
        stack_measured(
            &self.planner,
            self.rest(),
            &self.off[self.run.start..],
            self.run.len(),
            CUSP,
            &Trials::new(max_trials),
            build,
        )
    }
}

#[test]
fn a_pessimistic_model_is_restacked_to_layers_at_the_bound() {
    // The model overstates every cusp twice.
    let case = FirstRun::new(&|_, _| 0.5);
    let off = &case.off;
    assert!(
        off.iter().filter(|o| **o).count() > case.old.len() / 2,
        "{off:?}"
    );
    let rest = case.rest();
    let (new, replaces) = case
        .stack(usize::MAX, &|p, d| fake(p, d, 0.5))
        .expect("a stack");
    assert!(replaces <= rest.len());
    assert!(new.len() < replaces, "{} new for {replaces} old", new.len());
    for (i, b) in new.iter().enumerate() {
        let m = b.measured.expect("measured").cusp;
        assert!(m <= CUSP * (1.0 + MEASURE_TOLERANCE), "layer {i}: {m}");
        // Tight, but for the last two (what is left below the top) and those at layer_max.
        let at_max = b.planned.thickness() >= 0.3 * (1.0 - 1e-9);
        if i + 2 < new.len() && !at_max {
            assert!(
                m >= 0.95 * CUSP,
                "layer {i} at {:.4}: {m}",
                b.planned.bottom
            );
        }
    }
    for w in new.windows(2) {
        assert_eq!(w[0].planned.top, w[1].planned.bottom);
    }
    assert_eq!(
        new.first().map(|b| b.planned.bottom),
        Some(rest[0].planned.bottom)
    );
    assert_eq!(
        new.last().map(|b| b.planned.top),
        Some(rest[replaces - 1].planned.top)
    );
}

#[test]
fn layers_over_the_bound_are_restacked_thinner_rather_than_split() {
    // The model understates every cusp by a third.
    let case = FirstRun::new(&|_, _| 1.5);
    assert!(
        case.old
            .iter()
            .all(|b| is_over(b, CUSP) || b.planned.thickness() >= 0.3 - 1e-9)
    );
    let rest = case.rest();
    let (new, replaces) = case
        .stack(usize::MAX, &|p, d| fake(p, d, 1.5))
        .expect("a stack");
    assert!(new.iter().all(|b| !is_over(b, CUSP)));
    // Splitting would have cost two layers for each over the bound.
    assert!(cost(&new, CUSP) < cost(&rest[..replaces], CUSP));
}

#[test]
fn a_restacked_run_ends_on_an_old_top_and_leaves_the_rest() {
    // The model is right but for one band of heights, where it overstates twice: above
    // the origin and below it (heights of either sign).
    for (lo, hi) in [(0.2, 0.5), (-0.5, -0.2)] {
        let factor = move |b: Real, t: Real| if b >= lo && t <= hi { 0.5 } else { 1.0 };
        let case = FirstRun::new(&factor);
        let runs = runs_of(&case.off);
        assert_eq!(runs.len(), 1, "{runs:?}");
        let (old, run) = (&case.old, &case.run);
        assert!(old[run.start].planned.bottom >= lo && old[run.end - 1].planned.top <= hi);
        let rest = case.rest();
        let build = |p: PlannedLayer, d| fake(p, d, factor(p.bottom, p.top));
        let (new, replaces) = case.stack(usize::MAX, &build).expect("a stack");
        assert!(replaces < rest.len(), "the stack went to the top");
        assert!(
            new.len() < replaces,
            "{lo}..{hi}: {} for {replaces}",
            new.len()
        );
        assert_eq!(
            new.last().map(|b| b.planned.top),
            Some(rest[replaces - 1].planned.top),
            "it ends on an old top"
        );
        assert!(new.iter().all(|b| !is_over(b, CUSP)));
    }
}

#[test]
fn an_accurate_model_leaves_nothing_to_restack() {
    let planner = sphere_planner();
    let old = plan_with(&planner, &|_, _| 1.0);
    let off = off_layers(&old, planner.options(), CUSP, SplitRule::Any);
    assert!(runs_of(&off).is_empty(), "{off:?}");
}

#[test]
fn the_first_layer_stays_when_its_height_was_asked_for() {
    let planner = sphere_planner();
    let old = plan_with(&planner, &|_, _| 0.5);
    let any = off_layers(&old, planner.options(), CUSP, SplitRule::Any);
    let kept = off_layers(&old, planner.options(), CUSP, SplitRule::AllButFirst);
    assert!(any[0] && !kept[0]);
    assert_eq!(any[1..], kept[1..]);
}

#[test]
fn runs_are_the_consecutive_marked_layers() {
    assert_eq!(
        runs_of(&[false, true, true, false, true, false, false, true]),
        vec![1..3, 4..5, 7..8]
    );
    assert!(runs_of(&[false, false]).is_empty());
}

#[test]
fn a_stack_that_finds_more_open_contours_gives_up_early() {
    // The model overstates the cusp twice, so the run is worth restacking; but every new
    // layer meets a gap of the data (an open contour) where the old layers have none: the
    // stack would be refused, and gives up after its first layer instead of building the
    // whole run.
    let case = FirstRun::new(&|_, _| 0.5);
    assert!(case.run.len() > 4, "{:?}", case.run);
    let built = std::sync::atomic::AtomicUsize::new(0);
    let build = |p, d| {
        built.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let mut b = fake(p, d, 0.5);
        b.contours = vec![open_line()];
        b
    };
    let stacked = case.stack(usize::MAX, &build);
    assert!(
        stacked.is_none(),
        "a stack with more open contours was returned"
    );
    // One layer's trials (at most TRIALS, and the sliver check's), not the run's.
    let built = built.into_inner();
    assert!(
        built <= TRIALS + 2,
        "{built} layers built for a stack refused after its first"
    );
    // With closed contours the same run is restacked (the control).
    assert!(case.stack(usize::MAX, &|p, d| fake(p, d, 0.5)).is_some());
}

#[test]
fn a_stack_that_falls_behind_or_spends_its_budget_gives_up() {
    // The old plan's layers measure at half their model's cusp (a run worth restacking),
    // but every layer built measures at three times it (noise the measurement finds): the
    // new layers come out thinner than the old ones, the stack falls behind and gives up
    // within a few layers rather than building the whole run.
    let case = FirstRun::new(&|_, _| 0.5);
    assert!(case.run.len() > 10, "{:?}", case.run);
    let count = |factor: Real, max_trials: usize| {
        let built = std::sync::atomic::AtomicUsize::new(0);
        let build = |p, d| {
            built.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            fake(p, d, factor)
        };
        let stacked = case.stack(max_trials, &build);
        (stacked.is_some(), built.into_inner())
    };
    let (kept, built) = count(3.0, usize::MAX);
    assert!(!kept, "a stack behind the old one was returned");
    assert!(
        built <= 4 * (TRIALS + 2),
        "{built} layers built by a stack that fell behind"
    );
    // A stack that would succeed (control), and the same with a budget of 3 trials.
    let (kept, unbounded) = count(0.5, usize::MAX);
    assert!(kept);
    assert!(unbounded > TRIALS + 5, "{unbounded}");
    // On a budget of 3 trials it stops after its first layer: kept only as far as it is
    // ahead of the old stack (its first layer ends a hair below two old ones; the closing
    // layer takes the third), with every layer within the bound.
    let (_, built) = count(0.5, 3);
    assert!(
        built <= 3 + TRIALS + 2,
        "{built} layers built on a budget of 3"
    );
    if let Some((new, replaces)) = case.stack(3, &|p, d| fake(p, d, 0.5)) {
        assert!(new.len() < replaces, "{} for {replaces}", new.len());
        assert!(new.len() <= 2, "{} layers built past the budget", new.len());
        assert!(
            new.iter()
                .all(|b| measured_within(b, CUSP, Containment::Mid))
        );
        assert_eq!(
            new.last().map(|b| b.planned.top),
            Some(case.rest()[replaces - 1].planned.top)
        );
    }
}

/// `restack_runs` over the sphere's plan with its layers measured at `factor` × their
/// model's cusp (the trial layers too, through `open` for their contours): the layers,
/// the runs restacked, and the trial layers built.
fn restack_with(
    factor: &(dyn Fn(Real, Real) -> Real + Sync),
    open: &(dyn Fn(Real, Real) -> bool + Sync),
) -> (Vec<Built>, usize, usize) {
    let planner = sphere_planner();
    let old = plan_with(&planner, factor);
    let built = std::sync::atomic::AtomicUsize::new(0);
    let build = |p: PlannedLayer, d| {
        built.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let mut b = fake(p, d, factor(p.bottom, p.top));
        if open(p.bottom, p.top) {
            b.contours = vec![open_line()];
        }
        b
    };
    let (layers, restacked) = restack_runs(&planner, old, CUSP, SplitRule::Any, &build, &|| false);
    (layers, restacked, built.into_inner())
}

/// An open contour: a gap of the data met by the layer.
fn open_line() -> Contour {
    Contour {
        closed: false,
        hole: false,
        points: vec![Vec3::ZERO, Vec3::X],
    }
}

/// The sphere's plan measured at `factor` × its model's cusp, and the runs the restack
/// marks in it.
fn old_and_runs(
    factor: &(dyn Fn(Real, Real) -> Real + Sync),
) -> (Vec<Built>, Vec<std::ops::Range<usize>>) {
    let planner = sphere_planner();
    let old = plan_with(&planner, factor);
    let runs = runs_of(&off_layers(&old, planner.options(), CUSP, SplitRule::Any));
    (old, runs)
}

/// 0.5 where a layer's middle lies in one of `bands`, else 1 (the model right).
fn slack_in(bands: &[(Real, Real)]) -> impl Fn(Real, Real) -> Real + Sync + '_ {
    move |bottom, top| {
        let mid = 0.5 * (bottom + top);
        if bands.iter().any(|&(lo, hi)| mid > lo && mid < hi) {
            0.5
        } else {
            1.0
        }
    }
}

#[test]
fn each_run_is_judged_by_its_own_layers_after_a_stack_below_it() {
    // Two bands where the model overstates the cusp twice: the lower one's stack saves
    // layers, which moves the upper run's layers down in the list. The upper run is
    // judged (worth restacking?) on its own layers, and restacked too.
    let bands = [(-0.75, -0.05), (0.55, 0.7)];
    let factor = slack_in(&bands);
    let (old, runs) = old_and_runs(&factor);
    assert_eq!(runs.len(), 2, "{runs:?}");
    let (layers, restacked, _) = restack_with(&factor, &|_, _| false);
    assert_eq!(restacked, 2, "both runs restacked");
    assert!(
        layers.len() + 3 <= old.len(),
        "{} → {}",
        old.len(),
        layers.len()
    );
}

#[test]
fn a_run_inside_a_stack_that_gave_up_is_not_stacked_again() {
    // Two runs close enough to be one stack; above the lower run's top every new layer
    // meets a gap of the data (an open contour) that the old layers do not: the stack
    // gives up past the upper run's start, and the upper run, whose stack would meet the
    // same gap, is not tried.
    let bands = [(-0.75, -0.35), (-0.25, 0.2)];
    let factor = slack_in(&bands);
    let gap = |_: Real, top: Real| top > 0.0;
    let (old, runs) = old_and_runs(&factor);
    assert_eq!(runs.len(), 2, "{runs:?}");
    let (layers, restacked, built) = restack_with(&factor, &gap);
    assert_eq!(restacked, 0);
    assert_eq!(layers.len(), old.len());
    // The stack from the upper run alone, for comparison: what a second try would cost.
    let upper = slack_in(&bands[1..]);
    let (_, _, second) = restack_with(&upper, &gap);
    let (_, _, first_only) = restack_with(&slack_in(&bands[..1]), &|_, _| false);
    assert!(second > 0 && first_only > 0);
    assert!(
        built < first_only + second,
        "{built} trial layers: the upper run was stacked again ({first_only} + {second})"
    );
}

#[test]
fn a_stack_out_of_budget_keeps_what_it_has_saved() {
    // Two wide bands where the model overstates the cusp twice, close enough to be one
    // stack, which needs more trial layers than the budget (one per layer of the plan
    // and TRIAL_ALLOWANCE more). Where the budget runs out the stack is well ahead of the
    // old one: it ends on an old top there and is kept, at a cost within the budget.
    let bands = [(-0.9, -0.2), (0.2, 0.9)];
    let factor = slack_in(&bands);
    let (old, _) = old_and_runs(&factor);
    let (layers, restacked, built) = restack_with(&factor, &|_, _| false);
    assert_eq!(restacked, 1);
    assert!(
        layers.len() + 10 <= old.len(),
        "{} → {}",
        old.len(),
        layers.len()
    );
    // (The budget is checked after each layer: the last may take its TRIALS, the sliver
    // check's and the closing layer's.)
    assert!(
        built <= old.len() + TRIAL_ALLOWANCE + TRIALS + 3,
        "{built} trial layers for {} layers",
        old.len()
    );
    // The layers still tile the part and are within the bound as measured.
    for pair in layers.windows(2) {
        assert_eq!(pair[0].planned.top, pair[1].planned.bottom);
    }
    assert!(layers.iter().all(|b| !is_over(b, CUSP)));
}

/// 1.5 where a layer's middle lies in `band`, else 1: the model understates the cusp
/// there, and its layers are over the bound.
fn over_in(band: (Real, Real)) -> impl Fn(Real, Real) -> Real + Sync {
    move |bottom, top| {
        let mid = 0.5 * (bottom + top);
        if mid > band.0 && mid < band.1 {
            1.5
        } else {
            1.0
        }
    }
}

#[test]
fn a_run_over_the_bound_is_restacked_where_splitting_costs_more() {
    // A band where the model understates the cusp by a third: its layers are over the
    // bound, and splitting each costs a layer. Layers (2/3)^½ as thick take the band in
    // fewer: the run is worth restacking, and is.
    let factor = over_in((0.3, 0.6));
    let (old, runs) = old_and_runs(&factor);
    assert_eq!(runs.len(), 1, "{runs:?}");
    let over = old.iter().filter(|b| is_over(b, CUSP)).count();
    assert!(over >= 3, "{over} layers over the bound");
    assert!(worth_restacking(
        &old,
        &runs[0],
        sphere_planner().options(),
        CUSP
    ));
    let (layers, restacked, _) = restack_with(&factor, &|_, _| false);
    assert_eq!(restacked, 1);
    assert!(layers.iter().all(|b| !is_over(b, CUSP)));
    assert!(
        cost(&layers, CUSP) < cost(&old, CUSP),
        "{} → {}",
        cost(&old, CUSP),
        cost(&layers, CUSP)
    );
}

#[test]
fn a_stack_out_of_budget_counts_the_old_layers_it_would_split() {
    // A wide band of layers over the bound: the new stack has more layers than the old
    // one where the budget runs out, but fewer than the old one will have once its layers
    // are split. It is kept, and what it replaced cost more.
    let factor = over_in((-0.95, 0.95));
    let (old, _) = old_and_runs(&factor);
    let (layers, restacked, built) = restack_with(&factor, &|_, _| false);
    assert!(
        built > old.len() + TRIAL_ALLOWANCE,
        "{built} trials: the budget did not run out"
    );
    assert_eq!(restacked, 1);
    assert!(
        cost(&layers, CUSP) + 5 <= cost(&old, CUSP),
        "{} → {}",
        cost(&old, CUSP),
        cost(&layers, CUSP)
    );
    for pair in layers.windows(2) {
        assert_eq!(pair[0].planned.top, pair[1].planned.bottom);
    }
}

/// `merge_pairs` over the sphere's plan measured at `factor` × its model's cusp (its trial
/// layers too, open where `open` says): the old layers, the new ones, the pairs merged and
/// the trial layers built.
fn merge_with(
    factor: &(dyn Fn(Real, Real) -> Real + Sync),
    open: &(dyn Fn(Real, Real) -> bool + Sync),
    rule: SplitRule,
) -> (Vec<Built>, Vec<Built>, usize, usize) {
    let planner = sphere_planner();
    let old = plan_with(&planner, factor);
    let built = std::sync::atomic::AtomicUsize::new(0);
    let build = |p: PlannedLayer, d| {
        built.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let mut b = fake(p, d, factor(p.bottom, p.top));
        if open(p.bottom, p.top) {
            b.contours = vec![open_line()];
        }
        b
    };
    let (layers, merged) = merge_pairs(&planner, old.clone(), CUSP, rule, &build, &|| false);
    (old, layers, merged, built.into_inner())
}

/// A fifth where a layer's middle lies above `z`, else 1.
fn slack_above(z: Real) -> impl Fn(Real, Real) -> Real + Sync {
    move |bottom, top| if 0.5 * (bottom + top) > z { 0.2 } else { 1.0 }
}

#[test]
fn pairs_of_layers_far_under_the_bound_are_merged() {
    // Above z = 0.5 the model overstates the cusp five times: two layers there are
    // measured at about 0.8 δ as one, and are merged; below, each layer is at the bound
    // and no pair is even tried.
    let (old, layers, merged, built) = merge_with(&slack_above(0.5), &|_, _| false, SplitRule::Any);
    assert!(merged >= 3, "{merged} pairs merged");
    assert_eq!(layers.len() + merged, old.len());
    assert!(built <= MERGE_TRIALS, "{built} trial layers");
    assert!(
        layers
            .iter()
            .all(|b| measured_within(b, CUSP, Containment::Mid))
    );
    assert_same_span(&old, &layers);
    // Only layers above z = 0.5 were merged: the ones below are the old ones.
    for (new, old) in layers.iter().zip(&old) {
        if new.planned.top > 0.5 {
            break;
        }
        assert_eq!(new.planned.top, old.planned.top);
    }
}

#[test]
fn a_merge_that_opens_a_contour_or_a_model_at_the_bound_merges_nothing() {
    let (_, _, merged, built) = merge_with(&|_, _| 1.0, &|_, _| false, SplitRule::Any);
    assert_eq!((merged, built), (0, 0), "the model right: nothing to try");
    let (old, layers, merged, built) = merge_with(&slack_above(0.5), &|_, _| true, SplitRule::Any);
    assert_eq!(merged, 0);
    assert!(built > 0, "the pairs were tried");
    assert_eq!(layers.len(), old.len());
}

#[test]
fn the_first_layer_is_not_merged_when_its_height_was_asked_for() {
    let (old, layers, merged, _) = merge_with(&|_, _| 0.2, &|_, _| false, SplitRule::AllButFirst);
    assert!(merged >= 1);
    assert_eq!(layers[0].planned.top, old[0].planned.top);
    let (_, layers, _, _) = merge_with(&|_, _| 0.2, &|_, _| false, SplitRule::Any);
    assert!(layers[0].planned.top > old[0].planned.top);
}

/// A layer "measured" at 0.7 δ whatever its thickness up to `limit`, at 2 δ beyond: a wall
/// whose deviation is set by a feature the layer holds, not by its curvature.
fn flat_then_over(limit: Real) -> impl Fn(PlannedLayer, LayerDiagnostics) -> Built + Sync {
    move |p: PlannedLayer, d: LayerDiagnostics| {
        let cusp = if p.thickness() <= limit {
            0.7 * CUSP
        } else {
            2.0 * CUSP
        };
        measured_at(p, d, cusp)
    }
}

/// The plan of `planner` with every layer built by `build`, and its first run (which must
/// start at the bottom) stacked again by [`stack_measured`] with `trials`: the new layers.
fn restack_first_run(
    planner: &Planner,
    build: &(dyn Fn(PlannedLayer, LayerDiagnostics) -> Built + Sync),
    trials: &Trials,
) -> Vec<Built> {
    let plan = planner.plan().expect("the sphere plans");
    let old: Vec<Built> = plan
        .layers
        .iter()
        .zip(&plan.diagnostics)
        .map(|(p, d)| build(*p, *d))
        .collect();
    let off = off_layers(&old, planner.options(), CUSP, SplitRule::Any);
    let run = runs_of(&off).into_iter().next().expect("a run");
    assert_eq!(run.start, 0, "the first layer is off: {off:?}");
    stack_measured(planner, &old, &off, run.len(), CUSP, trials, build)
        .expect("a stack")
        .0
}

#[test]
fn a_layer_whose_cusp_does_not_grow_with_its_thickness_still_reaches_its_limit() {
    // The model puts the first layer (at the pole) at 0.02; the "measurement" admits any
    // layer up to 20 times that at 0.7 δ. The power law through two equal measurements
    // steps a third of the thickness at a time (1.19^…: under half the limit in 8 trials);
    // doubling where the cusp grows less than linearly reaches it.
    let planner = sphere_planner_up_to(1.0);
    let plan = planner.plan().expect("the sphere plans");
    let guess = plan.layers[0].thickness();
    let limit = 20.0 * guess;
    assert!(limit < 1.0, "the limit {limit} must be under layer_max");
    let new = restack_first_run(&planner, &flat_then_over(limit), &Trials::new(usize::MAX));
    let first = new[0].planned.thickness();
    assert!(
        first >= 0.9 * limit && first <= limit,
        "first layer {first} against the limit {limit} (the model's {guess})"
    );
}

#[test]
fn a_layer_far_under_the_bound_at_layer_max_takes_the_ceiling_in_few_trials() {
    // Every layer "measures" 0.36 δ up to the whole sphere, so each stacked layer is
    // `layer_max` thick. Once the law puts the aim past the ceiling the ceiling is tried;
    // bisecting towards it spent all 8 trials creeping up to it (the bottle's neck).
    let layer_max = 0.3;
    let planner = sphere_planner_up_to(layer_max);
    let slack = |p: PlannedLayer, d: LayerDiagnostics| measured_at(p, d, 0.36 * CUSP);
    let trials = Trials::new(usize::MAX);
    let new = restack_first_run(&planner, &slack, &trials);
    let first = new[0].planned.thickness();
    assert!(
        (first - layer_max).abs() <= 1e-9,
        "first layer {first}, layer_max {layer_max}"
    );
    // A few trials a layer (the model's, the law's or twice it, the ceiling), not all 8.
    assert!(
        trials.spent() <= 4 * new.len(),
        "{} trials for {} layers",
        trials.spent(),
        new.len()
    );
}

/// [`greedy_measured`] on the sphere's plan, every layer measured at `factor` × its
/// model's cusp; and the layers it built.
fn greedy_with(factor: Real) -> (Planner, Vec<Built>, Vec<Built>, usize) {
    let planner = sphere_planner();
    let old = plan_with(&planner, &|_, _| factor);
    let built = std::sync::atomic::AtomicUsize::new(0);
    let build = |p: PlannedLayer, d| {
        built.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        fake(p, d, factor)
    };
    let new = greedy_measured(&planner, &old, CUSP, SplitRule::Any, &build, &|| false)
        .expect("the sphere stacks");
    (planner, old, new, built.into_inner())
}

#[test]
fn every_layer_found_by_measuring_is_the_thickest_within_the_bound() {
    // The model overstates every cusp by 1/0.6: each layer can grow by about 30 %.
    let factor = 0.6;
    let (planner, old, new, built) = greedy_with(factor);
    let opts = *planner.options();
    assert_eq!(
        new.first().map(|b| b.planned.bottom),
        old.first().map(|b| b.planned.bottom)
    );
    assert_eq!(
        new.last().map(|b| b.planned.top),
        old.last().map(|b| b.planned.top)
    );
    for w in new.windows(2) {
        assert_eq!(w[0].planned.top, w[1].planned.bottom);
    }
    let hi = new.last().expect("layers").planned.top;
    for (i, b) in new.iter().enumerate() {
        assert!(measured_within(b, CUSP, Containment::Mid), "layer {i}");
        // The thickest: at layer_max, at the top, or over the bound a little thicker.
        let t = b.planned.thickness();
        let thicker = b.planned.top + 3.0 * GREEDY_PRECISION * t;
        let at_limit = t >= opts.layer_max * (1.0 - 1e-9) || thicker >= hi || i + 2 >= new.len();
        if !at_limit {
            let (p, d) = planner.layer(b.planned.bottom, thicker);
            assert!(
                is_over(&fake(p, d, factor), CUSP),
                "layer {i} at {:.4} could grow",
                b.planned.bottom
            );
        }
    }
    // The fewest: the exact greedy stack (bisected to 10⁻¹² of the height) under the same
    // measure, optimal for this monotone bound, is not beaten and is matched.
    let (lo, _) = (old[0].planned.bottom, ());
    let mut fewest = 0;
    let mut bottom = lo;
    while bottom < hi - 1e-12 {
        let within = |top: Real| {
            let (p, d) = planner.layer(bottom, top);
            !is_over(&fake(p, d, factor), CUSP)
        };
        let ceiling = (bottom + opts.layer_max).min(hi);
        let mut top = if within(ceiling) {
            ceiling
        } else {
            let (mut ok, mut bad) = ((bottom + opts.layer_min).min(hi), ceiling);
            while bad - ok > 1e-12 {
                let mid = 0.5 * (ok + bad);
                if within(mid) { ok = mid } else { bad = mid }
            }
            ok
        };
        if hi - top < opts.layer_min {
            top = hi;
        }
        bottom = top;
        fewest += 1;
    }
    assert!(
        new.len() >= fewest,
        "{} layers, fewer than the exact greedy's {fewest}",
        new.len()
    );
    assert!(
        new.len() <= fewest + 1,
        "{} layers, the exact greedy {fewest}",
        new.len()
    );
    // Fewer than the planner's, and than the runs' restack leaves.
    let (runs, _, _) = restack_with(&|_, _| factor, &|_, _| false);
    assert!(new.len() < old.len(), "{} of {}", new.len(), old.len());
    assert!(
        new.len() <= runs.len(),
        "{} against the runs' {}",
        new.len(),
        runs.len()
    );
    // At most GREEDY_TRIALS and a sliver's two per layer.
    assert!(built <= new.len() * (GREEDY_TRIALS + 2), "{built} built");
}

#[test]
fn a_greedy_stack_keeps_the_first_layer_asked_for() {
    let planner = sphere_planner();
    let old = plan_with(&planner, &|_, _| 0.6);
    let new = greedy_measured(
        &planner,
        &old,
        CUSP,
        SplitRule::AllButFirst,
        &|p, d| fake(p, d, 0.6),
        &|| false,
    )
    .expect("the sphere stacks");
    assert_eq!(new[0].planned, old[0].planned);
    assert_eq!(new[1].planned.bottom, old[0].planned.top);
    // Cancelled, it gives nothing.
    assert!(
        greedy_measured(
            &planner,
            &old,
            CUSP,
            SplitRule::Any,
            &|p, d| fake(p, d, 0.6),
            &|| true
        )
        .is_none()
    );
}

#[test]
fn a_restacked_stack_leaves_no_layer_thinner_than_layer_min() {
    // Runs where the model overstates the cusp, at many places and widths: wherever a new
    // stack meets the old one, no layer is thinner than `layer_min` (a stack ending on an
    // old top just above its last bottom left slivers: the bunny in mm with FDM limits,
    // 0.0022 mm layers at a 0.05 mm minimum).
    let mut checked = 0;
    for layer_min in [0.01, 0.02, 0.04] {
        let planner = sphere_planner_limits(layer_min, 0.3);
        for k in 0..24 {
            let lo = -0.9 + 0.061 * Real::from(k);
            let bands = [
                (lo, lo + 0.17 + 0.013 * Real::from(k % 5)),
                (lo + 0.5, lo + 0.63),
            ];
            let factor = slack_in(&bands);
            let old = plan_with(&planner, &factor);
            let build = |p: PlannedLayer, d| fake(p, d, factor(p.bottom, p.top));
            let (layers, restacked) =
                restack_runs(&planner, old, CUSP, SplitRule::Any, &build, &|| false);
            checked += restacked;
            for b in &layers {
                let t = b.planned.thickness();
                assert!(
                    t >= layer_min * (1.0 - 1e-9),
                    "layer_min {layer_min}, bands {bands:?}: a layer of {t} at {}",
                    b.planned.bottom
                );
            }
        }
    }
    assert!(checked > 20, "only {checked} runs restacked");
}

/// The sphere's plan measured at `factor` × its model, with layer `at` cut into a sliver of
/// `share` of it and the rest.
fn with_sliver(planner: &Planner, factor: Real, at: usize, share: Real) -> Vec<Built> {
    let mut old = plan_with(planner, &|_, _| factor);
    let cut = old[at].planned;
    let split = cut.bottom + share * cut.thickness();
    let parts = [(cut.bottom, split), (split, cut.top)].map(|(b, t)| {
        let (p, d) = planner.layer(b, t);
        fake(p, d, factor)
    });
    old.splice(at..=at, parts);
    old
}

/// [`with_sliver`]'s stack stretched with each new layer measured at `new_factor` × its
/// model: the old layers, the new ones, the slivers taken out and the trial layers built.
fn stretch_with(
    factor: Real,
    new_factor: Real,
    at: usize,
    share: Real,
    budget: usize,
) -> (Vec<Built>, Vec<Built>, usize, usize) {
    let planner = sphere_planner();
    let old = with_sliver(&planner, factor, at, share);
    let built = std::sync::atomic::AtomicUsize::new(0);
    let build = |p: PlannedLayer, d| {
        built.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        fake(p, d, new_factor)
    };
    let (layers, stretched) = stretch_slivers(
        &planner,
        old.clone(),
        CUSP,
        SplitRule::Any,
        budget,
        &build,
        &|| false,
    );
    (old, layers, stretched, built.into_inner())
}

/// The new stack spans the old one's heights, layer on layer.
fn assert_same_span(old: &[Built], layers: &[Built]) {
    assert_eq!(layers[0].planned.bottom, old[0].planned.bottom);
    assert_eq!(
        layers.last().map(|b| b.planned.top),
        old.last().map(|b| b.planned.top)
    );
    for pair in layers.windows(2) {
        assert_eq!(pair[0].planned.top, pair[1].planned.bottom);
    }
}

#[test]
fn a_sliver_is_spread_over_neighbours_with_room() {
    // The measurement finds every layer at 0.9 × the model (0.89 δ): a sliver of a fifth
    // of a layer at mid-height fits into its neighbours' slack.
    let at = sphere_planner().plan().unwrap().layers.len() / 2;
    let (old, layers, stretched, built) = stretch_with(0.9, 0.9, at, 0.2, 100);
    assert_eq!(stretched, 1);
    assert_eq!(layers.len() + 1, old.len());
    assert!(
        (2..=2 * STRETCH_REACH).contains(&built),
        "{built} trial layers"
    );
    assert!(
        layers
            .iter()
            .all(|b| measured_within(b, CUSP, Containment::Mid))
    );
    assert!(!(0..layers.len()).any(|i| is_sliver(&layers, i, CUSP)));
    assert_same_span(&old, &layers);
}

#[test]
fn a_sliver_stays_where_the_measurement_refuses_the_stretch_or_out_of_budget() {
    let at = sphere_planner().plan().unwrap().layers.len() / 2;
    // The old layers measured at 0.9 × the model, every new one at 1.2 ×: the prediction
    // lets the stretch try, the measurement refuses each window. (Near the poles the thin
    // layers at 0.89 δ count as slivers too: each window is tried, within the budget.)
    let (old, layers, stretched, built) = stretch_with(0.9, 1.2, at, 0.2, 100);
    assert_eq!((stretched, layers.len()), (0, old.len()));
    assert!((1..=100).contains(&built), "{built} trial layers");
    // Room, but no budget: nothing built.
    let (old, layers, stretched, built) = stretch_with(0.9, 0.9, at, 0.2, 1);
    assert_eq!((stretched, built, layers.len()), (0, 0, old.len()));
}

#[test]
fn the_second_pass_marks_the_halves_of_a_split_that_the_first_does_not() {
    // Two halves of a layer the model put near the bound, each measured far under it:
    // thin in the model too, so the first pass's test (the model near the bound) passes
    // over the one it puts under half of δ; the second one takes both.
    let planner = sphere_planner();
    let plan = planner.plan().unwrap();
    let at = plan.layers.len() / 2;
    let mut layers = plan_with(&planner, &|_, _| 1.0);
    let cut = layers[at].planned;
    let middle = 0.5 * (cut.bottom + cut.top);
    let halves = [(cut.bottom, middle), (middle, cut.top)].map(|(b, t)| {
        let (p, d) = planner.layer(b, t);
        fake(p, d, 1.0)
    });
    layers.splice(at..=at, halves);
    let opts = planner.options();
    let first = off_layers(&layers, opts, CUSP, SplitRule::Any);
    let second = slack_layers(&layers, opts, CUSP, SplitRule::Any);
    let show = |i: usize| {
        let b: &Built = &layers[i];
        (
            b.planned.thickness(),
            b.measured.map(|m| m.cusp / CUSP),
            b.diagnostics.cusp() / CUSP,
        )
    };
    // (The lower half's model is at a third of δ; the upper one's, nearer the pole, at half.)
    assert!(!first[at], "{:?}", show(at));
    assert!(
        second[at] && second[at + 1],
        "{:?} {:?}",
        show(at),
        show(at + 1)
    );
    // Their neighbours, at the bound, are marked by neither.
    assert!(!second[at - 1] && !second[at + 2]);
}

#[test]
fn uniform_layers_are_not_stretched() {
    // Uniform layers of 0.38 over the sphere's height 2: five and a remainder of 0.1, a
    // sliver with room around it — left as it is.
    let base = sphere_planner();
    let opts = base
        .options()
        .with_uniform(Some(0.38))
        .with_layer_limits(0.001, 0.6);
    let samples: Vec<SurfaceSample> = (0..200)
        .map(|i| {
            let z = -1.0 + 2.0 * (f64::from(i) + 0.5) / 200.0;
            SurfaceSample {
                height: z,
                normal: Vec3::new((1.0 - z * z).sqrt(), 0.0, z),
                vertical_curvature: -1.0,
            }
        })
        .collect();
    let planner = Planner::new(&samples, Vec3::Z, (-1.0, 1.0), &opts).expect("valid samples");
    let old = plan_with(&planner, &|_, _| 0.05);
    let last = old.len() - 1;
    assert!(
        is_sliver(&old, last, CUSP),
        "the remainder is a sliver: {:?}",
        old.iter()
            .map(|b| (b.planned.thickness(), b.measured.map(|m| m.cusp)))
            .collect::<Vec<_>>()
    );
    let build = |p: PlannedLayer, d| fake(p, d, 0.05);
    let (layers, stretched) = stretch_slivers(
        &planner,
        old.clone(),
        CUSP,
        SplitRule::Any,
        100,
        &build,
        &|| false,
    );
    assert_eq!((stretched, layers.len()), (0, old.len()));
}
