//! Fig. 12: the wine glass sliced adaptively: the front view with the layer boundaries,
//! and per layer its thickness and the angle θ and curvature k of the sample that limits
//! it, from the MLS surface and from the exact profile.

use mls_core::synth::RevolvedShape;
use mls_core::{Real, Vec3};
use mls_slicer::SliceSettings;
use plotters::prelude::*;

use crate::CMD;
use crate::page::{Page, fmt};
use crate::plot::{DARK_BLUE, DARK_RED, FONT, canvas};
use crate::stats::min_max;
use crate::table3::{Case, CaseRun, front_view};

/// Fig. 12 from the wine glass's run of Table 3.
pub(crate) fn run(page: &mut Page, run: &CaseRun, case: &Case) -> anyhow::Result<()> {
    let shape = RevolvedShape::wine_glass();
    page.p(format!(
        "Wine glass: `RevolvedShape::wine_glass()` (1.5 × 1.5 × 2.0, walls 0.05, stem radius \
         0.06), {}, automatic h = {:.4}, cusp δ = {} (the seed's), excess containment, \
         δs = δ/2, layer limits [δ/4, min(25δ, H/8)]: **{} layers** (the seed: 87), achieved \
         cusp {} (measured on the MLS surface), {} of {} contours open, {:.1} s. For each layer: \
         its thickness d, and the angle θ between the surface normal and the horizontal \
         plane and the vertical curvature k of the sample that limits it (the one with the \
         smallest admissible thickness, `LayerDiagnostics::limiting_sample`), from the MLS \
         surface and from the exact profile at the nearest profile point.",
        case.describe,
        run.surface.h(),
        case.cusp,
        run.result.layers.len(),
        fmt(super::table3::measured_cusp(run)),
        run.result.stats.open_contours,
        run.result.stats.contours,
        run.seconds
    ));
    struct Row {
        z: Real,
        d: Real,
        theta: Real,
        k: Real,
        theta_exact: Real,
        k_exact: Real,
    }
    let rows: Vec<Row> = run
        .plan
        .layers
        .iter()
        .zip(&run.plan.diagnostics)
        .map(|(l, diag)| {
            let (theta, k, te, ke) = match diag.limiting_sample {
                Some(i) => {
                    let (p, s) = run.samples[i];
                    let n = s.normal.normalize();
                    let f = shape.frame(shape.closest(p).0);
                    (
                        n.z.clamp(-1.0, 1.0).asin().to_degrees(),
                        s.vertical_curvature,
                        f.normal_elevation.to_degrees(),
                        f.meridian_curvature,
                    )
                }
                None => (Real::NAN, Real::NAN, Real::NAN, Real::NAN),
            };
            Row {
                z: 0.5 * (l.bottom + l.top),
                d: l.thickness(),
                theta,
                k,
                theta_exact: te,
                k_exact: ke,
            }
        })
        .collect();
    let (dmin, dmax) = min_max(&rows.iter().map(|r| r.d).collect::<Vec<_>>());
    let limits = SliceSettings::default()
        .with_cusp(case.cusp)
        .resolve_for(run.height, 1.0)?
        .plan;
    let (lmin, lmax) = (limits.layer_min, limits.layer_max);
    page.p(format!(
        "Layer thickness from {} to {} (limits {} … {}).",
        fmt(dmin),
        fmt(dmax),
        fmt(lmin),
        fmt(lmax)
    ));
    let (fpath, rel) = page.fig("fig12-wine-glass-adaptive.svg");
    let footer = format!(
        "{CMD} — wine glass, {}, h = {:.4}, δ = {}, excess, δs = δ/2: {} layers. Left: \
         points within a thin slab through the axis (front view) and the layer boundaries. \
         Right: per layer (at mid-height) d, and θ and k of the sample limiting the layer: \
         dots from the MLS surface, circles from the exact profile.",
        case.describe,
        run.surface.h(),
        case.cusp,
        run.result.layers.len()
    );
    let root = SVGBackend::new(&fpath, (1400, 980)).into_drawing_area();
    let main = canvas(&root, &footer)?;
    let (left, right) = main.split_horizontally(560);
    front_view(
        &left,
        &format!("front view, {} layers", run.result.layers.len()),
        run,
        Vec3::Z,
    )?;
    let panels = right.split_evenly((3, 1));
    let zr = (0.0, 2.05);
    type Get = fn(&Row) -> Real;
    let specs: [(&str, &str, Get, Option<Get>); 3] = [
        ("layer thickness d", "d", |r| r.d, None),
        (
            "θ: normal against the horizontal plane (degrees)",
            "θ (°)",
            |r| r.theta,
            Some(|r| r.theta_exact),
        ),
        (
            "k: vertical curvature (negative convex; clipped at ±60)",
            "k",
            |r| r.k,
            Some(|r| r.k_exact),
        ),
    ];
    for ((title, ylab, get, exact), area) in specs.iter().zip(panels.iter()) {
        let mut vals: Vec<Real> = rows.iter().map(get).filter(|v| v.is_finite()).collect();
        if let Some(e) = exact {
            vals.extend(rows.iter().map(e).filter(|v| v.is_finite()));
        }
        let (mut lo, mut hi) = min_max(&vals);
        if *ylab == "k" {
            // Clip the fillets' extreme values so the rest is readable.
            lo = lo.max(-60.0);
            hi = hi.min(60.0);
        }
        let pad = 0.08 * (hi - lo).max(1e-6);
        let mut chart = ChartBuilder::on(area)
            .caption(*title, (FONT, 14))
            .margin(6)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(zr.0..zr.1, (lo - pad)..(hi + pad))?;
        chart.configure_mesh().x_desc("z").y_desc(*ylab).draw()?;
        if *ylab == "d" {
            let mut step = Vec::new();
            for l in &run.plan.layers {
                step.push((l.bottom, l.thickness()));
                step.push((l.top, l.thickness()));
            }
            chart.draw_series(LineSeries::new(step, DARK_RED.stroke_width(2)))?;
        } else {
            if let Some(e) = exact {
                chart
                    .draw_series(
                        rows.iter().filter(|r| e(r).is_finite()).map(|r| {
                            Circle::new((r.z, e(r).clamp(lo, hi)), 4, BLACK.stroke_width(1))
                        }),
                    )?
                    .label("exact profile")
                    .legend(|(x, y)| Circle::new((x + 10, y), 4, BLACK.stroke_width(1)));
            }
            chart
                .draw_series(
                    rows.iter()
                        .filter(|r| get(r).is_finite())
                        .map(|r| Circle::new((r.z, get(r).clamp(lo, hi)), 3, DARK_BLUE.filled())),
                )?
                .label("MLS sample")
                .legend(|(x, y)| Circle::new((x + 10, y), 3, DARK_BLUE.filled()));
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::LowerMiddle)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()?;
        }
    }
    root.present()?;
    page.image("Fig. 12: the wine glass sliced adaptively", &rel);
    page.p(
        "**Reading it.** As in the seed's Fig. 12(b), the layers are thin where |θ| is large \
         (near-horizontal surface: the foot's top, the bowl's bottom, the rim) or |k| is large \
         (the fillets of the foot, stem and bowl), and thick on the steep, nearly straight \
         walls of the bowl and stem. The seed plots θ and k of its profile at each height; a \
         height of the glass crosses several profile points (outer wall, inner wall, stem), \
         so we plot those of the point that set each layer's thickness.",
    );
    Ok(())
}
