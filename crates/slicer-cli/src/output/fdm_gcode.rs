//! G-code of FDM toolpaths that a Marlin printer runs as it is: homing, heating, a prime
//! line, every layer's perimeters, skins and infill with their own extrusion, retraction
//! on travel, and the end.

use std::f64::consts::PI;
use std::io::{self, Write};

use mls_core::Real;

use super::template::GcodeTemplate;
use super::{Fixed, invalid_data, invalid_input};
use crate::polygon::{Point2, distance};
use crate::process::{
    FdmOptions, PathRole, QualityOptions, Toolpaths, cross_section, estimate_gcode,
    path_cross_section,
};

/// The start and end scripts; `None` writes the built-in Marlin ones.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct GcodeScripts {
    /// Replaces the built-in start (heat, home, wait, prime line).
    pub start: Option<GcodeTemplate>,
    /// Replaces the built-in end (retract, lift, heaters and motors off).
    pub end: Option<GcodeTemplate>,
}

impl GcodeScripts {
    /// With this start script.
    #[must_use]
    pub fn with_start(mut self, start: Option<GcodeTemplate>) -> Self {
        self.start = start;
        self
    }

    /// With this end script.
    #[must_use]
    pub fn with_end(mut self, end: Option<GcodeTemplate>) -> Self {
        self.end = end;
        self
    }
}

/// Keep-out margin around the bed's edge, mm (the prime line runs at x = 2).
pub const BED_MARGIN: Real = 5.0;

/// Where the part's (u, v) box goes on the bed: the shift that centres it, after checking
/// it fits inside the bed less [`BED_MARGIN`].
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] naming `bed_size` when the part is larger than the bed.
pub fn bed_placement(t: &Toolpaths, o: &FdmOptions) -> io::Result<Point2> {
    let Some([lo, hi]) = t.bounds() else {
        return Ok([0.5 * o.bed[0], 0.5 * o.bed[1]]);
    };
    let size = [hi[0] - lo[0], hi[1] - lo[1]];
    if size[0] > o.bed[0] - 2.0 * BED_MARGIN || size[1] > o.bed[1] - 2.0 * BED_MARGIN {
        return Err(invalid_input(format!(
            "bed_size: the part is {:.1} × {:.1} mm and does not fit the {} × {} mm bed \
             (less {BED_MARGIN} mm at each edge); check the units or give a larger bed",
            size[0], size[1], o.bed[0], o.bed[1]
        )));
    }
    Ok([
        0.5 * o.bed[0] - 0.5 * (lo[0] + hi[0]),
        0.5 * o.bed[1] - 0.5 * (lo[1] + hi[1]),
    ])
}

/// A coordinate as printed (3 decimals) and its value.
fn printed(x: Real) -> (Real, String) {
    let s = Fixed(x, 3).to_string();
    (s.parse().unwrap_or(x), s)
}

/// The state of the machine while writing.
struct Machine<'a, W: Write> {
    w: W,
    o: &'a FdmOptions,
    /// XY as printed.
    pos: Option<Point2>,
    retracted: bool,
    role: Option<PathRole>,
    width: Real,
    filament_area: Real,
    /// Filament pushed so far (relative E summed), mm.
    filament: Real,
}

impl<W: Write> Machine<'_, W> {
    fn retract(&mut self) -> io::Result<()> {
        if self.o.retract > 0.0 && !self.retracted {
            writeln!(
                self.w,
                "G1 E-{} F{} ; retract",
                Fixed(self.o.retract, 5),
                Fixed(self.o.retract_speed * 60.0, 0)
            )?;
            self.retracted = true;
        }
        Ok(())
    }

    fn unretract(&mut self) -> io::Result<()> {
        if self.retracted {
            writeln!(
                self.w,
                "G1 E{} F{} ; unretract",
                Fixed(self.o.retract, 5),
                Fixed(self.o.retract_speed * 60.0, 0)
            )?;
            self.retracted = false;
        }
        Ok(())
    }

    /// Travels to `p` (printed), retracting first when the travel is long or `always`.
    fn travel(&mut self, p: &(Real, Real, String, String), always: bool) -> io::Result<()> {
        let target = [p.0, p.1];
        if self.pos == Some(target) {
            return Ok(());
        }
        let far = self
            .pos
            .is_none_or(|q| distance(q, target) >= self.o.retract_min_travel);
        if far || always {
            self.retract()?;
        }
        writeln!(
            self.w,
            "G0 X{} Y{} F{}",
            p.2,
            p.3,
            Fixed(self.o.travel_speed * 60.0, 0)
        )?;
        self.pos = Some(target);
        Ok(())
    }
}

/// Writes G-code of FDM toolpaths for a Marlin printer.
///
/// Conventions:
/// - Units mm (`G21`), absolute XYZ (`G90`), **relative extrusion** (`M83`), stated once
///   before the start script and again after it (a start template may change them);
///   feed rates `F` in mm/min; X, Y, Z with 3 decimals, E with 5.
/// - The start: a template ([`GcodeScripts::start`]) or the built-in one: heat the bed
///   and the nozzle (`M140`, `M104`), home (`G28`), wait for both (`M190`, `M109`), a
///   prime line along x = 2 mm. The end: a template or the built-in one: retract, lift
///   10 mm, heaters off (`M104 S0`, `M140 S0`), fan off, motors off (`M84`).
/// - X, Y: the layer's (u, v) in mm, shifted so the part's box is centred on the bed
///   ([`bed_placement`]); Z: the layer's top above the part's bottom.
/// - Per layer: `;LAYER:n`, `;Z:`, `;HEIGHT:` comments, a retract and the Z move; the fan
///   on (`M106 S255`) from the second layer. Per path: a travel (`G0`, with a retraction
///   when it is at least [`FdmOptions::retract_min_travel`] long), an unretract, `;TYPE:`
///   (Cura's names: `WALL-OUTER`, `WALL-INNER`, `SKIN`, `FILL`) and `;WIDTH:` when they
///   change, then `G1 X Y E` moves (a loop returns to its first point); the path's
///   [`crate::Toolpath::travel`] segments (joins of sparse infill, inside the part) as
///   `G0` moves without retraction.
/// - Moves between points that print the same are left out.
/// - E of a move: its length (between the coordinates as printed) × the line's
///   cross-section ([`cross_section`] of its width and the layer's height) / the
///   filament's area.
/// - Speeds: [`FdmOptions::first_layer_speed`] on layer 0, [`FdmOptions::print_speed`]
///   above; bridges at [`crate::SupportOptions::bridge_speed`].
/// - Supports (issue 30): `;TYPE:SUPPORT` and `;TYPE:SUPPORT-INTERFACE`; every travel
///   from a part's path to a support's or back retracts, however short. Bridges:
///   `;TYPE:SKIN` then `;BRIDGE` (Cura's marks), E of a round thread
///   ([`crate::process::bridge_cross_section`] of the path's width, the nozzle).
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for a part larger than the bed or options that are not
/// FDM's; [`io::ErrorKind::InvalidData`] for a non-finite number or layers whose Z does
/// not rise; otherwise the error of `w`.
pub fn write_fdm_gcode<W: Write>(
    w: W,
    t: &Toolpaths,
    o: &FdmOptions,
    scripts: &GcodeScripts,
) -> io::Result<()> {
    check_toolpaths(t)?;
    let shift = bed_placement(t, o)?;
    let place = |p: Point2| {
        let ((x, xs), (y, ys)) = (printed(p[0] + shift[0]), printed(p[1] + shift[1]));
        (x, y, xs, ys)
    };
    let filament_area = PI * 0.25 * o.filament * o.filament;
    let filament_used: Real = t
        .layers
        .iter()
        .map(|l| {
            l.paths
                .iter()
                .map(|p| p.length() * path_cross_section(p.role, p.width, l.height))
                .sum::<Real>()
        })
        .sum::<Real>()
        / filament_area;
    let max_z = t.layers.last().map_or(0.0, |l| l.top);
    let first_layer = t.layers.first().map_or(0.0, |l| l.height);
    let value = |name: &str| -> String {
        match name {
            "temperature" => Fixed(o.temperature, 0).to_string(),
            "bed_temperature" => Fixed(o.bed_temperature, 0).to_string(),
            "first_layer_height" => Fixed(first_layer, 3).to_string(),
            "first_layer_speed" => Fixed(o.first_layer_speed, 1).to_string(),
            "nozzle_diameter" => o.nozzle.to_string(),
            "filament_diameter" => o.filament.to_string(),
            "line_width" => Fixed(o.line_width, 3).to_string(),
            "layer_count" => t.layers.len().to_string(),
            "max_z" => Fixed(max_z, 3).to_string(),
            "bed_x" => Fixed(o.bed[0], 1).to_string(),
            "bed_y" => Fixed(o.bed[1], 1).to_string(),
            "print_speed" => Fixed(o.print_speed, 1).to_string(),
            "travel_speed" => Fixed(o.travel_speed, 1).to_string(),
            "retract" => Fixed(o.retract, 3).to_string(),
            "filament_used" => Fixed(filament_used, 1).to_string(),
            _ => String::new(),
        }
    };
    let mut m = Machine {
        w,
        o,
        pos: None,
        retracted: false,
        role: None,
        width: Real::NAN,
        filament_area,
        filament: 0.0,
    };
    let bounds = t.bounds().unwrap_or([[0.0; 2]; 2]);
    writeln!(m.w, ";FLAVOR:Marlin")?;
    writeln!(m.w, ";Generated by mlsslice (process {})", t.process)?;
    writeln!(m.w, ";LAYER_COUNT:{}", t.layers.len())?;
    writeln!(m.w, ";NOZZLE_DIAMETER:{}", o.nozzle)?;
    writeln!(m.w, ";FILAMENT_DIAMETER:{}", o.filament)?;
    writeln!(m.w, ";LINE_WIDTH:{}", Fixed(o.line_width, 3))?;
    writeln!(m.w, ";FILAMENT_USED_MM:{}", Fixed(filament_used, 1))?;
    writeln!(m.w, ";MINX:{}", Fixed(bounds[0][0] + shift[0], 3))?;
    writeln!(m.w, ";MINY:{}", Fixed(bounds[0][1] + shift[1], 3))?;
    writeln!(m.w, ";MINZ:0.000")?;
    writeln!(m.w, ";MAXX:{}", Fixed(bounds[1][0] + shift[0], 3))?;
    writeln!(m.w, ";MAXY:{}", Fixed(bounds[1][1] + shift[1], 3))?;
    writeln!(m.w, ";MAXZ:{}", Fixed(max_z, 3))?;
    writeln!(m.w, "G21 ; millimetres")?;
    writeln!(m.w, "G90 ; absolute positions")?;
    writeln!(m.w, "M83 ; relative extrusion")?;
    writeln!(m.w, "M107 ; fan off")?;
    match &scripts.start {
        Some(start) => {
            writeln!(m.w, ";START (--start-gcode)")?;
            write_script(&mut m.w, &start.render(&value))?;
            writeln!(m.w, "G90 ; absolute positions")?;
            writeln!(m.w, "M83 ; relative extrusion")?;
        }
        None => builtin_start(&mut m.w, o)?,
    }
    writeln!(m.w, "G92 E0")?;
    writeln!(m.w, ";END_START")?;

    for layer in &t.layers {
        let (_, z_text) = printed(layer.top);
        writeln!(m.w, ";LAYER:{}", layer.index)?;
        writeln!(m.w, ";Z:{z_text}")?;
        writeln!(m.w, ";HEIGHT:{}", Fixed(layer.height, 3))?;
        m.retract()?;
        writeln!(m.w, "G0 Z{z_text} F{}", Fixed(o.travel_speed * 60.0, 0))?;
        if layer.index == 1 {
            writeln!(m.w, "M106 S255 ; fan on")?;
        }
        let speed = if layer.index == 0 {
            o.first_layer_speed
        } else {
            o.print_speed
        };
        let f_print = Fixed(speed * 60.0, 0);
        for path in &layer.paths {
            let pts: Vec<(Real, Real, String, String)> =
                path.travelled().into_iter().map(place).collect();
            let Some(first) = pts.first() else { continue };
            if pts.len() < 2 {
                continue;
            }
            // Into or out of a support: retracted, whatever the distance (the travel
            // crosses the gap between support and part).
            let to_or_from_support = m
                .role
                .is_some_and(|r| r.is_support() != path.role.is_support());
            m.travel(first, to_or_from_support)?;
            m.unretract()?;
            if m.role != Some(path.role) {
                writeln!(m.w, ";TYPE:{}", path.role.cura_name())?;
                if path.role == PathRole::Bridge {
                    writeln!(m.w, ";BRIDGE")?;
                }
                m.role = Some(path.role);
            }
            if m.width != path.width {
                writeln!(m.w, ";WIDTH:{}", Fixed(path.width, 3))?;
                m.width = path.width;
            }
            let per_mm = path_cross_section(path.role, path.width, layer.height) / m.filament_area;
            let f_path = if path.role == PathRole::Bridge {
                Fixed(o.support.bridge_speed * 60.0, 0)
            } else {
                f_print
            };
            let mut at = (first.0, first.1);
            let mut with_feed = true;
            for (i, b) in pts[1..].iter().enumerate() {
                // Points that print the same are one point.
                if (b.0, b.1) == at {
                    continue;
                }
                if path.is_travel(i) {
                    // A join inside the part: a move without extrusion, no retraction.
                    writeln!(
                        m.w,
                        "G0 X{} Y{} F{}",
                        b.2,
                        b.3,
                        Fixed(o.travel_speed * 60.0, 0)
                    )?;
                    at = (b.0, b.1);
                    with_feed = true;
                    continue;
                }
                let e = (b.0 - at.0).hypot(b.1 - at.1) * per_mm;
                m.filament += e;
                write!(m.w, "G1 X{} Y{} E{}", b.2, b.3, Fixed(e, 5))?;
                if with_feed {
                    write!(m.w, " F{f_path}")?;
                    with_feed = false;
                }
                writeln!(m.w)?;
                at = (b.0, b.1);
            }
            m.pos = Some([at.0, at.1]);
        }
    }
    writeln!(m.w, ";END")?;
    match &scripts.end {
        Some(end) => {
            writeln!(m.w, ";END_GCODE (--end-gcode)")?;
            write_script(&mut m.w, &end.render(&value))?;
        }
        None => {
            m.retract()?;
            writeln!(m.w, "G0 Z{} F600 ; lift", Fixed(max_z + 10.0, 3))?;
            writeln!(m.w, "M104 S0 ; nozzle heater off")?;
            writeln!(m.w, "M140 S0 ; bed heater off")?;
            writeln!(m.w, "M107 ; fan off")?;
            writeln!(m.w, "M84 ; motors off")?;
        }
    }
    m.w.flush()
}

/// Writes a rendered script, each line ended by one `\n`.
fn write_script<W: Write>(w: &mut W, text: &str) -> io::Result<()> {
    for line in text.lines() {
        writeln!(w, "{}", line.trim_end())?;
    }
    Ok(())
}

/// The built-in Marlin start: heat, home, wait, prime line.
fn builtin_start<W: Write>(w: &mut W, o: &FdmOptions) -> io::Result<()> {
    let bed = Fixed(o.bed_temperature, 0);
    let nozzle = Fixed(o.temperature, 0);
    writeln!(w, "M140 S{bed} ; heat the bed")?;
    writeln!(w, "M104 S{nozzle} ; heat the nozzle")?;
    writeln!(w, "G28 ; home all axes")?;
    writeln!(w, "M190 S{bed} ; wait for the bed")?;
    writeln!(w, "M109 S{nozzle} ; wait for the nozzle")?;
    // A prime line along the bed's left edge, two passes, at 0.3 mm.
    let (y0, y1) = (20.0, (o.bed[1] - 20.0).clamp(40.0, 200.0));
    let e = (y1 - y0) * cross_section(o.line_width, 0.3) / (PI * 0.25 * o.filament * o.filament);
    writeln!(w, "G92 E0")?;
    writeln!(w, "G1 Z2.000 F3000 ; lift")?;
    writeln!(
        w,
        "G1 X2.000 Y{} Z0.300 F5000 ; to the prime line",
        Fixed(y0, 3)
    )?;
    writeln!(
        w,
        "G1 X2.000 Y{} E{} F1500 ; prime",
        Fixed(y1, 3),
        Fixed(e, 5)
    )?;
    writeln!(w, "G1 X2.400 Y{} F5000", Fixed(y1, 3))?;
    writeln!(
        w,
        "G1 X2.400 Y{} E{} F1500 ; prime",
        Fixed(y0, 3),
        Fixed(e, 5)
    )?;
    writeln!(w, "G1 Z2.000 F3000 ; lift")?;
    Ok(())
}

/// Checks that every number of `t` is finite and the layers rise.
///
/// # Errors
/// [`io::ErrorKind::InvalidData`] naming the first bad number.
pub fn check_toolpaths(t: &Toolpaths) -> io::Result<()> {
    let mut prev = Real::NEG_INFINITY;
    for l in &t.layers {
        if !(l.top.is_finite() && l.bottom.is_finite() && l.height.is_finite()) {
            return Err(invalid_data(format!(
                "layer {}: a height is not finite",
                l.index
            )));
        }
        if printed(l.top).0 <= printed(prev).0 {
            return Err(invalid_data(format!(
                "layer {}: Z {:.3} mm does not rise above the previous {prev:.3} mm",
                l.index, l.top
            )));
        }
        prev = l.top;
        for (k, p) in l.paths.iter().enumerate() {
            if !p.width.is_finite() || p.points.iter().flatten().any(|x| !x.is_finite()) {
                return Err(invalid_data(format!(
                    "layer {} path {k}: not finite",
                    l.index
                )));
            }
        }
    }
    Ok(())
}

/// Writes G-code as [`write_fdm_gcode`] does, with Cura's estimate in the header: after
/// `;FLAVOR:Marlin`, `;TIME:` (seconds) and `;Filament used:` (metres) of the moves as
/// written ([`crate::process::estimate_gcode`] under [`QualityOptions::acceleration`] and
/// [`QualityOptions::junction_deviation`]). Skirt and brim loops, if the toolpaths have
/// them ([`crate::process::finish_toolpaths`]), are marked `;TYPE:SKIRT`. Otherwise the
/// program is [`write_fdm_gcode`]'s, byte for byte.
///
/// # Errors
/// As [`write_fdm_gcode`].
pub fn write_fdm_gcode_with<W: Write>(
    mut w: W,
    t: &Toolpaths,
    o: &FdmOptions,
    scripts: &GcodeScripts,
    q: &QualityOptions,
) -> io::Result<()> {
    let mut body = Vec::new();
    write_fdm_gcode(&mut body, t, o, scripts)?;
    let text = String::from_utf8(body).map_err(|e| invalid_data(e.to_string()))?;
    let e = estimate_gcode(&text, q.acceleration, q.junction_deviation);
    let (first, rest) = text.split_once('\n').unwrap_or((&text, ""));
    writeln!(w, "{first}")?;
    w.write_all(e.cura_header().as_bytes())?;
    w.write_all(rest.as_bytes())?;
    w.flush()
}
