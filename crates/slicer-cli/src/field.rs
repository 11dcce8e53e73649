//! The settings by name: [`Field`], what an [`crate::Error::InvalidValue`] is about. One
//! place for a setting's name (`cusp`, as the library and the Python binding spell it) and
//! its command-line flag (`--cusp`), so that every caller names it the same way.

/// An option of [`crate::SliceSettings`] / [`crate::SliceOptions`], by name: what a
/// [`crate::Error::InvalidValue`] is about.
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
    /// The most adjacent layers may differ by.
    LayerStep,
    /// The thickness of the shell a one-sided scan is built as.
    Shell,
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
    /// The FDM path resolution.
    Resolution,
    /// The seam placement.
    Seam,
    /// The skirt loops.
    SkirtLoops,
    /// The skirt's distance from the part.
    SkirtDistance,
    /// The brim's width.
    BrimWidth,
    /// The print estimate's acceleration.
    Acceleration,
    /// The infill's overlap with the inner wall.
    InfillOverlap,
    /// Where supports stand.
    Supports,
    /// The overhang angle from vertical.
    SupportAngle,
    /// The distance between sparse support lines.
    SupportSpacing,
    /// The support's dense interface layers.
    SupportInterfaceLayers,
    /// The gap between the support and the part above it.
    SupportZGap,
    /// The gap between the support and the part beside it.
    SupportXyGap,
    /// The speed of bridge lines.
    BridgeSpeed,
    /// The Gaussian scale h of the MLS surface (input units).
    H,
    /// The multiple of the point spacing the automatic h takes.
    HFactor,
    /// The kernel's cutoff, in units of h.
    Cutoff,
    /// The neighbours of the normal estimate.
    NormalNeighbors,
    /// The smoothing passes over estimated normals.
    NormalSmoothing,
    /// The neighbours of the outlier filter.
    OutlierNeighbors,
    /// The outlier filter's threshold, in standard deviations.
    Outliers,
    /// The worker threads.
    Threads,
    /// The number of slabs a slab-wise run cuts the part into (`--slabs N`).
    Slabs,
    /// The one slab a run computes (`--slab K/N`).
    Slab,
    /// The input points (an empty or malformed array).
    Points,
    /// The input normals (not one per point).
    Normals,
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
            Field::LayerStep => "layer_step",
            Field::Shell => "shell",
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
            Field::Resolution => "resolution",
            Field::Seam => "seam",
            Field::SkirtLoops => "skirt_loops",
            Field::SkirtDistance => "skirt_distance",
            Field::BrimWidth => "brim_width",
            Field::Acceleration => "acceleration",
            Field::InfillOverlap => "infill_overlap",
            Field::Supports => "supports",
            Field::SupportAngle => "support_angle",
            Field::SupportSpacing => "support_spacing",
            Field::SupportInterfaceLayers => "support_interface_layers",
            Field::SupportZGap => "support_z_gap",
            Field::SupportXyGap => "support_xy_gap",
            Field::BridgeSpeed => "bridge_speed",
            Field::H => "h",
            Field::HFactor => "h_factor",
            Field::Cutoff => "cutoff",
            Field::NormalNeighbors => "normal_neighbors",
            Field::NormalSmoothing => "normal_smoothing",
            Field::OutlierNeighbors => "outlier_neighbors",
            Field::Outliers => "outliers",
            Field::Threads => "threads",
            Field::Slabs => "slabs",
            Field::Slab => "slab",
            Field::Points => "points",
            Field::Normals => "normals",
        }
    }

    /// The `mlsslice` flag that sets the field (`--cusp`, `--hole-weight`, …): the name with
    /// `-` for `_`, but where the flag is shorter. `None` for what no flag sets (the
    /// points of an array, the planning grid).
    ///
    /// ```
    /// use mls_slicer::Field;
    /// assert_eq!(Field::LayerMin.name(), "layer_min"); // the setting, as Python spells it
    /// assert_eq!(Field::LayerMin.flag().as_deref(), Some("--layer-min"));
    /// assert_eq!(Field::HoleWeightRatio.flag().as_deref(), Some("--hole-weight"));
    /// assert_eq!(Field::Points.flag(), None);
    /// ```
    #[must_use]
    pub fn flag(self) -> Option<String> {
        let name = match self {
            Field::HoleWeightRatio => "hole_weight",
            Field::BedSize => "bed_size",
            Field::SampleCell | Field::Points | Field::Normals => return None,
            other => other.name(),
        };
        Some(format!("--{}", name.replace('_', "-")))
    }

    /// The field an mls-core option's name ([`mls_core::MlsError::InvalidParameter`])
    /// stands for.
    #[must_use]
    pub fn from_core_name(name: &str) -> Option<Self> {
        Some(match name {
            "h" => Field::H,
            "factor" => Field::HFactor,
            "cutoff" => Field::Cutoff,
            "normal_neighbors" => Field::NormalNeighbors,
            "normal_smoothing" => Field::NormalSmoothing,
            "neighbors" => Field::OutlierNeighbors,
            "std_ratio" => Field::Outliers,
            _ => return None,
        })
    }
}

impl std::fmt::Display for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
