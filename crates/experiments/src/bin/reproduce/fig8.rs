//! Fig. 8: curvature of horizontal sections of the can: (a) along three sections, (b) a
//! deviation map over the height, (c) against sampling density; the closed formula against
//! the circle fit.

use std::f64::consts::TAU;

use anyhow::Context as _;
use mls_core::synth::{RevolvedShape, Sampling};
use mls_core::{MlsSurface, Real, SurfaceOptions, Vec3};
use mlsslice_experiments::Nominal;
use plotters::prelude::*;

use crate::CMD;
use crate::page::{Page, fmt};
use crate::plot::{DARK_BLUE, DARK_RED, FONT, ORANGE, PURPLE, Series, canvas, diverging};
use crate::section::{section, section_curvature};
use crate::stats::stats;

/// One row of the density table (c), as the text below it reads it: the formula's largest
/// curvature deviation and the rms deviation of the formula and of the two circle fits,
/// for `n` points of one sampling.
struct DensityRow {
    n: usize,
    quasi_uniform: bool,
    formula_max: Real,
    formula_rms: Real,
    fit_rms: Real,
    fit5_rms: Real,
}

/// The curvature deviation at one contour point of a section of the map (b).
#[derive(Clone, Copy)]
struct MapPoint {
    /// Angle around the axis (radians).
    angle: Real,
    /// The closed formula's k − k_nominal.
    formula: Real,
    /// The circle fit's k − k_nominal.
    fit: Real,
}

/// The radius of the can's section at height `z` (its outermost crossing).
fn can_radius(nominal: &Nominal, z: Real) -> Real {
    nominal.crossings(z).into_iter().fold(0.0, Real::max)
}

pub(crate) fn run(page: &mut Page) -> anyhow::Result<()> {
    page.p("## Fig. 8: curvature of horizontal sections of the can");
    const N: usize = 5000;
    const H: Real = 0.12;
    const CHORD: Real = 1e-4;
    let can = Nominal::new(RevolvedShape::can());
    let cloud = can.shape.sample(N, Sampling::QuasiUniform);
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(H))?;
    page.p(format!(
        "Can: `RevolvedShape::can()` (radius 1, height 2, rim fillets 0.2), {N} points \
         quasi-uniform, no noise, exact normals, h = {H} (the seed's Table 3). Sections by \
         `trace_slice` with chord δs = {CHORD} (about {} points per circle). At each contour \
         point: the closed formula (`FieldSample::section_curvature`, eq. 8) and the seed's \
         §6 item 2 alternative, implemented here: a least-squares circle (Kåsa's algebraic \
         fit) through the contour points within the step length Δp = 2√(2ρδs − δs²) of the \
         point (at least one neighbour on each side; in practice the point and its two \
         neighbours: \"3 pts\"; with twice that reach, the point and two neighbours on each side: \
         \"5 pts\"), signed like the formula. Nominal: the section of the exact can is a \
         circle of radius ρ(z), curvature −1/ρ(z); ρ = 1 at z = 0.5, 1, 1.5.",
        (TAU / (2.0 * (2.0 * CHORD).sqrt())).round()
    ));
    let zs = [0.5, 1.0, 1.5];
    let mut rows = vec![
        "| z | nominal k | points | mean radius − 1 | formula: mean k | formula: max \\|Δk\\| | formula: rms Δk | circle fit (3 pts): max \\|Δk\\| | rms | circle fit (5 pts): max \\|Δk\\| | rms |".to_string(),
        "|---|---|---|---|---|---|---|---|---|---|---|".to_string(),
    ];
    let mut curves = Vec::new();
    let mut z1 = (Real::NAN, Real::NAN);
    for &z in &zs {
        let (frame, contours) = section(&surface, Vec3::Z, z, CHORD);
        let sc = section_curvature(&surface, frame, &contours, CHORD);
        let nominal = -1.0 / can_radius(&can, z);
        let (fmax, frms, _) = stats(sc.formula.iter().map(|k| k - nominal));
        let (cmax, crms, _) = stats(sc.fit.iter().map(|k| k - nominal));
        let (c5max, c5rms, _) = stats(sc.fit5.iter().map(|k| k - nominal));
        let mean = sc.formula.iter().sum::<Real>() / sc.formula.len().max(1) as Real;
        let mean_r =
            sc.points.iter().map(|p| p.x.hypot(p.y)).sum::<Real>() / sc.points.len().max(1) as Real;
        rows.push(format!(
            "| {z} | {nominal:.4} | {} | {} | {mean:.5} | {} | {} | {} | {} | {} | {} |",
            sc.formula.len(),
            fmt(mean_r - 1.0),
            fmt(fmax),
            fmt(frms),
            fmt(cmax),
            fmt(crms),
            fmt(c5max),
            fmt(c5rms)
        ));
        if z == 1.0 {
            z1 = (mean_r - 1.0, mean);
        }
        curves.push((z, nominal, sc));
    }
    page.p(rows.join("\n"));

    // (a) curvature against angle, one panel per section.
    let (fpath, rel) = page.fig("fig8a-can-section-curvature.svg");
    let footer = format!(
        "{CMD} — can, {N} quasi-uniform points, no noise, h = {H}, δs = {CHORD}; sections \
         z = 0.5, 1.0, 1.5; black dashed: nominal −1/ρ(z); red: closed formula; blue dots: \
         circle fit through the point and its neighbours within Δp."
    );
    let root = SVGBackend::new(&fpath, (900, 860)).into_drawing_area();
    let main = canvas(&root, &footer)?;
    let panels = main.split_evenly((3, 1));
    for ((z, nominal, sc), area) in curves.iter().zip(panels.iter()) {
        let all: Vec<Real> = sc
            .formula
            .iter()
            .chain(sc.fit.iter())
            .copied()
            .filter(|k| k.is_finite())
            .chain([*nominal])
            .collect();
        let (kmin, kmax) = all
            .iter()
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), k| {
                (a.min(*k), b.max(*k))
            });
        let pad = 0.1 * (kmax - kmin).max(1e-3);
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("section z = {z}: curvature k along the contour"),
                (FONT, 15),
            )
            .margin(8)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(-180.0..180.0, (kmin - pad)..(kmax + pad))?;
        chart
            .configure_mesh()
            .x_desc("angle around the axis (degrees)")
            .y_desc("k")
            .draw()?;
        let by_angle = |v: &[Real]| {
            let mut p: Vec<(Real, Real)> = sc
                .angle
                .iter()
                .zip(v)
                .filter(|(_, k)| k.is_finite())
                .map(|(a, k)| (a.to_degrees(), *k))
                .collect();
            p.sort_by(|a, b| a.0.total_cmp(&b.0));
            p
        };
        chart
            .draw_series(DashedLineSeries::new(
                [(-180.0, *nominal), (180.0, *nominal)],
                8,
                5,
                BLACK.stroke_width(2),
            ))?
            .label("nominal −1/ρ")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        chart
            .draw_series(
                by_angle(&sc.fit)
                    .into_iter()
                    .map(|p| Circle::new(p, 2, DARK_BLUE.mix(0.7).filled())),
            )?
            .label("circle fit")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, DARK_BLUE.filled()));
        chart
            .draw_series(LineSeries::new(
                by_angle(&sc.formula),
                DARK_RED.stroke_width(2),
            ))?
            .label("closed formula")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], DARK_RED));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
    }
    root.present()?;
    page.image("Fig. 8(a): section curvature along three sections", &rel);

    // (b) deviation map: angle × height, colour = k − k_nominal, formula and fit.
    let mut map: Vec<(Real, Vec<MapPoint>)> = Vec::new(); // z, the section's points
    let dz = 0.05;
    let mut z = 0.05;
    let mut map_rows = Vec::new();
    while z < 1.96 {
        let (frame, contours) = section(&surface, Vec3::Z, z, CHORD);
        let sc = section_curvature(&surface, frame, &contours, CHORD);
        let nominal = -1.0 / can_radius(&can, z);
        let v: Vec<MapPoint> = sc
            .angle
            .iter()
            .zip(sc.formula.iter().zip(&sc.fit))
            .map(|(a, (f, c))| MapPoint {
                angle: *a,
                formula: f - nominal,
                fit: c - nominal,
            })
            .collect();
        let (fmax, _, _) = stats(v.iter().map(|x| x.formula));
        let (cmax, _, _) = stats(v.iter().map(|x| x.fit));
        map_rows.push((z, nominal, fmax, cmax));
        map.push((z, v));
        z += dz;
    }
    let scale = map
        .iter()
        .flat_map(|(_, v)| v.iter().map(|x| x.formula.abs()))
        .fold(0.0, Real::max);
    let (fpath, rel) = page.fig("fig8b-can-deviation-map.svg");
    let footer = format!(
        "{CMD} — the same can and surface; {} horizontal sections z = 0.05 … 1.95 (step \
         {dz}); colour = k − k_nominal, blue negative, red positive, full colour at ±{:.3} \
         (the formula's largest |Δk|) in both panels; values beyond are clipped.",
        map.len(),
        scale
    );
    let root = SVGBackend::new(&fpath, (900, 820)).into_drawing_area();
    let main = canvas(&root, &footer)?;
    let panels = main.split_evenly((2, 1));
    for (pi, area) in panels.iter().enumerate() {
        let mut chart = ChartBuilder::on(area)
            .caption(
                if pi == 0 {
                    "deviation of the closed formula from the nominal section curvature"
                } else {
                    "deviation of the circle fit from the nominal section curvature"
                },
                (FONT, 15),
            )
            .margin(8)
            .x_label_area_size(35)
            .y_label_area_size(50)
            .build_cartesian_2d(-180.0..180.0, 0.0..2.0)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("angle around the axis (degrees)")
            .y_desc("z")
            .draw()?;
        for (z, v) in &map {
            let mut v = v.clone();
            v.sort_by(|a, b| a.angle.total_cmp(&b.angle));
            let n = v.len();
            for i in 0..n {
                let a = v[i].angle.to_degrees();
                let prev = if i == 0 {
                    v[n - 1].angle.to_degrees() - 360.0
                } else {
                    v[i - 1].angle.to_degrees()
                };
                let next = if i + 1 == n {
                    v[0].angle.to_degrees() + 360.0
                } else {
                    v[i + 1].angle.to_degrees()
                };
                let d = if pi == 0 { v[i].formula } else { v[i].fit };
                let c = if d.is_finite() {
                    diverging(d / scale)
                } else {
                    BLACK
                };
                chart.draw_series(std::iter::once(Rectangle::new(
                    [
                        (0.5 * (prev + a), z - 0.5 * dz),
                        (0.5 * (a + next), z + 0.5 * dz),
                    ],
                    c.filled(),
                )))?;
            }
        }
    }
    root.present()?;
    page.image("Fig. 8(b): curvature deviation map", &rel);
    let worst_f = map_rows
        .iter()
        .max_by(|a, b| a.2.total_cmp(&b.2))
        .copied()
        .context("no section in the map")?;
    let worst_c = map_rows
        .iter()
        .max_by(|a, b| a.3.total_cmp(&b.3))
        .copied()
        .context("no section in the map")?;
    let mid: Vec<_> = map_rows.iter().filter(|r| r.0 > 0.4 && r.0 < 1.6).collect();
    let mid_f = mid.iter().map(|r| r.2).fold(0.0, Real::max);
    let mid_c = mid.iter().map(|r| r.3).fold(0.0, Real::max);
    page.p(format!(
        "Over the {} sections of the map: the closed formula's largest |Δk| is {} (at z = \
         {:.2}, nominal k = {:.3}), the circle fit's {} (at z = {:.2}); on the straight wall \
         (0.4 < z < 1.6) {} and {}. The largest deviations are at the rims, where the \
         sections cross the fillets (meridian curvature −5) and the MLS surface, smoothed \
         over h = {H}, departs from the nominal one — the seed's observation that the \
         deviation is largest where the surface's curvature is.",
        map_rows.len(),
        fmt(worst_f.2),
        worst_f.0,
        worst_f.1,
        fmt(worst_c.3),
        worst_c.0,
        fmt(mid_f),
        fmt(mid_c)
    ));

    // (c) deviation against sampling density, half of the z = 1 section.
    let counts = [2500, 5000, 10_000, 20_000];
    let mut rows = vec![
        "| points | sampling | h | contour pts (half) | formula: max \\|Δk\\| | formula: rms | circle fit (3 pts): max \\|Δk\\| | rms | circle fit (5 pts): max \\|Δk\\| | rms |".to_string(),
        "|---|---|---|---|---|---|---|---|---|---|".to_string(),
    ];
    let mut series: Vec<Series> = Vec::new();
    let mut dens = Vec::new();
    for (sampling, sname) in [
        (Sampling::QuasiUniform, "quasi-uniform"),
        (Sampling::Random(11), "i.i.d. random"),
    ] {
        let mut f_pts = Vec::new();
        let mut c_pts = Vec::new();
        for &n in &counts {
            let cloud = can.shape.sample(n, sampling);
            let surface = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(H))?;
            let (frame, contours) = section(&surface, Vec3::Z, 1.0, CHORD);
            let sc = section_curvature(&surface, frame, &contours, CHORD);
            let half: Vec<usize> = (0..sc.angle.len())
                .filter(|&i| sc.angle[i] >= 0.0)
                .collect();
            let (fmax, frms, m) = stats(half.iter().map(|&i| sc.formula[i] + 1.0));
            let (cmax, crms, _) = stats(half.iter().map(|&i| sc.fit[i] + 1.0));
            let (c5max, c5rms, _) = stats(half.iter().map(|&i| sc.fit5[i] + 1.0));
            rows.push(format!(
                "| {n} | {sname} | {H} | {m} | {} | {} | {} | {} | {} | {} |",
                fmt(fmax),
                fmt(frms),
                fmt(cmax),
                fmt(crms),
                fmt(c5max),
                fmt(c5rms)
            ));
            dens.push(DensityRow {
                n,
                quasi_uniform: sampling == Sampling::QuasiUniform,
                formula_max: fmax,
                formula_rms: frms,
                fit_rms: crms,
                fit5_rms: c5rms,
            });
            f_pts.push((n as Real, fmax));
            c_pts.push((n as Real, cmax));
        }
        let color = if sampling == Sampling::QuasiUniform {
            DARK_RED
        } else {
            ORANGE
        };
        let color2 = if sampling == Sampling::QuasiUniform {
            DARK_BLUE
        } else {
            PURPLE
        };
        series.push(Series {
            name: format!("closed formula, {sname}"),
            color,
            dashed: false,
            points: f_pts,
        });
        series.push(Series {
            name: format!("circle fit (3 pts), {sname}"),
            color: color2,
            dashed: true,
            points: c_pts,
        });
    }
    page.p(format!(
        "**Against sampling density** (half of the z = 1 section, angles 0…180°, as the \
         seed's Fig. 8(c); h = {H} fixed, no noise, exact normals):"
    ));
    page.p(rows.join("\n"));
    let ymax = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold(1e-6, Real::max);
    let ymin = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .filter(|v| *v > 0.0)
        .fold(1.0, Real::min);
    let (fpath, rel) = page.fig("fig8c-can-deviation-vs-density.svg");
    let footer = format!(
        "{CMD} — can sampled with 2 500 … 20 000 points (quasi-uniform, and i.i.d. random \
         seed 11), no noise, exact normals, h = {H} fixed, δs = {CHORD}; half of the z = 1 \
         section; max |k − (−1)| over its contour points (log scale)."
    );
    let root = SVGBackend::new(&fpath, (900, 560)).into_drawing_area();
    let main = canvas(&root, &footer)?;
    let mut chart = ChartBuilder::on(&main)
        .caption(
            "largest curvature deviation on half of the z = 1 section vs points",
            (FONT, 16),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(
            0.0..22_000.0,
            (10f64.powf(ymin.log10().floor())..10f64.powf(ymax.log10().ceil())).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc("input points")
        .y_desc("max |Δk|")
        .draw()?;
    for Series {
        name,
        color,
        dashed,
        points: pts,
    } in &series
    {
        let style = color.stroke_width(2);
        if *dashed {
            chart
                .draw_series(DashedLineSeries::new(pts.clone(), 8, 5, style))?
                .label(name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        } else {
            chart
                .draw_series(LineSeries::new(pts.clone(), style))?
                .label(name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        chart.draw_series(pts.iter().map(|p| Circle::new(*p, 4, color.filled())))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    page.image(
        "Fig. 8(c): curvature deviation against sampling density",
        &rel,
    );
    let formula_max = |n: usize, qu: bool| {
        dens.iter()
            .find(|d| d.n == n && d.quasi_uniform == qu)
            .map(|d| d.formula_max)
            .context("a density row is missing")
    };
    let compare = |fit: Real, formula: Real| {
        let r = fit / formula;
        if r < 0.9 {
            format!("smaller ({r:.2}×)")
        } else if r > 1.1 {
            format!("larger ({r:.2}×)")
        } else {
            format!("about the same ({r:.2}×)")
        }
    };
    let sum = |f: fn(&DensityRow) -> Real| dens.iter().map(f).sum::<Real>();
    let (f_rms, c_rms, c5_rms) = (
        sum(|d| d.formula_rms),
        sum(|d| d.fit_rms),
        sum(|d| d.fit5_rms),
    );
    page.p(format!(
        "**Against the seed.** The seed's can is a B-spline surface; ours is the revolved can \
         of lines and arcs, whose sections at z = 0.5, 1, 1.5 are all the unit circle \
         (k = −1), so the three panels of (a) differ only by the ripple the discrete \
         sampling leaves on the MLS surface. At z = 1 the contour's mean radius is 1 {:+.2e} \
         ({}), which alone would \
         give k = {:.4}; the formula's mean there is {:.4}, the ripple's mean. The map \
         (b) adds sections through the fillets, where the deviation is largest, as the seed \
         observes. With h fixed, the deviation falls with density (c): on quasi-uniform \
         samples from {} (2 500 points) to {} (20 000), as h grows against the spacing and \
         the ripple smooths out; on i.i.d. random samples it is several times larger, {} to \
         {}, and falls more slowly (random clusters and gaps reach the formula's second \
         derivatives; DESIGN.md, \"curvature is noisy on irregular samples\"). **Circle \
         fit:** the seed finds it less accurate than the formula, most in high-curvature \
         regions. Here, summed over the rows of (c), its rms deviation is {} with 3 points \
         and {} with 5 points than the formula's: both fit contour points that are exact \
         roots of the same MLS surface, so they see the same surface, and the 3-point \
         circle is nearly the formula's osculating circle at this spacing (Δp ≈ {:.3}); the \
         seed's fit was through points of its own contour, whose accuracy we do not know. \
         We do not reproduce the seed's finding that the fit is worse.",
        z1.0,
        if z1.0.abs() < 1e-3 {
            "APSS's fitted spheres keep the radius; Amenta–Kil's surface lies inside its \
             samples by about h²/2r = 7e-3"
        } else {
            "the MLS surface of a convex shape lies inside its samples"
        },
        -1.0 / (1.0 + z1.0),
        z1.1,
        fmt(formula_max(2500, true)?),
        fmt(formula_max(20_000, true)?),
        fmt(formula_max(2500, false)?),
        fmt(formula_max(20_000, false)?),
        compare(c_rms, f_rms),
        compare(c5_rms, f_rms),
        2.0 * (2.0 * CHORD).sqrt()
    ));
    Ok(())
}
