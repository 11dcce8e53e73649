//! Ctrl-C, SIGTERM and SIGHUP: stop at once, leaving no partial output behind.
//!
//! Every output is written atomically ([`mls_core::AtomicFile`]: a temporary file renamed
//! over the target), so the target is never partial. This module keeps the process-wide
//! list of the temporary files in progress, and the signal handler removes them before the
//! process exits. (Without it the default action of these signals would leave them as
//! `.NAME.*.partial` beside the target.) The list is the binary's business: the libraries
//! keep no process-wide state.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, PoisonError};

use anyhow::{Context as _, Result};

/// Exit code after Ctrl-C, SIGTERM or SIGHUP (128 + SIGINT, what shells use after Ctrl-C;
/// the handler is not told which of the three signals arrived).
pub const INTERRUPTED: i32 = 130;

/// Temporary files of the atomic writes in progress.
static IN_PROGRESS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Installs the handler of Ctrl-C, SIGTERM and SIGHUP (ctrlc's `termination` feature).
pub fn install_handler() {
    let handler = ctrlc::set_handler(|| {
        let removed = remove_partial_files(|_| true);
        #[allow(clippy::print_stderr)] // the binary's one place to report an interruption
        {
            eprintln!(
                "error: interrupted (Ctrl-C, SIGTERM or SIGHUP): stopped with no partial output left{}",
                if removed.is_empty() {
                    String::new()
                } else {
                    format!(" ({} unfinished temporary file(s) removed)", removed.len())
                }
            );
        }
        std::process::exit(INTERRUPTED);
    });
    if let Err(err) = handler {
        #[allow(clippy::print_stderr)] // a warning for the person at the terminal
        {
            eprintln!(
                "warning: cannot install the Ctrl-C/SIGTERM handler ({err}); an interruption may leave a .partial temporary file"
            );
        }
    }
}

/// Removes the temporary files in progress that `select` picks, and returns their paths.
///
/// The targets are never touched (they change only by a rename of a complete file), so
/// after this nothing of an interrupted write is left. A write that finishes after this
/// call fails to rename its (removed) temporary file and leaves the target as it was.
fn remove_partial_files(select: impl Fn(&Path) -> bool) -> Vec<PathBuf> {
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

/// A temporary file in the list while it lives.
pub struct Registered(PathBuf);

/// Puts the temporary file `path` in the list until the returned guard is dropped (for
/// [`mls_slicer::Sliced::write_as_registered`]).
pub fn register(path: &Path) -> Registered {
    Registered::new(path)
}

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

/// Writes `path` atomically, its temporary file in the list while it is written.
///
/// # Errors
/// The file system's errors (naming the path) or `write`'s.
pub fn write_file(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<&mut File>) -> Result<()>,
) -> Result<()> {
    let mut file = mls_core::AtomicFile::create(path)?;
    let _registered = Registered::new(file.temp_path());
    file.write_with(write)?;
    file.commit()
        .with_context(|| format!("cannot finish {}", path.display()))
}

#[cfg(test)]
mod tests {
    use std::io::Write as _;

    use super::*;

    #[test]
    fn partial_files_in_progress_can_be_removed() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        std::fs::write(&path, "old").unwrap();
        let result = write_file(&path, |w| {
            w.write_all(b"half")?;
            w.flush()?;
            // What the signal handler does while the write is in progress.
            // (Only this test's files: tests run in parallel in one process.)
            let removed = remove_partial_files(|p| p.starts_with(dir.path()));
            assert_eq!(removed.len(), 1);
            assert!(removed.iter().all(|p| !p.exists()));
            Ok(())
        });
        // The rename of the removed file fails: the old file stays, nothing else is left.
        assert!(result.is_err());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        // Finished writes are no longer in the list.
        write_file(&path, |w| Ok(w.write_all(b"new")?)).unwrap();
        assert!(remove_partial_files(|p| p.starts_with(dir.path())).is_empty());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
    }
}
