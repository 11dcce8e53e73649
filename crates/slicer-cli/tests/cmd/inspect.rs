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
fn info_merges_exact_duplicates_for_the_spacing() {
    // The same 2000 points written once and three times: the same spacing and h, and the
    // copies counted (unmerged, the 16 nearest would be about 5 distinct points and the
    // spacing about half).
    let (dir, run) = setup();
    let cloud = mls_core::synth::sphere(2000, 1.0, mls_core::synth::Sampling::Random(9));
    let write = |name: &str, copies: usize| {
        let text: String = cloud
            .positions
            .iter()
            .flat_map(|p| std::iter::repeat_n(format!("{} {} {}\n", p.x, p.y, p.z), copies))
            .collect();
        std::fs::write(dir.path().join(name), text).unwrap();
    };
    write("once.xyz", 1);
    write("thrice.xyz", 3);
    let info = |name: &str| -> serde_json::Value {
        let o = run(&["info", name, "--json"]);
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_str(&stdout(&o)).unwrap()
    };
    let (once, thrice) = (info("once.xyz"), info("thrice.xyz"));
    assert_eq!(once["duplicates_removed"], 0);
    assert_eq!(thrice["points"], 6000);
    assert_eq!(thrice["duplicates_removed"], 4000);
    assert_eq!(thrice["spacing"], once["spacing"]);
    assert_eq!(thrice["suggested_h"], once["suggested_h"]);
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

/// Query points on the unit sphere with |z| ≤ 0.6, on a Fibonacci spiral.
fn band_queries(n: usize) -> Vec<String> {
    let golden = std::f64::consts::PI * (3.0 - 5.0_f64.sqrt());
    (0..n)
        .map(|i| {
            #[allow(clippy::cast_precision_loss)]
            let (i, n) = (i as f64, n as f64);
            let z = 0.6 * (1.0 - 2.0 * (i + 0.5) / n);
            let r = (1.0 - z * z).sqrt();
            let (sin, cos) = (golden * i).sin_cos();
            format!("{},{},{z}", r * cos, r * sin)
        })
        .collect()
}

/// Runs `probe CLOUD --h 0.1 --json` at `queries` with `extra` flags; one object a query.
fn probe_all(
    run: &impl Fn(&[&str]) -> std::process::Output,
    cloud: &str,
    queries: &[String],
    extra: &[&str],
) -> Vec<serde_json::Value> {
    let mut args = vec!["probe", cloud, "--h", "0.1", "--json"];
    for q in queries {
        args.extend(["--at", q.as_str()]);
    }
    args.extend(extra);
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// Relative errors of the section curvature against the unit sphere's, −1/√(1 − z²) at
/// the projected point's height: (max, rms).
fn section_errors(
    reports: &[serde_json::Value],
    key: &dyn Fn(&serde_json::Value) -> f64,
) -> (f64, f64) {
    let errors: Vec<f64> = reports
        .iter()
        .map(|v| {
            let z = v["projected"][2].as_f64().unwrap();
            let exact = -1.0 / (1.0 - z * z).sqrt();
            (key(v) - exact).abs() / exact.abs()
        })
        .collect();
    #[allow(clippy::cast_precision_loss)]
    let rms = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
    (errors.iter().copied().fold(0.0, f64::max), rms)
}

#[test]
fn probe_meets_the_random_sphere_target_with_defaults() {
    // Issue 12: a random 20 000-point unit sphere with its normals, h = 0.1, |z| ≤ 0.6:
    // section curvature within 5% at most and 2% rms, through `mlsslice probe` with the
    // default estimator (the slicer's), which the report names.
    let (_dir, run) = setup();
    let o = run(&[
        "synth", "sphere", "-n", "20000", "--random", "7", "-o", "s.ply",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let queries = band_queries(300);
    let reports = probe_all(&run, "s.ply", &queries, &[]);
    assert_eq!(reports.len(), queries.len());
    let estimator = mls_core::CurvatureEstimator::DEFAULT.name();
    for v in &reports {
        assert_eq!(v["curvature_estimator"], estimator.as_str(), "{v}");
    }
    let (max, rms) = section_errors(&reports, &|v| v["section_curvature"].as_f64().unwrap());
    println!("default estimator: max {max:.4}, rms {rms:.4}");
    assert!(max <= 0.05, "max section-curvature error {max}");
    assert!(rms <= 0.02, "rms section-curvature error {rms}");
    // The closed formula is reported beside. On the APSS surface (the default since issue
    // 14) of a sphere it is exact too (the fitted spheres are the sphere); on Amenta–Kil's
    // it is not, which is where the estimator makes the difference.
    let (closed_max, _) = section_errors(&reports, &|v| {
        v["closed_form"]["section_curvature"].as_f64().unwrap()
    });
    println!("closed form: max {closed_max:.4}");
    assert!(closed_max <= 0.05, "{closed_max}");
}

#[test]
fn probe_reports_the_estimator_it_is_given() {
    let (_dir, run) = setup();
    let o = run(&[
        "synth", "sphere", "-n", "20000", "--random", "7", "-o", "s.ply",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let queries = band_queries(40);
    let closed = probe_all(&run, "s.ply", &queries, &["--curvature", "closed"]);
    let quadric = probe_all(&run, "s.ply", &queries, &["--curvature", "quadric"]);
    let smoothed = probe_all(&run, "s.ply", &queries, &["--curvature", "smoothed"]);
    for (reports, name) in [
        (&closed, mls_core::CurvatureEstimator::ClosedForm.name()),
        (&quadric, mls_core::CurvatureEstimator::DEFAULT.name()),
        (
            &smoothed,
            mls_core::CurvatureEstimator::DEFAULT_SMOOTHED.name(),
        ),
    ] {
        for v in reports {
            assert_eq!(v["curvature_estimator"], name.as_str(), "{v}");
        }
    }
    let mut differ = 0;
    for ((c, q), s) in closed.iter().zip(&quadric).zip(&smoothed) {
        // The closed form is the same field in every run, and is what `closed` reports.
        assert_eq!(c["closed_form"], q["closed_form"]);
        assert_eq!(c["closed_form"], s["closed_form"]);
        let (a, b) = (
            c["section_curvature"].as_f64().unwrap(),
            c["closed_form"]["section_curvature"].as_f64().unwrap(),
        );
        assert!((a - b).abs() <= 1e-12 * b.abs(), "{a} vs {b}");
        if q["section_curvature"] != c["section_curvature"]
            && s["section_curvature"] != c["section_curvature"]
        {
            differ += 1;
        }
    }
    // The estimators answer differently from the closed form (on a random cloud they
    // agree nowhere to the last bit).
    assert_eq!(differ, queries.len());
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
