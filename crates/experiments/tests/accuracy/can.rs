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

/// Issue 14's Fig. 11 target: every row of docs/accuracy.md (a) with the automatic h
/// (both samplings, 2 500 and 5 000 points, σ = 0.01 to 0.03, exact and PCA normals) has
/// its max error below 0.8 σ. Measured: worst 0.48 σ (5 000 random points, PCA normals,
/// σ = 0.01); Amenta–Kil with 2.5 × spacing, the earlier default: 1.60 σ.
#[test]
fn every_fig11_row_with_the_automatic_h_is_within_0_8_sigma() {
    let can = Nominal::new(RevolvedShape::can());
    let mut worst: (Real, String) = (0.0, String::new());
    for recompute in [false, true] {
        for n in [2500, 5000] {
            for sampling in [Sampling::QuasiUniform, Sampling::Random(11)] {
                for sigma in [0.01, 0.02, 0.03] {
                    let mut cloud = can.shape.sample(n, sampling);
                    add_normal_noise(&mut cloud, sigma, 7);
                    let opts = SurfaceOptions::default().with_recompute_normals(recompute);
                    let surface = MlsSurface::new(cloud, &opts).unwrap();
                    let out = slice_z(&surface, 1.2, 1e-3);
                    let row = format!("{n} {sampling:?} σ {sigma} PCA {recompute}");
                    assert!(
                        out.contours.len() == 1 && out.contours[0].closed,
                        "{row}: not one closed loop"
                    );
                    let max = out.contours[0]
                        .points
                        .iter()
                        .map(|p| can.distance(*p))
                        .fold(0.0, Real::max);
                    if max / sigma > worst.0 {
                        worst = (max / sigma, row);
                    }
                }
            }
        }
    }
    assert!(worst.0 <= 0.8, "worst max/σ {:.2} ({})", worst.0, worst.1);
}
