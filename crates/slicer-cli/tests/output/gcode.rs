//! A strict G-code reader after the RepRap conventions (absolute XYZ in mm, absolute E)
//! and the tests that use it on the writer's output.

use std::collections::BTreeMap;
use std::f64::consts::PI;

use mls_core::Vec3;
use slicer_cli::{GcodeOptions, SliceResult, write_gcode};

use crate::fixture::{THICKNESS, contour_length, golden, sample, sample_contours, sample_on};

#[derive(Debug, Default)]
struct GLayer {
    index: usize,
    z: f64,
    /// Filament pushed by extruding moves.
    filament: f64,
    /// XY length of the extruding moves.
    path: f64,
    extrusions: usize,
}

#[derive(Debug, Default)]
struct Program {
    header: BTreeMap<String, String>,
    layers: Vec<GLayer>,
    retracts: usize,
    unretracts: usize,
}

/// Reads a program, enforcing: only known commands and words; G21/G90/M82 before any move;
/// E only rises on extruding moves and unretracts, falls only on retract lines (a `G1`
/// with E alone) and is reset only by `G92 E0`; no extrusion while retracted; `;LAYER:n`
/// once each in order, each followed by its Z move, Z strictly rising; all extrusion at the
/// layer's Z.
fn parse(text: &str) -> Result<Program, String> {
    let mut prog = Program::default();
    let (mut mm, mut absolute, mut abs_e) = (false, false, false);
    let (mut x, mut y, mut z, mut e) = (None::<f64>, None::<f64>, 0.0, 0.0);
    let mut retracted_from: Option<f64> = None;
    let mut ended = false;
    for (no, raw) in text.lines().enumerate() {
        let no = no + 1;
        let fail = |m: String| format!("line {no}: {m}: {raw:?}");
        let (code, comment) = match raw.split_once(';') {
            Some((c, rest)) => (c.trim(), Some(rest)),
            None => (raw.trim(), None),
        };
        if code.is_empty() {
            let Some(comment) = comment else {
                return Err(fail("blank line".into()));
            };
            if let Some(n) = comment.strip_prefix("LAYER:") {
                let n: usize = n.parse().map_err(|_| fail("bad layer".into()))?;
                if n != prog.layers.len() || ended {
                    return Err(fail(format!("layer {n} out of order")));
                }
                prog.layers.push(GLayer {
                    index: n,
                    z: f64::NAN,
                    ..GLayer::default()
                });
            } else if comment == "END" {
                ended = true;
            } else if let Some((k, v)) = comment.split_once(':')
                && prog.layers.is_empty()
            {
                prog.header.insert(k.to_owned(), v.to_owned());
            }
            continue;
        }
        let mut words = code.split_whitespace();
        let cmd = words.next().unwrap();
        let mut params: BTreeMap<char, f64> = BTreeMap::new();
        for w in words {
            let mut chars = w.chars();
            let letter = chars.next().unwrap();
            let value: f64 = chars
                .as_str()
                .parse()
                .map_err(|_| fail(format!("bad word {w}")))?;
            if params.insert(letter, value).is_some() {
                return Err(fail(format!("repeated {letter}")));
            }
        }
        let allowed: &[char] = match cmd {
            "G0" | "G1" => &['X', 'Y', 'Z', 'E', 'F'],
            "G92" => &['E'],
            "G21" | "G90" | "M82" | "M107" | "M84" => &[],
            _ => return Err(fail(format!("unknown command {cmd}"))),
        };
        if let Some(k) = params.keys().find(|k| !allowed.contains(k)) {
            return Err(fail(format!("{cmd} does not take {k}")));
        }
        match cmd {
            "G21" => mm = true,
            "G90" => absolute = true,
            "M82" => abs_e = true,
            "G92" => {
                if params.get(&'E') != Some(&0.0) {
                    return Err(fail("only G92 E0 is expected".into()));
                }
                e = 0.0;
            }
            "G0" | "G1" => {
                if !(mm && absolute && abs_e) {
                    return Err(fail("move before G21/G90/M82".into()));
                }
                if let Some(f) = params.get(&'F')
                    && (f.is_nan() || *f <= 0.0)
                {
                    return Err(fail("F must be positive".into()));
                }
                let has_xy = params.contains_key(&'X') || params.contains_key(&'Y');
                if let Some(&nz) = params.get(&'Z') {
                    if has_xy || params.contains_key(&'E') {
                        return Err(fail("Z moves go alone".into()));
                    }
                    let prev = prog.layers.iter().rev().nth(1).map_or(0.0, |l| l.z);
                    if let Some(layer) = prog.layers.last_mut()
                        && layer.z.is_nan()
                    {
                        if nz.is_nan() || nz <= prev {
                            return Err(fail(format!("layer Z {nz} not above {prev}")));
                        }
                        layer.z = nz;
                    }
                    z = nz;
                }
                let (nx, ny) = (
                    params.get(&'X').copied().or(x),
                    params.get(&'Y').copied().or(y),
                );
                match params.get(&'E') {
                    None => {}
                    Some(_) if cmd == "G0" => return Err(fail("G0 must not extrude".into())),
                    Some(&ne) if !has_xy => {
                        // Retract or unretract.
                        if ne < e {
                            if retracted_from.is_some() {
                                return Err(fail("retract while retracted".into()));
                            }
                            retracted_from = Some(e);
                            prog.retracts += 1;
                        } else {
                            let Some(from) = retracted_from.take() else {
                                return Err(fail("unretract while not retracted".into()));
                            };
                            if (ne - from).abs() > 1e-12 {
                                return Err(fail(format!("unretract to {ne}, not {from}")));
                            }
                            prog.unretracts += 1;
                        }
                        e = ne;
                    }
                    Some(&ne) => {
                        if retracted_from.is_some() {
                            return Err(fail("extruding while retracted".into()));
                        }
                        if ne < e {
                            return Err(fail("E falls on an extruding move".into()));
                        }
                        let Some(layer) = prog.layers.last_mut() else {
                            return Err(fail("extrusion before the first layer".into()));
                        };
                        if z != layer.z {
                            return Err(fail(format!("extrusion at Z {z}, layer at {}", layer.z)));
                        }
                        let (Some(ax), Some(ay), Some(bx), Some(by)) = (x, y, nx, ny) else {
                            return Err(fail("extrusion from an unknown position".into()));
                        };
                        layer.filament += ne - e;
                        layer.path += (bx - ax).hypot(by - ay);
                        layer.extrusions += 1;
                        e = ne;
                    }
                }
                (x, y) = (nx, ny);
            }
            _ => {}
        }
    }
    if !ended {
        return Err("no ;END".into());
    }
    if prog.layers.iter().any(|l| l.z.is_nan()) {
        return Err("a layer without a Z move".into());
    }
    Ok(prog)
}

/// Checks a program against the result: layers, Z, path lengths and extruded filament.
fn check_against(p: &Program, r: &SliceResult, o: &GcodeOptions, e_tol_abs: f64) {
    assert_eq!(p.header["FLAVOR"], "Marlin");
    assert_eq!(p.header["LAYER_COUNT"], r.layers.len().to_string());
    assert_eq!(p.layers.len(), r.layers.len());
    let base = r.layers[0].bottom;
    let area = PI * (o.filament_diameter_mm / 2.0).powi(2);
    for ((gl, l), contours) in p.layers.iter().zip(&r.layers).zip(sample_contours()) {
        assert_eq!(gl.index, l.index);
        assert!(
            (gl.z - (l.top - base) * o.units_mm).abs() < 5e-4,
            "Z {}",
            gl.z
        );
        let length: f64 = contours
            .iter()
            .map(|(closed, _, pts)| contour_length(*closed, pts))
            .sum::<f64>()
            * o.units_mm;
        assert!(
            (gl.path - length).abs() < 1e-9 * length,
            "path {} vs {length}",
            gl.path
        );
        let want =
            length * o.nozzle_diameter_mm * THICKNESS * o.units_mm / area * o.extrusion_multiplier;
        let err = (gl.filament - want).abs();
        assert!(
            err <= 1e-6 * want + e_tol_abs,
            "layer {}: filament {} vs {want} (error {err:e})",
            l.index,
            gl.filament
        );
    }
    let extruded_contours: usize = r.layers.iter().map(|l| l.contours.len()).sum();
    if o.retract_mm > 0.0 {
        assert_eq!(p.retracts, extruded_contours);
        assert_eq!(p.unretracts, extruded_contours - 1);
    }
}

#[test]
fn gcode_reads_back_strictly_with_default_options() {
    let r = sample();
    let o = GcodeOptions::DEFAULT;
    let mut buf = Vec::new();
    write_gcode(&mut buf, &r, &o).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let p = parse(&text).unwrap();
    // E has 5 decimals: each layer's difference of two printed E values is off by ≤ 1e-5.
    check_against(&p, &r, &o, 1e-5);
    assert_eq!(p.layers[0].z, 0.25);
    assert_eq!(p.layers[2].z, 0.75);
    golden("sample.gcode", &text);
}

#[test]
fn gcode_extrusion_matches_within_1e_6_with_fine_e() {
    let r = sample();
    let o = GcodeOptions::DEFAULT
        .with_e_decimals(10)
        .with_extrusion_multiplier(0.95)
        .with_filament_diameter_mm(2.85)
        .with_nozzle_diameter_mm(0.6);
    let mut buf = Vec::new();
    write_gcode(&mut buf, &r, &o).unwrap();
    let p = parse(std::str::from_utf8(&buf).unwrap()).unwrap();
    check_against(&p, &r, &o, 0.0);
}

#[test]
fn gcode_scales_units_shifts_z_and_hops() {
    // Input in 0.1 mm units, axis x, starting at height 4: Z still starts at one layer.
    let r = sample_on(Vec3::X, 4.0);
    let o = GcodeOptions::DEFAULT
        .with_units_mm(0.1)
        .with_z_hop_mm(0.4)
        .with_retract_mm(0.0)
        .with_e_decimals(10)
        .with_centre_at_mm(Some([100.0, 100.0]));
    let mut buf = Vec::new();
    write_gcode(&mut buf, &r, &o).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let p = parse(&text).unwrap();
    check_against(&p, &r, &o, 0.0);
    assert_eq!(p.retracts, 0);
    assert!((p.layers[0].z - 0.025).abs() < 5e-4);
    // The (u, v) box [0, 14.5] × [0, 10] in 0.1 mm, centred at (100, 100).
    assert_eq!(p.header["MINX"], "99.275");
    assert_eq!(p.header["MAXY"], "100.500");
}

#[test]
fn gcode_rejects_bad_data() {
    let mut buf = Vec::new();
    let mut r = sample();
    r.layers[1].top = r.layers[0].top;
    assert!(
        write_gcode(&mut buf, &r, &GcodeOptions::DEFAULT).is_err(),
        "Z must rise"
    );
    let o = GcodeOptions::DEFAULT.with_nozzle_diameter_mm(-1.0);
    assert!(write_gcode(&mut buf, &sample(), &o).is_err());
    assert!(
        write_gcode(
            &mut buf,
            &crate::fixture::sample_with_nan(),
            &GcodeOptions::DEFAULT
        )
        .is_err()
    );
    assert!(buf.is_empty());
}

#[test]
fn the_strict_reader_rejects_broken_programs() {
    let mut buf = Vec::new();
    write_gcode(&mut buf, &sample(), &GcodeOptions::DEFAULT).unwrap();
    let text = String::from_utf8(buf).unwrap();
    assert!(parse(&text.replace(";LAYER:1\n", "")).is_err());
    assert!(parse(&text.replace("G1 Z0.500", "G1 Z0.200")).is_err());
    assert!(parse(&text.replace(" ; unretract", " ; unretract\nG1 X1 Y1 E0")).is_err());
    assert!(parse(&text.replace("M82", "M83")).is_err());
    assert!(parse(&text.replacen("G1 X10.000 Y0.000 E", "G1 X10.000 Y0.000 E-", 1)).is_err());
}
