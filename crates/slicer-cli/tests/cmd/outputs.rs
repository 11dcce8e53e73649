//! Outputs that must not be replaced, checked before the work: the input itself, a folder
//! that does not exist, standard output, a device.

use std::fs;

use crate::util::{assert_fails_with, setup, stderr, stdout};

#[test]
fn the_input_is_never_overwritten_and_missing_folders_are_found_first() {
    let (dir, run) = setup();
    let o = run(&["synth", "sphere", "-o", "s.ply", "-n", "2000"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let scan = fs::read(dir.path().join("s.ply")).unwrap();
    // The scan as its own output, directly and through another spelling of its path.
    for out in ["s.ply", "./s.ply"] {
        let o = run(&["slice", "s.ply", "-o", out, "--format", "json", "-q"]);
        assert_fails_with(&o, &["refusing to overwrite the input"]);
        assert_eq!(fs::read(dir.path().join("s.ply")).unwrap(), scan);
    }
    // A folder that does not exist is named before any slicing (no summary, no
    // partial file).
    let o = run(&["slice", "s.ply", "-o", "no/such/out.json"]);
    assert_fails_with(&o, &["no/such", "does not exist"]);
    assert!(!stderr(&o).contains("layers"), "{}", stderr(&o));
    let o = run(&["slice", "s.ply", "-o", "out/", "--format", "json"]);
    assert_fails_with(&o, &["folder"]);
}

#[test]
fn dash_is_standard_output_and_devices_are_written_into() {
    let (_dir, run) = setup();
    let o = run(&[
        "slice",
        "synth:sphere:2000",
        "-o",
        "-",
        "--format",
        "json",
        "--uniform",
        "0.5",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(json["layers"].as_array().unwrap().len(), 4);
    // /dev/null stays a device (it is written into, never replaced by a file).
    let o = run(&[
        "slice",
        "synth:sphere:2000",
        "-o",
        "/dev/null",
        "--format",
        "cli",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!fs::metadata("/dev/null").unwrap().is_file());
    // A full device is an error, not a silent success.
    if std::path::Path::new("/dev/full").exists() {
        let o = run(&[
            "slice",
            "synth:sphere:2000",
            "-o",
            "/dev/full",
            "--format",
            "cli",
            "-q",
        ]);
        assert_fails_with(&o, &["No space left"]);
    }
}
