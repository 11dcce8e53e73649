//! Table 2 and Fig. 11: the noisy, sparse can sliced at z = 1.2, its largest error against
//! the noise σ, and the six slices unrolled.

use anyhow::Context as _;
use mls_core::synth::{RevolvedShape, Sampling};
use mls_core::{Real, Vec3};
use plotters::prelude::*;

use crate::CMD;
use crate::can::noisy_can;
use crate::page::{Page, fmt};
use crate::plot::{DARK_BLUE, DARK_RED, FONT, GREEN, ORANGE, PURPLE, Series, canvas};
use crate::section::{all_points, section};
use crate::stats::stats;

pub(crate) fn run(page: &mut Page) -> anyhow::Result<()> {
    page.p("## Table 2 / Fig. 11: the noisy, sparse can sliced at z = 1.2");
    const Z: Real = 1.2;
    const H: Real = 0.12;
    const CHORD: Real = 1e-3;
    let sigmas = [0.01, 0.02, 0.03];
    let counts = [2500, 5000];
    let configs = [
        (Sampling::Random(11), true, "i.i.d. random, PCA normals"),
        (
            Sampling::QuasiUniform,
            false,
            "quasi-uniform, exact normals",
        ),
    ];
    page.p(format!(
        "The can sampled with 2500 and 5000 points, Gaussian noise of σ along the exact \
         normal (`add_normal_noise`, seed 7), h = {H} (the seed's), one plane z = {Z} traced \
         with δs = {CHORD}. Main case (as the seed's data: scattered points, no normals): \
         i.i.d. random sampling (seed 11) and normals re-estimated from the noisy points; \
         second case: quasi-uniform sampling with the exact normals. Error: \
         `RevolvedShape::distance` of each contour point to the nominal can."
    ));
    let can = RevolvedShape::can();
    let mut rows = vec![
        "| points | sampling, normals | σ | contour pts | closed | max error | at angle | rms error | max < σ | max/σ |".to_string(),
        "|---|---|---|---|---|---|---|---|---|---|".to_string(),
    ];
    let mut series: Vec<Series> = Vec::new();
    let mut panels_data = Vec::new();
    let mut verdicts: Vec<(usize, Real, Real)> = Vec::new();
    let mut holds = (0, 0);
    for (ci, (sampling, pca, cname)) in configs.iter().enumerate() {
        for (ni, &n) in counts.iter().enumerate() {
            let mut pts = Vec::new();
            for &sigma in &sigmas {
                let surface = noisy_can(n, sigma, *pca, *sampling, H)?;
                let (frame, contours) = section(&surface, Vec3::Z, Z, CHORD);
                let cp = all_points(&contours);
                let d: Vec<Real> = cp.iter().map(|p| can.distance(*p)).collect();
                let (max, rms, _) = stats(d.iter().copied());
                let worst = cp
                    .iter()
                    .zip(&d)
                    .max_by(|a, b| a.1.total_cmp(b.1))
                    .map_or(Real::NAN, |(p, _)| p.y.atan2(p.x).to_degrees());
                let ok = !cp.is_empty() && max < sigma;
                holds.0 += usize::from(ok);
                holds.1 += 1;
                rows.push(format!(
                    "| {n} | {cname} | {sigma} | {} | {} of {} | {} | {worst:.0}° | {} | {} | {:.2} |",
                    cp.len(),
                    contours.iter().filter(|c| c.closed).count(),
                    contours.len(),
                    fmt(max),
                    fmt(rms),
                    if ok { "yes" } else { "**no**" },
                    max / sigma
                ));
                pts.push((sigma, max));
                verdicts.push((ci, sigma, max));
                if ci == 0 {
                    let near: Vec<Vec3> = surface
                        .positions()
                        .iter()
                        .filter(|p| (p.z - Z).abs() <= 0.5 * H)
                        .copied()
                        .collect();
                    panels_data.push((n, sigma, frame, near, cp, max));
                }
            }
            let colors = [[DARK_RED, DARK_BLUE], [ORANGE, PURPLE]];
            series.push(Series {
                name: format!("{n} pts, {cname}"),
                color: colors[ci][ni],
                dashed: ci == 1,
                points: pts,
            });
        }
    }
    page.p(rows.join("\n"));
    page.p(format!(
        "**max error < σ in {} of {} rows.**",
        holds.0, holds.1
    ));

    // Fig. 11: max error against σ.
    let (fpath, rel) = page.fig("fig11-can-max-error-vs-noise.svg");
    let footer = format!(
        "{CMD} — can, 2500 / 5000 points, noise σ along the normal (seed 7), h = {H}, plane \
         z = {Z}, δs = {CHORD}; max distance of the contour points to the nominal can; black \
         dashed: y = σ (the seed's claim: every point below it)."
    );
    let root = SVGBackend::new(&fpath, (900, 600)).into_drawing_area();
    let main = canvas(&root, &footer)?;
    let ymax = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold(0.035, Real::max);
    let mut chart = ChartBuilder::on(&main)
        .caption(
            "Fig. 11: max error of the z = 1.2 slice against noise",
            (FONT, 16),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..0.035, 0.0..1.1 * ymax)?;
    chart
        .configure_mesh()
        .x_desc("noise σ")
        .y_desc("max error")
        .draw()?;
    chart
        .draw_series(DashedLineSeries::new(
            [(0.0, 0.0), (0.035, 0.035)],
            8,
            5,
            BLACK.stroke_width(2),
        ))?
        .label("y = σ")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    for Series {
        name,
        color,
        dashed,
        points: pts,
    } in &series
    {
        let style = color.stroke_width(if *dashed { 1 } else { 2 });
        chart
            .draw_series(LineSeries::new(pts.clone(), style))?
            .label(name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        chart.draw_series(pts.iter().map(|p| {
            if *dashed {
                Circle::new(*p, 4, color.stroke_width(1))
            } else {
                Circle::new(*p, 4, color.filled())
            }
        }))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    page.image("Fig. 11: max error against noise", &rel);

    // Table 2: the six slices, unrolled: radial deviation against angle.
    let (fpath, rel) = page.fig("table2-can-slices-unrolled.svg");
    let footer = format!(
        "{CMD} — the six slices of the main case (i.i.d. random points, PCA normals, h = \
         {H}, z = {Z}), unrolled: ρ − 1 against the angle around the axis. Green crosses: \
         input points within h/2 of the plane; red: the contour. The nominal wall is ρ − 1 = 0."
    );
    let root = SVGBackend::new(&fpath, (1400, 760)).into_drawing_area();
    let main = canvas(&root, &footer)?;
    let panels = main.split_evenly((2, 3));
    let lim = 0.1;
    for ((n, sigma, _frame, near, cp, max), area) in panels_data.iter().zip(panels.iter()) {
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("{n} points, σ = {sigma}: max error {max:.4}"),
                (FONT, 14),
            )
            .margin(8)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(-180.0..180.0, -lim..lim)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("angle (degrees)")
            .y_desc("ρ − 1")
            .draw()?;
        chart.draw_series(near.iter().map(|p| {
            Cross::new(
                (p.y.atan2(p.x).to_degrees(), p.x.hypot(p.y) - 1.0),
                3,
                GREEN.mix(0.6).stroke_width(1),
            )
        }))?;
        let mut line: Vec<(Real, Real)> = cp
            .iter()
            .map(|p| (p.y.atan2(p.x).to_degrees(), p.x.hypot(p.y) - 1.0))
            .collect();
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart.draw_series(LineSeries::new(line.clone(), DARK_RED.stroke_width(2)))?;
        chart.draw_series(line.iter().map(|p| Circle::new(*p, 2, DARK_RED.filled())))?;
        chart.draw_series(LineSeries::new([(-180.0, 0.0), (180.0, 0.0)], BLACK))?;
    }
    root.present()?;
    page.image("Table 2: the six slices, unrolled", &rel);
    let main_rows: Vec<&(usize, Real, Real)> = verdicts.iter().filter(|v| v.0 == 0).collect();
    let main_ok = main_rows.iter().filter(|v| v.2 < v.1).count();
    let worst = main_rows
        .iter()
        .max_by(|a, b| (a.2 / a.1).total_cmp(&(b.2 / b.1)))
        .context("no row of the main case")?;
    let qu_ok = verdicts.iter().filter(|v| v.0 == 1 && v.2 < v.1).count();
    let (lo, hi) = verdicts
        .iter()
        .map(|v| v.2 / v.1)
        .fold((Real::INFINITY, 0.0), |(a, b): (Real, Real), r| {
            (a.min(r), b.max(r))
        });
    page.p(format!(
        "**Against the seed.** The seed reports the max error below σ for all six data sets \
         (Fig. 11). Ours: {main_ok} of 6 in the main case (random points, estimated normals; \
         worst max/σ = {:.2} at σ = {}), {qu_ok} of 6 with quasi-uniform points and exact \
         normals. The max error grows about linearly with σ, at {lo:.2}–{hi:.2} σ: the MLS \
         removes part of the noise, not all, and the sparser and more irregular the cloud, \
         the less. The surface is APSS (the default): its fitted spheres keep the can's \
         radius, where Amenta–Kil's surface at this h lies inside it by about h²/2r = 0.007, \
         which alone is 0.7 σ at σ = 0.01 (its rows: 1.04 σ at worst, \
         docs/choices.md (a) for every choice). One plane and one noise draw per row: a \
         different seed moves the max by tens of per cent. A wider study (both samplings, \
         both normal sources, automatic h): [accuracy.md](accuracy.md) (a).",
        worst.2 / worst.1,
        worst.1
    ));
    Ok(())
}
