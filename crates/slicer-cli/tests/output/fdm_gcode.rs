//! A strict checker of the FDM G-code, written from Marlin's conventions, on the writer's
//! output: every line parsed, only known commands and words, relative E declared before
//! any E, temperatures set (and waited for) before the first extrusion, homing before any
//! move, retractions balanced, layers in order with rising Z, Cura's `;TYPE:` names, and
//! the filament the file pushes equal to the toolpaths' volume.

use std::collections::BTreeMap;
use std::f64::consts::PI;

use mls_slicer::{
    FdmOptions, GcodeScripts, GcodeTemplate, MachineSettings, ProcessKind, ProcessOptions,
    QualityOptions, SliceSettings, Toolpaths, contour_toolpaths, estimate_gcode, finish_toolpaths,
    toolpaths, write_fdm_gcode, write_fdm_gcode_with,
};

use crate::fixture::sample;

/// What the checker found.
#[derive(Debug, Default)]
pub(crate) struct Checked {
    layers: Vec<f64>,
    /// Filament pushed by extruding moves of the part (after `;END_START`), mm.
    part_filament: f64,
    extrusions: usize,
    retractions: usize,
    types: Vec<String>,
}

fn fdm_options() -> FdmOptions {
    let opts = SliceSettings::default()
        .with_process(ProcessKind::Fdm)
        .resolve_for(0.75, 0.1)
        .unwrap();
    match opts.process {
        ProcessOptions::Fdm(o) => o,
        other => panic!("{other:?}"),
    }
}

fn sample_toolpaths(o: &FdmOptions) -> Toolpaths {
    toolpaths(&sample(), &ProcessOptions::Fdm(*o), 1.0).unwrap()
}

/// Checks a program; returns what it found or the first broken rule with its line.
#[allow(clippy::too_many_lines)]
pub(crate) fn check(text: &str) -> Result<Checked, String> {
    let known: BTreeMap<&str, &str> = [
        ("G0", "XYZEF"),
        ("G1", "XYZEF"),
        ("G21", ""),
        ("G28", "XYZ"),
        ("G90", ""),
        ("G92", "E"),
        ("M82", ""),
        ("M83", ""),
        ("M84", ""),
        ("M104", "S"),
        ("M106", "S"),
        ("M107", ""),
        ("M109", "S"),
        ("M140", "S"),
        ("M190", "S"),
    ]
    .into_iter()
    .collect();
    let mut c = Checked::default();
    let (mut mm, mut absolute, mut relative_e, mut homed) = (false, false, None::<bool>, false);
    let (mut nozzle_set, mut nozzle_waited, mut bed_set) = (false, false, false);
    let mut in_part = false;
    let mut z = f64::NAN;
    let mut retracted: Option<f64> = None;
    let mut layer_z: Option<f64> = None;
    for (no, raw) in text.lines().enumerate() {
        let fail = |m: &str| format!("line {}: {m}: {raw:?}", no + 1);
        let (code, comment) = match raw.split_once(';') {
            Some((a, b)) => (a.trim(), Some(b)),
            None => (raw.trim(), None),
        };
        if code.is_empty() {
            let comment = comment.ok_or_else(|| fail("blank line"))?;
            if comment == "END_START" {
                in_part = true;
            } else if let Some(n) = comment.strip_prefix("LAYER:") {
                let n: usize = n.parse().map_err(|_| fail("bad layer number"))?;
                if n != c.layers.len() {
                    return Err(fail("layer out of order"));
                }
                c.layers.push(f64::NAN);
                layer_z = None;
            } else if let Some(t) = comment.strip_prefix("TYPE:") {
                if ![
                    "WALL-OUTER",
                    "WALL-INNER",
                    "SKIN",
                    "FILL",
                    "SKIRT",
                    "SUPPORT",
                    "SUPPORT-INTERFACE",
                ]
                .contains(&t)
                {
                    return Err(fail("unknown ;TYPE:"));
                }
                c.types.push(t.to_owned());
            } else if let Some(w) = comment.strip_prefix("WIDTH:") {
                let w: f64 = w.parse().map_err(|_| fail("bad width"))?;
                if !(w > 0.0) {
                    return Err(fail("width must be positive"));
                }
            }
            continue;
        }
        let mut words = code.split_whitespace();
        let cmd = words.next().ok_or_else(|| fail("no command"))?;
        let allowed = known.get(cmd).ok_or_else(|| fail("unknown command"))?;
        let mut p: BTreeMap<char, f64> = BTreeMap::new();
        for w in words {
            let letter = w.chars().next().ok_or_else(|| fail("empty word"))?;
            if !allowed.contains(letter) {
                return Err(fail("word not allowed for the command"));
            }
            let v: f64 = w[1..].parse().map_err(|_| fail("bad number"))?;
            if !v.is_finite() {
                return Err(fail("non-finite number"));
            }
            p.insert(letter, v);
        }
        match cmd {
            "G21" => mm = true,
            "G90" => absolute = true,
            "M82" => relative_e = Some(false),
            "M83" => relative_e = Some(true),
            "G28" => homed = true,
            "M104" | "M109" if p.get(&'S').is_some_and(|&s| s > 0.0) => {
                nozzle_set = true;
                nozzle_waited |= cmd == "M109";
            }
            "M140" | "M190" => bed_set = true,
            "G92" if p.get(&'E') != Some(&0.0) => return Err(fail("only G92 E0")),
            "G0" | "G1" => {
                if !(mm && absolute) {
                    return Err(fail("move before G21/G90"));
                }
                if !homed {
                    return Err(fail("move before homing"));
                }
                if let Some(&nz) = p.get(&'Z') {
                    z = nz;
                }
                let xy = p.contains_key(&'X') || p.contains_key(&'Y');
                if let Some(&e) = p.get(&'E') {
                    if relative_e != Some(true) {
                        return Err(fail("E before M83 (relative extrusion)"));
                    }
                    if !xy {
                        // Retract (negative) or unretract (positive, the same amount).
                        if e < 0.0 {
                            if retracted.is_some() {
                                return Err(fail("retracted twice"));
                            }
                            retracted = Some(-e);
                            c.retractions += 1;
                        } else if retracted.is_some_and(|r| (r - e).abs() < 1e-9) {
                            retracted = None;
                        } else {
                            return Err(fail("unretract does not match the retract"));
                        }
                    } else if e > 0.0 {
                        if retracted.is_some() {
                            return Err(fail("extrusion while retracted"));
                        }
                        if !(nozzle_set && nozzle_waited && bed_set) {
                            return Err(fail(
                                "extrusion before the temperatures are set and reached",
                            ));
                        }
                        if in_part {
                            c.part_filament += e;
                            c.extrusions += 1;
                            // All of a layer's extrusion at its Z.
                            match layer_z {
                                None => layer_z = Some(z),
                                Some(lz) if (lz - z).abs() > 1e-9 => {
                                    return Err(fail("extrusion off the layer's Z"));
                                }
                                _ => {}
                            }
                            if let Some(last) = c.layers.last_mut() {
                                *last = z;
                            }
                        }
                    } else if e < 0.0 {
                        return Err(fail("negative E on a move"));
                    }
                }
            }
            _ => {}
        }
    }
    // Heights increase from layer to layer.
    for w in c.layers.windows(2) {
        if !(w[1] > w[0]) {
            return Err(format!("layer heights do not rise: {} then {}", w[0], w[1]));
        }
    }
    Ok(c)
}

#[test]
fn the_fdm_gcode_passes_the_checker_and_deposits_the_toolpaths_volume() {
    let o = fdm_options();
    let t = sample_toolpaths(&o);
    let mut out = Vec::new();
    write_fdm_gcode(&mut out, &t, &o, &GcodeScripts::default()).unwrap();
    let text = String::from_utf8(out).unwrap();
    let c = check(&text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(c.layers.len(), 3);
    for (got, l) in c.layers.iter().zip(&t.layers) {
        assert!((got - l.top).abs() < 1e-3, "{got} vs {}", l.top);
    }
    assert!(c.retractions > 0);
    for role in ["WALL-OUTER", "WALL-INNER", "SKIN"] {
        assert!(
            c.types.iter().any(|t| t == role),
            "no {role}: {:?}",
            c.types
        );
    }
    // The filament is the toolpaths' volume: length × ((w − h) h + π h²/4) / filament area
    // (a bridge: a round thread, π w²/4, PrusaSlicer's bridge flow).
    let volume: f64 = t
        .layers
        .iter()
        .flat_map(|l| l.paths.iter().map(move |p| (l.height, p)))
        .map(|(h, p)| {
            let section = if p.role == mls_slicer::PathRole::Bridge {
                PI * p.width * p.width / 4.0
            } else {
                (p.width - h) * h + PI * h * h / 4.0
            };
            p.length() * section
        })
        .sum();
    let filament = volume / (PI * 0.25 * o.filament * o.filament);
    assert!(
        (c.part_filament - filament).abs() < 1e-3 * filament,
        "{} vs {filament}",
        c.part_filament
    );
    assert!(text.contains("M109 S210") && text.contains("M190 S60") && text.contains("G28"));
}

#[test]
fn templates_replace_the_start_and_end() {
    let o = fdm_options();
    let t = sample_toolpaths(&o);
    let start = GcodeTemplate::parse(
        "M140 S{bed_temperature}\nM104 S{temperature}\nG28\nM190 S{bed_temperature}\nM109 S{temperature}\n; first layer {first_layer_height} mm, {layer_count} layers\n",
    )
    .unwrap();
    let end = GcodeTemplate::parse("M104 S0\nM140 S0\nM84\n").unwrap();
    let mut out = Vec::new();
    write_fdm_gcode(
        &mut out,
        &t,
        &o,
        &GcodeScripts::default()
            .with_start(Some(start))
            .with_end(Some(end)),
    )
    .unwrap();
    let text = String::from_utf8(out).unwrap();
    check(&text).unwrap_or_else(|e| panic!("{e}"));
    assert!(text.contains("; first layer 0.250 mm, 3 layers"), "{text}");
    assert!(!text.contains("prime"), "the built-in start was replaced");
    assert!(text.trim_end().ends_with("M84"));
}

#[test]
fn a_start_without_heating_fails_the_checker() {
    let o = fdm_options();
    let t = sample_toolpaths(&o);
    let start = GcodeTemplate::parse("G28\n").unwrap();
    let mut out = Vec::new();
    write_fdm_gcode(
        &mut out,
        &t,
        &o,
        &GcodeScripts::default().with_start(Some(start)),
    )
    .unwrap();
    let err = check(&String::from_utf8(out).unwrap()).unwrap_err();
    assert!(err.contains("temperatures"), "{err}");
}

#[test]
fn a_part_larger_than_the_bed_is_refused() {
    let mut o = fdm_options();
    o.bed = [12.0, 12.0];
    let t = sample_toolpaths(&o);
    let err = write_fdm_gcode(Vec::new(), &t, &o, &GcodeScripts::default()).unwrap_err();
    assert_eq!(err.kind(), std::io::ErrorKind::InvalidInput);
    assert!(err.to_string().contains("bed_size"), "{err}");
}

#[test]
fn contours_as_gcode_are_one_perimeter_per_contour_through_the_fdm_writer() {
    // The contours process writes G-code with the one G-code writer: each closed contour
    // one WALL-OUTER loop of the line width, each layer at its top, the filament the
    // loops' volume.
    let r = sample();
    let o = MachineSettings::default().fdm_options();
    let t = contour_toolpaths(&r, 1.0, o.line_width);
    let mut out = Vec::new();
    write_fdm_gcode(&mut out, &t, &o, &GcodeScripts::default()).unwrap();
    let text = String::from_utf8(out).unwrap();
    assert!(text.contains(";Generated by mlsslice (process contours)"));
    let c = check(&text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(c.layers.len(), r.layers.len());
    let base = r.layers[0].bottom;
    for (got, l) in c.layers.iter().zip(&r.layers) {
        assert!((got - (l.top - base)).abs() < 1e-3, "{got} vs {}", l.top);
    }
    assert!(c.types.iter().all(|t| t == "WALL-OUTER"), "{:?}", c.types);
    let loops: usize = t.layers.iter().map(|l| l.paths.len()).sum();
    let contours: usize = r.layers.iter().map(|l| l.contours.len()).sum();
    assert_eq!(loops, contours);
    let volume: f64 = t
        .layers
        .iter()
        .flat_map(|l| l.paths.iter().map(move |p| (l.height, p)))
        .map(|(h, p)| p.length() * ((p.width - h) * h + PI * h * h / 4.0))
        .sum();
    let filament = volume / (PI * 0.25 * o.filament * o.filament);
    assert!(
        (c.part_filament - filament).abs() < 1e-3 * filament,
        "{} vs {filament}",
        c.part_filament
    );
}

#[test]
fn the_estimate_header_leaves_the_program_as_it_was() {
    let o = fdm_options();
    let t = sample_toolpaths(&o);
    let q = QualityOptions::default();
    let (mut old, mut new) = (Vec::new(), Vec::new());
    write_fdm_gcode(&mut old, &t, &o, &GcodeScripts::default()).unwrap();
    write_fdm_gcode_with(&mut new, &t, &o, &GcodeScripts::default(), &q).unwrap();
    let (old, new) = (
        String::from_utf8(old).unwrap(),
        String::from_utf8(new).unwrap(),
    );
    let lines: Vec<&str> = new.lines().collect();
    assert_eq!(lines[0], ";FLAVOR:Marlin");
    let time: f64 = lines[1].strip_prefix(";TIME:").unwrap().parse().unwrap();
    let metres: f64 = lines[2]
        .strip_prefix(";Filament used: ")
        .and_then(|m| m.strip_suffix('m'))
        .unwrap()
        .parse()
        .unwrap();
    let e = estimate_gcode(&old, q.acceleration, q.junction_deviation);
    assert_eq!(time, e.seconds.round());
    assert!((metres - e.filament_mm / 1000.0).abs() < 1e-5);
    // With acceleration the estimate is above the time at the feed rates.
    assert!(e.seconds > e.seconds_at_feed_rates);
    let without: Vec<&str> = lines[..1].iter().chain(&lines[3..]).copied().collect();
    assert_eq!(without.join("\n") + "\n", old);
}

#[test]
fn finished_toolpaths_print_a_skirt_first_and_pass_the_checker() {
    let o = fdm_options();
    let mut t = sample_toolpaths(&o);
    let q = QualityOptions::default();
    finish_toolpaths(&mut t, &q, &o).unwrap();
    let mut out = Vec::new();
    write_fdm_gcode_with(&mut out, &t, &o, &GcodeScripts::default(), &q).unwrap();
    let text = String::from_utf8(out).unwrap();
    let c = check(&text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(c.types.first().map(String::as_str), Some("SKIRT"));
    assert_eq!(c.types.iter().filter(|t| *t == "SKIRT").count(), 1);
    // The filament header counts the part's filament (and the prime line's).
    let metres: f64 = text
        .lines()
        .find_map(|l| l.strip_prefix(";Filament used: "))
        .and_then(|m| m.strip_suffix('m'))
        .unwrap()
        .parse()
        .unwrap();
    assert!(metres * 1000.0 > c.part_filament);
}

/// printrun's estimate of a program (`printrun.gcoder`, its acceleration 2000 mm/s²), if
/// `python3` has printrun.
fn printrun_seconds(text: &str) -> Option<f64> {
    let dir = tempfile::tempdir().ok()?;
    let path = dir.path().join("part.gcode");
    std::fs::write(&path, text).ok()?;
    let python = std::env::var("PRINTRUN_PYTHON").unwrap_or_else(|_| "python3".to_owned());
    let out = std::process::Command::new(python)
        .arg("-c")
        .arg(
            "import sys; from printrun import gcoder; \
             print(gcoder.GCode(open(sys.argv[1])).estimate_duration()[1].total_seconds())",
        )
        .arg(&path)
        .output()
        .ok()?;
    out.status.success().then_some(())?;
    String::from_utf8(out.stdout).ok()?.trim().parse().ok()
}

#[test]
fn the_estimate_agrees_with_printrun_without_acceleration_where_printrun_is_installed() {
    // A sphere 20 mm across, sliced with the defaults.
    let cloud = mls_core::synth::sphere(3000, 1.0, mls_core::synth::Sampling::QuasiUniform);
    let surface =
        mls_core::MlsSurface::new(cloud, &mls_core::SurfaceOptions::default().with_h(0.15))
            .unwrap();
    let opts = SliceSettings::default()
        .with_process(ProcessKind::Fdm)
        .with_units(Some(10.0))
        .resolve(&surface)
        .unwrap();
    let (result, _) = mls_slicer::slice(&surface, &opts, &mls_slicer::Silent).unwrap();
    let ProcessOptions::Fdm(o) = opts.process else {
        panic!("{:?}", opts.process)
    };
    let mut t = toolpaths(&result, &opts.process, opts.units_mm).unwrap();
    finish_toolpaths(&mut t, &QualityOptions::default(), &o).unwrap();
    let mut out = Vec::new();
    write_fdm_gcode(&mut out, &t, &o, &GcodeScripts::default()).unwrap();
    let text = String::from_utf8(out).unwrap();
    if let Ok(dir) = std::env::var("MLSSLICE_KEEP_GCODE") {
        std::fs::write(std::path::Path::new(&dir).join("sphere.gcode"), &text).unwrap();
    }
    let Some(printrun) = printrun_seconds(&text) else {
        eprintln!("printrun not installed (PRINTRUN_PYTHON or python3): comparison skipped");
        return;
    };
    // printrun keeps the feed rate through every corner short of a reversal (and
    // accelerates only where F changes or the move turns back): next to the time at the
    // feed rates. Without acceleration ours is that time; with it, above.
    let unbounded = estimate_gcode(&text, 1e12, 0.013);
    let at_2000 = estimate_gcode(&text, 2000.0, 0.013).seconds;
    let default = estimate_gcode(&text, 1000.0, 0.013);
    eprintln!(
        "sphere: printrun {printrun} s; ours {:.1} s without acceleration, {at_2000:.1} s at \
         2000 mm/s² (printrun's), {:.1} s at 1000 ({:.1} s travels, {:.1} s retractions)",
        unbounded.seconds, default.seconds, default.travel_seconds, default.retract_seconds
    );
    // printrun rounds down to whole seconds.
    assert!(
        (unbounded.seconds / printrun - 1.0).abs() < 0.02,
        "{} vs {printrun}",
        unbounded.seconds
    );
    assert!(at_2000 > printrun && default.seconds > at_2000);
}
