//! Overhangs and the supports under them (issue 30), across layers.
//!
//! A layer's **overhang** ([`overhang`]) is the part of its region that reaches past the
//! layer below grown by `height × tan(angle) + w/2` (the angle from vertical, Cura's and
//! PrusaSlicer's threshold; half a line width because a wall's outer half may hang over
//! the edge below): what would be extruded onto air.
//!
//! The **support** ([`plan_supports`]) is planned top-down in the part's own layers (so it
//! follows the adaptive heights, and no support layer is thicker than a part layer, at
//! most `--layer-max`): the support of layer j is what layer j + 1 carried down, plus
//! the overhangs whose support starts at j (the highest layer whose top lies at least
//! [`SupportOptions::z_gap`] under the overhang's bottom: the layers in between are left
//! empty so the part peels off), less the part grown by [`SupportOptions::xy_gap`] (no
//! support inside the part or touching its walls). [`SupportMode::Everywhere`] lets a
//! column rest on the part below, with the same z gap over it;
//! [`SupportMode::Buildplate`] keeps only what reaches the bed: a column that meets the
//! part on its way down is dropped from there up (PrusaSlicer's "support on build plate
//! only"). The top [`SupportOptions::interface_layers`] layers of every column are the
//! dense **interface** the part's first layer lies on.
//!
//! [`support_islands`] draws a layer's support: sparse lines
//! [`SupportOptions::spacing`] apart along +u, joined at their ends into zigzags (Cura's
//! default pattern), and the interface across them, a line width plus
//! [`INTERFACE_GAP`] apart. Bridged overhangs ([`super::find_bridges`]) are not
//! supported.

use mls_core::Real;
use serde::{Deserialize, Serialize};

use super::compensation::JOIN;
use super::extrusion::spacing;
use super::infill::rectilinear;
use super::simplify::simplify_ring;
use super::skins::Slab;
use super::toolpath::{PathRole, Toolpath};
use super::travel::IslandPaths;
use crate::polygon::{FillRule, PolygonError, Region};

/// Where supports may stand.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum SupportMode {
    /// No supports: overhangs print over air, with a warning (bridges still print).
    #[default]
    None,
    /// Supports standing on the bed only: a column that would rest on the part is left
    /// out.
    Buildplate,
    /// Supports on the bed and on the part below.
    Everywhere,
}

impl SupportMode {
    /// `none`, `buildplate` or `everywhere`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            SupportMode::None => "none",
            SupportMode::Buildplate => "buildplate",
            SupportMode::Everywhere => "everywhere",
        }
    }

    /// Whether supports are made.
    #[must_use]
    pub const fn is_on(self) -> bool {
        !matches!(self, SupportMode::None)
    }
}

impl std::fmt::Display for SupportMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The options of overhangs, supports and bridges, in mm, degrees and mm/s. Checked by
/// [`crate::MachineSettings::validate`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SupportOptions {
    /// Where supports stand. Default: [`SupportMode::None`].
    pub mode: SupportMode,
    /// Overhang angle from vertical, degrees: a wall leaning out further than this
    /// overhangs. Default: [`SupportOptions::DEFAULT_ANGLE`], 50° (Cura's).
    pub angle: Real,
    /// Distance between the sparse support lines, mm. Default: 2.
    pub spacing: Real,
    /// Dense interface layers at the top of every support column. Default: 2.
    pub interface_layers: usize,
    /// Layers whose top is within this distance under an overhang (or, with
    /// [`SupportMode::Everywhere`], whose bottom is within it over the part) are left
    /// empty, mm. Default: 0.2.
    pub z_gap: Real,
    /// Support keeps this far from the part in the layer's plane, mm. Default: 0.6 × the
    /// line width.
    pub xy_gap: Real,
    /// Speed of bridge lines, mm/s. Default: [`SupportOptions::DEFAULT_BRIDGE_SPEED`].
    pub bridge_speed: Real,
}

impl SupportOptions {
    /// Default [`SupportOptions::angle`], degrees (Cura's `support_angle`).
    pub const DEFAULT_ANGLE: Real = 50.0;
    /// Default [`SupportOptions::spacing`], mm.
    pub const DEFAULT_SPACING: Real = 2.0;
    /// Default [`SupportOptions::interface_layers`].
    pub const DEFAULT_INTERFACE_LAYERS: usize = 2;
    /// Default [`SupportOptions::z_gap`], mm.
    pub const DEFAULT_Z_GAP: Real = 0.2;
    /// Default [`SupportOptions::xy_gap`] per line width.
    pub const DEFAULT_XY_GAP_PER_WIDTH: Real = 0.6;
    /// Default [`SupportOptions::bridge_speed`], mm/s.
    pub const DEFAULT_BRIDGE_SPEED: Real = 25.0;

    /// The defaults for lines `line_width` mm wide (no supports).
    #[must_use]
    pub const fn new(line_width: Real) -> Self {
        Self {
            mode: SupportMode::None,
            angle: Self::DEFAULT_ANGLE,
            spacing: Self::DEFAULT_SPACING,
            interface_layers: Self::DEFAULT_INTERFACE_LAYERS,
            z_gap: Self::DEFAULT_Z_GAP,
            xy_gap: Self::DEFAULT_XY_GAP_PER_WIDTH * line_width,
            bridge_speed: Self::DEFAULT_BRIDGE_SPEED,
        }
    }

    /// With this [`SupportOptions::mode`].
    #[must_use]
    pub const fn with_mode(mut self, mode: SupportMode) -> Self {
        self.mode = mode;
        self
    }

    /// How far past the layer below a layer `height` mm thick of `line_width` lines may
    /// reach before it overhangs: `height × tan(angle) + line_width / 2`, mm.
    #[must_use]
    pub fn reach(&self, height: Real, line_width: Real) -> Real {
        height * self.angle.to_radians().tan() + 0.5 * line_width
    }
}

/// Gap between the lines of the support interface, mm (PrusaSlicer's
/// `support_material_interface_spacing`).
pub const INTERFACE_GAP: Real = 0.2;

/// Overhang polygons smaller than this are left out, mm² (the noise of a scan's walls).
pub const MIN_OVERHANG_AREA: Real = 0.01;

/// Tolerance of the height comparisons, mm.
const EPS: Real = 1e-6;

/// The overhang of a layer: the part of `region` farther than `reach` mm from `below`,
/// the region of the layer under it (`None` for the first layer, which lies on the bed:
/// no overhang). Polygons under [`MIN_OVERHANG_AREA`] are left out.
///
/// # Errors
/// A polygon operation's refusal (non-finite data).
pub fn overhang(
    below: Option<&Region>,
    region: &Region,
    reach: Real,
) -> Result<Region, PolygonError> {
    let Some(below) = below else {
        return Ok(Region::empty());
    };
    if region.is_empty() {
        return Ok(Region::empty());
    }
    let grown = below.offset(reach, JOIN)?;
    Ok(region
        .difference(&grown)
        .filtered(|p| p.area() >= MIN_OVERHANG_AREA))
}

/// Support outlines are simplified within this distance as they are carried down, mm.
pub const SUPPORT_RESOLUTION: Real = 0.02;

/// `r` with its rings simplified within [`SUPPORT_RESOLUTION`] (a region grown by it
/// first still holds all of `r`).
///
/// # Errors
/// A polygon operation's refusal (non-finite data).
pub fn coarse(r: &Region) -> Result<Region, PolygonError> {
    let rings: Vec<Vec<crate::polygon::Point2>> = r
        .rings()
        .map(|ring| simplify_ring(ring, SUPPORT_RESOLUTION))
        .collect();
    Region::from_rings(&rings, FillRule::NonZero)
}

/// The polygons of `r` whose boxes meet the box of `of` (what an operation with `of` can
/// touch: the rest of a large part is left out of it).
fn near(r: &Region, of: &Region) -> Region {
    let Some([lo, hi]) = of.bounds() else {
        return Region::empty();
    };
    r.filtered(|p| {
        crate::polygon::bounds_of(p.outer.iter().copied())
            .is_some_and(|[a, b]| a[0] <= hi[0] && b[0] >= lo[0] && a[1] <= hi[1] && b[1] >= lo[1])
    })
}

/// One layer's support, in the layer's (u, v) in mm.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LayerSupport {
    /// All of the layer's support (interface included).
    pub support: Region,
    /// Its dense part: the top [`SupportOptions::interface_layers`] layers of every column.
    pub interface: Region,
}

/// The layer under which the support of an overhang in a layer starting at `bottom`
/// begins: the highest layer below `above` (an index) whose top is at least `z_gap` under
/// `bottom`; where the gap reaches into the first layer (an overhang of the second layer,
/// or a gap over the first layer's height), the first layer: that overhang rests on
/// first-layer support without a gap, and peels off it as a brim does. `None` for the
/// first layer (on the bed) and past the last layer.
#[must_use]
pub fn support_top(slabs: &[Slab], above: usize, z_gap: Real) -> Option<usize> {
    let bottom = slabs.get(above)?.bottom;
    if above == 0 {
        return None;
    }
    (0..above)
        .rev()
        .find(|&j| slabs[j].top <= bottom - z_gap + EPS)
        .or(Some(0))
}

/// What layer `i` asks to be supported: its region over air (`region` less `below`) near
/// its `overhang` (within `reach` of it), so that the thin overhang bands of a slope
/// (apart by the reach, where each layer rests on the one below) make one column.
///
/// # Errors
/// A polygon operation's refusal (non-finite data).
pub fn support_need(
    overhang: &Region,
    region: &Region,
    below: &Region,
    reach: Real,
) -> Result<Region, PolygonError> {
    if overhang.is_empty() {
        return Ok(Region::empty());
    }
    Ok(overhang
        .offset(reach, JOIN)?
        .intersection(&region.difference(below))
        .union(overhang))
}

/// The supports of every layer, top-down (see the module docs): `needs[i]` what layer `i`
/// asks to be supported ([`support_need`] of its overhang less what is bridged), `keep_out[j]` the part of
/// layer j grown by [`SupportOptions::xy_gap`], `slabs` the layers' heights; lines
/// `line_width` wide. Every input has one entry per layer.
///
/// # Errors
/// A polygon operation's refusal (non-finite data).
pub fn plan_supports(
    needs: &[Region],
    keep_out: &[Region],
    slabs: &[Slab],
    o: &SupportOptions,
    line_width: Real,
) -> Result<Vec<LayerSupport>, PolygonError> {
    let n = slabs.len().min(needs.len()).min(keep_out.len());
    let mut out = vec![LayerSupport::default(); n];
    if !o.mode.is_on() || n == 0 {
        return Ok(out);
    }
    // Where the support of each overhang starts.
    let mut starts: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, need) in needs.iter().enumerate().take(n) {
        if need.is_empty() {
            continue;
        }
        if let Some(j) = support_top(slabs, i, o.z_gap) {
            starts[j].push(i);
        }
    }
    // Top-down: each layer carries the support above it down, plus what starts there.
    let mut carry = Region::empty();
    let narrow = |p: &crate::polygon::Polygon| 4.0 * p.area() >= line_width * p.perimeter();
    let mut columns: Vec<Region> = vec![Region::empty(); n];
    // What starts at each layer: the areas right under the part.
    let mut tops: Vec<Region> = vec![Region::empty(); n];
    // Buildplate: where each layer's incoming support meets the part.
    let mut hits: Vec<Region> = vec![Region::empty(); n];
    for j in (0..n).rev() {
        let mut s = carry;
        if !starts[j].is_empty() {
            let new = Region::union_all(starts[j].iter().map(|&i| &needs[i]));
            s = s.union(&new);
            tops[j] = new;
        }
        if s.is_empty() {
            carry = s;
            continue;
        }
        // At the support's resolution before the part is cut out (so the cut is exact):
        // the outlines of every layer below would pile up in the carried region.
        s = coarse(&s)?;
        let part = near(&keep_out[j], &s);
        if o.mode == SupportMode::Buildplate && !part.is_empty() {
            // Where the column meets the part: it would rest on it.
            hits[j] = s.intersection(&part);
        }
        s = s.difference(&part);
        if o.mode == SupportMode::Everywhere {
            // Resting on the part: the z gap over it too.
            let bottom = slabs[j].bottom;
            for k in (0..j).rev() {
                if slabs[k].top <= bottom - o.z_gap + EPS {
                    break;
                }
                s = s.difference(&near(&keep_out[k], &s));
            }
        }
        // Slivers narrower than half a line on average print nothing useful (but they are
        // carried down: a slope's thin bands add up to a column).
        columns[j] = s.filtered(narrow);
        carry = s;
    }
    if o.mode == SupportMode::Buildplate {
        // Only what reaches the bed: bottom-up, every column that met the part below is
        // cut from there up.
        let mut blocked = Region::empty();
        for j in 0..n {
            if !blocked.is_empty() && !columns[j].is_empty() {
                let b = near(&blocked, &columns[j]);
                columns[j] = columns[j].difference(&b).filtered(narrow);
            }
            if !hits[j].is_empty() {
                blocked = coarse(&blocked.union(&hits[j]))?;
            }
        }
    }
    for j in 0..n {
        let s = &columns[j];
        if s.is_empty() {
            continue;
        }
        let interface = if o.interface_layers == 0 {
            Region::empty()
        } else {
            // Under what the support holds within the interface layers above (the
            // columns' own edges, which wander with the walls from layer to layer, stay
            // sparse).
            let last = (j + o.interface_layers).min(n);
            let under = Region::union_all(tops[j..last].iter());
            s.intersection(&under).filtered(narrow)
        };
        out[j] = LayerSupport {
            support: s.clone(),
            interface,
        };
    }
    Ok(out)
}

/// A layer's support as paths, one island (sparse lines, then the interface), for a layer
/// `height` mm thick with `line_width` lines; nothing for a layer without support.
///
/// # Errors
/// A polygon operation's refusal (non-finite data).
pub fn support_islands(
    s: &LayerSupport,
    height: Real,
    line_width: Real,
    o: &SupportOptions,
) -> Result<Vec<IslandPaths>, PolygonError> {
    if s.support.is_empty() {
        return Ok(Vec::new());
    }
    let sparse = s.support.difference(&s.interface);
    let lines = |role, region: &Region, angle: Real, d: Real, extrude_joins: bool| {
        rectilinear(region, angle, d, 3.0 * d).map(|zigzags| {
            zigzags
                .into_iter()
                .map(|z| Toolpath {
                    role,
                    closed: false,
                    width: line_width,
                    points: z.points,
                    travel: if extrude_joins { Vec::new() } else { z.joins },
                })
                .collect::<Vec<_>>()
        })
    };
    let base = lines(PathRole::Support, &sparse, 0.0, o.spacing, true)?;
    let dense = spacing(line_width, height) + INTERFACE_GAP;
    let top = lines(
        PathRole::SupportInterface,
        &s.interface,
        std::f64::consts::FRAC_PI_2,
        dense,
        true,
    )?;
    Ok(vec![vec![base, top]])
}

#[cfg(test)]
#[path = "supports_tests.rs"]
mod supports_tests;
