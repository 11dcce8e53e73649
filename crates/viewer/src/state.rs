//! The persistent settings: slicing parameters and display options. Plain data, no egui.

use mls_core::MlsSurface;
use mls_core::{Real, Vec3};
use mls_slicer::{Containment, Error, ProcessKind, SliceOptions, SliceSettings, SupportMode};
use serde::{Deserialize, Serialize};

/// The build axis, one of the coordinate axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Axis {
    /// +x.
    X,
    /// +y.
    Y,
    /// +z.
    #[default]
    Z,
}

impl Axis {
    /// All axes, for a selector.
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

    /// The unit vector.
    #[must_use]
    pub fn vector(self) -> Vec3 {
        match self {
            Axis::X => Vec3::X,
            Axis::Y => Vec3::Y,
            Axis::Z => Vec3::Z,
        }
    }

    /// `x`, `y` or `z`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
        }
    }
}

/// Adaptive layers (cusp-bounded) or one fixed thickness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum LayerMode {
    /// Thickness from the cusp bound, per layer.
    #[default]
    Adaptive,
    /// One thickness for every layer.
    Uniform,
}

/// The slicing parameters of the side panel; `None` means "automatic", as the CLI's
/// defaults (the same rules as `mlsslice slice`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SliceParams {
    /// Cusp height δ. Default: `None` = 0.5% of the part's height.
    pub cusp: Option<Real>,
    /// Chord error δs. Default: `None` = δ/2.
    pub chord: Option<Real>,
    /// Gaussian scale h. Default: `None` = 2.5 × point spacing.
    pub h: Option<Real>,
    /// Build axis. Default: z.
    pub axis: Axis,
    /// Containment. Default: mid.
    pub containment: Containment,
    /// Adaptive or uniform. Default: adaptive.
    pub mode: LayerMode,
    /// Thickness of uniform layers. Default: `None` = 2% of the height.
    pub uniform: Option<Real>,
    /// What the layers are made into; with a process, the layer view shows the toolpaths
    /// of the layer. Default: contours (none).
    pub process: ProcessKind,
    /// Size of one input unit in mm, for a process. Default: `None` = 1.
    pub units: Option<Real>,
    /// FDM: where supports stand, as `--supports`. Default: none.
    pub supports: SupportMode,
}

impl Default for SliceParams {
    fn default() -> Self {
        Self {
            cusp: None,
            chord: None,
            h: None,
            axis: Axis::Z,
            containment: Containment::Mid,
            mode: LayerMode::Adaptive,
            uniform: None,
            process: ProcessKind::Contours,
            units: None,
            supports: SupportMode::None,
        }
    }
}

impl SliceParams {
    /// The library's settings for these parameters (`None` stays automatic: the same
    /// defaults as `mlsslice slice`, [`SliceSettings`]); a uniform thickness left automatic
    /// is [`SliceSettings::DEFAULT_UNIFORM_FRACTION`] of `height`.
    #[must_use]
    pub fn settings(&self, height: Real) -> SliceSettings {
        let mut s = SliceSettings::default()
            .with_axis(self.axis.vector())
            .with_containment(self.containment);
        s.cusp = self.cusp;
        s.chord = self.chord;
        s.process = self.process;
        s.units = self.units;
        if self.supports.is_on() {
            s.machine.supports = Some(self.supports);
        }
        if self.mode == LayerMode::Uniform {
            s.uniform = Some(
                self.uniform
                    .unwrap_or(SliceSettings::DEFAULT_UNIFORM_FRACTION * height),
            );
        }
        s
    }

    /// The pipeline options for `surface`, with the CLI's defaults for whatever is
    /// automatic.
    ///
    /// # Errors
    /// [`Error`] for a value out of range (naming its field) or a part that is flat
    /// along the axis.
    pub fn slice_options(&self, surface: &MlsSurface) -> Result<SliceOptions, Error> {
        let height = mls_slicer::part_height(surface, self.axis.vector());
        self.settings(height).resolve(surface)
    }
}

/// How the points of the 3D view are coloured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ColorMode {
    /// By height along the build axis.
    #[default]
    Height,
    /// By the vertical curvature of the nearest planning sample (grey until sliced).
    Curvature,
}

/// Display options of the views.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ViewOptions {
    /// Point colouring. Default: height.
    pub color: ColorMode,
    /// Draw the input points. Default: true.
    pub points: bool,
    /// Draw the normals. Default: false.
    pub normals: bool,
    /// Draw the slicing planes. Default: false.
    pub planes: bool,
    /// Draw the contours. Default: true.
    pub contours: bool,
    /// Draw the overhangs of the last FDM slice (the areas that reach past the layer below
    /// by more than the support angle), outlined at their layer's height. Default: false.
    pub overhangs: bool,
    /// Point size in pixels. Default: 2.
    pub point_size: f32,
    /// In the layer view, input points within this distance of the plane are shown, in
    /// units of the layer thickness. Default: 1.5.
    pub near_band: f32,
}

impl Default for ViewOptions {
    fn default() -> Self {
        Self {
            color: ColorMode::Height,
            points: true,
            normals: false,
            planes: false,
            contours: true,
            overhangs: false,
            point_size: 2.0,
            near_band: 1.5,
        }
    }
}

/// Everything the user sets that outlives a document: parameters, display options, the
/// selected layer. Serialisable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default)]
pub struct ViewerState {
    /// Slicing parameters.
    pub params: SliceParams,
    /// Display options.
    pub view: ViewOptions,
    /// The layer shown in the layer view (clamped to the result's layers).
    pub layer: usize,
    /// Slice as soon as a cloud is loaded. Default: false (set by the binary: true).
    pub auto_slice: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_follow_the_cli() {
        let o = SliceParams::default()
            .settings(10.0)
            .resolve_for(10.0, 0.1)
            .unwrap();
        assert!((o.plan.cusp - 0.05).abs() < 1e-12);
        assert!((o.contour.chord - 0.025).abs() < 1e-12);
        assert!((o.plan.layer_min - 0.0125).abs() < 1e-12);
        assert!((o.plan.layer_max - 1.25).abs() < 1e-12);
        assert_eq!(o.plan.uniform, None);
        assert_eq!(o.axis, Vec3::Z);
    }

    #[test]
    fn uniform_mode_sets_the_thickness() {
        let p = SliceParams {
            mode: LayerMode::Uniform,
            uniform: Some(0.3),
            axis: Axis::Y,
            ..SliceParams::default()
        };
        let o = p.settings(10.0).resolve_for(10.0, 0.1).unwrap();
        assert_eq!(o.plan.uniform, Some(0.3));
        assert_eq!(o.axis, Vec3::Y);
        // Automatic: 2% of the height.
        let p = SliceParams {
            mode: LayerMode::Uniform,
            ..SliceParams::default()
        };
        assert_eq!(p.settings(10.0).uniform, Some(0.2));
    }

    #[test]
    fn bad_values_are_refused() {
        let p = SliceParams {
            cusp: Some(-1.0),
            ..SliceParams::default()
        };
        let e = p.settings(1.0).resolve_for(1.0, 0.1).unwrap_err();
        assert_eq!(e.field(), Some(mls_slicer::Field::Cusp), "{e}");
        assert!(matches!(
            SliceParams::default().settings(0.0).resolve_for(0.0, 0.1),
            Err(Error::FlatAlongAxis { .. })
        ));
    }

    #[test]
    fn state_round_trips_through_json() {
        let mut s = ViewerState::default();
        s.params.cusp = Some(0.1);
        s.view.normals = true;
        s.layer = 4;
        let text = serde_json::to_string(&s).unwrap();
        let back: ViewerState = serde_json::from_str(&text).unwrap();
        assert_eq!(back, s);
        // Missing fields take their defaults.
        let partial: ViewerState = serde_json::from_str(r#"{"layer":2}"#).unwrap();
        assert_eq!(partial.layer, 2);
        assert_eq!(partial.params, SliceParams::default());
    }
}
