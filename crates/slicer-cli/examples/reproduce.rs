//! Reproduces the experiments of the seed paper (Yang & Qian, *Adaptive slicing of moving
//! least squares surfaces*, §6) with this implementation, with plots.
//!
//! Run: `cargo run --release -p slicer-cli --example reproduce`
//!
//! Writes `docs/RESULTS.md` and its pictures under `docs/results/` (SVG drawn with
//! plotters), from scratch; the page is also printed on stdout. `-- fig8 fig11` runs only
//! the named parts (fig2, fig8, fig9, fig11, fig12, table3) and writes only their pictures
//! and a page of those parts (for development; the committed page is the full run).
#![allow(
    clippy::unwrap_used,
    clippy::print_stdout,
    clippy::print_stderr,
    clippy::too_many_lines,
    clippy::too_many_arguments,
    clippy::type_complexity,
    clippy::needless_range_loop
)]

#[allow(dead_code)]
#[path = "../tests/accuracy/measure.rs"]
mod measure;

use std::f64::consts::TAU;
use std::path::{Path, PathBuf};
use std::time::Instant;

use measure::{Mesh, Nominal, cli_layer_limits, quantile};
use mls_core::synth::{self, RevolvedShape, Sampling, Torus};
use mls_core::{MlsSurface, PointCloud, Real, SurfaceOptions, Vec3};
use plotters::coord::Shift;
use plotters::prelude::*;
use slicer_cli::{
    Containment, Contour, ContourOptions, LayerFrame, LayerPlan, PlanOptions, Silent, SliceOptions,
    SliceResult, SurfaceSample, plan_layers, projection_contours, seeds_near, slice,
    surface_samples, trace_slice,
};

const CMD: &str = "cargo run --release -p slicer-cli --example reproduce";

// ---------------------------------------------------------------------------------------
// The page.

struct Page {
    md: String,
    dir: PathBuf,
}

impl Page {
    /// Appends a paragraph (and prints it).
    fn p(&mut self, s: impl AsRef<str>) {
        let s = s.as_ref();
        println!("{s}\n");
        self.md.push_str(s);
        self.md.push_str("\n\n");
    }

    /// The path of a picture, and its Markdown reference.
    fn fig(&self, name: &str) -> (PathBuf, String) {
        (self.dir.join(name), format!("results/{name}"))
    }

    fn image(&mut self, alt: &str, rel: &str) {
        self.p(format!("![{alt}]({rel})"));
    }
}

fn fmt(x: Real) -> String {
    if x == 0.0 {
        "0".to_string()
    } else if !x.is_finite() {
        format!("{x}")
    } else {
        format!("{x:.3e}")
    }
}

fn docs_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs")
}

fn main() {
    let start = Instant::now();
    let only: Vec<String> = std::env::args().skip(1).collect();
    let want = |name: &str| only.is_empty() || only.iter().any(|o| o == name);
    let docs = docs_dir();
    let dir = docs.join("results");
    if only.is_empty() && dir.exists() {
        std::fs::remove_dir_all(&dir).unwrap();
    }
    std::fs::create_dir_all(&dir).unwrap();
    let mut page = Page {
        md: String::new(),
        dir,
    };
    page.p("# Results: the seed's experiments, reproduced");
    page.p(format!(
        "Generated from scratch by `{CMD}` (crates/slicer-cli/examples/reproduce.rs, helpers \
         in crates/slicer-cli/tests/accuracy/measure.rs): this page and every picture under \
         `docs/results/`. Every number below is the one that command printed; the run's \
         seconds are on 2 cores (rayon's default pool). The seed is Yang & Qian, *Adaptive \
         slicing of moving least squares surfaces* (`../shared/seed/`); its figure and table \
         numbers are used as section titles. Units are the models' (inches for the synthetic \
         shapes, as in the seed; metres for the bunny). Curvature is signed: negative where \
         convex (a circle of radius ρ seen from outside has −1/ρ). Related measurements: \
         [accuracy.md](accuracy.md) (contours and stacks against exact geometry), \
         [cusp.md](cusp.md) (the layer-thickness formulas), \
         [curvature-baseline.md](curvature-baseline.md)."
    ));
    let mut timings = Vec::new();
    type Part = fn(&mut Page);
    let parts: [(&str, Part); 6] = [
        ("fig2", fig2),
        ("fig8", fig8),
        ("fig9", fig9),
        ("fig11", fig11),
        ("fig12", fig12_table3),
        ("table3", fig12_table3),
    ];
    let mut ran_stack = false;
    for (name, part) in parts {
        if !want(name) {
            continue;
        }
        if (name == "fig12" || name == "table3") && ran_stack {
            continue; // one function makes both
        }
        ran_stack |= name == "fig12" || name == "table3";
        let t = Instant::now();
        part(&mut page);
        timings.push(format!("{name} {:.1} s", t.elapsed().as_secs_f64()));
        eprintln!(
            "[reproduce] {name} done in {:.1} s",
            t.elapsed().as_secs_f64()
        );
    }
    page.p(format!(
        "_Total run time: {:.1} s ({})._",
        start.elapsed().as_secs_f64(),
        timings.join(", ")
    ));
    std::fs::write(docs.join("RESULTS.md"), &page.md).unwrap();
}

// ---------------------------------------------------------------------------------------
// Drawing helpers.

const FONT: &str = "sans-serif";
const GREEN: RGBColor = RGBColor(30, 150, 60);
const GREY: RGBColor = RGBColor(150, 150, 150);
const ORANGE: RGBColor = RGBColor(230, 120, 0);
const PURPLE: RGBColor = RGBColor(130, 50, 160);
const DARK_RED: RGBColor = RGBColor(200, 20, 20);
const DARK_BLUE: RGBColor = RGBColor(20, 60, 200);

/// A picture of `size` with a white background and a footer of small text lines (the
/// command and parameters); returns the drawing area above the footer.
fn canvas<'a>(
    root: &DrawingArea<SVGBackend<'a>, Shift>,
    footer: &str,
) -> DrawingArea<SVGBackend<'a>, Shift> {
    root.fill(&WHITE).unwrap();
    let (w, h) = root.dim_in_pixel();
    let lines = wrap(footer, (w as usize / 7).max(40));
    let footer_h = 16 * lines.len() as u32 + 8;
    let (main, foot) = root.split_vertically(h - footer_h);
    for (i, l) in lines.iter().enumerate() {
        foot.draw(&Text::new(
            l.clone(),
            (8, 4 + 16 * i as i32),
            (FONT, 12).into_font().color(&RGBColor(60, 60, 60)),
        ))
        .unwrap();
    }
    main
}

fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// Ranges around `bbox` ((x0, x1), (y0, y1)) with equal scale on a plot of `w × h` pixels.
fn equal_ranges(
    (x0, x1): (Real, Real),
    (y0, y1): (Real, Real),
    w: u32,
    h: u32,
    margin: Real,
) -> ((Real, Real), (Real, Real)) {
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let (mut sx, mut sy) = ((x1 - x0) * (1.0 + margin), (y1 - y0) * (1.0 + margin));
    let aspect = Real::from(w) / Real::from(h);
    if sx / sy > aspect {
        sy = sx / aspect;
    } else {
        sx = sy * aspect;
    }
    (
        (cx - 0.5 * sx, cx + 0.5 * sx),
        (cy - 0.5 * sy, cy + 0.5 * sy),
    )
}

fn bbox2(pts: impl Iterator<Item = (Real, Real)>) -> ((Real, Real), (Real, Real)) {
    pts.fold(
        (
            (Real::INFINITY, Real::NEG_INFINITY),
            (Real::INFINITY, Real::NEG_INFINITY),
        ),
        |((a, b), (c, d)), (x, y)| ((a.min(x), b.max(x)), (c.min(y), d.max(y))),
    )
}

/// A diverging colour: blue (−1) – white (0) – red (+1).
fn diverging(t: Real) -> RGBColor {
    let t = t.clamp(-1.0, 1.0);
    let lerp = |a: u8, b: u8, s: Real| (Real::from(a) + (Real::from(b) - Real::from(a)) * s) as u8;
    if t < 0.0 {
        let s = -t;
        RGBColor(lerp(255, 30, s), lerp(255, 70, s), lerp(255, 200, s))
    } else {
        RGBColor(lerp(255, 200, t), lerp(255, 30, t), lerp(255, 30, t))
    }
}

// ---------------------------------------------------------------------------------------
// Shared geometry.

/// Contour points of the plane `frame.height(x) = height`, traced from the cloud's seeds.
fn section(
    surface: &MlsSurface,
    axis: Vec3,
    height: Real,
    chord: Real,
) -> (LayerFrame, Vec<Contour>) {
    let frame = LayerFrame::from_axis(axis);
    let seeds = measure::cloud_seeds(surface, axis);
    let copts = ContourOptions::new(chord);
    let near = seeds_near(&seeds, height, copts.seed_band_for(surface));
    (
        frame,
        trace_slice(surface, frame, height, &near, &copts).contours,
    )
}

fn all_points(contours: &[Contour]) -> Vec<Vec3> {
    contours
        .iter()
        .flat_map(|c| c.points.iter().copied())
        .collect()
}

/// Curvature of the section through contour point `i` of a closed or open contour by a
/// least-squares circle (Kåsa's algebraic fit) through the contour points within `reach`
/// of it along the contour (index window, at least one neighbour each side), signed as the
/// closed formula: negative where the circle's centre lies on the inside (against the
/// in-plane surface normal `n`). `None` where fewer than three points are available or
/// the points are collinear.
fn circle_fit_curvature(
    uv: &[[Real; 2]],
    closed: bool,
    i: usize,
    reach: Real,
    normal_uv: [Real; 2],
) -> Option<(Real, usize)> {
    let n = uv.len();
    let p = uv[i];
    let dist = |j: usize| ((uv[j][0] - p[0]).powi(2) + (uv[j][1] - p[1]).powi(2)).sqrt();
    let mut idx = vec![i];
    for dir in [1isize, -1] {
        let mut k = 1usize;
        loop {
            let j = i as isize + dir * k as isize;
            let j = if closed {
                j.rem_euclid(n as isize) as usize
            } else if j < 0 || j >= n as isize {
                break;
            } else {
                j as usize
            };
            if j == i || idx.contains(&j) {
                break;
            }
            if k > 1 && dist(j) > reach {
                break;
            }
            idx.push(j);
            k += 1;
        }
    }
    if idx.len() < 3 {
        return None;
    }
    // Minimise Σ (x² + y² + D x + E y + F)² over points relative to p.
    let mut m = [[0.0; 3]; 3];
    let mut b = [0.0; 3];
    for &j in &idx {
        let (x, y) = (uv[j][0] - p[0], uv[j][1] - p[1]);
        let row = [x, y, 1.0];
        let rhs = -(x * x + y * y);
        for r in 0..3 {
            for c in 0..3 {
                m[r][c] += row[r] * row[c];
            }
            b[r] += row[r] * rhs;
        }
    }
    let sol = solve3(m, b)?;
    let (cx, cy) = (-0.5 * sol[0], -0.5 * sol[1]);
    let r2 = cx * cx + cy * cy - sol[2];
    if !(r2 > 0.0) {
        return None;
    }
    let k = 1.0 / r2.sqrt();
    let inward = cx * normal_uv[0] + cy * normal_uv[1] < 0.0;
    Some((if inward { -k } else { k }, idx.len()))
}

fn solve3(mut m: [[Real; 3]; 3], mut b: [Real; 3]) -> Option<[Real; 3]> {
    for c in 0..3 {
        let piv = (c..3).max_by(|&a, &b2| m[a][c].abs().total_cmp(&m[b2][c].abs()))?;
        if m[piv][c].abs() < 1e-300 {
            return None;
        }
        m.swap(c, piv);
        b.swap(c, piv);
        for r in c + 1..3 {
            let f = m[r][c] / m[c][c];
            for k in c..3 {
                m[r][k] -= f * m[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 3];
    for r in (0..3).rev() {
        let s: Real = (r + 1..3).map(|k| m[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / m[r][r];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Per contour point of a horizontal (or any) section: in-plane angle around the axis,
/// the closed-formula section curvature, the circle-fit curvature, the step to the next
/// point.
struct SectionCurvature {
    angle: Vec<Real>,
    formula: Vec<Real>,
    fit: Vec<Real>,
    /// The same fit with twice the reach (the point and two neighbours on each side).
    fit5: Vec<Real>,
    step: Vec<Real>,
    points: Vec<Vec3>,
}

fn section_curvature(
    surface: &MlsSurface,
    frame: LayerFrame,
    contours: &[Contour],
    chord: Real,
) -> SectionCurvature {
    let mut out = SectionCurvature {
        angle: Vec::new(),
        formula: Vec::new(),
        fit: Vec::new(),
        fit5: Vec::new(),
        step: Vec::new(),
        points: Vec::new(),
    };
    for c in contours {
        let uv: Vec<[Real; 2]> = c.points.iter().map(|p| frame.to_layer(*p)).collect();
        let n = uv.len();
        for (i, p) in c.points.iter().enumerate() {
            let Ok(s) = surface.sample(*p) else { continue };
            let Some(k) = s.section_curvature(frame.axis) else {
                continue;
            };
            let g = frame.to_layer(s.gradient);
            // The seed's reach: the step length Δp of eq. 10 at this curvature (at least
            // the neighbours on each side are used).
            let r = (1.0 / k.abs()).max(chord);
            let reach = 2.0 * (2.0 * r * chord - chord * chord).max(0.0).sqrt();
            let fit = circle_fit_curvature(&uv, c.closed, i, reach * 1.01, g);
            let fit5 = circle_fit_curvature(&uv, c.closed, i, reach * 2.02, g);
            out.fit5.push(fit5.map_or(Real::NAN, |f| f.0));
            let next = if i + 1 < n {
                Some(i + 1)
            } else if c.closed {
                Some(0)
            } else {
                None
            };
            out.angle.push(uv[i][1].atan2(uv[i][0]));
            out.formula.push(k);
            out.fit.push(fit.map_or(Real::NAN, |f| f.0));
            out.step
                .push(next.map_or(Real::NAN, |j| c.points[j].distance(*p)));
            out.points.push(*p);
        }
    }
    out
}

fn stats(dev: impl Iterator<Item = Real>) -> (Real, Real, usize) {
    let v: Vec<Real> = dev.filter(|d| d.is_finite()).collect();
    let max = v.iter().fold(0.0, |m: Real, d| m.max(d.abs()));
    let rms = (v.iter().map(|d| d * d).sum::<Real>() / v.len().max(1) as Real).sqrt();
    (max, rms, v.len())
}

// ---------------------------------------------------------------------------------------
// Fig. 2: projection with a large and a small band against MLS intersection, the bunny.

/// The segments where the plane `p·axis = height` cuts the triangles.
fn mesh_section(tris: &[[Vec3; 3]], axis: Vec3, height: Real) -> Vec<(Vec3, Vec3)> {
    let mut segs = Vec::new();
    for t in tris {
        let d: Vec<Real> = t.iter().map(|p| p.dot(axis) - height).collect();
        let mut cut = Vec::new();
        for (a, b) in [(0, 1), (1, 2), (2, 0)] {
            if (d[a] < 0.0) != (d[b] < 0.0) {
                let s = d[a] / (d[a] - d[b]);
                cut.push(t[a].lerp(t[b], s));
            }
        }
        if cut.len() == 2 {
            segs.push((cut[0], cut[1]));
        }
    }
    segs
}

fn fig2(page: &mut Page) {
    page.p("## Fig. 2: projection slicing against MLS slicing (the Stanford bunny)");
    let Some(path) = measure::bunny_path() else {
        page.p(
            "_Skipped: /work/shared/data/real/stanford_bunny/reconstruction/bun_zipper.ply \
             is absent._",
        );
        return;
    };
    const Y0: Real = 0.12;
    let cloud = mls_core::read_cloud(&path).unwrap();
    let n_in = cloud.positions.len();
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default()).unwrap();
    let mesh = Mesh::read_ascii_ply(&path);
    let tris = measure::read_ascii_triangles(&path);
    let axis = Vec3::Y;
    let (lo, hi) = surface
        .positions()
        .iter()
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.y), hi.max(p.y))
        });
    // A tenth of the CLI's default chord (δ/2 with δ = 0.5% of the height), so the MLS
    // contour is denser than the input points: the seed's upsampling.
    let cli_chord = 0.5 * 0.005 * (hi - lo);
    let chord = 0.1 * cli_chord;
    let spacing = surface.spacing();
    let (frame, mls) = section(&surface, axis, Y0, chord);
    let seeds = measure::cloud_seeds(&surface, axis);
    let sorted: Vec<Vec3> = seeds.iter().map(|s| s.point).collect();
    let bands = [4.0 * spacing, 0.25 * spacing];
    let mut methods: Vec<(String, Vec<Contour>)> = bands
        .iter()
        .map(|&band| {
            let link = 3.0 * spacing.max(band);
            (
                format!("projection, band Δd = {:.2} mm", band * 1e3),
                projection_contours(&sorted, frame, Y0, band, link),
            )
        })
        .collect();
    methods.push(("MLS intersection".to_string(), mls));
    let section_segs = mesh_section(&tris, axis, Y0);

    page.p(format!(
        "Input `bun_zipper.ply`: {n_in} points (normals estimated by PCA + MST), axis y, one \
         plane y = {Y0} m. Projection (the seed's refs. 1–4, `projection_contours`): the input \
         points within Δd of the plane, projected onto it and chained; Δd = 4 × spacing \
         (large) and 0.25 × spacing (small), spacing = {:.3} mm. MLS: `trace_slice` on the \
         MLS surface with automatic h = {:.3} mm, chord δs = {:.4} mm (a tenth of the CLI's \
         default δ/2, δ = 0.5% of the height, so that the contour is upsampled beyond the \
         input's spacing). Distance: exact point-to-triangle distance to the \
         reconstruction mesh of the same scan ({} triangles), drawn in grey.",
        spacing * 1e3,
        surface.h() * 1e3,
        chord * 1e3,
        mesh.len()
    )
    .replace("bun_zipper.py`'s", "bun_zipper.ply`:"));
    let mut rows = vec![
        "| method | contour points | contours | closed | max dist (mm) | median (mm) | 95th pct (mm) |".to_string(),
        "|---|---|---|---|---|---|---|".to_string(),
    ];
    let mut titles = Vec::new();
    for (name, contours) in &methods {
        let pts = all_points(contours);
        let mut d: Vec<Real> = pts.iter().map(|p| mesh.distance(*p)).collect();
        d.sort_by(Real::total_cmp);
        let closed = contours.iter().filter(|c| c.closed).count();
        rows.push(format!(
            "| {name} | {} | {} | {closed} | {:.3} | {:.4} | {:.3} |",
            pts.len(),
            contours.len(),
            d.last().copied().unwrap_or(Real::NAN) * 1e3,
            quantile(&d, 0.5) * 1e3,
            quantile(&d, 0.95) * 1e3
        ));
        titles.push(format!(
            "{name}: {} pts, max {:.2} mm, median {:.3} mm",
            pts.len(),
            d.last().copied().unwrap_or(Real::NAN) * 1e3,
            quantile(&d, 0.5) * 1e3
        ));
    }
    page.p(rows.join("\n"));

    // Top view: x horizontal, z vertical (looking down −y).
    let xy = |p: Vec3| (p.x, p.z);
    let bb = bbox2(section_segs.iter().flat_map(|(a, b)| [xy(*a), xy(*b)]));
    let (fpath, rel) = page.fig("fig2-bunny-projection-vs-mls.svg");
    let footer = format!(
        "{CMD} — bun_zipper.ply ({n_in} pts), plane y = {Y0} m; projection bands Δd = {:.2} \
         and {:.2} mm (4 and 0.25 × spacing); MLS h = {:.2} mm, δs = {:.3} mm; grey: the \
         mesh's exact section. Top row: whole slice; bottom row: zoom on the box.",
        bands[0] * 1e3,
        bands[1] * 1e3,
        surface.h() * 1e3,
        chord * 1e3
    );
    let root = SVGBackend::new(&fpath, (1500, 1060)).into_drawing_area();
    let main = canvas(&root, &footer);
    let rows_area = main.split_evenly((2, 3));
    // The zoom box: a 2 cm square around the section's leftmost point... use the point of
    // largest x (the bunny's back) unless the slice is elsewhere.
    let far = section_segs
        .iter()
        .map(|(a, _)| xy(*a))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0.0, 0.0));
    let zoom = 0.012;
    let zbox = (
        (far.0 - zoom, far.0 + zoom),
        (far.1 - 1.6 * zoom, far.1 + 0.4 * zoom),
    );
    for (col, ((name, contours), title)) in methods.iter().zip(&titles).enumerate() {
        for row in 0..2 {
            let area = &rows_area[row * 3 + col];
            let (w, h) = area.dim_in_pixel();
            let (xr, yr) = if row == 0 {
                equal_ranges(bb.0, bb.1, w - 70, h - 90, 0.08)
            } else {
                equal_ranges(zbox.0, zbox.1, w - 70, h - 90, 0.0)
            };
            let mut chart = ChartBuilder::on(area)
                .caption(
                    if row == 0 {
                        title.clone()
                    } else {
                        format!("{name} (zoom)")
                    },
                    (FONT, 13),
                )
                .margin(8)
                .x_label_area_size(35)
                .y_label_area_size(55)
                .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
                .unwrap();
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc("x (m)")
                .y_desc("z (m)")
                .x_labels(5)
                .y_labels(5)
                .draw()
                .unwrap();
            let inside = |p: &Vec3| {
                let (x, y) = xy(*p);
                x >= xr.0 && x <= xr.1 && y >= yr.0 && y <= yr.1
            };
            chart
                .draw_series(
                    section_segs
                        .iter()
                        .filter(|(a, b)| inside(a) && inside(b))
                        .map(|(a, b)| PathElement::new(vec![xy(*a), xy(*b)], GREY.stroke_width(2))),
                )
                .unwrap();
            let dot = if row == 0 { 1 } else { 2 };
            let color = if name.starts_with("MLS") {
                DARK_RED
            } else {
                DARK_BLUE
            };
            for c in contours {
                if name.starts_with("MLS") {
                    let mut line: Vec<Vec3> = c.points.clone();
                    if c.closed
                        && let Some(first) = line.first().copied()
                    {
                        line.push(first);
                    }
                    chart
                        .draw_series(
                            line.windows(2)
                                .filter(|w| inside(&w[0]) && inside(&w[1]))
                                .map(|w| {
                                    PathElement::new(
                                        vec![xy(w[0]), xy(w[1])],
                                        color.mix(0.6).stroke_width(1),
                                    )
                                }),
                        )
                        .unwrap();
                }
                chart
                    .draw_series(
                        c.points
                            .iter()
                            .filter(|p| inside(p))
                            .map(|p| Circle::new(xy(*p), dot, color.filled())),
                    )
                    .unwrap();
            }
            if row == 0 {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(zbox.0.0, zbox.1.0), (zbox.0.1, zbox.1.1)],
                        BLACK.stroke_width(1),
                    )))
                    .unwrap();
            }
        }
    }
    root.present().unwrap();
    page.image(
        &format!("Fig. 2: the bunny sliced at y = {Y0} three ways"),
        &rel,
    );
    page.p(
        "**Reading it.** With the large band every input point within ±Δd is flattened onto \
         the plane: the slice is a band of points as wide as the surface's slope allows (the \
         seed's Fig. 2(b), projection error); its largest distance to the mesh is about Δd, \
         where the surface is steep against the plane. With the small band the few points \
         left are the most accurate (they are scan points within Δd of the plane), but they \
         leave gaps and the chained contours are open (Fig. 2(c), truncation error). The \
         MLS intersection (Fig. 2(d)) gives one closed, ordered contour with points on the \
         plane, spaced by the chord bound rather than by the data; its distance to the mesh \
         is the MLS's smoothing of the scan over h ≈ 3 × spacing, largest at the sharp \
         bends (the zoom: the MLS rounds the bend by a few tenths of a mm). The seed shows \
         the three point sets only; the distances are ours. The reference mesh is the \
         reconstruction of the same scan, not the physical bunny, so distances of ~0.1 mm \
         are at the mesh's own resolution.",
    );
}

// ---------------------------------------------------------------------------------------
// Fig. 8: curvature of horizontal sections of the can.

fn can_radius(nominal: &Nominal, z: Real) -> Real {
    nominal.crossings(z).into_iter().fold(0.0, Real::max)
}

fn fig8(page: &mut Page) {
    page.p("## Fig. 8: curvature of horizontal sections of the can");
    const N: usize = 5000;
    const H: Real = 0.12;
    const CHORD: Real = 1e-4;
    let can = Nominal::new(RevolvedShape::can());
    let cloud = can.shape.sample(N, Sampling::QuasiUniform);
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(H)).unwrap();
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
    let main = canvas(&root, &footer);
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
            .build_cartesian_2d(-180.0..180.0, (kmin - pad)..(kmax + pad))
            .unwrap();
        chart
            .configure_mesh()
            .x_desc("angle around the axis (degrees)")
            .y_desc("k")
            .draw()
            .unwrap();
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
            ))
            .unwrap()
            .label("nominal −1/ρ")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        chart
            .draw_series(
                by_angle(&sc.fit)
                    .into_iter()
                    .map(|p| Circle::new(p, 2, DARK_BLUE.mix(0.7).filled())),
            )
            .unwrap()
            .label("circle fit")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, DARK_BLUE.filled()));
        chart
            .draw_series(LineSeries::new(
                by_angle(&sc.formula),
                DARK_RED.stroke_width(2),
            ))
            .unwrap()
            .label("closed formula")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], DARK_RED));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .unwrap();
    }
    root.present().unwrap();
    page.image("Fig. 8(a): section curvature along three sections", &rel);

    // (b) deviation map: angle × height, colour = k − k_nominal, formula and fit.
    let mut map: Vec<(Real, Vec<(Real, Real, Real)>)> = Vec::new(); // z, (angle, dk formula, dk fit)
    let dz = 0.05;
    let mut z = 0.05;
    let mut map_rows = Vec::new();
    while z < 1.96 {
        let (frame, contours) = section(&surface, Vec3::Z, z, CHORD);
        let sc = section_curvature(&surface, frame, &contours, CHORD);
        let nominal = -1.0 / can_radius(&can, z);
        let v: Vec<(Real, Real, Real)> = sc
            .angle
            .iter()
            .zip(sc.formula.iter().zip(&sc.fit))
            .map(|(a, (f, c))| (*a, f - nominal, c - nominal))
            .collect();
        let (fmax, _, _) = stats(v.iter().map(|x| x.1));
        let (cmax, _, _) = stats(v.iter().map(|x| x.2));
        map_rows.push((z, nominal, fmax, cmax));
        map.push((z, v));
        z += dz;
    }
    let scale = map
        .iter()
        .flat_map(|(_, v)| v.iter().map(|x| x.1.abs()))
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
    let main = canvas(&root, &footer);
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
            .build_cartesian_2d(-180.0..180.0, 0.0..2.0)
            .unwrap();
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("angle around the axis (degrees)")
            .y_desc("z")
            .draw()
            .unwrap();
        for (z, v) in &map {
            let mut v = v.clone();
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
            let n = v.len();
            for i in 0..n {
                let a = v[i].0.to_degrees();
                let prev = if i == 0 {
                    v[n - 1].0.to_degrees() - 360.0
                } else {
                    v[i - 1].0.to_degrees()
                };
                let next = if i + 1 == n {
                    v[0].0.to_degrees() + 360.0
                } else {
                    v[i + 1].0.to_degrees()
                };
                let d = if pi == 0 { v[i].1 } else { v[i].2 };
                let c = if d.is_finite() {
                    diverging(d / scale)
                } else {
                    BLACK
                };
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [
                            (0.5 * (prev + a), z - 0.5 * dz),
                            (0.5 * (a + next), z + 0.5 * dz),
                        ],
                        c.filled(),
                    )))
                    .unwrap();
            }
        }
    }
    root.present().unwrap();
    page.image("Fig. 8(b): curvature deviation map", &rel);
    let worst_f = map_rows
        .iter()
        .max_by(|a, b| a.2.total_cmp(&b.2))
        .copied()
        .unwrap();
    let worst_c = map_rows
        .iter()
        .max_by(|a, b| a.3.total_cmp(&b.3))
        .copied()
        .unwrap();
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
    let mut series: Vec<(String, RGBColor, bool, Vec<(Real, Real)>)> = Vec::new();
    let mut dens = Vec::new();
    for (sampling, sname) in [
        (Sampling::QuasiUniform, "quasi-uniform"),
        (Sampling::Random(11), "i.i.d. random"),
    ] {
        let mut f_pts = Vec::new();
        let mut c_pts = Vec::new();
        for &n in &counts {
            let cloud = can.shape.sample(n, sampling);
            let surface = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(H)).unwrap();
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
            dens.push((
                n,
                sampling == Sampling::QuasiUniform,
                fmax,
                frms,
                cmax,
                crms,
                c5max,
                c5rms,
            ));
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
        series.push((format!("closed formula, {sname}"), color, false, f_pts));
        series.push((format!("circle fit (3 pts), {sname}"), color2, true, c_pts));
    }
    page.p(format!(
        "**Against sampling density** (half of the z = 1 section, angles 0…180°, as the \
         seed's Fig. 8(c); h = {H} fixed, no noise, exact normals):"
    ));
    page.p(rows.join("\n"));
    let ymax = series
        .iter()
        .flat_map(|s| s.3.iter().map(|p| p.1))
        .fold(1e-6, Real::max);
    let ymin = series
        .iter()
        .flat_map(|s| s.3.iter().map(|p| p.1))
        .filter(|v| *v > 0.0)
        .fold(1.0, Real::min);
    let (fpath, rel) = page.fig("fig8c-can-deviation-vs-density.svg");
    let footer = format!(
        "{CMD} — can sampled with 2 500 … 20 000 points (quasi-uniform, and i.i.d. random \
         seed 11), no noise, exact normals, h = {H} fixed, δs = {CHORD}; half of the z = 1 \
         section; max |k − (−1)| over its contour points (log scale)."
    );
    let root = SVGBackend::new(&fpath, (900, 560)).into_drawing_area();
    let main = canvas(&root, &footer);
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
        )
        .unwrap();
    chart
        .configure_mesh()
        .x_desc("input points")
        .y_desc("max |Δk|")
        .draw()
        .unwrap();
    for (name, color, dashed, pts) in &series {
        let style = color.stroke_width(2);
        if *dashed {
            chart
                .draw_series(DashedLineSeries::new(pts.clone(), 8, 5, style))
                .unwrap()
                .label(name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        } else {
            chart
                .draw_series(LineSeries::new(pts.clone(), style))
                .unwrap()
                .label(name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        chart
            .draw_series(pts.iter().map(|p| Circle::new(*p, 4, color.filled())))
            .unwrap();
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .unwrap();
    root.present().unwrap();
    page.image(
        "Fig. 8(c): curvature deviation against sampling density",
        &rel,
    );
    let row = |n: usize, qu: bool| {
        dens.iter()
            .find(|d| d.0 == n && d.1 == qu)
            .copied()
            .unwrap()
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
    let sum = |f: fn(&(usize, bool, Real, Real, Real, Real, Real, Real)) -> Real| {
        dens.iter().map(f).sum::<Real>()
    };
    let (f_rms, c_rms, c5_rms) = (sum(|d| d.3), sum(|d| d.5), sum(|d| d.7));
    page.p(format!(
        "**Against the seed.** The seed's can is a B-spline surface; ours is the revolved can \
         of lines and arcs, whose sections at z = 0.5, 1, 1.5 are all the unit circle \
         (k = −1), so the three panels of (a) differ only by the ripple the discrete \
         sampling leaves on the MLS surface. At z = 1 the contour's mean radius is 1 {:+.2e} \
         (the MLS surface of a convex shape lies inside its samples), which alone would \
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
        -1.0 / (1.0 + z1.0),
        z1.1,
        fmt(row(2500, true).2),
        fmt(row(20_000, true).2),
        fmt(row(2500, false).2),
        fmt(row(20_000, false).2),
        compare(c_rms, f_rms),
        compare(c5_rms, f_rms),
        2.0 * (2.0 * CHORD).sqrt()
    ));
}

// ---------------------------------------------------------------------------------------
// Fig. 9: three slices of the can in top view, and a section with varying curvature.

/// One top-view panel: input points near the plane fading with distance, contour points.
fn top_view_panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    title: &str,
    frame: LayerFrame,
    height: Real,
    band: Real,
    input: &[Vec3],
    contours: &[Contour],
    labels: (&str, &str),
) {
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
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .unwrap();
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(labels.0)
        .y_desc(labels.1)
        .x_labels(5)
        .y_labels(5)
        .draw()
        .unwrap();
    // Farthest first, so the nearest are drawn on top.
    let mut near = near;
    near.sort_by(|a, b| b.0.total_cmp(&a.0));
    chart
        .draw_series(near.iter().map(|(t, p)| {
            let s = 3;
            let c = GREEN.mix(0.9 * (1.0 - t) + 0.05);
            Cross::new((p[0], p[1]), s, c.stroke_width(1))
        }))
        .unwrap();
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
        chart
            .draw_series(LineSeries::new(line.clone(), DARK_RED.mix(0.5)))
            .unwrap();
        chart
            .draw_series(line.iter().map(|p| Circle::new(*p, 3, DARK_RED.filled())))
            .unwrap();
    }
}

fn noisy_can(n: usize, sigma: Real, pca: bool, sampling: Sampling, h: Real) -> MlsSurface {
    let mut cloud = RevolvedShape::can().sample(n, sampling);
    synth::add_normal_noise(&mut cloud, sigma, 7);
    let opts = SurfaceOptions::default()
        .with_h(h)
        .with_recompute_normals(pca);
    MlsSurface::new(cloud, &opts).unwrap()
}

fn fig9(page: &mut Page) {
    page.p("## Fig. 9: slices of the can in top view; adaptive contour spacing");
    const CHORD: Real = 1e-3;
    const H: Real = 0.12;
    let surface = noisy_can(5000, 0.01, true, Sampling::Random(11), H);
    let torus = Torus {
        big_r: 1.0,
        small_r: 0.35,
    };
    let t_surface = MlsSurface::new(
        torus.sample(20_000, Sampling::QuasiUniform),
        &SurfaceOptions::default(),
    )
    .unwrap();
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
    let main = canvas(&root, &footer);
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
            &format!("can, z = {z}: {} contour points", sc.points.len()),
            frame,
            z,
            2.0 * H,
            surface.positions(),
            &contours,
            ("x", "y"),
        );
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
        &format!(
            "torus cut by x = {TX}: {} contour points, spacing adapts",
            sc.points.len()
        ),
        frame,
        TX,
        2.0 * t_surface.h(),
        t_surface.positions(),
        &contours,
        ("y", "z"),
    );
    root.present().unwrap();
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
    let main = canvas(&root, &footer);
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
        .build_cartesian_2d(0.0..1.1 * kmax_all, 0.0..1.15 * smax_all)
        .unwrap();
    chart
        .configure_mesh()
        .x_desc("|k| at the point")
        .y_desc("step to the next point")
        .draw()
        .unwrap();
    let eq10: Vec<(Real, Real)> = (1..=200)
        .map(|i| {
            let k = 1.1 * kmax_all * Real::from(i) / 200.0;
            let r = (1.0 / k).max(CHORD);
            (k, 2.0 * (2.0 * r * CHORD - CHORD * CHORD).sqrt())
        })
        .filter(|p| p.1 <= 1.15 * smax_all)
        .collect();
    chart
        .draw_series(LineSeries::new(eq10, BLACK.stroke_width(2)))
        .unwrap()
        .label("eq. 10")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    let colors = [DARK_BLUE, GREEN, ORANGE, DARK_RED];
    for ((name, pts), color) in step_series.iter().zip(colors) {
        chart
            .draw_series(
                pts.iter()
                    .map(|p| Circle::new(*p, 3, color.mix(0.7).filled())),
            )
            .unwrap()
            .label(name.clone())
            .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .unwrap();
    root.present().unwrap();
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
}

fn min_max(v: &[Real]) -> (Real, Real) {
    v.iter()
        .filter(|x| x.is_finite())
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), x| {
            (a.min(*x), b.max(*x))
        })
}

// ---------------------------------------------------------------------------------------
// Table 2 / Fig. 11: the noisy can at z = 1.2.

fn fig11(page: &mut Page) {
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
    let mut series: Vec<(String, RGBColor, bool, Vec<(Real, Real)>)> = Vec::new();
    let mut panels_data = Vec::new();
    let mut verdicts: Vec<(usize, Real, Real)> = Vec::new();
    let mut holds = (0, 0);
    for (ci, (sampling, pca, cname)) in configs.iter().enumerate() {
        for (ni, &n) in counts.iter().enumerate() {
            let mut pts = Vec::new();
            for &sigma in &sigmas {
                let surface = noisy_can(n, sigma, *pca, *sampling, H);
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
            series.push((format!("{n} pts, {cname}"), colors[ci][ni], ci == 1, pts));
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
    let main = canvas(&root, &footer);
    let ymax = series
        .iter()
        .flat_map(|s| s.3.iter().map(|p| p.1))
        .fold(0.035, Real::max);
    let mut chart = ChartBuilder::on(&main)
        .caption(
            "Fig. 11: max error of the z = 1.2 slice against noise",
            (FONT, 16),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..0.035, 0.0..1.1 * ymax)
        .unwrap();
    chart
        .configure_mesh()
        .x_desc("noise σ")
        .y_desc("max error")
        .draw()
        .unwrap();
    chart
        .draw_series(DashedLineSeries::new(
            [(0.0, 0.0), (0.035, 0.035)],
            8,
            5,
            BLACK.stroke_width(2),
        ))
        .unwrap()
        .label("y = σ")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    for (name, color, dashed, pts) in &series {
        let style = color.stroke_width(if *dashed { 1 } else { 2 });
        chart
            .draw_series(LineSeries::new(pts.clone(), style))
            .unwrap()
            .label(name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        chart
            .draw_series(pts.iter().map(|p| {
                if *dashed {
                    Circle::new(*p, 4, color.stroke_width(1))
                } else {
                    Circle::new(*p, 4, color.filled())
                }
            }))
            .unwrap();
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .unwrap();
    root.present().unwrap();
    page.image("Fig. 11: max error against noise", &rel);

    // Table 2: the six slices, unrolled: radial deviation against angle.
    let (fpath, rel) = page.fig("table2-can-slices-unrolled.svg");
    let footer = format!(
        "{CMD} — the six slices of the main case (i.i.d. random points, PCA normals, h = \
         {H}, z = {Z}), unrolled: ρ − 1 against the angle around the axis. Green crosses: \
         input points within h/2 of the plane; red: the contour. The nominal wall is ρ − 1 = 0."
    );
    let root = SVGBackend::new(&fpath, (1400, 760)).into_drawing_area();
    let main = canvas(&root, &footer);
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
            .build_cartesian_2d(-180.0..180.0, -lim..lim)
            .unwrap();
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("angle (degrees)")
            .y_desc("ρ − 1")
            .draw()
            .unwrap();
        chart
            .draw_series(near.iter().map(|p| {
                Cross::new(
                    (p.y.atan2(p.x).to_degrees(), p.x.hypot(p.y) - 1.0),
                    3,
                    GREEN.mix(0.6).stroke_width(1),
                )
            }))
            .unwrap();
        let mut line: Vec<(Real, Real)> = cp
            .iter()
            .map(|p| (p.y.atan2(p.x).to_degrees(), p.x.hypot(p.y) - 1.0))
            .collect();
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart
            .draw_series(LineSeries::new(line.clone(), DARK_RED.stroke_width(2)))
            .unwrap();
        chart
            .draw_series(line.iter().map(|p| Circle::new(*p, 2, DARK_RED.filled())))
            .unwrap();
        chart
            .draw_series(LineSeries::new([(-180.0, 0.0), (180.0, 0.0)], BLACK))
            .unwrap();
    }
    root.present().unwrap();
    page.image("Table 2: the six slices, unrolled", &rel);
    let main_rows: Vec<&(usize, Real, Real)> = verdicts.iter().filter(|v| v.0 == 0).collect();
    let main_ok = main_rows.iter().filter(|v| v.2 < v.1).count();
    let worst = main_rows
        .iter()
        .max_by(|a, b| (a.2 / a.1).total_cmp(&(b.2 / b.1)))
        .unwrap();
    let qu_ok = verdicts.iter().filter(|v| v.0 == 1 && v.2 < v.1).count();
    page.p(format!(
        "**Against the seed.** The seed reports the max error below σ for all six data sets \
         (Fig. 11). Ours: {main_ok} of 6 in the main case (random points, estimated normals; \
         worst max/σ = {:.2} at σ = {}), {qu_ok} of 6 with quasi-uniform points and exact \
         normals. The max error grows about linearly with σ, at 0.5–1.0 σ: the MLS removes \
         part of the noise, not all, and the sparser and more irregular the cloud, the less \
         (the 2500 random points with estimated normals sit on the line y = σ). One plane \
         and one noise draw per row: a different seed moves the max by tens of per cent, so \
         rows near max/σ = 1 decide nothing either way. A wider study (both samplings, both \
         normal sources, automatic h): [accuracy.md](accuracy.md) (a).",
        worst.2 / worst.1,
        worst.1
    ));
}

// ---------------------------------------------------------------------------------------
// Fig. 12 and Table 3: adaptive slicing of every shape.

struct Case {
    name: &'static str,
    cloud: Option<PointCloud>,
    describe: String,
    axis: Vec3,
    cusp: Real,
    h: Option<Real>,
    pca: bool,
    seed_layers: Option<usize>,
    seed_params: &'static str,
}

struct Run {
    surface: MlsSurface,
    result: SliceResult,
    plan: LayerPlan,
    samples: Vec<(Vec3, SurfaceSample)>,
    seconds: Real,
    uniform: usize,
    uniform_cusp: Real,
    height: Real,
}

fn run_case(case: &Case) -> Run {
    let t = Instant::now();
    let mut opts = SurfaceOptions::default().with_recompute_normals(case.pca);
    if let Some(h) = case.h {
        opts = opts.with_h(h);
    }
    let surface = MlsSurface::new(case.cloud.clone().unwrap(), &opts).unwrap();
    let axis = case.axis;
    let (lo, hi) = surface
        .positions()
        .iter()
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.dot(axis)), hi.max(p.dot(axis)))
        });
    let height = hi - lo;
    let (lmin, lmax) = cli_layer_limits(case.cusp, height);
    let plan = PlanOptions::default()
        .with_cusp(case.cusp)
        .with_containment(Containment::Excess)
        .with_layer_limits(lmin, lmax);
    let sopts = SliceOptions::new(axis, plan, 0.5 * case.cusp);
    let (result, lp) = slice(&surface, &sopts, &Silent).unwrap();
    let seconds = t.elapsed().as_secs_f64();
    // The planner's samples, as the pipeline makes them, for the diagnostics and the
    // uniform comparison.
    let samples = surface_samples(&surface, axis, sopts.sample_cell * surface.h());
    let plan_samples: Vec<SurfaceSample> = samples.iter().map(|(_, s)| *s).collect();
    let range = plan_samples
        .iter()
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), s| {
            (a.min(s.height), b.max(s.height))
        });
    let target = lp.max_cusp;
    let uniform_cusp = |n: usize| {
        let t = (range.1 - range.0) / n as Real;
        plan_layers(
            &plan_samples,
            axis,
            range,
            &plan
                .with_uniform(Some(t))
                .with_layer_limits(t.min(lmin), t.max(lmax)),
        )
        .unwrap()
        .max_cusp
    };
    let (mut lo_n, mut hi_n) = (1usize, 2 * result.layers.len().max(1));
    while uniform_cusp(hi_n) > target && hi_n < 1 << 16 {
        lo_n = hi_n;
        hi_n *= 2;
    }
    while hi_n - lo_n > 1 {
        let mid = (lo_n + hi_n) / 2;
        if uniform_cusp(mid) <= target {
            hi_n = mid;
        } else {
            lo_n = mid;
        }
    }
    Run {
        uniform_cusp: uniform_cusp(hi_n),
        uniform: hi_n,
        surface,
        result,
        plan: lp,
        samples,
        seconds,
        height,
    }
}

fn fig12_table3(page: &mut Page) {
    const GLASS_N: usize = 150_000;
    let bunny = measure::bunny_path().map(|p| mls_core::read_cloud(&p).unwrap());
    let bunny_h = bunny.as_ref().map_or(1.0, |c| {
        let (lo, hi) = c
            .positions
            .iter()
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.y), hi.max(p.y))
            });
        hi - lo
    });
    let noisy = |shape: RevolvedShape, n: usize, sigma: Real, sampling: Sampling| {
        let mut c = shape.sample(n, sampling);
        synth::add_normal_noise(&mut c, sigma, 7);
        c
    };
    let cases = [
        Case {
            name: "can",
            cloud: Some(noisy(
                RevolvedShape::can(),
                5000,
                0.01,
                Sampling::Random(11),
            )),
            describe: "5000 i.i.d. points, σ = 0.01, PCA normals (seed's Table 1)".into(),
            axis: Vec3::Z,
            cusp: 0.02,
            h: Some(0.12),
            pca: true,
            seed_layers: Some(61),
            seed_params: "0.02 / 0.12",
        },
        Case {
            name: "wine glass",
            cloud: Some(RevolvedShape::wine_glass().sample(GLASS_N, Sampling::QuasiUniform)),
            describe: format!("{GLASS_N} quasi-uniform points, no noise, exact normals"),
            axis: Vec3::Z,
            cusp: 0.01,
            h: None,
            pca: false,
            seed_layers: Some(87),
            seed_params: "0.01 / 0.02",
        },
        Case {
            name: "wine glass, seed's h",
            cloud: Some(RevolvedShape::wine_glass().sample(GLASS_N, Sampling::QuasiUniform)),
            describe: format!("{GLASS_N} quasi-uniform points, no noise, exact normals"),
            axis: Vec3::Z,
            cusp: 0.01,
            h: Some(0.02),
            pca: false,
            seed_layers: Some(87),
            seed_params: "0.01 / 0.02",
        },
        Case {
            name: "reducer",
            cloud: Some(noisy(
                RevolvedShape::reducer(),
                45_326,
                0.002,
                Sampling::Random(11),
            )),
            describe: "45 326 i.i.d. points, σ = 0.002, exact normals (seed's Table 1); h = \
                       0.06, not the seed's 0.035, which is below this cloud's spacing (0.044)"
                .into(),
            axis: Vec3::Z,
            cusp: 0.03,
            h: Some(0.06),
            pca: false,
            seed_layers: Some(98),
            seed_params: "0.03 / 0.035",
        },
        Case {
            name: "reducer, seed's h",
            cloud: Some(noisy(
                RevolvedShape::reducer(),
                200_000,
                0.002,
                Sampling::Random(11),
            )),
            describe: "200 000 i.i.d. points, σ = 0.002, exact normals".into(),
            axis: Vec3::Z,
            cusp: 0.03,
            h: Some(0.035),
            pca: false,
            seed_layers: Some(98),
            seed_params: "0.03 / 0.035",
        },
        Case {
            name: "bunny (m)",
            cloud: bunny,
            describe: "bun_zipper.ply, 35 947 points, PCA normals, axis y; cusp and h = the \
                       seed's rabbit values scaled by height (0.02 and 0.06 in at 2.8 in)"
                .into(),
            axis: Vec3::Y,
            cusp: 0.02 / 2.8 * bunny_h,
            h: Some(0.06 / 2.8 * bunny_h),
            pca: false,
            seed_layers: Some(130),
            seed_params: "0.02 / 0.06 (in)",
        },
        Case {
            name: "torus (ours)",
            cloud: Some(
                Torus {
                    big_r: 1.0,
                    small_r: 0.35,
                }
                .sample(20_000, Sampling::QuasiUniform),
            ),
            describe: "R = 1, r = 0.35, 20 000 quasi-uniform points, exact normals".into(),
            axis: Vec3::Z,
            cusp: 0.01,
            h: None,
            pca: false,
            seed_layers: None,
            seed_params: "–",
        },
    ];
    let mut runs: Vec<(usize, Run)> = Vec::new();
    for (i, case) in cases.iter().enumerate() {
        if case.cloud.is_none() {
            continue;
        }
        let t = Instant::now();
        let run = run_case(case);
        eprintln!(
            "[reproduce] {}: {} layers in {:.1} s",
            case.name,
            run.result.layers.len(),
            t.elapsed().as_secs_f64()
        );
        runs.push((i, run));
    }

    // Fig. 12: the wine glass (automatic h).
    page.p("## Fig. 12: the wine glass sliced adaptively");
    if let Some((_, run)) = runs.iter().find(|(i, _)| cases[*i].name == "wine glass") {
        fig12(page, run, &cases[1]);
    }

    // Table 3.
    page.p("## Table 3: every shape, adaptive against uniform");
    page.p(
        "Each row: `slice` with containment **excess** (the seed's), cusp δ, chord δs = δ/2, \
         layer limits [δ/4, min(25δ, H/8)] (the CLI's defaults), the given h. *Uniform for \
         the same cusp*: bisection on the number N of uniform layers (thickness H/N, cut as \
         the planner's uniform mode cuts) until the planner's measured worst cusp \
         (`LayerPlan::max_cusp`, over the same surface samples) is no larger than the \
         adaptive stack's; the cusp is not strictly monotone in N, so this is the \
         bisection's answer, not a proven minimum. *Seconds*: building the MLS surface \
         (normals included) and slicing it, wall clock on 2 cores.",
    );
    let mut rows = vec![
        "| shape | input | cusp δ | h | adaptive layers | achieved cusp | open contours | uniform layers, same cusp | ratio | seconds | seed: δ / h | seed: layers |".to_string(),
        "|---|---|---|---|---|---|---|---|---|---|---|---|".to_string(),
    ];
    for (i, run) in &runs {
        let c = &cases[*i];
        rows.push(format!(
            "| {} | {} | {} | {}{} | {} | {} | {} of {} | {} (cusp {}) | {:.1}× | {:.2} | {} | {} |",
            c.name,
            c.describe,
            fmt(c.cusp),
            fmt(run.surface.h()),
            if c.h.is_none() { " (auto)" } else { "" },
            run.result.layers.len(),
            fmt(run.plan.max_cusp),
            run.result.stats.open_contours,
            run.result.stats.contours,
            run.uniform,
            fmt(run.uniform_cusp),
            run.uniform as Real / run.result.layers.len() as Real,
            run.seconds,
            c.seed_params,
            c.seed_layers.map_or("–".to_string(), |n| n.to_string()),
        ));
    }
    if runs.iter().all(|(i, _)| cases[*i].name != "bunny (m)") {
        rows.push("| bunny | _skipped: bun_zipper.ply absent_ | | | | | | | | | | |".into());
    }
    page.p(rows.join("\n"));

    // Pictures: front views with slicing planes for every shape.
    let (fpath, rel) = page.fig("table3-front-views.svg");
    let footer = format!(
        "{CMD} — front views (points within a thin slab through the axis, projected on the \
         plane of the axis) with the adaptive layer boundaries; parameters as in Table 3."
    );
    let root = SVGBackend::new(&fpath, (1500, 1100)).into_drawing_area();
    let main = canvas(&root, &footer);
    let shown: Vec<&(usize, Run)> = runs
        .iter()
        .filter(|(i, _)| cases[*i].name != "wine glass, seed's h")
        .collect();
    let panels = main.split_evenly((2, shown.len().div_ceil(2).max(1)));
    for ((i, run), area) in shown.iter().zip(panels.iter()) {
        let c = &cases[*i];
        front_view(
            area,
            &format!("{}: {} layers", c.name, run.result.layers.len()),
            run,
            c.axis,
        );
    }
    root.present().unwrap();
    page.image("Table 3: front views with slicing planes", &rel);
    let layers_of = |name: &str| {
        runs.iter()
            .find(|(i, _)| cases[*i].name == name)
            .map_or("–".to_string(), |(_, r)| {
                r.result.layers.len().to_string()
            })
    };
    let open_of = |name: &str| {
        runs.iter()
            .find(|(i, _)| cases[*i].name == name)
            .map_or("–".to_string(), |(_, r)| {
                format!(
                    "{} of {}",
                    r.result.stats.open_contours, r.result.stats.contours
                )
            })
    };
    let h_of = |name: &str| {
        runs.iter()
            .find(|(i, _)| cases[*i].name == name)
            .map_or("–".to_string(), |(_, r)| format!("{:.4}", r.surface.h()))
    };
    page.p(format!(
        "**Against the seed.** Our layer counts are {} (can), {} / {} (wine glass, automatic \
         h / the seed's h), {} / {} (reducer), {} (bunny) against the seed's 61, 87, 98 and \
         130. They are not comparable one to one. The seed's counts come from its own \
         planner (its four printed thickness formulas, two of which do not follow from the \
         geometry: [cusp.md](cusp.md)), layer limits it does not state, and its own data \
         (noisy random samples; the rabbit a 67 038-point Cyberware scan, ours Stanford's \
         35 947-point `bun_zipper`). Ours bound the cusp measured on the MLS samples of every \
         layer (the achieved-cusp column is at most δ) and cap a layer at min(25δ, H/8). \
         That cap matters for the can: its straight wall has no cusp at all, so the 1.6 of \
         wall between the fillets takes layers of H/8 = 0.25, and the layers go to the \
         fillets and caps; the seed's 61 layers for a 2-inch can (0.033 on average) mean a \
         much smaller cap or thickness limited by the noisy curvature. Wine glass: with the \
         seed's 35 109 points our implementation does not keep the 0.05 walls apart \
         (open contours at 30 000 points, accuracy.md (b)), so we sample 150 000 points \
         (automatic h {}). Reducer: the seed's h = 0.035 is below the spacing of 45 326 points \
         on our two-sheet (0.1 thick) reducer, and the MLS breaks up (most contours open, \
         measured in a trial run); it needs about 200 000 points, so the table has h = 0.06 at the \
         seed's count and h = 0.035 at 200 000; at the seed's count even h = 0.06 (1.4 × \
         spacing) leaves {} contours open (gaps of the random sampling), and its rougher \
         surface costs layers ({} against {}). Bunny: with the seed's h scaled to the \
         bunny's height (2.6 × spacing) the ears, thinner than the kernel, leave open \
         contours. The uniform column is the seed's claim that adaptive slicing needs fewer \
         layers for the same surface quality: uniform stacks need more, most where flat faces \
         (caps, the glass's foot and bowl bottom, the torus's top and bottom) force thin \
         layers everywhere; the bunny, with no large flat face and curvature everywhere, \
         gains least.",
        layers_of("can"),
        layers_of("wine glass"),
        layers_of("wine glass, seed's h"),
        layers_of("reducer"),
        layers_of("reducer, seed's h"),
        layers_of("bunny (m)"),
        h_of("wine glass"),
        open_of("reducer"),
        layers_of("reducer"),
        layers_of("reducer, seed's h"),
    ));
}

/// Points within a thin slab through the axis, projected on the plane of the axis and the
/// first in-plane direction, with horizontal lines at the layer boundaries spanning the
/// layer's contours.
fn front_view(area: &DrawingArea<SVGBackend<'_>, Shift>, title: &str, run: &Run, axis: Vec3) {
    // Horizontal direction of the picture: x for the z axis, x for the y axis too.
    let side = Vec3::X;
    let depth = axis.cross(side).normalize();
    let slab = 0.6 * run.surface.spacing().max(0.004 * run.height);
    let pts: Vec<(Real, Real)> = run
        .surface
        .positions()
        .iter()
        .filter(|p| p.dot(depth).abs() <= slab)
        .map(|p| (p.dot(side), p.dot(axis)))
        .collect();
    let bb = bbox2(pts.iter().copied());
    let (w, h) = area.dim_in_pixel();
    let (xr, yr) = equal_ranges(bb.0, bb.1, w - 70, h - 80, 0.08);
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 14))
        .margin(8)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .unwrap();
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x")
        .y_desc(if axis == Vec3::Y {
            "y (build axis)"
        } else {
            "z (build axis)"
        })
        .x_labels(5)
        .y_labels(8)
        .draw()
        .unwrap();
    chart
        .draw_series(
            pts.iter()
                .map(|p| Circle::new(*p, 1, GREEN.mix(0.7).filled())),
        )
        .unwrap();
    for l in &run.result.layers {
        let xs: Vec<Real> = l
            .contours
            .iter()
            .flat_map(|c| c.points.iter().map(|p| p.dot(side)))
            .collect();
        let (x0, x1) = if xs.is_empty() {
            (bb.0.0, bb.0.1)
        } else {
            min_max(&xs)
        };
        for y in [l.bottom, l.top] {
            chart
                .draw_series(LineSeries::new(
                    [(x0, y), (x1, y)],
                    BLACK.mix(0.8).stroke_width(1),
                ))
                .unwrap();
        }
    }
}

fn fig12(page: &mut Page, run: &Run, case: &Case) {
    let shape = RevolvedShape::wine_glass();
    page.p(format!(
        "Wine glass: `RevolvedShape::wine_glass()` (1.5 × 1.5 × 2.0, walls 0.05, stem radius \
         0.06), {}, automatic h = {:.4}, cusp δ = {} (the seed's), excess containment, \
         δs = δ/2, layer limits [δ/4, min(25δ, H/8)]: **{} layers** (the seed: 87), achieved \
         cusp {} on the planner's samples, {} of {} contours open, {:.1} s. For each layer: \
         its thickness d, and the angle θ between the surface normal and the horizontal \
         plane and the vertical curvature k of the sample that limits it (the one with the \
         smallest admissible thickness, `LayerDiagnostics::limiting_sample`), from the MLS \
         surface and from the exact profile at the nearest profile point.",
        case.describe,
        run.surface.h(),
        case.cusp,
        run.result.layers.len(),
        fmt(run.plan.max_cusp),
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
    let (lmin, lmax) = cli_layer_limits(case.cusp, run.height);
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
    let main = canvas(&root, &footer);
    let (left, right) = main.split_horizontally(560);
    front_view(
        &left,
        &format!("front view, {} layers", run.result.layers.len()),
        run,
        Vec3::Z,
    );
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
            .build_cartesian_2d(zr.0..zr.1, (lo - pad)..(hi + pad))
            .unwrap();
        chart
            .configure_mesh()
            .x_desc("z")
            .y_desc(*ylab)
            .draw()
            .unwrap();
        if *ylab == "d" {
            let mut step = Vec::new();
            for l in &run.plan.layers {
                step.push((l.bottom, l.thickness()));
                step.push((l.top, l.thickness()));
            }
            chart
                .draw_series(LineSeries::new(step, DARK_RED.stroke_width(2)))
                .unwrap();
        } else {
            if let Some(e) = exact {
                chart
                    .draw_series(
                        rows.iter().filter(|r| e(r).is_finite()).map(|r| {
                            Circle::new((r.z, e(r).clamp(lo, hi)), 4, BLACK.stroke_width(1))
                        }),
                    )
                    .unwrap()
                    .label("exact profile")
                    .legend(|(x, y)| Circle::new((x + 10, y), 4, BLACK.stroke_width(1)));
            }
            chart
                .draw_series(
                    rows.iter()
                        .filter(|r| get(r).is_finite())
                        .map(|r| Circle::new((r.z, get(r).clamp(lo, hi)), 3, DARK_BLUE.filled())),
                )
                .unwrap()
                .label("MLS sample")
                .legend(|(x, y)| Circle::new((x + 10, y), 3, DARK_BLUE.filled()));
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::LowerMiddle)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .unwrap();
        }
    }
    root.present().unwrap();
    page.image("Fig. 12: the wine glass sliced adaptively", &rel);
    page.p(
        "**Reading it.** As in the seed's Fig. 12(b), the layers are thin where |θ| is large \
         (near-horizontal surface: the foot's top, the bowl's bottom, the rim) or |k| is large \
         (the fillets of the foot, stem and bowl), and thick on the steep, nearly straight \
         walls of the bowl and stem. The seed plots θ and k of its profile at each height; a \
         height of the glass crosses several profile points (outer wall, inner wall, stem), \
         so we plot those of the point that set each layer's thickness.",
    );
}
