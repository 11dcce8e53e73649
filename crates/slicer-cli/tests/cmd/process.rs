//! The process stage from the command line: `.gcode` means FDM, bad process flags are
//! refused naming the flag with nothing written, and a slice becomes G-code a Marlin
//! printer runs or CLI with hatches.

use std::fs;

use super::util::*;

/// Every bad process value fails, names its flag, and leaves the old output as it was.
#[test]
fn bad_process_flags_are_refused_by_name_and_nothing_is_written() {
    let (dir, run) = setup();
    fs::write(dir.path().join("unknown.gcode"), "M104 S{temprature}\n").unwrap();
    fs::write(dir.path().join("out.gcode"), "precious").unwrap();
    fs::write(dir.path().join("out.cli"), "precious").unwrap();
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (vec!["--nozzle", "-1"], vec!["--nozzle"]),
        (vec!["--nozzle", "nan"], vec!["--nozzle"]),
        (vec!["--line-width", "0"], vec!["--line-width"]),
        (vec!["--infill", "1.5"], vec!["--infill", "0 (hollow) to 1"]),
        (vec!["--infill", "-0.1"], vec!["--infill"]),
        (vec!["--temperature", "500"], vec!["--temperature", "450"]),
        (vec!["--bed-temperature", "451"], vec!["--bed-temperature"]),
        (vec!["--perimeters", "1000"], vec!["--perimeters"]),
        (vec!["--top-thickness", "-1"], vec!["--top-thickness"]),
        (vec!["--supports", "sideways"], vec!["--supports"]),
        (
            vec!["--support-angle", "95"],
            vec!["--support-angle", "0 to 89"],
        ),
        (vec!["--support-spacing", "0.1"], vec!["--support-spacing"]),
        (vec!["--support-z-gap", "-1"], vec!["--support-z-gap"]),
        (vec!["--support-xy-gap", "nan"], vec!["--support-xy-gap"]),
        (
            vec!["--support-interface-layers", "1000"],
            vec!["--support-interface-layers"],
        ),
        (vec!["--bridge-speed", "0"], vec!["--bridge-speed"]),
        (vec!["--print-speed", "0"], vec!["--print-speed"]),
        (vec!["--units", "0"], vec!["--units"]),
        (vec!["--bed-size", "200"], vec!["--bed-size"]),
        (
            vec!["--layer-max", "3"],
            vec!["--layer-max 3", "0.4 mm nozzle", "0.05 to 0.3 mm"],
        ),
        (
            vec!["--first-layer-height", "0.5"],
            vec!["--first-layer-height 0.5"],
        ),
        (
            vec!["--z-step", "0.2", "--layer-max", "0.15"],
            vec!["--z-step 0.2", "no whole number of steps"],
        ),
        (
            vec!["--start-gcode", "missing.gcode"],
            vec!["--start-gcode missing.gcode", "cannot read"],
        ),
        (
            vec!["--end-gcode", "unknown.gcode"],
            vec![
                "--end-gcode unknown.gcode",
                "{temprature}",
                "line 1",
                "{temperature}",
            ],
        ),
        (vec!["--process", "slm"], vec!["--process slm", "G-code"]),
        // A template that is not a small regular file is never read (a device would be
        // read for ever), nor a folder.
        (
            vec!["--start-gcode", "/dev/zero"],
            vec!["--start-gcode /dev/zero", "regular file"],
        ),
        (
            vec!["--end-gcode", "."],
            vec!["--end-gcode .", "regular file"],
        ),
        (
            vec!["--print-speed", "1e-300"],
            vec!["--print-speed 1e-300", "feed rate"],
        ),
        (
            vec!["--z-step", "1e-300"],
            vec!["--z-step", "motor steps per layer"],
        ),
        (vec!["--seam", "left"], vec!["--seam", "aligned"]),
        (vec!["--infill-overlap", "2"], vec!["--infill-overlap 2"]),
    ];
    for (args, needles) in cases {
        let mut all = vec!["slice", "synth:sphere:2000", "-o", "out.gcode"];
        all.extend(args.iter());
        let o = run(&all);
        assert_fails_with(&o, &needles);
        assert_eq!(
            fs::read_to_string(dir.path().join("out.gcode")).unwrap(),
            "precious",
            "{args:?} clobbered the output"
        );
    }
    for (args, needles) in [
        (vec!["--hatch-spacing", "0"], vec!["--hatch-spacing"]),
        (vec!["--beam-offset", "-0.1"], vec!["--beam-offset"]),
        (vec!["--hatch-stripes", "nan"], vec!["--hatch-stripes"]),
        (
            vec!["--layer-min", "0.001"],
            vec!["--layer-min", "slm", "0.02 to 0.06 mm"],
        ),
    ] {
        let mut all = vec![
            "slice",
            "synth:sphere:2000",
            "-o",
            "out.cli",
            "--process",
            "slm",
        ];
        all.extend(args.iter());
        assert_fails_with(&run(&all), &needles);
        assert_eq!(
            fs::read_to_string(dir.path().join("out.cli")).unwrap(),
            "precious"
        );
    }
    assert_fails_with(
        &run(&[
            "slice",
            "synth:sphere:2000",
            "-o",
            "out.json",
            "--process",
            "fdm",
        ]),
        &["--process fdm", "JSON"],
    );
    let left: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(left.len(), 3, "temporary files left behind: {left:?}");
}

/// `.gcode` implies FDM: the unit-sized sphere at 10 mm per unit becomes G-code with
/// heating, homing, layers and the process summary (open lines, dropped features).
#[test]
fn gcode_output_means_fdm_toolpaths_with_a_summary() {
    let (dir, run) = setup();
    let o = run(&[
        "slice",
        "synth:sphere:3000",
        "-o",
        "sphere.gcode",
        "--units",
        "10",
        "--z-step",
        "0.01",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    for needle in [
        "process           fdm",
        "open contours",
        "dropped features",
        "skins / infill",
    ] {
        assert!(err.contains(needle), "summary lacks {needle:?}: {err}");
    }
    let g = fs::read_to_string(dir.path().join("sphere.gcode")).unwrap();
    for needle in [
        "M109 S210",
        "M190 S60",
        "G28",
        "M83",
        ";TYPE:WALL-OUTER",
        ";TYPE:FILL",
        ";WIDTH:0.450",
        ";HEIGHT:",
        ";LAYER:0",
    ] {
        assert!(g.contains(needle), "G-code lacks {needle:?}");
    }
    // Without --units a 2 mm part is suspicious: a warning suggests a unit.
    let o = run(&["slice", "synth:sphere:2000", "-o", "small.gcode"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning: without --units"),
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).contains("--units 25.4"), "{}", stderr(&o));
}

/// SLM to ASCII CLI: contours and `$$HATCHES`, in mm.
#[test]
fn slm_writes_cli_with_hatches() {
    let (dir, run) = setup();
    let o = run(&[
        "slice",
        "synth:can:4000",
        "-o",
        "can.cli",
        "--process",
        "slm",
        "--units",
        "3",
        "--hatch-stripes",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = fs::read_to_string(dir.path().join("can.cli")).unwrap();
    assert!(text.contains("$$UNITS/1.00000000"));
    assert!(text.contains("$$HATCHES/1,"));
    assert!(stderr(&o).contains("hatches"), "{}", stderr(&o));
}

/// A scan's small hole: the contours process stops at the data's edge (open contours),
/// the FDM process closes its sections across it by default (a machine cannot fill an
/// open outline), and `--data-edge on` still stops there when asked.
#[test]
fn fdm_closes_sections_across_a_small_hole_by_default() {
    let (dir, run) = setup();
    let o = run(&["synth", "sphere", "-o", "sphere.xyz", "-n", "6000"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Cut a hole of radius 0.15 (about 3 spacings) out of the side at the equator.
    let text = fs::read_to_string(dir.path().join("sphere.xyz")).unwrap();
    let kept: Vec<&str> = text
        .lines()
        .filter(|l| {
            let v: Vec<f64> = l
                .split_whitespace()
                .take(3)
                .map(|w| w.parse().unwrap())
                .collect();
            v.len() < 3 || v[1].hypot(v[2]) > 0.15 || v[0] < 0.0
        })
        .collect();
    assert!(kept.len() < text.lines().count(), "nothing was cut");
    fs::write(dir.path().join("holed.xyz"), kept.join("\n")).unwrap();
    let open_count = |o: &std::process::Output| -> usize {
        let err = stderr(o);
        let line = err
            .lines()
            .find(|l| l.trim_start().starts_with("contours "))
            .unwrap_or_else(|| panic!("no contours line: {err}"));
        // "contours          N (C closed, O open)"
        let open = line.split('(').nth(1).unwrap().split(',').nth(1).unwrap();
        open.trim().split(' ').next().unwrap().parse().unwrap()
    };
    let base = ["slice", "holed.xyz", "--units", "10", "--layer-min", "0.01"];
    let mut contours = base.to_vec();
    contours.extend(["-o", "holed.cli"]);
    let o = run(&contours);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        open_count(&o) > 0,
        "the data edge found no hole: {}",
        stderr(&o)
    );
    let mut fdm = base.to_vec();
    fdm.extend(["-o", "holed.gcode"]);
    let o = run(&fdm);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(open_count(&o), 0, "{}", stderr(&o));
    fdm.extend(["--data-edge", "on"]);
    let o = run(&fdm);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(open_count(&o) > 0, "{}", stderr(&o));
}

/// The `;HEIGHT:` of every layer of a G-code file, mm.
fn layer_heights(gcode: &str) -> Vec<f64> {
    gcode
        .lines()
        .filter_map(|l| l.strip_prefix(";HEIGHT:"))
        .map(|h| h.trim().parse::<f64>().unwrap())
        .collect()
}

/// The largest difference between adjacent layers, the first layer's with the second
/// aside.
fn largest_step(heights: &[f64]) -> f64 {
    heights
        .windows(2)
        .skip(1)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max)
}

/// Issue 29, smooth heights: a can's adaptive layers jump (the thin layers at its rim next
/// to the thick ones of its wall) unless `--layer-step` smooths them. By default adjacent
/// FDM layers differ by at most 0.05 mm (`;HEIGHT:` has three decimals) and `--layer-step
/// 0.01` by 0.01 mm, at a few more layers, with the measured cusp still within the bound;
/// `--layer-step 0` gives the unsmoothed stack back.
#[test]
fn fdm_layers_step_smoothly_within_the_cusp_bound() {
    let (dir, run) = setup();
    let slice = |name: &str, extra: &[&str]| {
        let mut args = vec!["slice", "synth:can:10000", "--units", "20", "-o", name];
        args.extend_from_slice(extra);
        let o = run(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let g = fs::read_to_string(dir.path().join(name)).unwrap();
        (layer_heights(&g), stderr(&o))
    };
    let (raw, raw_err) = slice("raw.gcode", &["--layer-step", "0"]);
    assert!(
        largest_step(&raw) > 0.1,
        "the unsmoothed can should jump: {raw:?}"
    );
    assert!(!raw_err.contains("layer steps"), "{raw_err}");
    for (step, name) in [(0.05, "default.gcode"), (0.01, "fine.gcode")] {
        let extra: Vec<String> = if name == "default.gcode" {
            Vec::new()
        } else {
            vec!["--layer-step".into(), step.to_string()]
        };
        let extra: Vec<&str> = extra.iter().map(String::as_str).collect();
        let (h, err) = slice(name, &extra);
        assert!(largest_step(&h) <= step + 1.1e-3, "{step}: {h:?}");
        assert!(h.len() >= raw.len(), "{} < {}", h.len(), raw.len());
        assert!(err.contains("0 step(s) over the bound"), "{err}");
        assert!(err.contains("0 layer(s) over it"), "{err}");
        // The part's height is the same.
        let (top, raw_top) = (h.iter().sum::<f64>(), raw.iter().sum::<f64>());
        assert!((top - raw_top).abs() < 0.01, "{top} vs {raw_top}");
    }
    // A finer step costs more layers.
    let (fine, _) = slice("fine2.gcode", &["--layer-step", "0.01"]);
    let (default, _) = slice("default2.gcode", &[]);
    assert!(
        fine.len() > default.len(),
        "{} ≤ {}",
        fine.len(),
        default.len()
    );
}

/// Issue 29, the user's printer profile: `--config` reads a PrusaSlicer export; its
/// scripts (placeholders translated, `[printer_model]` from the file), bed, temperatures,
/// speeds and skirt reach the G-code; a flag wins; what has no meaning here is one warning
/// (the end script's `{if}` included, the default end script used); a malformed file is
/// refused naming its line, and nothing is written.
#[test]
fn a_prusaslicer_config_sets_the_printer() {
    let (dir, run) = setup();
    let ini = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/prusa_mk3s.ini");
    let ini = ini.to_str().unwrap();
    let o = run(&[
        "slice",
        "synth:sphere:3000",
        "--units",
        "20",
        "-o",
        "c.gcode",
        "--config",
        ini,
        "--bed-temperature",
        "70",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    let warnings: Vec<&str> = err.lines().filter(|l| l.contains("--config")).collect();
    assert_eq!(warnings.len(), 1, "{err}");
    assert!(warnings[0].starts_with("warning: --config"), "{err}");
    assert!(
        warnings[0].contains("avoid_crossing_perimeters, wipe"),
        "{err}"
    );
    assert!(warnings[0].contains("end_gcode"), "{err}");
    let g = fs::read_to_string(dir.path().join("c.gcode")).unwrap();
    for needle in [
        "M862.3 P \"MK3S\" ; printer model check",
        "M104 S210 ; set extruder temp",
        "M190 S70 ; wait for bed temp",
        "G28 W ; home all without mesh bed level",
        ";TYPE:SKIRT",
        "F10800", // travel_speed = 180 mm/s
    ] {
        assert!(g.contains(needle), "G-code lacks {needle:?}");
    }
    // The part is centred on the 250 × 210 bed.
    let xs: Vec<f64> = g
        .lines()
        .filter(|l| l.starts_with("G1 X"))
        .filter_map(|l| l.split_whitespace().nth(1)?.strip_prefix('X')?.parse().ok())
        .collect();
    let mid = 0.5
        * (xs.iter().copied().fold(f64::INFINITY, f64::min)
            + xs.iter().copied().fold(0.0, f64::max));
    assert!((mid - 125.0).abs() < 3.0, "{mid}");
    fs::write(
        dir.path().join("bad.ini"),
        "nozzle_diameter = 0.4\nnot a setting\n",
    )
    .unwrap();
    let o = run(&[
        "slice",
        "synth:sphere:3000",
        "--units",
        "20",
        "-o",
        "bad.gcode",
        "--config",
        "bad.ini",
    ]);
    assert_fails_with(&o, &["--config", "bad.ini", "line 2", "key = value"]);
    assert!(!dir.path().join("bad.gcode").exists());
}

/// Issue 29: printrun's gcoder (an independent G-code reader; Debian's `printrun`, read by
/// /usr/bin/python3) parses every line of our G-code. Its time estimate is printed, not
/// compared: it slows down only where the feed rate changes or a move reverses, not at
/// corners, so it reads a part of many short curved moves as faster than a planner does
/// (the wine glass: ours 25% longer; the bunny 7%); the estimator is checked against
/// PrusaSlicer's own below. Skipped, saying so, where printrun is not installed.
#[test]
fn printrun_parses_every_line() {
    let python = "/usr/bin/python3";
    let has = std::process::Command::new(python)
        .args(["-c", "import printrun.gcoder"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !has {
        eprintln!("skipping: printrun's gcoder is not installed (apt-get install printrun)");
        return;
    }
    let (dir, run) = setup();
    for (name, extra) in [
        ("g.gcode", &[][..]),
        (
            "s.gcode",
            &["--process", "contours", "--brim-width", "3"][..],
        ),
    ] {
        let mut args = vec![
            "slice",
            "synth:wine-glass:20000",
            "--units",
            "40",
            "-o",
            name,
        ];
        args.extend_from_slice(extra);
        let o = run(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let path = dir.path().join(name);
        let code = "import sys\nfrom printrun import gcoder\n\
            g = gcoder.GCode(open(sys.argv[1]).readlines())\n\
            bad = [l.raw for l in g.lines if l.raw.strip() and not l.raw.strip().startswith(';') and l.command is None]\n\
            d = g.estimate_duration()[1]\n\
            print(len(bad), d.total_seconds() if hasattr(d, 'total_seconds') else d, repr(bad[:3]))\n";
        let out = std::process::Command::new(python)
            .args(["-c", code, path.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8_lossy(&out.stdout).to_string();
        let bad: usize = text.split_whitespace().next().unwrap().parse().unwrap();
        assert_eq!(bad, 0, "{name}: unparsed lines: {text}");
        eprintln!("{name}: printrun: {text}");
    }
}

/// A closed triangle mesh of a sphere of radius `r` mm centred over the bed, as an ASCII
/// STL.
fn sphere_stl(r: f64) -> String {
    let (nu, nv) = (48, 24);
    let p = |i: usize, j: usize| {
        let th = std::f64::consts::PI * j as f64 / nv as f64;
        let ph = std::f64::consts::TAU * i as f64 / nu as f64;
        [
            r * th.sin() * ph.cos(),
            r * th.sin() * ph.sin(),
            r + r * th.cos(),
        ]
    };
    let mut s = String::from("solid ball\n");
    let mut tri = |a: [f64; 3], b: [f64; 3], c: [f64; 3]| {
        s.push_str(" facet normal 0 0 0\n  outer loop\n");
        for q in [a, b, c] {
            s.push_str(&format!("   vertex {} {} {}\n", q[0], q[1], q[2]));
        }
        s.push_str("  endloop\n endfacet\n");
    };
    for j in 0..nv {
        for i in 0..nu {
            let (a, b, c, d) = (p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1));
            if j > 0 {
                tri(a, c, b);
            }
            if j + 1 < nv {
                tri(a, d, c);
            }
        }
    }
    s.push_str("endsolid ball\n");
    s
}

/// Issue 29, print time: the estimator that writes our `;TIME:` (Marlin's trapezoid
/// planner with junction deviation, at 1000 mm/s²) reads PrusaSlicer 2.5's G-code of a
/// 30 mm ball within 10% of PrusaSlicer's own estimate of it (its machine limits set to
/// the same acceleration). Skipped, saying so, where PrusaSlicer is not installed.
#[test]
fn the_time_estimate_agrees_with_prusaslicers_on_its_own_file() {
    let Ok(prusa) = which_prusa() else {
        eprintln!("skipping: prusa-slicer is not installed (apt-get install prusa-slicer)");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("ball.stl"), sphere_stl(15.0)).unwrap();
    fs::write(
        dir.path().join("p.ini"),
        "layer_height = 0.2\nfirst_layer_height = 0.2\nperimeters = 2\nfill_density = 20%\n\
         perimeter_speed = 40\nexternal_perimeter_speed = 40\ninfill_speed = 40\n\
         solid_infill_speed = 40\ntop_solid_infill_speed = 40\nfirst_layer_speed = 20\n\
         travel_speed = 150\ngcode_flavor = marlin2\nmachine_limits_usage = time_estimate_only\n\
         machine_max_acceleration_extruding = 1000\nmachine_max_acceleration_travel = 1000\n\
         machine_max_acceleration_x = 1000\nmachine_max_acceleration_y = 1000\n\
         default_acceleration = 1000\nuse_relative_e_distances = 1\nlayer_gcode = G92 E0\n",
    )
    .unwrap();
    let o = std::process::Command::new(prusa)
        .args([
            "--export-gcode",
            "--load",
            "p.ini",
            "-o",
            "p.gcode",
            "ball.stl",
        ])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let g = fs::read_to_string(dir.path().join("p.gcode")).unwrap();
    let theirs = g
        .lines()
        .find_map(|l| l.strip_prefix("; estimated printing time (normal mode) = "))
        .map(|t| {
            t.split_whitespace()
                .map(|w| {
                    let (n, unit) = w.split_at(w.len() - 1);
                    let n: f64 = n.parse().unwrap();
                    n * match unit {
                        "d" => 86400.0,
                        "h" => 3600.0,
                        "m" => 60.0,
                        _ => 1.0,
                    }
                })
                .sum::<f64>()
        })
        .unwrap();
    let ours = mls_slicer::estimate_gcode(&g, 1000.0, 0.013).seconds;
    eprintln!("ours {ours:.0} s, PrusaSlicer's {theirs:.0} s");
    assert!(
        (ours / theirs - 1.0).abs() <= 0.10,
        "ours {ours:.0} s, PrusaSlicer's {theirs:.0} s"
    );
}

/// `prusa-slicer` on the PATH.
fn which_prusa() -> Result<std::path::PathBuf, ()> {
    std::env::var_os("PATH")
        .into_iter()
        .flat_map(|p| std::env::split_paths(&p).collect::<Vec<_>>())
        .map(|d| d.join("prusa-slicer"))
        .find(|p| p.is_file())
        .ok_or(())
}
