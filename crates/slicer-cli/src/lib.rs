//! # mls-slicer: adaptive direct slicing of point clouds
//!
//! Turns a raw point cloud into manufacturing layers through a moving-least-squares
//! surface ([`mls_core::MlsSurface`]), without a mesh, as the seed paper does: layer
//! thickness under a cusp-height bound, contour steps under a chord-error bound, both from
//! the surface's curvature; then FDM toolpaths (Marlin G-code) or powder-bed contours and
//! hatches (Common Layer Interface). The `mlsslice` binary (the `cli` feature, on by
//! default) is a thin layer over this library, as the viewer and the Python binding are.
//!
//! **One entry point**: a [`Job`] — from a file, points or a cloud; builder methods for
//! every setting (slicing lengths in input units, machine lengths in mm, [`Job::units_mm`]
//! the one conversion); [`Job::run`] → [`Sliced`]: the layers, their statistics, the
//! toolpaths, and [`Sliced::write`] for every format ([`Format`]), atomically. Every
//! failure is one [`Error`], a bad value always [`Error::InvalidValue`] naming its
//! [`Field`]. A [`CancelToken`] stops a run from another thread.
//!
//! ## Example
//! ```
//! use mls_slicer::{Error, Field, Format, Job, Process};
//!
//! // A unit sphere of 5000 points on a Fibonacci lattice, with exact normals.
//! let n = 5000;
//! let golden = std::f64::consts::PI * (3.0 - 5.0_f64.sqrt());
//! let points: Vec<[f64; 3]> = (0..n)
//!     .map(|i| {
//!         let z = 1.0 - (2.0 * f64::from(i) + 1.0) / f64::from(n);
//!         let r = (1.0 - z * z).sqrt();
//!         let (s, c) = (golden * f64::from(i)).sin_cos();
//!         [r * c, r * s, z]
//!     })
//!     .collect();
//!
//! // Cusp 0.01 along +z; the chord bound and the layer limits take their defaults.
//! let sliced = Job::from_points(&points, Some(&points))?.cusp(0.01).run()?;
//! let layers = sliced.layers();
//! assert!(layers.len() > 10);
//! // Thin layers where the sphere is flat seen from z (the poles), thick at the equator.
//! let thickest = layers.iter().map(|l| l.thickness).fold(0.0, f64::max);
//! assert!(thickest > 2.0 * layers[0].thickness);
//! // Every layer's contour is one closed loop around the sphere.
//! assert!(layers.iter().all(|l| l.contours.iter().all(|c| c.closed)));
//!
//! let mut cli = Vec::new();
//! sliced.write_to(&mut cli, Format::Cli)?;
//! assert!(String::from_utf8_lossy(&cli).starts_with("$$HEADERSTART"));
//!
//! // A bad value names its setting, wherever it is found.
//! let err = Job::from_points(&points, None)?.process(Process::fdm().infill(1.5)).run();
//! assert!(matches!(err, Err(Error::InvalidValue { field: Field::Infill, .. })));
//! # Ok::<(), Error>(())
//! ```
//!
//! Below the job: [`SliceSettings`] → [`SliceSettings::resolve`] → [`SliceOptions`] (the
//! defaults for the part, checked), the pipeline [`slice()`] (planning samples → layer
//! plan → contours traced in parallel with rayon → every layer measured against the
//! surface), [`toolpaths`] (the process stage, [`process`]), and the writers
//! ([`Payload`]). The output is the same for any number of threads, byte for byte.
#![deny(missing_docs)]
#![forbid(unsafe_code)]

mod budget;
mod config;
mod containment;
mod contour;
mod deviation;
mod error;
mod field;
mod job;
mod model;
mod options;
mod output;
mod pipeline;
mod plan;
pub mod polygon;
mod probe;
pub mod process;
mod progress;
mod settings;
mod shell;
pub mod slab;
mod smooth;
mod verify;
mod warnings;

pub use budget::{BYTES_PER_POINT, MAX_LAYERS, PartSize, WorkEstimate, check_budgets};
pub use config::{ConfigError, PrusaConfig};
pub use contour::{
    ContourOptions, Seed, SeedOrder, SliceContours, projection_contours, seeds_near, surface_seeds,
    trace_slice, trace_slice_with,
};
pub use deviation::{LayerWalls, MeasuredDeviation, measure_layer};
pub use error::{Error, short};
pub use field::Field;
pub use job::{CancelToken, Job, Process, Sliced, SlicedParts};
pub use model::{
    Containment, Contour, Layer, LayerFrame, MethodParam, OverhangStats, ResultParams, SliceResult,
    SliceStats, SliceWarning, StageSeconds, WarningKind,
};
pub use output::write_fdm_gcode_with;
#[doc(hidden)]
pub use output::write_toolpaths_to;
pub use output::{
    BED_MARGIN, CliOptions, Format, GcodeScripts, GcodeTemplate, OutputOptions, PLACEHOLDERS,
    Payload, SvgLayout, SvgOptions, TemplateError, UnknownFormat, bed_placement, check_result,
    check_toolpaths, contour_toolpaths, role_colour, write_cli_ascii, write_cli_binary,
    write_fdm_gcode, write_json, write_layers, write_svg, write_toolpaths_cli_ascii,
    write_toolpaths_cli_binary, write_toolpaths_svg,
};
pub use pipeline::{
    Method, Progress, Silent, SliceOptions, Stage, UniformStack, slice, toolpaths,
    uniform_for_bound,
};
#[doc(hidden)]
pub use pipeline::{PLAN_MARGIN, surface_samples, surface_samples_and_field};
pub use plan::{
    CutAt, LayerDiagnostics, LayerPlan, PlanError, PlanOptions, PlannedLayer, Planner,
    SurfaceSample, WallDeviation, cusp_height, fewest_layers, layer_deviation, max_thickness,
    plan_layers, wall_deviation,
};
pub use probe::{ProbeCurvature, ProbeReport, ProbeSample, probe, probe_with};
pub use process::{
    FdmOptions, PathRole, ProcessKind, ProcessLimits, ProcessOptions, SlmOptions, Toolpath,
    Toolpaths,
};
pub use process::{PrintEstimate, QualityOptions, Seam, estimate_gcode, finish_toolpaths};
pub use process::{SupportMode, SupportOptions};
pub use settings::{
    MachineSettings, MethodSetting, PLAUSIBLE_PART_MM, SliceSettings, UnitsSuggestion, part_height,
    suggest_units, unit_axis,
};
pub use shell::{MAX_WIDENING, shell_contours};
pub use slab::{SlabHeader, SlabPart, SlabsSummary};
pub use verify::Restack;
#[doc(hidden)]
pub use verify::{GREEDY_PRECISION, MEASURE_TOLERANCE};
#[doc(hidden)]
pub use warnings::{
    FLAT_DEVIATION, MIN_WARNED_OVERHANG, MIN_WARNED_SHARE, MOSTLY_OPEN, NOT_A_SURFACE_FRACTION,
    mostly_open, overhang_stats, overhang_warning,
};
