//! The built layers measured against the MLS surface, and split where their cusp exceeds
//! the bound: [`measure_and_split`]; the run's figures from them: [`summarise`].
//!
//! Every layer's walls are measured ([`crate::measure_layer`], independent of the
//! planner's curvature). A layer whose measured cusp is over the bound (by more than
//! [`MEASURE_TOLERANCE`] of it) is split at its middle by the planner
//! ([`crate::plan::Planner::split`], each half cut where the containment asks), the halves
//! are traced and measured, and so on until every layer is within the bound or a half
//! would be thinner than `layer_min` (uniform plans are never split). Those that remain
//! over it are counted ([`SliceStats::cusp_violations`]) and warned about.
//!
//! # Where the containment outline will go
//!
//! For excess and deficient, a layer's outline should be the union (excess) or the
//! intersection (deficient) of the surface's sections over the layer, at the heights
//! [`crate::plan::Planner::section_heights`] gives (bottom, top, extrema). That step belongs
//! in [`LayerTracer::build`](crate::pipeline): trace the sections at those heights (the
//! slice contour is already the bottom or the top one; a neighbour's slice at the shared
//! boundary can be reused), combine them with the polygon library of the toolpath stage, and
//! return the combined outline as the layer's contours. The measurement here then measures
//! that outline's walls unchanged, and [`SliceStats::containment_violations`] shows what it
//! achieved. Until then the outline is the single slice contour, and where one cut cannot
//! contain the part (a layer holding both up- and down-facing surface) the violation is
//! measured, counted and warned about.

use mls_core::Real;
use rayon::prelude::*;

use crate::deviation::{LayerWalls, MeasuredDeviation, measure_layer};
use crate::model::{Layer, SliceStats};
use crate::pipeline::{Built, LayerTracer, Method, Progress};
use crate::plan::{PlanOptions, Planner};

/// Relative allowance on the measured cusp and on the containment: a layer is over the
/// bound when its measured cusp exceeds `δ (1 + MEASURE_TOLERANCE)`, on the wrong side when
/// it lies there by more than `MEASURE_TOLERANCE × δ`. The distances themselves are found
/// to 10⁻⁴ δ ([`crate::measure_layer`]).
pub const MEASURE_TOLERANCE: Real = 1e-3;

/// Most rounds of splitting: each halves the violating layers, so 12 rounds take a layer
/// down to 1/4096 of its thickness.
const MAX_ROUNDS: usize = 12;

/// The layers after measuring and splitting, and how many splits were made.
pub(crate) struct Verified {
    pub layers: Vec<Built>,
    pub splits: usize,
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

/// Measures every layer; splits those over the cusp bound `cusp` that `rule` allows (see
/// the module docs). The projection method's layers are not measured (their points are not
/// on the surface).
pub(crate) fn measure_and_split(
    tracer: &LayerTracer<'_>,
    planner: &Planner,
    layers: Vec<Built>,
    cusp: Real,
    rule: SplitRule,
    progress: &dyn Progress,
) -> Verified {
    let measure = |mut b: Built| {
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
    let mut layers: Vec<Built> = layers
        .into_par_iter()
        .map(|b| {
            let b = measure(b);
            progress.layer_done();
            b
        })
        .collect();
    let over = |b: &Built| {
        b.measured
            .is_some_and(|m| m.cusp > cusp * (1.0 + MEASURE_TOLERANCE))
    };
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
            .filter(|(i, b)| over(b) && !(rule == SplitRule::AllButFirst && *i == 0))
            .filter_map(|(i, b)| planner.split(&b.planned).map(|h| (i, h)))
            .collect::<Vec<_>>()
            .into_par_iter()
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
    Verified { layers, splits }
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
