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

use std::collections::HashMap;
use std::io::BufRead;
use std::path::{Path, PathBuf};

use crate::cloud::PointCloud;
use crate::error::{LimitKind, Location, MlsError, Result};
use crate::limits::Limits;
use crate::math::{Vec3, short};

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
pub(super) fn read<R: BufRead>(reader: R, base: &Path, limits: &Limits) -> Result<PointCloud> {
    let scans = parse(reader)?;
    merge(&scans, &mut FileScans { base }, limits)
}

/// Reads a Stanford `.conf` alignment from bytes, its scans from `files` (name → bytes,
/// the names as the `.conf` writes them; each scan's format from its extension, else
/// sniffed), under `limits`. The same rules as [`crate::read_cloud`] on a `.conf` file: the
/// scans' declared points are summed and checked before any is read, a scan listed several
/// times is read once. A name not in `files` is an error at its line, as a missing file
/// would be. For tests, fuzzing, and callers that hold the scans in memory.
///
/// # Errors
/// [`MlsError::Parse`] for a malformed statement or scan (at the `.conf`'s line);
/// [`MlsError::OverLimit`] when the scans hold more than `limits` allow.
pub fn read_conf_in_memory(
    conf: &[u8],
    files: &[(&str, &[u8])],
    limits: &Limits,
) -> Result<PointCloud> {
    let scans = parse(conf)?;
    merge(&scans, &mut MemoryScans { files }, limits)
}

/// What identifies a scan file (the same file named twice, through any alias, has one key)
/// and the points its header declares (`None`: no count in the format, or not probed).
struct ScanInfo {
    key: String,
    declared: Option<u64>,
}

/// Where scans come from: files beside the `.conf`, or memory.
trait ScanSource {
    /// Identifies the scan and reads the point count its header declares (the header only).
    fn probe(&mut self, name: &str) -> Result<ScanInfo>;
    /// Reads the scan under `limits`.
    fn read(&mut self, name: &str, limits: &Limits) -> Result<PointCloud>;
}

struct FileScans<'a> {
    base: &'a Path,
}

impl ScanSource for FileScans<'_> {
    fn probe(&mut self, name: &str) -> Result<ScanInfo> {
        let path: PathBuf = self.base.join(name);
        let meta = std::fs::metadata(&path).map_err(|error| MlsError::Io {
            path: path.clone(),
            error,
        })?;
        let key = file_key(&meta, &path);
        // Only a regular file is probed: a FIFO would be consumed by the probe.
        if !meta.is_file() {
            return Ok(ScanInfo {
                key,
                declared: None,
            });
        }
        let opened = super::open_input(&path)?;
        let declared = super::declared_points(opened.reader, opened.format)
            .map_err(|e| super::name_file(e, &path))?;
        Ok(ScanInfo { key, declared })
    }

    fn read(&mut self, name: &str, limits: &Limits) -> Result<PointCloud> {
        super::read_cloud_file(&self.base.join(name), false, limits)
    }
}

/// The kind and amounts of an [`MlsError::OverLimit`] (inside an [`MlsError::InFile`]);
/// any other error back.
fn over_limit(e: MlsError) -> std::result::Result<(LimitKind, u64, u64), MlsError> {
    match e {
        MlsError::OverLimit {
            kind,
            asked,
            allowed,
            ..
        } => Ok((kind, asked, allowed)),
        MlsError::InFile { path, error } => match over_limit(*error) {
            Ok(found) => Ok(found),
            Err(error) => Err(MlsError::InFile {
                path,
                error: Box::new(error),
            }),
        },
        other => Err(other),
    }
}

/// Device and inode on Unix; the canonical path elsewhere.
fn file_key(meta: &std::fs::Metadata, path: &Path) -> String {
    #[cfg(unix)]
    {
        let _ = path;
        use std::os::unix::fs::MetadataExt as _;
        format!("{}:{}", meta.dev(), meta.ino())
    }
    #[cfg(not(unix))]
    {
        let _ = meta;
        std::fs::canonicalize(path)
            .unwrap_or_else(|_| path.to_path_buf())
            .display()
            .to_string()
    }
}

struct MemoryScans<'a> {
    files: &'a [(&'a str, &'a [u8])],
}

impl MemoryScans<'_> {
    fn get(&self, name: &str) -> Result<(&[u8], InputFormat)> {
        let Some((_, bytes)) = self.files.iter().find(|(n, _)| *n == name) else {
            return Err(MlsError::Io {
                path: PathBuf::from(name),
                error: std::io::Error::new(std::io::ErrorKind::NotFound, "no such scan"),
            });
        };
        let format = InputFormat::from_path(Path::new(name))
            .or_else(|| InputFormat::sniff(bytes))
            .ok_or_else(|| MlsError::Unsupported {
                message: format!("{name}: cannot tell the format from the name or the content"),
            })?;
        if format == InputFormat::Conf {
            return Err(MlsError::Unsupported {
                message: "a .conf alignment cannot name another .conf; list its scans instead"
                    .to_string(),
            });
        }
        Ok((bytes, format))
    }
}

impl ScanSource for MemoryScans<'_> {
    fn probe(&mut self, name: &str) -> Result<ScanInfo> {
        let (bytes, format) = self.get(name)?;
        let declared = super::declared_points(bytes, format)
            .map_err(|e| super::name_file(e, Path::new(name)))?;
        Ok(ScanInfo {
            key: name.to_string(),
            declared,
        })
    }

    fn read(&mut self, name: &str, limits: &Limits) -> Result<PointCloud> {
        let (bytes, format) = self.get(name)?;
        super::read_cloud_from_with(bytes, format, Some(bytes.len() as u64), limits)
            .map_err(|e| super::name_file(e, Path::new(name)))
    }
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
                        "the rotation quaternion (qx qy qz qw) = ({}, {}, {}, {}) has \
                         length {len:.6}, expected a unit quaternion (length 1 within \
                         {QUAT_TOLERANCE}); the identity is 0 0 0 1",
                        short(qx),
                        short(qy),
                        short(qz),
                        short(qw)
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

/// Reads every scan, transforms it, and concatenates the points in file order. The points
/// the scans' headers declare are summed and checked against `limits` first; a file listed
/// several times is read once.
fn merge(scans: &[Scan], source: &mut dyn ScanSource, limits: &Limits) -> Result<PointCloud> {
    // Probe every scan: its identity and declared count, before anything is read.
    let mut keys: Vec<String> = Vec::with_capacity(scans.len());
    let mut uses: HashMap<String, usize> = HashMap::new();
    let mut declared: u64 = 0;
    for scan in scans {
        let err = |message: String| MlsError::parse(FORMAT, Location::Line(scan.line), message);
        if InputFormat::from_path(Path::new(&scan.name)) == Some(InputFormat::Conf) {
            return Err(err(format!(
                "scan {:?} is itself a .conf file; nested alignments are not read (list its \
                 scans here instead)",
                scan.name
            )));
        }
        let info = source
            .probe(&scan.name)
            .map_err(|e| err(format!("cannot read the scan {:?}: {e}", scan.name)))?;
        declared = declared.saturating_add(info.declared.unwrap_or(0));
        *uses.entry(info.key.clone()).or_insert(0) += 1;
        keys.push(info.key);
    }
    let repeated = scans
        .iter()
        .zip(&keys)
        .find_map(|(scan, key)| {
            let n = uses.get(key).copied().unwrap_or(0);
            (n > 1).then(|| format!(" ({:?} is listed {n} times)", scan.name))
        })
        .unwrap_or_default();
    limits.check_points(
        "",
        &format!(
            "the {} scan{} it lists{repeated} declare",
            scans.len(),
            if scans.len() == 1 { "" } else { "s" }
        ),
        declared,
        super::point_bytes(true),
    )?;

    let mut positions: Vec<Vec3> = Vec::new();
    let mut normals: Option<Vec<Vec3>> = Some(Vec::new());
    // Clouds of files listed again later, kept until their last use.
    let mut cache: HashMap<&str, PointCloud> = HashMap::new();
    for (scan, key) in scans.iter().zip(&keys) {
        let err = |message: String| MlsError::parse(FORMAT, Location::Line(scan.line), message);
        let left = uses.get_mut(key.as_str()).map_or(0, |n| {
            *n = n.saturating_sub(1);
            *n
        });
        let cloud = match cache.remove(key.as_str()) {
            Some(cloud) => cloud,
            None => {
                // What is left of the budget bounds scans without a declared count.
                let used = u64::try_from(positions.len()).unwrap_or(u64::MAX);
                let remaining = Limits::new(
                    limits.max_points.saturating_sub(used),
                    limits
                        .max_memory
                        .saturating_sub(used.saturating_mul(super::point_bytes(true))),
                );
                source
                    .read(&scan.name, &remaining)
                    .map_err(|e| match over_limit(e) {
                        // Over what was left: reported against the whole budget.
                        Ok((kind, asked, _)) => {
                            let (so_far, allowed) = match kind {
                                LimitKind::Points => (used, limits.max_points),
                                _ => (
                                    used.saturating_mul(super::point_bytes(true)),
                                    limits.max_memory,
                                ),
                            };
                            MlsError::OverLimit {
                                subject: String::new(),
                                what: format!(
                                    "the scans up to line {} ({:?}) hold at least",
                                    scan.line, scan.name
                                ),
                                kind,
                                asked: asked.saturating_add(so_far),
                                allowed,
                            }
                        }
                        // `e` names the scan's full path (and its line or byte).
                        Err(e) => err(format!("cannot read the scan {:?}: {e}", scan.name)),
                    })?
            }
        };
        let used = u64::try_from(positions.len().saturating_add(cloud.len())).unwrap_or(u64::MAX);
        limits.check_points(
            "",
            "the scans it lists hold at least",
            used,
            super::point_bytes(true),
        )?;
        // The inverse rotation: see the module docs for the measurement behind it.
        let rotation = glam::DMat3::from_quat(scan.rotation.conjugate());
        positions.extend(
            cloud
                .positions
                .iter()
                .map(|p| rotation * *p + scan.translation),
        );
        normals = match (normals, &cloud.normals) {
            (Some(mut all), Some(ns)) => {
                all.extend(ns.iter().map(|n| rotation * *n));
                Some(all)
            }
            _ => None,
        };
        if left > 0 {
            cache.insert(key.as_str(), cloud);
        }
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
