//! The process stage's result: per layer, the paths a machine follows, in order.

use mls_core::Real;
use serde::{Deserialize, Serialize};

use super::limits::ProcessKind;
use crate::polygon::{Point2, distance, polyline_length, ring_length};

/// What a path is for; the G-code's `;TYPE:` comment and the SVG's colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PathRole {
    /// FDM: the outermost perimeter, half a line width inside the nominal contour.
    WallOuter,
    /// FDM: the perimeters inside it.
    WallInner,
    /// FDM: solid infill under top and over bottom surfaces.
    Skin,
    /// FDM: sparse infill.
    Fill,
    /// An open contour (where the scan has a hole), written as a single line, not offset.
    OpenLine,
    /// SLM: a beam-compensated contour.
    Contour,
    /// SLM: one hatch segment (two points).
    Hatch,
    /// FDM: a skirt or brim loop on the first layer (`;TYPE:SKIRT`, as Cura marks both).
    Skirt,
    /// FDM: sparse support under an overhang (`;TYPE:SUPPORT`).
    Support,
    /// FDM: the dense top layers of a support, under the part (`;TYPE:SUPPORT-INTERFACE`).
    SupportInterface,
    /// FDM: a bridge line over air, held at both ends (`;TYPE:SKIN` then `;BRIDGE`, as
    /// Cura marks its bridge skin), round threads at the bridge speed.
    Bridge,
}

impl PathRole {
    /// Cura's `;TYPE:` name, which common G-code viewers know: `WALL-OUTER`,
    /// `WALL-INNER`, `SKIN`, `FILL`, `SKIRT`, `SUPPORT`, `SUPPORT-INTERFACE` (open lines are
    /// `WALL-OUTER`, the surface's own outline; bridges are `SKIN`, followed by a `;BRIDGE`
    /// comment as Cura writes; SLM roles have no G-code name and say `CONTOUR`/`HATCH`).
    #[must_use]
    pub const fn cura_name(self) -> &'static str {
        match self {
            PathRole::WallOuter | PathRole::OpenLine => "WALL-OUTER",
            PathRole::WallInner => "WALL-INNER",
            PathRole::Skin | PathRole::Bridge => "SKIN",
            PathRole::Fill => "FILL",
            PathRole::Contour => "CONTOUR",
            PathRole::Hatch => "HATCH",
            PathRole::Skirt => "SKIRT",
            PathRole::Support => "SUPPORT",
            PathRole::SupportInterface => "SUPPORT-INTERFACE",
        }
    }

    /// All roles, in print order within an island (the skirt, on the first layer only,
    /// before every island; a support is an island of its own, sparse lines before its
    /// interface).
    pub const ALL: [PathRole; 11] = [
        PathRole::Skirt,
        PathRole::WallInner,
        PathRole::WallOuter,
        PathRole::OpenLine,
        PathRole::Bridge,
        PathRole::Skin,
        PathRole::Fill,
        PathRole::Contour,
        PathRole::Hatch,
        PathRole::Support,
        PathRole::SupportInterface,
    ];

    /// Whether the path is support (sparse or interface): travels to and from it retract.
    #[must_use]
    pub const fn is_support(self) -> bool {
        matches!(self, PathRole::Support | PathRole::SupportInterface)
    }
}

/// One path: a polyline (or a closed loop) of one role and width, in layer (u, v)
/// coordinates in mm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Toolpath {
    /// What it is.
    pub role: PathRole,
    /// Whether the last point connects back to the first (not repeated).
    pub closed: bool,
    /// Line width, mm (FDM: the extrusion width; SLM: twice the beam offset, informative).
    pub width: Real,
    /// The points, (u, v) in mm.
    pub points: Vec<Point2>,
    /// Segments the machine travels without extruding, by the index of their first point
    /// (segment i runs from point i to i + 1), ascending: the joins of sparse infill,
    /// which stay inside the part and need no retraction. Empty for most paths.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub travel: Vec<usize>,
}

impl Toolpath {
    /// Extruded length of the path: the closing edge included for a loop, the
    /// [`Toolpath::travel`] segments left out.
    #[must_use]
    pub fn length(&self) -> Real {
        let all = if self.closed {
            ring_length(&self.points)
        } else {
            polyline_length(&self.points)
        };
        let travel: Real = self
            .travel
            .iter()
            .filter_map(|&i| Some(distance(*self.points.get(i)?, *self.points.get(i + 1)?)))
            .sum();
        all - travel
    }

    /// Whether segment `i` (point i to i + 1) is travelled without extruding.
    #[must_use]
    pub fn is_travel(&self, i: usize) -> bool {
        self.travel.binary_search(&i).is_ok()
    }

    /// Where the path starts.
    #[must_use]
    pub fn start(&self) -> Option<Point2> {
        self.points.first().copied()
    }

    /// Where the path ends (a loop ends where it starts).
    #[must_use]
    pub fn end(&self) -> Option<Point2> {
        if self.closed {
            self.start()
        } else {
            self.points.last().copied()
        }
    }

    /// The points as travelled: a loop's first point repeated at the end.
    #[must_use]
    pub fn travelled(&self) -> Vec<Point2> {
        let mut pts = self.points.clone();
        if self.closed
            && let Some(&first) = pts.first()
        {
            pts.push(first);
        }
        pts
    }

    /// The distance from `p` to where the path starts (∞ for an empty path).
    #[must_use]
    pub fn distance_to_start(&self, p: Point2) -> Real {
        self.start().map_or(Real::INFINITY, |s| distance(p, s))
    }
}

/// One layer's paths, in the order the machine runs them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LayerToolpaths {
    /// The layer's index in the slice result.
    pub index: usize,
    /// Bottom of the layer above the part's bottom, mm.
    pub bottom: Real,
    /// Top of the layer above the part's bottom, mm: the G-code's Z and the CLI's layer
    /// height.
    pub top: Real,
    /// `top − bottom`, mm.
    pub height: Real,
    /// The paths, in print order.
    pub paths: Vec<Toolpath>,
    /// FDM: the layer's overhang (what reaches past the layer below by more than the
    /// support angle allows, [`super::overhang`]) as rings, outer counter-clockwise and
    /// holes clockwise, (u, v) in mm; empty where there is none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub overhang: Vec<Vec<Point2>>,
    /// Area of the scan's holes this layer spans, mm²: the length of the bridges that
    /// closed its open contours ([`crate::process::close_open`]) × its height.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub hole_area: Real,
}

/// Whether a figure is 0 (left out of the serialised form).
#[expect(
    clippy::trivially_copy_pass_by_ref,
    reason = "serde's skip_serializing_if"
)]
fn is_zero(x: &Real) -> bool {
    *x == 0.0
}

/// What the process stage counted.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ProcessStats {
    /// Connected areas of the layers (before compensation).
    pub islands: usize,
    /// Islands narrower than the line width (or beam offset) everywhere, dropped.
    pub dropped_features: usize,
    /// Their area summed over the layers, mm².
    pub dropped_area: Real,
    /// Open contours written as single lines.
    pub open_lines: usize,
    /// Rings closed across the scan's holes by bridges ([`crate::process::close_open`]):
    /// open contours that became a solid's outline.
    #[serde(default)]
    pub holes_closed: usize,
    /// The bridges that closed them (not [`ProcessStats::bridges`], overhangs printed as
    /// bridges).
    #[serde(default)]
    pub hole_bridges: usize,
    /// Their length summed over the layers, mm.
    #[serde(default)]
    pub hole_bridge_length: Real,
    /// Area of the scan's holes spanned, mm²: each layer's bridge length × its height,
    /// summed ([`LayerToolpaths::hole_area`]).
    #[serde(default)]
    pub hole_area: Real,
    /// Layers with no path at all.
    pub empty_layers: usize,
    /// Area of the solid skins summed over the layers, mm².
    pub skin_area: Real,
    /// Area of the sparse infill regions summed over the layers, mm².
    pub fill_area: Real,
    /// Total length of the paths, mm.
    pub path_length: Real,
    /// Hatch segments (SLM).
    pub hatches: usize,
    /// FDM: area of the overhangs summed over the layers, mm² ([`super::overhang`]).
    #[serde(default)]
    pub overhang_area: Real,
    /// FDM: the part of it over support (the support layer under it), mm².
    #[serde(default)]
    pub supported_area: Real,
    /// FDM: the part of it bridged, mm².
    #[serde(default)]
    pub bridged_area: Real,
    /// FDM: layers with an overhang.
    #[serde(default)]
    pub overhang_layers: usize,
    /// FDM: bridges (one per bridged overhang polygon and layer).
    #[serde(default)]
    pub bridges: usize,
    /// FDM: area of the supports summed over the layers, mm².
    #[serde(default)]
    pub support_area: Real,
    /// FDM: extruded length of the support paths (interface included), mm.
    #[serde(default)]
    pub support_length: Real,
    /// FDM: their volume (length × the line's cross-section), mm³.
    #[serde(default)]
    pub support_volume: Real,
}

impl ProcessStats {
    /// Overhang area over neither support nor a bridge, mm².
    #[must_use]
    pub fn unsupported_area(&self) -> Real {
        (self.overhang_area - self.supported_area - self.bridged_area).max(0.0)
    }
}

/// The process stage's result: the toolpaths of every layer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Toolpaths {
    /// The process they are for.
    pub process: ProcessKind,
    /// mm per input unit of the slice they came from.
    pub units_mm: Real,
    /// The lowest layer bottom of the slice, input units: heights here are above it.
    pub base: Real,
    /// The layers, bottom-up.
    pub layers: Vec<LayerToolpaths>,
    /// What was counted.
    pub stats: ProcessStats,
}

impl Toolpaths {
    /// The (u, v) bounding box `[min, max]` of every path, mm; `None` without paths.
    #[must_use]
    pub fn bounds(&self) -> Option<[Point2; 2]> {
        crate::polygon::bounds_of(
            self.layers
                .iter()
                .flat_map(|l| &l.paths)
                .flat_map(|p| p.points.iter().copied()),
        )
    }
}
