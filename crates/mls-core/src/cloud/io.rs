//! Readers and writers (placeholder until the I/O module lands).

use std::io::{Read, Write};
use std::path::Path;

use crate::cloud::PointCloud;
use crate::error::{MlsError, Result};

/// A point cloud file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputFormat {
    /// Stanford PLY.
    Ply,
    /// Whitespace or comma separated text.
    Xyz,
    /// PCL's PCD.
    Pcd,
    /// Wavefront OBJ (`v` lines).
    Obj,
}

/// PLY output encoding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlyEncoding {
    /// Text.
    Ascii,
    /// Binary little endian.
    BinaryLittleEndian,
}

/// Reads a cloud from a file.
///
/// # Errors
/// Always, for now.
pub fn read_cloud(path: &Path) -> Result<PointCloud> {
    Err(MlsError::Unsupported {
        message: format!("{}: readers not implemented yet", path.display()),
    })
}

/// Reads a cloud from a reader.
///
/// # Errors
/// Always, for now.
pub fn read_cloud_from<R: Read>(
    _reader: R,
    _format: InputFormat,
    _len: Option<u64>,
) -> Result<PointCloud> {
    Err(MlsError::Unsupported {
        message: "readers not implemented yet".into(),
    })
}

/// Writes PLY.
///
/// # Errors
/// I/O errors.
pub fn write_ply<W: Write>(
    _w: W,
    _cloud: &PointCloud,
    _encoding: PlyEncoding,
) -> std::io::Result<()> {
    Ok(())
}

/// Writes a PLY file atomically.
///
/// # Errors
/// I/O errors.
pub fn write_ply_file(_path: &Path, _cloud: &PointCloud, _encoding: PlyEncoding) -> Result<()> {
    Ok(())
}
