//! `slice`, end to end.

use std::fs;

use super::util::*;

fn layers(json: &serde_json::Value) -> &Vec<serde_json::Value> {
    json["layers"].as_array().unwrap()
}

#[test]
fn sphere_slices_into_closed_circles_on_their_planes() {
    let (dir, run) = setup();
    let o = run(&[
        "slice",
        "synth:sphere:20000",
        "--h",
        "0.1",
        "--cusp",
        "0.01",
        "-o",
        "s.json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("s.json")).unwrap()).unwrap();
    assert_eq!(v["version"], 1);
    let ls = layers(&v);
    assert!(ls.len() > 20, "{} layers", ls.len());
    assert_eq!(v["stats"]["layers"].as_u64().unwrap() as usize, ls.len());
    let mut previous_top = f64::NEG_INFINITY;
    for l in ls {
        let (bottom, top, z) = (
            l["bottom"].as_f64().unwrap(),
            l["top"].as_f64().unwrap(),
            l["slice_height"].as_f64().unwrap(),
        );
        assert!(bottom < top && bottom <= z && z <= top);
        if previous_top.is_finite() {
            assert!((bottom - previous_top).abs() < 1e-12, "gap between layers");
        }
        previous_top = top;
        for c in l["contours"].as_array().unwrap() {
            assert_eq!(c["closed"], true);
            for p in c["points"].as_array().unwrap() {
                assert!((p[2].as_f64().unwrap() - z).abs() < 1e-12);
            }
        }
    }
    assert!(v["stats"]["max_chord_error"].as_f64().unwrap() <= 0.005 + 1e-12);
}

#[test]
fn the_local_h_slices_a_sphere_into_closed_circles() {
    let (dir, run) = setup();
    let o = run(&[
        "slice",
        "synth:sphere:5000",
        "--h",
        "local",
        "--cusp",
        "0.02",
        "-o",
        "s.json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("s.json")).unwrap()).unwrap();
    // The reported h is the median of the per-point scales, between 1.25 and 4 spacings
    // of the unit sphere's 5 000 points (spacing ≈ 0.05).
    let h = v["params"]["h"].as_f64().unwrap();
    assert!(h > 0.04 && h < 0.3, "h {h}");
    let ls = layers(&v);
    assert!(ls.len() > 10, "{} layers", ls.len());
    for l in ls {
        for c in l["contours"].as_array().unwrap() {
            assert_eq!(c["closed"], true);
            for p in c["points"].as_array().unwrap() {
                let r = (0..3)
                    .map(|i| p[i].as_f64().unwrap().powi(2))
                    .sum::<f64>()
                    .sqrt();
                assert!((r - 1.0).abs() < 0.01, "a contour point at radius {r}");
            }
        }
    }
}

#[test]
fn output_is_identical_for_one_and_two_threads() {
    let (dir, run) = setup();
    // The same slice at 1 and 2 threads, written to two files: their bytes.
    let both = |args: &[&str], names: [&str; 2]| {
        let outputs = [("1", names[0]), ("2", names[1])].map(|(threads, name)| {
            let mut all = vec!["slice"];
            all.extend_from_slice(args);
            all.extend(["--threads", threads, "-o", name, "--quiet"]);
            let o = run(&all);
            assert!(o.status.success(), "{}", stderr(&o));
            fs::read(dir.path().join(name)).unwrap()
        });
        let [a, b] = outputs;
        (a, b)
    };
    let (a, b) = both(&["synth:torus:20000"], ["a.cli", "b.cli"]);
    assert!(a.len() > 1000);
    assert!(a == b, "thread count changed the output");
    // Containment refined by the measurement (a noisy sphere's ripples: sections added at
    // the heights of the farthest wall points) is the same for any thread count too.
    write_noisy_sphere(&run);
    let (c, d) = both(
        &["noisy.ply", "--cusp", "0.005", "--containment", "excess"],
        ["c.cli", "d.cli"],
    );
    assert!(c == d, "thread count changed the contained output");
}

#[test]
fn every_format_is_written() {
    let (dir, run) = setup();
    for name in ["c.json", "c.cli", "c.clib", "c.svg", "c.gcode"] {
        let o = run(&[
            "slice",
            "synth:can:8000",
            "--cusp",
            "0.02",
            "-o",
            name,
            "--quiet",
        ]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        assert!(
            fs::metadata(dir.path().join(name)).unwrap().len() > 100,
            "{name} is nearly empty"
        );
    }
    let gcode = fs::read_to_string(dir.path().join("c.gcode")).unwrap();
    assert!(gcode.contains(";LAYER:0") && gcode.contains("G1 "));
}

#[test]
fn projection_method_runs_as_the_baseline() {
    let (dir, run) = setup();
    let o = run(&[
        "slice",
        "synth:sphere:20000",
        "--method",
        "projection",
        "--uniform",
        "0.1",
        "-o",
        "p.json",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("p.json")).unwrap()).unwrap();
    assert_eq!(layers(&v).len(), 20);
    assert!(v["stats"]["contour_points"].as_u64().unwrap() > 100);
}

/// The largest |‖p‖ − 1| over the contour points of a unit sphere's slice, and its sign.
fn sphere_radius_error(args: &[&str]) -> f64 {
    let (dir, run) = setup();
    let mut all = vec![
        "slice",
        "synth:sphere:20000",
        "--cusp",
        "0.02",
        "-o",
        "s.json",
    ];
    all.extend_from_slice(args);
    let o = run(&all);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("s.json")).unwrap()).unwrap();
    let mut worst: f64 = 0.0;
    for l in layers(&v) {
        for c in l["contours"].as_array().unwrap() {
            for p in c["points"].as_array().unwrap() {
                let r = (0..3)
                    .map(|i| p[i].as_f64().unwrap().powi(2))
                    .sum::<f64>()
                    .sqrt();
                if (r - 1.0).abs() > worst.abs() {
                    worst = r - 1.0;
                }
            }
        }
    }
    worst
}

#[test]
fn the_surface_flag_chooses_apss_or_amenta_kil() {
    // APSS (the default) is the sphere itself; Amenta–Kil's sphere is smaller by about
    // h²/2 (h = 2.5 × spacing ≈ 0.044 here: 1e-3).
    let apss = sphere_radius_error(&[]);
    let ak = sphere_radius_error(&["--surface", "ak"]);
    assert!(apss.abs() < 1e-6, "APSS radius error {apss:e}");
    assert!(ak < -5e-4, "Amenta–Kil radius error {ak:e}");
    let (_dir, run) = setup();
    assert_fails_with(
        &run(&[
            "slice",
            "synth:sphere:2000",
            "--surface",
            "rimls",
            "-o",
            "x.json",
        ]),
        &["--surface", "rimls"],
    );
}

#[test]
fn h_auto_reads_the_noise_and_h_factor_fixes_the_multiple() {
    let (dir, run) = setup();
    let h_of = |args: &[&str]| {
        let mut all = vec!["slice", "synth:can:5000", "--cusp", "0.05", "-o", "c.json"];
        all.extend_from_slice(args);
        let o = run(&all);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let v: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(dir.path().join("c.json")).unwrap()).unwrap();
        v["params"]["h"].as_f64().unwrap()
    };
    let o = run(&["info", "synth:can:5000", "--json"]);
    let info: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let spacing = info["spacing"].as_f64().unwrap();
    // A clean cloud: the noise rule keeps 2.5 spacings.
    assert!((h_of(&[]) / spacing - 2.5).abs() < 1e-9);
    assert!((h_of(&["--h-factor", "3"]) / spacing - 3.0).abs() < 1e-9);
    let per_point = h_of(&["--h", "data"]);
    assert!(
        per_point > 1.9 * spacing && per_point < 6.1 * spacing,
        "{per_point}"
    );
    assert_fails_with(
        &run(&["slice", "synth:can:5000", "--h", "maybe", "-o", "x.json"]),
        &["--h", "auto", "data"],
    );
}

#[test]
fn data_edge_off_is_the_earlier_behaviour_and_bad_values_are_refused() {
    let (_dir, run) = setup();
    let o = run(&[
        "slice",
        "synth:sphere:5000",
        "--data-edge",
        "off",
        "--cusp",
        "0.05",
        "-o",
        "s.json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_fails_with(
        &run(&[
            "slice",
            "synth:sphere:5000",
            "--data-edge",
            "sometimes",
            "-o",
            "x.json",
        ]),
        &["--data-edge", "sometimes"],
    );
}

#[test]
fn restack_takes_the_cans_slack_and_is_the_same_on_any_thread_count() {
    let (dir, run) = setup();
    let slice = |name: &str, extra: &[&str]| {
        let mut args = vec!["slice", "synth:can:30000", "-o", name];
        args.extend_from_slice(extra);
        let o = run(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value =
            serde_json::from_slice(&fs::read(dir.path().join(name)).unwrap()).unwrap();
        (v, stderr(&o))
    };
    let (on, summary) = slice("on.json", &["--threads", "2"]);
    let (on1, _) = slice("on1.json", &["--threads", "1"]);
    let (off, off_summary) = slice("off.json", &["--restack", "off"]);
    let restacked = on["stats"]["restacked"].as_u64().unwrap();
    assert!(restacked >= 1, "{summary}");
    assert!(
        summary.contains(&format!("{restacked} run(s) restacked")),
        "{summary}"
    );
    assert_eq!(off["stats"]["restacked"].as_u64(), Some(0));
    assert!(off_summary.contains("0 run(s) restacked"), "{off_summary}");
    // Fewer layers, every one still measured within the bound.
    assert!(layers(&on).len() < layers(&off).len());
    let cusp = on["params"]["cusp"].as_f64().unwrap();
    let within_the_bound = |v: &serde_json::Value| {
        for l in layers(v) {
            let m = l["measured"]["cusp"].as_f64().unwrap();
            assert!(
                m <= cusp * (1.0 + 1e-3),
                "layer at {}: {m} > {cusp}",
                l["bottom"]
            );
        }
    };
    within_the_bound(&on);
    assert_eq!(
        on["layers"], on1["layers"],
        "thread count changed the restack"
    );
    // Every layer found by measuring: no more layers, each within the bound, the same
    // bits on one thread.
    let (all, all_summary) = slice("all.json", &["--restack", "all", "--threads", "2"]);
    let (all1, _) = slice("all1.json", &["--restack", "all", "--threads", "1"]);
    assert!(layers(&all).len() <= layers(&on).len(), "{all_summary}");
    within_the_bound(&all);
    assert_eq!(
        all["layers"], all1["layers"],
        "thread count changed the greedy"
    );
    assert_fails_with(
        &run(&[
            "slice",
            "synth:can:3000",
            "--restack",
            "maybe",
            "-o",
            "x.json",
        ]),
        &["--restack", "maybe"],
    );
}
