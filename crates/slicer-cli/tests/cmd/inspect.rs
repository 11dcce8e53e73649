//! `info`, `probe`, `normals`, `synth`.

use super::util::*;

#[test]
fn info_json_on_a_synthetic_sphere() {
    let (_dir, run) = setup();
    let o = run(&["info", "synth:sphere:5000", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["points"], 5000);
    assert_eq!(v["has_normals"], true);
    let spacing = v["spacing"].as_f64().unwrap();
    // 5000 points on 4π: one point per 2.5e-3, spacing ≈ 0.05.
    assert!(
        (spacing - (4.0 * std::f64::consts::PI / 5000.0).sqrt()).abs() < 0.01,
        "{spacing}"
    );
    assert!((v["suggested_h"].as_f64().unwrap() - 2.5 * spacing).abs() < 1e-12);
    for (k, want) in [("min", -1.0), ("max", 1.0)] {
        for c in v["bbox"][k].as_array().unwrap() {
            assert!((c.as_f64().unwrap() - want).abs() < 0.01);
        }
    }
}

#[test]
fn info_on_the_real_bunny() {
    let Some(data) = real_data() else { return };
    let (_dir, run) = setup();
    let path = data.join("stanford_bunny/reconstruction/bun_zipper.ply");
    let o = run(&["info", path.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["points"], 35947);
    assert_eq!(v["has_normals"], false);
    assert!((v["bbox"]["max"][1].as_f64().unwrap() - 0.18732).abs() < 1e-5);
}

#[test]
fn probe_reports_the_contract_fields() {
    let (_dir, run) = setup();
    let o = run(&[
        "probe",
        "synth:sphere:20000",
        "--h",
        "0.1",
        "--at",
        "0,0.3,1.02",
        "--at",
        "0.9,0,0",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let lines: Vec<serde_json::Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2);
    for v in &lines {
        for key in [
            "query",
            "projected",
            "normal",
            "g",
            "gradient",
            "section_curvature",
            "vertical_curvature",
            "iterations",
        ] {
            assert!(!v[key].is_null(), "missing {key} in {v}");
        }
        let p: Vec<f64> = v["projected"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        assert!((r - 1.0).abs() < 0.01, "projected radius {r}");
        assert!((v["vertical_curvature"].as_f64().unwrap() + 1.0).abs() < 0.02);
        assert!(v["section_curvature"].as_f64().unwrap() < 0.0);
    }
    // Inside the sphere, g is negative (it grows outward).
    assert!(lines[1]["g"].as_f64().unwrap() < 0.0);
}

#[test]
fn probe_far_from_the_data_fails_clearly() {
    let (_dir, run) = setup();
    let o = run(&["probe", "synth:sphere:2000", "--at", "5,5,5", "--json"]);
    assert!(!o.status.success());
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    assert!(v["error"].as_str().unwrap().contains("no surface near"));
}

#[test]
fn synth_then_normals_round_trip() {
    let (dir, run) = setup();
    let o = run(&["synth", "torus", "-o", "torus.ply", "-n", "8000"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&[
        "normals",
        "torus.ply",
        "-o",
        "torus_n.ply",
        "--recompute-normals",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("computed"));
    let given = mls_core::read_cloud(&dir.path().join("torus.ply")).unwrap();
    let computed = mls_core::read_cloud(&dir.path().join("torus_n.ply")).unwrap();
    assert_eq!(given.len(), computed.len());
    let agree = given
        .normals
        .as_ref()
        .unwrap()
        .iter()
        .zip(computed.normals.unwrap())
        .filter(|(a, b)| a.dot(*b) > 0.9)
        .count();
    assert!(
        agree as f64 >= 0.999 * given.len() as f64,
        "{agree} of {}",
        given.len()
    );
}
