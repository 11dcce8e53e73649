//! # mlsslice
//!
//! Slices raw point clouds into manufacturing layers through a moving-least-squares
//! surface, without a mesh, and writes the files machines build from: FDM G-code and
//! powder-bed Common Layer Interface.
//!
//! The job API is at the root: a [`Job`] (from a file, points or a cloud) with builder
//! methods for every setting, [`Job::run`] → [`Sliced`] (layers, statistics, toolpaths,
//! [`Sliced::write`]), one [`Error`], a [`CancelToken`]. Below it:
//! - [`core`]: the MLS surface, I/O, normals and curvature (`mls-core`);
//! - [`slicer`]: settings, layer planning, contour marching, the process stage and the
//!   writers (`mls-slicer`).
//!
//! ## Example
//! ```
//! use mlsslice::{Error, Field, Format, Job, Process};
//!
//! // (Test shapes need the `synth` feature; a scan comes from `Job::from_file`.)
//! let cloud = mlsslice::core::synth::sphere(3000, 10.0, mlsslice::core::synth::Sampling::QuasiUniform);
//! let sliced = Job::from_cloud(cloud)
//!     .process(Process::fdm().perimeters(3)) // mm: the ball is 20 mm across
//!     .run()?;
//! assert!(sliced.toolpaths().is_some());
//!
//! let dir = tempfile::tempdir()?;
//! sliced.write(dir.path().join("ball.gcode"))?;
//! let gcode = std::fs::read_to_string(dir.path().join("ball.gcode"))?;
//! assert!(gcode.contains(";TYPE:WALL-INNER"));
//!
//! // Toolpaths are not contours: JSON of an FDM job is refused, with what to do instead.
//! assert!(matches!(sliced.write_as(dir.path().join("ball.json"), Format::Json), Err(Error::Format { .. })));
//! // And a bad value names its setting.
//! let bad = Job::from_points(&[[0.0; 3]; 8], None)?.chord(f64::NAN).run();
//! assert_eq!(bad.unwrap_err().field(), Some(Field::Chord));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub use mls_core as core;
pub use mls_slicer as slicer;
pub use mls_slicer::{CancelToken, Error, Field, Format, Job, Process, ProcessKind, Sliced};
