//! Issue 27: slab-wise slicing. `--slabs N` is the same bytes at any thread count; the
//! slabs sliced apart (`--slab K/N`) and merged are the bytes of `--slabs N`; a merge
//! refuses a missing, repeated or mismatched slab with a clear message.

use std::fs;

use super::util::*;

/// Runs `mlsslice ARGS`, asserting success.
fn ok(run: &impl Fn(&[&str]) -> std::process::Output, args: &[&str]) -> String {
    let o = run(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    stderr(&o)
}

/// The JSON document without its timings (`stats.seconds`, which a run measures).
fn without_seconds(bytes: &[u8]) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(bytes).unwrap();
    v["stats"].as_object_mut().unwrap().remove("seconds");
    v
}

#[test]
fn slabs_are_the_same_bytes_on_any_thread_count_and_merged_from_parts() {
    let (dir, run) = setup();
    let read = |name: &str| fs::read(dir.path().join(name)).unwrap();
    ok(
        &run,
        &["synth", "wine-glass", "-n", "12000", "-o", "glass.ply"],
    );
    let fdm = ["--process", "fdm", "--units", "40"];
    for threads in ["1", "2"] {
        let mut args = vec!["slice", "glass.ply", "--slabs", "3", "--threads", threads];
        args.extend(fdm);
        for out in ["gcode", "json"] {
            let name = format!("t{threads}.{out}");
            let mut a = args.clone();
            a.extend(["-o", &name, "--quiet"]);
            if out == "json" {
                // JSON holds the contours alone.
                a.retain(|x| !["--process", "fdm"].contains(x));
            }
            ok(&run, &a);
        }
    }
    assert!(
        read("t1.gcode") == read("t2.gcode"),
        "thread count changed the G-code"
    );
    assert_eq!(
        without_seconds(&read("t1.json")),
        without_seconds(&read("t2.json"))
    );
    let summary = ok(
        &run,
        &[
            "slice",
            "glass.ply",
            "--slabs",
            "3",
            "--process",
            "fdm",
            "--units",
            "40",
            "-o",
            "s.gcode",
        ],
    );
    assert!(
        summary.contains("slabs             3") && summary.contains("peak memory"),
        "{summary}"
    );

    // The slabs apart, in reverse order, then merged: the one-machine bytes.
    for (process, ext) in [(Some("fdm"), "gcode"), (None, "json")] {
        let mut parts = Vec::new();
        for k in [3, 1, 2] {
            let part = format!("part-{k}-{ext}.slab");
            let slab = format!("{k}/3");
            let mut args = vec!["slice", "glass.ply", "--slab", &slab, "--units", "40"];
            if let Some(p) = process {
                args.extend(["--process", p]);
            }
            args.extend(["-o", &part, "--quiet"]);
            ok(&run, &args);
            parts.push(part);
        }
        let merged = format!("merged.{ext}");
        let mut args = vec!["merge"];
        args.extend(parts.iter().map(String::as_str));
        args.extend(["-o", &merged, "--quiet"]);
        ok(&run, &args);
        let one = format!("t1.{ext}");
        if ext == "json" {
            assert_eq!(
                without_seconds(&read(&merged)),
                without_seconds(&read(&one))
            );
        } else {
            assert!(read(&merged) == read(&one), "merged G-code differs");
        }
    }
}

#[test]
fn merge_refuses_missing_repeated_and_mismatched_slabs() {
    let (dir, run) = setup();
    let sphere = "synth:sphere:4000";
    for (k, extra) in [
        ("1/3", ""),
        ("2/3", ""),
        ("3/3", ""),
        ("1/2", ""),
        ("2/3", "0.02"),
    ] {
        let name = if extra.is_empty() {
            format!("p{}.slab", k.replace('/', "of"))
        } else {
            "other.slab".to_owned()
        };
        let mut args = vec!["slice", sphere, "--slab", k, "-o", &name, "--quiet"];
        if !extra.is_empty() {
            args.extend(["--cusp", extra]);
        }
        ok(&run, &args);
    }
    let merge = |parts: &[&str]| {
        let mut args = vec!["merge"];
        args.extend(parts);
        args.extend(["-o", "out.cli"]);
        run(&args)
    };
    assert_fails_with(&merge(&["p1of3.slab", "p3of3.slab"]), &["2/3 missing"]);
    assert_fails_with(
        &merge(&["p1of3.slab", "p2of3.slab", "p2of3.slab", "p3of3.slab"]),
        &["2/3 is given twice", "p2of3.slab"],
    );
    assert_fails_with(
        &merge(&["p1of3.slab", "other.slab", "p3of3.slab"]),
        &["other.slab", "other settings"],
    );
    assert_fails_with(
        &merge(&["p1of3.slab", "p2of3.slab", "p1of2.slab"]),
        &["p1of2.slab", "2 slabs"],
    );
    fs::write(dir.path().join("junk.slab"), "{\"hello\": 1}").unwrap();
    assert_fails_with(&merge(&["junk.slab"]), &["junk.slab", "not a .slab file"]);
    fs::write(
        dir.path().join("cut.slab"),
        "{\"header\": {\"format\": \"mlsslice-",
    )
    .unwrap();
    assert_fails_with(&merge(&["cut.slab"]), &["cut.slab", "not a .slab file"]);
    assert_fails_with(&merge(&["nope.slab"]), &["nope.slab"]);
    assert!(
        !dir.path().join("out.cli").exists(),
        "a refused merge wrote"
    );
    // A merge's output is never one of its parts.
    let o = run(&[
        "merge",
        "p1of3.slab",
        "p2of3.slab",
        "p3of3.slab",
        "-o",
        "p1of3.slab",
    ]);
    assert_fails_with(&o, &["p1of3.slab"]);
}
