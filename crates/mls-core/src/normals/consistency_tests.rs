//! The check of given normals: flipped normals are found and fixed, clean clouds and the
//! two sides of a thin wall are left alone, and the check stays one bounded k-NN pass.

use super::consistency::{CHECK_NEIGHBORS, MAX_CHECKED_POINTS, disagreement};
use crate::cloud::PointCloud;
use crate::error::MlsError;
use crate::math::{Real, Vec3};
use crate::spatial::SpatialIndex;
use crate::synth::{self, Sampling};
use crate::{Limits, MlsSurface, SurfaceOptions};

fn flipped_every_other(n: usize) -> PointCloud {
    let mut cloud = synth::sphere(n, 1.0, Sampling::QuasiUniform);
    if let Some(normals) = &mut cloud.normals {
        for normal in normals.iter_mut().step_by(2) {
            *normal = -*normal;
        }
    }
    cloud
}

/// Two parallel square sheets `gap` apart (z = 0 facing −z, z = gap facing +z): the two
/// sides of a thin wall with outward normals, on a grid of spacing 1.
fn thin_wall(side: usize, gap: Real) -> PointCloud {
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    for i in 0..side {
        for j in 0..side {
            #[allow(clippy::cast_precision_loss)]
            let (x, y) = (i as Real, j as Real);
            positions.push(Vec3::new(x, y, 0.0));
            normals.push(-Vec3::Z);
            // The other side shifted by half a spacing, as two scans would be.
            positions.push(Vec3::new(x + 0.5, y + 0.5, gap));
            normals.push(Vec3::Z);
        }
    }
    PointCloud::with_normals(positions, normals).unwrap()
}

fn fraction(cloud: &PointCloud) -> Real {
    let index = SpatialIndex::new(&cloud.positions).unwrap();
    disagreement(&cloud.positions, cloud.normals.as_ref().unwrap(), &index).0
}

#[test]
fn flipped_normals_are_measured_and_clean_ones_are_not() {
    let flipped = fraction(&flipped_every_other(3000));
    assert!(flipped > 0.3, "{flipped}");
    let clean = fraction(&synth::sphere(3000, 1.0, Sampling::QuasiUniform));
    assert!(clean < 0.01, "{clean}");
    // Thin walls down to a fifth of the spacing: the sides face away from each other.
    for gap in [2.0, 1.0, 0.5, 0.2] {
        let wall = fraction(&thin_wall(40, gap));
        assert!(wall < 0.02, "gap {gap}: {wall}");
    }
    // The same wall with its normals facing into it is inconsistent.
    let mut inward = thin_wall(40, 0.5);
    if let Some(normals) = &mut inward.normals {
        for n in normals.iter_mut() {
            *n = -*n;
        }
    }
    assert!(fraction(&inward) > 0.2, "{}", fraction(&inward));
}

#[test]
fn a_flipped_sphere_is_reoriented_and_its_surface_works() {
    let cloud = flipped_every_other(3000);
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default()).unwrap();
    let report = surface.normals_reoriented().expect("the flips are found");
    assert!(report.disagreeing > 0.3, "{report:?}");
    assert!(report.flipped >= 1400, "{report:?}");
    let message = report.message();
    assert!(
        message.contains("inconsistent") && message.contains("--recompute-normals"),
        "{message}"
    );
    // Every normal points outward now.
    let outward = surface
        .positions()
        .iter()
        .zip(surface.point_normals())
        .filter(|(p, n)| p.dot(**n) > 0.9)
        .count();
    assert_eq!(outward, surface.positions().len());
    // And the surface is the sphere.
    let p = surface.project(Vec3::new(0.3, 0.2, 1.1)).unwrap();
    assert!(
        (p.point.length() - 1.0).abs() < 1e-6,
        "{}",
        p.point.length()
    );
    let p = surface.project(Vec3::new(-0.5, 0.4, -0.3)).unwrap();
    assert!(
        (p.point.length() - 1.0).abs() < 1e-6,
        "{}",
        p.point.length()
    );
}

#[test]
fn clean_clouds_and_thin_walls_are_not_reoriented() {
    let surface = MlsSurface::new(
        synth::sphere(3000, 1.0, Sampling::QuasiUniform),
        &SurfaceOptions::default(),
    )
    .unwrap();
    assert_eq!(surface.normals_reoriented(), None);
    let wall = MlsSurface::new(thin_wall(30, 0.5), &SurfaceOptions::default().with_h(1.5)).unwrap();
    assert_eq!(wall.normals_reoriented(), None);
    // Checking can be turned off.
    let surface = MlsSurface::new(
        flipped_every_other(500),
        &SurfaceOptions::default().with_check_normals(false),
    )
    .unwrap();
    assert_eq!(surface.normals_reoriented(), None);
}

#[test]
fn the_check_is_one_bounded_knn_pass() {
    // 200 000 points: at most MAX_CHECKED_POINTS of them look at CHECK_NEIGHBORS each.
    let cloud = synth::sphere(200_000, 1.0, Sampling::QuasiUniform);
    let index = SpatialIndex::new(&cloud.positions).unwrap();
    let started = std::time::Instant::now();
    let (fraction, pairs) = disagreement(&cloud.positions, cloud.normals.as_ref().unwrap(), &index);
    let seconds = started.elapsed().as_secs_f64();
    assert!(fraction < 0.01);
    assert!(pairs <= MAX_CHECKED_POINTS * CHECK_NEIGHBORS, "{pairs}");
    assert!(pairs >= MAX_CHECKED_POINTS * CHECK_NEIGHBORS / 2, "{pairs}");
    // Generous: a few hundred milliseconds even on a loaded 2-core machine.
    assert!(seconds < 5.0, "{seconds} s");
}

#[test]
fn absurd_normal_neighbour_counts_are_refused_before_allocating() {
    let mut cloud = synth::sphere(3000, 1.0, Sampling::QuasiUniform);
    cloud.normals = None;
    // 10⁹ neighbours used to allocate 16 GB.
    let mut opts = SurfaceOptions {
        normal_neighbors: 1_000_000_000,
        ..SurfaceOptions::default()
    };
    let err = MlsSurface::new(cloud.clone(), &opts).unwrap_err();
    assert!(
        matches!(
            err,
            MlsError::InvalidParameter {
                name: "normal_neighbors",
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("only 2999 other points"), "{err}");
    // Within the cloud, but over the memory budget: 3000 × 2000 × 16 bytes = 96 MB.
    opts.normal_neighbors = 2000;
    let err = MlsSurface::new(
        cloud,
        &opts.with_limits(Limits::UNLIMITED.with_max_memory(1 << 20)),
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            MlsError::InvalidParameter {
                name: "normal_neighbors",
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("--max-memory"), "{err}");
    // A small cloud still gets the default 16 (it gives fewer).
    let mut small = synth::sphere(12, 1.0, Sampling::QuasiUniform);
    small.normals = None;
    let _ = MlsSurface::new(small, &SurfaceOptions::default().with_h(0.8));
}

/// The bunny's normals (PCL's, and ours computed by PCA + MST, thin ears included) are
/// consistent: the check leaves real scans alone. Skipped where the data set is absent.
#[test]
#[allow(clippy::print_stdout, reason = "reports the measured fractions")]
fn the_bunny_is_not_flagged() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/real");
    if !dir.exists() {
        println!("skipped: real data set not found at {}", dir.display());
        return;
    }
    let pcl = crate::read_cloud(&dir.join("pcl_bunny_pcd/bun0.pcd")).unwrap();
    let pcl_fraction = fraction(&pcl);
    let zipper =
        crate::read_cloud(&dir.join("stanford_bunny/reconstruction/bun_zipper.ply")).unwrap();
    let surface = MlsSurface::new(zipper, &SurfaceOptions::default()).unwrap();
    let computed = PointCloud::with_normals(
        surface.positions().to_vec(),
        surface.point_normals().to_vec(),
    )
    .unwrap();
    let computed_fraction = fraction(&computed);
    println!("bunny: PCL normals {pcl_fraction:.4}, computed {computed_fraction:.4}");
    // PCL's normals of its 397-point bunny were oriented towards a viewpoint, not along
    // the surface: 4.7% of pairs disagree (measured), under the threshold.
    assert!(
        pcl_fraction < 0.5 * super::INCONSISTENT_FRACTION,
        "{pcl_fraction}"
    );
    let pcl_surface = MlsSurface::new(pcl, &SurfaceOptions::default()).unwrap();
    assert_eq!(pcl_surface.normals_reoriented(), None);
    assert!(computed_fraction < 0.02, "{computed_fraction}");
    // Given back as the input's normals, they are kept as they are.
    let again = MlsSurface::new(computed, &SurfaceOptions::default()).unwrap();
    assert_eq!(again.normals_reoriented(), None);
}
