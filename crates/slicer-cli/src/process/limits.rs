//! What a process can build and the resolved options of each process, in millimetres.
//! The defaults and the checks are [`crate::SliceSettings::resolve`]'s; these are the
//! results.

use mls_core::Real;
use serde::{Deserialize, Serialize};

/// What the layers are made into.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum ProcessKind {
    /// The contours only, as sliced (no process stage): what every output wrote before the
    /// process stage existed.
    #[default]
    Contours,
    /// Fused deposition (FDM/FFF): perimeters, infill and skins, G-code for Marlin.
    Fdm,
    /// Powder bed fusion (SLM/SLS): beam-compensated contours and hatches, CLI.
    Slm,
}

impl ProcessKind {
    /// `contours`, `fdm` or `slm`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            ProcessKind::Contours => "contours",
            ProcessKind::Fdm => "fdm",
            ProcessKind::Slm => "slm",
        }
    }

    /// Where open contours end by default for this process
    /// ([`crate::SliceSettings::data_edge`]): at the data's edge for `contours` (a slice
    /// that does not invent surface where the scan has none), but only where the weight
    /// fades for `fdm` and `slm`: a machine cannot fill an open outline (an open contour
    /// prints as a single line), so there the MLS surface's own extrapolation closes the
    /// sections across a scan's small holes and sparse patches (the bunny's 6.6 mm hole at
    /// 57 mm and its sparse patch between the ears stay closed).
    #[must_use]
    pub const fn default_data_edge(self) -> Option<mls_core::DataEdge> {
        match self {
            ProcessKind::Contours => Some(mls_core::DataEdge::DEFAULT),
            ProcessKind::Fdm | ProcessKind::Slm => None,
        }
    }
}

impl std::fmt::Display for ProcessKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The layer thicknesses a process can build, in mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProcessLimits {
    /// Thinnest layer, mm.
    pub layer_min: Real,
    /// Thickest layer, mm.
    pub layer_max: Real,
}

impl ProcessLimits {
    /// Thinnest FDM layer, mm.
    pub const FDM_LAYER_MIN: Real = 0.05;
    /// Thickest FDM layer as a fraction of the nozzle diameter.
    pub const FDM_LAYER_MAX_PER_NOZZLE: Real = 0.75;
    /// Thinnest SLM layer, mm.
    pub const SLM_LAYER_MIN: Real = 0.02;
    /// Thickest SLM layer, mm.
    pub const SLM_LAYER_MAX: Real = 0.06;

    /// FDM with a nozzle of `nozzle` mm: layers from 0.05 mm to 0.75 × nozzle.
    #[must_use]
    pub fn fdm(nozzle: Real) -> Self {
        Self {
            layer_min: Self::FDM_LAYER_MIN,
            // Rounded to 10⁻⁹ mm, so 0.75 × 0.4 reads 0.3 in messages.
            layer_max: (Self::FDM_LAYER_MAX_PER_NOZZLE * nozzle * 1e9).round() / 1e9,
        }
    }

    /// SLM: layers from 0.02 to 0.06 mm.
    #[must_use]
    pub const fn slm() -> Self {
        Self {
            layer_min: Self::SLM_LAYER_MIN,
            layer_max: Self::SLM_LAYER_MAX,
        }
    }

    /// Whether `thickness` (mm) can be built, with a relative allowance of 10⁻⁹ for
    /// rounding through the unit conversion.
    #[must_use]
    pub fn admits(&self, thickness: Real) -> bool {
        let tol = 1e-9 * self.layer_max;
        thickness >= self.layer_min - tol && thickness <= self.layer_max + tol
    }
}

/// The resolved options of the FDM process, in mm, °C and mm/s. Made by
/// [`crate::SliceSettings::resolve`], which holds the defaults and checks every value.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct FdmOptions {
    /// Nozzle diameter.
    pub nozzle: Real,
    /// Extrusion width of every line (the outer perimeter's centre line lies half of it
    /// inside the nominal contour).
    pub line_width: Real,
    /// Number of perimeter loops.
    pub perimeters: usize,
    /// Sparse infill density in [0, 1] (1: solid).
    pub infill: Real,
    /// Angle of the infill lines on even layers, degrees (odd layers: + 90°).
    pub infill_angle: Real,
    /// Solid skin under every top surface, mm.
    pub top_thickness: Real,
    /// Solid skin over every bottom surface, mm.
    pub bottom_thickness: Real,
    /// Filament diameter.
    pub filament: Real,
    /// Nozzle temperature, °C.
    pub temperature: Real,
    /// Bed temperature, °C (0: no bed heating).
    pub bed_temperature: Real,
    /// Speed of extruding moves.
    pub print_speed: Real,
    /// Speed of the first layer's extruding moves.
    pub first_layer_speed: Real,
    /// Speed of travel moves.
    pub travel_speed: Real,
    /// Filament retracted before a travel, mm (0: never).
    pub retract: Real,
    /// Speed of retraction and unretraction.
    pub retract_speed: Real,
    /// Travels shorter than this do not retract, mm.
    pub retract_min_travel: Real,
    /// Bed size (x, y), mm; the part is centred on it.
    pub bed: [Real; 2],
    /// Print quality: path resolution, seams, skirt and brim, infill overlap, the print
    /// estimate's acceleration.
    pub quality: super::QualityOptions,
    /// Overhangs, supports and bridges (issue 30).
    pub support: super::SupportOptions,
}

/// The resolved options of the SLM process, in mm and degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SlmOptions {
    /// Beam offset: outer contours move in and holes out by it.
    pub beam_offset: Real,
    /// Distance between hatch lines.
    pub hatch_spacing: Real,
    /// Hatch angle of layer 0, degrees.
    pub hatch_angle: Real,
    /// The hatch angle grows by this each layer, degrees.
    pub hatch_rotation: Real,
    /// Hatch lines cut into stripes of this width, mm (`None`: whole lines).
    pub stripe_width: Option<Real>,
}

/// The process stage's resolved options; [`ProcessOptions::Contours`] runs no stage.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[non_exhaustive]
#[expect(
    clippy::large_enum_variant,
    reason = "made once per run and passed by reference; boxing the FDM options would cost a \
              `Copy` the callers rely on"
)]
pub enum ProcessOptions {
    /// No process stage: the contours as sliced.
    #[default]
    Contours,
    /// FDM toolpaths.
    Fdm(FdmOptions),
    /// SLM contours and hatches.
    Slm(SlmOptions),
}

impl ProcessOptions {
    /// Which process.
    #[must_use]
    pub const fn process(&self) -> ProcessKind {
        match self {
            ProcessOptions::Contours => ProcessKind::Contours,
            ProcessOptions::Fdm(_) => ProcessKind::Fdm,
            ProcessOptions::Slm(_) => ProcessKind::Slm,
        }
    }
}
