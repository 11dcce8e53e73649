//! # slicer-cli: adaptive direct slicing of point clouds
//!
//! Turns an [`mls_core::MlsSurface`] into manufacturing layers without a mesh, as the
//! seed paper does, plus the `mlsslice` binary:
//!
//! 1. **Planning samples** ([`surface_samples`]): input points thinned on a grid and moved
//!    onto the surface, with their normal and vertical curvature (the surface's curvature
//!    estimator, sampled once as a [`mls_core::CurvatureField`]).
//! 2. **Layer plan** ([`plan_layers`]): thickness from the cusp bound on the exact
//!    osculating-circle geometry of every sample inside the layer, for the containment
//!    modes [`Containment`], verified afterwards and split where violated; or uniform.
//! 3. **Contours** ([`trace_slice`]), in parallel over layers with rayon: line–surface
//!    intersections stepped by eq. 10 under the chord bound, every segment checked against
//!    the surface; several loops per slice, holes, open contours at the scan's holes.
//! 4. **Writers** ([`write_output`], atomic): JSON, Common Layer Interface (ASCII and
//!    binary), SVG and G-code.
//!
//! [`slice()`] runs 1–3; the output is the same for any number of threads, byte for byte.
//!
//! ## Example
//! ```
//! use mls_core::{MlsSurface, SurfaceOptions, Vec3, synth};
//! use slicer_cli::{OutputFormat, OutputOptions, PlanOptions, Silent, SliceOptions, slice, write_to};
//!
//! // A unit sphere of 5000 random points (with exact normals).
//! let cloud = synth::sphere(5000, 1.0, synth::Sampling::Random(1));
//! let surface = MlsSurface::new(cloud, &SurfaceOptions::default())?;
//!
//! // Cusp 0.01, chord 0.005, along +z.
//! let plan = PlanOptions::default().with_cusp(0.01).with_layer_limits(0.01, 0.2);
//! let (result, _plan) = slice(&surface, &SliceOptions::new(Vec3::Z, plan, 0.005), &Silent)?;
//! assert!(result.layers.len() > 10);
//! // Thin layers where the sphere is flat seen from z (the poles), thick at the equator.
//! let thickest = result.layers.iter().map(|l| l.thickness).fold(0.0, f64::max);
//! assert!(thickest > 2.0 * result.layers[0].thickness);
//! // Every layer's contour is one closed loop around the sphere.
//! assert!(result.layers.iter().all(|l| l.contours.iter().all(|c| c.closed)));
//!
//! let mut cli = Vec::new();
//! write_to(&mut cli, OutputFormat::Cli, &result, &OutputOptions::default())?;
//! assert!(String::from_utf8(cli)?.starts_with("$$HEADERSTART"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod model;

pub use model::{Containment, Contour, Layer, LayerFrame, SliceResult, SliceStats};
mod contour;

pub use contour::{
    ContourOptions, Seed, SliceContours, projection_contours, seeds_near, surface_seeds,
    trace_slice, trace_slice_with,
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
    surface_samples_and_field,
};
pub use run::summary;

mod plan;

pub use plan::{
    CutAt, LayerDiagnostics, LayerPlan, PlanError, PlanOptions, PlannedLayer, SurfaceSample,
    WallDeviation, cusp_height, fewest_layers, layer_deviation, max_thickness, plan_layers,
    wall_deviation,
};
