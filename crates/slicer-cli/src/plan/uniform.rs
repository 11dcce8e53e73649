//! Uniform layers: one thickness `T` over the whole range.
//!
//! `n = ⌈H/T⌉` layers (a rounding allowance of 10⁻⁹ keeps an exact multiple from gaining a
//! sliver); the last one ends at the range's top and is thinner. A last layer thinner than
//! `layer_min` is merged into the one below. Slice heights follow the containment as in the
//! adaptive planner (middle for mid; bottom or top, chosen per layer, for excess and
//! deficient), and every layer is measured against the samples, but never split: a uniform
//! plan reports its cusp violations instead.

use mls_core::Real;

use super::{LayerPlan, PlanError, PlannedLayer, Problem};

/// Plan uniform layers of `thickness` for a validated problem.
pub(super) fn plan(problem: &Problem, thickness: Real) -> Result<LayerPlan, PlanError> {
    let (lo, hi) = problem.range;
    let height = hi - lo;
    let count = (height / thickness - 1e-9).ceil().max(1.0);
    #[allow(
        clippy::cast_precision_loss,
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss
    )]
    let count = {
        // validate() bounded height / thickness by max_layers, so this fits.
        if count > problem.opts.max_layers as Real {
            return Err(PlanError::TooManyLayers {
                limit: problem.opts.max_layers,
                height,
                reason: "uniform thickness too small for this model height",
            });
        }
        count as usize
    };
    let mut bounds: Vec<(Real, Real)> = (0..count)
        .map(|i| {
            #[allow(clippy::cast_precision_loss)] // count ≤ max_layers
            let (b, t) = (lo + thickness * i as Real, lo + thickness * (i + 1) as Real);
            (b, t.min(hi))
        })
        .collect();
    if let Some(last) = bounds.last_mut() {
        last.1 = hi;
    }
    if bounds.len() > 1
        && let Some(&(b, t)) = bounds.last()
        && t - b < problem.opts.layer_min
    {
        bounds.pop();
        if let Some(last) = bounds.last_mut() {
            last.1 = hi;
        }
    }
    let measured = bounds
        .into_iter()
        .map(|(bottom, top)| {
            let diag = problem.measure_best(bottom, top);
            let layer = PlannedLayer {
                bottom,
                top,
                slice_height: diag.cut.height(bottom, top),
            };
            (layer, diag)
        })
        .collect::<Vec<_>>();
    let n = measured.len();
    Ok(problem.finish(measured, n, 0))
}
