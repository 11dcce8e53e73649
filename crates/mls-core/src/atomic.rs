//! Atomic file output: write to a temporary file beside the target, then rename.
//!
//! A failure at any point (an error, a panic, a kill) leaves either the old file or the new
//! one at the target path, never a half-written one. A kill (SIGKILL, a crash) may leave the
//! temporary file `.NAME.XXXXXX.partial` beside the target, since nothing runs to remove it;
//! a signal handler can remove the ones in progress with [`remove_partial_files`].

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, PoisonError};

/// Temporary files of the atomic writes in progress.
static IN_PROGRESS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Removes the temporary files of every atomic write in progress, and returns their paths.
///
/// For a signal handler (Ctrl-C) that is about to end the process: the targets are never
/// touched (they change only by a rename of a complete file), so after this nothing of an
/// interrupted write is left. A write that finishes after this call fails to rename its
/// (removed) temporary file and leaves the target as it was.
pub fn remove_partial_files() -> Vec<PathBuf> {
    remove_partial_files_where(|_| true)
}

/// [`remove_partial_files`] for the temporary files that `select` picks.
fn remove_partial_files_where(select: impl Fn(&Path) -> bool) -> Vec<PathBuf> {
    let mut in_progress = IN_PROGRESS.lock().unwrap_or_else(PoisonError::into_inner);
    let (removed, kept): (Vec<PathBuf>, Vec<PathBuf>) =
        in_progress.drain(..).partition(|p| select(p));
    *in_progress = kept;
    for path in &removed {
        // Already gone (renamed an instant ago, or removed) is fine.
        let _ = std::fs::remove_file(path);
    }
    removed
}

/// Registers a temporary file for [`remove_partial_files`] while it lives.
struct Registered(PathBuf);

impl Registered {
    fn new(path: &Path) -> Self {
        IN_PROGRESS
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .push(path.to_path_buf());
        Self(path.to_path_buf())
    }
}

impl Drop for Registered {
    fn drop(&mut self) {
        IN_PROGRESS
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .retain(|p| *p != self.0);
    }
}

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
    let prefix = format!(".{name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".partial");
    // A temporary file is private (0600); the output is a normal file: 0666 less the
    // umask, as `File::create` would make it.
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let mut tmp = builder.tempfile_in(dir).map_err(io_err)?;
    // Replacing a file keeps its permissions.
    if let Ok(old) = std::fs::metadata(path) {
        tmp.as_file()
            .set_permissions(old.permissions())
            .map_err(io_err)?;
    }
    let _registered = Registered::new(tmp.path());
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
    fn partial_files_in_progress_can_be_removed() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        std::fs::write(&path, "old").unwrap();
        let result = write_file_atomically(&path, |w| {
            w.write_all(b"half")?;
            w.flush()?;
            // What a Ctrl-C handler does while the write is in progress.
            // (Only this test's files: tests run in parallel in one process.)
            let removed = remove_partial_files_where(|p| p.starts_with(dir.path()));
            assert_eq!(removed.len(), 1);
            assert!(removed.iter().all(|p| !p.exists()));
            Ok(())
        });
        // The rename of the removed file fails: the old file stays, nothing else is left.
        assert!(result.is_err());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        // Finished writes are no longer registered.
        write_file_atomically(&path, |w| w.write_all(b"new")).unwrap();
        assert!(remove_partial_files_where(|p| p.starts_with(dir.path())).is_empty());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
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
