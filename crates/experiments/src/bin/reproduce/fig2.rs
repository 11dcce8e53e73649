//! Fig. 2: projection with a large and a small band against MLS intersection, on the
//! Stanford bunny, measured against the reconstruction mesh.

use mls_core::{MlsSurface, Real, SurfaceOptions, Vec3};
use mls_slicer::SliceSettings;
use mls_slicer::{Contour, projection_contours};
use mlsslice_experiments::{Mesh, bunny_path, cloud_seeds, quantile, read_ascii_triangles};
use plotters::prelude::*;

use crate::CMD;
use crate::page::Page;
use crate::plot::{DARK_BLUE, DARK_RED, FONT, GREY, bbox2, canvas, equal_ranges};
use crate::section::{all_points, section};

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

pub(crate) fn run(page: &mut Page) -> anyhow::Result<()> {
    page.p("## Fig. 2: projection slicing against MLS slicing (the Stanford bunny)");
    let Some(path) = bunny_path() else {
        page.p(
            "_Skipped: /work/shared/data/real/stanford_bunny/reconstruction/bun_zipper.ply \
             is absent._",
        );
        return Ok(());
    };
    const Y0: Real = 0.12;
    let cloud = mls_core::read_cloud(&path)?;
    let n_in = cloud.positions.len();
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default())?;
    let tris = read_ascii_triangles(&path)?;
    let mesh = Mesh::new(tris.clone());
    let axis = Vec3::Y;
    let (lo, hi) = surface
        .positions()
        .iter()
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.y), hi.max(p.y))
        });
    // A tenth of the CLI's default chord (δ/2 with δ = 0.5% of the height), so the MLS
    // contour is denser than the input points: the seed's upsampling.
    let cli_chord = SliceSettings::default()
        .with_axis(axis)
        .resolve_for(hi - lo, 1.0)?
        .contour
        .chord;
    let chord = 0.1 * cli_chord;
    let spacing = surface.spacing();
    let (frame, mls) = section(&surface, axis, Y0, chord);
    let seeds = cloud_seeds(&surface, axis);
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
    let main = canvas(&root, &footer)?;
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
                .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc("x (m)")
                .y_desc("z (m)")
                .x_labels(5)
                .y_labels(5)
                .draw()?;
            let inside = |p: &Vec3| {
                let (x, y) = xy(*p);
                x >= xr.0 && x <= xr.1 && y >= yr.0 && y <= yr.1
            };
            chart.draw_series(
                section_segs
                    .iter()
                    .filter(|(a, b)| inside(a) && inside(b))
                    .map(|(a, b)| PathElement::new(vec![xy(*a), xy(*b)], GREY.stroke_width(2))),
            )?;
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
                    chart.draw_series(
                        line.windows(2)
                            .filter(|w| inside(&w[0]) && inside(&w[1]))
                            .map(|w| {
                                PathElement::new(
                                    vec![xy(w[0]), xy(w[1])],
                                    color.mix(0.6).stroke_width(1),
                                )
                            }),
                    )?;
                }
                chart.draw_series(
                    c.points
                        .iter()
                        .filter(|p| inside(p))
                        .map(|p| Circle::new(xy(*p), dot, color.filled())),
                )?;
            }
            if row == 0 {
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(zbox.0.0, zbox.1.0), (zbox.0.1, zbox.1.1)],
                    BLACK.stroke_width(1),
                )))?;
            }
        }
    }
    root.present()?;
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
         is the MLS's smoothing of the scan over h = 2.5 × spacing, largest at the sharp \
         bends (the zoom; APSS, the default, fits spheres and keeps a bend's size, where \
         Amenta–Kil's plane fits round it by about h²κ/2). The seed shows \
         the three point sets only; the distances are ours. The reference mesh is the \
         reconstruction of the same scan, not the physical bunny, so distances of ~0.1 mm \
         are at the mesh's own resolution.",
    );
    Ok(())
}
