//! The warnings of `slice` (issue 12, part 5): a `warning:` line on stderr and an entry in
//! the JSON's `stats.warnings`, one test each, and none on a clean part.

use std::fs;
use std::path::Path;

use super::util::*;

/// A deterministic uniform stream in [0, 1) (a 64-bit LCG; tests need no rand crate).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        #[allow(clippy::cast_precision_loss)]
        let x = (self.0 >> 11) as f64 / (1u64 << 53) as f64;
        x
    }

    /// A standard normal deviate (Box–Muller).
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.next().max(1e-300), self.next());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

fn write_xyz(path: &Path, points: &[[f64; 3]]) {
    let text: String = points
        .iter()
        .map(|p| format!("{} {} {}\n", p[0], p[1], p[2]))
        .collect();
    fs::write(path, text).unwrap();
}

/// Slices `input` to JSON with `extra` flags; the JSON and stderr. The run must succeed:
/// warnings never fail a run.
fn slice_json(
    dir: &Path,
    run: &impl Fn(&[&str]) -> std::process::Output,
    input: &str,
    extra: &[&str],
) -> (serde_json::Value, String) {
    let mut args = vec!["slice", input, "-o", "out.json", "--quiet"];
    args.extend(extra);
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = serde_json::from_str(&fs::read_to_string(dir.join("out.json")).unwrap()).unwrap();
    (v, stderr(&o))
}

/// The kinds in `stats.warnings`.
fn kinds(v: &serde_json::Value) -> Vec<String> {
    v["stats"]["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["kind"].as_str().unwrap().to_owned())
        .collect()
}

/// Asserts the warning `kind` is in the JSON and its message on a `warning:` line of
/// stderr (with `--quiet` too).
fn assert_warns(v: &serde_json::Value, err: &str, kind: &str) {
    let warning = v["stats"]["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|w| w["kind"] == kind)
        .unwrap_or_else(|| panic!("no {kind} warning in {}", v["stats"]["warnings"]));
    let message = warning["message"].as_str().unwrap();
    assert!(
        err.lines().any(|l| l == format!("warning: {message}")),
        "stderr lacks the {kind} line: {err}"
    );
}

#[test]
fn a_clean_sphere_warns_of_nothing() {
    let (dir, run) = setup();
    let (v, err) = slice_json(dir.path(), &run, "synth:sphere:20000", &[]);
    assert!(kinds(&v).is_empty(), "{}", v["stats"]["warnings"]);
    assert!(!err.contains("warning"), "{err}");
    assert_eq!(v["stats"]["samples_dropped"], 0);
}

#[test]
fn a_flat_patch_warns_that_it_is_flat_and_has_no_closed_contour() {
    // 400 coplanar points on the tilted plane x = z.
    let (dir, run) = setup();
    let mut rng = Lcg(1);
    let points: Vec<[f64; 3]> = (0..400)
        .map(|_| {
            let (a, b) = (2.0 * rng.next() - 1.0, 2.0 * rng.next() - 1.0);
            [a, b, a]
        })
        .collect();
    write_xyz(&dir.path().join("patch.xyz"), &points);
    let (v, err) = slice_json(dir.path(), &run, "patch.xyz", &[]);
    assert_warns(&v, &err, "flat_patch");
    assert_warns(&v, &err, "no_closed_contour");
    assert!(v["stats"]["contours"].as_u64().unwrap() > 0);
    assert_eq!(v["stats"]["contours"], v["stats"]["open_contours"]);
}

#[test]
fn a_gaussian_blob_warns_that_it_is_not_a_surface() {
    let (dir, run) = setup();
    let mut rng = Lcg(2);
    let points: Vec<[f64; 3]> = (0..500)
        .map(|_| [rng.normal(), rng.normal(), rng.normal()])
        .collect();
    write_xyz(&dir.path().join("blob.xyz"), &points);
    let (v, err) = slice_json(dir.path(), &run, "blob.xyz", &[]);
    assert_warns(&v, &err, "not_a_surface");
    assert!(!kinds(&v).contains(&"flat_patch".to_owned()));
}

#[test]
fn isolated_points_are_dropped_samples_and_counted() {
    // A sphere with ten stray points far outside it: their planning samples find no
    // surface and are dropped, counted and warned about.
    let (dir, run) = setup();
    let o = run(&["synth", "sphere", "-n", "8000", "-o", "s.xyz"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut text = fs::read_to_string(dir.path().join("s.xyz")).unwrap();
    for i in 0..10 {
        let a = f64::from(i) * 0.6;
        text.push_str(&format!(
            "{} {} {} {} {} {}\n",
            1.9 * a.cos(),
            1.9 * a.sin(),
            0.3,
            a.cos(),
            a.sin(),
            0.0
        ));
    }
    fs::write(dir.path().join("s.xyz"), text).unwrap();
    let (v, err) = slice_json(dir.path(), &run, "s.xyz", &["--cusp", "0.02"]);
    assert_warns(&v, &err, "dropped_samples");
    let dropped = v["stats"]["samples_dropped"].as_u64().unwrap();
    assert!((1..=10).contains(&dropped), "{dropped}");
    assert!(v["stats"]["samples"].as_u64().unwrap() > 1000);
}

#[test]
fn uniform_layers_over_the_bound_warn() {
    // Uniform layers are never split: thick ones on a sphere exceed the cusp near the
    // poles, as measured on the surface.
    let (dir, run) = setup();
    let (v, err) = slice_json(
        dir.path(),
        &run,
        "synth:sphere:20000",
        &["--cusp", "0.005", "--uniform", "0.2"],
    );
    assert_warns(&v, &err, "cusp_over_bound");
    let over = v["stats"]["cusp_violations"].as_u64().unwrap();
    assert!(over > 0);
    assert!(v["stats"]["measured"]["cusp"].as_f64().unwrap() > 0.005);
    assert_eq!(v["stats"]["splits"], 0);
    // Every layer over the bound is counted, and only those.
    let counted = v["layers"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|l| l["measured"]["cusp"].as_f64().unwrap() > 0.005 * (1.0 + 1e-3))
        .count() as u64;
    assert_eq!(counted, over);
}

#[test]
fn containment_in_all_three_modes_on_a_sphere() {
    // Excess and deficient: the outline is the union / intersection of the sections over
    // each layer, so even the layer holding the equator (up- and down-facing surface) is
    // contained, as measured on the surface; mid lies on both sides, and says nothing.
    let (dir, run) = setup();
    let cusp = 0.01;
    for (mode, wrong) in [("excess", "deficit"), ("deficient", "excess")] {
        let (v, err) = slice_json(
            dir.path(),
            &run,
            "synth:sphere:20000",
            &["--cusp", "0.01", "--containment", mode],
        );
        assert_eq!(v["params"]["containment"], mode);
        assert_eq!(v["stats"]["containment_violations"], 0, "{mode}: {err}");
        assert_eq!(v["stats"]["uncontained_contours"], 0);
        assert!(
            !kinds(&v).contains(&"containment_violated".to_owned()),
            "{err}"
        );
        for l in v["layers"].as_array().unwrap() {
            let side = l["measured"][wrong].as_f64().unwrap();
            assert!(
                side <= 1e-3 * cusp,
                "{mode}: layer {} {wrong} {side}",
                l["index"]
            );
        }
        // The equator's layer is not cut at the equator, yet its outline reaches it
        // (excess) or stays inside the narrowest section (deficient).
        let equator = v["layers"]
            .as_array()
            .unwrap()
            .iter()
            .find(|l| l["bottom"].as_f64().unwrap() < 0.0 && l["top"].as_f64().unwrap() > 0.0)
            .unwrap();
        let radius = equator["contours"][0]["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p[0].as_f64().unwrap().hypot(p[1].as_f64().unwrap()))
            .fold(0.0, f64::max);
        let cut = equator["slice_height"].as_f64().unwrap();
        let cut_radius = (1.0 - cut * cut).sqrt();
        if mode == "excess" {
            assert!(radius > cut_radius, "{radius} vs {cut_radius}");
        } else {
            assert!(radius <= cut_radius + 1e-3, "{radius} vs {cut_radius}");
        }
    }
    let (v, _) = slice_json(dir.path(), &run, "synth:sphere:20000", &["--cusp", "0.01"]);
    assert_eq!(v["params"]["containment"], "mid");
    assert_eq!(v["stats"]["containment_violations"], 0);
    assert_eq!(v["stats"]["uncontained_contours"], 0);
    // Mid's equator layer lies on both sides of the surface.
    let m = &v["stats"]["measured"];
    assert!(m["excess"].as_f64().unwrap() > 1e-3 * cusp);
    assert!(m["deficit"].as_f64().unwrap() > 1e-3 * cusp);
}

#[test]
fn open_contours_cannot_be_contained_and_warn() {
    // The upper half of a sphere: its sections are open arcs, which bound no area; excess
    // counts them as uncontained and warns, mid does not.
    let (dir, run) = setup();
    let o = run(&["synth", "sphere", "-n", "20000", "-o", "s.xyz"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = fs::read_to_string(dir.path().join("s.xyz")).unwrap();
    let upper: String = text
        .lines()
        .filter(|l| {
            l.split_whitespace()
                .nth(2)
                .and_then(|z| z.parse::<f64>().ok())
                .is_some_and(|z| {
                    z > 0.0
                        && l.split_whitespace()
                            .nth(1)
                            .is_some_and(|y| y.parse::<f64>().is_ok_and(|y| y > 0.0))
                })
        })
        .map(|l| format!("{l}\n"))
        .collect();
    fs::write(dir.path().join("quarter.xyz"), upper).unwrap();
    let (v, err) = slice_json(
        dir.path(),
        &run,
        "quarter.xyz",
        &["--cusp", "0.01", "--containment", "excess"],
    );
    let open = v["stats"]["open_contours"].as_u64().unwrap();
    assert!(open > 0);
    let uncontained = v["stats"]["uncontained_contours"].as_u64().unwrap();
    // Per layer, the most open contours of any one of its sections.
    assert!(uncontained > 0, "{uncontained} of {open}");
    assert_warns(&v, &err, "containment_violated");
    let (v, _) = slice_json(dir.path(), &run, "quarter.xyz", &["--cusp", "0.01"]);
    assert_eq!(v["stats"]["uncontained_contours"], 0);
    assert!(!kinds(&v).contains(&"containment_violated".to_owned()));
}

#[test]
fn a_noisy_sphere_is_contained_where_the_samples_miss_its_ripples() {
    // Noise ripples the MLS surface: its sections bulge between the heights the planning
    // samples predict. The measurement finds the walls inside the surface there, and the
    // layer takes the section at that height: no layer's walls lie inside by more than 1 %
    // of the cusp (the planner's sections alone: 3.2 %).
    let (dir, run) = setup();
    write_noisy_sphere(&run);
    let cusp = 0.005;
    let (v, err) = slice_json(
        dir.path(),
        &run,
        "noisy.ply",
        &["--cusp", "0.005", "--containment", "excess"],
    );
    let worst = v["layers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["measured"]["deficit"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!(worst <= 0.01 * cusp, "deficit {worst} ({err})");
}
