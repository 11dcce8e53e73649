//! A layer's section as a region in mm, and its tool compensation: outer loops move in and
//! holes out by half the line width (FDM) or the beam offset (SLM), so the part comes out
//! at its nominal size.

use mls_core::Real;

use super::holes::{Closed, close_open};
use crate::model::{Layer, LayerFrame};
use crate::polygon::{FillRule, Join, Point2, Polygon, PolygonError, Region};

/// The miter limit of every offset of the process stage (PrusaSlicer's perimeters use 3).
pub const MITER_LIMIT: Real = 3.0;

/// The offset join of the process stage.
pub const JOIN: Join = Join::Miter { limit: MITER_LIMIT };

/// A layer's section in mm: the region its closed contours enclose, and its open
/// contours.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Section {
    /// The region of the closed contours (even-odd: nesting decides), (u, v) in mm.
    pub region: Region,
    /// The open contours (scan holes), (u, v) in mm.
    pub open: Vec<Vec<Point2>>,
}

impl Section {
    /// The section of `layer`, its points taken to (u, v) by `frame` and scaled by `units`
    /// (mm per input unit).
    ///
    /// # Errors
    /// [`PolygonError::BadCoordinate`] for a non-finite point.
    pub fn of_layer(layer: &Layer, frame: &LayerFrame, units: Real) -> Result<Self, PolygonError> {
        let (rings, open) = layer_rings(layer, frame, units);
        Ok(Self {
            region: Region::from_rings(&rings, FillRule::EvenOdd)?,
            open,
        })
    }

    /// [`Section::of_layer`] with the open contours closed across the scan's holes
    /// ([`close_open`]): the section of a solid to build. Also what the closing did.
    ///
    /// # Errors
    /// As [`Section::of_layer`].
    pub fn of_layer_closed(
        layer: &Layer,
        frame: &LayerFrame,
        units: Real,
    ) -> Result<(Self, Closed), PolygonError> {
        let (mut rings, open) = layer_rings(layer, frame, units);
        if open.is_empty() {
            return Ok((
                Self {
                    region: Region::from_rings(&rings, FillRule::EvenOdd)?,
                    open,
                },
                Closed::default(),
            ));
        }
        let mut closed = close_open(&rings, open);
        rings.extend(closed.rings.iter().cloned());
        let section = Self {
            region: Region::from_rings(&rings, FillRule::EvenOdd)?,
            open: std::mem::take(&mut closed.open),
        };
        Ok((section, closed))
    }
}

/// A layer's contours in (u, v) mm: the closed ones as rings, the open ones (of two points
/// or more) as polylines.
fn layer_rings(
    layer: &Layer,
    frame: &LayerFrame,
    units: Real,
) -> (Vec<Vec<Point2>>, Vec<Vec<Point2>>) {
    let mut rings = Vec::new();
    let mut open = Vec::new();
    for c in &layer.contours {
        let pts: Vec<Point2> = c
            .points
            .iter()
            .map(|&p| {
                let [u, v] = frame.to_layer(p);
                [u * units, v * units]
            })
            .collect();
        if c.closed {
            rings.push(pts);
        } else if pts.len() >= 2 {
            open.push(pts);
        }
    }
    (rings, open)
}

/// One island of a section (a polygon with its holes) and its compensated region.
#[derive(Debug, Clone, PartialEq)]
pub struct Island {
    /// The nominal polygon.
    pub nominal: Polygon,
    /// It, inset by the compensation (outer rings in, holes out); not empty.
    pub compensated: Region,
}

/// A section's islands after compensation, and what was dropped.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Compensated {
    /// The islands that survive the inset.
    pub islands: Vec<Island>,
    /// Islands narrower than twice the inset everywhere: nothing of them survives.
    pub dropped: usize,
    /// Their area, mm².
    pub dropped_area: Real,
}

/// Insets every island of `region` by `inset` mm (outer rings in, holes out). An island
/// with nothing left (narrower than `2 × inset` everywhere) is dropped and counted, never
/// turned into crossed paths.
///
/// # Errors
/// [`PolygonError::BadParameter`] for a non-finite `inset`.
pub fn compensate(region: &Region, inset: Real) -> Result<Compensated, PolygonError> {
    let mut out = Compensated::default();
    for polygon in region.polygons() {
        let island = Region::from_normalised(polygon.clone());
        let compensated = island.offset(-inset, JOIN)?;
        if compensated.is_empty() {
            out.dropped += 1;
            out.dropped_area += polygon.area();
        } else {
            out.islands.push(Island {
                nominal: polygon.clone(),
                compensated,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn narrow_islands_are_dropped_and_counted() {
        let wide = vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
        let narrow = vec![[20.0, 0.0], [30.0, 0.0], [30.0, 0.3], [20.0, 0.3]];
        let region = Region::from_rings(&[wide, narrow], FillRule::EvenOdd).unwrap();
        let c = compensate(&region, 0.225).unwrap();
        assert_eq!(c.islands.len(), 1);
        assert_eq!(c.dropped, 1);
        assert!((c.dropped_area - 3.0).abs() < 1e-6, "{}", c.dropped_area);
        let a = c.islands[0].compensated.area();
        assert!((a - 9.55 * 9.55).abs() < 1e-6, "{a}");
    }
}
