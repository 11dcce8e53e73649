//! # slicer-cli: adaptive direct slicing of point clouds
//!
//! Placeholder crate root; the slicing pipeline lands with the slicing issue.
#![deny(missing_docs)]

mod model;

pub use model::{Containment, Contour, Layer, LayerFrame, SliceResult, SliceStats};
mod contour;

pub use contour::{
    ContourOptions, Seed, SliceContours, projection_contours, seeds_near, surface_seeds,
    trace_slice,
};
mod args;
mod job;
mod run;

pub use args::Cli;
pub use job::{load_input, load_input_report, parse_axis, parse_vec3, surface_options};
pub use run::{VIEWER, build_surface, find_viewer, probe_one, run};
mod output;

pub use output::{
    CliOptions, GcodeOptions, OutputFormat, OutputOptions, SvgLayout, SvgOptions, UnknownFormat,
    write_cli_ascii, write_cli_binary, write_gcode, write_json, write_output, write_svg, write_to,
};
mod pipeline;

pub use job::{SHAPES, synth_shape};
pub use pipeline::{
    Cancelled, Method, Progress, Silent, SliceOptions, Stage, slice, surface_samples,
};
pub use run::summary;

mod plan;

pub use plan::{
    CutAt, LayerDiagnostics, LayerPlan, PlanError, PlanOptions, PlannedLayer, SurfaceSample,
    WallDeviation, cusp_height, fewest_layers, layer_deviation, max_thickness, plan_layers,
    wall_deviation,
};
