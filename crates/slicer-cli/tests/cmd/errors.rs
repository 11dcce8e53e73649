//! Bad input: a clear message and a non-zero exit, never a panic, never a half file.

use std::fs;

use super::util::*;

#[test]
fn missing_and_malformed_files_are_named() {
    let (dir, run) = setup();
    assert_fails_with(&run(&["info", "nope.ply"]), &["nope.ply", "No such file"]);
    fs::write(dir.path().join("bad.ply"), "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 5          \n").unwrap();
    assert_fails_with(&run(&["info", "bad.ply"]), &["bad.ply", "line 9"]);
    fs::write(dir.path().join("empty.xyz"), "").unwrap();
    assert_fails_with(&run(&["info", "empty.xyz"]), &["empty.xyz"]);
    fs::write(dir.path().join("nan.xyz"), "0 0 0\n1 0 0\nnan 1 0\n0 1 1\n").unwrap();
    assert_fails_with(&run(&["info", "nan.xyz"]), &["nan.xyz", "line 3"]);
}

#[test]
fn degenerate_clouds_and_bad_h_are_explained() {
    let (dir, run) = setup();
    fs::write(
        dir.path().join("line.xyz"),
        (0..50)
            .map(|i| format!("{i} {i} {i}\n"))
            .collect::<String>(),
    )
    .unwrap();
    assert_fails_with(&run(&["info", "line.xyz"]), &["line"]);
    assert_fails_with(
        &run(&["probe", "synth:sphere:2000", "--at", "1,0,0", "--h", "1e-5"]),
        &["too small"],
    );
    assert_fails_with(
        &run(&["probe", "synth:sphere:2000", "--at", "1,0,0", "--h", "50"]),
        &["blurs"],
    );
    assert_fails_with(
        &run(&["probe", "synth:sphere:2000", "--at", "1,0"]),
        &["three numbers"],
    );
    assert_fails_with(
        &run(&[
            "probe",
            "synth:sphere:2000",
            "--at",
            "1,0,0",
            "--axis",
            "0,0,0",
        ]),
        &["zero length"],
    );
}

#[test]
fn bad_slice_parameters_are_refused_and_nothing_is_written() {
    let (dir, run) = setup();
    let out = dir.path().join("out.json");
    fs::write(&out, "precious").unwrap();
    for args in [
        vec!["--cusp", "-1"],
        vec!["--layer-min", "0.5", "--layer-max", "0.1"],
        vec!["--axis", "0,0,0"],
        vec!["--chord", "nan"],
        vec!["--threads", "0"],
        vec!["--slabs", "0"],
        vec!["--slab", "0/3"],
        vec!["--slab", "4/3"],
        vec!["--slab", "x"],
        vec!["--slabs", "2", "--slab", "1/2"],
    ] {
        let mut all = vec!["slice", "synth:sphere:3000", "-o", "out.json"];
        all.extend(args.iter());
        let o = run(&all);
        assert!(!o.status.success(), "{args:?} accepted");
        assert!(!stderr(&o).contains("panicked"));
        assert_eq!(
            fs::read_to_string(&out).unwrap(),
            "precious",
            "{args:?} clobbered the output"
        );
    }
    let files: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(files.len(), 1, "temporary files left behind");
    assert_fails_with(
        &run(&["slice", "synth:sphere:3000", "-o", "out.unknown"]),
        &["format"],
    );
}

/// `mlsslice view`: a clear error without the viewer; with one beside the binary, the
/// arguments (`--help` too) go to it and its exit code comes back.
#[cfg(unix)]
#[test]
fn view_runs_the_viewer_beside_the_binary_or_explains() {
    use std::os::unix::fs::PermissionsExt as _;
    let dir = tempfile::tempdir().unwrap();
    let empty_path = tempfile::tempdir().unwrap();
    let exe = dir.path().join("mlsslice");
    std::fs::copy(env!("CARGO_BIN_EXE_mlsslice"), &exe).unwrap();
    let run = |args: &[&str]| {
        std::process::Command::new(&exe)
            .args(args)
            .env("PATH", empty_path.path())
            .output()
            .unwrap()
    };
    let o = run(&["view", "scan.ply"]);
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("the viewer is not installed"), "{stderr}");
    assert!(
        stderr.contains("cargo install --path crates/viewer"),
        "{stderr}"
    );

    let fake = dir.path().join("mlsslice-view");
    std::fs::write(&fake, "#!/bin/sh\necho \"viewer got: $*\"\nexit 3\n").unwrap();
    std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
    let o = run(&["view", "scan.ply", "--axis", "y", "--help"]);
    assert_eq!(o.status.code(), Some(3));
    assert_eq!(
        String::from_utf8_lossy(&o.stdout),
        "viewer got: scan.ply --axis y --help\n"
    );
}
