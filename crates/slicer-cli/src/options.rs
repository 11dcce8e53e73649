//! The resolved options of a slice ([`SliceOptions`], made by
//! [`crate::SliceSettings::resolve`]): what the pipeline, the planner's post-check and the
//! restack read. Apart from the pipeline, so that the settings and the pipeline do not
//! depend on each other.

use mls_core::{Real, Vec3};

use crate::contour::ContourOptions;
use crate::error::Error;
use crate::field::Field;
use crate::plan::{PlanOptions, positive_length};
use crate::process::ProcessOptions;

/// How far below the cusp bound the pipeline's plan aims, as a fraction of it: the layers
/// are then measured against the surface, and those over the bound split. On exact shapes
/// the planner's model (each sample's osculating circle, with the estimated curvature)
/// and the measurement agree to about 0.5% (`docs/accuracy.md`).
pub const PLAN_MARGIN: Real = 0.01;

/// How contours are made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Intersect the plane with the MLS surface (the seed's method).
    Mls,
    /// The projection baseline: points within `band` of the plane, projected and chained.
    Projection {
        /// Half-width Δd of the band.
        band: Real,
    },
}

/// Everything the pipeline needs besides the surface: plain data, checked by
/// [`SliceOptions::validate`] (which [`slice()`](crate::slice()) calls). Build it from a user's choices with
/// [`crate::SliceSettings::resolve`], which fills in the defaults for the part.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SliceOptions {
    /// Unit build axis.
    pub axis: Vec3,
    /// Layer planning (cusp, containment, limits, uniform).
    pub plan: PlanOptions,
    /// Contour tracing (chord bound, gap bridging, hole threshold, step limits).
    pub contour: ContourOptions,
    /// Contour method.
    pub method: Method,
    /// Planning samples are the input points thinned to one per cube of this edge (in units
    /// of h). Default: [`SliceOptions::DEFAULT_SAMPLE_CELL`].
    pub sample_cell: Real,
    /// The process stage after the contours ([`toolpaths`](crate::toolpaths)). Default:
    /// [`ProcessOptions::Contours`] (none).
    pub process: ProcessOptions,
    /// Size of one input unit in mm, for the process stage. Default: 1.
    pub units_mm: Real,
    /// The first layer is made this thick (input units; adhesion on an FDM bed), the
    /// planned layers above it adjusted within the layer limits. Default: `None`.
    pub first_layer: Option<Real>,
    /// Layer boundaries are rounded to whole multiples of this motor step (input units),
    /// within the layer limits. Default: `None`.
    pub z_step: Option<Real>,
    /// Adjacent layers differ by at most this much (input units), by thinning layers of the
    /// measured stack; the first layer is exempt. Not applied with
    /// [`SliceOptions::z_step`] (boundaries on motor steps stay). Default: `None`.
    pub layer_step: Option<Real>,
    /// Which layers are stacked again by measuring on the surface ([`Restack`]): by
    /// default the runs the planner's model got wrong (fewer layers where an arc meets a
    /// line, or than splitting would leave, at the cost of the layers built to find
    /// them). Default: [`Restack::Runs`].
    pub restack: Restack,
    /// Build the surface as a shell this thick (input units): each layer's section is the
    /// band within ±shell/2 of the surface ([`crate::shell_contours`]). Default: `None`.
    pub shell: Option<Real>,
    /// Plan only this window of heights: the slab of a slab-wise run
    /// ([`crate::Job::run_slab`]); its planning samples are those inside, its layers start
    /// at its bottom and end at its top where they are given. Default: `None` (the whole
    /// part).
    pub window: Option<HeightWindow>,
}

impl SliceOptions {
    /// Default planning-sample grid, in units of h.
    pub const DEFAULT_SAMPLE_CELL: Real = 0.75;

    /// Options with the given axis, plan and chord; no gap bridging, MLS method.
    #[must_use]
    pub const fn new(axis: Vec3, plan: PlanOptions, chord: Real) -> Self {
        Self {
            axis,
            plan,
            contour: ContourOptions::new(chord),
            method: Method::Mls,
            sample_cell: Self::DEFAULT_SAMPLE_CELL,
            process: ProcessOptions::Contours,
            units_mm: 1.0,
            first_layer: None,
            z_step: None,
            layer_step: None,
            restack: Restack::Runs,
            shell: None,
            window: None,
        }
    }

    /// Checks every option: a non-zero finite axis, the plan ([`PlanOptions::validate`]),
    /// a positive chord, gap length ≥ 0, hole threshold in [0, 1), positive `r_max`, band
    /// and sample cell, the data-edge test ([`mls_core::DataEdge::validate`]).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the field, [`Error::Plan`], or
    /// [`Error::Surface`] for the data-edge test.
    pub fn validate(&self) -> Result<(), Error> {
        if !(self.axis.is_finite() && self.axis.length() > 1e-12) {
            return Err(Error::InvalidValue {
                field: Field::Axis,
                value: self.axis.length(),
                expected: "the build axis has zero length; give a direction such as 0,0,1".into(),
            });
        }
        self.plan.validate()?;
        positive_length(Field::Chord, self.contour.chord)?;
        if let Some(r_max) = self.contour.r_max {
            positive_length(Field::RMax, r_max)?;
        }
        if let Method::Projection { band } = self.method {
            positive_length(Field::Band, band)?;
        }
        positive_length(Field::SampleCell, self.sample_cell)?;
        positive_length(Field::Units, self.units_mm)?;
        if let Some(h) = self.first_layer {
            positive_length(Field::FirstLayerHeight, h)?;
        }
        if let Some(step) = self.z_step {
            positive_length(Field::ZStep, step)?;
        }
        if let Some(step) = self.layer_step {
            positive_length(Field::LayerStep, step)?;
        }
        if let Some(shell) = self.shell {
            positive_length(Field::Shell, shell)?;
        }
        if let Some(edge) = &self.contour.data_edge {
            edge.validate()?;
        }
        check_contour_fractions(self.contour.close_gaps, self.contour.hole_weight_ratio)
    }
}

/// The checks of the gap length (≥ 0) and the hole threshold (a fraction in [0, 1)).
pub(crate) fn check_contour_fractions(
    close_gaps: Real,
    hole_weight_ratio: Real,
) -> Result<(), Error> {
    if !(close_gaps.is_finite() && close_gaps >= 0.0) {
        return Err(Error::InvalidValue {
            field: Field::CloseGaps,
            value: close_gaps,
            expected: "must be a length ≥ 0".into(),
        });
    }
    if !(hole_weight_ratio.is_finite() && (0.0..1.0).contains(&hole_weight_ratio)) {
        return Err(Error::InvalidValue {
            field: Field::HoleWeightRatio,
            value: hole_weight_ratio,
            expected: "must be a fraction in [0, 1)".into(),
        });
    }
    Ok(())
}

/// Which layers are stacked again by measuring on the surface, after the planner has
/// planned them and the measurement has measured them ([`crate::SliceOptions::restack`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Restack {
    /// None: the planner's layers, split where the measurement finds them over the bound.
    Off,
    /// The runs of layers the planner's model got wrong (well under the bound where it put
    /// them at it, or over it), kept where they cost fewer layers, and adjacent layers far
    /// under the bound merged where their union is measured within it; then the slack left
    /// (slivers, halves of a split) stacked once more and slivers spread over their
    /// neighbours, within a budget of a tenth of the layers. The default.
    #[default]
    Runs,
    /// Every layer, bottom-up: from each bottom the thickest layer whose measured cusp is
    /// within the bound (and on the side the containment asks), bisected to
    /// [`GREEDY_PRECISION`](crate::GREEDY_PRECISION) of its thickness. The fewest layers the measured bound admits
    /// where greedy stacking is optimal (where a thinner layer from the same bottom is
    /// within the bound when a thicker one is; at the cup's rim of docs/plans.md it is not,
    /// and the stack costs a layer more than [`Restack::Runs`]), at about ten trial
    /// layers per layer.
    All,
}

/// The heights a slab's plan covers ([`SliceOptions::window`]): `None` at an end of the
/// part (the first slab's bottom, the last one's top), where the surface's own extreme is
/// the plan's end as in a whole-cloud run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeightWindow {
    /// The slab's bottom, `None` for the first slab.
    pub bottom: Option<Real>,
    /// The slab's top, `None` for the last slab.
    pub top: Option<Real>,
}

impl HeightWindow {
    /// Whether a height is inside (ends included).
    #[must_use]
    pub fn contains(&self, height: Real) -> bool {
        self.bottom.is_none_or(|b| height >= b) && self.top.is_none_or(|t| height <= t)
    }
}
