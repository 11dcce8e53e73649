//! The bad-input cases of `tests/bad_inputs/` (mls-slicer) at the library level:
//! [`MlsSurface::new`] returns a typed error for each, or builds a surface where the
//! cloud is degenerate but valid (a plane, huge or tiny coordinates, far clusters).

use crate::error::MlsError;
use crate::math::Vec3;
use crate::{MlsSurface, PointCloud, SurfaceOptions, synth};

fn build(positions: Vec<Vec3>, opts: &SurfaceOptions) -> Result<MlsSurface, MlsError> {
    MlsSurface::new(PointCloud::new(positions), opts)
}

fn sphere(n: usize, r: f64, centre: Vec3) -> Vec<Vec3> {
    synth::sphere(n, r, synth::Sampling::QuasiUniform)
        .positions
        .into_iter()
        .map(|p| p + centre)
        .collect()
}

#[test]
fn degenerate_clouds_are_typed_errors() {
    let auto = SurfaceOptions::default();
    assert!(matches!(
        build(vec![], &auto),
        Err(MlsError::TooFewPoints { found: 0, .. })
    ));
    assert!(matches!(
        build(vec![Vec3::new(1.0, 2.0, 3.0)], &auto),
        Err(MlsError::TooFewPoints { found: 1, .. })
    ));
    assert!(matches!(
        build(vec![Vec3::ZERO, Vec3::splat(1e6)], &auto),
        Err(MlsError::TooFewPoints { found: 2, .. })
    ));
    assert!(matches!(
        build(vec![Vec3::new(1.0, 2.0, 3.0); 100], &auto),
        Err(MlsError::DegenerateCloud { .. })
    ));
    let line = (0..50)
        .map(|i| Vec3::new(1.0, 2.0, 3.0) * f64::from(i))
        .collect();
    assert!(matches!(
        build(line, &auto),
        Err(MlsError::DegenerateCloud { .. })
    ));
    let mut nan = sphere(200, 1.0, Vec3::ZERO);
    nan[17] = Vec3::new(f64::NAN, 0.0, 0.0);
    assert!(matches!(
        build(nan, &auto),
        Err(MlsError::NonFiniteCoordinate { index: 17, .. })
    ));
    let mut inf = sphere(200, 1.0, Vec3::ZERO);
    inf[3].y = f64::INFINITY;
    assert!(matches!(
        build(inf, &auto),
        Err(MlsError::NonFiniteCoordinate { index: 3, .. })
    ));
}

#[test]
fn a_cloud_too_sparse_for_the_automatic_h_says_so() {
    // Ten points spread through a cube: the automatic h would span the model. The error
    // names the sparsity, not an h to try (it used to suggest the very h it refused).
    let points: Vec<Vec3> = (0..10)
        .map(|i| {
            let t = f64::from(i);
            Vec3::new((t * 0.37).fract(), (t * 0.61).fract(), (t * 0.83).fract())
        })
        .collect();
    match build(points, &SurfaceOptions::default()) {
        Err(MlsError::DegenerateCloud { reason }) => {
            assert!(reason.contains("too sparse"), "{reason}");
            assert!(!reason.contains("try h"), "{reason}");
        }
        other => panic!("{:?}", other.map(|_| "a surface")),
    }
}

#[test]
fn bad_h_is_an_invalid_parameter_with_a_hint() {
    let points = sphere(2000, 1.0, Vec3::ZERO);
    for (h, needle) in [(1e-5, "too small"), (50.0, "blurs away")] {
        let opts = SurfaceOptions::default().with_h(h);
        match build(points.clone(), &opts) {
            Err(MlsError::InvalidParameter { name, hint, .. }) => {
                assert_eq!(name, "h");
                assert!(hint.contains(needle) && hint.contains("try h"), "{hint}");
            }
            other => panic!("h = {h}: {:?}", other.map(|_| "a surface")),
        }
    }
    for h in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let opts = SurfaceOptions::default().with_h(h);
        assert!(
            matches!(
                build(points.clone(), &opts),
                Err(MlsError::InvalidParameter { .. })
            ),
            "h = {h}"
        );
    }
}

#[test]
fn degenerate_but_valid_clouds_build() {
    let auto = SurfaceOptions::default();
    // A plane.
    let plane = (0..400)
        .map(|i| Vec3::new(f64::from(i % 20) * 0.1, f64::from(i / 20) * 0.1, 0.0))
        .collect();
    let surface = build(plane, &auto).unwrap();
    let p = surface.project(Vec3::new(1.0, 1.0, 0.3)).unwrap();
    assert!(p.point.z.abs() < 1e-9, "{p:?}");
    // Huge and tiny coordinates: the same surface, scaled.
    for scale in [1e12, 1e-12] {
        let surface = build(sphere(2000, scale, Vec3::ZERO), &auto).unwrap();
        let p = surface.project(Vec3::new(0.3, 0.2, 1.1) * scale).unwrap();
        assert!(
            (p.point.length() / scale - 1.0).abs() < 0.05,
            "{scale}: {p:?}"
        );
    }
    // Two clusters far apart.
    let mut far = sphere(1500, 1.0, Vec3::ZERO);
    far.extend(sphere(1500, 1.0, Vec3::splat(1e6)));
    let surface = build(far, &auto).unwrap();
    let p = surface
        .project(Vec3::splat(1e6) + Vec3::new(0.0, 0.0, 1.2))
        .unwrap();
    assert!(((p.point - Vec3::splat(1e6)).length() - 1.0).abs() < 0.05);
}

#[test]
fn tiny_distinct_clouds_and_tiny_values_are_told_in_short_numbers() {
    // Distinct points 1e-300 apart: their squared distances underflow.
    let tiny: Vec<Vec3> = sphere(200, 1e-300, Vec3::ZERO);
    let err = build(tiny, &SurfaceOptions::default()).unwrap_err();
    let m = err.to_string();
    assert!(matches!(err, MlsError::DegenerateCloud { .. }), "{m}");
    assert!(
        m.contains("distinct") && m.contains("floating-point resolution"),
        "{m}"
    );
    assert!(m.contains("e-300") && !m.contains("00000000"), "{m}");
    assert!(m.len() < 400, "{m}");
    // Copies of one point are still "at the same place", in short numbers.
    let m = build(vec![Vec3::splat(1e-300); 10], &SurfaceOptions::default())
        .unwrap_err()
        .to_string();
    assert!(m.contains("same place ([1e-300, 1e-300, 1e-300])"), "{m}");
    // An option's value too.
    let m = MlsError::invalid("h", 1e-300, "must fit the cloud").to_string();
    assert_eq!(m, "invalid h = 1e-300: must fit the cloud");
    let m = MlsError::invalid("h", 0.25, "x").to_string();
    assert_eq!(m, "invalid h = 0.25: x");
    let e = MlsError::NoSurfaceNearby {
        point: Vec3::new(1e300, 0.5, 0.0),
        weight_sum: 0.0,
    };
    assert!(
        e.to_string().starts_with("no surface near [1e300, 0.5, 0]"),
        "{e}"
    );
}
