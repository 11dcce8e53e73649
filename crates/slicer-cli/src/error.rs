//! The slicer's typed errors: [`SliceError`] for a run, naming the option ([`Field`]) a
//! bad value came from, so that an application can say it in its own words (the
//! `mlsslice` binary names its flags).

use mls_core::{MlsError, Real, Vec3};

use crate::plan::PlanError;

/// An option of [`crate::SliceSettings`] / [`crate::SliceOptions`], by name: what a
/// [`SliceError::InvalidValue`] is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Field {
    /// The cusp height bound δ.
    Cusp,
    /// The chord error bound δs.
    Chord,
    /// The thinnest layer.
    LayerMin,
    /// The thickest layer.
    LayerMax,
    /// The uniform layer thickness.
    Uniform,
    /// The build axis.
    Axis,
    /// The gap-bridging length.
    CloseGaps,
    /// The hole threshold, a fraction of the typical weight.
    HoleWeightRatio,
    /// The largest osculating radius of the step length.
    RMax,
    /// The projection baseline's band half-width.
    Band,
    /// The planning-sample grid, in units of h.
    SampleCell,
}

impl Field {
    /// The field's name in [`crate::SliceSettings`] (`cusp`, `layer_min`, …).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Field::Cusp => "cusp",
            Field::Chord => "chord",
            Field::LayerMin => "layer_min",
            Field::LayerMax => "layer_max",
            Field::Uniform => "uniform",
            Field::Axis => "axis",
            Field::CloseGaps => "close_gaps",
            Field::HoleWeightRatio => "hole_weight_ratio",
            Field::RMax => "r_max",
            Field::Band => "band",
            Field::SampleCell => "sample_cell",
        }
    }
}

impl std::fmt::Display for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a slice could not be made. Bad values name their [`Field`]; the other variants say
/// what to change.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SliceError {
    /// [`crate::Progress::cancelled`] asked the run to stop. Nothing was computed that the
    /// caller could use.
    #[error("slicing was cancelled")]
    Cancelled,

    /// An option has a value outside its range.
    ///
    /// How to fix: give a value that meets `expected`, or leave the option automatic.
    #[error("{field} = {value}: {expected}")]
    InvalidValue {
        /// The option.
        field: Field,
        /// The value given.
        value: Real,
        /// What the value must be.
        expected: &'static str,
    },

    /// The part has no height along the build axis: there is nothing to stack layers on.
    ///
    /// How to fix: choose an axis along which the part has some height.
    #[error(
        "the cloud is flat across the build axis (height {height:e} along {axis}): there are no layers to slice; choose an axis along which the part has some height"
    )]
    FlatAlongAxis {
        /// The part's height along the axis.
        height: Real,
        /// The build axis.
        axis: Vec3,
    },

    /// No input point could be moved onto the MLS surface, so there is nothing to plan
    /// from.
    ///
    /// How to fix: check h (too small leaves points without neighbours) and the normals.
    #[error("no input point could be moved onto the MLS surface; check h and the normals")]
    NoSurfaceSamples,

    /// The layer plan could not be made.
    #[error("cannot plan the layers: {0}")]
    Plan(#[from] PlanError),

    /// The MLS surface refused an evaluation or the options.
    #[error("{0}")]
    Surface(#[from] MlsError),
}

impl SliceError {
    /// The option a bad value came from, when the error is about one.
    #[must_use]
    pub fn field(&self) -> Option<Field> {
        match self {
            SliceError::InvalidValue { field, .. } => Some(*field),
            SliceError::FlatAlongAxis { .. } => Some(Field::Axis),
            SliceError::Plan(e) => e.field(),
            _ => None,
        }
    }
}
