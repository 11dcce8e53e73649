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

/// Issue 14's targets with the defaults (APSS, the noise-driven h, contours ending at the
/// data's edge): every contour point within 1.3 mm (one spacing) of the mesh; away from
/// the holes (layers farther than 3.2 mm, the classic h, from the hole bands) at most
/// 0.8 mm, 95th percentile at most 0.35 mm. Measured (docs/accuracy.md (c)): 1.26 mm;
/// 0.73 mm, 0.26 mm, median 0.055 mm (Amenta–Kil with 2.5 × spacing, the earlier
/// default: 2.89 mm; 1.34, 0.51 and 0.19 mm).
#[test]
fn bunny_contours_lie_near_the_mesh() {
    let Some(path) = bunny_path() else {
        eprintln!("skipped: the bunny data ({BUNNY_DATA}) is absent");
        return;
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
    let max = all[all.len() - 1];
    let (away_max, away_p95) = (away[away.len() - 1], quantile(&away, 0.95));
    println!(
        "{} points, h {:.4e}: max {max:.4e}; away from the holes max {away_max:.4e}, 95th \
         {away_p95:.4e}, median {:.4e}",
        all.len(),
        surface.h(),
        quantile(&away, 0.5)
    );
    assert!(max <= 1.3e-3, "max distance to the mesh {max}");
    assert!(away_max <= 0.8e-3, "away from the holes: max {away_max}");
    assert!(
        away_p95 <= 0.35e-3,
        "away from the holes: 95th percentile {away_p95}"
    );
}

/// Contours stop where the scan does: every contour point lies within a spacing of an
/// input point but where a contour crosses a gap of the sampling (no point farther than
/// two spacings). Measured: 4 of 4574 points beyond one spacing; without the data edge
/// (`--data-edge off`), 163 of 4730, up to 2.6 spacings (across the base's holes).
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
        beyond * 500 <= d.len(),
        "{beyond} of {} contour points farther than a spacing from the data",
        d.len()
    );
    assert!(
        farthest <= 2.0,
        "a contour point {farthest:.2} spacings from the data"
    );
}
