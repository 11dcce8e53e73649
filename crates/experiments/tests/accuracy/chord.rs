//! Chord error measured independently of the marcher's own estimate.

use mls_core::synth::{Sampling, sphere};
use mls_core::{MlsSurface, Real, SurfaceOptions, Vec3};

use mlsslice_experiments::{chord_error_independent, slice_z};

#[test]
fn sphere_slice_segments_are_within_the_chord_bound() {
    let surface = MlsSurface::new(
        sphere(5000, 1.0, Sampling::QuasiUniform),
        &SurfaceOptions::default().with_h(0.15),
    )
    .unwrap();
    for chord in [5e-3, 1e-3] {
        for height in [0.0, 0.5, -0.8] {
            let out = slice_z(&surface, height, chord);
            assert_eq!(out.contours.len(), 1);
            let c = &out.contours[0];
            assert!(c.closed);
            let err = chord_error_independent(&surface, &c.points, c.closed, Vec3::Z, chord);
            println!(
                "z = {height}, δs = {chord}: {} points, independent chord error {err:.6e} (marcher's {:.6e})",
                c.points.len(),
                out.max_chord_error
            );
            assert!(
                err <= chord * (1.0 + 1e-6),
                "z = {height}: chord error {err} > δs {chord}"
            );
            let _: Real = err;
        }
    }
}
