//! The real Stanford bunny: closed contours away from the scan's holes, distance to the
//! reconstruction mesh. Skipped (with a message) when the data is absent.

use mls_core::{MlsSurface, Real, SurfaceOptions, Vec3};
use slicer_cli::{Silent, SliceResult, SliceSettings, slice};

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

#[test]
fn bunny_contours_lie_near_the_mesh() {
    let Some(path) = bunny_path() else {
        eprintln!("skipped: the bunny data ({BUNNY_DATA}) is absent");
        return;
    };
    let (result, surface) = slice_bunny(&path).unwrap();
    let mesh = Mesh::read_ascii_ply(&path).unwrap();
    let mut d: Vec<Real> = result
        .layers
        .iter()
        .flat_map(|l| l.contours.iter().flat_map(|c| c.points.iter()))
        .map(|p| mesh.distance(*p))
        .collect();
    d.sort_by(Real::total_cmp);
    let (max, median, p95) = (d[d.len() - 1], quantile(&d, 0.5), quantile(&d, 0.95));
    println!(
        "{} points, h {:.4e}: max {max:.4e}, median {median:.4e}, 95th {p95:.4e}",
        d.len(),
        surface.h()
    );
    // Measured (docs/accuracy.md): max 4.63e-3 (≈ 0.9 h, at the base's holes), median
    // 4.3e-4, 95th percentile 2.45e-3.
    assert!(max < 5e-3, "max distance to the mesh {max}");
    assert!(median < 6e-4, "median distance to the mesh {median}");
    assert!(p95 < 3e-3, "95th percentile distance to the mesh {p95}");
}
