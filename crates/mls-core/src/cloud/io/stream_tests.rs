//! Streams (FIFOs, readers that cannot seek and deliver a byte at a time) and budgets
//! ([`Limits`]) of the readers.

use std::io::Read;
use std::path::{Path, PathBuf};

use super::{
    InputFormat, PlyEncoding, lzf, read_cloud, read_cloud_from, read_cloud_from_with,
    read_cloud_with, read_conf_in_memory, write_ply,
};
use crate::cloud::PointCloud;
use crate::error::{LimitKind, MlsError};
use crate::limits::Limits;
use crate::math::Vec3;

/// A reader that hands out one byte per call and cannot seek: the worst a pipe can do.
struct Trickle<'a>(&'a [u8]);

impl Read for Trickle<'_> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        match (self.0.split_first(), buf.first_mut()) {
            (Some((&b, rest)), Some(slot)) => {
                *slot = b;
                self.0 = rest;
                Ok(1)
            }
            _ => Ok(0),
        }
    }
}

fn cloud() -> PointCloud {
    let positions: Vec<Vec3> = (0..7)
        .map(|i| Vec3::new(f64::from(i), f64::from(i * i) * 0.5, -f64::from(i)))
        .collect();
    let normals = vec![Vec3::Z; positions.len()];
    PointCloud::with_normals(positions, normals).unwrap()
}

fn ply(encoding: PlyEncoding) -> Vec<u8> {
    let mut out = Vec::new();
    write_ply(&mut out, &cloud(), encoding).unwrap();
    out
}

fn pcd_ascii() -> Vec<u8> {
    let mut s = String::from(
        "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n\
         WIDTH 7\nHEIGHT 1\nPOINTS 7\nDATA ascii\n",
    );
    for p in &cloud().positions {
        s.push_str(&format!("{} {} {}\n", p.x, p.y, p.z));
    }
    s.into_bytes()
}

fn pcd_binary(compressed: bool) -> Vec<u8> {
    let c = cloud();
    let data = if compressed {
        "binary_compressed"
    } else {
        "binary"
    };
    let mut out = format!(
        "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 7\nHEIGHT 1\n\
         POINTS 7\nDATA {data}\n"
    )
    .into_bytes();
    #[allow(clippy::cast_possible_truncation)] // small exact values
    let value = |v: f64| (v as f32).to_le_bytes();
    let mut body = Vec::new();
    if compressed {
        // Field-major.
        for axis in 0..3 {
            for p in &c.positions {
                body.extend(value(p[axis]));
            }
        }
        let packed = lzf::store(&body);
        out.extend(u32::try_from(packed.len()).unwrap().to_le_bytes());
        out.extend(u32::try_from(body.len()).unwrap().to_le_bytes());
        out.extend(packed);
    } else {
        for p in &c.positions {
            for axis in 0..3 {
                body.extend(value(p[axis]));
            }
        }
        out.extend(body);
    }
    out
}

fn xyz() -> Vec<u8> {
    let mut s = String::new();
    for p in &cloud().positions {
        s.push_str(&format!("{} {} {} 0 0 1\n", p.x, p.y, p.z));
    }
    s.into_bytes()
}

fn obj() -> Vec<u8> {
    let mut s = String::from("# obj\no thing\n");
    for p in &cloud().positions {
        s.push_str(&format!("v {} {} {}\n", p.x, p.y, p.z));
    }
    s.push_str("f 1 2 3\n");
    s.into_bytes()
}

/// Every format, as (file name, bytes, format).
fn samples() -> Vec<(&'static str, Vec<u8>, InputFormat)> {
    vec![
        ("ascii.ply", ply(PlyEncoding::Ascii), InputFormat::Ply),
        (
            "binary.ply",
            ply(PlyEncoding::BinaryLittleEndian),
            InputFormat::Ply,
        ),
        ("ascii.pcd", pcd_ascii(), InputFormat::Pcd),
        ("binary.pcd", pcd_binary(false), InputFormat::Pcd),
        ("compressed.pcd", pcd_binary(true), InputFormat::Pcd),
        ("points.xyz", xyz(), InputFormat::Xyz),
        ("mesh.obj", obj(), InputFormat::Obj),
    ]
}

/// Reads `path` (a FIFO) while a thread writes `bytes` into it.
#[cfg(unix)]
fn read_through_fifo(
    dir: &Path,
    name: &str,
    bytes: &[u8],
    limits: &Limits,
) -> crate::error::Result<PointCloud> {
    let path = dir.join(name);
    let made = std::process::Command::new("mkfifo")
        .arg(&path)
        .status()
        .unwrap();
    assert!(made.success());
    let writer = {
        let (path, bytes) = (path.clone(), bytes.to_vec());
        std::thread::Builder::new()
            .name("fifo writer".into())
            .spawn(move || {
                use std::io::Write as _;
                let mut fifo = std::fs::OpenOptions::new().write(true).open(&path).unwrap();
                // In small pieces, as a slow producer would; a reader that stops early
                // breaks the pipe, which is fine here.
                for chunk in bytes.chunks(5) {
                    if fifo.write_all(chunk).is_err() {
                        break;
                    }
                }
            })
            .unwrap()
    };
    let result = read_cloud_with(&path, limits);
    writer.join().unwrap();
    std::fs::remove_file(&path).unwrap();
    result
}

#[cfg(unix)]
#[test]
fn every_format_reads_from_a_fifo_as_from_a_file() {
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes, _) in samples() {
        let file = dir.path().join(format!("file-{name}"));
        std::fs::write(&file, &bytes).unwrap();
        let from_file = read_cloud(&file).unwrap();
        let from_fifo = read_through_fifo(dir.path(), name, &bytes, &Limits::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(from_fifo, from_file, "{name}");
        assert_eq!(from_fifo.len(), 7, "{name}");
        // Without an extension the format is sniffed from the stream.
        let from_fifo = read_through_fifo(dir.path(), "noext", &bytes, &Limits::default())
            .unwrap_or_else(|e| panic!("{name} sniffed: {e}"));
        assert_eq!(from_fifo, from_file, "{name} sniffed");
    }
}

#[cfg(unix)]
#[test]
fn a_fifo_gives_the_same_errors_as_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let bad_ply = b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 five 6\n";
    for (name, bytes) in [
        ("bad.ply", &bad_ply[..]),
        ("bad.xyz", b"1 2 3\n4 5 six\n"),
        ("bad.obj", b"v 1 2 3\nv 4 5\n"),
        (
            "bad.pcd",
            b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2000\n",
        ),
    ] {
        // (A body long enough for its count: a file's length lets the reader refuse a
        // short one earlier, with another message.)
        let file = dir.path().join(format!("file-{name}"));
        std::fs::write(&file, bytes).unwrap();
        let from_file = read_cloud(&file).unwrap_err().to_string();
        let from_fifo = read_through_fifo(dir.path(), name, bytes, &Limits::default())
            .unwrap_err()
            .to_string();
        let strip = |m: &str, p: &Path| m.replace(&p.display().to_string(), "PATH");
        assert_eq!(
            strip(&from_fifo, &dir.path().join(name)),
            strip(&from_file, &file),
            "{name}"
        );
    }
}

#[cfg(unix)]
#[test]
fn a_fifo_is_bounded_by_the_limits() {
    let dir = tempfile::tempdir().unwrap();
    let limits = Limits::UNLIMITED.with_max_points(5);
    for (name, bytes, _) in samples() {
        let err = read_through_fifo(dir.path(), name, &bytes, &limits).unwrap_err();
        let message = err.to_string();
        assert!(
            message.contains("7 points") || message.contains("at least 6 points"),
            "{name}: {message}"
        );
        assert!(
            message.contains("limit of 5 points") && message.contains("--max-points"),
            "{name}: {message}"
        );
        assert!(message.contains(name), "{name}: {message}");
    }
}

#[test]
fn readers_that_cannot_seek_read_every_format() {
    for (name, bytes, format) in samples() {
        let whole = read_cloud_from(&bytes[..], format, Some(bytes.len() as u64)).unwrap();
        let trickled = read_cloud_from(Trickle(&bytes), format, None)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(trickled, whole, "{name}");
    }
}

fn over_limit(err: &MlsError) -> Option<(LimitKind, u64, u64)> {
    match err {
        MlsError::OverLimit {
            kind,
            asked,
            allowed,
            ..
        } => Some((*kind, *asked, *allowed)),
        MlsError::InFile { error, .. } => over_limit(error),
        _ => None,
    }
}

#[test]
fn declared_counts_are_checked_before_allocating() {
    let limits = Limits::UNLIMITED.with_max_points(1000);
    // A billion vertices declared, no length known: refused from the header alone (an
    // allocation of the count would need 24 GB).
    let ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    let err = read_cloud_from_with(&ply[..], InputFormat::Ply, None, &limits).unwrap_err();
    assert_eq!(
        over_limit(&err),
        Some((LimitKind::Points, 1_000_000_000, 1000)),
        "{err}"
    );
    assert!(
        err.to_string()
            .contains("the header declares 1000000000 points")
    );
    let pcd = b"VERSION 0.7\nFIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\nTYPE F F F F F F\nPOINTS 2000\nDATA binary\n";
    let err = read_cloud_from_with(&pcd[..], InputFormat::Pcd, None, &limits).unwrap_err();
    assert_eq!(
        over_limit(&err),
        Some((LimitKind::Points, 2000, 1000)),
        "{err}"
    );
    // Memory: 100 points with normals are 4800 bytes.
    let limits = Limits::UNLIMITED.with_max_memory(4000);
    let err = read_cloud_from_with(
        &pcd[..],
        InputFormat::Pcd,
        None,
        &limits.with_max_points(u64::MAX),
    )
    .unwrap_err();
    assert_eq!(
        over_limit(&err).map(|o| o.0),
        Some(LimitKind::Memory),
        "{err}"
    );
    assert!(err.to_string().contains("--max-memory"), "{err}");
}

#[test]
fn compressed_pcd_size_is_checked_before_decompressing() {
    // 2000 points of 1012 bytes (a 1000-byte field skipped): 2 024 000 bytes decompressed,
    // over a 1 MiB budget, though the cloud itself (48 000 bytes) is within it. (With the
    // stream's length unknown the LZF ratio bound does not apply.)
    let pcd = b"VERSION 0.7\nFIELDS x y z pad\nSIZE 4 4 4 1\nTYPE F F F U\nCOUNT 1 1 1 1000\nWIDTH 2000\nHEIGHT 1\nDATA binary_compressed\n\x10\x00\x00\x00\x60\xe2\x1e\x00";
    let limits = Limits::UNLIMITED.with_max_memory(1 << 20);
    let err = read_cloud_from_with(&pcd[..], InputFormat::Pcd, None, &limits).unwrap_err();
    assert_eq!(
        over_limit(&err),
        Some((LimitKind::Memory, 2_024_000, 1 << 20)),
        "{err}"
    );
    assert!(err.to_string().contains("decompressed"), "{err}");
    // WIDTH × HEIGHT overflowing says so (it said "no POINTS or WIDTH line").
    let pcd = b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4294967296\nHEIGHT 4294967296\nDATA binary_compressed\n";
    let err = read_cloud_from(&pcd[..], InputFormat::Pcd, None)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("WIDTH 4294967296 × HEIGHT 4294967296 overflows"),
        "{err}"
    );
    let pcd = b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4294967296\nHEIGHT 4294967296\nPOINTS 5\nDATA ascii\n";
    let err = read_cloud_from(&pcd[..], InputFormat::Pcd, None)
        .unwrap_err()
        .to_string();
    assert!(err.contains("overflows"), "{err}");
}

#[test]
fn streams_without_counts_stop_at_the_limit() {
    let limits = Limits::UNLIMITED.with_max_points(3);
    for (bytes, format) in [(xyz(), InputFormat::Xyz), (obj(), InputFormat::Obj)] {
        let err = read_cloud_from_with(Trickle(&bytes), format, None, &limits).unwrap_err();
        assert_eq!(
            over_limit(&err),
            Some((LimitKind::Points, 4, 3)),
            "{format}: {err}"
        );
        assert!(err.to_string().contains("at least 4 points"), "{err}");
    }
    // At the limit exactly, fine.
    let limits = Limits::UNLIMITED.with_max_points(7);
    assert_eq!(
        read_cloud_from_with(&xyz()[..], InputFormat::Xyz, None, &limits)
            .unwrap()
            .len(),
        7
    );
}

const SMALL_PLY: &[u8] = b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 0 0\n0 1 0\n";

#[test]
fn conf_scans_are_summed_before_reading() {
    // One scan of 1000 declared points listed 500 times: 500 000 points, over 100 000.
    let big = b"ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    let conf = "bmesh big.ply 0 0 0 0 0 0 1\n".repeat(500);
    let limits = Limits::UNLIMITED.with_max_points(100_000);
    let err = read_conf_in_memory(conf.as_bytes(), &[("big.ply", &big[..])], &limits).unwrap_err();
    assert_eq!(
        over_limit(&err),
        Some((LimitKind::Points, 500_000, 100_000)),
        "{err}"
    );
    let m = err.to_string();
    assert!(
        m.contains(
            "the 500 scans it lists (\"big.ply\" is listed 500 times) declare 500000 points"
        ),
        "{m}"
    );
    // Through a file: the error names the .conf.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("big.ply"), big).unwrap();
    std::fs::write(dir.path().join("x.conf"), &conf).unwrap();
    let err = read_cloud_with(&dir.path().join("x.conf"), &limits).unwrap_err();
    let m = err.to_string();
    assert!(m.contains("x.conf") && m.contains("500000 points"), "{m}");
    assert!(m.contains("limit of 100000 points"), "{m}");
}

#[test]
fn conf_scans_without_counts_share_the_budget_and_repeats_read_once() {
    let conf = "bmesh a.ply 0 0 0 0 0 0 1\nbmesh p.xyz 0 0 0 0 0 0 1\nbmesh a.ply 1 0 0 0 0 0 1\n";
    let files: [(&str, &[u8]); 2] = [("a.ply", SMALL_PLY), ("p.xyz", b"1 2 3\n4 5 6\n7 8 9\n")];
    let c = read_conf_in_memory(conf.as_bytes(), &files, &Limits::UNLIMITED).unwrap();
    assert_eq!(c.len(), 7);
    assert_eq!(c.positions[5], Vec3::new(2.0, 0.0, 0.0));
    // The XYZ scan has no count: it is bounded by what the PLY scans leave.
    let err = read_conf_in_memory(
        conf.as_bytes(),
        &files,
        &Limits::UNLIMITED.with_max_points(4),
    )
    .unwrap_err();
    let m = err.to_string();
    assert!(
        m.contains("the scans up to line 2 (\"p.xyz\") hold at least 5 points"),
        "{m}"
    );
    assert!(m.contains("limit of 4 points"), "{m}");
    // Missing and nested scans fail cleanly.
    let m = read_conf_in_memory(
        b"bmesh gone.ply 0 0 0 0 0 0 1\n",
        &files,
        &Limits::UNLIMITED,
    )
    .unwrap_err()
    .to_string();
    assert!(m.contains("CONF line 1") && m.contains("gone.ply"), "{m}");
    let m = read_conf_in_memory(b"bmesh x.conf 0 0 0 0 0 0 1\n", &files, &Limits::UNLIMITED)
        .unwrap_err()
        .to_string();
    assert!(m.contains("nested"), "{m}");
}

#[cfg(unix)]
#[test]
fn a_conf_listing_one_file_through_a_link_is_a_repeat() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("a.ply"), SMALL_PLY).unwrap();
    std::os::unix::fs::symlink("a.ply", dir.path().join("alias.ply")).unwrap();
    std::fs::write(
        dir.path().join("x.conf"),
        "bmesh a.ply 0 0 0 0 0 0 1\nbmesh alias.ply 0 0 0 0 0 0 1\n",
    )
    .unwrap();
    let path: PathBuf = dir.path().join("x.conf");
    assert_eq!(read_cloud(&path).unwrap().len(), 4);
    let err = read_cloud_with(&path, &Limits::UNLIMITED.with_max_points(3)).unwrap_err();
    let m = err.to_string();
    assert!(m.contains("is listed 2 times"), "{m}");
}
