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
//! | [`WarningKind::ContainmentViolated`] | a layer lies on the side the containment forbids, or an open contour cannot be contained |
//! | [`WarningKind::MostlyOpen`] | a part to build (`fdm`, `slm`) without `--shell` whose layers are mostly ([`MOSTLY_OPEN`]) open: a scan seen from one side ([`one_sided`]) |
//! | [`WarningKind::UnsupportedOverhang`] | FDM: over [`MIN_WARNED_OVERHANG`] mm² of overhang prints over air ([`overhang_warning`]) |

use mls_core::{MlsSurface, Real, SCATTERED_VARIATION};

use crate::model::{Containment, ResultParams, SliceStats, SliceWarning, WarningKind};

/// Fraction of scattered neighbourhoods from which a cloud is said not to look like a
/// surface ("nearly everywhere").
pub const NOT_A_SURFACE_FRACTION: Real = 0.8;

/// Share of a run's layers holding an open contour from which its scan is taken for one
/// seen from one side ([`WarningKind::MostlyOpen`]), whose sections the process stage then
/// does not close across holes (a side is no hole).
pub const MOSTLY_OPEN: Real = 0.5;

/// Whether `open_layers` of `layers` are mostly open ([`MOSTLY_OPEN`]).
#[must_use]
pub fn mostly_open(open_layers: usize, layers: usize) -> bool {
    #[allow(clippy::cast_precision_loss)] // counts
    let share = open_layers as Real / layers.max(1) as Real;
    layers > 0 && share > MOSTLY_OPEN
}

/// Adds the [`WarningKind::MostlyOpen`] warning to `stats` of a part to build whose traced
/// layers hold `open_layers` with an open contour, when they are mostly open.
pub(crate) fn one_sided(stats: &mut SliceStats, open_layers: usize) {
    if mostly_open(open_layers, stats.layers) {
        stats.warnings.push(SliceWarning {
            kind: WarningKind::MostlyOpen,
            message: format!(
                "{open_layers} of {} layers are open lines ({} of {} contours open): a scan \
                 seen from one side has no inside to fill, so they print as single lines; \
                 --shell MM prints the surface as a solid MM thick",
                stats.layers, stats.open_contours, stats.contours
            ),
        });
    }
}

/// Largest distance from the best-fit plane, in point spacings, of a cloud said to be flat.
pub const FLAT_DEVIATION: Real = 0.01;

/// Overhang over air below which no warning is given, mm² (and, with supports, below
/// [`MIN_WARNED_SHARE`] of the overhang).
pub const MIN_WARNED_OVERHANG: Real = 1.0;

/// With supports, the share of the overhang left over air below which no warning is given.
pub const MIN_WARNED_SHARE: Real = 0.05;

/// The overhang statistics of FDM toolpaths ([`crate::SliceStats::overhangs`]).
#[must_use]
pub fn overhang_stats(t: &crate::process::Toolpaths) -> crate::model::OverhangStats {
    let s = &t.stats;
    let per_layer = t
        .layers
        .iter()
        .map(|l| {
            l.overhang
                .iter()
                .map(|r| crate::polygon::signed_area(r))
                .sum::<Real>()
        })
        .collect();
    crate::model::OverhangStats {
        area: s.overhang_area,
        supported_area: s.supported_area,
        bridged_area: s.bridged_area,
        unsupported_area: s.unsupported_area(),
        layers: s.overhang_layers,
        bridges: s.bridges,
        support_area: s.support_area,
        support_length: s.support_length,
        support_volume: s.support_volume,
        per_layer,
    }
}

/// The warning of overhangs that print over air: without supports, any over
/// [`MIN_WARNED_OVERHANG`] mm², naming `--supports`; with them, what they leave over air
/// when it is over that and over [`MIN_WARNED_SHARE`] of the overhang.
#[must_use]
pub fn overhang_warning(
    o: &crate::model::OverhangStats,
    s: &crate::process::SupportOptions,
) -> Option<SliceWarning> {
    use crate::process::SupportMode;
    let air = o.unsupported_area;
    if air < MIN_WARNED_OVERHANG {
        return None;
    }
    let message = match s.mode {
        SupportMode::None => format!(
            "{air:.0} mm² of overhang in {} layer(s) prints over air (walls leaning out more \
             than {}° from vertical, --support-angle): add --supports buildplate or --supports \
             everywhere",
            o.layers, s.angle
        ),
        mode => {
            if air < MIN_WARNED_SHARE * o.area {
                return None;
            }
            let why = if mode == SupportMode::Buildplate {
                "supports from the bed cannot reach it past the part (--supports everywhere \
                 would)"
            } else {
                "within the supports' gaps to the part, or too close to the bed"
            };
            format!(
                "{air:.0} mm² of {:.0} mm² of overhang ({:.0}%) prints over air with --supports \
                 {mode}: {why}",
                o.area,
                100.0 * air / o.area.max(1e-12)
            )
        }
    };
    Some(SliceWarning {
        kind: WarningKind::UnsupportedOverhang,
        message,
    })
}

/// The warnings of a run on `surface` with these figures, in the order of the table above.
#[must_use]
pub(crate) fn collect(
    surface: &MlsSurface,
    stats: &SliceStats,
    params: &ResultParams,
) -> Vec<SliceWarning> {
    collect_with(shape_warnings(surface), stats, params)
}

/// [`collect`] with the warnings of the cloud's shape found already (those of each slab,
/// for a result joined from slabs).
pub(crate) fn collect_with(
    shape: Vec<SliceWarning>,
    stats: &SliceStats,
    params: &ResultParams,
) -> Vec<SliceWarning> {
    let mut out = Vec::new();
    if stats.contours == stats.open_contours {
        out.push(SliceWarning {
            kind: WarningKind::NoClosedContour,
            message: format!(
                "no closed contour in {} layer(s) ({} open): nothing bounds an area, this is \
                 not a part that can be built",
                stats.layers, stats.open_contours
            ),
        });
    }
    out.extend(shape);
    stats_warnings(&mut out, stats, params);
    out
}

/// The warnings of the cloud's shape: [`WarningKind::NotASurface`], [`WarningKind::FlatPatch`].
pub(crate) fn shape_warnings(surface: &MlsSurface) -> Vec<SliceWarning> {
    let mut out = Vec::new();
    let mut warn = |kind, message: String| out.push(SliceWarning { kind, message });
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
    out
}

/// The warnings of the run's figures, after those of the shape.
fn stats_warnings(out: &mut Vec<SliceWarning>, stats: &SliceStats, params: &ResultParams) {
    let mut warn = |kind, message: String| out.push(SliceWarning { kind, message });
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
                    "they are at the thinnest layer allowed (--layer-min), or on motor steps \
                     (--z-step) or the first layer (--first-layer-height), which are not split"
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
                "{} layer(s) not contained: their walls lie up to {:.4e} {side} (the \
                 outline is built from the sections at the layer's bottom, top and predicted \
                 extrema; an extremum the samples missed, or a layer at --layer-min, can \
                 leave it short)",
                stats.containment_violations, stats.max_wrong_side
            ),
        );
    }
    if stats.uncontained_contours > 0 && params.containment != Containment::Mid {
        warn(
            WarningKind::ContainmentViolated,
            format!(
                "{} open contour(s) cannot be contained: they bound no area (holes or edges \
                 of the scan), so the outline there is the slice's line as traced",
                stats.uncontained_contours
            ),
        );
    }
}

#[cfg(test)]
mod tests {
    use mls_core::{MlsSurface, SurfaceOptions, synth};

    use super::*;

    fn params(containment: Containment) -> ResultParams {
        ResultParams {
            containment,
            cusp: 0.01,
            ..ResultParams::default()
        }
    }

    #[test]
    fn layers_on_the_wrong_side_warn_with_their_depth() {
        let cloud = synth::sphere(2000, 1.0, synth::Sampling::QuasiUniform);
        let surface = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.2)).unwrap();
        let stats = SliceStats {
            layers: 10,
            contours: 10,
            containment_violations: 2,
            max_wrong_side: 3.5e-3,
            ..SliceStats::default()
        };
        let w = collect(&surface, &stats, &params(Containment::Excess));
        let found: Vec<_> = w
            .iter()
            .filter(|w| w.kind == WarningKind::ContainmentViolated)
            .collect();
        assert_eq!(found.len(), 1, "{w:?}");
        assert!(
            found[0].message.contains("2 layer(s) not contained"),
            "{}",
            found[0].message
        );
        assert!(
            found[0].message.contains("3.5000e-3 inside"),
            "{}",
            found[0].message
        );
        // Contained: no such warning.
        let clean = SliceStats {
            containment_violations: 0,
            max_wrong_side: 0.0,
            ..stats
        };
        let w = collect(&surface, &clean, &params(Containment::Excess));
        assert!(
            w.iter().all(|w| w.kind != WarningKind::ContainmentViolated),
            "{w:?}"
        );
    }
}
