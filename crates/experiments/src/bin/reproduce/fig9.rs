//! Fig. 9: three slices of the can in top view, and a section with varying curvature (a
//! torus cut off-centre) whose contour spacing adapts; the step length against curvature
//! with eq. 10.

use mls_core::synth::{RevolvedShape, Sampling, Torus};
use mls_core::{MlsSurface, Real, SurfaceOptions, Vec3};
use mls_slicer::{Contour, LayerFrame};
use plotters::prelude::*;

use crate::CMD;
use crate::can::noisy_can;
use crate::page::{Page, fmt};
use crate::plot::{Area, DARK_BLUE, DARK_RED, FONT, GREEN, ORANGE, bbox2, canvas, equal_ranges};
use crate::section::{section, section_curvature};
use crate::stats::min_max;

/// What one top-view panel shows: a section's contours and the input points near its
/// plane.
struct TopView<'a> {
    /// The panel's caption.
    title: &'a str,
    /// The section plane's frame.
    frame: LayerFrame,
    /// The plane's height along `frame`'s axis.
    height: Real,
    /// Input points within this distance of the plane are drawn.
    band: Real,
    /// The input points.
    input: &'a [Vec3],
    /// The section's contours.
    contours: &'a [Contour],
    /// Axis labels (horizontal, vertical).
    labels: (&'a str, &'a str),
}

/// One top-view panel: input points near the plane fading with distance, contour points.
fn top_view_panel(area: &Area<'_>, view: &TopView<'_>) -> anyhow::Result<()> {
    let TopView {
        title,
        frame,
        height,
        band,
        input,
        contours,
        labels,
    } = *view;
    let pts2: Vec<[Real; 2]> = contours
        .iter()
        .flat_map(|c| c.points.iter().map(|p| frame.to_layer(*p)))
        .collect();
    let near: Vec<(Real, [Real; 2])> = input
        .iter()
        .filter_map(|p| {
            let d = (frame.height(*p) - height).abs();
            (d <= band).then(|| (d / band, frame.to_layer(*p)))
        })
        .collect();
    let bb = bbox2(
        pts2.iter()
            .chain(near.iter().map(|x| &x.1))
            .map(|p| (p[0], p[1])),
    );
    let (w, h) = area.dim_in_pixel();
    let (xr, yr) = equal_ranges(bb.0, bb.1, w - 70, h - 80, 0.06);
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 14))
        .margin(8)
        .x_label_area_size(35)
        .y_label_area_size(50)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(labels.0)
        .y_desc(labels.1)
        .x_labels(5)
        .y_labels(5)
        .draw()?;
    // Farthest first, so the nearest are drawn on top.
    let mut near = near;
    near.sort_by(|a, b| b.0.total_cmp(&a.0));
    chart.draw_series(near.iter().map(|(t, p)| {
        let s = 3;
        let c = GREEN.mix(0.9 * (1.0 - t) + 0.05);
        Cross::new((p[0], p[1]), s, c.stroke_width(1))
    }))?;
    for c in contours {
        let mut line: Vec<(Real, Real)> = c
            .points
            .iter()
            .map(|p| {
                let q = frame.to_layer(*p);
                (q[0], q[1])
            })
            .collect();
        if c.closed
            && let Some(f) = line.first().copied()
        {
            line.push(f);
        }
        chart.draw_series(LineSeries::new(line.clone(), DARK_RED.mix(0.5)))?;
        chart.draw_series(line.iter().map(|p| Circle::new(*p, 3, DARK_RED.filled())))?;
    }
    Ok(())
}

pub(crate) fn run(page: &mut Page) -> anyhow::Result<()> {
    page.p("## Fig. 9: slices of the can in top view; adaptive contour spacing");
    const CHORD: Real = 1e-3;
    const H: Real = 0.12;
    let surface = noisy_can(5000, 0.01, true, Sampling::Random(11), H)?;
    let torus = Torus {
        big_r: 1.0,
        small_r: 0.35,
    };
    let t_surface = MlsSurface::new(
        torus.sample(20_000, Sampling::QuasiUniform),
        &SurfaceOptions::default(),
    )?;
    const TX: Real = 0.8;
    page.p(format!(
        "Can of the seed's Table 1: 5000 points, i.i.d. random (seed 11), Gaussian noise \
         σ = 0.01 along the normal, normals re-estimated from the noisy points (PCA + MST), \
         h = {H}; slices at z = 1.2, 1.5, 1.8 traced with chord δs = {CHORD}. Input points \
         within 2h of the plane are drawn as green crosses fading with their distance, \
         contour points as red dots. A revolved can's horizontal sections are circles, of \
         constant curvature, so the spacing is uniform within each slice — that is what the \
         seed's Fig. 9 shows too. To show the spacing adapt, the fourth panel is a section \
         with varying curvature: the torus (R = 1, r = 0.35, 20 000 quasi-uniform points, \
         automatic h = {:.3}) cut by the plane x = {TX}, a peanut-shaped spiric section \
         with convex lobes and a concave waist, traced with the same δs.",
        t_surface.h()
    ));
    let mut rows = vec![
        "| slice | contours | closed | points | step min | step max | \\|k\\| min | \\|k\\| max | max dist to nominal |".to_string(),
        "|---|---|---|---|---|---|---|---|---|".to_string(),
    ];
    let (fpath, rel) = page.fig("fig9-can-slices-top-view.svg");
    let footer = format!(
        "{CMD} — can: 5000 i.i.d. points, σ = 0.01, PCA normals, h = {H}, δs = {CHORD}; \
         torus R = 1, r = 0.35, 20 000 points, h = {:.3}, plane x = {TX}, δs = {CHORD}. Green: \
         input points within 2h of the plane (fading with distance); red: contour points.",
        t_surface.h()
    );
    let root = SVGBackend::new(&fpath, (1100, 1140)).into_drawing_area();
    let main = canvas(&root, &footer)?;
    let panels = main.split_evenly((2, 2));
    let can = RevolvedShape::can();
    let mut step_series: Vec<(String, Vec<(Real, Real)>)> = Vec::new();
    let mut can_k = (Real::INFINITY, Real::NEG_INFINITY);
    let mut can_step = (Real::INFINITY, Real::NEG_INFINITY);
    for (i, z) in [1.2, 1.5, 1.8].into_iter().enumerate() {
        let (frame, contours) = section(&surface, Vec3::Z, z, CHORD);
        let sc = section_curvature(&surface, frame, &contours, CHORD);
        let dmax = sc
            .points
            .iter()
            .map(|p| can.distance(*p))
            .fold(0.0, Real::max);
        let (smin, smax) = min_max(&sc.step);
        let kabs: Vec<Real> = sc.formula.iter().map(|k| k.abs()).collect();
        let (kmin, kmax) = min_max(&kabs);
        can_k = (can_k.0.min(kmin), can_k.1.max(kmax));
        can_step = (can_step.0.min(smin), can_step.1.max(smax));
        rows.push(format!(
            "| can z = {z} | {} | {} | {} | {:.4} | {:.4} | {:.3} | {:.3} | {} |",
            contours.len(),
            contours.iter().filter(|c| c.closed).count(),
            sc.points.len(),
            smin,
            smax,
            kmin,
            kmax,
            fmt(dmax)
        ));
        step_series.push((
            format!("can z = {z}"),
            kabs.iter()
                .zip(&sc.step)
                .map(|(k, s)| (*k, *s))
                .filter(|p| p.1.is_finite())
                .collect(),
        ));
        top_view_panel(
            &panels[i],
            &TopView {
                title: &format!("can, z = {z}: {} contour points", sc.points.len()),
                frame,
                height: z,
                band: 2.0 * H,
                input: surface.positions(),
                contours: &contours,
                labels: ("x", "y"),
            },
        )?;
    }
    let (frame, contours) = section(&t_surface, Vec3::X, TX, CHORD);
    let sc = section_curvature(&t_surface, frame, &contours, CHORD);
    let torus_dist = |p: Vec3| {
        let rho = p.x.hypot(p.y);
        ((rho - torus.big_r).hypot(p.z) - torus.small_r).abs()
    };
    let dmax = sc
        .points
        .iter()
        .map(|p| torus_dist(*p))
        .fold(0.0, Real::max);
    let (smin, smax) = min_max(&sc.step);
    let kabs: Vec<Real> = sc.formula.iter().map(|k| k.abs()).collect();
    let (kmin, kmax) = min_max(&kabs);
    rows.push(format!(
        "| torus x = {TX} | {} | {} | {} | {:.4} | {:.4} | {:.3} | {:.3} | {} |",
        contours.len(),
        contours.iter().filter(|c| c.closed).count(),
        sc.points.len(),
        smin,
        smax,
        kmin,
        kmax,
        fmt(dmax)
    ));
    step_series.push((
        format!("torus x = {TX}"),
        kabs.iter()
            .zip(&sc.step)
            .map(|(k, s)| (*k, *s))
            .filter(|p| p.1.is_finite())
            .collect(),
    ));
    top_view_panel(
        &panels[3],
        &TopView {
            title: &format!(
                "torus cut by x = {TX}: {} contour points, spacing adapts",
                sc.points.len()
            ),
            frame,
            height: TX,
            band: 2.0 * t_surface.h(),
            input: t_surface.positions(),
            contours: &contours,
            labels: ("y", "z"),
        },
    )?;
    root.present()?;
    page.image("Fig. 9: top views of can slices and a torus section", &rel);
    page.p(rows.join("\n"));

    // Step length against curvature with eq. 10.
    let (fpath, rel2) = page.fig("fig9b-step-vs-curvature.svg");
    let footer = format!(
        "{CMD} — the contours of Fig. 9: the distance from each contour point to the next \
         against |k| (closed formula) at the point; black: eq. 10, Δp = 2√(2ρδs − δs²) with \
         ρ = 1/|k|, δs = {CHORD}."
    );
    let root = SVGBackend::new(&fpath, (900, 560)).into_drawing_area();
    let main = canvas(&root, &footer)?;
    let kmax_all = step_series
        .iter()
        .flat_map(|s| s.1.iter().map(|p| p.0))
        .fold(0.0, Real::max);
    let smax_all = step_series
        .iter()
        .flat_map(|s| s.1.iter().map(|p| p.1))
        .fold(0.0, Real::max);
    let mut chart = ChartBuilder::on(&main)
        .caption("contour step length against section curvature", (FONT, 16))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.1 * kmax_all, 0.0..1.15 * smax_all)?;
    chart
        .configure_mesh()
        .x_desc("|k| at the point")
        .y_desc("step to the next point")
        .draw()?;
    let eq10: Vec<(Real, Real)> = (1..=200)
        .map(|i| {
            let k = 1.1 * kmax_all * Real::from(i) / 200.0;
            let r = (1.0 / k).max(CHORD);
            (k, 2.0 * (2.0 * r * CHORD - CHORD * CHORD).sqrt())
        })
        .filter(|p| p.1 <= 1.15 * smax_all)
        .collect();
    chart
        .draw_series(LineSeries::new(eq10, BLACK.stroke_width(2)))?
        .label("eq. 10")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    let colors = [DARK_BLUE, GREEN, ORANGE, DARK_RED];
    for ((name, pts), color) in step_series.iter().zip(colors) {
        chart
            .draw_series(
                pts.iter()
                    .map(|p| Circle::new(*p, 3, color.mix(0.7).filled())),
            )?
            .label(name.clone())
            .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    page.image("Fig. 9(b): step length against curvature", &rel2);
    page.p(format!(
        "**Reading it.** The can's nominal sections are circles of k = −1, so the spacing \
         would be uniform; on this noisy, random, 5000-point can the closed formula's |k| \
         along a slice ranges from {:.2} to {:.2} (the noise and the random sampling ripple \
         the MLS surface; Fig. 8(c)'s random rows), and the step follows it, from {:.3} to \
         {:.3}: visibly uneven in the top views. On the torus section the step shrinks where \
         |k| is large (the lobes' ends) and grows where the curve is flat (near the \
         inflections of the waist), following eq. 10. Steps on the curve are the marcher's \
         predicted Δp; steps below it were shortened (halved after a failed chord check, \
         the last step closing a loop, or a step whose end point has a larger |k| than its \
         start); steps at the top left are capped at the largest step, 2h.",
        can_k.0, can_k.1, can_step.0, can_step.1
    ));
    Ok(())
}
