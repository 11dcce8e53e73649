//! Output files: atomic replacement of regular files, direct writes into everything else.
//!
//! - A **regular file** (new or existing) is written through a temporary file beside it,
//!   renamed over the target by [`AtomicFile::commit`]: a failure at any point (an error, a
//!   panic, a kill) leaves either the old file or the new one at the target path, never a
//!   half-written one. A kill (SIGKILL, a crash) may leave the temporary file
//!   `.NAME.XXXXXX.partial` beside the target, since nothing runs to remove it.
//!   [`AtomicFile`] names its temporary file ([`AtomicFile::temp_file`]) so that an
//!   application that handles signals can remove the ones in progress itself (the
//!   `mlsslice` binary keeps that registry; a library has no business with process-wide
//!   state). A long NAME is cut in the temporary name (the random part keeps it unique) so
//!   that the name stays within the file system's 255 bytes.
//! - A **symbolic link to a regular file** (or to nothing yet) is resolved: the file it
//!   points to is replaced atomically, and the link stays a link.
//! - **Anything else that exists** (a character or block device such as `/dev/null` or
//!   `/dev/full`, a FIFO, a socket; a link to one, such as `/proc/self/fd/1`) is opened and
//!   written directly, never replaced: renaming over `/dev/null` would put a regular file in
//!   its place. Its write errors (`ENOSPC` from `/dev/full`, `EPIPE`) are errors.
//! - **`-`**, through [`AtomicFile::create_output`] only, is the standard output.
//!
//! [`check_output`] checks an output path before any work is done: its folder exists, it
//! is not a folder, it is not one of the inputs.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::error::{MlsError, Result};

/// The path that stands for the standard output in [`AtomicFile::create_output`] and
/// [`check_output`].
pub const STDOUT_PATH: &str = "-";

/// Longest copy of the target's name in a temporary file's name, in bytes: with the dot,
/// the separator, the random part and `.partial` the temporary name stays well within the
/// 255 bytes (`NAME_MAX`) of common file systems.
const MAX_TEMP_NAME_BYTES: usize = 200;

/// Random characters in a temporary file's name.
const TEMP_RANDOM_CHARS: usize = 8;

/// How an [`AtomicFile`] writes its target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum OutputMode {
    /// Through a temporary file renamed over the target (a regular file, new or
    /// existing).
    Atomic,
    /// Directly into the existing target (a device, a FIFO, a socket): nothing is renamed.
    Direct,
    /// Into the standard output (the path `-` of [`AtomicFile::create_output`]).
    Stdout,
}

#[derive(Debug)]
enum Sink {
    Temp(tempfile::NamedTempFile),
    Direct(File),
}

/// A file being written: a temporary file in the target's directory, renamed over the
/// target by [`AtomicFile::commit`], or, for a target that is not a regular file, the
/// target itself (see the module docs and [`AtomicFile::mode`]). Dropped without a
/// commit, the temporary file is removed and the target is left as it was.
#[derive(Debug)]
pub struct AtomicFile {
    /// The path as given (what messages name).
    target: PathBuf,
    /// The file replaced: `target` with its symbolic links resolved.
    resolved: PathBuf,
    sink: Sink,
    mode: OutputMode,
}

impl AtomicFile {
    /// Opens `path` for writing. A regular file (or a new one) gets the temporary file
    /// `.NAME.XXXXXXXX.partial` beside it, with the permissions the target has (or those of a
    /// new file: 0666 less the umask); a symbolic link is resolved first and the file it
    /// points to is the one replaced; an existing target that is not a regular file (a
    /// device, a FIFO) is opened for writing as it is ([`OutputMode::Direct`]). `-` is a
    /// file named `-` here; see [`AtomicFile::create_output`] for the standard output.
    ///
    /// # Errors
    /// [`MlsError::Io`] when the directory is not writable or the target cannot be opened;
    /// [`MlsError::InvalidOutput`] when the target is a folder.
    pub fn create(path: &Path) -> Result<Self> {
        let io_err = |source: std::io::Error| MlsError::Io {
            path: path.to_path_buf(),
            error: source,
        };
        // Following links: what the path finally names, if anything.
        match std::fs::metadata(path) {
            Ok(meta) if meta.is_dir() => {
                return Err(MlsError::InvalidOutput {
                    path: path.to_path_buf(),
                    reason: "names a folder, not a file; give a file name".to_string(),
                });
            }
            Ok(meta) if !meta.is_file() => {
                // A device, a FIFO, a socket (or a link to one): write into it, never
                // replace it. No truncation: a device has no length, and a FIFO's reader
                // sees the bytes as they come.
                let file = std::fs::OpenOptions::new()
                    .write(true)
                    .open(path)
                    .map_err(io_err)?;
                return Ok(Self {
                    target: path.to_path_buf(),
                    resolved: path.to_path_buf(),
                    sink: Sink::Direct(file),
                    mode: OutputMode::Direct,
                });
            }
            Ok(_) | Err(_) => {}
        }
        let resolved = resolve_links(path).map_err(io_err)?;
        let dir = match resolved.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let mut builder = tempfile::Builder::new();
        let prefix = temp_prefix(&resolved);
        builder
            .prefix(&prefix)
            .suffix(".partial")
            .rand_bytes(TEMP_RANDOM_CHARS);
        // A temporary file is private (0600); the output is a normal file: 0666 less the
        // umask, as `File::create` would make it.
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
        let tmp = builder.tempfile_in(dir).map_err(io_err)?;
        // Replacing a file keeps its permissions.
        if let Ok(old) = std::fs::metadata(&resolved) {
            tmp.as_file()
                .set_permissions(old.permissions())
                .map_err(io_err)?;
        }
        Ok(Self {
            target: path.to_path_buf(),
            resolved,
            sink: Sink::Temp(tmp),
            mode: OutputMode::Atomic,
        })
    }

    /// [`AtomicFile::create`], except that `-` ([`STDOUT_PATH`]) is the standard output
    /// ([`OutputMode::Stdout`]: written directly, through a duplicate of its descriptor,
    /// so the bytes follow whatever the process wrote there before). What a command-line
    /// tool should call for an output argument.
    ///
    /// # Errors
    /// As [`AtomicFile::create`]; [`MlsError::Io`] when the standard output cannot be
    /// duplicated (it is closed).
    pub fn create_output(path: &Path) -> Result<Self> {
        if path.as_os_str() != STDOUT_PATH {
            return Self::create(path);
        }
        let file = stdout_file().map_err(|error| MlsError::Io {
            path: path.to_path_buf(),
            error,
        })?;
        Ok(Self {
            target: path.to_path_buf(),
            resolved: path.to_path_buf(),
            sink: Sink::Direct(file),
            mode: OutputMode::Stdout,
        })
    }

    /// How the target is written.
    #[must_use]
    pub fn mode(&self) -> OutputMode {
        self.mode
    }

    /// The temporary file's path (gone after [`AtomicFile::commit`] or a drop); `None`
    /// when the target is written directly ([`OutputMode::Direct`], [`OutputMode::Stdout`]),
    /// which leaves nothing to remove on an interruption.
    #[must_use]
    pub fn temp_file(&self) -> Option<&Path> {
        match &self.sink {
            Sink::Temp(tmp) => Some(tmp.path()),
            Sink::Direct(_) => None,
        }
    }

    /// The temporary file's path (gone after [`AtomicFile::commit`] or a drop), for
    /// callers written before direct targets existed: for a target written directly it is
    /// the empty path, which names no file (removing it fails harmlessly and removes
    /// nothing). Prefer [`AtomicFile::temp_file`].
    #[must_use]
    pub fn temp_path(&self) -> &Path {
        self.temp_file().unwrap_or(Path::new(""))
    }

    /// The target's path, as given.
    #[must_use]
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The file that [`AtomicFile::commit`] replaces: the target with its symbolic links
    /// resolved (the target itself when it is not a link).
    #[must_use]
    pub fn resolved_target(&self) -> &Path {
        &self.resolved
    }

    /// Runs `write` on a buffered writer over the temporary file (or the direct target)
    /// and flushes it (call it once, or several times to append).
    ///
    /// # Errors
    /// `write`'s error, or [`MlsError::Io`] when the flush fails (`ENOSPC` from a full
    /// device, say).
    pub fn write_with<E>(
        &mut self,
        write: impl FnOnce(&mut BufWriter<&mut File>) -> std::result::Result<(), E>,
    ) -> std::result::Result<(), E>
    where
        E: From<MlsError>,
    {
        let file = match &mut self.sink {
            Sink::Temp(tmp) => tmp.as_file_mut(),
            Sink::Direct(file) => file,
        };
        let mut writer = BufWriter::new(file);
        write(&mut writer)?;
        writer.flush().map_err(|source| {
            E::from(MlsError::Io {
                path: self.target.clone(),
                error: source,
            })
        })
    }

    /// Syncs the temporary file and renames it over the (resolved) target; for a direct
    /// target, nothing more is needed (the data was flushed by
    /// [`AtomicFile::write_with`]; devices and FIFOs cannot be synced).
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
        match self.sink {
            Sink::Temp(tmp) => {
                tmp.as_file().sync_all().map_err(io_err)?;
                tmp.persist(&self.resolved).map_err(|e| io_err(e.error))?;
            }
            Sink::Direct(mut file) => file.flush().map_err(io_err)?,
        }
        Ok(())
    }
}

/// The standard output as a [`File`]: a duplicate of descriptor 1 (same open file, same
/// offset).
#[cfg(unix)]
fn stdout_file() -> std::io::Result<File> {
    use std::os::fd::AsFd as _;
    Ok(File::from(std::io::stdout().as_fd().try_clone_to_owned()?))
}

#[cfg(windows)]
fn stdout_file() -> std::io::Result<File> {
    use std::os::windows::io::AsHandle as _;
    Ok(File::from(
        std::io::stdout().as_handle().try_clone_to_owned()?,
    ))
}

#[cfg(not(any(unix, windows)))]
fn stdout_file() -> std::io::Result<File> {
    Err(std::io::Error::new(
        std::io::ErrorKind::Unsupported,
        "writing to the standard output is not supported on this platform",
    ))
}

/// Follows the symbolic links of the last component of `path` (at most 40, as Linux does)
/// to the file they name, existing or not; a path that is not a link is itself.
fn resolve_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut current = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&current) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let link = std::fs::read_link(&current)?;
                current = match current.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            _ => return Ok(current),
        }
    }
    Err(std::io::Error::other(
        "too many levels of symbolic links (more than 40)",
    ))
}

/// `.NAME.` with NAME cut to [`MAX_TEMP_NAME_BYTES`] (at a character boundary where the
/// name is UTF-8).
fn temp_prefix(path: &Path) -> std::ffi::OsString {
    let name = path.file_name().unwrap_or_default();
    let mut prefix = std::ffi::OsString::from(".");
    #[cfg(unix)]
    {
        use std::os::unix::ffi::{OsStrExt as _, OsStringExt as _};
        let bytes = name.as_bytes();
        let mut cut = bytes.len().min(MAX_TEMP_NAME_BYTES);
        if let Ok(text) = std::str::from_utf8(bytes) {
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
        }
        prefix.push(std::ffi::OsString::from_vec(
            bytes.get(..cut).unwrap_or(bytes).to_vec(),
        ));
    }
    #[cfg(not(unix))]
    {
        let text = name.to_string_lossy();
        let mut cut = text.len().min(MAX_TEMP_NAME_BYTES);
        while !text.is_char_boundary(cut) {
            cut -= 1;
        }
        prefix.push(text.get(..cut).unwrap_or(""));
    }
    prefix.push(".");
    prefix
}

/// Checks an output path before any work is done, so that a long computation does not end
/// in an error that was known at the start. `inputs` are the files the job reads (`-` and
/// paths that do not exist are skipped).
///
/// - `-` ([`STDOUT_PATH`]) is the standard output: fine.
/// - A path ending in `/` names a folder: refused.
/// - The folder it would be written in must exist and be a folder.
/// - An existing target must not be a folder, and must not be one of the inputs: the same
///   file (device and inode on Unix) through any alias, symbolic link or hard link.
///
/// Whether the folder is writable is not checked: creating the file says so.
///
/// # Errors
/// [`MlsError::InvalidOutput`] naming the path and what is wrong;
/// [`MlsError::Io`] when the target exists but cannot be examined.
pub fn check_output(path: &Path, inputs: &[&Path]) -> Result<()> {
    let invalid = |reason: String| MlsError::InvalidOutput {
        path: path.to_path_buf(),
        reason,
    };
    if path.as_os_str() == STDOUT_PATH {
        return Ok(());
    }
    if path.as_os_str().is_empty() {
        return Err(invalid("the output path is empty".to_string()));
    }
    let text = path.as_os_str().to_string_lossy();
    if text.ends_with('/') || text.ends_with(std::path::MAIN_SEPARATOR) {
        return Err(invalid(
            "names a folder (it ends in '/'); give a file name, e.g. out.json inside it"
                .to_string(),
        ));
    }
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    match std::fs::metadata(dir) {
        Ok(meta) if meta.is_dir() => {}
        Ok(_) => {
            return Err(invalid(format!(
                "{} is not a folder, so no file can be written in it",
                dir.display()
            )));
        }
        Err(err) if err.kind() == std::io::ErrorKind::NotFound => {
            return Err(invalid(format!(
                "the folder {} does not exist; create it first",
                dir.display()
            )));
        }
        Err(err) if err.raw_os_error() == Some(20) => {
            // ENOTDIR: a component of the folder's path is a file.
            return Err(invalid(format!(
                "{} is not a folder (a part of it is a file)",
                dir.display()
            )));
        }
        Err(error) => {
            return Err(MlsError::Io {
                path: dir.to_path_buf(),
                error,
            });
        }
    }
    let target = match std::fs::metadata(path) {
        Ok(meta) => meta,
        Err(err) if err.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(error) => {
            return Err(MlsError::Io {
                path: path.to_path_buf(),
                error,
            });
        }
    };
    if target.is_dir() {
        return Err(invalid(
            "names a folder, not a file; give a file name, e.g. out.json inside it".to_string(),
        ));
    }
    for input in inputs {
        if input.as_os_str() == STDOUT_PATH {
            continue;
        }
        let Ok(meta) = std::fs::metadata(input) else {
            continue;
        };
        if same_file(&meta, &target) && meta.is_file() {
            return Err(invalid(format!(
                "is the input {} (the same file); refusing to overwrite the input, choose \
                 another output path",
                input.display()
            )));
        }
    }
    Ok(())
}

/// Whether two metadata describe the same file.
#[cfg(unix)]
fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt as _;
    a.dev() == b.dev() && a.ino() == b.ino()
}

#[cfg(not(unix))]
fn same_file(_: &std::fs::Metadata, _: &std::fs::Metadata) -> bool {
    false
}

/// Writes `path` atomically: `write` fills a buffered temporary file in the same directory
/// ([`AtomicFile`]), which is flushed, synced and renamed over `path` only if `write`
/// succeeds. A `path` that is a device or a FIFO is written directly ([`OutputMode`]).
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

    #[cfg(unix)]
    #[test]
    fn devices_are_written_into_never_replaced() {
        use std::os::unix::fs::FileTypeExt as _;
        let dir = tempfile::tempdir().unwrap();
        // Links to the devices: the same as naming them, without touching /dev.
        let null = dir.path().join("null");
        let full = dir.path().join("full");
        std::os::unix::fs::symlink("/dev/null", &null).unwrap();
        std::os::unix::fs::symlink("/dev/full", &full).unwrap();
        let file = AtomicFile::create(&null).unwrap();
        assert_eq!(file.mode(), OutputMode::Direct);
        assert_eq!(file.temp_file(), None);
        assert_eq!(file.temp_path(), Path::new(""));
        drop(file);
        write_file_atomically(&null, |w| w.write_all(b"nothing")).unwrap();
        // Still a link to the device, and no temporary file beside it.
        assert!(
            std::fs::symlink_metadata(&null)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_link(&null).unwrap(), Path::new("/dev/null"));
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
        // A full device says so.
        let err = write_file_atomically(&full, |w| w.write_all(&[7u8; 100_000])).unwrap_err();
        match &err {
            MlsError::Io { error, .. } => {
                assert_eq!(error.raw_os_error(), Some(28), "{err}"); // ENOSPC
            }
            other => panic!("{other}"),
        }
        let err = write_file_atomically(&full, |w| w.write_all(b"small")).unwrap_err();
        assert!(err.to_string().contains("full"), "{err}");
        // A device named directly.
        write_file_atomically(Path::new("/dev/null"), |w| w.write_all(b"x")).unwrap();
        assert!(
            std::fs::metadata("/dev/null")
                .unwrap()
                .file_type()
                .is_char_device()
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_is_written_into() {
        use std::os::unix::fs::FileTypeExt as _;
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("pipe.json");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(made.success());
        let reader = {
            let fifo = fifo.clone();
            std::thread::Builder::new()
                .name("fifo reader".into())
                .spawn(move || std::fs::read(&fifo).unwrap())
                .unwrap()
        };
        write_file_atomically(&fifo, |w| w.write_all(b"through the pipe")).unwrap();
        assert_eq!(reader.join().unwrap(), b"through the pipe");
        assert!(
            std::fs::symlink_metadata(&fifo)
                .unwrap()
                .file_type()
                .is_fifo()
        );
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[cfg(unix)]
    #[test]
    fn a_link_to_a_regular_file_survives_and_its_file_is_replaced() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.txt");
        std::fs::write(&real, "old").unwrap();
        let link = dir.path().join("link.txt");
        std::os::unix::fs::symlink("real.txt", &link).unwrap();
        let file = AtomicFile::create(&link).unwrap();
        assert_eq!(file.mode(), OutputMode::Atomic);
        assert_eq!(file.resolved_target(), real.as_path());
        drop(file);
        write_file_atomically(&link, |w| w.write_all(b"new")).unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_to_string(&real).unwrap(), "new");
        // A dangling link: the file it names is created.
        let dangling = dir.path().join("dangling.txt");
        std::os::unix::fs::symlink("made.txt", &dangling).unwrap();
        write_file_atomically(&dangling, |w| w.write_all(b"made")).unwrap();
        assert_eq!(
            std::fs::read_to_string(dir.path().join("made.txt")).unwrap(),
            "made"
        );
        assert!(
            std::fs::symlink_metadata(&dangling)
                .unwrap()
                .file_type()
                .is_symlink()
        );
    }

    #[test]
    fn long_names_get_short_unique_temporary_names() {
        let dir = tempfile::tempdir().unwrap();
        for len in [200, 239, 240, 250, 255] {
            let name = format!("{}.json", "n".repeat(len - 5));
            let path = dir.path().join(&name);
            let mut a = AtomicFile::create(&path).unwrap();
            let b = AtomicFile::create(&path).unwrap();
            let temp = a.temp_file().unwrap().file_name().unwrap().len();
            assert!(temp <= 255, "{len}: {temp}");
            assert_ne!(a.temp_file(), b.temp_file());
            drop(b);
            a.write_with(|w| {
                w.write_all(b"x").map_err(|error| MlsError::Io {
                    path: PathBuf::new(),
                    error,
                })
            })
            .unwrap();
        }
        // Multi-byte names are cut at a character boundary.
        let name: String = "é".repeat(127);
        let path = dir.path().join(&name);
        write_file_atomically(&path, |w| w.write_all(b"x")).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"x");
    }

    #[test]
    fn a_folder_target_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let err = AtomicFile::create(dir.path()).unwrap_err();
        assert!(matches!(err, MlsError::InvalidOutput { .. }), "{err}");
        assert!(err.to_string().contains("names a folder"), "{err}");
    }

    #[test]
    fn stdout_is_a_direct_output() {
        let out = AtomicFile::create_output(Path::new("-")).unwrap();
        assert_eq!(out.mode(), OutputMode::Stdout);
        assert_eq!(out.temp_file(), None);
        // Without create_output, `-` is a file of that name.
        let dir = tempfile::tempdir().unwrap();
        let dash = dir.path().join("-");
        let file = AtomicFile::create(&dash).unwrap();
        assert_eq!(file.mode(), OutputMode::Atomic);
    }

    #[test]
    fn check_output_refuses_folders_missing_folders_and_inputs() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.ply");
        std::fs::write(&input, "ply").unwrap();
        let ok = dir.path().join("out.json");
        assert!(check_output(&ok, &[&input]).is_ok());
        assert!(check_output(Path::new("-"), &[&input]).is_ok());
        let msg = |p: &Path| check_output(p, &[&input]).unwrap_err().to_string();
        // The input itself, through a link, through a hard link, through an alias.
        assert!(msg(&input).contains("refusing to overwrite the input"));
        #[cfg(unix)]
        {
            let link = dir.path().join("link.ply");
            std::os::unix::fs::symlink(&input, &link).unwrap();
            assert!(msg(&link).contains("refusing to overwrite the input"));
            let hard = dir.path().join("hard.ply");
            std::fs::hard_link(&input, &hard).unwrap();
            assert!(msg(&hard).contains("refusing to overwrite the input"));
            let alias = dir.path().join(".").join("in.ply");
            assert!(msg(&alias).contains("refusing to overwrite the input"));
        }
        // Folders.
        let m = msg(dir.path());
        assert!(m.contains("names a folder"), "{m}");
        let slash = PathBuf::from(format!("{}/", ok.display()));
        let m = msg(&slash);
        assert!(
            m.contains("names a folder") && m.contains("ends in '/'"),
            "{m}"
        );
        let m = msg(&dir.path().join("missing").join("out.json"));
        assert!(m.contains("folder") && m.contains("does not exist"), "{m}");
        let m = msg(&input.join("out.json"));
        assert!(
            m.contains("is not a folder") && !m.contains("Not a directory"),
            "{m}"
        );
        // A device is not an input even when an input is a device.
        assert!(check_output(Path::new("/dev/null"), &[Path::new("/dev/null")]).is_ok());
    }
}
