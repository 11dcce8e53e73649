//! # mlsslice
//!
//! Slices raw point clouds into manufacturing layers through a moving-least-squares
//! surface. This facade re-exports the workspace's crates:
//! - [`core`]: the MLS surface, I/O, normals and curvature (`mls-core`);
//! - [`slicer`]: layer planning, contour marching and writers (`slicer-cli`).
#![deny(missing_docs)]

pub use mls_core as core;
pub use slicer_cli as slicer;
