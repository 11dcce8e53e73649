//! G-code of the layer perimeters, Marlin/RepRap flavour.

use std::f64::consts::PI;
use std::io::{self, Write};

use mls_core::Real;

use super::{Fixed, check_option, contour_uv, invalid_data, invalid_input};
use crate::model::{LayerFrame, SliceResult};

/// Options of the G-code writer.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct GcodeOptions {
    /// Nozzle diameter, used as the extruded line width, in mm. Default: 0.4.
    pub nozzle_diameter_mm: Real,
    /// Filament diameter in mm. Default: 1.75.
    pub filament_diameter_mm: Real,
    /// Size of one input unit in mm. Default: 1.0.
    pub units_mm: Real,
    /// Speed of extruding moves, mm/s. Default: 40.
    pub print_speed_mm_s: Real,
    /// Speed of travel and Z moves, mm/s. Default: 150.
    pub travel_speed_mm_s: Real,
    /// Filament retracted after each contour, mm; 0 disables retraction. Default: 0.8.
    pub retract_mm: Real,
    /// Speed of retract and unretract moves, mm/s. Default: 35.
    pub retract_speed_mm_s: Real,
    /// Factor on all extrusion. Default: 1.0.
    pub extrusion_multiplier: Real,
    /// Lift during travel moves, mm; 0 disables it. Default: 0.
    pub z_hop_mm: Real,
    /// Where the centre of the part's XY bounding box is put, in mm; `None` keeps the layer
    /// coordinates as they are. Default: `None`.
    pub centre_at_mm: Option<[Real; 2]>,
    /// Offset added to every X, Y after centring, mm. Default: `[0, 0]`.
    pub xy_offset_mm: [Real; 2],
    /// Lift after the last layer, mm; 0 disables it. Default: 5.
    pub end_lift_mm: Real,
    /// Decimals of E. Default: 5.
    pub e_decimals: usize,
}

impl GcodeOptions {
    /// Default of [`GcodeOptions::nozzle_diameter_mm`].
    pub const DEFAULT_NOZZLE_DIAMETER_MM: Real = 0.4;
    /// Default of [`GcodeOptions::filament_diameter_mm`].
    pub const DEFAULT_FILAMENT_DIAMETER_MM: Real = 1.75;
    /// Default of [`GcodeOptions::print_speed_mm_s`].
    pub const DEFAULT_PRINT_SPEED_MM_S: Real = 40.0;
    /// Default of [`GcodeOptions::travel_speed_mm_s`].
    pub const DEFAULT_TRAVEL_SPEED_MM_S: Real = 150.0;
    /// Default of [`GcodeOptions::retract_mm`].
    pub const DEFAULT_RETRACT_MM: Real = 0.8;
    /// Default of [`GcodeOptions::retract_speed_mm_s`].
    pub const DEFAULT_RETRACT_SPEED_MM_S: Real = 35.0;
    /// Default of [`GcodeOptions::end_lift_mm`].
    pub const DEFAULT_END_LIFT_MM: Real = 5.0;
    /// Default of [`GcodeOptions::e_decimals`].
    pub const DEFAULT_E_DECIMALS: usize = 5;
    /// The defaults.
    pub const DEFAULT: Self = Self {
        nozzle_diameter_mm: Self::DEFAULT_NOZZLE_DIAMETER_MM,
        filament_diameter_mm: Self::DEFAULT_FILAMENT_DIAMETER_MM,
        units_mm: 1.0,
        print_speed_mm_s: Self::DEFAULT_PRINT_SPEED_MM_S,
        travel_speed_mm_s: Self::DEFAULT_TRAVEL_SPEED_MM_S,
        retract_mm: Self::DEFAULT_RETRACT_MM,
        retract_speed_mm_s: Self::DEFAULT_RETRACT_SPEED_MM_S,
        extrusion_multiplier: 1.0,
        z_hop_mm: 0.0,
        centre_at_mm: None,
        xy_offset_mm: [0.0, 0.0],
        end_lift_mm: Self::DEFAULT_END_LIFT_MM,
        e_decimals: Self::DEFAULT_E_DECIMALS,
    };

    /// With this nozzle diameter (mm).
    #[must_use]
    pub const fn with_nozzle_diameter_mm(mut self, x: Real) -> Self {
        self.nozzle_diameter_mm = x;
        self
    }

    /// With this filament diameter (mm).
    #[must_use]
    pub const fn with_filament_diameter_mm(mut self, x: Real) -> Self {
        self.filament_diameter_mm = x;
        self
    }

    /// With this unit size (mm per input unit).
    #[must_use]
    pub const fn with_units_mm(mut self, x: Real) -> Self {
        self.units_mm = x;
        self
    }

    /// With this print speed (mm/s).
    #[must_use]
    pub const fn with_print_speed_mm_s(mut self, x: Real) -> Self {
        self.print_speed_mm_s = x;
        self
    }

    /// With this travel speed (mm/s).
    #[must_use]
    pub const fn with_travel_speed_mm_s(mut self, x: Real) -> Self {
        self.travel_speed_mm_s = x;
        self
    }

    /// With this retraction length (mm, 0 for none).
    #[must_use]
    pub const fn with_retract_mm(mut self, x: Real) -> Self {
        self.retract_mm = x;
        self
    }

    /// With this retraction speed (mm/s).
    #[must_use]
    pub const fn with_retract_speed_mm_s(mut self, x: Real) -> Self {
        self.retract_speed_mm_s = x;
        self
    }

    /// With this extrusion multiplier.
    #[must_use]
    pub const fn with_extrusion_multiplier(mut self, x: Real) -> Self {
        self.extrusion_multiplier = x;
        self
    }

    /// With this z-hop (mm, 0 for none).
    #[must_use]
    pub const fn with_z_hop_mm(mut self, x: Real) -> Self {
        self.z_hop_mm = x;
        self
    }

    /// Centring the part's XY box at this point (mm), or not.
    #[must_use]
    pub const fn with_centre_at_mm(mut self, x: Option<[Real; 2]>) -> Self {
        self.centre_at_mm = x;
        self
    }

    /// With this XY offset (mm).
    #[must_use]
    pub const fn with_xy_offset_mm(mut self, x: [Real; 2]) -> Self {
        self.xy_offset_mm = x;
        self
    }

    /// With this final lift (mm, 0 for none).
    #[must_use]
    pub const fn with_end_lift_mm(mut self, x: Real) -> Self {
        self.end_lift_mm = x;
        self
    }

    /// With this many decimals of E.
    #[must_use]
    pub const fn with_e_decimals(mut self, x: usize) -> Self {
        self.e_decimals = x;
        self
    }

    fn validate(&self) -> io::Result<()> {
        check_option("nozzle_diameter_mm", self.nozzle_diameter_mm, false)?;
        check_option("filament_diameter_mm", self.filament_diameter_mm, false)?;
        check_option("units_mm", self.units_mm, false)?;
        check_option("print_speed_mm_s", self.print_speed_mm_s, false)?;
        check_option("travel_speed_mm_s", self.travel_speed_mm_s, false)?;
        check_option("retract_mm", self.retract_mm, true)?;
        check_option("retract_speed_mm_s", self.retract_speed_mm_s, false)?;
        check_option("extrusion_multiplier", self.extrusion_multiplier, false)?;
        check_option("z_hop_mm", self.z_hop_mm, true)?;
        check_option("end_lift_mm", self.end_lift_mm, true)?;
        let finite = |v: [Real; 2]| v.iter().all(|x| x.is_finite());
        if !finite(self.xy_offset_mm) || !self.centre_at_mm.is_none_or(finite) {
            return Err(invalid_input("G-code offsets must be finite".to_owned()));
        }
        if !(1..=12).contains(&self.e_decimals) {
            return Err(invalid_input(
                "G-code e_decimals must be 1 to 12".to_owned(),
            ));
        }
        Ok(())
    }
}

impl Default for GcodeOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// A coordinate rounded as it is printed (3 decimals), with its text.
fn printed(x: Real) -> (Real, String) {
    let s = Fixed(x, 3).to_string();
    (s.parse().unwrap_or(x), s)
}

/// Writes G-code of the perimeters of `r`.
///
/// Every contour becomes one extruded perimeter line of [`GcodeOptions::nozzle_diameter_mm`]
/// width; there is no infill, no heating and no homing (put those in your printer's start
/// script). Conventions:
/// - Units mm (`G21`), absolute positions (`G90`), absolute extrusion (`M82`), `G92 E0`
///   once at the start. Feed rates `F` are in mm/min.
/// - X, Y are the layer frame's (u, v) coordinates ([`crate::LayerFrame::to_layer`]) times
///   [`GcodeOptions::units_mm`], then moved by [`GcodeOptions::centre_at_mm`] (if set) and
///   [`GcodeOptions::xy_offset_mm`].
/// - Z of layer n is (top_n − lowest bottom) × `units_mm`: the part starts on the bed and
///   the first layer prints at Z = its thickness. Z must grow strictly from layer to layer.
/// - Per layer: `;LAYER:n`, `;Z:`/`;HEIGHT:` comments, `G1 Z… F…`. Per contour: an optional
///   z-hop, a travel `G0 X Y` to its first point, an unretract (except before the very
///   first contour, which starts unretracted), `G1 X Y E` moves along it (a closed contour
///   returns to its first point), and a retract.
/// - E accumulates the filament length: for each segment, its length × nozzle width ×
///   layer thickness / (π (filament_d / 2)²) × [`GcodeOptions::extrusion_multiplier`]. The
///   length is the one between the coordinates as printed (3 decimals), so the file is
///   consistent in itself.
/// - Numbers have fixed decimals: X, Y, Z 3; E [`GcodeOptions::e_decimals`]; F 0.
/// - Contours with fewer than two points are skipped.
///
/// # Errors
/// [`io::ErrorKind::InvalidData`] for a non-finite number or zero axis in `r`, or layers
/// whose Z does not grow strictly; [`io::ErrorKind::InvalidInput`] for bad options;
/// otherwise the error of `w`.
pub fn write_gcode<W: Write>(mut w: W, r: &SliceResult, o: &GcodeOptions) -> io::Result<()> {
    super::check_result(r)?;
    o.validate()?;
    let frame = LayerFrame::from_axis(r.axis);
    let mm = o.units_mm;
    let base = r
        .layers
        .iter()
        .map(|l| l.bottom)
        .reduce(Real::min)
        .unwrap_or(0.0);

    // Z per layer, checked before anything is written.
    let zs: Vec<Real> = r.layers.iter().map(|l| (l.top - base) * mm).collect();
    let mut prev = 0.0;
    for (layer, &z) in r.layers.iter().zip(&zs) {
        let zp = printed(z).0;
        if zp <= prev {
            return Err(invalid_data(format!(
                "layer {}: Z {z:.3} mm does not rise above the previous {prev:.3} mm",
                layer.index
            )));
        }
        prev = zp;
    }

    // XY placement.
    let [lo, hi] = super::uv_bounds(&frame, r).unwrap_or([[0.0; 2]; 2]);
    let mut shift = o.xy_offset_mm;
    if let Some(c) = o.centre_at_mm {
        for k in 0..2 {
            shift[k] += c[k] - 0.5 * (lo[k] + hi[k]) * mm;
        }
    }
    let place = |p: [Real; 2]| [p[0] * mm + shift[0], p[1] * mm + shift[1]];

    let f_print = Fixed(o.print_speed_mm_s * 60.0, 0);
    let f_travel = Fixed(o.travel_speed_mm_s * 60.0, 0);
    let f_retract = Fixed(o.retract_speed_mm_s * 60.0, 0);
    let filament_area = PI * (0.5 * o.filament_diameter_mm).powi(2);
    let ed = o.e_decimals;
    let z_top = zs.last().copied().unwrap_or(0.0);

    writeln!(w, ";FLAVOR:Marlin")?;
    writeln!(w, ";Generated by mlsslice")?;
    writeln!(w, ";LAYER_COUNT:{}", r.layers.len())?;
    writeln!(w, ";NOZZLE_DIAMETER:{}", o.nozzle_diameter_mm)?;
    writeln!(w, ";FILAMENT_DIAMETER:{}", o.filament_diameter_mm)?;
    let [b0, b1] = [place(lo), place(hi)];
    writeln!(w, ";MINX:{}", Fixed(b0[0], 3))?;
    writeln!(w, ";MINY:{}", Fixed(b0[1], 3))?;
    writeln!(w, ";MINZ:0.000")?;
    writeln!(w, ";MAXX:{}", Fixed(b1[0], 3))?;
    writeln!(w, ";MAXY:{}", Fixed(b1[1], 3))?;
    writeln!(w, ";MAXZ:{}", Fixed(z_top, 3))?;
    writeln!(w, "G21 ; millimetres")?;
    writeln!(w, "G90 ; absolute positions")?;
    writeln!(w, "M82 ; absolute extrusion")?;
    writeln!(w, "M107 ; fan off")?;
    writeln!(w, "G92 E0")?;

    let mut e = 0.0; // filament pushed so far
    let mut retracted = false;
    for (layer, &z) in r.layers.iter().zip(&zs) {
        let (_, z_text) = printed(z);
        let flow =
            o.nozzle_diameter_mm * layer.thickness * mm / filament_area * o.extrusion_multiplier;
        writeln!(w, ";LAYER:{}", layer.index)?;
        writeln!(w, ";Z:{z_text}")?;
        writeln!(w, ";HEIGHT:{}", Fixed(layer.thickness * mm, 3))?;
        writeln!(w, "G1 Z{z_text} F{f_travel}")?;
        for (k, c) in layer.contours.iter().enumerate() {
            let uv = contour_uv(&frame, c);
            if uv.len() < 2 {
                continue;
            }
            let kind = match (c.closed, c.hole) {
                (true, false) => "outer",
                (true, true) => "hole",
                (false, _) => "open",
            };
            writeln!(w, ";TYPE:WALL-OUTER")?;
            writeln!(w, ";CONTOUR:{k} {kind}")?;
            let mut path: Vec<(Real, Real, String, String)> = uv
                .iter()
                .map(|&p| {
                    let [x, y] = place(p);
                    let ((xr, xs), (yr, ys)) = (printed(x), printed(y));
                    (xr, yr, xs, ys)
                })
                .collect();
            if c.closed {
                path.push(path[0].clone());
            }
            let hop = o.z_hop_mm > 0.0;
            if hop {
                writeln!(w, "G0 Z{} F{f_travel}", Fixed(z + o.z_hop_mm, 3))?;
            }
            writeln!(w, "G0 X{} Y{} F{f_travel}", path[0].2, path[0].3)?;
            if hop {
                writeln!(w, "G0 Z{z_text} F{f_travel}")?;
            }
            if retracted {
                writeln!(w, "G1 E{} F{f_retract} ; unretract", Fixed(e, ed))?;
                retracted = false;
            }
            for (i, pair) in path.windows(2).enumerate() {
                let (a, b) = (&pair[0], &pair[1]);
                e += (b.0 - a.0).hypot(b.1 - a.1) * flow;
                write!(w, "G1 X{} Y{} E{}", b.2, b.3, Fixed(e, ed))?;
                if i == 0 {
                    write!(w, " F{f_print}")?;
                }
                writeln!(w)?;
            }
            if o.retract_mm > 0.0 {
                writeln!(
                    w,
                    "G1 E{} F{f_retract} ; retract",
                    Fixed(e - o.retract_mm, ed)
                )?;
                retracted = true;
            }
        }
    }
    writeln!(w, ";END")?;
    if o.end_lift_mm > 0.0 {
        writeln!(w, "G0 Z{} F{f_travel}", Fixed(z_top + o.end_lift_mm, 3))?;
    }
    writeln!(w, "M107 ; fan off")?;
    writeln!(w, "M84 ; motors off")?;
    w.flush()
}
