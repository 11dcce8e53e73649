//! Tests of the output writers: one binary, one module per format.
//!
//! Every format is read back by an independent strict parser written here from the
//! format's specification (not from the writer's code), and compared with committed golden
//! files in `tests/golden/` (`UPDATE_GOLDEN=1 cargo test -p slicer-cli --test output`
//! rewrites them).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test helpers fail loudly"
)]

/// The sample result and the golden-file helper.
mod fixture;

/// `write_output`: atomic file writes, format dispatch.
mod atomic;
/// CLI ASCII and binary, read back by a strict CLI v2.0 parser.
mod cli;
/// FDM G-code of toolpaths, checked line by line against Marlin's conventions.
mod fdm_gcode;
/// G-code, read back by a strict RepRap/Marlin parser that tracks extrusion.
mod gcode;
/// JSON, checked field by field against the DESIGN.md schema.
mod json;
/// SVG, read back as strict XML with roxmltree.
mod svg;
