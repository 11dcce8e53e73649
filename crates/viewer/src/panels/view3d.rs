//! The 3D view: orbit (left drag), pan (right or middle drag, or shift + left drag), zoom
//! (scroll or pinch); double-click frames the part. Drawn by the GPU renderer when there is
//! a GL context, else by a CPU fallback of egui shapes (at most [`CPU_MAX_POINTS`] points).

use std::sync::{Arc, Mutex};

use egui::{Color32, Pos2, Rect, Sense, Stroke};

use crate::camera::OrbitCamera;
use crate::model::Model;

/// Most points the CPU fallback draws (an even subsample beyond that).
pub const CPU_MAX_POINTS: usize = 20_000;

/// The GPU renderer, shared with the paint callback.
pub type SharedRenderer = Arc<Mutex<crate::gl_points::PointRenderer>>;

/// Handles the camera input on `response`.
pub fn camera_input(ui: &egui::Ui, response: &egui::Response, camera: &mut OrbitCamera) -> bool {
    let mut fit = false;
    let shift = ui.input(|i| i.modifiers.shift);
    if response.dragged_by(egui::PointerButton::Primary) && !shift {
        let d = response.drag_delta();
        camera.orbit(d.x, d.y);
    }
    if response.dragged_by(egui::PointerButton::Secondary)
        || response.dragged_by(egui::PointerButton::Middle)
        || (response.dragged_by(egui::PointerButton::Primary) && shift)
    {
        let d = response.drag_delta();
        camera.pan(d.x, d.y, response.rect.height());
    }
    if response.hovered() {
        let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
        if scroll != 0.0 {
            camera.zoom((scroll * 0.004).exp());
        }
        if (zoom - 1.0).abs() > 1e-6 {
            camera.zoom(zoom);
        }
    }
    if response.double_clicked() {
        fit = true;
    }
    fit
}

/// Draws the 3D view into the remaining space. Returns whether the user asked to fit the
/// view.
pub fn view3d_ui(ui: &mut egui::Ui, model: &mut Model, renderer: Option<&SharedRenderer>) -> bool {
    let (rect, response) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
    let fit = camera_input(ui, &response, &mut model.camera);
    let vp = model
        .camera
        .view_projection(rect.width() / rect.height().max(1.0));
    let (geometry, generation) = model.geometry();
    match renderer {
        Some(renderer) => {
            let frame = crate::gl_points::Frame {
                mvp: vp.to_cols_array(),
                point_size: model.state.view.point_size * ui.ctx().pixels_per_point(),
                generation,
                geometry,
            };
            let renderer = Arc::clone(renderer);
            let callback = eframe::egui_glow::CallbackFn::new(move |info, painter| {
                if let Ok(mut r) = renderer.lock() {
                    r.paint(painter.gl(), &frame, &info.clip_rect_in_pixels());
                }
            });
            ui.painter().add(egui::PaintCallback {
                rect,
                callback: Arc::new(callback),
            });
        }
        None => {
            paint_cpu(ui, rect, &vp, &geometry, model.state.view.point_size);
        }
    }
    // An axis cross in the corner and the hint line.
    let painter = ui.painter_at(rect);
    painter.text(
        rect.left_bottom() + egui::vec2(6.0, -6.0),
        egui::Align2::LEFT_BOTTOM,
        "drag: orbit · right-drag: pan · scroll: zoom · double-click: fit",
        egui::FontId::proportional(11.0),
        Color32::from_gray(150),
    );
    fit
}

fn to_screen(rect: Rect, ndc: [f32; 3]) -> Option<Pos2> {
    (ndc[0].abs() <= 1.0 && ndc[1].abs() <= 1.0 && ndc[2].abs() <= 1.0).then(|| {
        Pos2::new(
            rect.center().x + 0.5 * ndc[0] * rect.width(),
            rect.center().y - 0.5 * ndc[1] * rect.height(),
        )
    })
}

fn color(v: &[f32; 6]) -> Color32 {
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // 0 ≤ c ≤ 1
    let c = |x: f32| (x.clamp(0.0, 1.0) * 255.0) as u8;
    Color32::from_rgb(c(v[3]), c(v[4]), c(v[5]))
}

/// The CPU fallback: a subsample of the points as small squares, the lines as segments.
fn paint_cpu(ui: &egui::Ui, rect: Rect, vp: &glam::Mat4, g: &crate::Geometry, size: f32) {
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 0.0, Color32::from_rgb(20, 20, 26));
    let step = (g.points.len() / CPU_MAX_POINTS).max(1);
    let half = 0.5 * size.max(1.0);
    for v in g.points.iter().step_by(step) {
        if let Some(p) =
            OrbitCamera::project(vp, [v[0], v[1], v[2]]).and_then(|n| to_screen(rect, n))
        {
            painter.rect_filled(
                Rect::from_center_size(p, egui::vec2(2.0 * half, 2.0 * half)),
                0.0,
                color(v),
            );
        }
    }
    let lstep = (g.lines.len() / (2 * CPU_MAX_POINTS)).max(1);
    for seg in g.lines.chunks_exact(2).step_by(lstep) {
        let a = OrbitCamera::project(vp, [seg[0][0], seg[0][1], seg[0][2]])
            .and_then(|n| to_screen(rect, n));
        let b = OrbitCamera::project(vp, [seg[1][0], seg[1][1], seg[1][2]])
            .and_then(|n| to_screen(rect, n));
        if let (Some(a), Some(b)) = (a, b) {
            painter.line_segment([a, b], Stroke::new(1.0, color(&seg[0])));
        }
    }
}
