//! One FDM layer: compensation, perimeters, skins and infill of every island, and its
//! open contours as single lines.

use mls_core::Real;

use super::anchors::LayerStyle;
use super::bridges::{BRIDGE_EXTRA_SPACING, Bridge};
use super::compensation::{JOIN, Section, compensate};
use super::extrusion::spacing;
use super::infill::{Zigzag, connected, rectilinear};
use super::limits::FdmOptions;
use super::perimeters::perimeters;
use super::skins::Cover;
use super::thin_walls::{
    MIN_THIN_FRACTION, filling_width, mean_width, middle_loop, ring_width, thin_ring, thin_wall,
    thin_width, tip_line,
};
use super::toolpath::{PathRole, ProcessStats, Toolpath};
use super::travel::IslandPaths;
use crate::polygon::{Point2, Polygon, PolygonError, Region};

/// Joins of infill lines may be this many line spacings long.
pub const MAX_JOIN_SPACINGS: Real = 3.0;

/// Anchored sparse infill is connected along its boundary by arcs up to this many line
/// spacings long ([`connected`]; 11 mm at the default 20%, PrusaSlicer's
/// `infill_anchor_max` is 12 mm).
pub const MAX_ANCHOR_SPACINGS: Real = 5.0;

/// Anchored infill denser than this keeps straight joins: an arc along the boundary runs
/// where the lines' ends already fill, which dense lines would overfill.
pub const MAX_CONNECTED_DENSITY: Real = 0.5;

/// A layer's paths by island (unordered) and what was counted.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LayerWork {
    /// The islands' paths, class by class in print order.
    pub islands: Vec<IslandPaths>,
    /// Counts of this layer.
    pub stats: ProcessStats,
}

/// Zigzags as paths; `extrude_joins` false makes the joins travel moves.
fn paths(role: PathRole, width: Real, zigzags: Vec<Zigzag>, extrude_joins: bool) -> Vec<Toolpath> {
    zigzags
        .into_iter()
        .map(|z| Toolpath {
            role,
            closed: false,
            width,
            points: z.points,
            travel: if extrude_joins { Vec::new() } else { z.joins },
        })
        .collect()
}

/// Gaps narrower than this fraction of the line width get no gap fill (slivers at corners).
pub const MIN_GAP_FRACTION: Real = 0.25;

/// Gap fill (PrusaSlicer's): one line down the middle of each gap between perimeters
/// ([`super::Perimeters::gaps`]), see [`gap_line`].
fn gap_fill(gaps: &Region, width: Real, height: Real) -> Vec<Toolpath> {
    gaps.polygons()
        .iter()
        .filter_map(|p| gap_line(p, width, height))
        .collect()
}

/// One gap-fill line for `p` (a gap between perimeters, or a band of infill too narrow for
/// infill lines): down its middle, as wide as fills it in a layer `height` high, an inner
/// wall — where `p` is a strip from [`MIN_GAP_FRACTION`] to 1.5 line `width`s wide on
/// average and longer than two widths. Wider gaps (two lines' worth) and gaps whose
/// centre line is no strip's (longer than the gap's area over its width: a gap that curls
/// or branches) get none.
fn gap_line(p: &Polygon, width: Real, height: Real) -> Option<Toolpath> {
    let w = mean_width(p);
    if !(MIN_GAP_FRACTION * width..=1.5 * width).contains(&w) || p.area() < 2.0 * width * w {
        return None;
    }
    let mut path = thin_wall(p, w)?;
    // A strip's centre line is shorter than the strip; one much longer is not a strip's
    // (a gap that curls or branches): left out rather than overfilled.
    if path.length() * w > 1.1 * p.area() {
        return None;
    }
    path.role = PathRole::WallInner;
    path.width = filling_width(w, height);
    Some(path)
}

/// One closed gap-fill line for `p`, a ring (one hole) from [`MIN_GAP_FRACTION`] to 1.5
/// line `width`s wide on average ([`ring_width`]): its [`middle_loop`], as wide as fills it.
fn ring_line(p: &Polygon, width: Real, height: Real) -> Result<Option<Toolpath>, PolygonError> {
    let w = ring_width(p);
    if !(MIN_GAP_FRACTION * width..=1.5 * width).contains(&w) {
        return Ok(None);
    }
    Ok(middle_loop(p)?.map(|points| Toolpath {
        role: PathRole::WallInner,
        closed: true,
        width: filling_width(w, height),
        points,
        travel: Vec::new(),
    }))
}

fn open_line(width: Real, points: Vec<Point2>) -> Toolpath {
    Toolpath {
        role: PathRole::OpenLine,
        closed: false,
        width,
        points,
        travel: Vec::new(),
    }
}

/// The FDM paths of layer `index` (`height` mm thick) of `section`, where `cover` is what
/// the layers around it cover (the rest is skin).
///
/// # Errors
/// A polygon operation's refusal (non-finite data).
pub fn fdm_layer(
    section: &Section,
    cover: &Cover,
    height: Real,
    index: usize,
    o: &FdmOptions,
) -> Result<LayerWork, PolygonError> {
    fdm_layer_styled(section, cover, height, index, o, LayerStyle::PLAIN, &[])
}

/// [`fdm_layer`] with the sparse infill drawn as `style` says
/// ([`super::fdm_layer_with`]), and the solid area within reach of `bridges` printed as
/// bridge lines ([`super::find_bridges`]) instead of skin or infill.
///
/// # Errors
/// As [`fdm_layer`].
pub(super) fn fdm_layer_styled(
    section: &Section,
    cover: &Cover,
    height: Real,
    index: usize,
    o: &FdmOptions,
    style: LayerStyle,
    bridges: &[Bridge],
) -> Result<LayerWork, PolygonError> {
    let width = o.line_width;
    let s = spacing(width, height);
    let comp = compensate(&section.region, 0.5 * width)?;
    let mut stats = ProcessStats {
        islands: section.region.polygons().len(),
        dropped_features: comp.dropped,
        dropped_area: comp.dropped_area,
        open_lines: section.open.len(),
        ..ProcessStats::default()
    };
    let turn = if index % 2 == 1 { 90.0 } else { 0.0 };
    let angle = (o.infill_angle + turn).to_radians();
    let mut islands = Vec::with_capacity(comp.islands.len() + section.open.len());
    if style.thin_walls {
        // Islands narrower than a line: a thin wall where one fits, instead of nothing.
        for p in section.region.polygons() {
            let w = mean_width(p);
            if comp.islands.iter().any(|i| i.nominal == *p) {
                continue;
            }
            // Narrower still: a tip, built as one thin line rather than lost.
            let path = if w < MIN_THIN_FRACTION * width {
                tip_line(p, width)
            } else {
                thin_wall(p, w).map(|mut path| {
                    path.width = filling_width(w, height);
                    path
                })
            };
            if let Some(path) = path {
                stats.dropped_features = stats.dropped_features.saturating_sub(1);
                stats.dropped_area = (stats.dropped_area - p.area()).max(0.0);
                islands.push(vec![vec![path]]);
            }
        }
    }
    for island in &comp.islands {
        if style.thin_walls
            && let Some(w) = thin_width(&island.nominal, island.compensated.polygons(), width)
            && let Some(mut path) = thin_wall(&island.nominal, w)
        {
            path.width = filling_width(w, height);
            islands.push(vec![vec![path]]);
            continue;
        }
        if style.thin_walls {
            let ring = thin_ring(
                &island.nominal,
                island.compensated.polygons(),
                width,
                s,
                height,
            )?;
            if !ring.is_empty() {
                islands.push(vec![ring]);
                continue;
            }
        }
        let per = perimeters(&island.compensated, o.perimeters, width, s)?;
        let (mut sparse, skin) = cover.split(&per.inside);
        // Skin slivers narrower than a line on average (2 × area / perimeter: the bands a
        // slope leaves between a layer and the ones above) take no solid lines; they stay
        // in the sparse infill.
        let kept = skin.filtered(|p| 2.0 * p.area() >= s * p.perimeter());
        if kept.polygons().len() != skin.polygons().len() {
            sparse = per.inside.difference(&kept);
        }
        let mut skin = kept;
        let mut bridge_lines = Vec::new();
        for b in bridges {
            let here = per.inside.intersection(&b.area);
            if here.is_empty() {
                continue;
            }
            skin = skin.difference(&here);
            sparse = sparse.difference(&here);
            // Round threads a nozzle wide, a little apart (PrusaSlicer's bridge flow),
            // joined by travel (a join over air would sag).
            let d = o.nozzle + BRIDGE_EXTRA_SPACING;
            bridge_lines.extend(paths(
                PathRole::Bridge,
                o.nozzle,
                rectilinear(&here, b.angle, d, MAX_JOIN_SPACINGS * d)?,
                false,
            ));
        }
        let mut gap_fill = if style.thin_walls {
            gap_fill(&per.gaps, width, height)
        } else {
            Vec::new()
        };
        // Bands of infill under 1.5 lines wide (a thin wall's inside, between its inner
        // perimeters): one line filling each, as gap fill, not dashes of sparse infill.
        if style.thin_walls && !sparse.is_empty() {
            let mut filled = Vec::new();
            for p in sparse.polygons() {
                let line = match p.holes.len() {
                    0 => gap_line(p, width, height),
                    1 => ring_line(p, width, height)?,
                    _ => None,
                };
                if let Some(line) = line {
                    gap_fill.push(line);
                    filled.push(p.clone());
                }
            }
            if !filled.is_empty() {
                sparse = sparse.difference(&Region::from_polygons(&filled)?);
            }
        }
        stats.skin_area += skin.area();
        stats.fill_area += sparse.area();
        let mut classes: IslandPaths = per.levels.into_iter().rev().collect();
        if !gap_fill.is_empty() {
            classes.push(gap_fill);
        }
        if !bridge_lines.is_empty() {
            classes.push(bridge_lines);
        }
        // Lines are joined by travel inside the part (no retraction), not by extruded
        // joins: a join runs in the strip its lines' ends already fill, so extruding it
        // would overfill narrow regions (a 0.7 mm band of solid infill by half) and make
        // the density wrong.
        classes.push(paths(
            PathRole::Skin,
            width,
            rectilinear(&skin, angle, s, MAX_JOIN_SPACINGS * s)?,
            false,
        ));
        if o.infill > 0.0 {
            let d = s / o.infill;
            // With an overlap, the lines reach into the innermost wall (not into the skin).
            let lines = if style.overlap > 0.0 && !sparse.is_empty() {
                &sparse.offset(style.overlap, JOIN)?.difference(&skin)
            } else {
                &sparse
            };
            let zigzags = if style.anchors && o.infill <= MAX_CONNECTED_DENSITY {
                connected(lines, angle, d, MAX_ANCHOR_SPACINGS * d)
            } else {
                rectilinear(lines, angle, d, MAX_JOIN_SPACINGS * d)?
            };
            classes.push(paths(PathRole::Fill, width, zigzags, style.anchors));
        }
        islands.push(classes);
    }
    for line in &section.open {
        islands.push(vec![vec![open_line(width, line.clone())]]);
    }
    Ok(LayerWork { islands, stats })
}
