//! # slicer-cli: adaptive direct slicing of point clouds
//!
//! Placeholder crate root; the slicing pipeline lands with the slicing issue.
#![deny(missing_docs)]

mod model;

pub use model::{Containment, Contour, Layer, LayerFrame, SliceResult, SliceStats};
mod output;

pub use output::{
    CliOptions, GcodeOptions, OutputFormat, OutputOptions, SvgLayout, SvgOptions, UnknownFormat,
    write_cli_ascii, write_cli_binary, write_gcode, write_json, write_output, write_svg, write_to,
};
