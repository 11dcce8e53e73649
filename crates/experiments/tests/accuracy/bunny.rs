//! The real Stanford bunny: closed contours away from the scan's holes, distance to the
//! reconstruction mesh. Skipped (with a message) when the data is absent.

use mls_core::{MlsSurface, Real, SurfaceOptions, Vec3};
use mls_slicer::{Silent, SliceResult, SliceSettings, slice};

use mlsslice_experiments::{BUNNY_DATA, BUNNY_HOLE_BANDS, Mesh, bunny_path, quantile};

/// Slices the bunny as `mlsslice slice bun_zipper.ply --axis 0,1,0` does by default.
fn slice_bunny(path: &std::path::Path) -> anyhow::Result<(SliceResult, MlsSurface)> {
    let cloud = mls_core::read_cloud(path)?;
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default())?;
    let opts = SliceSettings::default()
        .with_axis(Vec3::Y)
        .resolve(&surface)?;
    let (result, _) = slice(&surface, &opts, &Silent)?;
    Ok((result, surface))
}

/// Every slice through the body gives closed loops except where the scan has holes. A
/// hole's influence reaches h beyond its rim (the Gaussian weights of the missing points
/// are missing there too), so the bands are widened by h. Regression: at h = 4 × spacing
/// 34 contours were open, 20 of them on the thin ears; at 3 × spacing with fixed normal
/// smoothing 9; the automatic smoothing and h = 2.5 × spacing leave none.
#[test]
fn bunny_contours_away_from_the_holes_are_closed() {
    let Some(path) = bunny_path() else {
        eprintln!("skipped: the bunny data ({BUNNY_DATA}) is absent");
        return;
    };
    let (result, surface) = slice_bunny(&path).unwrap();
    let h = surface.h();
    let open: Vec<Real> = result
        .layers
        .iter()
        .flat_map(|l| {
            l.contours
                .iter()
                .filter(|c| !c.closed)
                .map(move |_| l.slice_height)
        })
        .filter(|y| {
            !BUNNY_HOLE_BANDS
                .iter()
                .any(|&(a, b)| *y >= a - h && *y <= b + h)
        })
        .collect();
    assert!(
        open.is_empty(),
        "{} open contours farther than h = {h:.2e} from the hole bands, at y = {open:?}",
        open.len()
    );
    // And the bands do hold open contours: the scan's holes are reported, not papered over.
    let in_bands = result
        .layers
        .iter()
        .filter(|l| {
            BUNNY_HOLE_BANDS
                .iter()
                .any(|&(a, b)| l.slice_height >= a && l.slice_height <= b)
        })
        .flat_map(|l| &l.contours)
        .filter(|c| !c.closed)
        .count();
    assert!(in_bands > 0, "no open contour across the base's holes");
}

/// The bunny sliced with the defaults, every contour point's distance to the mesh: all,
/// and away from the holes (layers farther than 3.2 mm, the classic h, from the hole
/// bands), each sorted.
#[allow(clippy::unwrap_used)] // a test helper: a failure fails the test
fn bunny_mesh_distances() -> Option<(Vec<Real>, Vec<Real>)> {
    let Some(path) = bunny_path() else {
        eprintln!("skipped: the bunny data ({BUNNY_DATA}) is absent");
        return None;
    };
    let (result, surface) = slice_bunny(&path).unwrap();
    let mesh = Mesh::read_ascii_ply(&path).unwrap();
    let margin = 3.233e-3;
    let (mut all, mut away) = (Vec::new(), Vec::new());
    for l in &result.layers {
        let near_holes = BUNNY_HOLE_BANDS
            .iter()
            .any(|&(a, b)| l.slice_height >= a - margin && l.slice_height <= b + margin);
        for p in l.contours.iter().flat_map(|c| c.points.iter()) {
            let d = mesh.distance(*p);
            all.push(d);
            if !near_holes {
                away.push(d);
            }
        }
    }
    all.sort_by(Real::total_cmp);
    away.sort_by(Real::total_cmp);
    println!(
        "{} points, h {:.4e}: max {:.4e}; away from the holes max {:.4e}, 95th {:.4e}, \
         median {:.4e}",
        all.len(),
        surface.h(),
        all[all.len() - 1],
        away[away.len() - 1],
        quantile(&away, 0.95),
        quantile(&away, 0.5)
    );
    Some((all, away))
}

/// Issue 14's targets away from the holes with the defaults (APSS, the noise-driven h,
/// contours ending at the data's edge): at most 0.8 mm, 95th percentile at most 0.35 mm.
/// Measured: 0.66 mm, 0.27 mm, median 0.055 mm (Amenta–Kil with 2.5 × spacing, the
/// earlier default: 1.34, 0.51 and 0.19 mm).
#[test]
fn bunny_contours_lie_near_the_mesh() {
    let Some((_, away)) = bunny_mesh_distances() else {
        return;
    };
    let (away_max, away_p95) = (away[away.len() - 1], quantile(&away, 0.95));
    assert!(away_max <= 0.8e-3, "away from the holes: max {away_max}");
    assert!(
        away_p95 <= 0.35e-3,
        "away from the holes: 95th percentile {away_p95}"
    );
}

/// Issue 14's target everywhere: every contour point within 1.3 mm (one spacing) of the
/// mesh, the layers by the base's holes included. Measured: 1.268 mm, where a contour ends
/// at the data's edge by a hole (1.348 mm when the march placed vertices in the sampling's
/// gaps, where the surface bulges off the scan; 2.89 mm with the earlier default).
#[test]
fn bunny_contours_lie_within_a_spacing_of_the_mesh_everywhere() {
    let Some((all, _)) = bunny_mesh_distances() else {
        return;
    };
    let max = all[all.len() - 1];
    assert!(max <= 1.3e-3, "max distance to the mesh {max}");
}

/// Contours stop where the scan does, and cross the sampling's gaps with one chord:
/// every contour point lies within a spacing of an input point. Measured: 0.99 spacings at
/// most (before the gaps were bridged, 8 of 4 674 points beyond, up to 1.50; without the
/// data edge, `--data-edge off`, 163 of 4 730, up to 2.6 spacings, across the base's holes).
#[test]
fn bunny_contours_stay_on_the_data() {
    let Some(path) = bunny_path() else {
        eprintln!("skipped: the bunny data ({BUNNY_DATA}) is absent");
        return;
    };
    let (result, surface) = slice_bunny(&path).unwrap();
    let spacing = surface.spacing();
    let d: Vec<Real> = result
        .layers
        .iter()
        .flat_map(|l| l.contours.iter().flat_map(|c| c.points.iter()))
        .map(|p| surface.index().nearest(*p).dist2.sqrt() / spacing)
        .collect();
    let beyond = d.iter().filter(|x| **x > 1.0).count();
    let farthest = d.iter().copied().fold(0.0, Real::max);
    assert!(
        beyond == 0,
        "{beyond} of {} contour points farther than a spacing from the data (the farthest \
         {farthest:.2} spacings)",
        d.len()
    );
}
