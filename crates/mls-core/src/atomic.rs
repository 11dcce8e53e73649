//! Atomic file output: write to a temporary file beside the target, then rename.
//!
//! A failure at any point (an error, a panic, a kill) leaves either the old file or the new
//! one at the target path, never a half-written one. A kill (SIGKILL, a crash) may leave the
//! temporary file `.NAME.XXXXXX.partial` beside the target, since nothing runs to remove it.
//! [`AtomicFile`] names its temporary file ([`AtomicFile::temp_path`]) so that an
//! application that handles signals can remove the ones in progress itself (the `mlsslice`
//! binary keeps that registry; a library has no business with process-wide state).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::error::{MlsError, Result};

/// A file being written atomically: a temporary file in the target's directory, renamed
/// over the target by [`AtomicFile::commit`]. Dropped without a commit, the temporary file
/// is removed and the target is left as it was.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    tmp: tempfile::NamedTempFile,
}

impl AtomicFile {
    /// Creates the temporary file `.NAME.XXXXXX.partial` beside `path`, with the
    /// permissions the target has (or those of a new file: 0666 less the umask).
    ///
    /// # Errors
    /// [`MlsError::Io`] when the directory is not writable.
    pub fn create(path: &Path) -> Result<Self> {
        let io_err = |source: std::io::Error| MlsError::Io {
            path: path.to_path_buf(),
            error: source,
        };
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let prefix = format!(".{name}.");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".partial");
        // A temporary file is private (0600); the output is a normal file: 0666 less the
        // umask, as `File::create` would make it.
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
        let tmp = builder.tempfile_in(dir).map_err(io_err)?;
        // Replacing a file keeps its permissions.
        if let Ok(old) = std::fs::metadata(path) {
            tmp.as_file()
                .set_permissions(old.permissions())
                .map_err(io_err)?;
        }
        Ok(Self {
            target: path.to_path_buf(),
            tmp,
        })
    }

    /// The temporary file's path (gone after [`AtomicFile::commit`] or a drop).
    #[must_use]
    pub fn temp_path(&self) -> &Path {
        self.tmp.path()
    }

    /// The target's path.
    #[must_use]
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Runs `write` on a buffered writer over the temporary file and flushes it (call it
    /// once, or several times to append).
    ///
    /// # Errors
    /// `write`'s error, or [`MlsError::Io`] when the flush fails.
    pub fn write_with<E>(
        &mut self,
        write: impl FnOnce(&mut BufWriter<&mut File>) -> std::result::Result<(), E>,
    ) -> std::result::Result<(), E>
    where
        E: From<MlsError>,
    {
        let mut writer = BufWriter::new(self.tmp.as_file_mut());
        write(&mut writer)?;
        writer.flush().map_err(|source| {
            E::from(MlsError::Io {
                path: self.target.clone(),
                error: source,
            })
        })
    }

    /// Syncs the temporary file and renames it over the target.
    ///
    /// # Errors
    /// [`MlsError::Io`] when the sync or the rename fails (the temporary file was removed
    /// meanwhile, say); the target is then as it was.
    pub fn commit(self) -> Result<()> {
        let target = self.target;
        let io_err = |source: std::io::Error| MlsError::Io {
            path: target.clone(),
            error: source,
        };
        self.tmp.as_file().sync_all().map_err(io_err)?;
        self.tmp.persist(&target).map_err(|e| io_err(e.error))?;
        Ok(())
    }
}

/// Writes `path` atomically: `write` fills a buffered temporary file in the same directory
/// ([`AtomicFile`]), which is flushed, synced and renamed over `path` only if `write`
/// succeeds.
///
/// # Errors
/// [`MlsError::Io`] when the directory is not writable, or any error `write` returns
/// (converted with `From<MlsError>` into `E`).
pub fn write_atomically<E>(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<&mut File>) -> std::result::Result<(), E>,
) -> std::result::Result<(), E>
where
    E: From<MlsError>,
{
    let mut file = AtomicFile::create(path)?;
    file.write_with(write)?;
    file.commit()?;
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
    fn a_removed_temporary_file_keeps_the_old_target() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        std::fs::write(&path, "old").unwrap();
        let mut file = AtomicFile::create(&path).unwrap();
        let temp = file.temp_path().to_path_buf();
        assert!(temp.exists() && temp.starts_with(dir.path()));
        let name = temp.file_name().unwrap().to_string_lossy().into_owned();
        assert!(
            name.starts_with(".out.txt.") && name.ends_with(".partial"),
            "{name}"
        );
        file.write_with(|w| {
            w.write_all(b"half").map_err(|error| MlsError::Io {
                path: PathBuf::new(),
                error,
            })
        })
        .unwrap();
        // What a signal handler does while the write is in progress.
        std::fs::remove_file(&temp).unwrap();
        // The rename of the removed file fails: the old file stays, nothing else is left.
        assert!(file.commit().is_err());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_dropped_atomic_file_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        let file = AtomicFile::create(&path).unwrap();
        drop(file);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[cfg(unix)]
    #[test]
    fn outputs_get_normal_permissions_and_replacements_keep_theirs() {
        use std::os::unix::fs::PermissionsExt as _;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        write_file_atomically(&path, |w| w.write_all(b"new")).unwrap();
        let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        // 0666 less some umask: readable by the owner and not the temporary file's 0600
        // unless the umask says so.
        assert!(mode & 0o600 == 0o600, "{mode:o}");
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o640)).unwrap();
        write_file_atomically(&path, |w| w.write_all(b"newer")).unwrap();
        let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
    }

    #[test]
    fn missing_directory_is_an_io_error() {
        let err = write_file_atomically(Path::new("/nonexistent-dir/x.ply"), |_| Ok(()));
        assert!(matches!(err, Err(MlsError::Io { .. })));
    }
}
