//! [`Process`]: what the layers are made into, with the machine's settings, builder-style.

use mls_core::Real;

use crate::output::GcodeTemplate;
use crate::process::ProcessKind;
use crate::settings::MachineSettings;

/// What a [`crate::Job`]'s layers are made into, and the machine's settings for it, in
/// mm, °C, mm/s and degrees (machine lengths are always mm, whatever the input's unit;
/// [`crate::Job::units_mm`] converts). A setting left alone takes the process's default
/// (the constants of [`MachineSettings`]); every value is checked when the job runs.
///
/// ```
/// use mls_slicer::{Process, ProcessKind};
/// let fdm = Process::fdm().nozzle(0.6).infill(0.3).perimeters(3);
/// assert_eq!(fdm.kind(), ProcessKind::Fdm);
/// assert_eq!(fdm.machine().nozzle, Some(0.6));
/// assert_eq!(Process::default().kind(), ProcessKind::Contours);
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
#[must_use]
pub struct Process {
    kind: ProcessKind,
    machine: MachineSettings,
    start_gcode: Option<GcodeTemplate>,
    end_gcode: Option<GcodeTemplate>,
}

/// One builder method per machine setting: `name(value)` sets `machine.field`.
macro_rules! machine_setters {
    ($($(#[$doc:meta])* $name:ident: $ty:ty;)*) => {
        $(
            $(#[$doc])*
            pub fn $name(mut self, value: $ty) -> Self {
                self.machine.$name = Some(value);
                self
            }
        )*
    };
}

impl Process {
    /// The contours only, as sliced (no process stage). G-code of them is the contours
    /// as single perimeters (FDM settings still apply to the G-code: nozzle, speeds, …).
    pub fn contours() -> Self {
        Self::of(ProcessKind::Contours)
    }

    /// Fused deposition (FDM/FFF): perimeters, skins and infill, Marlin G-code.
    pub fn fdm() -> Self {
        Self::of(ProcessKind::Fdm)
    }

    /// Powder bed fusion (SLM/SLS): beam-compensated contours and hatches, CLI files.
    pub fn slm() -> Self {
        Self::of(ProcessKind::Slm)
    }

    /// The process of this kind, every setting its default.
    pub fn of(kind: ProcessKind) -> Self {
        Self {
            kind,
            ..Self::default()
        }
    }

    /// Which process.
    #[must_use]
    pub const fn kind(&self) -> ProcessKind {
        self.kind
    }

    /// The machine settings chosen (`None`: the default).
    #[must_use]
    pub const fn machine(&self) -> &MachineSettings {
        &self.machine
    }

    /// With these machine settings, all at once.
    pub fn with_machine(mut self, machine: MachineSettings) -> Self {
        self.machine = machine;
        self
    }

    /// The start G-code template ([`GcodeTemplate`]; `None`: the built-in one).
    #[must_use]
    pub const fn start_gcode_template(&self) -> Option<&GcodeTemplate> {
        self.start_gcode.as_ref()
    }

    /// The end G-code template (`None`: the built-in one).
    #[must_use]
    pub const fn end_gcode_template(&self) -> Option<&GcodeTemplate> {
        self.end_gcode.as_ref()
    }

    /// FDM: the G-code run before the first layer, with `{placeholder}`s
    /// ([`crate::PLACEHOLDERS`]).
    pub fn start_gcode(mut self, template: GcodeTemplate) -> Self {
        self.start_gcode = Some(template);
        self
    }

    /// FDM: the G-code run after the last layer.
    pub fn end_gcode(mut self, template: GcodeTemplate) -> Self {
        self.end_gcode = Some(template);
        self
    }

    /// FDM: the bed's size (x, y) in mm; the part is centred on it. Default 220 × 220.
    ///
    /// ```
    /// let p = mls_slicer::Process::fdm().bed_size(300.0, 300.0).temperature(240.0);
    /// assert_eq!(p.machine().bed, Some([300.0, 300.0]));
    /// assert_eq!(p.machine().temperature, Some(240.0));
    /// ```
    pub fn bed_size(mut self, x_mm: Real, y_mm: Real) -> Self {
        self.machine.bed = Some([x_mm, y_mm]);
        self
    }

    machine_setters! {
        /// FDM: nozzle diameter, mm. Default 0.4; it sets the layer range (0.05 mm to
        /// 0.75 × nozzle) and the default line width and first layer.
        nozzle: Real;
        /// FDM: extrusion width, mm. Default 1.125 × nozzle.
        line_width: Real;
        /// FDM: perimeter loops. Default 2.
        perimeters: usize;
        /// FDM: sparse infill density from 0 (hollow) to 1 (solid). Default 0.2.
        infill: Real;
        /// FDM: infill angle of even layers, degrees (odd layers turn by 90°). Default 45.
        infill_angle: Real;
        /// FDM: solid skin under top surfaces, mm. Default 0.8.
        top_thickness: Real;
        /// FDM: solid skin over bottom surfaces, mm. Default 0.6.
        bottom_thickness: Real;
        /// The first layer's height, mm. Default: FDM half the nozzle; SLM the plan's.
        first_layer_height: Real;
        /// Layer heights rounded to whole motor steps of this size, mm. Default: none.
        z_step: Real;
        /// Adjacent layers differ by at most this much, mm, by thinning layers (0: not
        /// smoothed). Default: FDM 0.05; SLM and contours not smoothed.
        layer_step: Real;
        /// A one-sided scan built as a shell this thick, mm: the band within ±shell/2 of
        /// the surface, ended at the data's edge. Default: none.
        shell: Real;
        /// FDM: filament diameter, mm. Default 1.75.
        filament: Real;
        /// FDM: nozzle temperature, °C. Default 210.
        temperature: Real;
        /// FDM: bed temperature, °C (0: unheated). Default 60.
        bed_temperature: Real;
        /// FDM: printing speed, mm/s. Default 40.
        print_speed: Real;
        /// FDM: first-layer printing speed, mm/s. Default 20.
        first_layer_speed: Real;
        /// FDM: travel speed, mm/s. Default 150.
        travel_speed: Real;
        /// FDM: retraction length, mm (0: none). Default 0.8.
        retract: Real;
        /// FDM: retraction speed, mm/s. Default 35.
        retract_speed: Real;
        /// SLM: beam offset, mm (contours moved in by it). Default 0.05.
        beam_offset: Real;
        /// SLM: hatch spacing, mm. Default 0.1.
        hatch_spacing: Real;
        /// SLM: hatch angle of the first layer, degrees. Default 0.
        hatch_angle: Real;
        /// SLM: hatch rotation from layer to layer, degrees. Default 67.
        hatch_rotation: Real;
        /// SLM: hatch lines cut into stripes of this width, mm. Default: whole lines.
        hatch_stripes: Real;
        /// FDM: paths simplified within this distance, mm (0: not). Default 0.0125.
        resolution: Real;
        /// FDM: where the outer loops start. Default [`crate::Seam::Aligned`].
        seam: crate::Seam;
        /// FDM: skirt loops around the first layer (0: none). Default 1.
        skirt_loops: usize;
        /// FDM: the skirt's distance from the part, mm. Default 3.
        skirt_distance: Real;
        /// FDM: brim width around the first layer, mm (0: none). Default 0.
        brim_width: Real;
        /// FDM: acceleration of the print-time estimate, mm/s². Default 1000.
        acceleration: Real;
        /// FDM: sparse infill reaches this fraction of the line width into the inner
        /// wall. Default 0.15.
        infill_overlap: Real;
        /// FDM: where supports stand (`none` also prints no bridges). Default
        /// [`crate::SupportMode::None`].
        supports: crate::SupportMode;
        /// FDM: overhang angle from vertical, degrees. Default 50.
        support_angle: Real;
        /// FDM: distance between sparse support lines, mm. Default 2.
        support_spacing: Real;
        /// FDM: dense interface layers at the top of the supports. Default 2.
        support_interface_layers: usize;
        /// FDM: empty gap between the support and the part above it, mm. Default 0.2.
        support_z_gap: Real;
        /// FDM: gap between the support and the part beside it, mm. Default 0.6 × the
        /// line width.
        support_xy_gap: Real;
        /// FDM: speed of bridge lines, mm/s. Default 25.
        bridge_speed: Real;
    }
}

impl From<ProcessKind> for Process {
    fn from(kind: ProcessKind) -> Self {
        Self::of(kind)
    }
}
