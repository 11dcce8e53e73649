//! Stanford `.conf` alignment files: several range scans brought into one frame.
//!
//! The format (written by Stanford's *scanalyze*, shipped with the Stanford 3D Scanning
//! Repository's range data) is one statement per line:
//!
//! ```text
//! camera tx ty tz qx qy qz qw          (the viewer's camera: ignored)
//! bmesh FILE tx ty tz qx qy qz qw      (a scan and its rigid transform)
//! ```
//!
//! Each scan `FILE` (relative to the `.conf`'s folder unless absolute) is read with the
//! ordinary readers, and every point becomes p' = R(q)ᵀ·p + t, where R(q) is the rotation
//! matrix of the unit quaternion q = (qx, qy, qz, qw) (scalar last) acting on column
//! vectors: p' = q* p q + t, the *inverse* rotation of q, then the translation. (scanalyze
//! multiplies row vectors, so its matrix is the transpose of the usual one.) Normals, when
//! every scan has them, are rotated the same way; when some scan lacks them the merged
//! cloud has none (they are estimated later).
//!
//! The convention was measured on the bunny (`cargo run --release -p mlsslice-experiments
//! --bin scans`): with R(q)ᵀ·p + t every scan lies at a median 0.06–0.08 mm (95th percentile
//! 0.26–0.4 mm) from `bun_zipper.ply`, which is in bun000's frame; with R(q)·p + t seven of
//! the ten scans are 16–86 mm away (median), and R(q)ᵀ·(p − t) misplaces four. The test
//! `crates/experiments/tests/accuracy/scans.rs` keeps it so.
//!
//! `mesh` is accepted as a synonym of `bmesh` (scanalyze writes both). Blank lines and
//! `#` comments are skipped. A quaternion must have length 1 within 10⁻³ (the files print
//! 6 significant digits); it is then normalised.

use std::io::BufRead;
use std::path::{Path, PathBuf};

use crate::cloud::PointCloud;
use crate::error::{Location, MlsError, Result};
use crate::math::Vec3;

use super::lines::{LineReader, utf8};
use super::{InputFormat, parse_number};

const FORMAT: &str = "CONF";

/// Largest accepted |‖q‖ − 1| of a `.conf` quaternion.
const QUAT_TOLERANCE: f64 = 1e-3;

/// One `bmesh` statement: a scan file and its rigid transform.
#[derive(Debug, Clone, PartialEq)]
struct Scan {
    line: usize,
    name: String,
    translation: Vec3,
    rotation: glam::DQuat,
}

/// Reads a `.conf` file from `reader`, resolving scan file names against `base` (the
/// `.conf`'s folder).
pub(super) fn read<R: BufRead>(reader: R, base: &Path) -> Result<PointCloud> {
    let scans = parse(reader)?;
    merge(&scans, base)
}

/// Parses every statement; the scans in file order.
fn parse<R: BufRead>(reader: R) -> Result<Vec<Scan>> {
    let mut lines = LineReader::new(reader, FORMAT);
    let mut scans = Vec::new();
    let mut last_line = 1;
    while let Some((line, bytes)) = lines.next_line()? {
        last_line = line;
        let text = utf8(FORMAT, line, bytes)?.trim();
        if text.is_empty() || text.starts_with('#') {
            continue;
        }
        let tokens: Vec<&str> = text.split_ascii_whitespace().collect();
        let err = |message: String| MlsError::parse(FORMAT, Location::Line(line), message);
        match tokens.as_slice() {
            ["camera", rest @ ..] => {
                let Ok(values) = <&[&str; 7]>::try_from(rest) else {
                    return Err(err(format!(
                        "expected 'camera tx ty tz qx qy qz qw' (7 numbers), found {} value(s)",
                        rest.len()
                    )));
                };
                // The camera is the viewer's, not the data's: checked, then ignored.
                numbers(values, &err)?;
            }
            [keyword @ ("bmesh" | "mesh"), rest @ ..] => {
                let Some((name, values)) = rest.split_first() else {
                    return Err(err(format!(
                        "expected '{keyword} FILE tx ty tz qx qy qz qw', found no file name"
                    )));
                };
                let Ok(values) = <&[&str; 7]>::try_from(values) else {
                    return Err(err(format!(
                        "expected '{keyword} FILE tx ty tz qx qy qz qw' (a file name and 7 \
                         numbers), found {} number(s) after {name:?}",
                        values.len()
                    )));
                };
                let [tx, ty, tz, qx, qy, qz, qw] = numbers(values, &err)?;
                let q = glam::DQuat::from_xyzw(qx, qy, qz, qw);
                let len = q.length();
                if !((len - 1.0).abs() <= QUAT_TOLERANCE) {
                    return Err(err(format!(
                        "the rotation quaternion (qx qy qz qw) = ({qx}, {qy}, {qz}, {qw}) has \
                         length {len:.6}, expected a unit quaternion (length 1 within \
                         {QUAT_TOLERANCE}); the identity is 0 0 0 1"
                    )));
                }
                scans.push(Scan {
                    line,
                    name: (*name).to_string(),
                    translation: Vec3::new(tx, ty, tz),
                    rotation: q / len,
                });
            }
            [keyword, ..] => {
                return Err(err(format!(
                    "unknown statement '{}': expected 'camera …' or 'bmesh FILE tx ty tz qx qy \
                     qz qw'",
                    keyword.chars().take(40).collect::<String>()
                )));
            }
            [] => {}
        }
    }
    if scans.is_empty() {
        return Err(MlsError::parse(
            FORMAT,
            Location::Line(last_line),
            "no 'bmesh FILE tx ty tz qx qy qz qw' line: the alignment names no scan",
        ));
    }
    Ok(scans)
}

/// Parses the seven finite numbers of a statement, naming the first bad one.
fn numbers(tokens: &[&str; 7], err: &dyn Fn(String) -> MlsError) -> Result<[f64; 7]> {
    const NAMES: [&str; 7] = ["tx", "ty", "tz", "qx", "qy", "qz", "qw"];
    let mut out = [0.0; 7];
    for ((token, name), value) in tokens.iter().zip(NAMES).zip(&mut out) {
        *value = parse_number(token)
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                err(format!(
                    "expected a finite number for {name}, found '{}'",
                    token.chars().take(40).collect::<String>()
                ))
            })?;
    }
    Ok(out)
}

/// Reads every scan, transforms it, and concatenates the points in file order.
fn merge(scans: &[Scan], base: &Path) -> Result<PointCloud> {
    let mut positions = Vec::new();
    let mut normals: Option<Vec<Vec3>> = Some(Vec::new());
    for scan in scans {
        let path: PathBuf = base.join(&scan.name);
        let err = |message: String| MlsError::parse(FORMAT, Location::Line(scan.line), message);
        if InputFormat::from_path(&path) == Some(InputFormat::Conf) {
            return Err(err(format!(
                "scan {:?} is itself a .conf file; nested alignments are not read (list its \
                 scans here instead)",
                scan.name
            )));
        }
        let cloud = super::read_cloud_file(&path, false).map_err(|e| {
            // `e` names the scan's full path (and its line or byte).
            err(format!("cannot read the scan {:?}: {e}", scan.name))
        })?;
        // The inverse rotation: see the module docs for the measurement behind it.
        let rotation = glam::DMat3::from_quat(scan.rotation.conjugate());
        positions.extend(
            cloud
                .positions
                .iter()
                .map(|p| rotation * *p + scan.translation),
        );
        normals = match (normals, cloud.normals) {
            (Some(mut all), Some(ns)) => {
                all.extend(ns.iter().map(|n| rotation * *n));
                Some(all)
            }
            _ => None,
        };
    }
    Ok(PointCloud { positions, normals })
}

#[cfg(test)]
mod tests {
    use std::io::Cursor;

    use super::*;

    const PLY: &[u8] = b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 0 0\n0 1 0\n";
    const PLY_N: &[u8] = b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n1 0 0 1 0 0\n";

    fn dir_with(files: &[(&str, &[u8])]) -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        for (name, bytes) in files {
            std::fs::write(dir.path().join(name), bytes).unwrap();
        }
        dir
    }

    /// Reads `conf` through `read_cloud` (as the CLI does) from a folder holding `a.ply`.
    fn read_conf_text(conf: &str) -> Result<PointCloud> {
        let dir = dir_with(&[
            ("a.ply", PLY),
            ("n.ply", PLY_N),
            ("x.conf", conf.as_bytes()),
        ]);
        super::super::read_cloud(&dir.path().join("x.conf"))
    }

    fn message(conf: &str) -> String {
        read_conf_text(conf).unwrap_err().to_string()
    }

    #[test]
    fn identity_and_translation_and_rotation() {
        let c = read_conf_text(
            "camera 0 0 1 0 0 0 1\n\n# a comment\nbmesh a.ply 0 0 0 0 0 0 1\nbmesh a.ply 10 20 30 0 0 0.7071067811865476 0.7071067811865476\n",
        )
        .unwrap();
        assert_eq!(c.len(), 4);
        assert!(c.normals.is_none());
        assert_eq!(c.positions[0], Vec3::new(1.0, 0.0, 0.0));
        // q = (0, 0, sin 45°, cos 45°) is 90° about +z; the points get its inverse,
        // −90° about +z: x → −y, y → x; then + t.
        assert!(c.positions[2].distance(Vec3::new(10.0, 19.0, 30.0)) < 1e-12);
        assert!(c.positions[3].distance(Vec3::new(11.0, 20.0, 30.0)) < 1e-12);
    }

    #[test]
    fn normals_are_rotated_and_dropped_when_some_scan_has_none() {
        let c = read_conf_text("bmesh n.ply 5 0 0 0 0 0.7071067811865476 0.7071067811865476\n")
            .unwrap();
        let n = c.normals.as_ref().unwrap();
        assert!(n[0].distance(-Vec3::Y) < 1e-12, "{n:?}");
        assert!(c.positions[0].distance(Vec3::new(5.0, -1.0, 0.0)) < 1e-12);
        let c = read_conf_text("bmesh n.ply 0 0 0 0 0 0 1\nbmesh a.ply 0 0 0 0 0 0 1\n").unwrap();
        assert_eq!(c.len(), 3);
        assert!(c.normals.is_none());
    }

    #[test]
    fn slightly_off_unit_quaternions_are_normalised() {
        let c = read_conf_text("mesh a.ply 0 0 0 0 0 0 1.0004\n").unwrap();
        assert!(c.positions[0].distance(Vec3::X) < 1e-12);
    }

    #[test]
    fn unknown_keyword_names_the_line() {
        let m = message("camera 0 0 0 0 0 0 1\nbmseh a.ply 0 0 0 0 0 0 1\n");
        assert!(m.contains("x.conf"), "{m}");
        assert!(m.contains("CONF line 2"), "{m}");
        assert!(m.contains("unknown statement 'bmseh'"), "{m}");
    }

    #[test]
    fn wrong_field_counts_name_the_line() {
        let m = message("bmesh a.ply 0 0 0 0 0 1\n");
        assert!(
            m.contains("CONF line 1") && m.contains("found 6 number(s)"),
            "{m}"
        );
        let m = message("\n\nbmesh\n");
        assert!(
            m.contains("CONF line 3") && m.contains("no file name"),
            "{m}"
        );
        let m = message("camera 1 2 3\nbmesh a.ply 0 0 0 0 0 0 1\n");
        assert!(m.contains("CONF line 1") && m.contains("7 numbers"), "{m}");
        let m = message("bmesh a.ply 0 0 0 0 0 0 1 9\n");
        assert!(m.contains("found 8 number(s)"), "{m}");
    }

    #[test]
    fn non_numeric_values_name_the_line_and_field() {
        let m = message("bmesh a.ply 0 0 zero 0 0 0 1\n");
        assert!(m.contains("CONF line 1"), "{m}");
        assert!(m.contains("for tz, found 'zero'"), "{m}");
        let m = message("bmesh a.ply 0 0 0 0 0 0 NaN\n");
        assert!(m.contains("for qw, found 'NaN'"), "{m}");
        let m = message("camera 0 0 0 0 0 x 1\nbmesh a.ply 0 0 0 0 0 0 1\n");
        assert!(m.contains("for qz, found 'x'"), "{m}");
    }

    #[test]
    fn missing_scan_file_names_the_line_and_the_path() {
        let m = message("bmesh a.ply 0 0 0 0 0 0 1\nbmesh gone.ply 0 0 0 0 0 0 1\n");
        assert!(m.contains("CONF line 2"), "{m}");
        assert!(m.contains("cannot read the scan \"gone.ply\""), "{m}");
        assert!(m.contains("gone.ply"), "{m}");
    }

    #[test]
    fn a_malformed_scan_reports_both_files() {
        let dir = dir_with(&[
            ("bad.ply", b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 5      \n"),
            ("x.conf", b"bmesh bad.ply 0 0 0 0 0 0 1\n"),
        ]);
        let m = super::super::read_cloud(&dir.path().join("x.conf"))
            .unwrap_err()
            .to_string();
        assert!(m.contains("x.conf") && m.contains("CONF line 1"), "{m}");
        assert!(m.contains("bad.ply") && m.contains("PLY line 9"), "{m}");
    }

    #[test]
    fn zero_and_non_unit_quaternions_are_refused() {
        let m = message("bmesh a.ply 0 0 0 0 0 0 0\n");
        assert!(
            m.contains("CONF line 1") && m.contains("length 0.000000"),
            "{m}"
        );
        assert!(m.contains("expected a unit quaternion"), "{m}");
        let m = message("bmesh a.ply 0 0 0 1 1 0 0\n");
        assert!(m.contains("length 1.414214"), "{m}");
    }

    #[test]
    fn empty_and_nested_and_binary_confs_are_refused() {
        let m = message("# nothing\ncamera 0 0 0 0 0 0 1\n");
        assert!(m.contains("no 'bmesh"), "{m}");
        let m = message("bmesh x.conf 0 0 0 0 0 0 1\n");
        assert!(m.contains("nested alignments"), "{m}");
        let m = message("bmesh a.ply 0 0 0 0 0 0 1\n\u{0}\u{ff}\n");
        assert!(m.contains("CONF line 2"), "{m}");
    }

    #[test]
    fn sniffed_without_extension_and_refused_from_a_stream() {
        let dir = dir_with(&[
            ("a.ply", PLY),
            ("alignment", b"bmesh a.ply 0 0 0 0 0 0 1\n"),
        ]);
        let c = super::super::read_cloud(&dir.path().join("alignment")).unwrap();
        assert_eq!(c.len(), 2);
        let err = super::super::read_cloud_from(
            Cursor::new(&b"bmesh a.ply 0 0 0 0 0 0 1\n"[..]),
            InputFormat::Conf,
            None,
        )
        .unwrap_err();
        assert!(matches!(err, MlsError::Unsupported { .. }), "{err}");
        assert!(err.to_string().contains("read it from a path"), "{err}");
    }

    #[test]
    fn parse_never_panics_on_junk() {
        for junk in [
            &b""[..],
            b"\n\n\n",
            b"bmesh",
            b"camera",
            b"bmesh a 1e400 0 0 0 0 0 1",
            b"\xff\xfe",
            b"bmesh a -0 -0 -0 -0 -0 -0 -1",
        ] {
            let _ = parse(Cursor::new(junk));
        }
        // A negative identity quaternion is still a rotation (the identity).
        assert_eq!(
            parse(Cursor::new(&b"bmesh a 0 0 0 0 0 0 -1"[..]))
                .unwrap()
                .len(),
            1
        );
    }
}
