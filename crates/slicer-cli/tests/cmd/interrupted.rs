//! Interrupted and concurrent runs: a slice killed at any moment leaves at the target
//! either the old file or a complete new one; Ctrl-C, SIGTERM and SIGHUP stop with code 130 and leave
//! nothing behind; two runs writing to different paths at once do not interfere.

use std::fs;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use super::util::*;

const SLICE: [&str; 6] = ["slice", "big.ply", "-q", "--cusp", "0.003", "-o"];

/// A torus of 25 000 points in `dir/big.ply` (about a second to slice).
fn big_cloud(dir: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_mlsslice"))
        .args(["synth", "torus", "-n", "25000", "-o", "big.ply"])
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
}

fn spawn(dir: &Path, out: &str) -> Child {
    Command::new(env!("CARGO_BIN_EXE_mlsslice"))
        .args(SLICE)
        .arg(out)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// The layers of a JSON output (the stats hold timings, which differ run to run).
fn layers(path: &Path) -> serde_json::Value {
    let json: serde_json::Value = serde_json::from_str(&fs::read_to_string(path).unwrap())
        .unwrap_or_else(|e| panic!("{} is not complete JSON: {e}", path.display()));
    json["layers"].clone()
}

/// Files in `dir` whose names start with `.out.json.` (temporary files of the writer).
fn partial_files(dir: &Path) -> Vec<String> {
    fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".out.json.") && n.ends_with(".partial"))
        .collect()
}

/// A full run to the reference output; returns its wall time.
fn reference(dir: &Path) -> Duration {
    let started = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_mlsslice"))
        .args(SLICE)
        .arg("ref.json")
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    started.elapsed()
}

#[test]
fn a_killed_run_leaves_the_old_file_or_a_complete_new_one() {
    let dir = tempfile::tempdir().unwrap();
    big_cloud(dir.path());
    let full = reference(dir.path());
    let expected = layers(&dir.path().join("ref.json"));
    let out = dir.path().join("out.json");
    let (mut old, mut new) = (0, 0);
    // SIGKILL at moments spread over the run, the end included: reading, building the
    // surface, tracing, writing (a few milliseconds), and after the rename.
    for fraction in [0.1, 0.4, 0.7, 0.9, 0.97, 1.0, 1.05, 1.2] {
        fs::write(&out, "old output").unwrap();
        let mut child = spawn(dir.path(), "out.json");
        std::thread::sleep(full.mul_f64(fraction));
        let _ = child.kill(); // it may have finished already
        let _ = child.wait().unwrap();
        let text = fs::read_to_string(&out).unwrap();
        if text == "old output" {
            old += 1;
        } else {
            assert_eq!(
                layers(&out),
                expected,
                "killed at {fraction}: a different output"
            );
            new += 1;
        }
        // A SIGKILL during the write can leave the writer's temporary file (nothing runs to
        // remove it), never anything at the target.
        for name in partial_files(dir.path()) {
            fs::remove_file(dir.path().join(name)).unwrap();
        }
    }
    eprintln!("killed runs: {old} left the old file, {new} a complete new one");
    assert!(
        old > 0,
        "every kill came too late: the test did not interrupt anything"
    );
}

/// Sends `signal` (a `kill -SIGNAL` name) at 30% and 70% of a run: exit 130, the
/// handler's message, the old output intact, no temporary file. Returns how many runs the
/// signal interrupted (a run may finish before a late signal).
#[cfg(unix)]
fn interrupt_with(signal: &str) -> usize {
    let dir = tempfile::tempdir().unwrap();
    big_cloud(dir.path());
    let full = reference(dir.path());
    let out = dir.path().join("out.json");
    let mut interrupted = 0;
    for fraction in [0.3, 0.7] {
        fs::write(&out, "old output").unwrap();
        let child = spawn(dir.path(), "out.json");
        std::thread::sleep(full.mul_f64(fraction));
        let sent = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        let o = child.wait_with_output().unwrap();
        let err = stderr(&o);
        if o.status.success() {
            // Finished before the signal arrived (a very slow start of `kill`).
            continue;
        }
        assert_eq!(o.status.code(), Some(130), "SIG{signal}: {err}");
        assert!(
            err.contains("error: interrupted (Ctrl-C, SIGTERM or SIGHUP)")
                && err.contains("no partial output left")
                && !err.contains("panicked"),
            "SIG{signal}: {err}"
        );
        assert_eq!(fs::read_to_string(&out).unwrap(), "old output");
        assert!(partial_files(dir.path()).is_empty(), "temporary file left");
        interrupted += 1;
    }
    interrupted
}

#[cfg(unix)]
#[test]
fn ctrl_c_stops_with_130_and_leaves_nothing() {
    assert!(interrupt_with("INT") > 0, "no run was interrupted");
}

/// SIGTERM (what `kill`, systemd and container runtimes send) and SIGHUP (a closed
/// terminal) are handled like Ctrl-C; before the `termination` feature of `ctrlc` they
/// ended the process at once and could leave a `.partial` file.
#[cfg(unix)]
#[test]
fn sigterm_and_sighup_stop_like_ctrl_c() {
    assert!(
        interrupt_with("TERM") > 0,
        "no run was interrupted by SIGTERM"
    );
    assert!(
        interrupt_with("HUP") > 0,
        "no run was interrupted by SIGHUP"
    );
}

#[test]
fn concurrent_runs_to_different_paths_do_not_interfere() {
    let dir = tempfile::tempdir().unwrap();
    big_cloud(dir.path());
    reference(dir.path());
    let expected = layers(&dir.path().join("ref.json"));
    let children: Vec<Child> = ["a.json", "b.json"]
        .iter()
        .map(|out| spawn(dir.path(), out))
        .collect();
    for child in children {
        let o = child.wait_with_output().unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
    }
    for out in ["a.json", "b.json"] {
        assert_eq!(layers(&dir.path().join(out)), expected, "{out}");
    }
    let names: Vec<String> = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".partial"))
        .collect();
    assert!(names.is_empty(), "{names:?}");
}
