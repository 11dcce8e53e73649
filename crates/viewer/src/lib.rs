//! # viewer: an egui inspector for point clouds, MLS surfaces and slices
//!
//! `mlsslice-view` opens a point cloud (or a saved JSON slice result), slices it through
//! the MLS surface on a background thread with the parameters of the side panel, and shows
//! the points, normals, slicing planes and contours in 3D, one layer at a time in 2D, and
//! the layer thickness d, normal angle θ and vertical curvature k against height (the seed
//! paper's Fig. 12(b)). Results are exported with the CLI's own writers.
//!
//! The crate is split as a state/UI app (see `docs/viewer.md`):
//! - [`ViewerState`]: the persistent settings ([`SliceParams`], [`ViewOptions`]), plain
//!   serde data;
//! - [`Document`]: what is loaded and computed; [`Geometry`]: what the 3D view draws;
//! - [`Model`]: state + document + the running [`Job`] + camera, changed only by
//!   [`Model::apply`]`(`[`Command`]`)` and [`Model::poll`] — tested without a window;
//! - [`ViewerApp`]: the eframe app laying out the panels around a model.
//!
//! The 3D view draws with OpenGL (a vertex buffer uploaded once, one view-projection
//! uniform a frame) when eframe's glow backend gives a context, and with egui shapes of a
//! subsample otherwise.
//!
//! ## Example
//! Slice a generated sphere without any window, then look at a layer and export it:
//! ```
//! use mlsslice_viewer::{Command, Model, Source, ViewerState};
//!
//! let mut model = Model::new(ViewerState { auto_slice: true, ..ViewerState::default() });
//! model.apply(Command::Open(Source::parse("synth:sphere:3000")));
//! model.wait_idle(); // load, then slice
//! let layers = model.doc.result.as_ref().map_or(0, |r| r.layers.len());
//! assert!(layers > 10);
//!
//! model.apply(Command::SelectLayer(layers / 2));
//! let layer = model.layer().expect("a layer is selected");
//! assert!(layer.contours.iter().all(|c| c.closed)); // a sphere has no holes
//!
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("sphere.cli");
//! model.apply(Command::Export { path: path.clone(), format: mls_slicer::Format::Cli });
//! assert!(path.exists(), "{}", model.status.text);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod app;
mod camera;
mod command;
#[cfg(feature = "file-dialog")]
mod dialog;
mod gl_points;
mod jobs;
mod model;
pub mod panels;
mod scene;
mod screenshot;
mod source;
mod state;

pub use crate::app::{Outcome, RunMode, ViewerApp};
pub use crate::camera::OrbitCamera;
pub use crate::command::Command;
pub use crate::jobs::{Job, JobEvent, JobProgress, Phase, Sliced, load, read_result};
pub use crate::model::{Model, Status};
pub use crate::scene::{Analysis, Document, Geometry, LayerRow, colormap, diverging, layer_color};
pub use crate::screenshot::{frame_report, frame_stats, write_png};
pub use crate::source::Source;
pub use crate::state::{Axis, ColorMode, LayerMode, SliceParams, ViewOptions, ViewerState};
