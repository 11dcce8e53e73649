//! # slicer-cli: adaptive direct slicing of point clouds
//!
//! Placeholder crate root; the slicing pipeline lands with the slicing issue.
#![deny(missing_docs)]

mod model;

pub use model::{Containment, Contour, Layer, LayerFrame, SliceResult, SliceStats};
mod contour;

pub use contour::{ContourOptions, Seed, SliceContours, seeds_near, trace_slice};
