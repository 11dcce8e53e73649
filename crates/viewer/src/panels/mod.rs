//! The panels, each a `*_ui` function taking `&mut` to just what it edits and returning
//! the [`crate::Command`] it asks for:
//! - [`params`]: slicing parameters, Slice/Cancel and progress, display options, export;
//! - [`view3d`]: the 3D view (GPU points, CPU fallback);
//! - [`layer`]: the 2D view of one layer;
//! - [`plots`]: d, θ, k against height.

pub mod layer;
pub mod params;
pub mod plots;
pub mod view3d;
