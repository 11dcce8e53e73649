//! The bunny's raw range scans merged by `bun.conf` (the `.conf` reader's quaternion
//! convention, and slicing a noisy, overlapping, misregistered cloud), against the
//! reconstruction mesh `bun_zipper.ply`. Skipped (with a message) when the data is absent.
//! Full figures: `cargo run --release -p mlsslice-experiments --bin scans`
//! (docs/reliability.md).

use mls_core::{Real, Vec3};
use mlsslice_experiments::{
    BUNNY_DATA, BUNNY_HOLE_BANDS, CliRun, Mesh, bunny_conf_path, bunny_path, quantile,
    slice_as_cli, write_conjugated_conf,
};

/// Distances are searched up to 10 mm (a misaligned scan is farther; see `distance_within`).
const CAP: Real = 0.01;

fn sorted_distances(mesh: &Mesh, pts: impl Iterator<Item = Vec3>) -> Vec<Real> {
    let mut d: Vec<Real> = pts.map(|p| mesh.distance_within(p, CAP)).collect();
    d.sort_by(Real::total_cmp);
    d
}

/// Every scan, moved by its `bmesh` line, lands on the mesh (which is in bun000's frame).
/// Measured (every point, binary `scans`): per-scan medians 0.047–0.073 mm, 95th
/// percentiles 0.25–0.40 mm; all points 0.064 / 0.323 mm. With the other quaternion
/// convention (R(q)·p + t) the medians of 7 scans are beyond 10 mm, so a bound of 0.15 mm
/// per scan catches it on any of them. Every 4th point is measured here.
#[test]
fn merged_range_scans_lie_on_the_bunny_mesh() {
    let (Some(conf), Some(mesh_path)) = (bunny_conf_path(), bunny_path()) else {
        eprintln!("skipped: the bunny range scans or bun_zipper.ply ({BUNNY_DATA}) are absent");
        return;
    };
    let merged = mls_core::read_cloud(&conf).unwrap();
    assert_eq!(merged.len(), 362_272, "the ten scans' points");
    let mesh = Mesh::read_ascii_ply(&mesh_path).unwrap();
    let dir = conf.parent().unwrap();
    let mut start = 0;
    for name in [
        "bun000.ply",
        "bun045.ply",
        "bun090.ply",
        "bun180.ply",
        "bun270.ply",
        "top2.ply",
        "top3.ply",
        "bun315.ply",
        "chin.ply",
        "ear_back.ply",
    ] {
        let n = mls_core::read_cloud(&dir.join(name)).unwrap().len();
        let d = sorted_distances(
            &mesh,
            merged.positions[start..start + n]
                .iter()
                .step_by(4)
                .copied(),
        );
        let (median, p95) = (quantile(&d, 0.5), quantile(&d, 0.95));
        assert!(
            median < 1.5e-4 && p95 < 6e-4,
            "{name}: median {median:.2e}, 95th percentile {p95:.2e} m from the mesh"
        );
        start += n;
    }
    let d = sorted_distances(&mesh, merged.positions.iter().step_by(4).copied());
    let (median, p95) = (quantile(&d, 0.5), quantile(&d, 0.95));
    assert!(
        median < 1e-4 && p95 < 5e-4,
        "median {median:.2e}, 95th {p95:.2e}"
    );

    // The bounds tell the conventions apart: the same file with every quaternion
    // conjugated (R(q)·p + t) puts the merged median beyond 5 mm (measured: ≥ 10 mm).
    let tmp = tempfile::tempdir().unwrap();
    let wrong = tmp.path().join("conjugated.conf");
    write_conjugated_conf(&conf, &wrong).unwrap();
    let other = mls_core::read_cloud(&wrong).unwrap();
    let d = sorted_distances(&mesh, other.positions.iter().step_by(16).copied());
    assert!(
        quantile(&d, 0.5) > 5e-3,
        "the conjugated convention is as close: median {:.2e}",
        quantile(&d, 0.5)
    );
}

/// `mlsslice slice bun.conf --axis 0,1,0` with the defaults (APSS, the noise-driven h:
/// 1.47 mm, contours ending at the data's edge). Measured (docs/accuracy.md (d)): 88
/// layers, 142 contours of which 116 closed (82%); contour points at a median 0.037 mm,
/// 95th percentile 0.162 mm, max 0.73 mm from the mesh (issue 14's target: max ≤ 1 mm;
/// its median target of 0.02 mm is missed: the scans' points lie a median 0.014 mm
/// outside the mesh, and a surface that keeps curved parts' size follows them). Bounds:
/// ≥ 70% closed, at most 7% of the contours open away from the holes (measured: 8 at
/// the earlier heights, 9 since the layers follow the cusp measured on the surface, a
/// false data edge on the noisy overlaps), median < 0.05 mm, 95th < 0.25 mm, max ≤ 1 mm.
#[test]
fn merged_range_scans_slice_into_closed_contours_on_the_mesh() {
    let (Some(conf), Some(mesh_path)) = (bunny_conf_path(), bunny_path()) else {
        eprintln!("skipped: the bunny range scans or bun_zipper.ply ({BUNNY_DATA}) are absent");
        return;
    };
    let result = slice_as_cli(&conf, Vec3::Y, &CliRun::default()).unwrap();
    let json = serde_json::to_value(&result).unwrap();
    let h = json["params"]["h"].as_f64().unwrap();
    let (mut contours, mut open, mut open_elsewhere) = (0usize, 0usize, Vec::new());
    let mut pts = Vec::new();
    for l in json["layers"].as_array().unwrap() {
        let y = l["slice_height"].as_f64().unwrap();
        for c in l["contours"].as_array().unwrap() {
            contours += 1;
            if !c["closed"].as_bool().unwrap() {
                open += 1;
                if !BUNNY_HOLE_BANDS
                    .iter()
                    .any(|&(a, b)| y >= a - h && y <= b + h)
                {
                    open_elsewhere.push(y);
                }
            }
            for p in c["points"].as_array().unwrap() {
                let v: Vec<Real> = p
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect();
                pts.push(Vec3::new(v[0], v[1], v[2]));
            }
        }
    }
    assert!(contours > 50, "only {contours} contours");
    let closed = contours - open;
    assert!(
        closed as Real >= 0.7 * contours as Real,
        "{closed} of {contours} contours closed"
    );
    println!(
        "{contours} contours, {open} open, {} away from the base's holes",
        open_elsewhere.len()
    );
    assert!(
        open_elsewhere.len() as Real <= 0.07 * contours as Real,
        "{} open contours of {contours} away from the base's holes, at y = {open_elsewhere:?}",
        open_elsewhere.len()
    );
    let mesh = Mesh::read_ascii_ply(&mesh_path).unwrap();
    let d = sorted_distances(&mesh, pts.into_iter());
    let (median, p95, max) = (quantile(&d, 0.5), quantile(&d, 0.95), d[d.len() - 1]);
    assert!(
        median < 5e-5 && p95 < 2.5e-4 && max <= 1e-3,
        "contour points from the mesh: median {median:.2e}, 95th {p95:.2e}, max {max:.2e} m"
    );
}
