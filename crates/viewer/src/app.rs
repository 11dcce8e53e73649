//! The eframe app: lays out the panels around a [`Model`], runs their commands, and drives
//! the screenshot and benchmark modes.

use std::path::PathBuf;
use std::sync::mpsc::{Receiver, TryRecvError};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use crate::command::Command;
use crate::model::Model;
use crate::panels::{layer, params, plots, view3d};
use crate::source::Source;

/// What the app does besides being interactive.
#[derive(Debug, Clone, PartialEq)]
pub enum RunMode {
    /// A normal window.
    Interactive,
    /// Render one frame once loading and slicing are done, write it to this PNG, exit.
    Screenshot(PathBuf),
    /// Once idle, orbit this many frames and report the frame times, then exit.
    Bench(usize),
}

/// What a non-interactive run ended with: a report, or an error.
pub type Outcome = Arc<Mutex<Option<Result<String, String>>>>;

/// The eframe application: the [`Model`] plus what only a window needs.
pub struct ViewerApp {
    /// The app state (public for tests).
    pub model: Model,
    renderer: Option<view3d::SharedRenderer>,
    mode: RunMode,
    outcome: Outcome,
    idle_frames: usize,
    frame_times: Vec<Instant>,
    screenshot_requested: bool,
    export_stem: String,
    open_text: String,
    dialog: Option<Receiver<Option<PathBuf>>>,
    gl_error: Option<String>,
    finished: bool,
}

impl std::fmt::Debug for ViewerApp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ViewerApp")
            .field("mode", &self.mode)
            .field("gpu", &self.renderer.is_some())
            .finish_non_exhaustive()
    }
}

impl ViewerApp {
    /// The app on `model`. Uses the GPU renderer when eframe gives a GL context (the glow
    /// backend), else the CPU fallback (tests).
    #[must_use]
    pub fn new(
        cc: &eframe::CreationContext<'_>,
        model: Model,
        mode: RunMode,
        outcome: Outcome,
    ) -> Self {
        let (renderer, gl_error) = match cc.gl.as_deref() {
            Some(gl) => match crate::gl_points::PointRenderer::new(gl) {
                Ok(r) => (Some(Arc::new(Mutex::new(r))), None),
                Err(e) => (None, Some(e)),
            },
            None => (None, None),
        };
        let open_text = match &model.doc.source {
            Some(Source::Cloud(p) | Source::Result(p)) => p.display().to_string(),
            Some(Source::Synth(s)) => s.clone(),
            None => String::new(),
        };
        Self {
            model,
            renderer,
            mode,
            outcome,
            idle_frames: 0,
            frame_times: Vec::new(),
            screenshot_requested: false,
            export_stem: "slices".to_owned(),
            open_text,
            dialog: None,
            gl_error,
            finished: false,
        }
    }

    /// Whether the 3D view draws on the GPU.
    #[must_use]
    pub fn has_gpu(&self) -> bool {
        self.renderer.is_some()
    }

    fn finish(&mut self, ctx: &egui::Context, outcome: Result<String, String>) {
        self.finished = true;
        if let Ok(mut o) = self.outcome.lock() {
            *o = Some(outcome);
        }
        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
    }

    /// Screenshot and benchmark: wait until loaded and sliced, then act.
    fn drive_mode(&mut self, ctx: &egui::Context) {
        if self.mode == RunMode::Interactive || self.finished {
            return;
        }
        if let Some(e) = &self.gl_error {
            let e = format!("the GPU point renderer failed: {e}");
            self.finish(ctx, Err(e));
            return;
        }
        if self.model.busy() {
            self.idle_frames = 0;
            ctx.request_repaint();
            return;
        }
        if self.model.status.error {
            let e = self.model.status.text.clone();
            self.finish(ctx, Err(e));
            return;
        }
        self.idle_frames += 1;
        ctx.request_repaint();
        // A few frames for the layout (panel sizes, plot bounds) to settle.
        if self.idle_frames < 4 {
            return;
        }
        match self.mode.clone() {
            RunMode::Interactive => {}
            RunMode::Screenshot(path) => {
                if !self.screenshot_requested {
                    self.screenshot_requested = true;
                    let outcome = Arc::clone(&self.outcome);
                    let ctx2 = ctx.clone();
                    ctx.request_screenshot(move |image| {
                        let result = crate::screenshot::write_png(&path, &image)
                            .map(|()| {
                                format!(
                                    "wrote {} ({}×{})",
                                    path.display(),
                                    image.size[0],
                                    image.size[1]
                                )
                            })
                            .map_err(|e| format!("{e:#}"));
                        if let Ok(mut o) = outcome.lock() {
                            *o = Some(result);
                        }
                        ctx2.send_viewport_cmd(egui::ViewportCommand::Close);
                        ctx2.request_repaint();
                    });
                }
            }
            RunMode::Bench(frames) => {
                self.frame_times.push(Instant::now());
                self.model.camera.orbit(4.0, 0.0);
                if self.frame_times.len() > frames {
                    let report = format!(
                        "{}; geometry built once in {:.1} ms",
                        crate::screenshot::frame_report(
                            &self.frame_times,
                            self.model.doc.positions().len(),
                            self.has_gpu(),
                        ),
                        1e3 * self.model.geometry_seconds
                    );
                    self.finish(ctx, Ok(report));
                }
            }
        }
    }

    fn top_bar(&mut self, ui: &mut egui::Ui, cmds: &mut Vec<Command>) {
        ui.horizontal(|ui| {
            #[cfg(feature = "file-dialog")]
            if ui.button("Open…").clicked() && self.dialog.is_none() {
                self.dialog = crate::dialog::pick_file();
            }
            let label = ui.label("File");
            let edit = ui
                .add(
                    egui::TextEdit::singleline(&mut self.open_text)
                        .hint_text("path to a cloud or a .json result, or synth:wine-glass:20000")
                        .desired_width(340.0),
                )
                .labelled_by(label.id);
            let enter = edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            if (ui.button("Open").clicked() || enter) && !self.open_text.trim().is_empty() {
                cmds.push(Command::Open(Source::parse(self.open_text.trim())));
            }
            ui.separator();
            let status = &self.model.status;
            let color = if status.error {
                ui.visuals().error_fg_color
            } else {
                ui.visuals().text_color()
            };
            ui.colored_label(color, &status.text);
        });
    }

    fn side_panel(&mut self, ui: &mut egui::Ui, cmds: &mut Vec<Command>) {
        egui::ScrollArea::vertical().show(ui, |ui| {
            if let Some(source) = &self.model.doc.source {
                ui.heading(source.name());
            }
            let n = self.model.doc.positions().len();
            if n > 0 {
                ui.label(format!("{n} points"));
            }
            if let Some((s, _)) = &self.model.doc.surface {
                ui.label(format!("h = {:.4e}, spacing {:.4e}", s.h(), s.spacing()));
            }
            ui.separator();
            ui.strong("Slicing");
            params::params_ui(ui, &mut self.model.state.params);
            let progress = self.model.job.as_ref().map(|j| j.progress.as_ref());
            cmds.extend(params::job_ui(ui, progress, self.model.doc.cloud.is_some()));
            if let Some(r) = &self.model.doc.result {
                let s = &r.stats;
                ui.label(format!(
                    "{} layers, {} contours ({} open), {} points",
                    s.layers, s.contours, s.open_contours, s.contour_points
                ));
                if s.max_cusp > 0.0 {
                    ui.label(format!(
                        "max cusp {:.3e}, max chord error {:.3e}",
                        s.max_cusp, s.max_chord_error
                    ));
                }
            }
            ui.separator();
            ui.strong("View");
            params::view_ui(ui, &mut self.model.state.view);
            if ui.button("Fit view").clicked() {
                cmds.push(Command::FitView);
            }
            ui.separator();
            ui.strong("Export");
            cmds.extend(params::export_ui(
                ui,
                &mut self.export_stem,
                self.model.doc.result.is_some(),
            ));
            if self.renderer.is_none() {
                ui.separator();
                ui.small(match &self.gl_error {
                    Some(e) => format!("GPU renderer failed ({e}); CPU fallback"),
                    None => format!("no GL: CPU fallback, ≤ {} points", view3d::CPU_MAX_POINTS),
                });
            }
        });
    }

    fn poll_dialog(&mut self, cmds: &mut Vec<Command>) {
        let Some(rx) = &self.dialog else { return };
        match rx.try_recv() {
            Ok(Some(path)) => {
                self.open_text = path.display().to_string();
                cmds.push(Command::Open(Source::parse(&self.open_text)));
                self.dialog = None;
            }
            Ok(None) | Err(TryRecvError::Disconnected) => self.dialog = None,
            Err(TryRecvError::Empty) => {}
        }
    }

    /// One frame of the whole UI (public for tests that drive it with egui_kittest).
    pub fn frame_ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        if self.model.poll() {
            ctx.request_repaint();
        }
        if self.model.busy() || self.dialog.is_some() {
            ctx.request_repaint_after(Duration::from_millis(50));
        }
        let mut cmds = Vec::new();
        self.poll_dialog(&mut cmds);
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .collect()
        });
        if let Some(path) = dropped.first() {
            self.open_text = path.display().to_string();
            cmds.push(Command::Open(Source::parse(&self.open_text)));
        }
        // Arrow keys move through the layers unless a text field or slider has focus.
        if ctx.memory(|m| m.focused().is_none()) {
            let (up, down) = ctx.input(|i| {
                (
                    i.key_pressed(egui::Key::ArrowUp) || i.key_pressed(egui::Key::ArrowRight),
                    i.key_pressed(egui::Key::ArrowDown) || i.key_pressed(egui::Key::ArrowLeft),
                )
            });
            if up {
                cmds.push(Command::StepLayer(1));
            }
            if down {
                cmds.push(Command::StepLayer(-1));
            }
        }

        egui::Panel::top("top_bar").show(ui, |ui| self.top_bar(ui, &mut cmds));
        egui::Panel::left("side_panel")
            .default_size(290.0)
            .show(ui, |ui| self.side_panel(ui, &mut cmds));
        egui::Panel::bottom("plots")
            .default_size(230.0)
            .resizable(true)
            .show(ui, |ui| plots::plots_ui(ui, &self.model));
        egui::CentralPanel::default().show(ui, |ui| {
            let renderer = self.renderer.clone();
            ui.columns(2, |cols| {
                if let [left, right] = cols {
                    if view3d::view3d_ui(left, &mut self.model, renderer.as_ref()) {
                        cmds.push(Command::FitView);
                    }
                    cmds.extend(layer::layer_slider(right, &self.model));
                    if let Some(text) = layer::layer_summary(&self.model) {
                        right.label(text);
                    }
                    layer::layer_plot(right, &self.model);
                }
            });
        });
        for cmd in cmds {
            self.model.apply(cmd);
        }
        self.drive_mode(&ctx);
    }
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.frame_ui(ui);
    }

    fn on_exit(&mut self, gl: Option<&eframe::glow::Context>) {
        if let (Some(gl), Some(r)) = (gl, &self.renderer)
            && let Ok(r) = r.lock()
        {
            r.destroy(gl);
        }
    }
}
