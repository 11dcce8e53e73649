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
fn output_is_identical_for_one_and_two_threads() {
    let (dir, run) = setup();
    for (threads, name) in [("1", "a.cli"), ("2", "b.cli")] {
        let o = run(&[
            "slice",
            "synth:torus:20000",
            "--threads",
            threads,
            "-o",
            name,
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let a = fs::read(dir.path().join("a.cli")).unwrap();
    let b = fs::read(dir.path().join("b.cli")).unwrap();
    assert!(a.len() > 1000);
    assert!(a == b, "thread count changed the output");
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
