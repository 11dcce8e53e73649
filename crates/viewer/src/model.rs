//! The app without a window: state, document, running job, camera. [`Model::apply`] runs
//! commands; [`Model::poll`] takes in finished jobs. Tested without egui.

use std::sync::Arc;

use mls_core::Vec3;
use mls_slicer::Layer;

use crate::camera::OrbitCamera;
use crate::command::Command;
use crate::jobs::{Job, JobEvent};
use crate::scene::{Document, Geometry};
use crate::source::Source;
use crate::state::{Axis, ViewOptions, ViewerState};

/// A line for the status bar.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Status {
    /// The text.
    pub text: String,
    /// Whether it reports a failure.
    pub error: bool,
}

/// The whole app state without any egui type.
#[derive(Debug, Default)]
pub struct Model {
    /// Settings.
    pub state: ViewerState,
    /// What is loaded and computed.
    pub doc: Document,
    /// The running job, if any.
    pub job: Option<Job>,
    /// The status line.
    pub status: Status,
    /// The 3D view's camera.
    pub camera: OrbitCamera,
    geometry: Arc<Geometry>,
    geometry_key: Option<(u64, ViewKey)>,
    geometry_rev: u64,
    /// How long the last geometry rebuild took (on the UI thread).
    pub geometry_seconds: f64,
    pending_source: Option<Source>,
}

/// The display options that change the 3D geometry (point size does not).
#[derive(Debug, Clone, Copy, PartialEq)]
struct ViewKey(ViewOptions);

impl ViewKey {
    fn of(v: &ViewOptions) -> Self {
        Self(ViewOptions {
            point_size: 0.0,
            near_band: 0.0,
            ..*v
        })
    }
}

impl Model {
    /// A model with these settings.
    #[must_use]
    pub fn new(state: ViewerState) -> Self {
        Self {
            state,
            ..Self::default()
        }
    }

    /// Whether a job runs.
    #[must_use]
    pub fn busy(&self) -> bool {
        self.job.is_some()
    }

    /// The selected layer of the result, if any.
    #[must_use]
    pub fn layer(&self) -> Option<&Layer> {
        let layers = &self.doc.result.as_ref()?.layers;
        layers.get(self.state.layer.min(layers.len().checked_sub(1)?))
    }

    /// The toolpaths of the selected layer, when the last slice ran a process.
    #[must_use]
    pub fn layer_toolpaths(&self) -> Option<&mls_slicer::process::LayerToolpaths> {
        let index = self.layer()?.index;
        self.doc
            .toolpaths
            .as_ref()?
            .layers
            .iter()
            .find(|l| l.index == index)
    }

    /// Runs a command.
    pub fn apply(&mut self, cmd: Command) {
        match cmd {
            Command::Open(source) => {
                self.pending_source = Some(source.clone());
                self.start(Job::load(source));
            }
            Command::Slice => self.slice(),
            Command::Cancel => {
                if let Some(job) = &self.job {
                    job.progress.cancel();
                    self.set_status("cancelling…", false);
                }
            }
            Command::SelectLayer(i) => self.state.layer = self.clamp_layer(i),
            Command::StepLayer(d) => {
                let i = i64::try_from(self.state.layer).unwrap_or(i64::MAX);
                let next = usize::try_from(i.saturating_add(d).max(0)).unwrap_or(0);
                self.state.layer = self.clamp_layer(next);
            }
            Command::Export { path, format } => match &self.doc.result {
                Some(result) => match mls_slicer::write_layers(&path, format, result, 1.0) {
                    Ok(()) => {
                        self.set_status(&format!("wrote {format} to {}", path.display()), false);
                    }
                    Err(e) => self.set_status(&format!("{e:#}"), true),
                },
                None => self.set_status("nothing to export: slice first", true),
            },
            Command::FitView => self.fit_view(),
        }
    }

    fn clamp_layer(&self, i: usize) -> usize {
        let n = self.doc.result.as_ref().map_or(0, |r| r.layers.len());
        i.min(n.saturating_sub(1))
    }

    fn set_status(&mut self, text: &str, error: bool) {
        text.clone_into(&mut self.status.text);
        self.status.error = error;
    }

    fn start(&mut self, job: anyhow::Result<Job>) {
        if let Some(old) = self.job.take() {
            old.progress.cancel();
        }
        match job {
            Ok(job) => {
                self.set_status(&format!("{}…", job.what), false);
                self.job = Some(job);
            }
            Err(e) => self.set_status(&format!("{e:#}"), true),
        }
    }

    fn slice(&mut self) {
        let Some(cloud) = self.doc.cloud.clone() else {
            self.set_status(
                "open a point cloud first (a JSON result cannot be re-sliced)",
                true,
            );
            return;
        };
        let h = self.state.params.h;
        let surface = self
            .doc
            .surface
            .as_ref()
            .filter(|(_, built_for)| *built_for == h)
            .map(|(s, _)| Arc::clone(s));
        let job = Job::slice(cloud, surface, h, self.state.params);
        self.start(job);
    }

    /// Takes in a finished job; `true` when something changed.
    pub fn poll(&mut self) -> bool {
        let Some(event) = self.job.as_ref().and_then(Job::poll) else {
            return false;
        };
        self.job = None;
        self.handle(event);
        true
    }

    /// Waits for the running job and takes it in (tests, screenshots); then, when the
    /// document asks for a follow-up job (auto slicing), waits for that too.
    pub fn wait_idle(&mut self) {
        while let Some(job) = self.job.take() {
            let event = job.wait();
            self.handle(event);
        }
    }

    fn handle(&mut self, event: JobEvent) {
        match event {
            JobEvent::CloudLoaded(cloud) => {
                let n = cloud.len();
                let source = self.pending_source.take();
                self.doc = Document {
                    cloud: Some(cloud),
                    source,
                    generation: self.doc.generation + 1,
                    ..Document::default()
                };
                self.state.layer = 0;
                self.fit_view();
                self.set_status(&format!("{n} points"), false);
                if self.state.auto_slice {
                    self.slice();
                }
            }
            JobEvent::ResultLoaded(result) => {
                if let Some(axis) = Axis::ALL.into_iter().find(|a| a.vector() == result.axis) {
                    self.state.params.axis = axis;
                }
                let text = format!(
                    "{} layers, {} contours ({} open)",
                    result.layers.len(),
                    result.stats.contours,
                    result.stats.open_contours
                );
                self.doc = Document {
                    source: self.pending_source.take(),
                    result: Some(*result),
                    generation: self.doc.generation + 1,
                    ..Document::default()
                };
                self.state.layer = 0;
                self.fit_view();
                self.set_status(&text, false);
            }
            JobEvent::Sliced(s) => {
                let text = format!(
                    "{} layers ({}), {} contours ({} open)",
                    s.result.layers.len(),
                    s.analysis
                        .uniform
                        .map_or_else(|| "uniform".to_owned(), |u| format!("{} uniform", u.layers)),
                    s.result.stats.contours,
                    s.result.stats.open_contours
                );
                self.doc.surface = Some((s.surface, self.state.params.h));
                self.doc.result = Some(s.result);
                self.doc.analysis = Some(s.analysis);
                self.doc.samples = s.samples;
                self.doc.toolpaths = s.toolpaths;
                self.doc.generation += 1;
                self.state.layer = self.clamp_layer(self.state.layer);
                self.set_status(&text, false);
            }
            JobEvent::Cancelled => self.set_status("cancelled", false),
            JobEvent::Failed(e) => self.set_status(&e, true),
        }
    }

    /// Frames the document in the 3D view, with the build axis up.
    pub fn fit_view(&mut self) {
        let axis = self.doc.axis(self.state.params.axis.vector());
        #[allow(clippy::cast_possible_truncation)] // drawing needs no f64
        {
            self.camera.up = [axis.x as f32, axis.y as f32, axis.z as f32];
        }
        if let Some((lo, hi)) = self.doc.bounds() {
            #[allow(clippy::cast_possible_truncation)]
            self.camera.fit([0.0; 3], (0.5 * (hi - lo).length()) as f32);
        }
    }

    /// The 3D geometry for the current document and display options, rebuilt only when
    /// either changed; with the generation to key GPU uploads on.
    pub fn geometry(&mut self) -> (Arc<Geometry>, u64) {
        let key = (self.doc.generation, ViewKey::of(&self.state.view));
        if self.geometry_key != Some(key) {
            let t = std::time::Instant::now();
            self.geometry = Arc::new(Geometry::build(
                &self.doc,
                &self.state.view,
                self.state.params.axis.vector(),
            ));
            self.geometry_key = Some(key);
            self.geometry_rev += 1;
            self.geometry_seconds = t.elapsed().as_secs_f64();
        }
        (Arc::clone(&self.geometry), self.geometry_rev)
    }

    /// The build axis of the document (the result's, else the parameter).
    #[must_use]
    pub fn axis(&self) -> Vec3 {
        self.doc.axis(self.state.params.axis.vector())
    }
}
