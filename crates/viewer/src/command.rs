//! What panels ask for; [`crate::Model::apply`] is the only place it happens.

use std::path::PathBuf;

use mls_slicer::Format;

use crate::source::Source;

/// A request from the UI (or a test) to change the model.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Open a cloud, a synthetic shape or a JSON result.
    Open(Source),
    /// Slice the loaded cloud with the current parameters.
    Slice,
    /// Stop the running job.
    Cancel,
    /// Show this layer in the layer view.
    SelectLayer(usize),
    /// Move the selected layer by this many layers (arrow keys).
    StepLayer(i64),
    /// Write the current result to a file, atomically.
    Export {
        /// Destination.
        path: PathBuf,
        /// Format.
        format: Format,
    },
    /// Frame the whole part in the 3D view.
    FitView,
}
