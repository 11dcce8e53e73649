//! Plots against height, as the seed's Fig. 12(b): layer thickness d, normal angle θ and
//! vertical curvature k, and the uniform layer count beside the adaptive one.

use egui::Color32;
use egui_plot::{Line, Plot, PlotPoints, Points};

use crate::model::Model;

/// The three plots side by side, with the layer counts above.
pub fn plots_ui(ui: &mut egui::Ui, model: &Model) {
    let Some(result) = &model.doc.result else {
        ui.label("slice to see d, θ and k against height");
        return;
    };
    let adaptive = result.layers.len();
    let counts = match model.doc.analysis.as_ref().and_then(|a| a.uniform) {
        Some(u) => format!(
            "{adaptive} adaptive layers; uniform layers meet the same measured cusp bound from {} ({:.2}×, measured {:.3e})",
            u.layers,
            {
                #[allow(clippy::cast_precision_loss)]
                let r = u.layers as f64 / adaptive.max(1) as f64;
                r
            },
            u.measured_cusp
        ),
        _ => format!("{adaptive} layers"),
    };
    ui.label(counts);
    let selected = model.layer().map(|l| l.slice_height);
    // Height on the vertical axis, as in the seed's figure.
    let d: Vec<[f64; 2]> = result
        .layers
        .iter()
        .flat_map(|l| [[l.thickness, l.bottom], [l.thickness, l.top]])
        .collect();
    let rows = model
        .doc
        .analysis
        .as_ref()
        .map(|a| a.rows.as_slice())
        .unwrap_or(&[]);
    let theta: Vec<[f64; 2]> = rows
        .iter()
        .filter(|r| r.theta.is_finite())
        .map(|r| [r.theta, r.z])
        .collect();
    let k: Vec<[f64; 2]> = rows
        .iter()
        .filter(|r| r.k.is_finite())
        .map(|r| [r.k, r.z])
        .collect();
    let width = (ui.available_width() / 3.0 - 8.0).max(80.0);
    let height = ui.available_height().max(80.0);
    let link = ui.scope_id().with("height_axis");
    ui.horizontal(|ui| {
        for (id, label, series, is_line) in [
            ("plot_d", "layer thickness d", d, true),
            ("plot_theta", "normal angle θ (°)", theta, false),
            ("plot_k", "vertical curvature k", k, false),
        ] {
            ui.vertical(|ui| {
                Plot::new(id)
                    .width(width)
                    .height(height)
                    .x_axis_label(label)
                    .y_axis_label("height")
                    .link_axis(link, [false, true])
                    .show(ui, |plot| {
                        if is_line {
                            plot.line(
                                Line::new(label, PlotPoints::from(series))
                                    .color(Color32::from_rgb(80, 170, 255)),
                            );
                        } else {
                            plot.points(
                                Points::new(label, PlotPoints::from(series))
                                    .radius(2.0)
                                    .color(Color32::from_rgb(250, 190, 60)),
                            );
                        }
                        if let Some(h) = selected {
                            plot.hline(
                                egui_plot::HLine::new("selected layer", h)
                                    .color(Color32::from_gray(160)),
                            );
                        }
                    });
            });
        }
    });
}
