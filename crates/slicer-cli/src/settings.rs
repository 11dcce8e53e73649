//! What a user chooses, and the defaults for what they leave open: [`SliceSettings`] →
//! [`SliceSettings::resolve`] → [`SliceOptions`]. The one place the default policy lives;
//! the `mlsslice` binary, the viewer, the benchmarks and the experiments all go through it.

use mls_core::{DataEdge, MlsSurface, Real, Vec3};

use crate::contour::ContourOptions;
use crate::error::{Field, SliceError};
use crate::model::Containment;
use crate::pipeline::{Method, SliceOptions, check_contour_fractions};
use crate::plan::{PlanError, PlanOptions, positive_length};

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
    /// Where open contours end: at the data's edge by this test
    /// ([`ContourOptions::data_edge`]), or (`None`) only where the weight fades. Default:
    /// `Some(DataEdge::DEFAULT)`.
    pub data_edge: Option<DataEdge>,
    /// Largest osculating radius for the step length. Default: `None` = the model's
    /// diagonal.
    pub r_max: Option<Real>,
    /// Contour method. Default: [`MethodSetting::Mls`].
    pub method: MethodSetting,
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
            data_edge: Some(DataEdge::DEFAULT),
            r_max: None,
            method: MethodSetting::Mls,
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

    /// Checks the values that were given, before the part is known (so a bad flag fails
    /// before a long read): positive lengths, fractions in range, a non-zero axis, ordered
    /// layer limits when both are given. [`SliceSettings::resolve`] checks everything
    /// again once the defaults are filled in.
    ///
    /// # Errors
    /// As [`SliceOptions::validate`].
    pub fn validate(&self) -> Result<(), SliceError> {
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
        if let Some(edge) = &self.data_edge {
            edge.validate()?;
        }
        check_contour_fractions(self.close_gaps, self.hole_weight_ratio)
    }

    /// The pipeline options for `surface`: the part's height along the axis sets the
    /// defaults, then every value is checked ([`SliceOptions::validate`]).
    ///
    /// # Errors
    /// [`SliceError::InvalidValue`] naming the field for a value out of range (a zero
    /// axis among them), [`SliceError::FlatAlongAxis`] for a part without height along
    /// the axis, and the checks of [`SliceOptions::validate`].
    pub fn resolve(&self, surface: &MlsSurface) -> Result<SliceOptions, SliceError> {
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
            return Err(SliceError::FlatAlongAxis { height, axis });
        }
        self.resolve_for(height, surface.spacing())
    }

    /// [`SliceSettings::resolve`] for a part of `height` along the axis and a point
    /// `spacing` (for the projection band), without a surface.
    ///
    /// # Errors
    /// As [`SliceSettings::resolve`].
    pub fn resolve_for(&self, height: Real, spacing: Real) -> Result<SliceOptions, SliceError> {
        let axis = unit_axis(self.axis)?;
        if !(height.is_finite() && height > 0.0) {
            return Err(SliceError::FlatAlongAxis { height, axis });
        }
        let cusp = self.cusp.unwrap_or(Self::DEFAULT_CUSP_FRACTION * height);
        let chord = self.chord.unwrap_or(0.5 * cusp);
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
        let plan = PlanOptions::default()
            .with_cusp(cusp)
            .with_containment(self.containment)
            .with_layer_limits(layer_min, layer_max)
            .with_uniform(self.uniform);
        let mut contour = ContourOptions::new(chord)
            .with_close_gaps(self.close_gaps)
            .with_hole_weight_ratio(self.hole_weight_ratio)
            .with_data_edge(self.data_edge);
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
        };
        opts.validate()?;
        Ok(opts)
    }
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

/// `axis` scaled to unit length (divided by its length, as the command line always has).
fn unit_axis(axis: Vec3) -> Result<Vec3, SliceError> {
    let len = axis.length();
    if axis.is_finite() && len > 1e-12 {
        Ok(axis / len)
    } else {
        Err(SliceError::InvalidValue {
            field: Field::Axis,
            value: len,
            expected: "the build axis has zero length; give a direction such as 0,0,1",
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
                SliceError::Plan(crate::PlanError::ContradictoryLayerLimits { .. })
            ),
            "{e}"
        );
        assert!(matches!(
            SliceSettings::default().resolve_for(0.0, 0.1),
            Err(SliceError::FlatAlongAxis { .. })
        ));
    }
}
