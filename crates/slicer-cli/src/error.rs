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
    /// The size of one input unit in mm.
    Units,
    /// The nozzle diameter.
    Nozzle,
    /// The FDM extrusion width.
    LineWidth,
    /// The number of perimeters.
    Perimeters,
    /// The sparse infill density.
    Infill,
    /// The infill angle.
    InfillAngle,
    /// The top skin thickness.
    TopThickness,
    /// The bottom skin thickness.
    BottomThickness,
    /// The first layer's height.
    FirstLayerHeight,
    /// The motor step layer heights are rounded to.
    ZStep,
    /// The filament diameter.
    Filament,
    /// The nozzle temperature.
    Temperature,
    /// The bed temperature.
    BedTemperature,
    /// The printing speed.
    PrintSpeed,
    /// The first layer's printing speed.
    FirstLayerSpeed,
    /// The travel speed.
    TravelSpeed,
    /// The retraction length.
    Retract,
    /// The retraction speed.
    RetractSpeed,
    /// The bed size.
    BedSize,
    /// The SLM beam offset.
    BeamOffset,
    /// The SLM hatch spacing.
    HatchSpacing,
    /// The SLM hatch angle of the first layer.
    HatchAngle,
    /// The SLM hatch rotation per layer.
    HatchRotation,
    /// The SLM stripe width.
    HatchStripes,
    /// The start G-code template.
    StartGcode,
    /// The end G-code template.
    EndGcode,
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
            Field::Units => "units",
            Field::Nozzle => "nozzle",
            Field::LineWidth => "line_width",
            Field::Perimeters => "perimeters",
            Field::Infill => "infill",
            Field::InfillAngle => "infill_angle",
            Field::TopThickness => "top_thickness",
            Field::BottomThickness => "bottom_thickness",
            Field::FirstLayerHeight => "first_layer_height",
            Field::ZStep => "z_step",
            Field::Filament => "filament",
            Field::Temperature => "temperature",
            Field::BedTemperature => "bed_temperature",
            Field::PrintSpeed => "print_speed",
            Field::FirstLayerSpeed => "first_layer_speed",
            Field::TravelSpeed => "travel_speed",
            Field::Retract => "retract",
            Field::RetractSpeed => "retract_speed",
            Field::BedSize => "bed_size",
            Field::BeamOffset => "beam_offset",
            Field::HatchSpacing => "hatch_spacing",
            Field::HatchAngle => "hatch_angle",
            Field::HatchRotation => "hatch_rotation",
            Field::HatchStripes => "hatch_stripes",
            Field::StartGcode => "start_gcode",
            Field::EndGcode => "end_gcode",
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

    /// A layer option (`layer_min`, `layer_max`, `uniform`, `first_layer_height`) asks
    /// for a thickness the process cannot build.
    ///
    /// How to fix: give a thickness inside the process's range (the values are in input
    /// units; the range is in mm through `units`), or leave the option to its default.
    #[error(
        "{field} = {value} ({value_mm} mm at {units} mm per unit): {process} {machine}builds layers from {min_mm} to {max_mm} mm"
    )]
    OutsideProcessLimits {
        /// The option.
        field: Field,
        /// The value given, input units.
        value: Real,
        /// The value in mm.
        value_mm: Real,
        /// mm per input unit.
        units: Real,
        /// The process.
        process: crate::process::Process,
        /// What sets the range (`"with a 0.4 mm nozzle "`), or empty.
        machine: String,
        /// Thinnest buildable layer, mm.
        min_mm: Real,
        /// Thickest buildable layer, mm.
        max_mm: Real,
    },

    /// No whole number of motor steps lies between the layer limits.
    ///
    /// How to fix: a finer `z_step`, or wider layer limits.
    #[error(
        "z_step {step_mm} mm: no whole number of steps lies between the layer limits {min_mm} and {max_mm} mm"
    )]
    NoWholeSteps {
        /// The step, mm.
        step_mm: Real,
        /// Thinnest layer, mm.
        min_mm: Real,
        /// Thickest layer, mm.
        max_mm: Real,
    },

    /// A polygon operation of the process stage refused its input (a non-finite contour
    /// point: a bug upstream, or a hand-made result).
    #[error("process stage: {0}")]
    Polygon(#[from] crate::polygon::PolygonError),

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
            SliceError::OutsideProcessLimits { field, .. } => Some(*field),
            SliceError::NoWholeSteps { .. } => Some(Field::ZStep),
            SliceError::Plan(e) => e.field(),
            _ => None,
        }
    }
}
