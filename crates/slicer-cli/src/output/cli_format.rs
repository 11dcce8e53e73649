//! CLI, the Common Layer Interface v2.0, in its ASCII and binary forms.

use std::borrow::Cow;
use std::io::{self, Write};

use mls_core::Real;

use super::fdm_gcode::check_toolpaths;
use super::{
    Fixed, check_option, contour_uv, invalid_data, invalid_input, signed_area2, uv_bounds,
};
use crate::model::{Contour, LayerFrame, SliceResult};
use crate::polygon::Point2;
use crate::process::{LayerToolpaths, PathRole, Toolpaths};

/// Binary command id of Start Layer Long (`real32` z).
const CMD_START_LAYER_LONG: u16 = 127;
/// Binary command id of Start PolyLine Long (`int32` id, dir, n, `n × 2 real32`).
const CMD_START_POLYLINE_LONG: u16 = 130;

/// Options of the CLI writers.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct CliOptions {
    /// Size of one input unit in mm, written as `$$UNITS`. Default: 1.0 (input in mm).
    pub units_mm: Real,
    /// The part's id in `$$LABEL` and in every polyline. Default: 1.
    pub label_id: u32,
    /// The part's name in `$$LABEL` (no commas, slashes or control characters).
    /// Default: `part1`.
    pub label_name: Cow<'static, str>,
    /// The creation date `(day, month, year)` written as `$$DATE/ddmmyy`; `None` writes no
    /// `$$DATE` (the line is optional, and leaving it out keeps files reproducible).
    /// Default: `None`.
    pub date: Option<(u8, u8, u16)>,
    /// Decimals of the numbers in the ASCII form and of `$$DIMENSION`. Default: 6.
    pub decimals: usize,
}

impl CliOptions {
    /// Default of [`CliOptions::units_mm`].
    pub const DEFAULT_UNITS_MM: Real = 1.0;
    /// Default of [`CliOptions::decimals`].
    pub const DEFAULT_DECIMALS: usize = 6;
    /// The defaults.
    pub const DEFAULT: Self = Self {
        units_mm: Self::DEFAULT_UNITS_MM,
        label_id: 1,
        label_name: Cow::Borrowed("part1"),
        date: None,
        decimals: Self::DEFAULT_DECIMALS,
    };

    /// With this unit size in mm.
    #[must_use]
    pub const fn with_units_mm(mut self, units_mm: Real) -> Self {
        self.units_mm = units_mm;
        self
    }

    /// With this label id.
    #[must_use]
    pub const fn with_label_id(mut self, label_id: u32) -> Self {
        self.label_id = label_id;
        self
    }

    /// With this label name.
    #[must_use]
    pub fn with_label_name(mut self, name: impl Into<Cow<'static, str>>) -> Self {
        self.label_name = name.into();
        self
    }

    /// With this date `(day, month, year)`.
    #[must_use]
    pub const fn with_date(mut self, date: Option<(u8, u8, u16)>) -> Self {
        self.date = date;
        self
    }

    /// With this many decimals.
    #[must_use]
    pub const fn with_decimals(mut self, decimals: usize) -> Self {
        self.decimals = decimals;
        self
    }

    fn validate(&self) -> io::Result<()> {
        check_option("units_mm", self.units_mm, false)?;
        if self.label_name.is_empty()
            || self
                .label_name
                .chars()
                .any(|c| c == ',' || c == '/' || c.is_control())
        {
            return Err(invalid_input(format!(
                "CLI label name {:?} must be non-empty, without commas, slashes or control characters",
                self.label_name
            )));
        }
        if let Some((d, m, _)) = self.date
            && !((1..=31).contains(&d) && (1..=12).contains(&m))
        {
            return Err(invalid_input(format!(
                "CLI date day {d}, month {m} is not a date"
            )));
        }
        if self.decimals > 17 {
            return Err(invalid_input(format!(
                "CLI decimals {} must be at most 17",
                self.decimals
            )));
        }
        Ok(())
    }
}

impl Default for CliOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// One polyline as CLI sees it.
struct Polyline {
    dir: u8,
    pts: Vec<[Real; 2]>,
}

fn polyline(frame: &LayerFrame, c: &Contour) -> Polyline {
    let mut pts = contour_uv(frame, c);
    if !c.closed {
        return Polyline { dir: 2, pts };
    }
    let area = signed_area2(&pts);
    let ccw = if area == 0.0 { !c.hole } else { area > 0.0 };
    if let Some(&first) = pts.first() {
        pts.push(first);
    }
    Polyline {
        dir: u8::from(ccw),
        pts,
    }
}

fn write_header<W: Write>(
    w: &mut W,
    r: &SliceResult,
    o: &CliOptions,
    binary: bool,
) -> io::Result<()> {
    let frame = LayerFrame::from_axis(r.axis);
    let [lo, hi] = uv_bounds(&frame, r).unwrap_or([[0.0; 2]; 2]);
    let z_lo = r
        .layers
        .iter()
        .map(|l| l.bottom)
        .reduce(Real::min)
        .unwrap_or(0.0);
    let z_hi = r
        .layers
        .iter()
        .map(|l| l.top)
        .reduce(Real::max)
        .unwrap_or(0.0);
    let dims = Dimensions {
        units_mm: o.units_mm,
        lo,
        hi,
        z: [z_lo, z_hi],
        layers: r.layers.len(),
    };
    write_header_with(w, o, binary, &dims)
}

/// What the header says of the geometry: the unit and the bounding box in it.
struct Dimensions {
    /// mm per coordinate unit (`$$UNITS`).
    units_mm: Real,
    /// (u, v) box, coordinate units.
    lo: [Real; 2],
    hi: [Real; 2],
    /// Height range, coordinate units.
    z: [Real; 2],
    layers: usize,
}

fn write_header_with<W: Write>(
    w: &mut W,
    o: &CliOptions,
    binary: bool,
    dims: &Dimensions,
) -> io::Result<()> {
    let d = o.decimals;
    writeln!(w, "$$HEADERSTART")?;
    writeln!(w, "{}", if binary { "$$BINARY" } else { "$$ASCII" })?;
    // Eight decimals, as the spec's examples, unless the unit needs more.
    let units = Fixed(dims.units_mm, 8).to_string();
    if units.parse::<Real>().ok() == Some(dims.units_mm) {
        writeln!(w, "$$UNITS/{units}")?;
    } else {
        writeln!(w, "$$UNITS/{}", dims.units_mm)?;
    }
    writeln!(w, "$$VERSION/200")?;
    writeln!(w, "$$LABEL/{},{}", o.label_id, o.label_name)?;
    if let Some((day, month, year)) = o.date {
        writeln!(w, "$$DATE/{day:02}{month:02}{:02}", year % 100)?;
    }
    let mm = |x: Real| Fixed(x * dims.units_mm, d);
    writeln!(
        w,
        "$$DIMENSION/{},{},{},{},{},{}",
        mm(dims.lo[0]),
        mm(dims.lo[1]),
        mm(dims.z[0]),
        mm(dims.hi[0]),
        mm(dims.hi[1]),
        mm(dims.z[1])
    )?;
    writeln!(w, "$$LAYERS/{}", dims.layers)?;
    if binary {
        write!(w, "$$HEADEREND")
    } else {
        writeln!(w, "$$HEADEREND")
    }
}

/// Writes `r` as an ASCII CLI file.
///
/// What is written:
/// - A header, in ASCII in both forms:
///   `$$HEADERSTART`, `$$ASCII` or `$$BINARY`, `$$UNITS/u` (the size of one coordinate
///   unit in mm, [`CliOptions::units_mm`]), `$$VERSION/200`, `$$LABEL/id,name`, `$$DATE/ddmmyy`
///   (only with [`CliOptions::date`]), `$$DIMENSION/x1,y1,z1,x2,y2,z2` (the bounding box
///   **in mm**, as the spec asks: (u, v) of all contour points and z from the lowest layer
///   bottom to the highest layer top), `$$LAYERS/n`, `$$HEADEREND`. Lines end with `\n`.
/// - The geometry, per layer bottom-up: a layer start with z = the layer's **top** height
///   (CLI layers are given by their upper surface), in units, then one polyline per contour.
/// - Coordinates are the layer frame's (u, v) = `LayerFrame::from_axis(r.axis).to_layer(p)`,
///   in input units; heights are along the axis, unshifted.
/// - Direction `dir` of a polyline: 2 for an open contour; for a closed one 1
///   (counter-clockwise seen from +axis, i.e. looking down the −z direction, as the spec
///   puts it) or 0 (clockwise), taken from the sign of the (u, v) polygon's area, and from
///   [`Contour::hole`](crate::Contour) when the area is zero. Closed polylines repeat their
///   first point at the end, as the spec requires, so `n` is the point count + 1.
///
/// ASCII geometry: `$$GEOMETRYSTART`, `$$LAYER/z`, `$$POLYLINE/id,dir,n,p1x,p1y,…`,
/// `$$GEOMETRYEND`, numbers with [`CliOptions::decimals`] fixed decimals.
///
/// Binary geometry follows `$$HEADEREND` directly (no line break, no `$$ALIGN`): the long
/// command forms, every value little-endian: command id as `uint16`; Start Layer Long
/// (127) with `real32` z; Start PolyLine Long (130) with `int32` id, dir, n and then n
/// pairs of `real32` x, y. There is no end marker; the file ends after the last polyline.
///
/// # Errors
/// [`io::ErrorKind::InvalidData`] for a non-finite number or zero axis in `r`,
/// [`io::ErrorKind::InvalidInput`] for bad options; otherwise the error of `w`.
pub fn write_cli_ascii<W: Write>(mut w: W, r: &SliceResult, o: &CliOptions) -> io::Result<()> {
    super::check_result(r)?;
    o.validate()?;
    let frame = LayerFrame::from_axis(r.axis);
    let d = o.decimals;
    write_header(&mut w, r, o, false)?;
    writeln!(w, "$$GEOMETRYSTART")?;
    for layer in &r.layers {
        writeln!(w, "$$LAYER/{}", Fixed(layer.top, d))?;
        for c in &layer.contours {
            let pl = polyline(&frame, c);
            write!(w, "$$POLYLINE/{},{},{}", o.label_id, pl.dir, pl.pts.len())?;
            for p in &pl.pts {
                write!(w, ",{},{}", Fixed(p[0], d), Fixed(p[1], d))?;
            }
            writeln!(w)?;
        }
    }
    writeln!(w, "$$GEOMETRYEND")?;
    w.flush()
}

fn real32(x: Real, what: &str) -> io::Result<[u8; 4]> {
    #[expect(
        clippy::cast_possible_truncation,
        reason = "CLI binary reals are 32-bit"
    )]
    let f = x as f32;
    if f.is_finite() {
        Ok(f.to_le_bytes())
    } else {
        Err(invalid_data(format!(
            "{what} = {x} does not fit a 32-bit real"
        )))
    }
}

/// Writes `r` as a binary CLI file: the ASCII header, then long-format little-endian
/// commands, as described at [`write_cli_ascii`].
///
/// # Errors
/// [`io::ErrorKind::InvalidData`] for a non-finite number or zero axis in `r`, a
/// coordinate beyond the `f32` range or more points than an `int32` counts;
/// [`io::ErrorKind::InvalidInput`] for bad options; otherwise the error of `w`.
pub fn write_cli_binary<W: Write>(mut w: W, r: &SliceResult, o: &CliOptions) -> io::Result<()> {
    super::check_result(r)?;
    o.validate()?;
    let id = i32::try_from(o.label_id)
        .map_err(|_| invalid_input(format!("CLI label id {} exceeds int32", o.label_id)))?;
    let frame = LayerFrame::from_axis(r.axis);
    write_header(&mut w, r, o, true)?;
    let mut buf = Vec::new();
    for layer in &r.layers {
        buf.clear();
        buf.extend_from_slice(&CMD_START_LAYER_LONG.to_le_bytes());
        buf.extend_from_slice(&real32(layer.top, "layer top")?);
        for c in &layer.contours {
            let pl = polyline(&frame, c);
            let n = i32::try_from(pl.pts.len())
                .map_err(|_| invalid_data("polyline has more than 2^31 points".to_owned()))?;
            buf.extend_from_slice(&CMD_START_POLYLINE_LONG.to_le_bytes());
            buf.extend_from_slice(&id.to_le_bytes());
            buf.extend_from_slice(&i32::from(pl.dir).to_le_bytes());
            buf.extend_from_slice(&n.to_le_bytes());
            for p in &pl.pts {
                buf.extend_from_slice(&real32(p[0], "u coordinate")?);
                buf.extend_from_slice(&real32(p[1], "v coordinate")?);
            }
        }
        w.write_all(&buf)?;
    }
    w.flush()
}

/// Binary command id of Start Hatches Long (`int32` id, n, `4n real32`).
const CMD_START_HATCHES_LONG: u16 = 132;

/// One layer's toolpaths as CLI commands: polylines and hatch groups, in order.
enum CliCommand<'a> {
    Polyline(Polyline),
    Hatches(Vec<&'a [Point2]>),
}

fn toolpath_commands(layer: &LayerToolpaths) -> Vec<CliCommand<'_>> {
    let mut out: Vec<CliCommand<'_>> = Vec::new();
    for path in &layer.paths {
        if path.role == PathRole::Hatch {
            if let Some(CliCommand::Hatches(group)) = out.last_mut() {
                group.push(&path.points);
            } else {
                out.push(CliCommand::Hatches(vec![&path.points]));
            }
            continue;
        }
        let mut pts = path.points.clone();
        let dir = if path.closed {
            let area = signed_area2(&pts);
            if let Some(&first) = pts.first() {
                pts.push(first);
            }
            u8::from(area > 0.0)
        } else {
            2
        };
        out.push(CliCommand::Polyline(Polyline { dir, pts }));
    }
    out
}

fn toolpath_dimensions(t: &Toolpaths) -> Dimensions {
    let [lo, hi] = t.bounds().unwrap_or([[0.0; 2]; 2]);
    Dimensions {
        units_mm: 1.0,
        lo,
        hi,
        z: [
            t.layers.first().map_or(0.0, |l| l.bottom),
            t.layers.last().map_or(0.0, |l| l.top),
        ],
        layers: t.layers.len(),
    }
}

/// Writes process toolpaths ([`crate::toolpaths`], e.g. SLM's) as an ASCII CLI file.
///
/// As [`write_cli_ascii`], but the coordinates are the toolpaths' own: (u, v) **in mm**
/// (`$$UNITS/1.00000000`, whatever [`CliOptions::units_mm`] says: the process already
/// applied the unit), layer heights (`$$LAYER/z`, the layer's top) in mm above the part's
/// bottom, so the part stands on the platform. Per layer, in the process's order:
/// `$$POLYLINE/id,dir,n,…` for contours (dir 1 counter-clockwise, 0 clockwise, the first
/// point repeated) and open lines (dir 2), and `$$HATCHES/id,n,x1,y1,x2,y2,…` for each
/// run of hatch segments (n segments).
///
/// # Errors
/// [`io::ErrorKind::InvalidData`] for a non-finite number or layers that do not rise,
/// [`io::ErrorKind::InvalidInput`] for bad options; otherwise the error of `w`.
pub fn write_toolpaths_cli_ascii<W: Write>(
    mut w: W,
    t: &Toolpaths,
    o: &CliOptions,
) -> io::Result<()> {
    check_toolpaths(t)?;
    o.validate()?;
    let d = o.decimals;
    write_header_with(&mut w, o, false, &toolpath_dimensions(t))?;
    writeln!(w, "$$GEOMETRYSTART")?;
    for layer in &t.layers {
        writeln!(w, "$$LAYER/{}", Fixed(layer.top, d))?;
        for cmd in toolpath_commands(layer) {
            match cmd {
                CliCommand::Polyline(pl) => {
                    write!(w, "$$POLYLINE/{},{},{}", o.label_id, pl.dir, pl.pts.len())?;
                    for p in &pl.pts {
                        write!(w, ",{},{}", Fixed(p[0], d), Fixed(p[1], d))?;
                    }
                }
                CliCommand::Hatches(group) => {
                    write!(w, "$$HATCHES/{},{}", o.label_id, group.len())?;
                    for seg in group {
                        for p in seg.iter().take(2) {
                            write!(w, ",{},{}", Fixed(p[0], d), Fixed(p[1], d))?;
                        }
                    }
                }
            }
            writeln!(w)?;
        }
    }
    writeln!(w, "$$GEOMETRYEND")?;
    w.flush()
}

/// Writes process toolpaths as a binary CLI file: the ASCII header of
/// [`write_toolpaths_cli_ascii`], then long-format little-endian commands: Start Layer
/// Long (127, `real32` z), Start PolyLine Long (130, `int32` id, dir, n, `n × 2 real32`),
/// Start Hatches Long (132, `int32` id, n, `n × 4 real32`: each segment's start and end).
///
/// # Errors
/// As [`write_toolpaths_cli_ascii`], and a coordinate beyond the `f32` range.
pub fn write_toolpaths_cli_binary<W: Write>(
    mut w: W,
    t: &Toolpaths,
    o: &CliOptions,
) -> io::Result<()> {
    check_toolpaths(t)?;
    o.validate()?;
    let id = i32::try_from(o.label_id)
        .map_err(|_| invalid_input(format!("CLI label id {} exceeds int32", o.label_id)))?;
    write_header_with(&mut w, o, true, &toolpath_dimensions(t))?;
    let count = |n: usize| {
        i32::try_from(n).map_err(|_| invalid_data("more than 2^31 items in one command".to_owned()))
    };
    let mut buf = Vec::new();
    for layer in &t.layers {
        buf.clear();
        buf.extend_from_slice(&CMD_START_LAYER_LONG.to_le_bytes());
        buf.extend_from_slice(&real32(layer.top, "layer top")?);
        for cmd in toolpath_commands(layer) {
            match cmd {
                CliCommand::Polyline(pl) => {
                    buf.extend_from_slice(&CMD_START_POLYLINE_LONG.to_le_bytes());
                    buf.extend_from_slice(&id.to_le_bytes());
                    buf.extend_from_slice(&i32::from(pl.dir).to_le_bytes());
                    buf.extend_from_slice(&count(pl.pts.len())?.to_le_bytes());
                    for p in &pl.pts {
                        buf.extend_from_slice(&real32(p[0], "u coordinate")?);
                        buf.extend_from_slice(&real32(p[1], "v coordinate")?);
                    }
                }
                CliCommand::Hatches(group) => {
                    buf.extend_from_slice(&CMD_START_HATCHES_LONG.to_le_bytes());
                    buf.extend_from_slice(&id.to_le_bytes());
                    buf.extend_from_slice(&count(group.len())?.to_le_bytes());
                    for seg in group {
                        for p in seg.iter().take(2) {
                            buf.extend_from_slice(&real32(p[0], "u coordinate")?);
                            buf.extend_from_slice(&real32(p[1], "v coordinate")?);
                        }
                    }
                }
            }
        }
        w.write_all(&buf)?;
    }
    w.flush()
}
