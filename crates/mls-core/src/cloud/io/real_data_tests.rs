//! Every real scan in the shared data set loads, with the counts and boxes its README gives.
//! Skipped (with a message) where the data set is absent.

use std::path::PathBuf;

use super::read_cloud;

#[allow(
    clippy::print_stdout,
    reason = "tells the test runner why a test is skipped"
)]
fn data_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/real"
    ));
    if dir.is_dir() {
        Some(dir)
    } else {
        println!("skipped: real data set not found at {}", dir.display());
        None
    }
}

/// (file, points, has normals, bbox min, bbox max or `None` when the README gives none).
type Case = (&'static str, usize, bool, Option<([f64; 3], [f64; 3])>);

const CASES: &[Case] = &[
    (
        "stanford_bunny/reconstruction/bun_zipper.ply",
        35_947,
        false,
        Some(([-0.09469, 0.03299, -0.06187], [0.06101, 0.18732, 0.05880])),
    ),
    (
        "stanford_bunny/reconstruction/bun_zipper_res2.ply",
        8_171,
        false,
        None,
    ),
    (
        "stanford_bunny/reconstruction/bun_zipper_res3.ply",
        1_889,
        false,
        None,
    ),
    (
        "stanford_bunny/reconstruction/bun_zipper_res4.ply",
        453,
        false,
        None,
    ),
    (
        "stanford_bunny/range_scans/bun000.ply",
        40_256,
        false,
        Some(([-0.0948, 0.0357, -0.0587], [0.0610, 0.1879, 0.0587])),
    ),
    ("stanford_bunny/range_scans/bun045.ply", 40_097, false, None),
    ("stanford_bunny/range_scans/bun090.ply", 30_379, false, None),
    ("stanford_bunny/range_scans/bun180.ply", 40_251, false, None),
    ("stanford_bunny/range_scans/bun270.ply", 31_701, false, None),
    ("stanford_bunny/range_scans/bun315.ply", 35_336, false, None),
    ("stanford_bunny/range_scans/chin.ply", 37_738, false, None),
    (
        "stanford_bunny/range_scans/ear_back.ply",
        32_193,
        false,
        None,
    ),
    ("stanford_bunny/range_scans/top2.ply", 38_298, false, None),
    ("stanford_bunny/range_scans/top3.ply", 36_023, false, None),
    (
        "pcl_bunny_pcd/bunny.pcd",
        397,
        false,
        Some(([-0.0939, 0.0374, -0.0550], [0.0596, 0.1845, 0.0578])),
    ),
    (
        "pcl_bunny_pcd/bun0.pcd",
        397,
        true,
        Some(([-0.0939, 0.0374, -0.0550], [0.0596, 0.1845, 0.0578])),
    ),
    ("pcl_bunny_pcd/bun4.pcd", 361, false, None),
    ("pcl_bunny_pcd/bun01.pcd", 200, false, None),
];

#[test]
fn every_real_file_loads_with_its_documented_count_and_box() {
    let Some(dir) = data_dir() else { return };
    for &(name, points, normals, bbox) in CASES {
        let path = dir.join(name);
        let mut cloud = read_cloud(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(cloud.len(), points, "{name}");
        assert_eq!(cloud.normals.is_some(), normals, "{name}");
        let b = cloud.bbox().unwrap();
        // Every bunny file is about 15 cm across, in the same frame region.
        assert!(b.diagonal() > 0.05 && b.diagonal() < 0.5, "{name}: {b:?}");
        if let Some((min, max)) = bbox {
            // The README rounds to 4–5 digits.
            let tol = 6e-5;
            for axis in 0..3 {
                assert!((b.min[axis] - min[axis]).abs() < tol, "{name} min {b:?}");
                assert!((b.max[axis] - max[axis]).abs() < tol, "{name} max {b:?}");
            }
        }
        cloud.validate(3).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn every_file_in_the_data_set_is_covered() {
    let Some(dir) = data_dir() else { return };
    let mut on_disk = Vec::new();
    for sub in [
        "stanford_bunny/reconstruction",
        "stanford_bunny/range_scans",
        "pcl_bunny_pcd",
    ] {
        for entry in std::fs::read_dir(dir.join(sub)).unwrap() {
            let path = entry.unwrap().path();
            let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
            if ext == "ply" || ext == "pcd" {
                on_disk.push(format!(
                    "{sub}/{}",
                    path.file_name().unwrap().to_string_lossy()
                ));
            }
        }
    }
    on_disk.sort();
    let mut listed: Vec<String> = CASES.iter().map(|c| c.0.to_string()).collect();
    listed.sort();
    assert_eq!(on_disk, listed);
}

#[test]
fn bun0_normals_are_unit_and_match_bunny_positions() {
    let Some(dir) = data_dir() else { return };
    let with = read_cloud(&dir.join("pcl_bunny_pcd/bun0.pcd")).unwrap();
    let without = read_cloud(&dir.join("pcl_bunny_pcd/bunny.pcd")).unwrap();
    for (a, b) in with.positions.iter().zip(&without.positions) {
        assert!((*a - *b).length() < 1e-6);
    }
    for n in with.normals.as_ref().unwrap() {
        assert!((n.length() - 1.0).abs() < 1e-5, "{n}");
    }
}

/// Parse speed of the largest file (3 MB ascii PLY); run with `--nocapture` to see it.
/// The bound is loose so that unoptimised builds pass; optimised builds take ~10–20 ms.
#[test]
#[allow(clippy::print_stdout, reason = "reports the measured time")]
fn bun_zipper_parses_fast() {
    let Some(dir) = data_dir() else { return };
    let path = dir.join("stanford_bunny/reconstruction/bun_zipper.ply");
    let mut best = std::time::Duration::MAX;
    for _ in 0..5 {
        let start = std::time::Instant::now();
        let cloud = read_cloud(&path).unwrap();
        best = best.min(start.elapsed());
        assert_eq!(cloud.len(), 35_947);
    }
    println!(
        "bun_zipper.ply: best of 5 reads {:.2} ms",
        best.as_secs_f64() * 1e3
    );
    assert!(best.as_secs_f64() < 1.0, "{best:?}");
}
