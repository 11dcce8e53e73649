//! The one-screen summary of a slice, as the `mlsslice` binary prints it.

use std::fmt::Write as _;
use std::path::Path;

use super::Sliced;
use crate::model::{Containment, SliceResult, SliceStats};
use crate::output::Format;
use crate::process::{ProcessKind, Toolpaths};

/// The summary of `sliced`, written as `format` to `path`.
pub(super) fn summary(sliced: &Sliced, format: Format, path: &Path) -> String {
    let r = sliced.result();
    // The stage times as they stand now: the write and the total as measured.
    let mut stats = r.stats.clone();
    let (write, total) = sliced.timings();
    stats.seconds.write = write;
    stats.seconds.total = Some(total);
    let units = sliced.options().units_mm;
    let (h, spacing, duplicates) = match (sliced.surface(), sliced.slabs()) {
        (Some(s), _) => (s.h(), s.spacing(), s.duplicates_removed()),
        (None, Some(slabs)) => (r.params.h, slabs.spacing, slabs.duplicates_removed),
        (None, None) => (r.params.h, f64::NAN, 0),
    };
    let mut summary = layers_summary(r, &stats, (h, spacing), units, format, path);
    if let (Some(tp), Some(seconds)) = (sliced.toolpaths(), sliced.toolpath_seconds()) {
        process_summary(&mut summary, tp, &stats, seconds);
    }
    if duplicates > 0 {
        let _ = writeln!(
            summary,
            "  duplicates        {duplicates} exact copies of points merged into one each"
        );
    }
    if let Some(slabs) = sliced.slabs() {
        crate::slab::summary_lines(&mut summary, slabs);
    }
    if let Some(o) = sliced.outliers() {
        let _ = writeln!(
            summary,
            "  outliers          {} of {} points removed (mean neighbour distance > {:.4e})",
            o.removed,
            o.kept + o.removed,
            o.threshold
        );
    }
    if let Some(w) = sliced.units_warning() {
        let _ = writeln!(summary, "  {w}");
    }
    summary
}

/// The one-screen summary printed after a slice.
fn layers_summary(
    r: &SliceResult,
    stats: &SliceStats,
    (h, spacing): (f64, f64),
    units: f64,
    format: Format,
    path: &std::path::Path,
) -> String {
    let mut s = String::new();
    let thick = r.layers.iter().map(|l| l.thickness);
    let (tmin, tmax) = thick.fold((f64::INFINITY, 0.0_f64), |(a, b), t| (a.min(t), b.max(t)));
    let closed = stats.contours - stats.open_contours;
    let _ = writeln!(
        s,
        "mlsslice: {} points → {} layers, written as {format} to {}",
        stats.points_in,
        stats.layers,
        path.display()
    );
    let _ = writeln!(s, "  h                 {h:.4e} (spacing {spacing:.4e})");
    let _ = writeln!(
        s,
        "  contours          {} ({closed} closed, {} open)",
        stats.contours, stats.open_contours
    );
    let _ = writeln!(s, "  contour points    {}", stats.contour_points);
    let _ = writeln!(s, "  layer thickness   {tmin:.4e} … {tmax:.4e}");
    if stats.unsmoothed_layers > 0 {
        let step = r
            .layers
            .windows(2)
            .skip(1)
            .map(|w| (w[1].thickness - w[0].thickness).abs())
            .fold(0.0_f64, f64::max);
        let _ = writeln!(
            s,
            "  layer steps       {:.4} mm max between neighbours (the first layer aside); {} layers, {} before smoothing; {} step(s) over the bound",
            step * units,
            stats.layers,
            stats.unsmoothed_layers,
            stats.layer_steps_over
        );
    }
    let _ = writeln!(
        s,
        "  chord error       {:.4e} max (bound {:.4e})",
        stats.max_chord_error, r.params.chord
    );
    match stats.measured {
        Some(m) => {
            let _ = writeln!(
                s,
                "  cusp              {:.4e} max measured on the surface (bound {:.4e}; {} layer(s) over it, {} split, {} run(s) restacked; planner's model {:.4e})",
                m.cusp,
                r.params.cusp,
                stats.cusp_violations,
                stats.splits,
                stats.restacked,
                stats.max_cusp
            );
        }
        None => {
            let _ = writeln!(
                s,
                "  cusp              not measured (projection method); planner's model {:.4e} (bound {:.4e})",
                stats.max_cusp, r.params.cusp
            );
        }
    }
    let containment = match r.params.containment {
        Containment::Mid => None,
        Containment::Excess => Some(("excess", "inside")),
        Containment::Deficient => Some(("deficient", "outside")),
    };
    if let (Some((mode, side)), Some(_)) = (containment, stats.measured) {
        let verdict = if stats.containment_violations == 0 {
            "every layer contained".to_string()
        } else {
            format!(
                "{} layer(s) not contained, up to {:.4e} {side} the surface",
                stats.containment_violations, stats.max_wrong_side
            )
        };
        let _ = writeln!(
            s,
            "  containment       {mode} (union/intersection of the sections over each layer): {verdict}; {} open contour(s) in {} layer(s) bound no area and are not contained",
            stats.uncontained_contours, stats.open_layers
        );
    }
    let _ = writeln!(
        s,
        "  planning samples  {} ({} dropped)",
        stats.samples, stats.samples_dropped
    );
    let times: Vec<String> = stats
        .seconds
        .stages()
        .iter()
        .filter_map(|(k, v)| v.map(|v| format!("{k} {v:.3}")))
        .collect();
    let _ = writeln!(s, "  seconds           {}", times.join(", "));
    s
}

/// The process stage's lines of the summary.
fn process_summary(s: &mut String, tp: &Toolpaths, stats: &SliceStats, seconds: f64) {
    let st = &tp.stats;
    let (hmin, hmax) = tp
        .layers
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(a, b), l| {
            (a.min(l.height), b.max(l.height))
        });
    let _ = writeln!(
        s,
        "  process           {}: {} layers {hmin:.3} … {hmax:.3} mm, {} islands, {:.0} mm of paths ({:.3} s, {:.0}% of the contours' time)",
        tp.process,
        tp.layers.len(),
        st.islands,
        st.path_length,
        seconds,
        100.0 * seconds / stats.seconds.contours.unwrap_or(f64::NAN).max(1e-9)
    );
    if let (Some([lo, hi]), Some([dlo, dhi])) = (stats.extremes, stats.data_extremes) {
        let _ = writeln!(
            s,
            "  extremes          the surface from {lo:.6} to {hi:.6} along the axis, climbed (the points: {dlo:.6} to {dhi:.6}): {:.3} mm tall, z = 0 at its lowest point",
            (hi - lo) * tp.units_mm
        );
    }
    if tp.process == ProcessKind::Fdm {
        let _ = writeln!(
            s,
            "  skins / infill    {:.0} mm² solid skin, {:.0} mm² sparse infill over all layers",
            st.skin_area, st.fill_area
        );
    } else {
        let _ = writeln!(s, "  hatches           {} segments", st.hatches);
    }
    if tp.process == ProcessKind::Fdm {
        overhang_summary(s, st);
    }
    let _ = writeln!(
        s,
        "  holes closed      {} outline(s) closed across the scan's holes by {} bridge(s), {:.1} mm long: {:.2} mm² of hole spanned",
        st.holes_closed, st.hole_bridges, st.hole_bridge_length, st.hole_area
    );
    let _ = writeln!(
        s,
        "  open contours     {} written as single lines (not offset)",
        st.open_lines
    );
    let _ = writeln!(
        s,
        "  dropped features  {} islands narrower than the line width ({:.3} mm² in all)",
        st.dropped_features, st.dropped_area
    );
    if st.empty_layers > 0 {
        let _ = writeln!(
            s,
            "  empty layers      {} (nothing to build)",
            st.empty_layers
        );
    }
}

/// The overhang lines of the summary (issue 30).
fn overhang_summary(s: &mut String, st: &crate::process::ProcessStats) {
    let share = |a: f64| 100.0 * a / st.overhang_area.max(1e-12);
    let _ = writeln!(
        s,
        "  overhangs         {:.0} mm² in {} layers: {:.0} mm² over support ({:.0}%), {:.0} mm² bridged ({} bridges), {:.0} mm² over air",
        st.overhang_area,
        st.overhang_layers,
        st.supported_area,
        share(st.supported_area),
        st.bridged_area,
        st.bridges,
        st.unsupported_area()
    );
    if st.support_length > 0.0 {
        let _ = writeln!(
            s,
            "  supports          {:.0} mm² over the layers, {:.0} mm of lines, {:.0} mm³",
            st.support_area, st.support_length, st.support_volume
        );
    }
}
