//! Tests of the output writers: one binary, one module per format.
//!
//! Every format is read back by an independent strict parser written here from the
//! format's specification (not from the writer's code), and compared with committed golden
//! files in `tests/golden/` (`UPDATE_GOLDEN=1 cargo test -p mls-slicer --test output`
//! rewrites them).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test helpers fail loudly"
)]

/// The sample result and the golden-file helper.
mod fixture;

/// `Payload::write_file` and `write_layers`: atomic file writes, format dispatch.
mod atomic;
/// CLI ASCII and binary, read back by a strict CLI v2.0 parser.
mod cli;
/// FDM G-code of toolpaths, checked line by line against Marlin's conventions.
mod fdm_gcode;
/// JSON, checked field by field against the DESIGN.md schema.
mod json;
/// JSON of real slices, validated against `docs/layers.schema.json`.
mod json_schema;
/// Supports and bridges (issue 30) on a sphere: overhangs held, nothing inside the part.
mod supports;
/// SVG, read back as strict XML with roxmltree.
mod svg;
