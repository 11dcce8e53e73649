//! The process stage: from a slice's contours to the paths a machine builds, in
//! millimetres (through the slice's unit size).
//!
//! Per layer, as `DESIGN.md` orders it: the section (the closed contours as a region,
//! [`Section`]) → compensation (outer loops in, holes out, by half the line width or the
//! beam offset; narrower islands dropped and counted, [`compensate`]) → FDM: perimeters
//! ([`perimeters`]), skins where the layers within the skin thickness above or below do not
//! cover ([`cover`], in mm, right for any layer heights), rectilinear infill
//! ([`rectilinear`]), alternating 90° per layer and joined where cheap; SLM: the
//! compensated contours and the hatches inside them ([`hatches`]), turning by the hatch
//! rotation per layer. Open contours are not offset: they are written as single lines and
//! counted. Before all that, for a solid, the open contours are closed across the scan's
//! holes ([`close_open`], [`Section::of_layer_closed`]). Then the travel order ([`order`]).
//!
//! All polygon work is [`crate::polygon`]'s. The orchestration over layers (in
//! parallel) is [`crate::toolpaths`]; the writers are [`crate::write_fdm_gcode`],
//! [`crate::write_toolpaths_cli_ascii`], [`crate::write_toolpaths_cli_binary`] and
//! [`crate::write_toolpaths_svg`].
//!
//! Print quality (issue 29), after the travel order and before a writer:
//! [`finish_toolpaths`] with [`QualityOptions`] simplifies every path within the machine's
//! resolution ([`simplify_toolpaths`]), places the seams ([`place_seams`], [`Seam`]) and
//! adds skirt and brim to the first layer ([`add_adhesion`]), sequentially over the
//! layers; [`fdm_layer_with`] is [`fdm_layer`] with the sparse infill overlapping the
//! innermost wall and anchored along it, and thin walls ([`thin_wall`]);
//! [`estimate_gcode`] is the print time and filament of a program
//! ([`crate::write_fdm_gcode_with`] writes them in Cura's header).
//!
//! Overhangs, supports and bridges (issue 30), across layers before the per-layer stage:
//! every layer's [`overhang`], its bridges ([`find_bridges`]), the supports planned
//! top-down ([`plan_supports`], [`SupportOptions`]); the layer stage prints the bridges
//! ([`fdm_layer_bridged`]) and the support ([`support_islands`]).
//!
//! One concept per file: `limits` (the processes and their options), `compensation`,
//! `perimeters`, `infill`, `skins`, `hatches`, `extrusion` (the line's cross-section),
//! `toolpath` (the result types), `travel`, `holes` (closing open contours), and one file
//! per process assembling a layer (`fdm`, `slm`); across layers `supports` (overhangs and
//! the supports under them) and `bridges` (issue 30); for print quality `quality` (the options and the finishing
//! steps), `simplify`, `seam`, `adhesion` (skirt and brim), `anchors` (infill overlap and
//! anchors), `thin_walls`, `estimate`.

mod adhesion;
mod anchors;
mod bridges;
mod compensation;
mod estimate;
mod extrusion;
mod fdm;
mod hatches;
mod holes;
mod infill;
mod limits;
mod perimeters;
mod quality;
mod seam;
mod simplify;
mod skins;
mod slm;
mod supports;
mod thin_walls;
mod toolpath;
mod travel;

pub use adhesion::{SKIRT_JOIN, add_adhesion, adhesion_loops, first_layer_outline};
pub use anchors::{LayerStyle, fdm_layer_bridged, fdm_layer_with};
pub use bridges::{
    BRIDGE_ANCHORED, BRIDGE_ANGLES, BRIDGE_EXTRA_SPACING, Bridge, MAX_BRIDGE_SPAN, find_bridges,
};
pub use compensation::{Compensated, Island, JOIN, MITER_LIMIT, Section, compensate};
pub use estimate::{PrintEstimate, estimate, estimate_gcode};
pub use extrusion::{
    bridge_cross_section, cross_section, filament_per_mm, path_cross_section, spacing,
};
pub use fdm::{LayerWork, MAX_JOIN_SPACINGS, fdm_layer};
pub use hatches::hatches;
pub use holes::{Closed, MAX_BRIDGE_SHARE, close_open};
pub use infill::{LineGrid, Piece, Zigzag, connected, rectilinear};
pub use limits::{FdmOptions, ProcessKind, ProcessLimits, ProcessOptions, SlmOptions};
pub use perimeters::{Perimeters, perimeters};
pub use quality::{QualityOptions, finish_toolpaths};
pub use seam::{
    CORNER_ANGLE, CORNER_WINDOW, SEAM_FOLLOW, SEAM_MIN_EDGE, SEAM_SNAP, Seam, place_seams,
    reorder_after_walls,
};
pub use simplify::{
    DEFAULT_RESOLUTION, max_deviation, segment_distance, simplify_polyline, simplify_ring,
    simplify_toolpath, simplify_toolpaths,
};
pub use skins::{Cover, Slab, cover};
pub use slm::slm_layer;
pub use supports::{
    INTERFACE_GAP, LayerSupport, MIN_OVERHANG_AREA, SUPPORT_RESOLUTION, SupportMode,
    SupportOptions, coarse, overhang, plan_supports, support_islands, support_need, support_top,
};
pub use thin_walls::{
    MIN_THIN_FRACTION, THIN_FACTOR, centre_line, filling_width, mean_width, thin_ring, thin_wall,
    thin_width, tip_line,
};
pub use toolpath::{LayerToolpaths, PathRole, ProcessStats, Toolpath, Toolpaths};
pub use travel::{IslandPaths, order};
