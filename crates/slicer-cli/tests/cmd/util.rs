//! Helpers: run the binary in a temporary directory.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The real data folder, or `None` (with a message) when it is absent.
pub fn real_data() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/real");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("skipping: {} is absent", dir.display());
        None
    }
}

/// A temporary directory and a command for the binary running in it.
pub fn setup() -> (tempfile::TempDir, impl Fn(&[&str]) -> Output) {
    let dir = tempfile::tempdir().unwrap();
    let cwd = dir.path().to_path_buf();
    let run = move |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_mlsslice"))
            .args(args)
            .current_dir(&cwd)
            .output()
            .unwrap()
    };
    (dir, run)
}

/// Writes `noisy.ply` with `run`: a 20 000-point unit sphere with noise 0.003, whose MLS
/// surface ripples between the heights the planning samples predict.
pub fn write_noisy_sphere(run: &impl Fn(&[&str]) -> Output) {
    let o = run(&[
        "synth",
        "sphere",
        "-o",
        "noisy.ply",
        "-n",
        "20000",
        "--noise",
        "0.003",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts failure with a message containing every needle, and no panic.
pub fn assert_fails_with(o: &Output, needles: &[&str]) {
    let err = stderr(o);
    assert!(
        !o.status.success(),
        "expected failure, got success; stderr: {err}"
    );
    assert!(!err.contains("panicked"), "panic: {err}");
    for n in needles {
        assert!(err.contains(n), "stderr lacks {n:?}: {err}");
    }
}
