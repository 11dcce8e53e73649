//! Adaptive layers: a greedy bottom-up stack under the exact cusp test.
//!
//! # The greedy stack, and why it is optimal
//!
//! A layer `[b, t)` is *admissible* when `t − b ≤ d_s` for every sample `s` with height in
//! `[b, t)` (and `t − b ≤ layer_max`). Admissibility is monotone: every sub-interval of an
//! admissible interval is admissible (fewer samples, thinner). The greedy stack takes, from
//! each bottom `b`, the largest admissible `t`. By induction its k-th boundary is at least
//! the k-th boundary of any admissible stack (if the other stack's k-th layer is
//! `[b', t']` with `b' ≤ b`, then `[b, t']` is a sub-interval, so admissible, so greedy's
//! `t ≥ t'`), hence it reaches the top with the fewest layers. The sweep is one pass over
//! the samples sorted by height, with a running minimum of `d_s`: O(n log n) for the sort,
//! O(n + layers) for the stack.
//!
//! The top layer ends exactly at the range's top. A remainder thinner than `layer_min`
//! is avoided: the last two layers become `[·, top − layer_min]` and
//! `[top − layer_min, top]` (both still admissible), or merge into one when that is
//! admissible.
//!
//! # The exact search
//!
//! The per-sample `d_s` covers the sample at the bottom, middle and top of a layer of that
//! thickness, against its own circle: safe but pessimistic. [`plan`] therefore builds the
//! stack one layer at a time with the exact test instead: a layer `[b, t]` is admitted when
//! [`super::layer_deviation`] of every sample inside it, at its true position relative to
//! the layer's slice height, is within the cusp. A sample whose circle does not reach the
//! cut height (a bump or a dome top between two slices) counts with the vertical extent of
//! its surface inside the layer, so features between slices still limit their layer. From
//! each bottom the top is searched by bisection from the per-sample greedy's top —
//! stretched when that was pessimistic, shrunk when it violates — and kept where the
//! bisection ends (not moved to a sample height: that only made layers thinner). The
//! greedy argument above holds for this admissibility too (it is monotone under shrinking
//! a layer, as the bisection assumes). Only `layer_min` can
//! stop a shrink; such layers are reported as violations.

use mls_core::Real;

use super::{LayerDiagnostics, LayerPlan, PlanError, PlannedLayer, Prepared, Problem};

/// Stack layers bottom-up over `range` from samples sorted by `heights` with admissible
/// thicknesses `limits` (already clamped to `[layer_min, layer_max]`).
fn greedy_stack(
    heights: &[Real],
    limits: &[Real],
    range: (Real, Real),
    layer_min: Real,
    layer_max: Real,
    max_layers: usize,
) -> Result<Vec<(Real, Real)>, PlanError> {
    let (lo, hi) = range;
    let n = heights.len().min(limits.len());
    let height_at = |i: usize| heights.get(i).copied().unwrap_or(Real::INFINITY);
    let limit_at = |i: usize| limits.get(i).copied().unwrap_or(layer_max);
    let mut out = Vec::new();
    let mut bottom = lo;
    let mut first = 0; // first sample with height ≥ bottom
    while bottom < hi {
        while first < n && height_at(first) < bottom {
            first += 1;
        }
        let mut limit = layer_max;
        let mut j = first;
        let mut top = loop {
            if j >= n || height_at(j) >= bottom + limit {
                break bottom + limit;
            }
            limit = limit.min(limit_at(j));
            if height_at(j) >= bottom + limit {
                // Sample j no longer fits: the layer ends just below it (half-open layers).
                break height_at(j);
            }
            j += 1;
        };
        if top >= hi - 1e-12 * (hi - lo) {
            top = hi; // (a rounding allowance keeps float dust from making a sliver)
        } else if hi - top < layer_min {
            // Avoid a sliver: see the module docs.
            let mut whole = limit;
            let mut k = j;
            while k < n && height_at(k) <= hi {
                whole = whole.min(limit_at(k));
                k += 1;
            }
            top = if hi - bottom <= whole || hi - bottom < 2.0 * layer_min {
                hi
            } else {
                hi - layer_min
            };
        }
        if top.is_nan() || top <= bottom {
            return Err(PlanError::Precision {
                height: bottom,
                thickness: limit,
            });
        }
        out.push((bottom, top));
        if out.len() > max_layers {
            return Err(PlanError::TooManyLayers {
                limit: max_layers,
                height: hi - lo,
                reason: "cusp too small for this model height",
            });
        }
        bottom = top;
    }
    Ok(out)
}

/// The fewest layers any stack over `range` can have when no layer may be thicker than
/// `thickness(z)` at any height `z` inside it (`thickness` already clamped to the machine's
/// limits, all values > 0), evaluated on `resolution + 1` evenly spaced heights.
///
/// This is the greedy stack of the module docs, which is optimal for such a bound; tests
/// compare it with a dynamic programme. Use it to judge a plan's layer count.
///
/// # Errors
/// [`PlanError::InvalidRange`] for a bad range, [`PlanError::InvalidThickness`] when
/// `thickness` is not positive and finite somewhere, [`PlanError::TooManyLayers`] beyond
/// 10⁷ layers.
pub fn fewest_layers(
    thickness: impl Fn(Real) -> Real,
    range: (Real, Real),
    resolution: usize,
) -> Result<usize, PlanError> {
    let (lo, hi) = range;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(PlanError::InvalidRange { min: lo, max: hi });
    }
    let steps = resolution.max(1);
    #[allow(clippy::cast_precision_loss)] // grid indices are far below 2^52
    let heights: Vec<Real> = (0..=steps)
        .map(|i| lo + (hi - lo) * (i as Real) / (steps as Real))
        .collect();
    let mut limits = Vec::with_capacity(heights.len());
    let mut largest: Real = 0.0;
    for &z in &heights {
        let d = thickness(z);
        if !(d.is_finite() && d > 0.0) {
            return Err(PlanError::InvalidThickness {
                height: z,
                value: d,
            });
        }
        largest = largest.max(d);
        limits.push(d);
    }
    // No layer_min here: the bound alone (a tiny positive floor only for the sliver rule).
    let stack = greedy_stack(
        &heights,
        &limits,
        range,
        Real::MIN_POSITIVE,
        largest,
        10_000_000,
    )?;
    Ok(stack.len())
}

/// Plan adaptive layers for a validated problem.
///
/// Bottom-up, one layer at a time: the greedy step from the per-sample admissible
/// thicknesses gives a first top `t₀`; the layer is then measured exactly (every sample in
/// it, at its true position relative to the cut, [`Problem::measure_best`]) and its top is
/// moved to the highest height the exact measure still admits: stretched above `t₀` when the
/// per-sample bound was pessimistic (it assumes each sample at its worst position), shrunk
/// below it when the layer violates the cusp. The search is a bisection, which assumes that
/// a thinner layer from the same bottom deviates less — true for the osculating-circle
/// model on each side of the cut. This is the greedy stack of the module docs with the exact
/// admissibility test instead of the per-sample one.
pub(super) fn plan(problem: &Problem) -> Result<LayerPlan, PlanError> {
    let opts = &problem.opts;
    let heights: Vec<Real> = problem.samples.iter().map(|s| s.height).collect();
    let limits: Vec<Real> = problem.samples.iter().map(|s| s.admissible).collect();
    // The per-sample stack: its count is reported, and its tops seed the exact search.
    let stack = greedy_stack(
        &heights,
        &limits,
        problem.range,
        opts.layer_min,
        opts.layer_max,
        opts.max_layers,
    )?;
    let greedy_layers = stack.len();
    let (lo, hi) = problem.range;
    let mut measured: Vec<(PlannedLayer, LayerDiagnostics)> = Vec::with_capacity(stack.len());
    let mut shrunk = 0;
    let mut bottom = lo;
    while bottom < hi - 1e-12 * (hi - lo) {
        let (layer, was_shrunk) = next_layer(problem, bottom, hi)?;
        shrunk += usize::from(was_shrunk);
        bottom = layer.0.top;
        measured.push(layer);
        if measured.len() > opts.max_layers {
            return Err(PlanError::TooManyLayers {
                limit: opts.max_layers,
                height: hi - lo,
                reason: "cusp too small for this model height",
            });
        }
    }
    Ok(problem.finish(measured, greedy_layers, shrunk))
}

/// One step of [`plan`]'s exact search: the thickest layer from `bottom` (below `hi`) that the
/// model admits, and whether it is thinner than the per-sample greedy's.
pub(super) fn next_layer(
    problem: &Problem,
    bottom: Real,
    hi: Real,
) -> Result<((PlannedLayer, LayerDiagnostics), bool), PlanError> {
    let opts = &problem.opts;
    // A layer is admitted when the exact measure of every sample inside it, at its true
    // position relative to the layer's cut, is within the bound. The search may go right up
    // to the bound: no rounding allowance here. Containment is not a criterion: one cut per
    // layer cannot always keep it (module docs of `plan`), so thinning a layer would not
    // help; its violations are reported.
    let admits = |bottom: Real, top: Real| problem.measure_best(bottom, top).cusp() <= opts.cusp;
    let first_guess = greedy_top(&problem.samples, bottom, opts.layer_max).min(hi);
    let ceiling = (bottom + opts.layer_max).min(hi);
    let floor = (bottom + opts.layer_min).min(hi);
    let mut shrunk = false;
    // The top is where the bisection ends, not moved to a sample height: a layer ends
    // where the bound ends (the samples on either side of it are measured anyway).
    let mut top = if admits(bottom, first_guess) {
        if admits(bottom, ceiling) {
            ceiling
        } else {
            bisect_top(first_guess, ceiling, |t| admits(bottom, t))
        }
    } else {
        shrunk = true;
        if admits(bottom, floor) {
            bisect_top(floor, first_guess, |t| admits(bottom, t))
        } else {
            floor // only layer_min stops it; counted as a violation by `finish`
        }
    };
    // No sliver thinner than layer_min at the top.
    if hi - top < opts.layer_min && top < hi {
        top = if admits(bottom, hi) || hi - bottom < 2.0 * opts.layer_min {
            hi
        } else {
            (hi - opts.layer_min).max(floor)
        };
    }
    if !(top > bottom) {
        return Err(PlanError::Precision {
            height: bottom,
            thickness: top - bottom,
        });
    }
    Ok((problem.layer(bottom, top), shrunk))
}

/// One step of the per-sample greedy stack: the top of the thickest layer from `bottom`
/// that no sample inside it forbids (samples sorted by height).
fn greedy_top(samples: &[Prepared], bottom: Real, layer_max: Real) -> Real {
    let first = samples.partition_point(|s| s.height < bottom);
    let mut limit = layer_max;
    for s in samples.iter().skip(first) {
        if s.height >= bottom + limit {
            break;
        }
        limit = limit.min(s.admissible);
        if s.height >= bottom + limit {
            return s.height;
        }
    }
    bottom + limit
}

/// The largest `t` in `[ok, bad]` with `admits(t)`, given `admits(ok)` and not
/// `admits(bad)`, to a relative 1e-9 of the interval (at most 60 halvings).
fn bisect_top(mut ok: Real, mut bad: Real, admits: impl Fn(Real) -> bool) -> Real {
    let tol = 1e-9 * (bad - ok).abs().max(Real::MIN_POSITIVE);
    for _ in 0..60 {
        if bad - ok <= tol {
            break;
        }
        let mid = 0.5 * (ok + bad);
        if admits(mid) {
            ok = mid;
        } else {
            bad = mid;
        }
    }
    ok
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn greedy_respects_limits_and_ends_at_top() {
        let heights = [0.1, 0.5, 0.55, 0.9];
        let limits = [1.0, 1.0, 0.05, 1.0];
        let stack = greedy_stack(&heights, &limits, (0.0, 1.0), 0.01, 0.3, 100).unwrap();
        assert_eq!(stack.first().unwrap().0, 0.0);
        assert_eq!(stack.last().unwrap().1, 1.0);
        for w in stack.windows(2) {
            assert_eq!(w[0].1, w[1].0);
        }
        for &(b, t) in &stack {
            assert!(t - b <= 0.3 + 1e-12);
            if (b..t).contains(&0.55) {
                assert!(t - b <= 0.05 + 1e-12, "{b}..{t}");
            }
        }
    }

    #[test]
    fn no_sliver_at_the_top() {
        let stack = greedy_stack(&[], &[], (0.0, 1.01), 0.05, 0.25, 100).unwrap();
        let last = stack.last().unwrap();
        assert!(last.1 - last.0 >= 0.05 - 1e-12, "{stack:?}");
        assert_eq!(stack.len(), 5);
    }

    #[test]
    fn fewest_layers_of_constant_thickness() {
        assert_eq!(fewest_layers(|_| 0.1, (0.0, 1.0), 1000).unwrap(), 10);
        assert_eq!(fewest_layers(|_| 0.3, (0.0, 1.0), 1000).unwrap(), 4);
    }
}
