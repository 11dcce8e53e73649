//! `docs/cli.md` is every subcommand's `--help`, generated: this test fails when the
//! flags and the page drift apart, and `UPDATE_DOCS=1 cargo test -p mls-slicer --test cmd
//! cli_doc` rewrites the page.

use std::path::Path;
use std::process::Command;

/// The subcommands, in the order of the page.
const COMMANDS: [&str; 6] = ["slice", "merge", "info", "probe", "normals", "synth"];

fn help(args: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_mlsslice"))
        .args(args)
        .env("COLUMNS", "100")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

/// The page as the binary's help makes it.
fn page() -> String {
    let mut s = String::from(
        "# `mlsslice`: every command and flag\n\n\
         Generated from `mlsslice --help` and each subcommand's `--help` by the test\n\
         `crates/slicer-cli/tests/cmd/cli_doc.rs` (it fails when this page and the flags\n\
         drift apart; `UPDATE_DOCS=1 cargo test -p mls-slicer --test cmd cli_doc` rewrites\n\
         it). What the options do, at length: [usage.md](usage.md).\n\n",
    );
    s += "## `mlsslice`\n\n```text\n";
    s += &help(&["--help"]);
    s += "```\n";
    for c in COMMANDS {
        s += &format!("\n## `mlsslice {c}`\n\n```text\n");
        s += &help(&[c, "--help"]);
        s += "```\n";
    }
    s
}

#[test]
fn docs_cli_md_is_the_help_of_every_command() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/cli.md");
    let want = page();
    if std::env::var_os("UPDATE_DOCS").is_some() {
        std::fs::write(&path, &want).unwrap();
        return;
    }
    let have = std::fs::read_to_string(&path).unwrap_or_default();
    if have != want {
        let first = have
            .lines()
            .zip(want.lines())
            .position(|(a, b)| a != b)
            .map_or(have.lines().count().min(want.lines().count()), |i| i);
        panic!(
            "docs/cli.md differs from the binary's --help from line {} on; \
             UPDATE_DOCS=1 cargo test -p mls-slicer --test cmd cli_doc rewrites it",
            first + 1
        );
    }
    // Every long flag of `slice` is on the page (a sanity check of the generator).
    for flag in [
        "--cusp",
        "--chord",
        "--units",
        "--process",
        "--nozzle",
        "--threads",
    ] {
        assert!(want.contains(flag), "{flag} missing");
    }
}
