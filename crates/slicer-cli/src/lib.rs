//! # slicer-cli: adaptive direct slicing of point clouds
//!
//! Placeholder crate root; the slicing pipeline lands with the slicing issue.
#![deny(missing_docs)]

mod model;

pub use model::{Containment, Contour, Layer, LayerFrame, SliceResult, SliceStats};

mod plan;

pub use plan::{
    CutAt, LayerDiagnostics, LayerPlan, PlanError, PlanOptions, PlannedLayer, SurfaceSample,
    WallDeviation, cusp_height, fewest_layers, layer_deviation, max_thickness, plan_layers,
    wall_deviation,
};
