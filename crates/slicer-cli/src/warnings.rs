//! The warnings of a run ([`SliceWarning`]): what may make its result unfit for use,
//! found from the cloud's shape ([`mls_core::CloudShape`]) and the run's figures.
//!
//! | kind | when |
//! |---|---|
//! | [`WarningKind::NoClosedContour`] | no layer has a closed contour |
//! | [`WarningKind::NotASurface`] | ≥ [`NOT_A_SURFACE_FRACTION`] of the neighbourhoods have a PCA surface variation above [`mls_core::SCATTERED_VARIATION`] |
//! | [`WarningKind::FlatPatch`] | every point is within [`FLAT_DEVIATION`] spacings of one plane |
//! | [`WarningKind::DroppedSamples`] | a planning sample did not reach the surface |
//! | [`WarningKind::CuspOverBound`] | a layer's measured cusp is over the bound after splitting |
//! | [`WarningKind::ContainmentViolated`] | a layer lies on the side the containment forbids |

use mls_core::{MlsSurface, Real, SCATTERED_VARIATION};

use crate::model::{Containment, ResultParams, SliceStats, SliceWarning, WarningKind};

/// Fraction of scattered neighbourhoods from which a cloud is said not to look like a
/// surface ("nearly everywhere").
pub const NOT_A_SURFACE_FRACTION: Real = 0.8;

/// Largest distance from the best-fit plane, in point spacings, of a cloud said to be flat.
pub const FLAT_DEVIATION: Real = 0.01;

/// The warnings of a run on `surface` with these figures, in the order of the table above.
#[must_use]
pub(crate) fn collect(
    surface: &MlsSurface,
    stats: &SliceStats,
    params: &ResultParams,
) -> Vec<SliceWarning> {
    let mut out = Vec::new();
    let mut warn = |kind, message: String| out.push(SliceWarning { kind, message });
    if stats.contours == stats.open_contours {
        warn(
            WarningKind::NoClosedContour,
            format!(
                "no closed contour in {} layer(s) ({} open): nothing bounds an area, this is \
                 not a part that can be built",
                stats.layers, stats.open_contours
            ),
        );
    }
    let shape = surface.cloud_shape();
    if shape.scattered_fraction >= NOT_A_SURFACE_FRACTION {
        warn(
            WarningKind::NotASurface,
            format!(
                "the cloud does not look like a surface: the PCA surface variation of {:.0}% \
                 of its neighbourhoods is above {SCATTERED_VARIATION} (median {:.3}; a \
                 scanned surface has about 0.003, a noisy one up to 0.03)",
                100.0 * shape.scattered_fraction,
                shape.median_variation
            ),
        );
    }
    if shape.plane_deviation <= FLAT_DEVIATION {
        warn(
            WarningKind::FlatPatch,
            format!(
                "the cloud is flat: every point lies within {:.1e} point spacings of one \
                 plane, a sheet with no inside; its slices are open lines",
                shape.plane_deviation
            ),
        );
    }
    if stats.samples_dropped > 0 {
        #[allow(clippy::cast_precision_loss)] // counts
        let percent =
            100.0 * stats.samples_dropped as Real / (stats.samples + stats.samples_dropped) as Real;
        warn(
            WarningKind::DroppedSamples,
            format!(
                "{} of {} planning samples ({percent:.2}%) found no surface near their point \
                 and were left out of the plan (isolated points, or the edge of the data)",
                stats.samples_dropped,
                stats.samples + stats.samples_dropped
            ),
        );
    }
    if stats.cusp_violations > 0 {
        warn(
            WarningKind::CuspOverBound,
            format!(
                "{} layer(s) over the cusp bound {:.4e} as measured on the surface (largest \
                 {:.4e}): {}",
                stats.cusp_violations,
                params.cusp,
                stats.measured.map_or(0.0, |m| m.cusp),
                if params.uniform.is_some() {
                    "uniform layers are not split"
                } else {
                    "they are at the thinnest layer allowed (--layer-min)"
                }
            ),
        );
    }
    if stats.containment_violations > 0 {
        let side = match params.containment {
            Containment::Excess => "inside the surface (excess asked)",
            Containment::Deficient => "outside the surface (deficient asked)",
            Containment::Mid => "on the wrong side",
        };
        warn(
            WarningKind::ContainmentViolated,
            format!(
                "{} layer(s) not contained: their walls lie up to {:.4e} {side}; one slice per \
                 layer cannot contain a layer that holds both up- and down-facing surface",
                stats.containment_violations, stats.max_wrong_side
            ),
        );
    }
    out
}
