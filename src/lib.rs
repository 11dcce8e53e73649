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
//! use mlsslice::slicer::{PlanOptions, Silent, SliceOptions, slice};
//!
//! let cloud = synth::sphere(3000, 1.0, synth::Sampling::QuasiUniform);
//! let surface = MlsSurface::new(cloud, &SurfaceOptions::default())?;
//! let plan = PlanOptions::default().with_uniform(Some(0.25));
//! let (result, _) = slice(&surface, &SliceOptions::new(Vec3::Z, plan, 0.01), &Silent)?;
//! assert_eq!(result.layers.len(), 8); // 2 / 0.25
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub use mls_core as core;
pub use slicer_cli as slicer;
