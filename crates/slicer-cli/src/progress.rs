//! Progress of a job: its stages ([`Stage`]) and the reporter ([`Progress`]) that hears
//! of them and may ask the run to stop.

/// A stage of a [`crate::Job`], for progress reporting.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Stage {
    /// Reading the input (or generating it).
    Read,
    /// Building the MLS surface: the k-d index, the normals when estimated, h.
    Surface {
        /// Whether normals are estimated (none given, or recomputed).
        estimating_normals: bool,
    },
    /// Evaluating the surface at the planning samples.
    Samples,
    /// Planning layers.
    Plan,
    /// Tracing contours; `total` layers.
    Contours {
        /// Number of layers.
        total: usize,
    },
    /// Measuring the `total` layers against the surface, then splitting (and tracing again)
    /// those over the cusp bound; [`Progress::layer_done`] counts the measured layers.
    Measure {
        /// Number of layers to measure (before splits).
        total: usize,
    },
    /// The process stage: toolpaths of every layer.
    Process,
}

impl Stage {
    /// A short name: `read`, `surface`, `samples`, `plan`, `contours`, `measure`,
    /// `process`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Stage::Read => "read",
            Stage::Surface { .. } => "surface",
            Stage::Samples => "samples",
            Stage::Plan => "plan",
            Stage::Contours { .. } => "contours",
            Stage::Measure { .. } => "measure",
            Stage::Process => "process",
        }
    }
}

/// Receives progress: a stage starting, and layers finished during [`Stage::Contours`].
pub trait Progress: Sync {
    /// A stage begins.
    fn stage(&self, _stage: Stage) {}
    /// One more layer's contours are done.
    fn layer_done(&self) {}
    /// Whether the caller wants the run stopped. [`slice()`](crate::slice()) asks between stages and before
    /// each layer; once it answers `true`, the remaining layers are skipped and [`slice()`](crate::slice())
    /// returns [`crate::Error::Cancelled`]. Default: never.
    fn cancelled(&self) -> bool {
        false
    }
    /// During [`Stage::Samples`]: `done` of `total` planning samples evaluated (called
    /// every few thousand samples, from any worker thread, `done` not always increasing).
    fn samples_done(&self, _done: usize, _total: usize) {}
    /// A warning for the person running the job, as soon as it is known (a part whose
    /// size says the unit is wrong).
    fn notice(&self, _message: &str) {}
}

/// No progress reporting.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {}
