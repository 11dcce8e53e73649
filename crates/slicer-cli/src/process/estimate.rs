//! Print time and filament of a G-code program, as a Marlin printer runs it: every move a
//! block of the trapezoid planner (accelerate, cruise at its feed rate, decelerate), the
//! speed at each junction bounded by Marlin's junction deviation and by what the
//! acceleration allows over the blocks ahead (the planner's backward and forward passes).
//! Travels, retractions (extruder-only moves) and dwells (`G4`) count; heating and homing
//! do not.
//!
//! [`estimate_gcode`] reads the program's text, so the figure is that of the moves as
//! written; [`estimate`] writes FDM toolpaths with [`crate::write_fdm_gcode`] and reads
//! them. The result is Cura's header ([`PrintEstimate::cura_header`]: `;TIME:`,
//! `;Filament used:`).

use std::io;

use mls_core::Real;

use super::limits::FdmOptions;
use super::toolpath::Toolpaths;

/// What a program takes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PrintEstimate {
    /// Time of the moves and dwells, s.
    pub seconds: Real,
    /// The same without acceleration (every move at its feed rate), s: a lower bound.
    pub seconds_at_feed_rates: Real,
    /// Of [`PrintEstimate::seconds`], the moves without extrusion (travels, Z moves), s.
    pub travel_seconds: Real,
    /// Of [`PrintEstimate::seconds`], the extruder-only moves (retractions, unretractions),
    /// s.
    pub retract_seconds: Real,
    /// Filament pushed (net E of the program), mm.
    pub filament_mm: Real,
    /// Moves planned (motion blocks of non-zero length).
    pub moves: usize,
}

impl PrintEstimate {
    /// The filament's weight, g, for a filament `diameter` mm thick of `density` g/cm³.
    #[must_use]
    pub fn filament_g(&self, diameter: Real, density: Real) -> Real {
        let area = std::f64::consts::PI * 0.25 * diameter * diameter;
        self.filament_mm * area * density / 1000.0
    }

    /// Cura's header lines: `;TIME:` whole seconds and `;Filament used:` metres (5
    /// decimals), each ended by `\n`.
    #[must_use]
    pub fn cura_header(&self) -> String {
        format!(
            ";TIME:{:.0}\n;Filament used: {:.5}m\n",
            self.seconds.round(),
            self.filament_mm / 1000.0
        )
    }
}

/// One motion block of the planner.
#[derive(Debug, Clone, Copy)]
struct Block {
    /// Length, mm (XYZ, or E for an extruder-only move).
    length: Real,
    /// Its feed rate, mm/s.
    speed: Real,
    /// Unit direction in XYZ (zero for an extruder-only move).
    dir: [Real; 3],
    /// Whether it extrudes (or retracts) filament.
    extrudes: bool,
    /// Largest speed at its start: junction and feed rates, mm/s.
    max_entry: Real,
    /// Planned speed at its start, mm/s.
    entry: Real,
}

/// Time of a block from `v0` to `v1` cruising at most at `v`, under acceleration `a`.
fn trapezoid(length: Real, v0: Real, v1: Real, v: Real, a: Real) -> Real {
    let v = v.max(v0).max(v1);
    let accel = (v * v - v0 * v0) / (2.0 * a);
    let decel = (v * v - v1 * v1) / (2.0 * a);
    if accel + decel <= length {
        (v - v0) / a + (v - v1) / a + (length - accel - decel) / v
    } else {
        // A triangle: the peak where acceleration and deceleration meet.
        let peak = (a * length + 0.5 * (v0 * v0 + v1 * v1)).sqrt();
        (peak - v0).max(0.0) / a + (peak - v1).max(0.0) / a
    }
}

/// The largest junction speed between blocks of directions `a` and `b` (Marlin's
/// junction deviation `jd` under acceleration `accel`).
fn junction_speed(a: [Real; 3], b: [Real; 3], accel: Real, jd: Real) -> Real {
    let zero = |d: [Real; 3]| d.iter().all(|&x| x == 0.0);
    if zero(a) || zero(b) {
        return 0.0;
    }
    let cos = -(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
    if cos > 0.999_999 {
        // Reversal: stop.
        return 0.0;
    }
    if cos < -0.999_999 {
        // Straight on.
        return Real::INFINITY;
    }
    let sin_half = (0.5 * (1.0 - cos)).sqrt();
    (accel * jd * sin_half / (1.0 - sin_half)).sqrt()
}

/// The parsed state of a program being read.
struct Reader {
    pos: [Real; 3],
    e: Real,
    absolute: bool,
    absolute_e: bool,
    feed: Real,
    filament: Real,
    dwell: Real,
    blocks: Vec<Block>,
}

impl Reader {
    fn line(&mut self, line: &str) {
        let code = line.split(';').next().unwrap_or("").trim();
        let mut words = code.split_whitespace();
        let Some(cmd) = words.next() else { return };
        let value = |letter: char| -> Option<Real> {
            code.split_whitespace()
                .skip(1)
                .find(|w| w.starts_with(letter) || w.starts_with(letter.to_ascii_lowercase()))
                .and_then(|w| w.get(1..)?.parse::<Real>().ok())
                .filter(|v| v.is_finite())
        };
        match cmd.to_ascii_uppercase().as_str() {
            "G90" => self.absolute = true,
            "G91" => self.absolute = false,
            "M82" => self.absolute_e = true,
            "M83" => self.absolute_e = false,
            "G92" => {
                if let Some(e) = value('E') {
                    self.e = e;
                }
                for (k, c) in ['X', 'Y', 'Z'].into_iter().enumerate() {
                    if let Some(v) = value(c) {
                        self.pos[k] = v;
                    }
                }
            }
            "G4" => {
                self.dwell += value('P').map_or(0.0, |p| p / 1000.0) + value('S').unwrap_or(0.0);
            }
            "G28" => self.pos = [0.0; 3],
            "G0" | "G1" => {
                if let Some(f) = value('F').filter(|&f| f > 0.0) {
                    self.feed = f / 60.0;
                }
                let mut to = self.pos;
                for (k, c) in ['X', 'Y', 'Z'].into_iter().enumerate() {
                    if let Some(v) = value(c) {
                        to[k] = if self.absolute { v } else { self.pos[k] + v };
                    }
                }
                let de = match value('E') {
                    Some(e) if self.absolute_e => {
                        let d = e - self.e;
                        self.e = e;
                        d
                    }
                    Some(e) => e,
                    None => 0.0,
                };
                self.filament += de;
                let d = [
                    to[0] - self.pos[0],
                    to[1] - self.pos[1],
                    to[2] - self.pos[2],
                ];
                let xyz = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                self.pos = to;
                let (length, dir) = if xyz > 0.0 {
                    (xyz, [d[0] / xyz, d[1] / xyz, d[2] / xyz])
                } else {
                    (de.abs(), [0.0; 3])
                };
                if length > 0.0 && self.feed > 0.0 {
                    self.blocks.push(Block {
                        length,
                        speed: self.feed,
                        dir,
                        extrudes: de != 0.0,
                        max_entry: 0.0,
                        entry: 0.0,
                    });
                }
            }
            _ => {}
        }
    }
}

/// The print estimate of a G-code program (see the module docs), under `acceleration`
/// mm/s² and a junction deviation of `junction_deviation` mm (Marlin's default 0.013).
/// Feed rates start at 0 (a move before any `F` is not counted); unknown commands are
/// skipped.
///
/// ```
/// use mls_slicer::estimate_gcode;
///
/// // 100 mm at 50 mm/s: 1.25 mm to speed up and 1.25 mm to stop at 1000 mm/s².
/// let e = estimate_gcode("M83\nG1 X100 E5 F3000\n", 1000.0, 0.013);
/// assert!((e.seconds - (0.1 + 97.5 / 50.0)).abs() < 1e-9);
/// assert!((e.filament_mm - 5.0).abs() < 1e-12);
/// assert!(e.cura_header().starts_with(";TIME:2\n"));
/// ```
#[must_use]
pub fn estimate_gcode(text: &str, acceleration: Real, junction_deviation: Real) -> PrintEstimate {
    let mut r = Reader {
        pos: [0.0; 3],
        e: 0.0,
        absolute: true,
        absolute_e: true,
        feed: 0.0,
        filament: 0.0,
        dwell: 0.0,
        blocks: Vec::new(),
    };
    for line in text.lines() {
        r.line(line);
    }
    let a = if acceleration > 0.0 && acceleration.is_finite() {
        acceleration
    } else {
        Real::INFINITY
    };
    let jd = junction_deviation.max(0.0);
    let blocks = &mut r.blocks;
    // Junction limits.
    let mut prev: Option<Block> = None;
    for b in blocks.iter_mut() {
        b.max_entry = prev.map_or(0.0, |p| {
            junction_speed(p.dir, b.dir, a, jd)
                .min(p.speed)
                .min(b.speed)
        });
        prev = Some(*b);
    }
    // Backward pass: each block must be able to slow down to the next one's entry (and
    // the last to a stop).
    let mut next_entry: Real = 0.0;
    for b in blocks.iter_mut().rev() {
        b.entry = b
            .max_entry
            .min((next_entry * next_entry + 2.0 * a * b.length).sqrt());
        next_entry = b.entry;
    }
    // Forward pass: and to speed up to it from the previous entry.
    let mut seconds = r.dwell;
    let mut at_feed = r.dwell;
    let (mut travel_seconds, mut retract_seconds) = (0.0, 0.0);
    for k in 0..blocks.len() {
        let b = blocks[k];
        let reachable = (b.entry * b.entry + 2.0 * a * b.length).sqrt();
        let exit = match blocks.get_mut(k + 1) {
            Some(n) => {
                n.entry = n.entry.min(reachable);
                n.entry
            }
            None => 0.0,
        };
        let dt = if a.is_finite() {
            trapezoid(b.length, b.entry, exit, b.speed, a)
        } else {
            b.length / b.speed
        };
        seconds += dt;
        if b.dir == [0.0; 3] {
            retract_seconds += dt;
        } else if !b.extrudes {
            travel_seconds += dt;
        }
        at_feed += b.length / b.speed;
    }
    PrintEstimate {
        seconds,
        seconds_at_feed_rates: at_feed,
        travel_seconds,
        retract_seconds,
        filament_mm: r.filament,
        moves: r.blocks.len(),
    }
}

/// The print estimate of FDM toolpaths as [`crate::write_fdm_gcode`] writes them with the
/// built-in scripts.
///
/// # Errors
/// As [`crate::write_fdm_gcode`] (a part larger than the bed, non-finite data).
pub fn estimate(
    t: &Toolpaths,
    o: &FdmOptions,
    acceleration: Real,
    junction_deviation: Real,
) -> io::Result<PrintEstimate> {
    let mut text = Vec::new();
    crate::write_fdm_gcode(&mut text, t, o, &crate::GcodeScripts::default())?;
    Ok(estimate_gcode(
        &String::from_utf8_lossy(&text),
        acceleration,
        junction_deviation,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_move_cruises_and_a_short_one_never_reaches_its_feed_rate() {
        // 100 mm at 50 mm/s under 1000 mm/s²: 2 × 0.05 s ramps over 1.25 mm each.
        let e = estimate_gcode("G1 X100 F3000\n", 1000.0, 0.013);
        let expected = 2.0 * 0.05 + (100.0 - 2.5) / 50.0;
        assert!((e.seconds - expected).abs() < 1e-12, "{}", e.seconds);
        assert!((e.seconds_at_feed_rates - 2.0).abs() < 1e-12);
        // 1 mm: a triangle to √(1000 · 1) mm/s.
        let e = estimate_gcode("G1 X1 F3000\n", 1000.0, 0.013);
        assert!((e.seconds - 2.0 * 1000.0_f64.sqrt() / 1000.0).abs() < 1e-12);
    }

    #[test]
    fn straight_junctions_keep_the_speed_and_reversals_stop() {
        let straight = estimate_gcode("G1 X50 F3000\nG1 X100\n", 1000.0, 0.013);
        let one = estimate_gcode("G1 X100 F3000\n", 1000.0, 0.013);
        assert!((straight.seconds - one.seconds).abs() < 1e-12);
        let back = estimate_gcode("G1 X50 F3000\nG1 X0\n", 1000.0, 0.013);
        assert!(
            (back.seconds - 2.0 * estimate_gcode("G1 X50 F3000\n", 1000.0, 0.013).seconds).abs()
                < 1e-12
        );
        // A right angle slows down: between the two.
        let corner = estimate_gcode("G1 X50 F3000\nG1 Y50\n", 1000.0, 0.013);
        assert!(corner.seconds > straight.seconds && corner.seconds < back.seconds);
    }

    #[test]
    fn filament_retractions_and_dwells() {
        let text = "M83\nG1 X10 E1.5 F1200\nG1 E-0.8 F2400 ; retract\nG0 X20 F6000\n\
                    G1 E0.8 F2400\nG4 P500\nG1 X30 E1.5 F1200\n";
        let e = estimate_gcode(text, 1000.0, 0.013);
        assert!((e.filament_mm - 3.0).abs() < 1e-12);
        assert_eq!(e.moves, 5);
        // Absolute E with a reset counts the same.
        let abs = "M82\nG92 E0\nG1 X10 E1.5 F1200\nG92 E0\nG1 X20 E1.5\n";
        assert!((estimate_gcode(abs, 1000.0, 0.013).filament_mm - 3.0).abs() < 1e-12);
        assert!(e.seconds > 0.5 + 20.0 / 20.0);
        assert_eq!(
            e.cura_header(),
            format!(";TIME:{:.0}\n;Filament used: 0.00300m\n", e.seconds.round())
        );
        assert!((e.filament_g(1.75, 1.24) - 3.0 * 2.405_281_875 * 1.24 / 1000.0).abs() < 1e-6);
    }
}
