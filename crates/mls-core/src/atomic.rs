//! Atomic file output: write to a temporary file beside the target, then rename.
//!
//! A failure at any point (an error, a panic, a kill) leaves either the old file or the new
//! one at the target path, never a half-written one.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use crate::error::{MlsError, Result};

/// Writes `path` atomically: `write` fills a buffered temporary file in the same directory,
/// which is flushed, synced and renamed over `path` only if `write` succeeds.
///
/// # Errors
/// [`MlsError::Io`] when the directory is not writable, or any error `write` returns
/// (converted with `From<std::io::Error>` into `E`).
pub fn write_atomically<E>(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<&mut File>) -> std::result::Result<(), E>,
) -> std::result::Result<(), E>
where
    E: From<MlsError>,
{
    let io_err = |source: std::io::Error| {
        E::from(MlsError::Io {
            path: path.to_path_buf(),
            error: source,
        })
    };
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut tmp = tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(".partial")
        .tempfile_in(dir)
        .map_err(io_err)?;
    {
        let mut writer = BufWriter::new(tmp.as_file_mut());
        write(&mut writer)?;
        writer.flush().map_err(io_err)?;
    }
    tmp.as_file().sync_all().map_err(io_err)?;
    tmp.persist(path).map_err(|e| io_err(e.error))?;
    Ok(())
}

/// [`write_atomically`] with the crate's own error type.
///
/// # Errors
/// As [`write_atomically`].
pub fn write_file_atomically(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<&mut File>) -> std::io::Result<()>,
) -> Result<()> {
    write_atomically::<MlsError>(path, |w| {
        write(w).map_err(|source| MlsError::Io {
            path: path.to_path_buf(),
            error: source,
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn success_replaces_and_failure_keeps_the_old_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        std::fs::write(&path, "old").unwrap();
        let failed = write_file_atomically(&path, |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("disk on fire"))
        });
        assert!(failed.is_err());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        write_file_atomically(&path, |w| w.write_all(b"new")).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        // No temporary files are left behind.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn missing_directory_is_an_io_error() {
        let err = write_file_atomically(Path::new("/nonexistent-dir/x.ply"), |_| Ok(()));
        assert!(matches!(err, Err(MlsError::Io { .. })));
    }
}
