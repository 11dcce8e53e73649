//! # slicer-cli: adaptive direct slicing of point clouds
//!
//! Turns an [`mls_core::MlsSurface`] into manufacturing layers without a mesh, as the
//! seed paper does. The library has no command line in it: the `mlsslice` binary (the
//! `cli` feature, on by default) is a thin layer over it, as the viewer is.
//!
//! 0. **Settings** ([`SliceSettings`]): what the user chose, with the defaults for the
//!    part filled in and checked by [`SliceSettings::resolve`] → [`SliceOptions`]. Errors
//!    are typed ([`SliceError`]) and name the option ([`Field`]) they are about.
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
//! [`probe()`] reports the field at a point, as `mlsslice probe` does.
//!
//! ## Example
//! ```
//! use mls_core::{MlsSurface, PointCloud, SurfaceOptions, Vec3};
//! use slicer_cli::{OutputFormat, OutputOptions, Silent, SliceSettings, slice, write_to};
//!
//! // A unit sphere of 5000 points on a Fibonacci lattice, with exact normals.
//! let n = 5000;
//! let golden_angle = std::f64::consts::PI * (3.0 - 5.0_f64.sqrt());
//! let points: Vec<Vec3> = (0..n)
//!     .map(|i| {
//!         let z = 1.0 - (2.0 * f64::from(i) + 1.0) / f64::from(n);
//!         let (sin, cos) = (golden_angle * f64::from(i)).sin_cos();
//!         Vec3::new(cos, sin, 0.0) * (1.0 - z * z).sqrt() + Vec3::Z * z
//!     })
//!     .collect();
//! let surface = MlsSurface::new(PointCloud::with_normals(points.clone(), points)?, &SurfaceOptions::default())?;
//!
//! // Cusp 0.01 along +z; the chord bound and the layer limits take their defaults.
//! let opts = SliceSettings::default().with_cusp(0.01).resolve(&surface)?;
//! let (result, _plan) = slice(&surface, &opts, &Silent)?;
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
#![forbid(unsafe_code)]

mod containment;
mod contour;
mod deviation;
mod error;
mod model;
mod output;
mod pipeline;
mod plan;
pub mod polygon;
mod probe;
pub mod process;
mod settings;
mod verify;
mod warnings;

pub use contour::{
    ContourOptions, Seed, SliceContours, projection_contours, seeds_near, surface_seeds,
    trace_slice, trace_slice_with,
};
pub use deviation::{LayerWalls, MeasuredDeviation, measure_layer};
pub use error::{Field, SliceError};
pub use model::{
    Containment, Contour, Layer, LayerFrame, MethodParam, ResultParams, SliceResult, SliceStats,
    SliceWarning, StageSeconds, WarningKind,
};
pub use output::write_fdm_gcode_with;
pub use output::{
    BED_MARGIN, CliOptions, GcodeOptions, GcodeScripts, GcodeTemplate, OutputFormat, OutputOptions,
    PLACEHOLDERS, SvgLayout, SvgOptions, TemplateError, UnknownFormat, WriteError, bed_placement,
    check_result, check_toolpaths, role_colour, write_cli_ascii, write_cli_binary, write_fdm_gcode,
    write_gcode, write_json, write_output, write_svg, write_to, write_toolpaths_cli_ascii,
    write_toolpaths_cli_binary, write_toolpaths_svg, write_toolpaths_to,
};
pub use pipeline::{
    Method, PLAN_MARGIN, Progress, Silent, SliceOptions, Stage, slice, surface_samples,
    surface_samples_and_field, toolpaths,
};
pub use plan::{
    CutAt, LayerDiagnostics, LayerPlan, PlanError, PlanOptions, PlannedLayer, Planner,
    SurfaceSample, WallDeviation, cusp_height, fewest_layers, layer_deviation, max_thickness,
    plan_layers, wall_deviation,
};
pub use probe::{ProbeCurvature, ProbeReport, ProbeSample, probe, probe_with};
pub use process::{
    FdmOptions, PathRole, Process, ProcessLimits, ProcessOptions, SlmOptions, Toolpath, Toolpaths,
};
pub use process::{PrintEstimate, QualityOptions, Seam, estimate_gcode, finish_toolpaths};
pub use settings::{
    MachineSettings, MethodSetting, PLAUSIBLE_PART_MM, SliceSettings, UnitsSuggestion, part_height,
    suggest_units,
};
pub use verify::{GREEDY_PRECISION, MEASURE_TOLERANCE, Restack};
pub use warnings::{FLAT_DEVIATION, NOT_A_SURFACE_FRACTION};
