//! Accuracy tests: contours and layer stacks against exact geometry, with the measurements
//! of the `mlsslice_experiments` library (the full report is the `accuracy` binary's,
//! `docs/accuracy.md`). The tests on the Stanford bunny skip, with a message on stderr,
//! when `../shared/data` is absent.

/// The real bunny: closed contours away from the scan's holes, distance to its mesh.
mod bunny;
/// The seed's Fig. 11 claim: the noisy can's slice within σ of the nominal can.
mod can;
/// The chord error measured independently of the marcher.
mod chord;
/// Excess and deficient containment on exact revolved shapes (issue 12).
mod containment;
/// The bunny's raw range scans: the `.conf` reader's convention, slicing the merged cloud.
mod scans;
/// The sphere's adaptive stack against the exact optimum and the nominal sphere.
mod stack;

/// `shape` sampled quasi-uniformly with `points` points and its exact normals, its MLS
/// surface with the defaults, and the cusp these tests slice it with: 0.3% of its height.
#[allow(clippy::unwrap_used)] // a test helper: a failure fails the test
fn revolved_surface(
    shape: &mls_core::synth::RevolvedShape,
    points: usize,
) -> (mls_core::MlsSurface, mls_core::Real) {
    let surface = mls_core::MlsSurface::new(
        shape.sample(points, mls_core::synth::Sampling::QuasiUniform),
        &mls_core::SurfaceOptions::default(),
    )
    .unwrap();
    let (_, lo, hi) = shape.extent();
    (surface, 0.003 * (hi - lo))
}

/// The defaults with `cusp` and `containment`, resolved for `surface`.
#[allow(clippy::unwrap_used)] // a test helper: a failure fails the test
fn settings(
    surface: &mls_core::MlsSurface,
    cusp: mls_core::Real,
    containment: mls_slicer::Containment,
) -> mls_slicer::SliceOptions {
    mls_slicer::SliceSettings::default()
        .with_cusp(cusp)
        .with_containment(containment)
        .resolve(surface)
        .unwrap()
}
