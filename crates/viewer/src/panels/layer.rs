//! The layer view: one layer's contours and their points in the slice plane, with the
//! input points near the plane fading with distance; open contours dashed, holes red;
//! with a process, the layer's toolpaths (walls, skins, infill, or contours and hatches).

use egui::Color32;
use egui_plot::{Legend, Line, LineStyle, Plot, PlotPoints, Points};
use mls_core::Real;
use mls_slicer::{LayerFrame, PathRole};

use crate::command::Command;
use crate::model::Model;

/// Colour of outer loops.
pub const OUTER: Color32 = Color32::from_rgb(80, 170, 255);
/// Colour of holes.
pub const HOLE: Color32 = Color32::from_rgb(240, 90, 80);
/// Colour of open contours.
pub const OPEN: Color32 = Color32::from_rgb(250, 190, 60);

/// The colour of a toolpath role in the layer view.
#[must_use]
pub fn toolpath_colour(role: PathRole) -> Color32 {
    match role {
        PathRole::WallOuter => Color32::from_rgb(230, 70, 70),
        PathRole::WallInner => Color32::from_rgb(250, 150, 60),
        PathRole::Skin => Color32::from_rgb(170, 120, 230),
        PathRole::Fill => Color32::from_rgb(90, 200, 110),
        PathRole::OpenLine => Color32::from_rgb(200, 160, 110),
        PathRole::Contour => Color32::from_rgb(80, 170, 255),
        PathRole::Hatch => Color32::from_rgb(60, 210, 220),
        PathRole::Skirt => Color32::from_rgb(150, 150, 150),
        PathRole::Support => Color32::from_rgb(190, 190, 60),
        PathRole::SupportInterface => Color32::from_rgb(230, 120, 190),
        PathRole::Bridge => Color32::from_rgb(60, 90, 230),
    }
}

/// The legend name of a toolpath role.
#[must_use]
pub fn toolpath_name(role: PathRole) -> &'static str {
    match role {
        PathRole::WallOuter => "outer wall",
        PathRole::WallInner => "inner wall",
        PathRole::Skin => "skin",
        PathRole::Fill => "infill",
        PathRole::OpenLine => "open line",
        PathRole::Contour => "beam contour",
        PathRole::Hatch => "hatch",
        PathRole::Skirt => "skirt",
        PathRole::Support => "support",
        PathRole::SupportInterface => "support interface",
        PathRole::Bridge => "bridge",
    }
}

/// The layer slider. Returns a command when it moved.
pub fn layer_slider(ui: &mut egui::Ui, model: &Model) -> Option<Command> {
    let n = model.doc.result.as_ref().map_or(0, |r| r.layers.len());
    if n == 0 {
        ui.label("no layers yet");
        return None;
    }
    let mut i = model.state.layer.min(n - 1);
    let response = ui.add(
        egui::Slider::new(&mut i, 0..=n - 1)
            .text("Layer")
            .clamping(egui::SliderClamping::Always),
    );
    response.changed().then_some(Command::SelectLayer(i))
}

/// A text line about the selected layer.
#[must_use]
pub fn layer_summary(model: &Model) -> Option<String> {
    let layer = model.layer()?;
    let open = layer.contours.iter().filter(|c| !c.closed).count();
    let holes = layer.contours.iter().filter(|c| c.closed && c.hole).count();
    let points: usize = layer.contours.iter().map(|c| c.points.len()).sum();
    let paths = model
        .layer_toolpaths()
        .map(|t| format!(", {} toolpaths", t.paths.len()))
        .unwrap_or_default();
    Some(format!(
        "layer {} at {:.4}: d = {:.4}, {} contours ({holes} holes, {open} open), {points} points{paths}",
        layer.index,
        layer.slice_height,
        layer.thickness,
        layer.contours.len()
    ))
}

/// The 2D plot of the selected layer.
pub fn layer_plot(ui: &mut egui::Ui, model: &Model) {
    let Some(layer) = model.layer() else {
        return;
    };
    let frame = LayerFrame::from_axis(model.axis());
    let band = Real::from(model.state.view.near_band) * layer.thickness.max(1e-12);
    // Input points near the plane, in 4 bins of distance, more transparent further away.
    let mut bins: [Vec<[f64; 2]>; 4] = Default::default();
    for p in model.doc.positions() {
        let d = (frame.height(*p) - layer.slice_height).abs();
        if d <= band {
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // 0 ≤ d/band ≤ 1
            let b = ((d / band * 4.0) as usize).min(3);
            bins[b].push(frame.to_layer(*p));
        }
    }
    Plot::new("layer_plot")
        .data_aspect(1.0)
        .legend(Legend::default())
        .x_axis_label("u")
        .y_axis_label("v")
        .show(ui, |plot| {
            for (b, pts) in bins.into_iter().enumerate() {
                if pts.is_empty() {
                    continue;
                }
                #[allow(clippy::cast_possible_truncation)] // b < 4
                let alpha = 200 - 45 * b as u8;
                plot.points(
                    Points::new("input points near the plane", PlotPoints::from(pts))
                        .radius(1.5)
                        .color(Color32::from_rgba_unmultiplied(170, 170, 170, alpha)),
                );
            }
            // The toolpaths of a process, back in input units (they are in mm).
            if let (Some(paths), Some(all)) = (model.layer_toolpaths(), &model.doc.toolpaths) {
                let per_mm = 1.0 / all.units_mm;
                for path in &paths.paths {
                    let pts: Vec<[f64; 2]> = path
                        .travelled()
                        .iter()
                        .map(|p| [p[0] * per_mm, p[1] * per_mm])
                        .collect();
                    plot.line(
                        Line::new(toolpath_name(path.role), PlotPoints::from(pts))
                            .color(toolpath_colour(path.role))
                            .width(1.0),
                    );
                }
            }
            for contour in &layer.contours {
                let mut pts: Vec<[f64; 2]> =
                    contour.points.iter().map(|p| frame.to_layer(*p)).collect();
                let marks = pts.clone();
                let (name, color) = if !contour.closed {
                    ("open contour", OPEN)
                } else if contour.hole {
                    ("hole", HOLE)
                } else {
                    ("outer loop", OUTER)
                };
                if contour.closed
                    && let Some(first) = pts.first().copied()
                {
                    pts.push(first);
                }
                let mut line = Line::new(name, PlotPoints::from(pts))
                    .color(color)
                    .width(1.5);
                if !contour.closed {
                    line = line.style(LineStyle::dashed_loose());
                }
                plot.line(line);
                plot.points(
                    Points::new(name, PlotPoints::from(marks))
                        .radius(2.0)
                        .color(color),
                );
                if !contour.closed {
                    let ends: Vec<[f64; 2]> = [contour.points.first(), contour.points.last()]
                        .into_iter()
                        .flatten()
                        .map(|p| frame.to_layer(*p))
                        .collect();
                    plot.points(
                        Points::new("open end", PlotPoints::from(ends))
                            .radius(5.0)
                            .shape(egui_plot::MarkerShape::Cross)
                            .color(OPEN),
                    );
                }
            }
        });
}
