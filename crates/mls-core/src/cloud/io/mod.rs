//! Point cloud readers and the PLY writer.
//!
//! Entry points: [`read_cloud`] (a file; format from the extension, else from the content),
//! [`read_cloud_from`] (any reader, format given), [`read_cloud_in_band`] (only the points
//! of a band of heights, streamed: `band.rs`), [`write_ply`] / [`write_ply_file`].
//! One file per format: `ply.rs` (reader and writer), `text.rs` (XYZ/TXT/CSV/PTS),
//! `pcd.rs` (PCL's PCD, with `lzf.rs` for `binary_compressed`), `obj.rs` (Wavefront `v`
//! lines), `conf.rs` (Stanford `.conf` alignments: several scans, each read by the others
//! and moved by its rigid transform); `lines.rs` holds the shared bounded line reader.
//!
//! All readers stream through a [`BufRead`]: memory is the cloud plus one line (at most
//! [`MAX_LINE_BYTES`]) or one binary record. Point counts declared in a header are checked
//! against the input's byte length, when it is known, before anything is allocated; when it
//! is not known, preallocation is capped. No input makes a reader panic.
//!
//! Conventions shared by every reader:
//! - Coordinates must be finite: NaN or infinity is a parse error naming the line (text) or
//!   byte (binary), except in PCD, where a point whose x, y or z is NaN is an invalid return
//!   (PCL's convention, common in organised clouds) and is silently dropped.
//! - A file that parses but holds zero points is returned as an empty [`PointCloud`];
//!   [`PointCloud::validate`] rejects it later with [`MlsError::TooFewPoints`]. A file with
//!   no bytes at all is an error ("empty file").
//! - Normals are taken as they are written (not normalised, which `validate` does).

mod band;
mod conf;
mod lines;
mod lzf;
mod obj;
mod pcd;
mod ply;
mod scalar;
mod text;

#[cfg(test)]
mod pcd_tests;
#[cfg(test)]
mod ply_tests;
#[cfg(test)]
mod prop_tests;
#[cfg(test)]
mod real_data_tests;
#[cfg(test)]
mod stream_tests;
#[cfg(test)]
mod text_tests;

use std::fs::File;
use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};

use crate::cloud::PointCloud;
use crate::error::{MlsError, Result};
use crate::limits::Limits;

pub use band::{Band, BandRead, filter_whole, read_cloud_in_band};
pub use conf::read_conf_in_memory;
pub use lines::MAX_LINE_BYTES;

/// The path put into [`MlsError::Io`] by [`read_cloud_from`], which knows no file name;
/// [`read_cloud`] replaces it with the real path.
const STREAM_PATH: &str = "<input>";

/// Most points preallocated when the input's length is unknown (the vector still grows as
/// points arrive).
const MAX_PREALLOCATED_POINTS: u64 = 1 << 16;

/// A point cloud file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum InputFormat {
    /// Stanford PLY: ascii, binary little or big endian; the `vertex` element's `x y z`
    /// and optional `nx ny nz`.
    Ply,
    /// Text columns `x y z [nx ny nz]` separated by whitespace, commas or semicolons
    /// (`.xyz`, `.txt`, `.csv`, `.pts`, `.asc`). See the column rules on [`read_cloud_from`].
    Xyz,
    /// PCL's PCD (v0.5/v0.7), `DATA ascii`, `binary` or `binary_compressed`; fields `x y z`
    /// and optional `normal_x normal_y normal_z`.
    Pcd,
    /// Wavefront OBJ: `v x y z` lines; everything else is ignored.
    Obj,
    /// A Stanford `.conf` alignment (`bmesh FILE tx ty tz qx qy qz qw` lines): the scans it
    /// names, read in their own formats, moved into one frame and merged. It references
    /// other files, so only [`read_cloud`] (which knows the `.conf`'s folder) reads it.
    Conf,
}

impl InputFormat {
    /// The format a file name's extension stands for (case-insensitive): `.ply`; `.xyz`,
    /// `.txt`, `.csv`, `.pts`, `.asc`; `.pcd`; `.obj`; `.conf`. `None` for anything else.
    #[must_use]
    pub fn from_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "ply" => Some(Self::Ply),
            "xyz" | "txt" | "csv" | "pts" | "asc" => Some(Self::Xyz),
            "pcd" => Some(Self::Pcd),
            "obj" => Some(Self::Obj),
            "conf" => Some(Self::Conf),
            _ => None,
        }
    }

    /// Guesses the format from the first bytes of a file: `ply` on the first line → PLY; a
    /// `# .PCD` comment or a `VERSION` line before any data → PCD; a `v ` line before any
    /// data → OBJ; a `camera ` or `bmesh ` line before any data → CONF; a line of numbers
    /// (after at most one header row) → XYZ. `None` when nothing matches (no data line, NUL
    /// bytes other than in a PCD's binary body, several lines of words).
    #[must_use]
    pub fn sniff(head: &[u8]) -> Option<Self> {
        let head = head.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(head);
        if head.starts_with(b"ply\n") || head.starts_with(b"ply\r") || head == b"ply" {
            return Some(Self::Ply);
        }
        // A binary body after a text header (PCD's `DATA binary`): only the text before the
        // first NUL is read, and only a PCD header is recognised there.
        let (text, binary) = match head.iter().position(|&b| b == 0) {
            Some(end) => (head.get(..end).unwrap_or_default(), true),
            None => (head, false),
        };
        let mut saw_text = false;
        for line in text.split(|&b| b == b'\n').take(256) {
            let line = line.trim_ascii();
            if line.is_empty() {
                continue;
            }
            if line.starts_with(b"# .PCD") || line.starts_with(b"VERSION") {
                return Some(Self::Pcd);
            }
            if binary {
                if line.starts_with(b"#") || line.starts_with(b"FIELDS") {
                    continue;
                }
                return None;
            }
            if line.starts_with(b"#") || line.starts_with(b"//") {
                continue;
            }
            if line.starts_with(b"v ") || line.starts_with(b"v\t") {
                return Some(Self::Obj);
            }
            if line.starts_with(b"bmesh ") || line.starts_with(b"camera ") {
                return Some(Self::Conf);
            }
            let obj_keyword = [
                &b"vn "[..],
                b"vt ",
                b"f ",
                b"o ",
                b"g ",
                b"s ",
                b"mtllib",
                b"usemtl",
            ]
            .iter()
            .any(|k| line.starts_with(k));
            if obj_keyword {
                continue;
            }
            if line
                .first()
                .is_some_and(|b| b.is_ascii_digit() || matches!(b, b'-' | b'+' | b'.'))
            {
                return Some(Self::Xyz);
            }
            if saw_text {
                // Two lines of words and no numbers: not a point cloud we know.
                return None;
            }
            saw_text = true;
        }
        None
    }

    /// The format's name as used in error messages (`"PLY"`, `"XYZ"`, `"PCD"`, `"OBJ"`,
    /// `"CONF"`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Ply => "PLY",
            Self::Xyz => "XYZ",
            Self::Pcd => "PCD",
            Self::Obj => "OBJ",
            Self::Conf => "CONF",
        }
    }
}

impl std::fmt::Display for InputFormat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// PLY output encoding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PlyEncoding {
    /// Text; every coordinate in Rust's shortest round-trip form (reads back exactly).
    Ascii,
    /// Binary little endian (`double` values).
    BinaryLittleEndian,
}

/// Reads a point cloud file, with the default [`Limits`] (see [`read_cloud_with`]).
///
/// # Errors
/// As [`read_cloud_with`].
pub fn read_cloud(path: &Path) -> Result<PointCloud> {
    read_cloud_with(path, &Limits::default())
}

/// Reads a point cloud file, a FIFO, or the standard input (`-`), refusing inputs that ask
/// for more points or memory than `limits` allow before allocating them.
///
/// The format comes from the extension ([`InputFormat::from_path`]); without a known
/// extension (and always for `-`) it is sniffed from the first bytes
/// ([`InputFormat::sniff`]). A regular file's length bounds what its header may declare
/// (see [`read_cloud_from`]); a stream (a pipe, a FIFO, a terminal) has no length known in
/// advance and is read to its end, the points it holds bounded by `limits`.
///
/// # Errors
/// [`MlsError::Io`] when the file cannot be opened or read; [`MlsError::Unsupported`] when
/// the format cannot be recognised; otherwise the reader's error wrapped in
/// [`MlsError::InFile`], so that the message names the path, then the line or byte. For a
/// `.conf`, an error in a scan it names is reported at the `.conf`'s line, with the scan's
/// own error (its path, line or byte) in the message. [`MlsError::OverLimit`] (wrapped)
/// when a header, the scans of a `.conf`, or the data of a stream hold more than `limits`.
pub fn read_cloud_with(path: &Path, limits: &Limits) -> Result<PointCloud> {
    read_cloud_file(path, true, limits)
}

/// The name used for the standard input in messages.
const STDIN_NAME: &str = "<stdin>";

/// Bytes of sniffed head read before the format is chosen (or the whole input if shorter).
const SNIFF_BYTES: usize = 16 * 1024;

/// An input opened for reading: its buffered bytes (the sniffed head first), format and
/// length when it is a regular file.
pub(super) struct Opened {
    pub(super) reader: BufReader<Box<dyn Read>>,
    pub(super) format: InputFormat,
    pub(super) len: Option<u64>,
    /// The name for messages (`<stdin>` for `-`).
    pub(super) shown: PathBuf,
}

/// Opens `path` (`-` for the standard input), takes the length of regular files only, and
/// chooses the format (from the extension, else from the first bytes).
pub(super) fn open_input(path: &Path) -> Result<Opened> {
    let is_stdin = path.as_os_str() == crate::atomic::STDOUT_PATH;
    let shown = if is_stdin {
        PathBuf::from(STDIN_NAME)
    } else {
        path.to_path_buf()
    };
    let io_err = |source| MlsError::Io {
        path: shown.clone(),
        error: source,
    };
    let (mut input, len): (Box<dyn Read>, Option<u64>) = if is_stdin {
        (Box::new(std::io::stdin()), None)
    } else {
        let file = File::open(path).map_err(io_err)?;
        let meta = file.metadata().map_err(io_err)?;
        if meta.is_dir() {
            return Err(MlsError::Io {
                path: shown,
                error: std::io::Error::other("is a folder, not a point cloud file"),
            });
        }
        // Only a regular file's length is its content's: a pipe, a FIFO, a device reports
        // 0 (or anything) and is read to its end instead.
        let len = meta.is_file().then_some(meta.len());
        (Box::new(file), len)
    };
    let known = if is_stdin {
        None
    } else {
        InputFormat::from_path(path)
    };
    let (format, head) = match known {
        Some(format) => (format, Vec::new()),
        None => {
            let head = read_head(&mut input, SNIFF_BYTES).map_err(io_err)?;
            if head.is_empty() {
                return Err(MlsError::InFile {
                    path: shown,
                    error: Box::new(MlsError::Unsupported {
                        message: "empty file: expected a point cloud (PLY, XYZ, PCD or OBJ)"
                            .to_string(),
                    }),
                });
            }
            let Some(format) = InputFormat::sniff(&head) else {
                return Err(MlsError::Unsupported {
                    message: if is_stdin {
                        format!(
                            "{}: cannot tell the format from the content; give PLY, XYZ, PCD \
                             or OBJ data",
                            shown.display()
                        )
                    } else {
                        format!(
                            "{}: cannot tell the format from the name or the content; use a \
                             .ply, .xyz/.txt/.csv, .pcd or .obj extension",
                            shown.display()
                        )
                    },
                });
            };
            (format, head)
        }
    };
    let input: Box<dyn Read> = if head.is_empty() {
        input
    } else {
        Box::new(std::io::Cursor::new(head).chain(input))
    };
    Ok(Opened {
        reader: BufReader::with_capacity(64 * 1024, input),
        format,
        len,
        shown,
    })
}

/// Reads up to `n` bytes (fewer only at the end of the input), however the stream
/// delivers them.
fn read_head(input: &mut dyn Read, n: usize) -> std::io::Result<Vec<u8>> {
    let mut head = Vec::with_capacity(n);
    input.take(n as u64).read_to_end(&mut head)?;
    Ok(head)
}

/// [`read_cloud`]; with `allow_conf` false a `.conf` (by extension or content) is refused,
/// so that an alignment cannot name itself or another alignment.
fn read_cloud_file(path: &Path, allow_conf: bool, limits: &Limits) -> Result<PointCloud> {
    let Opened {
        reader,
        format,
        len,
        shown,
    } = open_input(path)?;
    let result = if format == InputFormat::Conf {
        if allow_conf {
            let base = if shown.as_os_str() == STDIN_NAME {
                Path::new("")
            } else {
                path.parent().unwrap_or(Path::new(""))
            };
            conf::read(reader, base, limits)
        } else {
            Err(MlsError::Unsupported {
                message: "a .conf alignment cannot name another .conf; list its scans instead"
                    .to_string(),
            })
        }
    } else {
        read_buffered(reader, format, len, limits)
    };
    result.map_err(|err| name_file(err, &shown))
}

/// Puts the path into an error from a reader.
fn name_file(err: MlsError, path: &Path) -> MlsError {
    match err {
        MlsError::Io { error, .. } => MlsError::Io {
            path: path.to_path_buf(),
            error,
        },
        other => MlsError::InFile {
            path: path.to_path_buf(),
            error: Box::new(other),
        },
    }
}

/// Reads a point cloud in a given format from any reader.
///
/// `len` is the input's total length in bytes, when known: header counts (PLY
/// `element vertex N`, PCD `POINTS N`) that could not fit in it are refused before any
/// allocation. Without it, preallocation is capped and the read fails where the data ends.
///
/// Format rules beyond the obvious:
/// - **PLY**: the `vertex` element must have `x y z` (any scalar type, any order); `nx ny nz`
///   are read when all three are present. Other vertex properties, and elements before
///   the vertex element (lists included), are skipped; elements after it are not read.
/// - **XYZ/TXT/CSV**: one point per line, columns separated by whitespace, `,` or `;`.
///   Blank lines and `#` or `//` comments are skipped. A first line that is not numbers
///   is a header: if it names `x y z` (and `nx ny nz` or `normal_x …`) those columns are
///   used. Without names: columns 1–3 are the position; with 6 or more columns, columns
///   4–6 are a normal if the first data row's (c4, c5, c6) has length within 10% of 1
///   (colours or intensities there are ignored, as are columns beyond 6). Every data row
///   must have as many columns as the first. A first data row of a single integer (the
///   point count of a Leica `.pts` file) is skipped.
/// - **PCD**: fields `x y z` required, `normal_x normal_y normal_z` optional, others
///   skipped (SIZE/TYPE/COUNT respected). Points whose x, y or z is NaN are dropped.
/// - **OBJ**: `v x y z [w | r g b]` lines; the extra values and every other line are ignored.
/// - **CONF** is not read here: its scan names are relative to the `.conf`'s folder, which
///   a reader does not know. Use [`read_cloud`].
///
/// # Errors
/// [`MlsError::Parse`] naming the line (text) or byte offset (binary) and what was expected;
/// [`MlsError::Unsupported`] for format variants not read (and for [`InputFormat::Conf`]); [`MlsError::Io`] (path
/// `<input>`) when the reader fails.
pub fn read_cloud_from<R: Read>(
    reader: R,
    format: InputFormat,
    len: Option<u64>,
) -> Result<PointCloud> {
    read_cloud_from_with(reader, format, len, &Limits::UNLIMITED)
}

/// [`read_cloud_from`] under explicit [`Limits`] ([`read_cloud_from`] itself sets none:
/// what it allocates is bounded by the data that arrives, preallocation being capped when
/// the length is unknown, but a stream may bring any amount): header counts (PLY, PCD) and the
/// decompressed size of a PCD `binary_compressed` body are checked against them before
/// anything is allocated, and formats without counts (XYZ, OBJ) stop with an error when
/// the points read reach them. The reader need not be seekable (a pipe, the standard
/// input): pass `len: None` for those.
///
/// # Errors
/// As [`read_cloud_from`]; [`MlsError::OverLimit`] when the input holds or declares more
/// than `limits` allow.
pub fn read_cloud_from_with<R: Read>(
    reader: R,
    format: InputFormat,
    len: Option<u64>,
    limits: &Limits,
) -> Result<PointCloud> {
    read_buffered(
        BufReader::with_capacity(64 * 1024, reader),
        format,
        len,
        limits,
    )
}

fn read_buffered<R: BufRead>(
    reader: R,
    format: InputFormat,
    len: Option<u64>,
    limits: &Limits,
) -> Result<PointCloud> {
    match format {
        InputFormat::Ply => ply::read(reader, len, limits),
        InputFormat::Xyz => text::read(reader, limits),
        InputFormat::Pcd => pcd::read(reader, len, limits),
        InputFormat::Obj => obj::read(reader, limits),
        InputFormat::Conf => Err(MlsError::Unsupported {
            message: "a .conf alignment names other files relative to its folder; read it from \
                      a path (read_cloud), not from a stream"
                .to_string(),
        }),
    }
}

/// Writes a cloud as PLY: `x y z` as `double`, plus `nx ny nz` when the cloud has normals.
///
/// # Errors
/// The writer's errors; [`std::io::ErrorKind::InvalidInput`] when the cloud has a normal
/// list of another length than its positions.
pub fn write_ply<W: Write>(w: W, cloud: &PointCloud, encoding: PlyEncoding) -> std::io::Result<()> {
    ply::write(w, cloud, encoding)
}

/// Writes a cloud as a PLY file, atomically (see [`crate::write_file_atomically`]).
///
/// # Errors
/// [`MlsError::Io`] naming the path.
pub fn write_ply_file(path: &Path, cloud: &PointCloud, encoding: PlyEncoding) -> Result<()> {
    crate::atomic::write_file_atomically(path, |w| ply::write(w, cloud, encoding))
}

/// An I/O error of a reader that does not know its file's name.
fn stream_error(source: std::io::Error) -> MlsError {
    MlsError::Io {
        path: PathBuf::from(STREAM_PATH),
        error: source,
    }
}

/// An initial capacity for `declared` points: the count itself when the input's length
/// vouched for it, else at most [`MAX_PREALLOCATED_POINTS`].
fn initial_capacity(declared: u64, len_checked: bool) -> usize {
    let n = if len_checked {
        declared
    } else {
        declared.min(MAX_PREALLOCATED_POINTS)
    };
    usize::try_from(n).unwrap_or(0)
}

/// Bytes a point takes in a cloud: its position, and its normal when it has one.
const fn point_bytes(with_normals: bool) -> u64 {
    if with_normals { 48 } else { 24 }
}

/// Checks a header's declared point count against `limits` before anything is allocated.
fn check_declared(limits: &Limits, declared: u64, with_normals: bool) -> Result<()> {
    limits.check_points(
        "",
        "the header declares",
        declared,
        point_bytes(with_normals),
    )
}

/// For readers without a declared count: checks that one more point, after `count`, stays
/// within `limits`.
fn check_one_more(limits: &Limits, count: usize, with_normals: bool) -> Result<()> {
    let next = u64::try_from(count).unwrap_or(u64::MAX).saturating_add(1);
    if next <= limits.max_points
        && next.saturating_mul(point_bytes(with_normals)) <= limits.max_memory
    {
        return Ok(());
    }
    limits.check_points(
        "",
        "the data holds at least",
        next,
        point_bytes(with_normals),
    )
}

/// The number of points a PLY or PCD header declares (the `vertex` element's count,
/// `POINTS`), reading the header only; `None` for formats without a count (XYZ, OBJ) and
/// for `.conf`.
fn declared_points<R: BufRead>(reader: R, format: InputFormat) -> Result<Option<u64>> {
    match format {
        InputFormat::Ply => ply::declared(reader).map(Some),
        InputFormat::Pcd => pcd::declared(reader).map(Some),
        InputFormat::Xyz | InputFormat::Obj | InputFormat::Conf => Ok(None),
    }
}

/// Parses one number; `None` when the token is not a number.
fn parse_number(token: &str) -> Option<f64> {
    token.parse::<f64>().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_from_extension() {
        let f = |p: &str| InputFormat::from_path(Path::new(p));
        assert_eq!(f("a/b.PLY"), Some(InputFormat::Ply));
        assert_eq!(f("x.csv"), Some(InputFormat::Xyz));
        assert_eq!(f("x.txt"), Some(InputFormat::Xyz));
        assert_eq!(f("x.pts"), Some(InputFormat::Xyz));
        assert_eq!(f("x.pcd"), Some(InputFormat::Pcd));
        assert_eq!(f("x.obj"), Some(InputFormat::Obj));
        assert_eq!(f("scans/bun.CONF"), Some(InputFormat::Conf));
        assert_eq!(f("x.stl"), None);
        assert_eq!(f("noext"), None);
    }

    #[test]
    fn sniffing() {
        let s = |b: &[u8]| InputFormat::sniff(b);
        assert_eq!(s(b"ply\nformat ascii 1.0\n"), Some(InputFormat::Ply));
        assert_eq!(s(b"ply\r\nformat ascii 1.0\r\n"), Some(InputFormat::Ply));
        assert_eq!(s(b"# .PCD v0.7\nVERSION 0.7\n"), Some(InputFormat::Pcd));
        assert_eq!(s(b"VERSION .5\nFIELDS x y z\n"), Some(InputFormat::Pcd));
        assert_eq!(
            s(b"# blender\nmtllib a.mtl\no Cube\nv 1 2 3\n"),
            Some(InputFormat::Obj)
        );
        assert_eq!(s(b"1 2 3\n4 5 6\n"), Some(InputFormat::Xyz));
        assert_eq!(s(b"x,y,z\n1,2,3\n"), Some(InputFormat::Xyz));
        assert_eq!(s(b"-1.5 2 3\n"), Some(InputFormat::Xyz));
        assert_eq!(
            s(b"camera 0 0 0 0 0 0 1\nbmesh a.ply 0 0 0 0 0 0 1\n"),
            Some(InputFormat::Conf)
        );
        assert_eq!(s(b""), None);
        assert_eq!(s(b"  \n# only a comment\n"), None);
        assert_eq!(s(b"hello\nworld\n"), None);
        assert_eq!(s(b"\xff\xfe\x00\x01"), None);
    }

    #[test]
    fn capacity_is_capped_without_a_length() {
        assert_eq!(initial_capacity(10, false), 10);
        assert_eq!(initial_capacity(u64::MAX, false), 1 << 16);
        assert_eq!(initial_capacity(3 << 20, true), 3 << 20);
    }

    fn temp_file(name: &str, bytes: &[u8]) -> (tempfile::TempDir, PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(name);
        std::fs::write(&path, bytes).unwrap();
        (dir, path)
    }

    #[test]
    fn read_cloud_sniffs_and_names_the_path() {
        let (_dir, path) = temp_file("cloud.data", b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n");
        let cloud = read_cloud(&path).unwrap();
        assert_eq!(cloud.len(), 1);

        let (_dir, path) = temp_file("bad.ply", b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 5      \n");
        let err = read_cloud(&path).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("bad.ply"), "{msg}");
        assert!(msg.contains("PLY line 9"), "{msg}");
        assert!(matches!(err, MlsError::InFile { .. }));

        let (_dir, path) = temp_file("empty.dat", b"");
        let msg = read_cloud(&path).unwrap_err().to_string();
        assert!(
            msg.contains("empty.dat") && msg.contains("empty file"),
            "{msg}"
        );

        let (_dir, path) = temp_file("empty.ply", b"");
        let msg = read_cloud(&path).unwrap_err().to_string();
        assert!(
            msg.contains("empty.ply") && msg.contains("empty file"),
            "{msg}"
        );

        let (_dir, path) = temp_file("words.dat", b"hello\nworld\n");
        let msg = read_cloud(&path).unwrap_err().to_string();
        assert!(
            msg.contains("words.dat") && msg.contains("cannot tell"),
            "{msg}"
        );

        let missing = Path::new("/nonexistent/dir/cloud.ply");
        let err = read_cloud(missing).unwrap_err();
        assert!(matches!(err, MlsError::Io { .. }));
        assert!(err.to_string().contains("/nonexistent/dir/cloud.ply"));
    }

    #[test]
    fn read_cloud_sniffs_pcd_obj_and_xyz() {
        let (_dir, path) = temp_file("a", b"# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
        assert_eq!(read_cloud(&path).unwrap().len(), 1);
        let (_dir, path) = temp_file("b", b"o thing\nv 1 2 3\nv 4 5 6\nf 1 2 3\n");
        assert_eq!(read_cloud(&path).unwrap().len(), 2);
        let (_dir, path) = temp_file("c", b"1 2 3\n4 5 6\n7 8 9\n");
        assert_eq!(read_cloud(&path).unwrap().len(), 3);
    }

    #[test]
    fn write_ply_file_is_atomic_and_reads_back() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.ply");
        let cloud = PointCloud::new(vec![crate::math::Vec3::new(1.0, 2.0, 3.0)]);
        write_ply_file(&path, &cloud, PlyEncoding::BinaryLittleEndian).unwrap();
        assert_eq!(read_cloud(&path).unwrap(), cloud);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
