//! The seed's Fig. 11 claim: the noisy can sliced at z = 1.2 has max error below σ.

use mls_core::synth::{RevolvedShape, Sampling, add_normal_noise};
use mls_core::{MlsSurface, Real, SurfaceOptions, Vec3};

use mlsslice_experiments::{Nominal, mls_residual, slice_z};

#[test]
fn noisy_can_slice_is_within_sigma_of_the_nominal_can() {
    const HEIGHT: Real = 1.2;
    const SIGMA: Real = 0.02;
    const H: Real = 0.12; // the seed's Table 3
    let can = Nominal::new(RevolvedShape::can());
    for sampling in [Sampling::QuasiUniform, Sampling::Random(11)] {
        let mut cloud = can.shape.sample(5000, sampling);
        add_normal_noise(&mut cloud, SIGMA, 7);
        let surface = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(H)).unwrap();
        let out = slice_z(&surface, HEIGHT, 1e-3);
        assert_eq!(out.contours.len(), 1, "{sampling:?}: one loop expected");
        let c = &out.contours[0];
        assert!(c.closed, "{sampling:?}: the contour is open");
        assert!(
            c.points.len() >= 20,
            "{sampling:?}: {} points",
            c.points.len()
        );
        let max = c
            .points
            .iter()
            .map(|p| can.distance(*p))
            .fold(0.0, Real::max);
        assert!(max < SIGMA, "{sampling:?}: max distance {max} ≥ σ {SIGMA}");
        for p in &c.points {
            assert!(
                (p.dot(Vec3::Z) - HEIGHT).abs() <= 1e-9 * HEIGHT,
                "{sampling:?}: point {p} off the plane"
            );
        }
        let (resid, failed) = mls_residual(&surface, &c.points);
        assert_eq!(
            failed, 0,
            "{sampling:?}: contour points that do not project"
        );
        assert!(
            resid <= 1e-6 * surface.h(),
            "{sampling:?}: ‖ψ(p) − p‖ = {resid} > 1e-6 h"
        );
    }
}
