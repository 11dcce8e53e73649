//! Smooth layer heights (`--layer-step`): adjacent layers differ by at most a step, only
//! ever by making layers thinner than the measured stack allows, so the measured cusp
//! bound still holds on every layer.
//!
//! The measured stack (after [`crate::verify`]) says, layer by layer, how thick a layer
//! may be there: layer `k`, `[b_k, t_k]`, is within the bound at its thickness `T_k`. A
//! new layer may be no thicker than any layer of the stack it overlaps. The step `s`
//! between neighbours then asks for a *cap* that falls no faster than a stack of layers
//! each `s` thinner than the last can: descending from thickness `d` to `T` takes about
//! `(d² − T²) / 2s` of height, so
//!
//! ```text
//! cap(z)² = min over k with t_k > z of ( T_k² + 2 s · max(b_k − z, 0) ),
//! ```
//!
//! a `cap²` that falls by at most `2s` per unit of height going up (rising is bounded by
//! the step alone, so layers below do not count), never above the stack's own thickness. Stacking bottom-up,
//! each layer the thickest within `s` of the one below and within the cap over its span,
//! then never needs to drop by more than `s` (if `d` was within the cap, the cap over the
//! next layer of thickness `d − s` is at least `√((d − s)² + s²) > d − s`). A layer that
//! can end on a boundary of the measured stack does (the largest such boundary it
//! reaches), so away from the jumps the stack is the measured one, layer for layer, and
//! nothing there is built again.
//!
//! Where the measured stack is thinner than it need be (a split's halves, far under the
//! bound), the cap is its thickness scaled by `√(δ / cusp)` (at most 1.5 ×). The new
//! layers are built and measured; one over the bound (a new boundary moved onto a crease
//! the old stack had a boundary at, say) caps its span at its thickness scaled linearly
//! down to the bound and the stack is made again, up to [`ROUNDS`] times; what is still over is split as
//! the measurement splits ([`crate::verify`]), and the steps that leaves are counted.
//!
//! The first layer is exempt (an FDM first layer is chosen for adhesion) and kept as it
//! is; so is every layer when the stack's boundaries are on motor steps (`--z-step`).

use std::collections::HashMap;

use mls_core::Real;
use rayon::prelude::*;

use crate::pipeline::layers::{Built, LayerTracer};
use crate::plan::Planner;
use crate::progress::Progress;
use crate::verify::{SplitRule, is_over, measure_built, split_over};

/// Rounds of re-stacking where a new layer was measured over the bound.
pub(crate) const ROUNDS: usize = 4;

/// Most a measured layer's thickness is scaled up to find what its span admits.
const MOST_GAIN: Real = 1.5;

/// Relative tolerance on heights.
const TOL: Real = 1e-9;

/// What [`smooth_steps`] did.
pub(crate) struct Smoothed {
    /// The layers, bottom-up.
    pub layers: Vec<Built>,
    /// Adjacent pairs (the first layer's with the second not counted) that still differ
    /// by more than the step.
    pub steps_over: usize,
}

/// One span of the measured stack and the thickest layer admitted over it.
#[derive(Debug, Clone, Copy)]
struct Cap {
    bottom: Real,
    top: Real,
    thickness: Real,
}

/// The caps of a stack: the measured layers' (bottom-up, each starting where the one
/// below ends) and those of new layers measured over the bound (few).
#[derive(Debug, Clone)]
struct Caps {
    /// The measured stack's, ascending and not overlapping.
    stack: Vec<Cap>,
    /// The new layers' found over the bound.
    extra: Vec<Cap>,
    /// How far above a layer a cap can still bound it below `layer_max`:
    /// `layer_max² / 2s` (farther, `√(T² + 2s·dist)` is over `layer_max`, which every
    /// caller clamps to anyway).
    reach: Real,
}

impl Caps {
    fn new(stack: Vec<Cap>, step: Real, layer_max: Real) -> Self {
        Self {
            stack,
            extra: Vec::new(),
            reach: layer_max * layer_max / (2.0 * step),
        }
    }
}

/// The largest thickness a layer over `(lo, hi)` may have, where it is under the thickest
/// layer (callers clamp to that): the smallest `√(T_k² + 2s·dist)` over the caps it
/// overlaps (`dist` 0) or that lie above it (a cap below it does not bound it: rising is
/// bounded by the step alone). Only the stack's caps from `lo` to `reach` above `hi` are
/// looked at.
fn cap_over(caps: &Caps, lo: Real, hi: Real, step: Real, tol: Real) -> Real {
    let value = |c: &Cap| {
        if lo >= c.top - tol {
            // Below the layer: rising is bounded by the step alone.
            return Real::INFINITY;
        }
        let dist = if hi <= c.bottom + tol {
            c.bottom - hi
        } else {
            0.0
        };
        (c.thickness * c.thickness + 2.0 * step * dist.max(0.0)).sqrt()
    };
    let first = caps.stack.partition_point(|c| c.top <= lo + tol);
    caps.stack[first..]
        .iter()
        .take_while(|c| c.bottom - hi <= caps.reach)
        .chain(&caps.extra)
        .map(value)
        .fold(Real::INFINITY, Real::min)
}

/// Most layers a resync spreads the way back onto a boundary of the measured stack over.
const RESYNC_LAYERS: usize = 6;

/// The thickest layer from `z` no thicker than `lim` and within the cap over its span
/// (`cap_over` falls as the span grows: bisected), at least `layer_min`.
fn thickest(caps: &Caps, z: Real, lim: Real, step: Real, layer_min: Real, tol: Real) -> Real {
    if lim <= cap_over(caps, z, z + lim, step, tol) {
        return lim.max(layer_min);
    }
    let (mut ok, mut bad) = (layer_min.min(lim), lim);
    for _ in 0..48 {
        let mid = 0.5 * (ok + bad);
        if mid <= cap_over(caps, z, z + mid, step, tol) {
            ok = mid;
        } else {
            bad = mid;
        }
        if bad - ok <= tol {
            break;
        }
    }
    // The answer is most often a cap's own thickness, which bisection only approaches.
    let exact = cap_over(caps, z, z + ok, step, tol).min(lim);
    if exact > ok && exact <= cap_over(caps, z, z + exact, step, tol) {
        ok = exact;
    }
    ok.max(layer_min)
}

/// The layers (thicknesses, bottom-up) from `z` onto the nearest boundary of `old` (the
/// measured stack's, ascending) that at most [`RESYNC_LAYERS`] layers reach, each within
/// `step` of the one below (the first of `prev`), within the caps over the span and the
/// layer limits, the last within `step` of the old layer above the boundary (any, at the
/// stack's end). `None` where there is no such boundary.
///
/// The sums `m` such layers can make are exactly `[Σ lo_j, Σ hi_j]`, with `lo_j` and `hi_j`
/// the thinnest and thickest the `j`-th can be (`prev ∓ j·step`, clamped): a convex
/// combination of the two sequences steps by at most `step` too.
#[expect(clippy::too_many_arguments, reason = "one stack's figures, used once")]
fn resync(
    caps: &Caps,
    old: &[Real],
    z: Real,
    prev: Option<Real>,
    step: Real,
    layer_min: Real,
    layer_max: Real,
    tol: Real,
) -> Option<Vec<Real>> {
    let first = old.partition_point(|&t| t <= z + tol);
    #[expect(clippy::cast_precision_loss, reason = "a small count")]
    let reach = z + RESYNC_LAYERS as Real * layer_max + tol;
    for (i, &t) in old.iter().enumerate().skip(first) {
        if t > reach {
            break;
        }
        let span = t - z;
        let cap = cap_over(caps, z, t, step, tol).min(layer_max);
        let next = old.get(i + 1).map(|&u| u - t);
        let (mut sum_lo, mut sum_hi) = (0.0, 0.0);
        let mut lo = Vec::with_capacity(RESYNC_LAYERS);
        let mut hi = Vec::with_capacity(RESYNC_LAYERS);
        for j in 1..=RESYNC_LAYERS {
            #[expect(clippy::cast_precision_loss, reason = "a small count")]
            let k = j as Real;
            let (l, h) = match prev {
                Some(p) => ((p - k * step).max(layer_min), (p + k * step).min(cap)),
                None => (layer_min, cap),
            };
            if h < l - tol {
                break;
            }
            lo.push(l);
            hi.push(h);
            sum_lo += l;
            sum_hi += h;
            if span < sum_lo - tol {
                break;
            }
            if span > sum_hi + tol {
                continue;
            }
            let lambda = if sum_hi - sum_lo > tol {
                ((span - sum_lo) / (sum_hi - sum_lo)).clamp(0.0, 1.0)
            } else {
                1.0
            };
            let layers: Vec<Real> = lo
                .iter()
                .zip(&hi)
                .map(|(&l, &h)| l + lambda * (h - l))
                .collect();
            let last = layers[layers.len() - 1];
            if next.is_none_or(|n| (n - last).abs() <= step + tol) {
                return Some(layers);
            }
        }
    }
    None
}

/// The smoothed boundaries from `z0` (the first layer's top) to `end`: each layer the
/// thickest within `step` of the one below and within the caps, back onto the measured
/// stack's `old` boundaries (ascending, `end` the last) as soon as a few equal layers
/// within those bounds reach one.
fn stack(
    caps: &Caps,
    old: &[Real],
    z0: Real,
    end: Real,
    step: Real,
    layer_min: Real,
    layer_max: Real,
) -> Vec<Real> {
    let tol = TOL * (end - z0).abs().max(layer_max);
    let mut b = vec![z0];
    let mut z = z0;
    let mut prev: Option<Real> = None;
    // A stack of layers each at least `layer_min` reaches the end in this many.
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "a positive layer count bounded by the plan's"
    )]
    let most = ((end - z0) / layer_min).ceil().max(1.0) as usize + 2;
    while z < end - tol && b.len() <= most {
        let lim = prev.map_or(layer_max, |p| p + step).min(layer_max);
        let lo = prev.map_or(layer_min, |p| (p - step).max(layer_min));
        let d = thickest(caps, z, lim, step, layer_min, tol);
        // Back onto the measured stack: the nearest old boundary a few layers within the
        // step reach, landing within the step of the old layer that follows.
        if let Some(layers) = resync(caps, old, z, prev, step, layer_min, layer_max, tol) {
            for q in layers {
                z += q;
                b.push(z);
                prev = Some(q);
            }
            // Exactly on the boundary (the sum of the layers may round off it).
            if let Some(last) = b.last_mut() {
                let i = old.partition_point(|&t| t < *last - tol);
                if let Some(&t) = old.get(i) {
                    *last = t;
                    z = t;
                }
            }
            continue;
        }
        let rem = end - z;
        let d = if rem <= d + tol {
            rem
        } else if rem < d + lo {
            // The next layer would be a sliver: two layers of what is left (one, if
            // halves would be thinner than the machine builds).
            if 0.5 * rem >= layer_min {
                (0.5 * rem).max(lo.min(rem - layer_min))
            } else {
                rem
            }
        } else {
            d
        };
        z = if (end - (z + d)).abs() <= tol {
            end
        } else {
            z + d
        };
        b.push(z);
        prev = Some(d);
    }
    b
}

/// `layers` (measured, bottom-up) with adjacent thicknesses within `step` of each other
/// where they can be, by thinning (see the module docs). New layers are built by
/// `tracer` and measured against `cusp`; the first layer is kept.
pub(crate) fn smooth_steps(
    tracer: &LayerTracer<'_>,
    planner: &Planner,
    layers: Vec<Built>,
    cusp: Real,
    step: Real,
    progress: &dyn Progress,
) -> Smoothed {
    if layers.len() < 3 || !(step > 0.0) || progress.cancelled() {
        let steps_over = steps_over(&layers, step);
        return Smoothed { layers, steps_over };
    }
    let opts = *planner.options();
    let (layer_min, layer_max) = (opts.layer_min, opts.layer_max.max(opts.layer_min));
    let z0 = layers[0].planned.top;
    let end = layers[layers.len() - 1].planned.top;
    let old: Vec<Real> = layers[1..].iter().map(|b| b.planned.top).collect();
    // What the measurement says a layer there admits: its thickness scaled by
    // `√(δ / cusp)` (a wall's cusp grows as the thickness squared where the surface's
    // curvature rules it, linearly where its slope does: the square root is the scaling
    // of the first, too hopeful for the second, where the new layer is measured over the
    // bound and capped again), at most 1.5 × (a split's half, measured far under the
    // bound, says little more).
    let admits = |b: &Built| {
        let t = b.planned.top - b.planned.bottom;
        let gain = b
            .measured
            .filter(|m| m.cusp > 0.0)
            .map_or(1.0, |m| (cusp / m.cusp).sqrt().clamp(1.0, MOST_GAIN));
        (t * gain).min(layer_max)
    };
    let measured: Vec<Cap> = layers[1..]
        .iter()
        .map(|b| Cap {
            bottom: b.planned.bottom,
            top: b.planned.top,
            thickness: admits(b).max(b.planned.top - b.planned.bottom),
        })
        .collect();
    let mut caps = Caps::new(measured, step, layer_max);
    let key = |b: Real, t: Real| (b.to_bits(), t.to_bits());
    let mut layers = layers.into_iter();
    let Some(first) = layers.next() else {
        // (`layers` holds three at least.)
        return Smoothed {
            layers: Vec::new(),
            steps_over: 0,
        };
    };
    let mut cache: HashMap<(u64, u64), Built> = layers
        .map(|b| (key(b.planned.bottom, b.planned.top), b))
        .collect();
    let mut bounds = Vec::new();
    for _ in 0..ROUNDS {
        if progress.cancelled() {
            break;
        }
        bounds = stack(&caps, &old, z0, end, step, layer_min, layer_max);
        let missing: Vec<(Real, Real)> = bounds
            .windows(2)
            .map(|w| (w[0], w[1]))
            .filter(|&(b, t)| !cache.contains_key(&key(b, t)))
            .collect();
        if missing.is_empty() {
            break;
        }
        let new: Vec<Built> = missing
            .into_par_iter()
            .with_max_len(1) // one task per layer, as the traces
            .map(|(b, t)| {
                let (planned, diag) = planner.layer(b, t);
                measure_built(tracer, planner, cusp, progress, tracer.build(planned, diag))
            })
            .collect();
        let mut over = false;
        for b in new {
            if is_over(&b, cusp) {
                over = true;
                // The thickness scaled linearly to the bound: safe for either law.
                let t = b.planned.top - b.planned.bottom;
                let scale = b.measured.map_or(0.8, |m| (0.98 * cusp / m.cusp).min(0.95));
                caps.extra.push(Cap {
                    bottom: b.planned.bottom,
                    top: b.planned.top,
                    thickness: (scale * t).max(layer_min),
                });
            }
            cache.insert(key(b.planned.bottom, b.planned.top), b);
        }
        if !over {
            break;
        }
    }
    let mut out = Vec::with_capacity(bounds.len());
    out.push(first);
    for w in bounds.windows(2) {
        if let Some(b) = cache.remove(&key(w[0], w[1])) {
            out.push(b);
        }
    }
    // Every span of the stack was built above (the last round's missing ones too); a
    // cancelled run may lack some, and is dropped by the caller.
    let (out, _) = split_over(tracer, planner, out, cusp, SplitRule::AllButFirst, progress);
    let steps_over = steps_over(&out, step);
    Smoothed {
        layers: out,
        steps_over,
    }
}

/// Adjacent pairs above the first layer whose thicknesses differ by more than `step`.
pub(crate) fn steps_over(layers: &[Built], step: Real) -> usize {
    let t: Vec<Real> = layers
        .iter()
        .map(|b| b.planned.top - b.planned.bottom)
        .collect();
    t.windows(2)
        .skip(1)
        .filter(|w| (w[0] - w[1]).abs() > step * (1.0 + 1e-6))
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn caps_of(b: &[Real]) -> Caps {
        let stack = b
            .windows(2)
            .map(|w| Cap {
                bottom: w[0],
                top: w[1],
                thickness: w[1] - w[0],
            })
            .collect();
        Caps::new(stack, 0.05, 0.3)
    }

    fn thick(b: &[Real]) -> Vec<Real> {
        b.windows(2).map(|w| w[1] - w[0]).collect()
    }

    /// A stack of 0.3 mm layers with a run of 0.1 mm ones in it: the smoothed stack
    /// steps by ≤ 0.05 (the last layer aside), is never thicker than the old stack where
    /// it overlaps it, keeps the old boundaries away from the jump, and ends at the top.
    #[test]
    fn a_jump_is_graded_within_the_caps() {
        let mut old = vec![0.2];
        let mut z: Real = 0.2;
        for i in 0..40 {
            z += if (15..22).contains(&i) { 0.1 } else { 0.3 };
            old.push(z);
        }
        let caps = caps_of(&old);
        let b = stack(&caps, &old[1..], 0.2, z, 0.05, 0.05, 0.3);
        assert!((b[b.len() - 1] - z).abs() < 1e-12, "{b:?}");
        let t = thick(&b);
        for w in t.windows(2) {
            assert!((w[0] - w[1]).abs() <= 0.05 + 1e-9, "{t:?}");
        }
        for w in b.windows(2) {
            let d = w[1] - w[0];
            for c in &caps.stack {
                if w[0] < c.top - 1e-12 && w[1] > c.bottom + 1e-12 {
                    assert!(d <= c.thickness + 1e-9, "{w:?} over {c:?}");
                }
            }
        }
        // Far from the thin run the old boundaries are kept.
        for &o in old.iter().take(8).chain(old.iter().skip(34)) {
            assert!(b.iter().any(|&x| (x - o).abs() < 1e-12), "{o} lost: {b:?}");
        }
        // The grading costs layers, but not many: 0.3 → 0.1 is four steps each side.
        assert!(t.len() > 40 && t.len() < 40 + 6, "{} {t:?}", t.len());
    }

    #[test]
    fn a_smooth_stack_is_left_as_it_is() {
        let mut old = vec![0.0];
        for i in 0..30 {
            let prev: Real = old[old.len() - 1];
            old.push(prev + 0.1 + 0.004 * Real::from(i));
        }
        let caps = caps_of(&old[1..]);
        let top = old[old.len() - 1];
        let b = stack(&caps, &old[2..], old[1], top, 0.05, 0.05, 0.3);
        assert_eq!(b.len(), old.len() - 1);
        for (x, y) in b.iter().zip(&old[1..]) {
            assert!((x - y).abs() < 1e-12);
        }
    }

    #[test]
    fn the_cap_falls_as_the_square_root() {
        let caps = Caps::new(
            vec![Cap {
                bottom: 1.0,
                top: 1.1,
                thickness: 0.1,
            }],
            0.05,
            0.3,
        );
        assert!((cap_over(&caps, 1.02, 1.05, 0.05, 0.0) - 0.1).abs() < 1e-12);
        let c = cap_over(&caps, 0.5, 0.7, 0.05, 0.0);
        assert!(
            (c - (0.01 + 2.0 * 0.05 * 0.3 as Real).sqrt()).abs() < 1e-12,
            "{c}"
        );
    }
}
