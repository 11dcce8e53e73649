//! Heavy work off the UI thread: loading a file, building the MLS surface, slicing.
//!
//! A [`Job`] runs on a named thread and reports through a channel that the app polls each
//! frame; its [`JobProgress`] is shared, so the progress bar reads it without locking and
//! the Cancel button sets a flag the pipeline checks between stages and before each layer
//! ([`mls_slicer::Progress::cancelled`]).

use std::sync::atomic::{AtomicBool, AtomicU8, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, TryRecvError};
use std::sync::{Arc, Mutex};

use anyhow::{Context as _, Result};
use mls_core::{MlsSurface, PointCloud, Real, Scale, SurfaceOptions};
use mls_slicer::{Error, LayerPlan, SliceResult, Stage, SurfaceSample};

use crate::scene::Analysis;
use crate::source::Source;

/// The outcome of a slicing job.
#[derive(Debug)]
pub struct Sliced {
    /// The surface the layers were cut from (reused by the next slice with the same h).
    pub surface: Arc<MlsSurface>,
    /// The layers.
    pub result: SliceResult,
    /// The plan behind them.
    pub plan: LayerPlan,
    /// Per-layer θ, k and the uniform comparison.
    pub analysis: Analysis,
    /// The planning samples: position on the surface and what the planner saw there.
    pub samples: Vec<(mls_core::Vec3, SurfaceSample)>,
    /// The process stage's toolpaths, when a process was chosen.
    pub toolpaths: Option<mls_slicer::Toolpaths>,
}

/// A message from a job.
#[derive(Debug)]
pub enum JobEvent {
    /// A cloud was read.
    CloudLoaded(Arc<PointCloud>),
    /// A slice result was read from JSON.
    ResultLoaded(Box<SliceResult>),
    /// Slicing finished.
    Sliced(Box<Sliced>),
    /// The job was cancelled; nothing changed.
    Cancelled,
    /// The job failed; the message says why.
    Failed(String),
}

/// What a job is doing, for the progress bar.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Reading a file or generating a shape.
    Loading,
    /// Building the MLS surface (normals, index, h).
    Surface,
    /// Evaluating the planning samples.
    Samples,
    /// Planning layers.
    Plan,
    /// Tracing contours.
    Contours,
    /// Measuring the layers against the surface (and splitting those over the cusp).
    Measure,
    /// Comparing with uniform slicing.
    Analysis,
}

impl Phase {
    const ALL: [Phase; 7] = [
        Phase::Loading,
        Phase::Surface,
        Phase::Samples,
        Phase::Plan,
        Phase::Contours,
        Phase::Measure,
        Phase::Analysis,
    ];

    /// A label for the progress bar.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Phase::Loading => "loading",
            Phase::Surface => "building the MLS surface",
            Phase::Samples => "sampling the surface",
            Phase::Plan => "planning layers",
            Phase::Contours => "tracing contours",
            Phase::Measure => "measuring the layers against the surface",
            Phase::Analysis => "comparing with uniform layers",
        }
    }
}

/// Progress shared between a job and the UI.
#[derive(Debug, Default)]
pub struct JobProgress {
    cancel: AtomicBool,
    phase: AtomicU8,
    done: AtomicUsize,
    total: AtomicUsize,
}

impl JobProgress {
    /// Asks the job to stop.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Whether cancellation was asked.
    #[must_use]
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// The current phase.
    #[must_use]
    pub fn phase(&self) -> Phase {
        let i = usize::from(self.phase.load(Ordering::Relaxed));
        Phase::ALL.get(i).copied().unwrap_or(Phase::Loading)
    }

    /// Layers done and in total during [`Phase::Contours`].
    #[must_use]
    pub fn layers(&self) -> (usize, usize) {
        (
            self.done.load(Ordering::Relaxed),
            self.total.load(Ordering::Relaxed),
        )
    }

    /// A fraction in [0, 1] for the bar (layers during contours, else 0).
    #[must_use]
    pub fn fraction(&self) -> f32 {
        let (done, total) = self.layers();
        if self.phase() == Phase::Contours && total > 0 {
            #[allow(clippy::cast_precision_loss)] // layer counts are far below 2^24
            let f = done as f32 / total as f32;
            f.clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    fn set_phase(&self, phase: Phase) {
        let i = Phase::ALL.iter().position(|p| *p == phase).unwrap_or(0);
        self.phase
            .store(u8::try_from(i).unwrap_or(0), Ordering::Relaxed);
    }
}

impl mls_slicer::Progress for JobProgress {
    fn stage(&self, stage: Stage) {
        match stage {
            Stage::Read => self.set_phase(Phase::Loading),
            Stage::Surface { .. } => self.set_phase(Phase::Surface),
            Stage::Samples => self.set_phase(Phase::Samples),
            Stage::Plan => self.set_phase(Phase::Plan),
            Stage::Contours { total } => {
                self.done.store(0, Ordering::Relaxed);
                self.total.store(total, Ordering::Relaxed);
                self.set_phase(Phase::Contours);
            }
            Stage::Measure { total } => {
                self.done.store(0, Ordering::Relaxed);
                self.total.store(total, Ordering::Relaxed);
                self.set_phase(Phase::Measure);
            }
            // The process stage and stages to come: the phase as it was.
            _ => {}
        }
    }

    fn layer_done(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
    }

    fn cancelled(&self) -> bool {
        self.is_cancelled()
    }
}

/// A running job: its thread reports on a channel.
#[derive(Debug)]
pub struct Job {
    /// Progress and the cancel flag.
    pub progress: Arc<JobProgress>,
    events: Mutex<Receiver<JobEvent>>,
    /// What the job does, for the status line.
    pub what: String,
}

impl Job {
    fn spawn(
        what: String,
        work: impl FnOnce(&Arc<JobProgress>) -> JobEvent + Send + 'static,
    ) -> Result<Self> {
        let progress = Arc::new(JobProgress::default());
        let (tx, rx) = mpsc::channel();
        let shared = Arc::clone(&progress);
        std::thread::Builder::new()
            .name("mlsslice-view-job".into())
            .spawn(move || {
                let event = work(&shared);
                // The app may have dropped the job (a newer one replaced it): nobody listens.
                let _ = tx.send(event);
            })
            .context("cannot start a worker thread")?;
        Ok(Self {
            progress,
            events: Mutex::new(rx),
            what,
        })
    }

    /// The job's result once it is done (`None` while it runs). A job whose thread died
    /// without reporting gives [`JobEvent::Failed`].
    pub fn poll(&self) -> Option<JobEvent> {
        let rx = self.events.lock().ok()?;
        match rx.try_recv() {
            Ok(event) => Some(event),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(JobEvent::Failed(
                "the worker thread stopped without a result (a bug; please report it)".into(),
            )),
        }
    }

    /// Blocks until the job is done (for tests and the screenshot mode).
    pub fn wait(&self) -> JobEvent {
        match self.events.lock() {
            Ok(rx) => rx.recv().unwrap_or_else(|_| {
                JobEvent::Failed("the worker thread stopped without a result".into())
            }),
            Err(_) => JobEvent::Failed("the job's channel is poisoned".into()),
        }
    }

    /// Starts loading `source`.
    ///
    /// # Errors
    /// When no thread can be started.
    pub fn load(source: Source) -> Result<Self> {
        let what = format!("loading {}", source.name());
        Self::spawn(what, move |_| match load(&source) {
            Ok(event) => event,
            Err(e) => JobEvent::Failed(format!("{e:#}")),
        })
    }

    /// Starts slicing `cloud` (reusing `surface` when it was built with the same h).
    ///
    /// # Errors
    /// When no thread can be started.
    pub fn slice(
        cloud: Arc<PointCloud>,
        surface: Option<Arc<MlsSurface>>,
        h: Option<Real>,
        params: crate::state::SliceParams,
    ) -> Result<Self> {
        Self::spawn("slicing".into(), move |progress| {
            match slice_job(&cloud, surface, h, &params, progress) {
                Ok(sliced) => JobEvent::Sliced(Box::new(sliced)),
                Err(Error::Cancelled) => JobEvent::Cancelled,
                Err(e) => JobEvent::Failed(format!("{e:#}")),
            }
        })
    }
}

/// Reads a source.
///
/// # Errors
/// Unreadable or malformed files, unknown shapes.
pub fn load(source: &Source) -> Result<JobEvent> {
    match source {
        Source::Cloud(path) => {
            let cloud = mls_core::read_cloud(path)
                .map_err(anyhow::Error::from)
                .with_context(|| format!("reading {}", path.display()))?;
            Ok(JobEvent::CloudLoaded(Arc::new(cloud)))
        }
        Source::Synth(spec) => {
            let rest = spec.strip_prefix("synth:").unwrap_or(spec);
            let cloud = mls_core::synth::from_spec(rest)
                .map_err(anyhow::Error::from)
                .with_context(|| spec.clone())?;
            Ok(JobEvent::CloudLoaded(Arc::new(cloud)))
        }
        Source::Result(path) => Ok(JobEvent::ResultLoaded(Box::new(read_result(path)?))),
    }
}

/// Reads a JSON slice result (format version 1) written by `mlsslice slice -o X.json`.
///
/// # Errors
/// Unreadable files, malformed JSON, another format version.
pub fn read_result(path: &std::path::Path) -> Result<SliceResult> {
    let file =
        std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
    let result: SliceResult = serde_json::from_reader(std::io::BufReader::new(file))
        .with_context(|| format!("{} is not a JSON slice result", path.display()))?;
    if result.version != 1 {
        anyhow::bail!(
            "{}: format version {} (this viewer reads version 1)",
            path.display(),
            result.version
        );
    }
    Ok(result)
}

fn slice_job(
    cloud: &PointCloud,
    surface: Option<Arc<MlsSurface>>,
    h: Option<Real>,
    params: &crate::state::SliceParams,
    progress: &Arc<JobProgress>,
) -> Result<Sliced, Error> {
    let surface = match surface {
        Some(s) => s,
        None => {
            progress.set_phase(Phase::Surface);
            // The command line's automatic h (read from the cloud's noise) unless given.
            let scale = h.map_or(SurfaceOptions::DEFAULT_SCALE, Scale::Fixed);
            let opts = SurfaceOptions::default().with_scale(scale);
            Arc::new(MlsSurface::new(cloud.clone(), &opts)?)
        }
    };
    if progress.is_cancelled() {
        return Err(Error::Cancelled);
    }
    // The same job as the command line's, on the surface already built.
    let height = mls_slicer::part_height(&surface, params.axis.vector());
    let settings = params.settings(height);
    let sliced = mls_slicer::Job::from_surface(Arc::clone(&surface))
        .settings(settings)
        .process(mls_slicer::Process::of(settings.process).with_machine(settings.machine))
        .progress_shared(Arc::clone(progress) as Arc<dyn mls_slicer::Progress + Send + Sync>)
        .run()?;
    progress.set_phase(Phase::Analysis);
    let opts = *sliced.options();
    let samples = mls_slicer::surface_samples(&surface, opts.axis, opts.sample_cell * surface.h());
    if progress.is_cancelled() {
        return Err(Error::Cancelled);
    }
    // The uniform stack meeting the same bound, sliced and measured (the planner's model
    // cusp is no fair judge of either stack).
    let uniform = sliced.uniform_comparison(progress.as_ref())?;
    let analysis = Analysis::new(sliced.result(), sliced.plan(), &samples, uniform);
    let parts = sliced.into_parts();
    Ok(Sliced {
        surface,
        result: parts.result,
        plan: parts.plan,
        analysis,
        samples,
        toolpaths: parts.toolpaths,
    })
}
