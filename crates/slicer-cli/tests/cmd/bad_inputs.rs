//! The bad-input corpus (`tests/bad_inputs/`, README there): every file and every
//! contradictory flag gives a non-zero exit, one clear `error:` line naming what is wrong
//! and how to fix it, no panic, no output file, and an existing output left untouched.
//! The degenerate-but-valid clouds (huge and tiny coordinates, far clusters, outliers, a
//! plane along the axis) must slice.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use super::util::*;

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs")
}

/// Runs `mlsslice slice INPUT -o out.json ARGS` in a fresh directory holding a copy of
/// `input`, twice: without an output file, then over an existing one. Both must fail with
/// one error line containing every needle, and leave the directory as it was.
fn refused(input: &Path, args: &[&str], needles: &[&str]) {
    let (dir, run) = setup();
    let name = input.file_name().unwrap().to_str().unwrap().to_string();
    let local = dir.path().join(&name);
    if input.exists() {
        fs::copy(input, &local).unwrap();
    }
    let out = dir.path().join("out.json");
    let input_arg = if input.exists() {
        name.as_str()
    } else {
        input.to_str().unwrap()
    };
    let mut all = vec!["slice", input_arg, "-o", "out.json"];
    all.extend_from_slice(args);
    for existing in [false, true] {
        if existing {
            fs::write(&out, "precious").unwrap();
        }
        let started = Instant::now();
        let o = run(&all);
        let what = format!("{name} {args:?} (existing output: {existing})");
        assert_fails_with(&o, needles);
        let err = stderr(&o);
        let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
        assert_eq!(lines.len(), 1, "{what}: expected one error line: {err}");
        assert!(lines[0].starts_with("error: "), "{what}: {err}");
        assert_eq!(o.status.code(), Some(1), "{what}: {err}");
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "{what}: took {:?}",
            started.elapsed()
        );
        if existing {
            assert_eq!(fs::read_to_string(&out).unwrap(), "precious", "{what}");
        } else {
            assert!(!out.exists(), "{what}: an output was written");
        }
        let mut left: Vec<String> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        let mut expected = vec![];
        if local.exists() {
            expected.push(name.clone());
        }
        if existing {
            expected.push("out.json".to_string());
        }
        expected.sort();
        assert_eq!(left, expected, "{what}: files left behind");
    }
}

fn file(name: &str) -> PathBuf {
    corpus().join(name)
}

#[test]
fn malformed_files_are_refused_with_the_place_and_the_fix() {
    let cases: &[(&str, &[&str])] = &[
        ("empty.ply", &["empty.ply", "empty file", "'ply'"]),
        (
            "header_only.ply",
            &["header_only.ply", "declares 5 vertices", "truncated"],
        ),
        (
            "truncated_binary.ply",
            &[
                "PLY line 3",
                "declares 4 vertices",
                "only 40 bytes",
                "truncated",
            ],
        ),
        (
            "count_too_large.pcd",
            &["PCD line 8", "declares 100 points", "POINTS wrong"],
        ),
        (
            "negative_count.ply",
            &["PLY line 3", "non-negative integer count", "'-5'"],
        ),
        (
            "unknown_type.ply",
            &[
                "PLY line 4",
                "unknown property type 'float128'",
                "expected char",
            ],
        ),
        (
            "nan.xyz",
            &["XYZ line 3", "non-finite", "remove invalid points"],
        ),
        (
            "inf.ply",
            &[
                "PLY line 9",
                "non-finite value 'inf'",
                "remove invalid points",
            ],
        ),
        (
            "nan_binary.ply",
            &[
                "PLY byte 131",
                "non-finite value NaN",
                "remove invalid points",
            ],
        ),
        (
            "non_utf8.xyz",
            &["XYZ line 3", "not valid UTF-8", "binary file"],
        ),
    ];
    for (name, needles) in cases {
        refused(&file(name), &[], needles);
    }
}

/// Runs the binary with its address space limited (`ulimit -v`): an input that made the
/// reader allocate what its header declares would abort instead of failing cleanly.
#[cfg(unix)]
fn run_limited(dir: &Path, limit_kib: u64, args: &[&str]) -> Output {
    let script = format!("ulimit -v {limit_kib} && exec \"$0\" \"$@\"");
    Command::new("sh")
        .arg("-c")
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_mlsslice"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

#[test]
fn absurd_counts_fail_fast_without_allocating() {
    for (name, needles) in [
        (
            "absurd_count.ply",
            &["1000000000000 vertices", "count wrong"][..],
        ),
        (
            "absurd_points.pcd",
            &["1000000000000000 points", "POINTS wrong"][..],
        ),
    ] {
        refused(&file(name), &[], needles);
        #[cfg(unix)]
        {
            let dir = tempfile::tempdir().unwrap();
            fs::copy(file(name), dir.path().join(name)).unwrap();
            let started = Instant::now();
            // 1 GiB of address space (threads and allocator arenas included: one worker
            // thread, so that a many-core machine stays within it) is far below what any
            // of these headers declares.
            let o = run_limited(
                dir.path(),
                1 << 20,
                &["slice", name, "-o", "out.json", "--threads", "1"],
            );
            assert_fails_with(&o, needles);
            assert_eq!(o.status.code(), Some(1), "{name}: {}", stderr(&o));
            assert!(started.elapsed() < Duration::from_secs(5), "{name}: slow");
            let o = run_limited(dir.path(), 1 << 20, &["info", name]);
            assert_fails_with(&o, needles);
        }
    }
}

#[test]
fn degenerate_clouds_are_refused() {
    let cases: &[(&str, &[&str])] = &[
        ("single_point.xyz", &["1 point but at least 4", "spread"]),
        ("two_points.xyz", &["2 points but at least 4"]),
        ("identical.xyz", &["all 100 points are at the same place"]),
        ("line.xyz", &["one straight line", "2D spread"]),
        // A plane is a valid surface, but across the build axis it has no height: say so.
        ("plane.xyz", &["flat across the build axis", "--axis"]),
    ];
    for (name, needles) in cases {
        refused(&file(name), &[], needles);
    }
}

#[test]
fn contradictory_flags_are_refused() {
    let sphere = Path::new("synth:sphere:2000");
    let cases: &[(&[&str], &[&str])] = &[
        (&["--h", "1e-5"], &["h is too small", "try h ≥"]),
        (&["--h", "50"], &["blurs away", "--h auto"]),
        (&["--h", "-1"], &["--h -1", "positive length"]),
        (&["--h", "wide"], &["--h \"wide\"", "`local`"]),
        (&["--axis", "0,0,0"], &["zero length", "0,0,1"]),
        (
            &["--layer-min", "0.5", "--layer-max", "0.1"],
            &["--layer-min 0.5 is larger than --layer-max 0.1"],
        ),
        (&["--cusp", "-0.01"], &["--cusp -0.01", "positive length"]),
        (&["--cusp", "0"], &["--cusp 0", "positive length"]),
        (&["--uniform", "-1"], &["--uniform -1", "positive length"]),
        (&["--chord", "inf"], &["--chord inf", "positive length"]),
        (&["--close-gaps", "-1"], &["--close-gaps -1", "≥ 0"]),
        (&["--cusp", "1e-9"], &["layers", "raise the cusp"]),
        (
            &["--outliers", "-1"],
            &["outliers = -1", "standard deviations"],
        ),
        (
            &["--outliers", "--outlier-neighbors", "0"],
            &["outlier-neighbors = 0", "at least 1"],
        ),
    ];
    for (args, needles) in cases {
        refused(sphere, args, needles);
    }
}

/// A Fibonacci sphere of `n` points, radius `r`, centre `c`, as `x y z` lines.
fn sphere_text(n: usize, r: f64, c: [f64; 3]) -> String {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let s = (1.0 - z * z).sqrt();
            let t = golden * i as f64;
            format!(
                "{:e} {:e} {:e}\n",
                c[0] + r * s * t.cos(),
                c[1] + r * s * t.sin(),
                c[2] + r * z
            )
        })
        .collect()
}

/// Slices `name` (already in `dir`) to JSON and returns the parsed result.
fn slice_ok(dir: &Path, name: &str, args: &[&str]) -> serde_json::Value {
    let mut all = vec!["slice", name, "-o", "out.json", "-q"];
    all.extend_from_slice(args);
    let o = Command::new(env!("CARGO_BIN_EXE_mlsslice"))
        .args(&all)
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{name} {args:?}: {}", stderr(&o));
    serde_json::from_str(&fs::read_to_string(dir.join("out.json")).unwrap()).unwrap()
}

/// All contour points of a sliced result.
fn contour_points(json: &serde_json::Value) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for layer in json["layers"].as_array().unwrap() {
        for contour in layer["contours"].as_array().unwrap() {
            for p in contour["points"].as_array().unwrap() {
                let p: Vec<f64> = p
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect();
                out.push([p[0], p[1], p[2]]);
            }
        }
    }
    out
}

#[test]
fn huge_and_tiny_coordinates_slice_the_same_shape() {
    let dir = tempfile::tempdir().unwrap();
    let mut layer_counts = Vec::new();
    let mut errors = Vec::new();
    for scale in [1.0, 1e12, 1e-12] {
        let name = format!("sphere_{scale:e}.xyz");
        fs::write(dir.path().join(&name), sphere_text(2000, scale, [0.0; 3])).unwrap();
        let json = slice_ok(dir.path(), &name, &[]);
        let points = contour_points(&json);
        assert!(
            points.len() > 500,
            "{name}: {} contour points",
            points.len()
        );
        let worst = points
            .iter()
            .map(|p| ((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() / scale - 1.0).abs())
            .fold(0.0, f64::max);
        // The MLS sphere lies about h²/2 inside the samples (h ≈ 0.23 here).
        assert!(worst < 0.05, "{name}: radius off by {worst}");
        layer_counts.push(json["layers"].as_array().unwrap().len());
        errors.push(worst);
    }
    // Scale invariance: the same layers and the same relative error at every scale.
    assert!(
        layer_counts.windows(2).all(|w| w[0] == w[1]),
        "{layer_counts:?}"
    );
    assert!(
        errors.iter().all(|e| (e - errors[0]).abs() < 1e-6),
        "{errors:?}"
    );
}

#[test]
fn far_clusters_slice_or_explain() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = sphere_text(1500, 1.0, [0.0; 3]);
    text.push_str(&sphere_text(1500, 1.0, [1e6; 3]));
    fs::write(dir.path().join("far.xyz"), text).unwrap();
    // Default parameters follow the model height (1e6): a few layers, which may miss the
    // small spheres; it must not fail.
    let json = slice_ok(dir.path(), "far.xyz", &[]);
    assert!(!json["layers"].as_array().unwrap().is_empty());
    // A fine cusp over a 1e6 height needs millions of layers: refused with the way out.
    let o = Command::new(env!("CARGO_BIN_EXE_mlsslice"))
        .args(["slice", "far.xyz", "-o", "fine.json", "--cusp", "0.01"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_fails_with(&o, &["layers", "raise the cusp"]);
    assert!(!dir.path().join("fine.json").exists());
}

#[test]
fn a_plane_along_the_axis_slices_into_open_segments() {
    let dir = tempfile::tempdir().unwrap();
    fs::copy(file("plane_vertical.xyz"), dir.path().join("p.xyz")).unwrap();
    let json = slice_ok(dir.path(), "p.xyz", &[]);
    let layers = json["layers"].as_array().unwrap();
    assert!(!layers.is_empty());
    for layer in layers {
        for c in layer["contours"].as_array().unwrap() {
            assert_eq!(c["closed"], false, "a plane's section is an open segment");
        }
    }
    let points = contour_points(&json);
    assert!(!points.is_empty());
    // On the plane y = 0, within the data's x range [0, 1.9] give or take h (a march goes
    // on until the weight sum drops: the data ends about h past the last point).
    let h = json["params"]["h"].as_f64().unwrap();
    assert!(points.iter().all(|p| p[1].abs() < 1e-3), "off the plane");
    assert!(
        points.iter().all(|p| (-h..=1.9 + h).contains(&p[0])),
        "past the data's edge"
    );
}

#[test]
fn ten_percent_far_outliers_still_slice_the_sphere() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = sphere_text(3000, 1.0, [0.0; 3]);
    // 300 outliers spread over a cube of side 6 (a deterministic LCG).
    let mut state = 12345u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 6.0 - 3.0
    };
    for _ in 0..300 {
        text.push_str(&format!("{} {} {}\n", next(), next(), next()));
    }
    fs::write(dir.path().join("o.xyz"), text).unwrap();
    fs::write(
        dir.path().join("clean.xyz"),
        sphere_text(3000, 1.0, [0.0; 3]),
    )
    .unwrap();
    let on_sphere = |p: &[f64; 3]| ((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - 1.0).abs();
    let clean = slice_ok(dir.path(), "clean.xyz", &["--cusp", "0.01"]);
    let clean_layers = clean["layers"].as_array().unwrap().len();
    for args in [
        &["--cusp", "0.01"][..],
        &["--outliers", "--cusp", "0.01"][..],
    ] {
        let json = slice_ok(dir.path(), "o.xyz", args);
        // Outliers make no contours of their own (their weight sums are too low to be a
        // surface): every contour point is on the sphere, one loop per layer through it.
        let points = contour_points(&json);
        assert!(points.len() > 1000, "{args:?}");
        let worst = points.iter().map(on_sphere).fold(0.0, f64::max);
        assert!(
            worst < 0.03,
            "{args:?}: a contour point {worst} off the sphere"
        );
        let layers = json["layers"].as_array().unwrap();
        for layer in layers {
            let z = layer["slice_height"].as_f64().unwrap();
            let loops = layer["contours"].as_array().unwrap().len();
            if z.abs() < 0.98 {
                assert_eq!(loops, 1, "{args:?}: {loops} loops at z = {z}");
            } else if z.abs() > 1.02 {
                assert_eq!(loops, 0, "{args:?}: loops at z = {z}, off the sphere");
            }
        }
        // Without the filter the outliers stretch the plan over their height (empty layers
        // there: 242 against 55 for the clean sphere); with it (69) the few outliers left
        // near the sphere stretch it a little.
        if args.contains(&"--outliers") {
            assert!(
                layers.len() < 2 * clean_layers,
                "{} layers, clean sphere {clean_layers}",
                layers.len()
            );
        } else {
            assert!(layers.len() > 2 * clean_layers, "{}", layers.len());
        }
    }
    let o = Command::new(env!("CARGO_BIN_EXE_mlsslice"))
        .args(["info", "o.xyz", "--outliers", "--json"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    let info: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let removed = info["outliers_removed"].as_u64().unwrap();
    assert!((240..=300).contains(&removed), "{removed} of 300 removed");
    assert!(info["points"].as_u64().unwrap() >= 3000);
}

/// The same contradictions at the library level: [`mls_slicer::plan_layers`] returns a
/// typed [`mls_slicer::PlanError`] for each.
#[test]
fn plan_layers_returns_typed_errors() {
    use mls_core::Vec3;
    use mls_slicer::{Field, PlanError, PlanOptions, SurfaceSample, plan_layers};
    let samples: Vec<SurfaceSample> = (0..20)
        .map(|i| SurfaceSample {
            height: f64::from(i) / 19.0,
            normal: Vec3::X,
            vertical_curvature: 0.0,
        })
        .collect();
    let ok = PlanOptions::default()
        .with_cusp(0.01)
        .with_layer_limits(0.01, 0.1);
    assert!(plan_layers(&samples, Vec3::Z, (0.0, 1.0), &ok).is_ok());
    let check = |opts: PlanOptions, axis: Vec3, range: (f64, f64), samples: &[SurfaceSample]| {
        plan_layers(samples, axis, range, &opts).unwrap_err()
    };
    let z = Vec3::Z;
    assert!(matches!(
        check(ok.with_cusp(-0.1), z, (0.0, 1.0), &samples),
        PlanError::InvalidValue {
            field: Field::Cusp,
            ..
        }
    ));
    assert!(matches!(
        check(ok.with_cusp(f64::NAN), z, (0.0, 1.0), &samples),
        PlanError::InvalidValue {
            field: Field::Cusp,
            ..
        }
    ));
    assert!(matches!(
        check(ok.with_layer_limits(0.5, 0.1), z, (0.0, 1.0), &samples),
        PlanError::ContradictoryLayerLimits { .. }
    ));
    assert!(matches!(
        check(ok.with_layer_limits(-1.0, 0.1), z, (0.0, 1.0), &samples),
        PlanError::InvalidValue {
            field: Field::LayerMin,
            ..
        }
    ));
    assert!(matches!(
        check(ok.with_uniform(Some(-1.0)), z, (0.0, 1.0), &samples),
        PlanError::InvalidValue {
            field: Field::Uniform,
            ..
        }
    ));
    assert!(matches!(
        check(ok, Vec3::ZERO, (0.0, 1.0), &samples),
        PlanError::InvalidAxis { .. }
    ));
    // A flat cloud across the axis: no height to slice.
    assert!(matches!(
        check(ok, z, (0.0, 0.0), &samples),
        PlanError::InvalidRange { .. }
    ));
    assert!(matches!(
        check(ok, z, (1.0, 0.0), &samples),
        PlanError::InvalidRange { .. }
    ));
    assert!(matches!(
        check(ok, z, (0.0, 1.0), &[]),
        PlanError::NoSamples
    ));
    let mut bad = samples.clone();
    bad[4].normal = Vec3::new(f64::NAN, 0.0, 0.0);
    assert!(matches!(
        check(ok, z, (0.0, 1.0), &bad),
        PlanError::InvalidSample { index: 4, .. }
    ));
    // Absurd layer counts: refused, not allocated.
    assert!(matches!(
        check(ok.with_layer_limits(1e-12, 1e-12), z, (0.0, 1e6), &samples),
        PlanError::TooManyLayers { .. }
    ));
}
