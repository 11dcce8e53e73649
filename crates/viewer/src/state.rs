//! The persistent settings: slicing parameters and display options. Plain data, no egui.

use mls_core::{Real, Vec3};
use serde::{Deserialize, Serialize};
use slicer_cli::{Containment, PlanOptions, SliceOptions};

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
        }
    }
}

/// Why parameters cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ParamsError {
    /// A length is zero, negative or not a number. Fix: give a positive length in input
    /// units, or leave it automatic.
    #[error("{name} = {value}: must be a positive length in input units (or automatic)")]
    NotPositive {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: Real,
    },
    /// The part has no height along the axis. Fix: choose another axis.
    #[error("the part is flat along the build axis (height {height:e}); choose another axis")]
    Flat {
        /// The height along the axis.
        height: Real,
    },
}

impl SliceParams {
    /// The pipeline options for a part of `height` along the axis, with the CLI's defaults
    /// for whatever is automatic.
    ///
    /// # Errors
    /// [`ParamsError`] for a non-positive length or a flat part.
    pub fn slice_options(&self, height: Real) -> Result<SliceOptions, ParamsError> {
        if !(height.is_finite() && height > 0.0) {
            return Err(ParamsError::Flat { height });
        }
        let check = |name: &'static str, v: Option<Real>| match v {
            Some(value) if !(value.is_finite() && value > 0.0) => {
                Err(ParamsError::NotPositive { name, value })
            }
            other => Ok(other),
        };
        let cusp = check("cusp", self.cusp)?.unwrap_or(0.005 * height);
        let chord = check("chord", self.chord)?.unwrap_or(0.5 * cusp);
        check("h", self.h)?;
        let layer_min = 0.25 * cusp;
        let layer_max = (25.0 * cusp).min(height / 8.0).max(layer_min);
        let mut plan = PlanOptions::default()
            .with_cusp(cusp)
            .with_containment(self.containment)
            .with_layer_limits(layer_min, layer_max);
        if self.mode == LayerMode::Uniform {
            let t = check("uniform", self.uniform)?.unwrap_or(0.02 * height);
            plan = plan
                .with_uniform(Some(t))
                .with_layer_limits(t.min(layer_min), t.max(layer_max));
        }
        Ok(SliceOptions::new(self.axis.vector(), plan, chord))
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
        let o = SliceParams::default().slice_options(10.0).unwrap();
        assert!((o.plan.cusp - 0.05).abs() < 1e-12);
        assert!((o.chord - 0.025).abs() < 1e-12);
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
        let o = p.slice_options(10.0).unwrap();
        assert_eq!(o.plan.uniform, Some(0.3));
        assert_eq!(o.axis, Vec3::Y);
    }

    #[test]
    fn bad_values_are_refused() {
        let p = SliceParams {
            cusp: Some(-1.0),
            ..SliceParams::default()
        };
        assert!(matches!(
            p.slice_options(1.0),
            Err(ParamsError::NotPositive { name: "cusp", .. })
        ));
        assert!(matches!(
            SliceParams::default().slice_options(0.0),
            Err(ParamsError::Flat { .. })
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
