//! What a user chooses, and the defaults for what they leave open: [`SliceSettings`] →
//! [`SliceSettings::resolve`] → [`SliceOptions`]. The one place the default policy lives;
//! the `mlsslice` binary, the viewer, the benchmarks and the experiments all go through it.

use mls_core::{DataEdge, MlsSurface, Real, Vec3};

use crate::contour::ContourOptions;
use crate::error::Error;
use crate::field::Field;
use crate::model::Containment;
use crate::options::{Method, Restack, SliceOptions, check_contour_fractions};
use crate::plan::{PlanError, PlanOptions, positive_length};
use crate::process::{
    FdmOptions, ProcessKind, ProcessLimits, ProcessOptions, QualityOptions, Seam, SlmOptions,
    SupportMode, SupportOptions,
};

/// How the contours are made, as a user chooses it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum MethodSetting {
    /// Intersect each plane with the MLS surface (the seed's method).
    #[default]
    Mls,
    /// The projection baseline: points within `band` of the plane, chained.
    Projection {
        /// Half-width Δd of the band. Default: `None` = 2 × point spacing.
        band: Option<Real>,
    },
}

/// A user's choices for a slice; everything left `None` gets the default for the part,
/// resolved by [`SliceSettings::resolve`] from the part's height along the axis (and the
/// point spacing). Plain data, no checks: [`SliceSettings::resolve`] checks.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SliceSettings {
    /// Build axis (any length but zero; normalised). Default: +z.
    pub axis: Vec3,
    /// Cusp height bound δ. Default: `None` =
    /// [`SliceSettings::DEFAULT_CUSP_FRACTION`] of the part's height.
    pub cusp: Option<Real>,
    /// Chord error bound δs. Default: `None` = half the cusp.
    pub chord: Option<Real>,
    /// Thinnest layer. Default: `None` = a quarter of the cusp (or the uniform thickness,
    /// if thinner).
    pub layer_min: Option<Real>,
    /// Thickest layer. Default: `None` = 25 × cusp, at most an eighth of the height, at
    /// least `layer_min` (or the uniform thickness, if thicker).
    pub layer_max: Option<Real>,
    /// Uniform layers of this thickness instead of adaptive ones. Default: `None`.
    pub uniform: Option<Real>,
    /// Containment of the layered part. Default: [`Containment::Mid`].
    pub containment: Containment,
    /// Bridge gaps between open contour ends up to this length. Default: 0 (never).
    pub close_gaps: Real,
    /// The hole threshold ([`ContourOptions::hole_weight_ratio`]). Default:
    /// [`ContourOptions::DEFAULT_HOLE_WEIGHT_RATIO`].
    pub hole_weight_ratio: Real,
    /// Where open contours end: `Some(Some(edge))` at the data's edge by this test
    /// ([`ContourOptions::data_edge`]), `Some(None)` only where the weight fades. Default:
    /// `None`, the process's own ([`ProcessKind::default_data_edge`]: at the data's edge for
    /// contours, off for `fdm` and `slm`, whose outlines must close), resolved by
    /// [`SliceSettings::resolve`] whichever way the process was set.
    pub data_edge: Option<Option<DataEdge>>,
    /// Which layers are stacked again by measuring ([`SliceOptions::restack`]). Default:
    /// [`Restack::Runs`].
    pub restack: Restack,
    /// Largest osculating radius for the step length. Default: `None` = the model's
    /// diagonal.
    pub r_max: Option<Real>,
    /// Contour method. Default: [`MethodSetting::Mls`].
    pub method: MethodSetting,
    /// What the layers are made into. Default: [`ProcessKind::Contours`] (no process stage;
    /// every other setting below is then only checked, not used).
    pub process: ProcessKind,
    /// Size of one input unit in mm: the process works in mm. Default: `None` = 1 (input
    /// in mm); see [`suggest_units`] for a part whose size says otherwise.
    pub units: Option<Real>,
    /// The machine's and the process's parameters, in mm. Default: every one `None`, the
    /// process's default ([`MachineSettings`]).
    pub machine: MachineSettings,
}

/// The machine's and the process's parameters as a user chooses them, in mm, °C, mm/s
/// and degrees; `None` takes the default given with each (for the process chosen in
/// [`SliceSettings::process`]). Plain data; [`SliceSettings::resolve`] checks.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[non_exhaustive]
pub struct MachineSettings {
    /// FDM nozzle diameter. Default: [`MachineSettings::DEFAULT_NOZZLE`].
    pub nozzle: Option<Real>,
    /// FDM extrusion width. Default: [`MachineSettings::DEFAULT_LINE_WIDTH_PER_NOZZLE`] ×
    /// nozzle.
    pub line_width: Option<Real>,
    /// FDM perimeter loops. Default: [`MachineSettings::DEFAULT_PERIMETERS`].
    pub perimeters: Option<usize>,
    /// FDM sparse infill density in [0, 1]. Default: [`MachineSettings::DEFAULT_INFILL`].
    pub infill: Option<Real>,
    /// FDM infill angle of even layers, degrees (odd layers turn by 90°). Default: 45.
    pub infill_angle: Option<Real>,
    /// FDM top skin thickness. Default: [`MachineSettings::DEFAULT_TOP_THICKNESS`].
    pub top_thickness: Option<Real>,
    /// FDM bottom skin thickness. Default: [`MachineSettings::DEFAULT_BOTTOM_THICKNESS`].
    pub bottom_thickness: Option<Real>,
    /// Height of the first layer. Default: FDM half the nozzle (0.2 mm for 0.4) within the
    /// layer limits; SLM the plan's own first layer.
    pub first_layer_height: Option<Real>,
    /// Layer heights are rounded to whole multiples of this motor step (the layer limits
    /// still hold). Default: `None` (no rounding).
    pub z_step: Option<Real>,
    /// Adjacent layers differ by at most this much, mm, by thinning layers (the measured
    /// cusp bound holds on every layer; the first layer is exempt; 0: not smoothed).
    /// Default: FDM [`MachineSettings::DEFAULT_LAYER_STEP`]; SLM and contours not
    /// smoothed. Not applied with [`MachineSettings::z_step`].
    pub layer_step: Option<Real>,
    /// Build the surface as a shell this thick, mm: the band within ±shell/2 of the MLS
    /// surface, ended at the data's edge ([`crate::shell_contours`]), for a scan seen from
    /// one side, whose sections are open lines. Turns the data edge on unless
    /// [`SliceSettings::data_edge`] says otherwise. Default: `None` (no shell).
    pub shell: Option<Real>,
    /// FDM filament diameter. Default: 1.75.
    pub filament: Option<Real>,
    /// FDM nozzle temperature, °C, at most [`MachineSettings::MAX_TEMPERATURE`].
    /// Default: [`MachineSettings::DEFAULT_TEMPERATURE`].
    pub temperature: Option<Real>,
    /// FDM bed temperature, °C (0: unheated). Default:
    /// [`MachineSettings::DEFAULT_BED_TEMPERATURE`].
    pub bed_temperature: Option<Real>,
    /// FDM printing speed, mm/s. Default: 40.
    pub print_speed: Option<Real>,
    /// FDM first-layer printing speed, mm/s. Default: 20.
    pub first_layer_speed: Option<Real>,
    /// FDM travel speed, mm/s. Default: 150.
    pub travel_speed: Option<Real>,
    /// FDM retraction length (0: none). Default: 0.8.
    pub retract: Option<Real>,
    /// FDM retraction speed, mm/s. Default: 35.
    pub retract_speed: Option<Real>,
    /// FDM bed size (x, y); the part is centred on it. Default:
    /// [`MachineSettings::DEFAULT_BED`].
    pub bed: Option<[Real; 2]>,
    /// SLM beam offset. Default: [`MachineSettings::DEFAULT_BEAM_OFFSET`].
    pub beam_offset: Option<Real>,
    /// SLM hatch spacing. Default: [`MachineSettings::DEFAULT_HATCH_SPACING`].
    pub hatch_spacing: Option<Real>,
    /// SLM hatch angle of layer 0, degrees. Default: 0.
    pub hatch_angle: Option<Real>,
    /// SLM hatch rotation per layer, degrees. Default:
    /// [`MachineSettings::DEFAULT_HATCH_ROTATION`].
    pub hatch_rotation: Option<Real>,
    /// SLM stripe width (hatch lines cut into stripes). Default: `None` (whole lines).
    pub hatch_stripes: Option<Real>,
    /// FDM: paths simplified within this distance, mm (0: not simplified). Default:
    /// 0.0125 (PrusaSlicer's `gcode_resolution`).
    pub resolution: Option<Real>,
    /// FDM: where outer loops start. Default: [`Seam::Aligned`].
    pub seam: Option<Seam>,
    /// FDM: skirt loops around the first layer (0: none). Default: 1.
    pub skirt_loops: Option<usize>,
    /// FDM: gap between the part (or brim) and the skirt, mm. Default: 3.
    pub skirt_distance: Option<Real>,
    /// FDM: brim width around the first layer, mm (0: none). Default: 0.
    pub brim_width: Option<Real>,
    /// FDM: acceleration of the print-time estimate, mm/s². Default: 1000.
    pub acceleration: Option<Real>,
    /// FDM: sparse infill reaches this fraction of the line width into the inner wall.
    /// Default: 0.15.
    pub infill_overlap: Option<Real>,
    /// FDM: where supports stand (bridges print in every mode). Default:
    /// [`SupportMode::None`].
    pub supports: Option<SupportMode>,
    /// FDM: overhang angle from vertical, degrees, in [0, 89]. Default: 50 (Cura's).
    pub support_angle: Option<Real>,
    /// FDM: distance between sparse support lines, mm, at least the line width. Default: 2.
    pub support_spacing: Option<Real>,
    /// FDM: dense interface layers at the top of the supports (at most 100). Default: 2.
    pub support_interface_layers: Option<usize>,
    /// FDM: empty gap between the support and the part above it, mm, at most 5. Default:
    /// 0.2.
    pub support_z_gap: Option<Real>,
    /// FDM: gap between the support and the part beside it, mm, at most 10. Default: 0.6
    /// × the line width.
    pub support_xy_gap: Option<Real>,
    /// FDM: speed of bridge lines, mm/s. Default: 25.
    pub bridge_speed: Option<Real>,
}

impl MachineSettings {
    /// Default nozzle, mm.
    pub const DEFAULT_NOZZLE: Real = 0.4;
    /// Default extrusion width per nozzle diameter.
    pub const DEFAULT_LINE_WIDTH_PER_NOZZLE: Real = 1.125;
    /// Default perimeter count.
    pub const DEFAULT_PERIMETERS: usize = 2;
    /// Default infill density.
    pub const DEFAULT_INFILL: Real = 0.2;
    /// Default infill angle, degrees.
    pub const DEFAULT_INFILL_ANGLE: Real = 45.0;
    /// Default top skin, mm.
    pub const DEFAULT_TOP_THICKNESS: Real = 0.8;
    /// Default bottom skin, mm.
    pub const DEFAULT_BOTTOM_THICKNESS: Real = 0.6;
    /// Default first layer per nozzle diameter (FDM).
    pub const DEFAULT_FIRST_LAYER_PER_NOZZLE: Real = 0.5;
    /// Default FDM [`MachineSettings::layer_step`], mm (Cura's `--layer-step 0.01` is
    /// finer; PrusaSlicer's adaptive layers have no such bound).
    pub const DEFAULT_LAYER_STEP: Real = 0.05;
    /// Default filament diameter, mm.
    pub const DEFAULT_FILAMENT: Real = 1.75;
    /// Default nozzle temperature, °C (PLA).
    pub const DEFAULT_TEMPERATURE: Real = 210.0;
    /// Default bed temperature, °C (PLA).
    pub const DEFAULT_BED_TEMPERATURE: Real = 60.0;
    /// Hottest temperature accepted, °C.
    pub const MAX_TEMPERATURE: Real = 450.0;
    /// Hottest bed accepted, °C.
    pub const MAX_BED_TEMPERATURE: Real = 200.0;
    /// Default printing speed, mm/s.
    pub const DEFAULT_PRINT_SPEED: Real = 40.0;
    /// Default first-layer speed, mm/s.
    pub const DEFAULT_FIRST_LAYER_SPEED: Real = 20.0;
    /// Default travel speed, mm/s.
    pub const DEFAULT_TRAVEL_SPEED: Real = 150.0;
    /// Default retraction, mm.
    pub const DEFAULT_RETRACT: Real = 0.8;
    /// Default retraction speed, mm/s.
    pub const DEFAULT_RETRACT_SPEED: Real = 35.0;
    /// Travels shorter than this do not retract, mm (PrusaSlicer's `retract_before_travel`).
    pub const RETRACT_MIN_TRAVEL: Real = 2.0;
    /// The largest bed side accepted, mm (10 m).
    pub const MAX_BED: Real = 10_000.0;
    /// Default bed, mm (a common 220 × 220 bed).
    pub const DEFAULT_BED: [Real; 2] = [220.0, 220.0];
    /// Default SLM beam offset, mm.
    pub const DEFAULT_BEAM_OFFSET: Real = 0.05;
    /// Default SLM hatch spacing, mm.
    pub const DEFAULT_HATCH_SPACING: Real = 0.1;
    /// Default SLM hatch rotation per layer, degrees.
    pub const DEFAULT_HATCH_ROTATION: Real = 67.0;
    /// The most motor steps in the thickest layer: a finer `z_step` is refused.
    pub const MAX_STEPS_PER_LAYER: Real = 1e6;
    /// The slowest feed rate accepted, mm/s (a printer handed F0 stalls).
    pub const MIN_SPEED: Real = 0.1;
    /// The fastest feed rate accepted, mm/s.
    pub const MAX_SPEED: Real = 2000.0;
    /// The FDM default cusp as a fraction of the thickest layer.
    pub const FDM_CUSP_PER_LAYER_MAX: Real = 1.0 / 3.0;
    /// The SLM default cusp as a fraction of the thickest layer.
    pub const SLM_CUSP_PER_LAYER_MAX: Real = 1.0 / 3.0;

    /// These settings, each left `None` taking `fallback`'s: a printer profile
    /// ([`crate::PrusaConfig`]) under the flags given.
    #[must_use]
    pub fn or(self, fallback: &Self) -> Self {
        Self {
            nozzle: self.nozzle.or(fallback.nozzle),
            line_width: self.line_width.or(fallback.line_width),
            perimeters: self.perimeters.or(fallback.perimeters),
            infill: self.infill.or(fallback.infill),
            infill_angle: self.infill_angle.or(fallback.infill_angle),
            top_thickness: self.top_thickness.or(fallback.top_thickness),
            bottom_thickness: self.bottom_thickness.or(fallback.bottom_thickness),
            first_layer_height: self.first_layer_height.or(fallback.first_layer_height),
            z_step: self.z_step.or(fallback.z_step),
            layer_step: self.layer_step.or(fallback.layer_step),
            shell: self.shell.or(fallback.shell),
            filament: self.filament.or(fallback.filament),
            temperature: self.temperature.or(fallback.temperature),
            bed_temperature: self.bed_temperature.or(fallback.bed_temperature),
            print_speed: self.print_speed.or(fallback.print_speed),
            first_layer_speed: self.first_layer_speed.or(fallback.first_layer_speed),
            travel_speed: self.travel_speed.or(fallback.travel_speed),
            retract: self.retract.or(fallback.retract),
            retract_speed: self.retract_speed.or(fallback.retract_speed),
            bed: self.bed.or(fallback.bed),
            beam_offset: self.beam_offset.or(fallback.beam_offset),
            hatch_spacing: self.hatch_spacing.or(fallback.hatch_spacing),
            hatch_angle: self.hatch_angle.or(fallback.hatch_angle),
            hatch_rotation: self.hatch_rotation.or(fallback.hatch_rotation),
            hatch_stripes: self.hatch_stripes.or(fallback.hatch_stripes),
            resolution: self.resolution.or(fallback.resolution),
            seam: self.seam.or(fallback.seam),
            skirt_loops: self.skirt_loops.or(fallback.skirt_loops),
            skirt_distance: self.skirt_distance.or(fallback.skirt_distance),
            brim_width: self.brim_width.or(fallback.brim_width),
            acceleration: self.acceleration.or(fallback.acceleration),
            infill_overlap: self.infill_overlap.or(fallback.infill_overlap),
            supports: self.supports.or(fallback.supports),
            support_angle: self.support_angle.or(fallback.support_angle),
            support_spacing: self.support_spacing.or(fallback.support_spacing),
            support_interface_layers: self
                .support_interface_layers
                .or(fallback.support_interface_layers),
            support_z_gap: self.support_z_gap.or(fallback.support_z_gap),
            support_xy_gap: self.support_xy_gap.or(fallback.support_xy_gap),
            bridge_speed: self.bridge_speed.or(fallback.bridge_speed),
        }
    }

    /// Checks the values given, each on its own: positive lengths and speeds, fractions
    /// in range, temperatures in [0, 450] °C, finite angles.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the field.
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |field, value, expected| {
            Err(Error::InvalidValue {
                field,
                value,
                expected: std::borrow::Cow::Borrowed(expected),
            })
        };
        for (field, value) in [
            (Field::Nozzle, self.nozzle),
            (Field::LineWidth, self.line_width),
            (Field::FirstLayerHeight, self.first_layer_height),
            (Field::ZStep, self.z_step),
            (Field::Shell, self.shell),
            (Field::Filament, self.filament),
            (Field::PrintSpeed, self.print_speed),
            (Field::FirstLayerSpeed, self.first_layer_speed),
            (Field::TravelSpeed, self.travel_speed),
            (Field::RetractSpeed, self.retract_speed),
            (Field::HatchSpacing, self.hatch_spacing),
            (Field::Acceleration, self.acceleration),
            (Field::HatchStripes, self.hatch_stripes),
            (Field::SupportSpacing, self.support_spacing),
            (Field::BridgeSpeed, self.bridge_speed),
        ] {
            if let Some(v) = value
                && !(v.is_finite() && v > 0.0)
            {
                return bad(
                    field,
                    v,
                    "must be a positive number (mm, or mm/s for speeds)",
                );
            }
        }
        for (field, value) in [
            (Field::PrintSpeed, self.print_speed),
            (Field::FirstLayerSpeed, self.first_layer_speed),
            (Field::TravelSpeed, self.travel_speed),
            (Field::RetractSpeed, self.retract_speed),
            (Field::BridgeSpeed, self.bridge_speed),
        ] {
            if let Some(v) = value
                && !(Self::MIN_SPEED..=Self::MAX_SPEED).contains(&v)
            {
                return bad(
                    field,
                    v,
                    "must be a feed rate a printer can run, from 0.1 to 2000 mm/s",
                );
            }
        }
        if let Some(v) = self.retract
            && v > 20.0
        {
            return bad(
                Field::Retract,
                v,
                "must be at most 20 mm of filament (a few mm is usual; 0 for none)",
            );
        }
        for (field, value) in [
            (Field::TopThickness, self.top_thickness),
            (Field::BottomThickness, self.bottom_thickness),
            (Field::Retract, self.retract),
            (Field::BeamOffset, self.beam_offset),
            (Field::Resolution, self.resolution),
            (Field::SkirtDistance, self.skirt_distance),
            (Field::BrimWidth, self.brim_width),
            (Field::LayerStep, self.layer_step),
            (Field::SupportZGap, self.support_z_gap),
            (Field::SupportXyGap, self.support_xy_gap),
        ] {
            if let Some(v) = value
                && !(v.is_finite() && v >= 0.0)
            {
                return bad(field, v, "must be a length ≥ 0 in mm");
            }
        }
        if let Some(v) = self.support_z_gap
            && v > 5.0
        {
            return bad(
                Field::SupportZGap,
                v,
                "must be at most 5 mm (a layer or two, 0.1–0.3 mm, is usual)",
            );
        }
        if let Some(v) = self.support_xy_gap
            && v > 10.0
        {
            return bad(
                Field::SupportXyGap,
                v,
                "must be at most 10 mm (about half a line width is usual)",
            );
        }
        if let Some(v) = self.support_angle
            && !(0.0..=89.0).contains(&v)
        {
            return bad(
                Field::SupportAngle,
                v,
                "must be an angle from vertical from 0 to 89 degrees (50 is usual)",
            );
        }
        if let Some(v) = self.support_spacing {
            let w = self.fdm_options().line_width;
            if v < w || v > 100.0 {
                return Err(Error::invalid_owned(
                    Field::SupportSpacing,
                    v,
                    format!("must be from the line width ({w} mm) to 100 mm between support lines"),
                ));
            }
        }
        if let Some(v) = self.infill
            && !(0.0..=1.0).contains(&v)
        {
            return bad(
                Field::Infill,
                v,
                "must be a density from 0 (hollow) to 1 (solid)",
            );
        }
        for (field, value) in [
            (Field::Temperature, self.temperature),
            (Field::BedTemperature, self.bed_temperature),
        ] {
            if let Some(v) = value
                && !(0.0..=Self::MAX_TEMPERATURE).contains(&v)
            {
                return bad(field, v, "must be a temperature from 0 to 450 °C");
            }
        }
        if let Some(v) = self.bed_temperature
            && v > Self::MAX_BED_TEMPERATURE
        {
            return bad(
                Field::BedTemperature,
                v,
                "must be at most 200 °C: heated beds reach 60–160 °C (0 for unheated)",
            );
        }
        for (field, value) in [
            (Field::InfillAngle, self.infill_angle),
            (Field::HatchAngle, self.hatch_angle),
            (Field::HatchRotation, self.hatch_rotation),
        ] {
            if let Some(v) = value
                && !v.is_finite()
            {
                return bad(field, v, "must be a finite angle in degrees");
            }
        }
        if let Some(v) = self.infill_overlap
            && !(0.0..=1.0).contains(&v)
        {
            return bad(
                Field::InfillOverlap,
                v,
                "must be a fraction of the line width from 0 to 1",
            );
        }
        if let Some(n) = self.support_interface_layers
            && n > 100
        {
            return Err(Error::InvalidCount {
                field: Field::SupportInterfaceLayers,
                value: u64::try_from(n).unwrap_or(u64::MAX),
                expected: "must be at most 100 layers".into(),
            });
        }
        for (field, value) in [
            (Field::SkirtLoops, self.skirt_loops),
            (Field::Perimeters, self.perimeters),
        ] {
            if let Some(n) = value
                && n > 100
            {
                return Err(Error::InvalidCount {
                    field,
                    value: u64::try_from(n).unwrap_or(u64::MAX),
                    expected: "must be at most 100 loops".into(),
                });
            }
        }
        if let Some(bed) = self.bed {
            if let Some(&v) = bed.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
                return bad(Field::BedSize, v, "must be two positive lengths in mm");
            }
            if let Some(&v) = bed.iter().find(|v| **v > Self::MAX_BED) {
                return bad(
                    Field::BedSize,
                    v,
                    "must be at most 10000 mm a side: no printer's bed is 10 m (is it in µm?)",
                );
            }
        }
        Ok(())
    }

    /// The FDM options these settings give, with the defaults filled in (`layer_max` in mm
    /// for the line-width check).
    fn fdm(&self, layer_max: Real) -> Result<FdmOptions, Error> {
        let o = self.fdm_options();
        if o.line_width < layer_max {
            return Err(Error::invalid(
                Field::LineWidth,
                o.line_width,
                "must be at least the thickest layer (a line is wider than it is high)",
            ));
        }
        Ok(o)
    }

    /// The FDM options these settings give, with the defaults filled in and no check
    /// against the layers: what a G-code of the plain contours is written with.
    #[must_use]
    pub fn fdm_options(&self) -> FdmOptions {
        let nozzle = self.nozzle.unwrap_or(Self::DEFAULT_NOZZLE);
        let line_width = self
            .line_width
            .unwrap_or(Self::DEFAULT_LINE_WIDTH_PER_NOZZLE * nozzle);
        FdmOptions {
            nozzle,
            line_width,
            perimeters: self.perimeters.unwrap_or(Self::DEFAULT_PERIMETERS),
            infill: self.infill.unwrap_or(Self::DEFAULT_INFILL),
            infill_angle: self.infill_angle.unwrap_or(Self::DEFAULT_INFILL_ANGLE),
            top_thickness: self.top_thickness.unwrap_or(Self::DEFAULT_TOP_THICKNESS),
            bottom_thickness: self
                .bottom_thickness
                .unwrap_or(Self::DEFAULT_BOTTOM_THICKNESS),
            filament: self.filament.unwrap_or(Self::DEFAULT_FILAMENT),
            temperature: self.temperature.unwrap_or(Self::DEFAULT_TEMPERATURE),
            bed_temperature: self
                .bed_temperature
                .unwrap_or(Self::DEFAULT_BED_TEMPERATURE),
            print_speed: self.print_speed.unwrap_or(Self::DEFAULT_PRINT_SPEED),
            first_layer_speed: self
                .first_layer_speed
                .unwrap_or(Self::DEFAULT_FIRST_LAYER_SPEED),
            travel_speed: self.travel_speed.unwrap_or(Self::DEFAULT_TRAVEL_SPEED),
            retract: self.retract.unwrap_or(Self::DEFAULT_RETRACT),
            retract_speed: self.retract_speed.unwrap_or(Self::DEFAULT_RETRACT_SPEED),
            retract_min_travel: Self::RETRACT_MIN_TRAVEL,
            bed: self.bed.unwrap_or(Self::DEFAULT_BED),
            quality: self.quality(),
            support: self.support(line_width),
        }
    }

    /// The support options these settings give for lines `line_width` mm wide, with the
    /// defaults filled in.
    #[must_use]
    pub fn support(&self, line_width: Real) -> SupportOptions {
        let d = SupportOptions::new(line_width);
        let mut s = d.with_mode(self.supports.unwrap_or(d.mode));
        s.angle = self.support_angle.unwrap_or(d.angle);
        s.spacing = self.support_spacing.unwrap_or(d.spacing);
        s.interface_layers = self.support_interface_layers.unwrap_or(d.interface_layers);
        s.z_gap = self.support_z_gap.unwrap_or(d.z_gap);
        s.xy_gap = self.support_xy_gap.unwrap_or(d.xy_gap);
        s.bridge_speed = self.bridge_speed.unwrap_or(d.bridge_speed);
        s
    }

    /// The print-quality options these settings give, with the defaults filled in.
    #[must_use]
    pub fn quality(&self) -> QualityOptions {
        let d = QualityOptions::default();
        d.with_resolution(self.resolution.unwrap_or(d.resolution))
            .with_seam(self.seam.unwrap_or(d.seam))
            .with_skirt(
                self.skirt_loops.unwrap_or(d.skirt_loops),
                self.skirt_distance.unwrap_or(d.skirt_distance),
            )
            .with_brim_width(self.brim_width.unwrap_or(d.brim_width))
            .with_acceleration(self.acceleration.unwrap_or(d.acceleration))
            .with_infill_overlap(self.infill_overlap.unwrap_or(d.infill_overlap))
    }

    /// The SLM options these settings give, with the defaults filled in.
    fn slm(&self) -> SlmOptions {
        SlmOptions {
            beam_offset: self.beam_offset.unwrap_or(Self::DEFAULT_BEAM_OFFSET),
            hatch_spacing: self.hatch_spacing.unwrap_or(Self::DEFAULT_HATCH_SPACING),
            hatch_angle: self.hatch_angle.unwrap_or(0.0),
            hatch_rotation: self.hatch_rotation.unwrap_or(Self::DEFAULT_HATCH_ROTATION),
            stripe_width: self.hatch_stripes,
        }
    }
}

impl Default for SliceSettings {
    fn default() -> Self {
        Self {
            axis: Vec3::Z,
            cusp: None,
            chord: None,
            layer_min: None,
            layer_max: None,
            uniform: None,
            containment: Containment::Mid,
            close_gaps: 0.0,
            hole_weight_ratio: ContourOptions::DEFAULT_HOLE_WEIGHT_RATIO,
            data_edge: None,
            restack: Restack::Runs,
            r_max: None,
            method: MethodSetting::Mls,
            process: ProcessKind::Contours,
            units: None,
            machine: MachineSettings::default(),
        }
    }
}

impl SliceSettings {
    /// The default cusp as a fraction of the part's height along the axis.
    pub const DEFAULT_CUSP_FRACTION: Real = 0.005;
    /// A default uniform thickness for interactive use, as a fraction of the height (the
    /// viewer's starting value; the command line always gives one).
    pub const DEFAULT_UNIFORM_FRACTION: Real = 0.02;

    /// With this build axis.
    #[must_use]
    pub const fn with_axis(mut self, axis: Vec3) -> Self {
        self.axis = axis;
        self
    }

    /// With this cusp bound.
    #[must_use]
    pub const fn with_cusp(mut self, cusp: Real) -> Self {
        self.cusp = Some(cusp);
        self
    }

    /// With this chord bound.
    #[must_use]
    pub const fn with_chord(mut self, chord: Real) -> Self {
        self.chord = Some(chord);
        self
    }

    /// With this containment.
    #[must_use]
    pub const fn with_containment(mut self, containment: Containment) -> Self {
        self.containment = containment;
        self
    }

    /// With uniform layers (or adaptive ones with `None`).
    #[must_use]
    pub const fn with_uniform(mut self, uniform: Option<Real>) -> Self {
        self.uniform = uniform;
        self
    }

    /// With this process (its default data edge, [`ProcessKind::default_data_edge`], holds
    /// unless [`data_edge`](Self::data_edge) is set).
    #[must_use]
    pub const fn with_process(mut self, process: ProcessKind) -> Self {
        self.process = process;
        self
    }

    /// Where open contours end, whatever the process: at the data's edge (`Some`), or
    /// only where the weight fades (`None`).
    #[must_use]
    pub const fn with_data_edge(mut self, edge: Option<DataEdge>) -> Self {
        self.data_edge = Some(edge);
        self
    }

    /// The data edge in force: the one set, else the process's default.
    #[must_use]
    pub const fn effective_data_edge(&self) -> Option<DataEdge> {
        match self.data_edge {
            Some(edge) => edge,
            // A shell ends at the data's edge: past it the surface is extrapolated.
            None if self.machine.shell.is_some() => Some(DataEdge::DEFAULT),
            None => self.process.default_data_edge(),
        }
    }

    /// With this size of one input unit in mm.
    #[must_use]
    pub const fn with_units(mut self, units: Option<Real>) -> Self {
        self.units = units;
        self
    }

    /// With these machine parameters.
    #[must_use]
    pub const fn with_machine(mut self, machine: MachineSettings) -> Self {
        self.machine = machine;
        self
    }

    /// Checks the values that were given, before the part is known (so a bad flag fails
    /// before a long read): positive lengths, fractions in range, a non-zero axis, ordered
    /// layer limits when both are given. [`SliceSettings::resolve`] checks everything
    /// again once the defaults are filled in.
    ///
    /// # Errors
    /// As [`SliceOptions::validate`].
    pub fn validate(&self) -> Result<(), Error> {
        unit_axis(self.axis)?;
        for (field, value) in [
            (Field::Cusp, self.cusp),
            (Field::Chord, self.chord),
            (Field::LayerMin, self.layer_min),
            (Field::LayerMax, self.layer_max),
            (Field::Uniform, self.uniform),
            (Field::RMax, self.r_max),
            (
                Field::Band,
                match self.method {
                    MethodSetting::Projection { band } => band,
                    MethodSetting::Mls => None,
                },
            ),
        ] {
            if let Some(value) = value {
                positive_length(field, value)?;
            }
        }
        if let (Some(layer_min), Some(layer_max)) = (self.layer_min, self.layer_max)
            && layer_min > layer_max
        {
            return Err(PlanError::ContradictoryLayerLimits {
                layer_min,
                layer_max,
            }
            .into());
        }
        if let Some(edge) = &self.effective_data_edge() {
            edge.validate()?;
        }
        check_contour_fractions(self.close_gaps, self.hole_weight_ratio)?;
        self.units_mm()?;
        self.machine.validate()
    }

    /// The size of one input unit in mm, checked (`None` is 1).
    fn units_mm(&self) -> Result<Real, Error> {
        let units = self.units.unwrap_or(1.0);
        if units.is_finite() && units > 0.0 {
            Ok(units)
        } else {
            Err(Error::InvalidValue {
                field: Field::Units,
                value: units,
                expected: "the size of one input unit in mm must be positive (1000 for metres, 25.4 for inches)".into(),
            })
        }
    }

    /// The pipeline options for `surface`: the part's height along the axis sets the
    /// defaults, then every value is checked ([`SliceOptions::validate`]).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the field for a value out of range (a zero
    /// axis among them), [`Error::FlatAlongAxis`] for a part without height along
    /// the axis, and the checks of [`SliceOptions::validate`].
    pub fn resolve(&self, surface: &MlsSurface) -> Result<SliceOptions, Error> {
        let axis = unit_axis(self.axis)?;
        let positions = surface.positions();
        let height = part_height(surface, axis);
        // A flat cloud is a valid surface, but one lying across the build axis has no
        // height to stack layers on (a flat part along the axis slices into open lines).
        let first = positions.first().copied().unwrap_or(Vec3::ZERO);
        let extent = positions
            .iter()
            .fold(0.0_f64, |m, p| m.max((*p - first).length()));
        if !(height > 1e-9 * extent) {
            return Err(Error::FlatAlongAxis { height, axis });
        }
        self.resolve_for(height, surface.spacing())
    }

    /// [`SliceSettings::resolve`] for a part of `height` along the axis and a point
    /// `spacing` (for the projection band), without a surface.
    ///
    /// # Errors
    /// As [`SliceSettings::resolve`].
    pub fn resolve_for(&self, height: Real, spacing: Real) -> Result<SliceOptions, Error> {
        let axis = unit_axis(self.axis)?;
        if !(height.is_finite() && height > 0.0) {
            return Err(Error::FlatAlongAxis { height, axis });
        }
        self.validate()?;
        let units = self.units_mm()?;
        let (cusp, layer_min, layer_max) = match self.process {
            ProcessKind::Contours => self.contour_defaults(height),
            ProcessKind::Fdm | ProcessKind::Slm => self.process_defaults(units)?,
        };
        let chord = self.chord.unwrap_or(0.5 * cusp);
        let (process, first_layer, z_step) = self.process_options(units, layer_min, layer_max)?;
        let layer_step = self.layer_step_mm().map(|mm| mm / units);
        let plan = PlanOptions::default()
            .with_cusp(cusp)
            .with_containment(self.containment)
            .with_layer_limits(layer_min, layer_max)
            .with_uniform(self.uniform);
        let mut contour = ContourOptions::new(chord)
            .with_close_gaps(self.close_gaps)
            .with_hole_weight_ratio(self.hole_weight_ratio)
            .with_data_edge(self.effective_data_edge());
        contour.r_max = self.r_max;
        let method = match self.method {
            MethodSetting::Mls => Method::Mls,
            MethodSetting::Projection { band } => Method::Projection {
                band: band.unwrap_or(2.0 * spacing),
            },
        };
        let opts = SliceOptions {
            axis,
            plan,
            contour,
            method,
            sample_cell: SliceOptions::DEFAULT_SAMPLE_CELL,
            process,
            units_mm: units,
            first_layer,
            z_step,
            layer_step,
            restack: self.restack,
            shell: self.machine.shell.map(|mm| mm / units),
            window: None,
        };
        opts.validate()?;
        Ok(opts)
    }

    /// The layer step in mm: as given (0: none), else the process's default (FDM
    /// [`MachineSettings::DEFAULT_LAYER_STEP`], none for SLM and contours); none with a
    /// motor step.
    #[must_use]
    pub fn layer_step_mm(&self) -> Option<Real> {
        if self.machine.z_step.is_some() {
            return None;
        }
        let step = match (self.machine.layer_step, self.process) {
            (Some(mm), _) => mm,
            (None, ProcessKind::Fdm) => MachineSettings::DEFAULT_LAYER_STEP,
            (None, _) => return None,
        };
        (step > 0.0).then_some(step)
    }

    /// Cusp and layer limits (input units) without a process: relative to the part.
    fn contour_defaults(&self, height: Real) -> (Real, Real, Real) {
        let cusp = self.cusp.unwrap_or(Self::DEFAULT_CUSP_FRACTION * height);
        let mut layer_min = self.layer_min.unwrap_or(0.25 * cusp);
        let mut layer_max = self
            .layer_max
            .unwrap_or((25.0 * cusp).min(height / 8.0).max(layer_min));
        // Uniform layers: the default limits widen to take the thickness asked for.
        if let Some(t) = self.uniform {
            if self.layer_min.is_none() {
                layer_min = layer_min.min(t);
            }
            if self.layer_max.is_none() {
                layer_max = layer_max.max(t);
            }
        }
        (cusp, layer_min, layer_max)
    }

    /// What the process can build, and in what words an error says so.
    fn limits(&self) -> (ProcessLimits, String) {
        match self.process {
            ProcessKind::Fdm => {
                let nozzle = self
                    .machine
                    .nozzle
                    .unwrap_or(MachineSettings::DEFAULT_NOZZLE);
                (
                    ProcessLimits::fdm(nozzle),
                    format!("with a {nozzle} mm nozzle "),
                )
            }
            ProcessKind::Slm | ProcessKind::Contours => (ProcessLimits::slm(), String::new()),
        }
    }

    /// Cusp and layer limits (input units) of a process: the machine's range in mm,
    /// every layer option given checked against it.
    fn process_defaults(&self, units: Real) -> Result<(Real, Real, Real), Error> {
        let (limits, machine) = self.limits();
        let check = |field: Field, value: Option<Real>| -> Result<(), Error> {
            match value {
                Some(value) if !limits.admits(value * units) => Err(Error::OutsideProcessLimits {
                    field,
                    value,
                    value_mm: value * units,
                    units,
                    process: self.process,
                    machine: machine.clone(),
                    min_mm: limits.layer_min,
                    max_mm: limits.layer_max,
                }),
                _ => Ok(()),
            }
        };
        check(Field::LayerMin, self.layer_min)?;
        check(Field::LayerMax, self.layer_max)?;
        check(Field::Uniform, self.uniform)?;
        check(
            Field::FirstLayerHeight,
            self.machine.first_layer_height.map(|mm| mm / units),
        )?;
        let layer_min = self.layer_min.unwrap_or(limits.layer_min / units);
        let layer_max = self.layer_max.unwrap_or(limits.layer_max / units);
        let per_max = match self.process {
            ProcessKind::Slm => MachineSettings::SLM_CUSP_PER_LAYER_MAX,
            _ => MachineSettings::FDM_CUSP_PER_LAYER_MAX,
        };
        let cusp = self.cusp.unwrap_or(per_max * layer_max);
        Ok((cusp, layer_min, layer_max))
    }

    /// The process stage's options, the first layer's height and the motor step (both in
    /// input units) for layer limits `layer_min`, `layer_max` (input units).
    fn process_options(
        &self,
        units: Real,
        layer_min: Real,
        layer_max: Real,
    ) -> Result<(ProcessOptions, Option<Real>, Option<Real>), Error> {
        let m = &self.machine;
        let (min_mm, max_mm) = (layer_min * units, layer_max * units);
        let process = match self.process {
            ProcessKind::Contours => return Ok((ProcessOptions::Contours, None, None)),
            ProcessKind::Fdm => ProcessOptions::Fdm(m.fdm(max_mm)?),
            ProcessKind::Slm => ProcessOptions::Slm(m.slm()),
        };
        let first_layer_mm = match (self.process, m.first_layer_height) {
            (_, Some(mm)) => Some(mm),
            (ProcessKind::Fdm, None) => Some(
                (MachineSettings::DEFAULT_FIRST_LAYER_PER_NOZZLE
                    * m.nozzle.unwrap_or(MachineSettings::DEFAULT_NOZZLE))
                .clamp(min_mm, max_mm),
            ),
            _ => None,
        };
        if let Some(step) = m.z_step {
            // A step far finer than any motor's is refused before the rounding counts it.
            let steps = max_mm / step;
            if !(steps <= MachineSettings::MAX_STEPS_PER_LAYER) {
                return Err(Error::invalid_owned(
                    Field::ZStep,
                    step,
                    format!(
                        "makes {steps:.3e} motor steps per layer of {max_mm} mm; a step this fine is no motor's (at least {:.3e} mm here)",
                        max_mm / MachineSettings::MAX_STEPS_PER_LAYER
                    ),
                ));
            }
            let tol = 1e-9;
            if (min_mm / step - tol).ceil() > (max_mm / step + tol).floor() {
                return Err(Error::NoWholeSteps {
                    step_mm: step,
                    min_mm,
                    max_mm,
                });
            }
        }
        Ok((
            process,
            first_layer_mm.map(|mm| mm / units),
            m.z_step.map(|mm| mm / units),
        ))
    }
}

/// A unit size that makes a part of `size` (input units, its largest extent) a plausible
/// size, when 1 unit = 1 mm would make it under 2 mm or over 2 m: what
/// [`suggest_units`] answers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitsSuggestion {
    /// The part's size at 1 unit = 1 mm, mm.
    pub size_mm: Real,
    /// The suggested mm per unit (1000, 25.4, 10 or 0.001).
    pub units: Real,
    /// What that unit is: `metres`, `inches`, `centimetres`, `micrometres`.
    pub name: &'static str,
}

/// The smallest and largest part (mm) taken at face value without a unit.
pub const PLAUSIBLE_PART_MM: (Real, Real) = (2.0, 2000.0);

/// When no unit was given and a part of `size` input units (its largest extent) would be
/// under 2 mm or over 2 m at 1 unit = 1 mm: the unit that makes it closest to a hand-sized
/// 100 mm. `None` when the size is plausible in mm.
#[must_use]
pub fn suggest_units(size: Real) -> Option<UnitsSuggestion> {
    let (lo, hi) = PLAUSIBLE_PART_MM;
    if !(size.is_finite() && size > 0.0) || (lo..=hi).contains(&size) {
        return None;
    }
    [
        (1000.0, "metres"),
        (25.4, "inches"),
        (10.0, "centimetres"),
        (0.001, "micrometres"),
    ]
    .into_iter()
    .filter(|(u, _)| (lo..=hi).contains(&(size * u)))
    .min_by(|a, b| {
        let d = |u: Real| (size * u / 100.0).ln().abs();
        d(a.0).total_cmp(&d(b.0))
    })
    .map(|(units, name)| UnitsSuggestion {
        size_mm: size,
        units,
        name,
    })
}

/// The part's height along a unit `axis`: the extent of the surface's points along it.
#[must_use]
pub fn part_height(surface: &MlsSurface, axis: Vec3) -> Real {
    let (lo, hi) = surface
        .positions()
        .iter()
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.dot(axis)), hi.max(p.dot(axis)))
        });
    hi - lo
}

/// `axis` scaled to unit length: divided by its largest component first, then by its
/// length, so that neither a huge axis (`1e300,1e300,0`, whose length overflows) nor a
/// tiny one (`1e-300,0,0`, whose square underflows) loses its direction.
///
/// # Errors
/// [`Error::InvalidValue`] for [`Field::Axis`] when a component is not finite or all are
/// zero.
pub fn unit_axis(axis: Vec3) -> Result<Vec3, Error> {
    let largest = axis.abs().max_element();
    if axis.is_finite() && largest > 0.0 {
        let scaled = axis / largest;
        Ok(scaled / scaled.length())
    } else {
        Err(Error::InvalidValue {
            field: Field::Axis,
            value: axis.length(),
            expected: "the build axis has zero length; give a direction such as 0,0,1".into(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_follow_the_height() {
        let o = SliceSettings::default().resolve_for(10.0, 0.1).unwrap();
        assert!((o.plan.cusp - 0.05).abs() < 1e-12);
        assert!((o.contour.chord - 0.025).abs() < 1e-12);
        assert!((o.plan.layer_min - 0.0125).abs() < 1e-12);
        assert!((o.plan.layer_max - 1.25).abs() < 1e-12);
        assert_eq!(o.plan.uniform, None);
        assert_eq!(o.axis, Vec3::Z);
        assert_eq!(o.method, Method::Mls);
        // A short part: layer_max is an eighth of the height.
        let o = SliceSettings::default()
            .with_cusp(0.1)
            .resolve_for(1.0, 0.1)
            .unwrap();
        assert!((o.plan.layer_max - 0.125).abs() < 1e-12);
    }

    #[test]
    fn given_values_win_and_uniform_widens_the_default_limits() {
        let s = SliceSettings {
            layer_min: Some(0.02),
            ..SliceSettings::default().with_cusp(0.2).with_chord(0.01)
        };
        let o = s.resolve_for(10.0, 0.1).unwrap();
        assert_eq!(
            (o.plan.cusp, o.contour.chord, o.plan.layer_min),
            (0.2, 0.01, 0.02)
        );
        let o = SliceSettings::default()
            .with_uniform(Some(3.0))
            .resolve_for(10.0, 0.1)
            .unwrap();
        assert_eq!(o.plan.uniform, Some(3.0));
        assert!(o.plan.layer_max >= 3.0 && o.plan.layer_min <= 3.0);
        let o = SliceSettings {
            method: MethodSetting::Projection { band: None },
            ..SliceSettings::default()
        }
        .resolve_for(10.0, 0.1)
        .unwrap();
        assert_eq!(o.method, Method::Projection { band: 0.2 });
    }

    #[test]
    fn bad_values_name_their_field() {
        let field = |s: SliceSettings| s.resolve_for(1.0, 0.1).unwrap_err().field();
        assert_eq!(
            field(SliceSettings::default().with_cusp(-1.0)),
            Some(Field::Cusp)
        );
        assert_eq!(
            field(SliceSettings::default().with_chord(f64::NAN)),
            Some(Field::Chord)
        );
        assert_eq!(
            field(SliceSettings::default().with_axis(Vec3::ZERO)),
            Some(Field::Axis)
        );
        assert_eq!(
            field(SliceSettings {
                close_gaps: -1.0,
                ..SliceSettings::default()
            }),
            Some(Field::CloseGaps)
        );
        assert_eq!(
            field(SliceSettings {
                hole_weight_ratio: 1.0,
                ..SliceSettings::default()
            }),
            Some(Field::HoleWeightRatio)
        );
        let e = SliceSettings {
            layer_min: Some(0.5),
            layer_max: Some(0.1),
            ..SliceSettings::default()
        }
        .resolve_for(1.0, 0.1)
        .unwrap_err();
        assert!(
            matches!(
                e,
                Error::Plan(crate::PlanError::ContradictoryLayerLimits { .. })
            ),
            "{e}"
        );
        assert!(matches!(
            SliceSettings::default().resolve_for(0.0, 0.1),
            Err(Error::FlatAlongAxis { .. })
        ));
    }

    #[test]
    fn processes_set_their_limits_in_mm_through_the_units() {
        // FDM, input in metres: layers from 0.05 to 0.3 mm = 5e-5 to 3e-4 m, cusp a third.
        let o = SliceSettings::default()
            .with_process(ProcessKind::Fdm)
            .with_units(Some(1000.0))
            .resolve_for(0.15, 0.001)
            .unwrap();
        assert!((o.plan.layer_min - 5e-5).abs() < 1e-15);
        assert!((o.plan.layer_max - 3e-4).abs() < 1e-15);
        assert!((o.plan.cusp - 1e-4).abs() < 1e-15);
        assert!((o.first_layer.unwrap() - 2e-4).abs() < 1e-15);
        let ProcessOptions::Fdm(f) = o.process else {
            panic!("not fdm")
        };
        assert!((f.line_width - 0.45).abs() < 1e-12);
        assert_eq!(f.perimeters, 2);
        // SLM: 0.02 to 0.06 mm.
        let o = SliceSettings::default()
            .with_process(ProcessKind::Slm)
            .resolve_for(10.0, 0.1)
            .unwrap();
        assert_eq!((o.plan.layer_min, o.plan.layer_max), (0.02, 0.06));
        assert!(matches!(o.process, ProcessOptions::Slm(_)));
        assert_eq!(o.first_layer, None);
        // Contours: unchanged by any machine setting.
        let machine = MachineSettings {
            nozzle: Some(0.8),
            ..MachineSettings::default()
        };
        let plain = SliceSettings::default().resolve_for(10.0, 0.1).unwrap();
        let with = SliceSettings::default()
            .with_machine(machine)
            .with_units(Some(25.4))
            .resolve_for(10.0, 0.1)
            .unwrap();
        assert_eq!(plain.plan, with.plan);
        assert_eq!(with.process, ProcessOptions::Contours);
    }

    #[test]
    fn machine_processes_close_sections_across_small_holes_by_default() {
        assert!(SliceSettings::default().effective_data_edge().is_some());
        let fdm = SliceSettings::default().with_process(ProcessKind::Fdm);
        assert_eq!(fdm.effective_data_edge(), None);
        assert_eq!(
            SliceSettings::default()
                .with_process(ProcessKind::Slm)
                .effective_data_edge(),
            None
        );
        assert!(
            fdm.with_process(ProcessKind::Contours)
                .effective_data_edge()
                .is_some()
        );
        // Setting the field directly, not through `with_process`, gets the same default.
        let direct = SliceSettings {
            process: ProcessKind::Fdm,
            ..SliceSettings::default()
        };
        assert_eq!(direct.effective_data_edge(), None);
        assert!(
            direct
                .with_data_edge(Some(DataEdge::DEFAULT))
                .effective_data_edge()
                .is_some()
        );
    }

    #[test]
    fn a_shell_ends_at_the_data_edge_in_input_units() {
        let mut fdm = SliceSettings::default()
            .with_process(ProcessKind::Fdm)
            .with_units(Some(1000.0));
        fdm.machine.shell = Some(2.0);
        assert_eq!(fdm.effective_data_edge(), Some(DataEdge::DEFAULT));
        let opts = fdm.resolve_for(0.15, 1e-3).unwrap();
        assert_eq!(opts.shell, Some(0.002));
        assert!(opts.contour.data_edge.is_some());
        // Asked off, it stays off.
        assert_eq!(fdm.with_data_edge(None).effective_data_edge(), None);
        fdm.machine.shell = Some(-1.0);
        let e = fdm.resolve_for(0.15, 1e-3).unwrap_err();
        assert_eq!(e.field(), Some(Field::Shell), "{e}");
    }

    #[test]
    fn values_the_process_cannot_build_are_refused() {
        let fdm = SliceSettings::default().with_process(ProcessKind::Fdm);
        let e = SliceSettings {
            layer_max: Some(3.0),
            ..fdm
        }
        .resolve_for(10.0, 0.1)
        .unwrap_err();
        assert!(
            matches!(
                e,
                Error::OutsideProcessLimits {
                    field: Field::LayerMax,
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("0.4 mm nozzle"), "{e}");
        let mut machine = MachineSettings {
            infill: Some(1.5),
            ..MachineSettings::default()
        };
        assert_eq!(
            fdm.with_machine(machine)
                .resolve_for(10.0, 0.1)
                .unwrap_err()
                .field(),
            Some(Field::Infill)
        );
        machine.infill = None;
        machine.temperature = Some(451.0);
        assert_eq!(
            fdm.with_machine(machine).validate().unwrap_err().field(),
            Some(Field::Temperature)
        );
        machine.temperature = None;
        machine.z_step = Some(0.2);
        let e = SliceSettings {
            layer_max: Some(0.15),
            ..fdm.with_machine(machine)
        }
        .resolve_for(10.0, 0.1)
        .unwrap_err();
        assert_eq!(e.field(), Some(Field::ZStep), "{e}");
        assert_eq!(
            fdm.with_units(Some(-1.0)).validate().unwrap_err().field(),
            Some(Field::Units)
        );
    }

    #[test]
    fn values_a_machine_cannot_run_are_refused_before_any_work() {
        let fdm = SliceSettings::default().with_process(ProcessKind::Fdm);
        // A motor step of 1e-300 mm would make 3e299 steps per layer to round to.
        let machine = MachineSettings {
            z_step: Some(1e-300),
            ..MachineSettings::default()
        };
        let e = fdm
            .with_machine(machine)
            .resolve_for(10.0, 0.1)
            .unwrap_err();
        assert_eq!(e.field(), Some(Field::ZStep), "{e}");
        assert!(e.to_string().contains("motor steps per layer"), "{e}");
        // A feed rate of 1e-300 mm/s prints as F0: a printer stalls.
        for machine in [
            MachineSettings {
                print_speed: Some(1e-300),
                ..MachineSettings::default()
            },
            MachineSettings {
                travel_speed: Some(1e9),
                ..MachineSettings::default()
            },
        ] {
            let e = fdm.with_machine(machine).validate().unwrap_err();
            assert!(
                matches!(e.field(), Some(Field::PrintSpeed | Field::TravelSpeed)),
                "{e}"
            );
        }
        let machine = MachineSettings {
            retract: Some(500.0),
            ..MachineSettings::default()
        };
        assert_eq!(
            fdm.with_machine(machine).validate().unwrap_err().field(),
            Some(Field::Retract)
        );
        // A usual step is fine.
        let machine = MachineSettings {
            z_step: Some(0.0025),
            ..MachineSettings::default()
        };
        assert!(fdm.with_machine(machine).resolve_for(10.0, 0.1).is_ok());
    }

    #[test]
    fn huge_and_tiny_axes_keep_their_direction() {
        let d = unit_axis(Vec3::new(1e300, 1e300, 0.0)).unwrap();
        assert!(
            (d - Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-15,
            "{d}"
        );
        assert_eq!(unit_axis(Vec3::new(0.0, -1e-300, 0.0)).unwrap(), -Vec3::Y);
        assert_eq!(unit_axis(Vec3::new(5e-324, 0.0, 0.0)).unwrap(), Vec3::X);
        assert!(unit_axis(Vec3::ZERO).is_err());
        assert!(unit_axis(Vec3::new(f64::INFINITY, 0.0, 0.0)).is_err());
    }

    #[test]
    fn units_are_suggested_for_implausible_sizes() {
        let s = suggest_units(0.155).unwrap();
        assert_eq!((s.units, s.name), (1000.0, "metres"));
        assert!(suggest_units(50.0).is_none());
        assert_eq!(suggest_units(150_000.0).unwrap().name, "micrometres");
        assert_eq!(suggest_units(1.0).unwrap().units, 25.4);
    }
}
