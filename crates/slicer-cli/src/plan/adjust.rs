//! What a machine asks of a finished plan: a first layer of a given height (adhesion on an
//! FDM bed), and layer boundaries on whole motor steps. Both keep every layer within the
//! layer limits and the stack over the same part; the plan's measured figures
//! ([`LayerPlan::max_cusp`] …) stay those of the plan before the adjustment.

use mls_core::Real;

use super::{LayerPlan, PlannedLayer};

/// Relative tolerance of boundary comparisons.
const TOL: Real = 1e-9;

/// The plan's boundaries `[bottom₀, top₀, top₁, …]` and, per layer, its diagnostics.
fn boundaries(plan: &LayerPlan) -> Vec<Real> {
    let mut b = Vec::with_capacity(plan.layers.len() + 1);
    if let Some(first) = plan.layers.first() {
        b.push(first.bottom);
    }
    b.extend(plan.layers.iter().map(|l| l.top));
    b
}

/// Rebuilds the layers from boundaries `b` and, for each new layer, the index of the old
/// layer whose cut (and diagnostics) it takes.
fn rebuild(plan: &mut LayerPlan, b: &[Real], origin: &[usize]) {
    let old = std::mem::take(&mut plan.diagnostics);
    let mut layers = Vec::with_capacity(origin.len());
    let mut diagnostics = Vec::with_capacity(origin.len());
    for (k, &o) in origin.iter().enumerate() {
        let (bottom, top) = (b[k], b[k + 1]);
        let diag = old.get(o).or(old.last()).copied();
        let slice_height = diag
            .as_ref()
            .map_or(0.5 * (bottom + top), |d| d.cut.height(bottom, top));
        layers.push(PlannedLayer {
            bottom,
            top,
            slice_height,
        });
        if let Some(d) = diag {
            diagnostics.push(d);
        }
    }
    plan.layers = layers;
    plan.diagnostics = diagnostics;
}

/// Splits gaps thicker than `layer_max` into equal parts; returns the new boundaries and
/// origins.
fn split_thick(b: &[Real], origin: &[usize], layer_max: Real) -> (Vec<Real>, Vec<usize>) {
    let mut nb = vec![b[0]];
    let mut no = Vec::with_capacity(origin.len());
    for (k, &o) in origin.iter().enumerate() {
        let gap = b[k + 1] - b[k];
        let parts = (gap / layer_max * (1.0 - TOL)).ceil().max(1.0);
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "a small positive count"
        )]
        let n = parts as usize;
        for j in 1..=n {
            #[expect(clippy::cast_precision_loss, reason = "small counts")]
            let t = if j == n {
                b[k + 1]
            } else {
                b[k] + gap * j as Real / n as Real
            };
            nb.push(t);
            no.push(o);
        }
    }
    (nb, no)
}

/// Makes the first layer `height` thick (at most the part's height): the layers below
/// `bottom + height` merge into it, the next layer starts there, and a layer left thinner
/// than `layer_min` merges into the one above (split again where that is thicker than
/// `layer_max`).
pub fn with_first_layer(plan: &mut LayerPlan, height: Real, layer_min: Real, layer_max: Real) {
    let b = boundaries(plan);
    let (Some(&b0), Some(&last)) = (b.first(), b.last()) else {
        return;
    };
    let target = (b0 + height).min(last);
    let tol = TOL * (last - b0).abs().max(height);
    let mut nb = vec![b0, target];
    let mut origin = vec![0];
    for (k, &t) in b.iter().enumerate().skip(1) {
        if t > target + layer_min - tol || (k == b.len() - 1 && t > target + tol) {
            if t - nb[nb.len() - 1] < layer_min - tol && nb.len() > 2 {
                // The very top, thinner than allowed: the layer below takes it.
                nb.pop();
                origin.pop();
            }
            nb.push(t);
            origin.push(k - 1);
        }
    }
    let (nb, origin) = split_thick(&nb, &origin, layer_max);
    rebuild(plan, &nb, &origin);
}

/// Rounds every boundary to a whole number of `step`s above the first layer's bottom,
/// keeping every thickness a whole number of steps within `[layer_min, layer_max]`, and
/// the top at or above the part's top.
///
/// The caller makes sure a whole number of steps lies within the limits
/// ([`crate::Error::NoWholeSteps`]); without one, layers are one step at least.
pub fn snap_to_steps(plan: &mut LayerPlan, step: Real, layer_min: Real, layer_max: Real) {
    let b = boundaries(plan);
    let (Some(&b0), Some(&last)) = (b.first(), b.last()) else {
        return;
    };
    #[expect(
        clippy::cast_possible_truncation,
        reason = "step counts of a buildable part are far below i64::MAX"
    )]
    let steps = |x: Real| x as i64;
    let g_min = steps((layer_min / step - TOL).ceil()).max(1);
    let g_max = steps((layer_max / step + TOL).floor()).max(g_min);
    let mut counts: Vec<i64> = vec![0];
    let mut origin = Vec::with_capacity(b.len());
    let top_steps = steps(((last - b0) / step - TOL).ceil());
    for (k, &t) in b.iter().enumerate().skip(1) {
        let prev = counts[counts.len() - 1];
        let want = if k == b.len() - 1 {
            top_steps
        } else {
            steps(((t - b0) / step).round())
        };
        let n = prev + (want - prev).clamp(g_min, g_max);
        counts.push(n);
        origin.push(k - 1);
    }
    // The clamps may leave the top short of the part's: more layers of the thickest.
    while counts[counts.len() - 1] < top_steps {
        let prev = counts[counts.len() - 1];
        counts.push(prev + (top_steps - prev).clamp(g_min, g_max));
        origin.push(b.len().saturating_sub(2));
    }
    #[expect(clippy::cast_precision_loss, reason = "step counts are far below 2^52")]
    let nb: Vec<Real> = counts.iter().map(|&n| b0 + n as Real * step).collect();
    rebuild(plan, &nb, &origin);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Containment;
    use crate::plan::{CutAt, LayerDiagnostics, WallDeviation};

    fn plan_of(boundaries: &[Real]) -> LayerPlan {
        let layers: Vec<PlannedLayer> = boundaries
            .windows(2)
            .map(|w| PlannedLayer {
                bottom: w[0],
                top: w[1],
                slice_height: 0.5 * (w[0] + w[1]),
            })
            .collect();
        let diagnostics = layers
            .iter()
            .map(|_| LayerDiagnostics {
                cut: CutAt::Middle,
                limiting_sample: None,
                admissible_thickness: 0.0,
                deviation: WallDeviation::default(),
                worst_sample: None,
                wrong_side: 0.0,
                mixed_facing: false,
            })
            .collect();
        LayerPlan {
            layers,
            diagnostics,
            cusp: 0.1,
            containment: Containment::Mid,
            max_cusp: 0.0,
            max_wrong_side: 0.0,
            cusp_violations: 0,
            containment_violations: 0,
            greedy_layers: 0,
            splits: 0,
            samples_used: 0,
            samples_outside_range: 0,
        }
    }

    fn thicknesses(plan: &LayerPlan) -> Vec<Real> {
        plan.layers.iter().map(PlannedLayer::thickness).collect()
    }

    #[test]
    fn the_first_layer_takes_the_thin_layers_below_it() {
        let mut plan = plan_of(&[0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.4, 0.6]);
        with_first_layer(&mut plan, 0.2, 0.05, 0.3);
        let t = thicknesses(&plan);
        assert!((t[0] - 0.2).abs() < 1e-12, "{t:?}");
        assert!((plan.layers.last().unwrap().top - 0.6).abs() < 1e-12);
        assert!(
            t.iter().all(|&x| (0.05 - 1e-12..=0.3 + 1e-12).contains(&x)),
            "{t:?}"
        );
        for l in &plan.layers {
            assert!((l.slice_height - 0.5 * (l.bottom + l.top)).abs() < 1e-12);
        }
        assert_eq!(plan.diagnostics.len(), plan.layers.len());
        // A boundary just above the first layer: the thin remainder merges upwards.
        let mut plan = plan_of(&[0.0, 0.1, 0.21, 0.5]);
        with_first_layer(&mut plan, 0.2, 0.05, 0.3);
        let t = thicknesses(&plan);
        assert!(
            (t[0] - 0.2).abs() < 1e-12 && (t[1] - 0.3).abs() < 1e-12,
            "{t:?}"
        );
    }

    #[test]
    fn steps_are_whole_and_within_the_limits() {
        let mut plan = plan_of(&[1.0, 1.07, 1.19, 1.26, 1.5, 1.713]);
        snap_to_steps(&mut plan, 0.04, 0.05, 0.3);
        for l in &plan.layers {
            let n = (l.thickness() / 0.04).round();
            assert!((l.thickness() - n * 0.04).abs() < 1e-9, "{}", l.thickness());
            assert!(l.thickness() >= 0.05 && l.thickness() <= 0.3 + 1e-12);
            assert!(((l.bottom - 1.0) / 0.04 - ((l.bottom - 1.0) / 0.04).round()).abs() < 1e-6);
        }
        assert!(plan.layers.last().unwrap().top >= 1.713 - 1e-12);
    }
}
