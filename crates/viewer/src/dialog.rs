//! The native file dialog (rfd over the XDG desktop portal), on its own thread so the UI
//! keeps drawing while it is open.

use std::path::PathBuf;
use std::sync::mpsc::{self, Receiver};

/// Opens a file picker; the chosen path (or `None` when cancelled) arrives on the channel.
/// `None` when no thread can be started.
#[must_use]
pub fn pick_file() -> Option<Receiver<Option<PathBuf>>> {
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .name("mlsslice-view-dialog".into())
        .spawn(move || {
            let picked = rfd::FileDialog::new()
                .add_filter(
                    "point clouds and results",
                    &["ply", "xyz", "txt", "csv", "pcd", "obj", "json"],
                )
                .add_filter("all files", &["*"])
                .pick_file();
            let _ = tx.send(picked);
        })
        .ok()?;
    Some(rx)
}
