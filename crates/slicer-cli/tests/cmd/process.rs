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
