use mls_slicer::{SliceResult, write_json};
use serde_json::Value;

use crate::fixture::{golden, sample, sample_with_nan};

fn as_f64(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

fn keys(v: &Value) -> Vec<&str> {
    let mut k: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    k.sort_unstable();
    k
}

#[test]
fn json_matches_the_version_1_schema_field_by_field() {
    let r = sample();
    let mut buf = Vec::new();
    write_json(&mut buf, &r).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();

    assert_eq!(v["version"], 1);
    let axis: Vec<f64> = v["axis"].as_array().unwrap().iter().map(as_f64).collect();
    assert_eq!(axis, vec![0.0, 0.0, 1.0]);
    for key in ["h", "cusp", "chord", "containment"] {
        assert!(v["params"].get(key).is_some(), "params.{key} missing");
    }
    assert_eq!(v["params"]["containment"], "mid");
    assert_eq!(as_f64(&v["params"]["h"]), 0.5);

    let layers = v["layers"].as_array().unwrap();
    assert_eq!(layers.len(), r.layers.len());
    for (lj, l) in layers.iter().zip(&r.layers) {
        assert_eq!(
            keys(lj),
            [
                "bottom",
                "contours",
                "index",
                "slice_height",
                "thickness",
                "top"
            ]
        );
        assert_eq!(lj["index"].as_u64().unwrap(), l.index as u64);
        assert_eq!(as_f64(&lj["bottom"]), l.bottom);
        assert_eq!(as_f64(&lj["top"]), l.top);
        assert_eq!(as_f64(&lj["thickness"]), l.thickness);
        assert_eq!(as_f64(&lj["slice_height"]), l.slice_height);
        let contours = lj["contours"].as_array().unwrap();
        assert_eq!(contours.len(), l.contours.len());
        for (cj, c) in contours.iter().zip(&l.contours) {
            assert_eq!(keys(cj), ["closed", "hole", "points"]);
            assert_eq!(cj["closed"].as_bool().unwrap(), c.closed);
            assert_eq!(cj["hole"].as_bool().unwrap(), c.hole);
            let pts = cj["points"].as_array().unwrap();
            assert_eq!(pts.len(), c.points.len());
            for (pj, p) in pts.iter().zip(&c.points) {
                let xyz: Vec<f64> = pj.as_array().unwrap().iter().map(as_f64).collect();
                assert_eq!(xyz, vec![p.x, p.y, p.z], "points are [x, y, z] arrays");
            }
        }
    }

    let stats = &v["stats"];
    assert_eq!(stats["points_in"], 1234);
    assert_eq!(stats["layers"], 3);
    assert_eq!(
        stats["contour_points"].as_u64().unwrap(),
        r.stats.contour_points as u64
    );
    assert_eq!(as_f64(&stats["seconds"]["total"]), 1.0);
    assert!(stats["seconds"].is_object());

    // Reads back to the same result exactly.
    let back: SliceResult = serde_json::from_str(&text).unwrap();
    assert_eq!(back, r);
    golden("sample.json", &text);
}

#[test]
fn json_refuses_non_finite_numbers_and_writes_nothing() {
    let mut buf = Vec::new();
    let err = write_json(&mut buf, &sample_with_nan()).unwrap_err();
    assert_eq!(err.kind(), std::io::ErrorKind::InvalidData);
    assert!(
        err.to_string().contains("layer 1 contour 2 point 1"),
        "{err}"
    );
    assert!(buf.is_empty());

    let mut r = sample();
    r.stats.seconds.plan = Some(f64::INFINITY);
    assert!(write_json(&mut buf, &r).is_err());
    let mut r = sample();
    r.layers[2].top = f64::NAN;
    assert!(write_json(&mut buf, &r).is_err());
    assert!(buf.is_empty());
}

#[test]
fn json_of_empty_layers_and_contours_is_valid() {
    let mut r = sample();
    r.layers[0].contours.clear();
    let mut buf = Vec::new();
    write_json(&mut buf, &r).unwrap();
    let back: SliceResult = serde_json::from_slice(&buf).unwrap();
    assert_eq!(back, r);
    r.layers.clear();
    buf.clear();
    write_json(&mut buf, &r).unwrap();
    let v: Value = serde_json::from_slice(&buf).unwrap();
    assert_eq!(v["layers"], Value::Array(Vec::new()));
}
