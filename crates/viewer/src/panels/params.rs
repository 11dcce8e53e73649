//! The side panel: slicing parameters, progress, display options, export.

use mls_slicer::{Containment, Format, ProcessKind, SupportMode};

use crate::command::Command;
use crate::jobs::JobProgress;
use crate::state::{Axis, ColorMode, LayerMode, SliceParams, ViewOptions};

/// An optional length: an "auto" checkbox and a value. Returns whether it changed.
fn optional_length(ui: &mut egui::Ui, label: &str, value: &mut Option<f64>, auto: f64) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label(label);
        let mut is_auto = value.is_none();
        if ui.checkbox(&mut is_auto, "auto").changed() {
            *value = if is_auto { None } else { Some(auto) };
            changed = true;
        }
        if let Some(v) = value {
            let speed = (v.abs() * 0.01).max(1e-6);
            changed |= ui
                .add(
                    egui::DragValue::new(v)
                        .speed(speed)
                        .range(1e-9..=f64::MAX)
                        .max_decimals(6),
                )
                .on_hover_text(format!("{label} in input units"))
                .changed();
        }
    });
    changed
}

/// The slicing parameters. Returns whether any changed.
pub fn params_ui(ui: &mut egui::Ui, p: &mut SliceParams) -> bool {
    let mut changed = false;
    changed |= optional_length(ui, "cusp δ", &mut p.cusp, 0.01);
    changed |= optional_length(ui, "chord δs", &mut p.chord, 0.005);
    changed |= optional_length(ui, "h", &mut p.h, 0.01);
    ui.horizontal(|ui| {
        ui.label("axis");
        for a in Axis::ALL {
            changed |= ui.radio_value(&mut p.axis, a, a.name()).changed();
        }
    });
    ui.horizontal(|ui| {
        ui.label("containment");
        for (c, name) in [
            (Containment::Mid, "mid"),
            (Containment::Excess, "excess"),
            (Containment::Deficient, "deficient"),
        ] {
            changed |= ui.radio_value(&mut p.containment, c, name).changed();
        }
    });
    ui.horizontal(|ui| {
        ui.label("layers");
        changed |= ui
            .radio_value(&mut p.mode, LayerMode::Adaptive, "adaptive")
            .changed();
        changed |= ui
            .radio_value(&mut p.mode, LayerMode::Uniform, "uniform")
            .changed();
    });
    if p.mode == LayerMode::Uniform {
        changed |= optional_length(ui, "thickness", &mut p.uniform, 0.05);
    }
    ui.horizontal(|ui| {
        ui.label("process");
        for (process, name) in [
            (ProcessKind::Contours, "contours"),
            (ProcessKind::Fdm, "fdm"),
            (ProcessKind::Slm, "slm"),
        ] {
            changed |= ui
                .radio_value(&mut p.process, process, name)
                .on_hover_text(match process {
                    ProcessKind::Fdm => "perimeters, skins and infill (Marlin G-code)",
                    ProcessKind::Slm => "beam-compensated contours and hatches (CLI)",
                    _ => "the contours as sliced",
                })
                .changed();
        }
    });
    if p.process != ProcessKind::Contours {
        ui.horizontal(|ui| {
            ui.label("mm per unit");
            let mut units = p.units.unwrap_or(1.0);
            if ui
                .add(
                    egui::DragValue::new(&mut units)
                        .speed(0.1)
                        .range(1e-6..=1e6)
                        .max_decimals(4),
                )
                .on_hover_text("size of one input unit in mm: 1000 for metres, 25.4 for inches")
                .changed()
            {
                p.units = Some(units);
                changed = true;
            }
        });
    }
    if p.process == ProcessKind::Fdm {
        ui.horizontal(|ui| {
            ui.label("supports");
            for mode in [
                SupportMode::None,
                SupportMode::Buildplate,
                SupportMode::Everywhere,
            ] {
                changed |= ui
                    .radio_value(&mut p.supports, mode, mode.name())
                    .on_hover_text(match mode {
                        SupportMode::None => "overhangs print over air (bridges still print)",
                        SupportMode::Buildplate => "supports standing on the bed only",
                        _ => "supports on the bed and on the part below",
                    })
                    .changed();
            }
        });
    }
    changed
}

/// The Slice / Cancel buttons and the progress bar.
pub fn job_ui(
    ui: &mut egui::Ui,
    progress: Option<&JobProgress>,
    can_slice: bool,
) -> Option<Command> {
    let mut cmd = None;
    match progress {
        Some(p) => {
            let (done, total) = p.layers();
            let text = if total > 0 && p.fraction() > 0.0 {
                format!("{} {done}/{total}", p.phase().label())
            } else {
                p.phase().label().to_owned()
            };
            let bar = egui::ProgressBar::new(p.fraction()).text(text);
            ui.add(if p.fraction() > 0.0 {
                bar
            } else {
                bar.animate(true)
            });
            if ui.button("Cancel").clicked() {
                cmd = Some(Command::Cancel);
            }
        }
        None => {
            if ui
                .add_enabled(can_slice, egui::Button::new("Slice"))
                .on_disabled_hover_text("open a point cloud first")
                .clicked()
            {
                cmd = Some(Command::Slice);
            }
        }
    }
    cmd
}

/// Display options.
pub fn view_ui(ui: &mut egui::Ui, v: &mut ViewOptions) {
    ui.horizontal(|ui| {
        ui.label("colour");
        ui.radio_value(&mut v.color, ColorMode::Height, "height");
        ui.radio_value(&mut v.color, ColorMode::Curvature, "curvature");
    });
    ui.horizontal_wrapped(|ui| {
        ui.checkbox(&mut v.points, "points");
        ui.checkbox(&mut v.normals, "normals");
        ui.checkbox(&mut v.planes, "planes");
        ui.checkbox(&mut v.contours, "contours");
        ui.checkbox(&mut v.overhangs, "overhangs")
            .on_hover_text("FDM: what reaches past the layer below by more than the support angle");
    });
    ui.add(egui::Slider::new(&mut v.point_size, 1.0..=8.0).text("point size"));
    ui.add(egui::Slider::new(&mut v.near_band, 0.25..=5.0).text("near band (layers)"));
}

/// Export buttons, one per format, writing beside `stem` (a path without extension).
pub fn export_ui(ui: &mut egui::Ui, stem: &mut String, enabled: bool) -> Option<Command> {
    let mut cmd = None;
    ui.horizontal(|ui| {
        ui.label("to");
        ui.add(egui::TextEdit::singleline(stem).desired_width(150.0))
            .on_hover_text("path without extension; the format adds it");
    });
    ui.horizontal_wrapped(|ui| {
        for format in Format::ALL {
            let ext = extension(format);
            if ui
                .add_enabled(enabled, egui::Button::new(format!("{format}")))
                .on_hover_text(format!("write {stem}.{ext} (atomically)"))
                .clicked()
            {
                cmd = Some(Command::Export {
                    path: format!("{stem}.{ext}").into(),
                    format,
                });
            }
        }
    });
    cmd
}

/// The file extension the CLI reads each format from ([`Format::extension`]: the
/// library's one table).
#[must_use]
pub fn extension(format: Format) -> &'static str {
    format.extension()
}
