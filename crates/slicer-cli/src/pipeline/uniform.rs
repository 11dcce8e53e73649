//! The uniform stack an adaptive plan is compared with: the thickest uniform layers whose
//! cusp, *measured* on the MLS surface as every adaptive layer's is, meets the bound.
//!
//! The planner's own figure ([`LayerPlan::max_cusp`](crate::LayerPlan)) is its model's
//! cusp (each sample's osculating circle), which the measurement can put well over or
//! under: compared in that model, the bunny along z needs 68 uniform layers "for the
//! same cusp" where uniform layers meet the measured bound only from about 98. So the
//! comparison slices uniform stacks for real and measures them ([`uniform_for_bound`]).

use mls_core::{MlsSurface, Real};

use crate::error::Error;
use crate::model::Layer;
use crate::options::{Method, SliceOptions};
use crate::progress::Progress;
use crate::verify::MEASURE_TOLERANCE;

/// The most uniform layers tried: past it the comparison gives up (`None`).
const MAX_UNIFORM_LAYERS: usize = 1 << 16;

/// A uniform stack that meets the cusp bound as measured ([`uniform_for_bound`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformStack {
    /// Its layers.
    pub layers: usize,
    /// Their thickness (input units).
    pub thickness: Real,
    /// Its largest cusp measured on the surface: at most the bound (to
    /// [`MEASURE_TOLERANCE`] of it).
    pub measured_cusp: Real,
    /// How many uniform stacks were sliced to find it.
    pub trials: usize,
}

/// Passes on only the caller's cancellation: the trial slices' stages and layers are not
/// the caller's run.
struct CancelOnly<'a>(&'a dyn Progress);

impl Progress for CancelOnly<'_> {
    fn cancelled(&self) -> bool {
        self.0.cancelled()
    }
}

/// The thickest uniform stack over the adaptive stack `adaptive`'s range (its first
/// layer's bottom to its last one's top) whose largest cusp, measured on `surface` as the
/// slicer measures every layer, is within `opts`'s bound δ (to
/// [`MEASURE_TOLERANCE`] of it): the figure to put beside the
/// adaptive layer count. Each candidate is sliced with `opts` (containment, chord, …) but
/// uniform layers, and measured.
///
/// The search starts from the adaptive count and follows the measured cusp (a flat face's
/// cusp grows linearly with the thickness: from `n` layers measured at `δ'`, `n δ'/δ` are
/// tried next), then narrows the bracket by that law and by bisection where the law did not
/// halve it (a few slices where flat faces set the count, as they do: 3–5 on a sphere). The measured cusp is not strictly monotone in the count (a layer boundary
/// can fall on a flat face at one count and not at the next), so this is the bisection's
/// answer over the counts it tried, not a proven minimum.
///
/// `None` where nothing is measured (the projection method), `adaptive` is empty, or no
/// count up to 65 536 meets the bound.
///
/// # Errors
/// Those of [`slice()`](crate::slice()) (cancellation among them).
pub fn uniform_for_bound(
    surface: &MlsSurface,
    opts: &SliceOptions,
    adaptive: &[Layer],
    progress: &dyn Progress,
) -> Result<Option<UniformStack>, Error> {
    let (Some(first), Some(last)) = (adaptive.first(), adaptive.last()) else {
        return Ok(None);
    };
    let height = last.top - first.bottom;
    if opts.method != Method::Mls || !(height > 0.0) {
        return Ok(None);
    }
    let cusp = opts.plan.cusp;
    let bound = cusp * (1.0 + MEASURE_TOLERANCE);
    let quiet = CancelOnly(progress);
    let mut trials = 0;
    // The stack of `n` layers: its measured cusp (infinite where a layer was not measured).
    let mut probe = |n: usize| -> Result<UniformStack, Error> {
        #[allow(clippy::cast_precision_loss)] // n ≤ 2^16
        let t = height / n as Real;
        let mut o = *opts;
        o.plan = o
            .plan
            .with_uniform(Some(t))
            .with_layer_limits(t.min(o.plan.layer_min), t.max(o.plan.layer_max));
        let (result, _) = crate::slice(surface, &o, &quiet)?;
        trials += 1;
        let measured = result.layers.iter().try_fold(0.0 as Real, |worst, l| {
            l.measured.map(|m| worst.max(m.cusp))
        });
        Ok(UniformStack {
            layers: result.layers.len(),
            thickness: t,
            measured_cusp: measured.unwrap_or(Real::INFINITY),
            trials,
        })
    };
    // The count the linear law of a flat face puts at the bound from a stack of `n` layers
    // measured at `c` (the cusp ∝ thickness ∝ 1/n).
    let law = |n: usize, c: Real| {
        #[allow(clippy::cast_precision_loss, clippy::cast_possible_truncation)]
        #[allow(clippy::cast_sign_loss)] // a positive count ≤ 2^19
        let at = ((n as Real) * (c / bound).min(8.0)).ceil() as usize;
        at
    };
    // Upwards from the adaptive count until a stack meets the bound.
    let (mut lo, mut hi) = (0usize, adaptive.len().max(1));
    let mut lo_cusp = Real::INFINITY;
    let mut best = loop {
        let stack = probe(hi)?;
        if stack.measured_cusp <= bound {
            break stack;
        }
        (lo, lo_cusp) = (hi, stack.measured_cusp);
        hi = if stack.measured_cusp.is_finite() {
            law(hi, stack.measured_cusp)
        } else {
            2 * hi
        }
        .max(hi + 1);
        if hi > MAX_UNIFORM_LAYERS {
            return Ok(None);
        }
    };
    // Then the bracket (lo fails, hi meets the bound): the law's count from the last
    // failure, and bisection after a step of the law that did not halve the bracket
    // (where the cusp grows slower than linearly: a curved wall's square law).
    let mut by_law = lo > 0 && lo_cusp.is_finite();
    while hi - lo > 1 {
        let width = hi - lo;
        let mid = if by_law {
            law(lo, lo_cusp).clamp(lo + 1, hi - 1)
        } else {
            lo + width / 2
        };
        let stack = probe(mid)?;
        if stack.measured_cusp <= bound {
            hi = mid;
            best = stack;
        } else {
            (lo, lo_cusp) = (mid, stack.measured_cusp);
        }
        by_law = if by_law {
            2 * (hi - lo) <= width
        } else {
            lo > 0 && lo_cusp.is_finite()
        };
    }
    best.trials = trials;
    Ok(Some(best))
}

#[cfg(test)]
mod tests {
    use mls_core::{SurfaceOptions, Vec3, synth};

    use super::*;
    use crate::plan::PlanOptions;
    use crate::progress::Silent;

    /// A sphere's adaptive stack, and the uniform stack of the same measured bound.
    #[test]
    fn the_uniform_stack_meets_the_measured_bound_and_one_layer_fewer_does_not() {
        let cloud = synth::sphere(3000, 1.0, synth::Sampling::QuasiUniform);
        let surface = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.15)).unwrap();
        let plan = PlanOptions::default()
            .with_cusp(0.01)
            .with_layer_limits(0.02, 0.2);
        let opts = SliceOptions::new(Vec3::Z, plan, 0.005);
        let (adaptive, _) = crate::slice(&surface, &opts, &Silent).unwrap();
        let stack = uniform_for_bound(&surface, &opts, &adaptive.layers, &Silent)
            .unwrap()
            .unwrap();
        let bound = 0.01 * (1.0 + MEASURE_TOLERANCE);
        assert!(stack.measured_cusp <= bound, "{stack:?}");
        // Flat poles: uniform layers need more than the adaptive ones.
        assert!(stack.layers > adaptive.layers.len(), "{stack:?}");
        // The stack of one layer fewer over the same range is over the bound.
        let height = adaptive.layers.last().unwrap().top - adaptive.layers[0].bottom;
        #[allow(clippy::cast_precision_loss)]
        let t = height / (stack.layers - 1) as Real;
        let mut fewer = opts;
        fewer.plan = fewer
            .plan
            .with_uniform(Some(t))
            .with_layer_limits(t.min(0.02), t.max(0.2));
        let (result, _) = crate::slice(&surface, &fewer, &Silent).unwrap();
        let worst = result
            .layers
            .iter()
            .map(|l| l.measured.unwrap().cusp)
            .fold(0.0, Real::max);
        assert!(worst > bound, "{} layers: {worst}", result.layers.len());
        assert!(stack.trials >= 2, "{stack:?}");
    }

    #[test]
    fn nothing_to_compare_gives_none() {
        let cloud = synth::sphere(500, 1.0, synth::Sampling::QuasiUniform);
        let surface = MlsSurface::new(cloud, &SurfaceOptions::default()).unwrap();
        let opts = SliceOptions::new(Vec3::Z, PlanOptions::default(), 0.005);
        assert_eq!(
            uniform_for_bound(&surface, &opts, &[], &Silent).unwrap(),
            None
        );
    }
}
