//! # mlsslice
//!
//! Slices raw point clouds into manufacturing layers through a moving-least-squares
//! surface. This facade re-exports the workspace's crates:
//! - [`core`]: the MLS surface, I/O, normals and curvature (`mls-core`);
//! - [`slicer`]: layer planning, contour marching and writers (`slicer-cli`).
//!
//! ## Example
//! ```
//! use mlsslice::core::{MlsSurface, SurfaceOptions, Vec3, synth};
//! use mlsslice::slicer::{OutputFormat, OutputOptions, Silent, SliceSettings, slice, write_output};
//!
//! // (Test shapes need the `synth` feature; a scan comes from `mlsslice::core::read_cloud`.)
//! let cloud = synth::sphere(3000, 1.0, synth::Sampling::QuasiUniform);
//! let surface = MlsSurface::new(cloud, &SurfaceOptions::default())?;
//! // What `mlsslice slice --uniform 0.25` does: the other settings take the defaults for
//! // the part, and every value is checked.
//! let opts = SliceSettings::default().with_uniform(Some(0.25)).resolve(&surface)?;
//! let (result, _plan) = slice(&surface, &opts, &Silent)?;
//! assert_eq!(result.layers.len(), 8); // 2 / 0.25
//!
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("sphere.cli");
//! write_output(&path, OutputFormat::Cli, &result, &OutputOptions::default())?;
//! assert!(std::fs::read_to_string(&path)?.starts_with("$$HEADERSTART"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub use mls_core as core;
pub use slicer_cli as slicer;
