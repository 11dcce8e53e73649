//! Settings that ask for runaway work (layers, contour points, hatch and infill lines,
//! loops) or that no machine runs are refused before the work, in words naming the flag:
//! each run under a 2 GB address-space cap and a 120 s timeout, so that a regression fails
//! the test (exit 134/137 or a timeout) instead of taking the machine. The timeout is a
//! guard against runaway work, not a speed figure (speed lives in the benches): the runs
//! take a few seconds alone, and up to a minute on a 2-core machine under a load of 10.

use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use crate::util::{real_data, stderr};

/// Runs the binary in `dir` with `args` under a 2 GB address space (`prlimit --as`, or
/// `ulimit -v` through bash where prlimit is missing) and `timeout 120`; the output and the
/// wall time.
fn run_capped(dir: &Path, args: &[&str]) -> (Output, Duration) {
    let bin = env!("CARGO_BIN_EXE_mlsslice");
    let has_prlimit = Command::new("prlimit")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    let mut cmd = Command::new("timeout");
    cmd.arg("120");
    if has_prlimit {
        cmd.args(["prlimit", "--as=2000000000", bin]);
    } else {
        cmd.args(["bash", "-c", "ulimit -v 2000000; exec \"$@\"", "_", bin]);
    }
    let started = Instant::now();
    let o = cmd.args(args).current_dir(dir).output().unwrap();
    (o, started.elapsed())
}

/// Asserts a clean refusal: exit 1 (not an abort, a kill, a panic or the timeout), every
/// needle in the message, under 10 s.
fn refused_fast(args: &[&str], needles: &[&str]) -> Duration {
    let dir = tempfile::tempdir().unwrap();
    let (o, took) = run_capped(dir.path(), args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: stderr lacks {n:?}: {err}");
    }
    assert!(took < Duration::from_secs(10), "{args:?}: took {took:?}");
    assert!(
        !dir.path().join("out.json").exists(),
        "{args:?}: output written"
    );
    eprintln!("{args:?}: refused in {:.2} s", took.as_secs_f64());
    took
}

const SPHERE: &str = "synth:sphere:3000";

#[test]
fn contour_and_layer_budgets_refuse_before_slicing() {
    // Ran past 60 s (and towards 3e9 points) before.
    refused_fast(
        &["slice", SPHERE, "-o", "out.json", "--chord", "1e-12"],
        &["--chord 1e-12", "contour points", "at least"],
    );
    // 500 000 layers.
    refused_fast(
        &["slice", SPHERE, "-o", "out.json", "--uniform", "4e-6"],
        &["--uniform 4e-6", "layers", "at most 100000"],
    );
    refused_fast(
        &["slice", SPHERE, "-o", "out.json", "--cusp", "1e-9"],
        &["--cusp 1e-9", "layers"],
    );
}

#[test]
fn process_budgets_refuse_before_the_process_stage() {
    // Asked for 30 GB before.
    refused_fast(
        &[
            "slice",
            SPHERE,
            "-o",
            "out.cli",
            "--process",
            "slm",
            "--units",
            "10",
            "--hatch-spacing",
            "1e-9",
        ],
        &["--hatch-spacing 1e-9", "hatch lines", "at least"],
    );
    refused_fast(
        &[
            "slice",
            SPHERE,
            "-o",
            "out.cli",
            "--process",
            "slm",
            "--units",
            "10",
            "--hatch-stripes",
            "1e-7",
        ],
        &["--hatch-stripes", "stripes"],
    );
    refused_fast(
        &[
            "slice",
            SPHERE,
            "-o",
            "out.gcode",
            "--units",
            "20",
            "--brim-width",
            "1e9",
        ],
        &["--brim-width", "loops"],
    );
}

#[test]
fn a_part_under_a_line_or_over_the_bed_is_refused() {
    refused_fast(
        &["slice", SPHERE, "-o", "out.gcode", "--units", "0.1"],
        &["--units 0.1", "narrower than one"],
    );
    refused_fast(
        &["slice", SPHERE, "-o", "out.gcode", "--units", "1000"],
        &["--units 1000", "does not fit the 220 × 220 mm bed"],
    );
}

#[test]
fn machine_values_no_machine_takes_name_the_flag() {
    for (args, needles) in [
        (
            &["--bed-size", "20000,20000"][..],
            &["--bed-size 20000"][..],
        ),
        (&["--bed-temperature", "250"], &["--bed-temperature 250"]),
        (&["--temperature", "500"], &["--temperature 500"]),
        (
            &["--perimeters", "18446744073709551615"],
            &["--perimeters 18446744073709551615:", "at most 100"],
        ),
        (
            &["--skirt-loops", "1000000"],
            &["--skirt-loops 1000000:", "at most 100"],
        ),
    ] {
        let mut all = vec!["slice", SPHERE, "-o", "out.gcode", "--units", "20"];
        all.extend_from_slice(args);
        refused_fast(&all, needles);
    }
    refused_fast(
        &[
            "slice",
            SPHERE,
            "-o",
            "out.json",
            "--outliers",
            "--outlier-neighbors",
            "1000000000",
        ],
        &["--outlier-neighbors"],
    );
}

#[test]
fn a_huge_axis_keeps_its_direction() {
    let dir = tempfile::tempdir().unwrap();
    let (o, took) = run_capped(
        dir.path(),
        &["slice", SPHERE, "-o", "out.json", "--axis", "1e300,1e300,0"],
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(!err.contains("[0, 0, 0]"), "{err}");
    assert!(took < Duration::from_secs(120), "{took:?}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("out.json")).unwrap())
            .unwrap();
    let axis = &json["axis"];
    let x = axis[0].as_f64().unwrap();
    assert!((x - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-9, "{axis}");
}

#[test]
fn the_defaults_pass_the_budgets() {
    // The FDM defaults on a 40 mm ball, SLM on a 10 mm one (the bunny in metres at --units 1000
    // --process fdm passes too, in about a minute: `budget_tests.rs` checks its estimate).
    for args in [
        &["slice", SPHERE, "-o", "out.gcode", "--units", "20"][..],
        &[
            "slice",
            SPHERE,
            "-o",
            "out.cli",
            "--units",
            "20",
            "--process",
            "slm",
        ],
    ] {
        let dir = tempfile::tempdir().unwrap();
        let (o, _) = run_capped(dir.path(), args);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    }
    let Some(data) = real_data() else { return };
    let bunny = data.join("stanford_bunny/reconstruction/bun_zipper.ply");
    if !bunny.is_file() {
        eprintln!("skipping: {} is absent", bunny.display());
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "slice",
        bunny.to_str().unwrap(),
        "--axis",
        "0,1,0",
        "-o",
        "out.json",
    ];
    let (o, _) = run_capped(dir.path(), &args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
}
