//! The slicing result: layers of oriented contours, as every writer and the viewer see it.

use mls_core::{Real, Vec3};
use serde::{Deserialize, Serialize};

use crate::deviation::MeasuredDeviation;

/// How the layered part relates to the nominal part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Containment {
    /// The layered part contains the nominal part (machining stock).
    Excess,
    /// The nominal part contains the layered part.
    Deficient,
    /// Mid-height slicing, as FDM slicers do: neither.
    #[default]
    Mid,
}

/// An orthonormal frame of the slice planes: `u × v = axis`.
///
/// 2D layer coordinates are `(p·u, p·v)`; "counter-clockwise" means counter-clockwise in
/// that (u, v) plane, i.e. seen from +axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LayerFrame {
    /// First in-plane direction.
    pub u: Vec3,
    /// Second in-plane direction.
    pub v: Vec3,
    /// Build axis (unit).
    pub axis: Vec3,
}

impl LayerFrame {
    /// The frame of a unit build axis. For the coordinate axes the in-plane axes are the
    /// cyclic successors (x → (y, z), y → (z, x), z → (x, y)), so `--axis z` gives plain
    /// (x, y) layer coordinates.
    #[must_use]
    pub fn from_axis(axis: Vec3) -> Self {
        let axis = axis.normalize();
        let (u, v) = if (axis - Vec3::Z).length() < 1e-12 {
            (Vec3::X, Vec3::Y)
        } else if (axis - Vec3::Y).length() < 1e-12 {
            (Vec3::Z, Vec3::X)
        } else if (axis - Vec3::X).length() < 1e-12 {
            (Vec3::Y, Vec3::Z)
        } else {
            let u = mls_core::any_perpendicular(axis);
            (u, axis.cross(u))
        };
        Self { u, v, axis }
    }

    /// Height of a point along the axis.
    #[must_use]
    pub fn height(&self, p: Vec3) -> Real {
        p.dot(self.axis)
    }

    /// In-plane coordinates of a point.
    #[must_use]
    pub fn to_layer(&self, p: Vec3) -> [Real; 2] {
        [p.dot(self.u), p.dot(self.v)]
    }

    /// The 3D point with in-plane coordinates `uv` at `height`.
    #[must_use]
    pub fn to_world(&self, uv: [Real; 2], height: Real) -> Vec3 {
        self.u * uv[0] + self.v * uv[1] + self.axis * height
    }
}

/// One polyline of a slice.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Contour {
    /// Whether the polyline is a closed loop (the last point connects to the first, which is
    /// not repeated). Open contours are where the scan has holes.
    pub closed: bool,
    /// Whether a closed loop bounds a hole (clockwise seen from +axis; outer loops are
    /// counter-clockwise).
    pub hole: bool,
    /// The points, 3D, in input units, on the slice plane.
    pub points: Vec<Vec3>,
}

impl Contour {
    /// A contour of `points` (3D, input units, on the slice plane).
    #[must_use]
    pub const fn new(points: Vec<Vec3>, closed: bool, hole: bool) -> Self {
        Self {
            closed,
            hole,
            points,
        }
    }
}

/// One layer: the slab between `bottom` and `top` along the axis, and its contours cut at
/// `slice_height`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Layer {
    /// 0-based, bottom-up.
    pub index: usize,
    /// Lower bound of the slab (height along the axis).
    pub bottom: Real,
    /// Upper bound of the slab.
    pub top: Real,
    /// `top − bottom`.
    pub thickness: Real,
    /// Height of the plane the contours were cut at.
    pub slice_height: Real,
    /// The layer's walls measured against the MLS surface (its cusp, and how far it lies
    /// outside and inside the surface); `None` where not measured (the projection method,
    /// results written before it existed). A format-1 addition.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measured: Option<MeasuredDeviation>,
    /// The contours, outer loops before the holes they contain.
    pub contours: Vec<Contour>,
}

impl Layer {
    /// Layer `index` from `bottom` to `top`, its `contours` cut at `slice_height`, not
    /// measured.
    #[must_use]
    pub fn new(
        index: usize,
        bottom: Real,
        top: Real,
        slice_height: Real,
        contours: Vec<Contour>,
    ) -> Self {
        Self {
            index,
            bottom,
            top,
            thickness: top - bottom,
            slice_height,
            measured: None,
            contours,
        }
    }
}

/// Wall-clock seconds of each stage of a run; a stage that did not run (or whose time was
/// not measured yet, as `write` in the JSON document itself) is `None` and left out of
/// the JSON.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct StageSeconds {
    /// Tracing the contours.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contours: Option<Real>,
    /// Measuring the layers against the surface and splitting those over the cusp bound
    /// (tracing the split layers' contours included). A format-1 addition.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measure: Option<Real>,
    /// Planning the layers.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plan: Option<Real>,
    /// Reading the input.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub read: Option<Real>,
    /// Evaluating the planning samples.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples: Option<Real>,
    /// Building the surface (index, spacing, normals).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub surface: Option<Real>,
    /// The whole run up to the moment it was recorded.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub total: Option<Real>,
    /// Writing the output.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub write: Option<Real>,
}

impl StageSeconds {
    /// Every stage by its JSON name, in the order a run goes through them.
    #[must_use]
    pub fn stages(&self) -> [(&'static str, Option<Real>); 8] {
        [
            ("read", self.read),
            ("surface", self.surface),
            ("samples", self.samples),
            ("plan", self.plan),
            ("contours", self.contours),
            ("measure", self.measure),
            ("write", self.write),
            ("total", self.total),
        ]
    }
}

/// How the contours of a result were made, as recorded in its parameters: `"mls"`, or
/// `{"projection": {"band": Δd}}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum MethodParam {
    /// The plane intersected with the MLS surface.
    #[default]
    Mls,
    /// The projection baseline.
    Projection {
        /// Half-width Δd of the band.
        band: Real,
    },
}

/// The parameters a result was made with (the JSON's `params`). Fields are in the
/// alphabetical order of their JSON names, as format version 1 has always written them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(default)]
pub struct ResultParams {
    /// Chord error bound δs.
    pub chord: Real,
    /// Gap-bridging length (0: none).
    pub close_gaps: Real,
    /// The containment asked for.
    pub containment: Containment,
    /// Cusp height bound δ.
    pub cusp: Real,
    /// Gaussian cutoff in units of h.
    pub cutoff: Real,
    /// The Gaussian scale h.
    pub h: Real,
    /// Thickest layer allowed.
    pub layer_max: Real,
    /// Thinnest layer allowed.
    pub layer_min: Real,
    /// How the contours were made.
    pub method: MethodParam,
    /// The uniform thickness, or `None` for adaptive layers.
    pub uniform: Option<Real>,
}

/// Summary figures of a run. The fields after `max_cusp` are format-1 additions: a result
/// written before them reads back with their defaults.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
#[non_exhaustive]
pub struct SliceStats {
    /// Points read.
    pub points_in: usize,
    /// Layers written.
    pub layers: usize,
    /// Contours written.
    pub contours: usize,
    /// Contours that are open (scan holes).
    pub open_contours: usize,
    /// Contour points written.
    pub contour_points: usize,
    /// Largest chord error measured against the MLS surface.
    pub max_chord_error: Real,
    /// Largest cusp height of the planner's model: each surface sample's osculating circle,
    /// with its estimated curvature (what chose the layers; not a measurement).
    pub max_cusp: Real,
    /// The walls of every layer measured against the MLS surface ([`Layer::measured`]),
    /// maxima over the layers; `None` where not measured (the projection method).
    pub measured: Option<MeasuredDeviation>,
    /// Layers whose measured cusp is over the bound (by more than its tolerance, 10⁻³ of
    /// it): they could not be split further (`layer_min`) or are uniform.
    pub cusp_violations: usize,
    /// Layers whose walls lie on the side the containment forbids (inside the surface for
    /// excess, outside for deficient) by more than 10⁻³ of the cusp; 0 for mid.
    pub containment_violations: usize,
    /// The deepest such deviation (0 when contained).
    pub max_wrong_side: Real,
    /// Layers with an open contour (a scan's hole): they bound no area, so their containment
    /// cannot be guaranteed whatever the figures above say.
    pub open_layers: usize,
    /// Layers split because their measured cusp was over the bound.
    pub splits: usize,
    /// Runs of layers stacked again with the planner's model corrected by the measurement,
    /// where it found the layers well under the bound or over it (and the new stack cost
    /// fewer layers, each over the bound counted twice), and pairs of adjacent layers far
    /// under the bound merged into one measured within it.
    pub restacked: usize,
    /// Planning samples: input points thinned on a grid and moved onto the surface.
    pub samples: usize,
    /// Thinned points that did not reach the surface (no valid root near them) and were left
    /// out of the plan.
    pub samples_dropped: usize,
    /// Open contours of layers under excess or deficient containment that the containment
    /// outline could not take in (a scan's holes and edges bound no area): those layers'
    /// containment is not guaranteed there. 0 for mid.
    pub uncontained_contours: usize,
    /// Layers of the measured stack before the layer-step smoothing made adjacent layers
    /// differ by at most the step (`--layer-step`); 0 when not
    /// smoothed (then not written).
    #[serde(skip_serializing_if = "is_zero")]
    pub unsmoothed_layers: usize,
    /// Adjacent layers (the first with the second not counted) that still differ by more
    /// than the layer step; 0 when not smoothed (then not written).
    #[serde(skip_serializing_if = "is_zero")]
    pub layer_steps_over: usize,
    /// The surface's lowest and highest heights along the axis, found by climbing from the
    /// extreme planning samples: the plan's range for a part to build (`fdm`, `slm`), whose
    /// first layer starts at the lowest (the G-code's z = 0) and last ends at the highest.
    /// `None` for the contours alone (their range is the samples').
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extremes: Option<[Real; 2]>,
    /// The input points' lowest and highest heights along the axis, beside
    /// [`SliceStats::extremes`]: where the surface's are nearer each other, the MLS surface
    /// rounds a thin tip away (by about h²κ/2). `None` with `extremes`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub data_extremes: Option<[Real; 2]>,
    /// FDM: the overhangs and what holds them (issue 30), in mm; `None` without the FDM
    /// process stage (and so never in a JSON file, which holds contours only: the Python
    /// package's `stats` has it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub overhangs: Option<OverhangStats>,
    /// What may make this result unfit for use, each also printed as a `warning:` line.
    pub warnings: Vec<SliceWarning>,
    /// Seconds per stage.
    pub seconds: StageSeconds,
}

/// The overhangs of an FDM run and what holds them ([`SliceStats::overhangs`]), mm and mm²:
/// a layer's overhang is what reaches past the layer below grown by `height ×
/// tan(support_angle) + w/2`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
#[non_exhaustive]
pub struct OverhangStats {
    /// Overhang area summed over the layers, mm².
    pub area: Real,
    /// The part of it over the support layer under it, mm².
    pub supported_area: Real,
    /// The part of it printed as bridges, mm².
    pub bridged_area: Real,
    /// The rest, over air, mm².
    pub unsupported_area: Real,
    /// Layers with an overhang.
    pub layers: usize,
    /// Bridges (bridged overhang polygons, over the layers).
    pub bridges: usize,
    /// Support area summed over the layers, mm².
    pub support_area: Real,
    /// Extruded length of the support paths, mm.
    pub support_length: Real,
    /// Their volume, mm³.
    pub support_volume: Real,
    /// Overhang area of every layer, bottom-up, mm².
    pub per_layer: Vec<Real>,
}

/// Something about a run that may make its result unfit for use ([`SliceStats::warnings`]).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SliceWarning {
    /// What kind of problem.
    pub kind: WarningKind,
    /// The problem with its figures, in words (one line).
    pub message: String,
}

impl std::fmt::Display for SliceWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// The kinds of [`SliceWarning`], named in the JSON in snake case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum WarningKind {
    /// No layer has a closed contour: nothing bounds an area, there is no part to build.
    NoClosedContour,
    /// The cloud does not look like a surface: its PCA surface variation is high nearly
    /// everywhere (a blob of points, or noise far above the point spacing).
    NotASurface,
    /// All points lie on one plane: a sheet with no inside.
    FlatPatch,
    /// Planning samples did not reach the surface and were left out of the plan.
    DroppedSamples,
    /// Layers whose measured cusp is over the bound.
    CuspOverBound,
    /// Layers whose walls lie on the side the containment forbids.
    ContainmentViolated,
    /// The input's normals disagreed with their neighbours and were re-oriented.
    NormalsReoriented,
    /// A part to build whose layers are mostly open lines: a scan seen from one side;
    /// `--shell` builds it as a solid.
    MostlyOpen,
    /// FDM: overhangs print over air (no supports asked, or the supports asked for cannot
    /// reach them).
    UnsupportedOverhang,
    /// A kind this version does not know (from a newer writer).
    #[serde(other)]
    Other,
}

impl SliceResult {
    /// A result (format version 1) of `layers` along `axis`, with its parameters and
    /// statistics.
    #[must_use]
    pub const fn new(
        axis: Vec3,
        params: ResultParams,
        layers: Vec<Layer>,
        stats: SliceStats,
    ) -> Self {
        Self {
            version: 1,
            axis,
            params,
            layers,
            stats,
        }
    }
}

/// Everything a run produces; the JSON output is this, serialised (format version 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct SliceResult {
    /// Format version, 1.
    pub version: u32,
    /// The build axis (unit).
    pub axis: Vec3,
    /// The parameters used.
    pub params: ResultParams,
    /// The layers, bottom-up.
    pub layers: Vec<Layer>,
    /// Summary figures.
    pub stats: SliceStats,
}

/// Whether a count is zero (serde: counts of an optional step left out when zero).
#[expect(
    clippy::trivially_copy_pass_by_ref,
    reason = "serde's skip_serializing_if signature"
)]
fn is_zero(n: &usize) -> bool {
    *n == 0
}
