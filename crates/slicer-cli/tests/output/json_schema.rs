//! `docs/layers.schema.json` against the JSON the library writes for a real slice.
//!
//! The schema is closed (`additionalProperties: false` everywhere), so a field added to the
//! document without updating the schema and `docs/json.md` fails here. The validator is a
//! small one written for this schema's keywords (JSON Schema draft 2020-12 semantics); it
//! refuses any keyword it does not implement rather than ignoring it.

use mls_core::synth::{self, Sampling};
use mls_slicer::{Format, Job, write_json};
use serde_json::{Value, json};

use crate::fixture::sample;

/// Keywords that only annotate: no effect on validity.
const ANNOTATIONS: [&str; 5] = ["$schema", "$id", "$defs", "title", "description"];

fn schema() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/layers.schema.json");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// JSON equality: numbers by value (`1` equals `1.0`).
fn same(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => x.as_f64() == y.as_f64(),
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(x, y)| same(x, y))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| same(v, w)))
        }
        _ => a == b,
    }
}

fn has_type(v: &Value, ty: &str) -> bool {
    match ty {
        "null" => v.is_null(),
        "boolean" => v.is_boolean(),
        "string" => v.is_string(),
        "array" => v.is_array(),
        "object" => v.is_object(),
        "number" => v.is_number(),
        // Draft 2020-12: any number with a zero fractional part.
        "integer" => v.is_u64() || v.is_i64() || v.as_f64().is_some_and(|x| x.fract() == 0.0),
        other => panic!("unknown type {other:?} in the schema"),
    }
}

/// Validates instances against `root`, collecting every error with its JSON pointer.
struct Validator<'a> {
    root: &'a Value,
}

impl Validator<'_> {
    fn errors(&self, v: &Value) -> Vec<String> {
        let mut out = Vec::new();
        self.check(self.root, v, "", &mut out);
        out
    }

    fn check(&self, s: &Value, v: &Value, at: &str, out: &mut Vec<String>) {
        let s = s
            .as_object()
            .unwrap_or_else(|| panic!("schema at {at:?} is not an object"));
        let here = if at.is_empty() { "/" } else { at };
        let err = |what: String| format!("{here}: {what}");
        for (key, arg) in s {
            match key.as_str() {
                k if ANNOTATIONS.contains(&k) => {}
                "$ref" => {
                    let r = arg.as_str().expect("$ref is a string");
                    let target = r
                        .strip_prefix('#')
                        .and_then(|p| self.root.pointer(p))
                        .unwrap_or_else(|| panic!("unresolved $ref {r:?}"));
                    self.check(target, v, at, out);
                }
                "type" => {
                    let ok = match arg {
                        Value::String(t) => has_type(v, t),
                        Value::Array(ts) => ts.iter().any(|t| has_type(v, t.as_str().unwrap())),
                        _ => panic!("bad type at {at:?}"),
                    };
                    if !ok {
                        out.push(err(format!("{v} is not of type {arg}")));
                    }
                }
                "const" => {
                    if !same(v, arg) {
                        out.push(err(format!("{v} is not {arg}")));
                    }
                }
                "enum" => {
                    if !arg.as_array().unwrap().iter().any(|e| same(v, e)) {
                        out.push(err(format!("{v} is not one of {arg}")));
                    }
                }
                "minimum" | "exclusiveMinimum" => {
                    let bound = arg.as_f64().unwrap();
                    if let Some(x) = v.as_f64()
                        && (x < bound || (key == "exclusiveMinimum" && x == bound))
                    {
                        out.push(err(format!("{x} is below the {key} {bound}")));
                    }
                }
                "minItems" | "maxItems" => {
                    let n = usize::try_from(arg.as_u64().unwrap()).unwrap();
                    if let Some(a) = v.as_array()
                        && (if key == "minItems" {
                            a.len() < n
                        } else {
                            a.len() > n
                        })
                    {
                        out.push(err(format!("{} items, {key} {n}", a.len())));
                    }
                }
                "items" => {
                    for (i, e) in v.as_array().into_iter().flatten().enumerate() {
                        self.check(arg, e, &format!("{at}/{i}"), out);
                    }
                }
                "required" => {
                    let names = arg.as_array().unwrap().iter().map(|n| n.as_str().unwrap());
                    if let Some(o) = v.as_object() {
                        for name in names.filter(|n| !o.contains_key(*n)) {
                            out.push(err(format!("required field {name:?} missing")));
                        }
                    }
                }
                "properties" => {
                    let o = v.as_object();
                    for (name, sub) in arg.as_object().unwrap() {
                        if let Some(x) = o.and_then(|o| o.get(name)) {
                            self.check(sub, x, &format!("{at}/{name}"), out);
                        }
                    }
                }
                "additionalProperties" => {
                    assert_eq!(
                        arg,
                        &json!(false),
                        "only additionalProperties: false is supported"
                    );
                    let known = s.get("properties").and_then(Value::as_object);
                    for name in v.as_object().into_iter().flat_map(serde_json::Map::keys) {
                        if !known.is_some_and(|k| k.contains_key(name)) {
                            out.push(err(format!("unknown field {name:?}")));
                        }
                    }
                }
                "oneOf" => {
                    let matching = arg
                        .as_array()
                        .unwrap()
                        .iter()
                        .filter(|b| {
                            let mut e = Vec::new();
                            self.check(b, v, at, &mut e);
                            e.is_empty()
                        })
                        .count();
                    if matching != 1 {
                        out.push(err(format!("{v} matches {matching} oneOf branches, not 1")));
                    }
                }
                other => panic!("keyword {other:?} (at {at:?}) is not supported by this validator"),
            }
        }
    }
}

/// The JSON of a real slice, as `Sliced::write_to` (and so the binary) writes it.
fn sliced_json(job: Job) -> Value {
    let sliced = job.run().expect("the job runs");
    let mut buf = Vec::new();
    sliced
        .write_to(&mut buf, Format::Json)
        .expect("JSON is written");
    serde_json::from_slice(&buf).expect("the output is JSON")
}

fn can() -> Job {
    let cloud = synth::named("can", 3000, Sampling::QuasiUniform).expect("can is a shape");
    Job::from_cloud(cloud)
}

fn assert_valid(what: &str, doc: &Value) {
    let schema = schema();
    let errors = Validator { root: &schema }.errors(doc);
    assert!(
        errors.is_empty(),
        "{what} does not match docs/layers.schema.json:\n  {}",
        errors.join("\n  ")
    );
}

#[test]
fn real_output_matches_the_documented_schema() {
    let mls = sliced_json(can());
    assert!(
        !mls["layers"].as_array().unwrap().is_empty(),
        "the can has layers"
    );
    assert_eq!(mls["params"]["method"], "mls");
    assert_valid("the can sliced by the MLS method", &mls);

    // The projection baseline: `method` is an object, no layer is measured (`measured`
    // left out of each layer, null in the stats).
    let projection = sliced_json(can().projection(None));
    assert!(projection["params"]["method"]["projection"]["band"].is_number());
    assert!(projection["stats"]["measured"].is_null());
    assert_valid("the can sliced by projection", &projection);

    // The fixture: adaptive layers without `measured`, hand-made seconds.
    let mut buf = Vec::new();
    write_json(&mut buf, &sample()).unwrap();
    assert_valid("the fixture", &serde_json::from_slice(&buf).unwrap());
}

/// An edit that breaks a valid document.
type Edit = fn(&mut Value);

#[test]
fn the_validator_rejects_what_the_schema_forbids() {
    let schema = schema();
    let validator = Validator { root: &schema };
    let mut buf = Vec::new();
    write_json(&mut buf, &sample()).unwrap();
    let good: Value = serde_json::from_slice(&buf).unwrap();
    assert_eq!(validator.errors(&good), Vec::<String>::new());

    // (edit, part of the error it must cause)
    let cases: [(Edit, &str); 12] = [
        (
            |d| d["stats"]["gpu"] = json!(1.0),
            r#"/stats: unknown field "gpu""#,
        ),
        (
            |d| d["layers"][1]["contours"][0]["id"] = json!(7),
            r#"/layers/1/contours/0: unknown field "id""#,
        ),
        (
            |d| drop(d["layers"][0].as_object_mut().unwrap().remove("thickness")),
            r#"/layers/0: required field "thickness" missing"#,
        ),
        (
            |d| drop(d["params"].as_object_mut().unwrap().remove("uniform")),
            r#"/params: required field "uniform" missing"#,
        ),
        (|d| d["version"] = json!(2), "/version: 2 is not 1"),
        (
            |d| d["params"]["containment"] = json!("inside"),
            "/params/containment: \"inside\" is not one of",
        ),
        (
            |d| d["params"]["method"] = json!({ "projection": {} }),
            "/params/method: ",
        ),
        (
            |d| d["layers"][0]["contours"][0]["points"][0] = json!([1.0, 2.0]),
            "/layers/0/contours/0/points/0: 2 items, minItems 3",
        ),
        (
            |d| d["layers"][0]["contours"][0]["points"][0][2] = Value::Null,
            r#"null is not of type "number""#,
        ),
        (
            |d| d["layers"][0]["measured"] = Value::Null,
            r#"/layers/0/measured: null is not of type "object""#,
        ),
        (
            |d| d["stats"]["layers"] = json!(-1),
            "/stats/layers: -1 is below the minimum 0",
        ),
        (
            |d| d["stats"]["warnings"] = json!([{ "kind": "bad_luck", "message": "" }]),
            "/stats/warnings/0/kind: ",
        ),
    ];
    for (edit, expect) in cases {
        let mut doc = good.clone();
        edit(&mut doc);
        let errors = validator.errors(&doc);
        assert!(
            errors.iter().any(|e| e.contains(expect)),
            "expected an error containing {expect:?}, got {errors:?}"
        );
    }
}
