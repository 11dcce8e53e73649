//! Bridges (issue 30): an overhang that rests on the layer below on both sides of its
//! span is printed as straight lines from one side to the other instead of being
//! supported.
//!
//! [`find_bridges`] tries [`BRIDGE_ANGLES`] directions for every overhang polygon: lines
//! across it, each continued past both of its ends into the layer below (by twice the
//! overhang's reach and a line width). A direction bridges when at least
//! [`BRIDGE_ANCHORED`] of the lines' length is held at both ends; of those, the one whose
//! longest line is shortest wins (the lines run across the shortest span). Spans over
//! [`MAX_BRIDGE_SPAN`] are left to the supports.
//!
//! The layer stage prints the layer's solid area within reach of the bridge as
//! [`super::PathRole::Bridge`] lines in that direction: round threads a nozzle wide,
//! [`BRIDGE_EXTRA_SPACING`] apart (PrusaSlicer's bridge flow), at
//! [`super::SupportOptions::bridge_speed`], marked `;TYPE:BRIDGE` (see
//! [`super::PathRole::cura_name`]).

use std::f64::consts::PI;

use mls_core::Real;

use super::compensation::JOIN;
use super::infill::LineGrid;
use crate::polygon::{PolygonError, Region};

/// Directions tried, over 180°.
pub const BRIDGE_ANGLES: usize = 12;

/// Share of the lines' length that must be held at both ends for a bridge.
pub const BRIDGE_ANCHORED: Real = 0.9;

/// The longest bridge line, mm: longer spans sag, and are supported instead.
pub const MAX_BRIDGE_SPAN: Real = 10.0;

/// Gap between bridge threads, mm (PrusaSlicer's `BRIDGE_EXTRA_SPACING`).
pub const BRIDGE_EXTRA_SPACING: Real = 0.05;

/// One bridge of a layer.
#[derive(Debug, Clone, PartialEq)]
pub struct Bridge {
    /// The overhang it spans (layer (u, v), mm).
    pub overhang: Region,
    /// What is printed as bridge lines: the overhang grown into its anchors (the layer
    /// stage takes the part of it inside the walls).
    pub area: Region,
    /// Direction of the lines, radians from +u.
    pub angle: Real,
    /// Its longest line, mm.
    pub span: Real,
}

/// The bridges of a layer whose overhang is `overhang` over `below` (the layer under it),
/// `reach` mm being how far the layer may reach past `below` without overhanging, with
/// `line_width` lines. Overhangs that do not bridge are left out (they need support).
///
/// # Errors
/// A polygon operation's refusal (non-finite data).
pub fn find_bridges(
    overhang: &Region,
    below: &Region,
    reach: Real,
    line_width: Real,
) -> Result<Vec<Bridge>, PolygonError> {
    let mut out = Vec::new();
    if overhang.is_empty() || below.is_empty() {
        return Ok(out);
    }
    let past = 2.0 * reach + line_width;
    for polygon in overhang.polygons() {
        if polygon.area() < line_width * line_width {
            continue;
        }
        let p = Region::from_normalised(polygon.clone());
        // Enough lines to judge (about 20 across), never closer than a line.
        let step = (polygon.area().sqrt() / 20.0).max(line_width);
        let mut best: Option<(Real, Real)> = None;
        for k in 0..BRIDGE_ANGLES {
            #[expect(clippy::cast_precision_loss, reason = "a dozen angles")]
            let angle = PI * k as Real / BRIDGE_ANGLES as Real;
            let grid = LineGrid::new(angle, step);
            let (mut total, mut held, mut longest) = (0.0, 0.0, 0.0_f64);
            for piece in grid.clip(&p)? {
                let len = piece.t1 - piece.t0;
                total += len;
                let a = grid.point(piece.line, piece.t0 - past);
                let b = grid.point(piece.line, piece.t1 + past);
                if below.contains(a) && below.contains(b) {
                    held += len;
                    longest = longest.max(len);
                }
            }
            if total > 0.0
                && held >= BRIDGE_ANCHORED * total
                && longest <= MAX_BRIDGE_SPAN
                && best.is_none_or(|(_, l)| longest < l - 1e-9)
            {
                best = Some((angle, longest));
            }
        }
        if let Some((angle, span)) = best {
            out.push(Bridge {
                area: p.offset(past, JOIN)?,
                overhang: p,
                angle,
                span,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::{FillRule, Point2};

    fn rect(x0: Real, y0: Real, x1: Real, y1: Real) -> Region {
        let ring: Vec<Point2> = vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
        Region::from_rings(&[ring], FillRule::EvenOdd).unwrap()
    }

    #[test]
    fn a_span_between_two_pillars_bridges_across_the_gap() {
        // Two pillars 6 mm apart, 20 mm long, under a slab over both.
        let below = rect(0.0, 0.0, 2.0, 20.0).union(&rect(8.0, 0.0, 10.0, 20.0));
        let top = rect(0.0, 0.0, 10.0, 20.0);
        let reach = 0.4;
        let over = top.difference(&below.offset(reach, JOIN).unwrap());
        let b = find_bridges(&over, &below, reach, 0.45).unwrap();
        assert_eq!(b.len(), 1, "{b:?}");
        // Lines along u, across the 6 mm gap (not along the 20 mm one).
        assert!(b[0].angle.sin().abs() < 1e-9, "angle {}", b[0].angle);
        assert!(b[0].span < 6.0, "span {}", b[0].span);
    }

    #[test]
    fn a_ledge_held_on_one_side_and_a_wide_ceiling_do_not_bridge() {
        let below = rect(0.0, 0.0, 5.0, 10.0);
        let top = rect(0.0, 0.0, 9.0, 10.0);
        let reach = 0.4;
        let over = top.difference(&below.offset(reach, JOIN).unwrap());
        assert!(find_bridges(&over, &below, reach, 0.45).unwrap().is_empty());
        // A ring of walls round a 30 mm ceiling: held everywhere, but too long.
        let walls = rect(0.0, 0.0, 32.0, 32.0).difference(&rect(1.0, 1.0, 31.0, 31.0));
        let ceiling = rect(0.0, 0.0, 32.0, 32.0);
        let over = ceiling.difference(&walls.offset(reach, JOIN).unwrap());
        assert!(!over.is_empty());
        assert!(find_bridges(&over, &walls, reach, 0.45).unwrap().is_empty());
    }
}
