//! The seed's Fig. 11 grid: the noisy can, sampled and perturbed the same way wherever it
//! is measured (docs/accuracy.md (a), docs/choices.md (a) and (f)).

use mls_core::synth::{self, Sampling};
use mls_core::{MlsSurface, PointCloud, Real, SurfaceOptions};

use crate::nominal::Nominal;
use crate::section::slice_z;

/// One cloud of the grid: `n` points sampled so, Gaussian noise of `sigma` along the
/// exact normal (seed 7).
#[derive(Debug, Clone, Copy)]
pub struct Fig11Case {
    /// Points.
    pub n: usize,
    /// Sampling of the can.
    pub sampling: Sampling,
    /// Noise along the normal.
    pub sigma: Real,
}

impl Fig11Case {
    /// The cloud of this case, sampled from `can`.
    #[must_use]
    pub fn cloud(&self, can: &Nominal) -> PointCloud {
        let mut cloud = can.shape.sample(self.n, self.sampling);
        synth::add_normal_noise(&mut cloud, self.sigma, 7);
        cloud
    }
}

/// The grid's clouds in table order: 2 500 and 5 000 points, quasi-uniform and i.i.d.
/// random, σ = 0.01, 0.02, 0.03.
pub fn fig11_cases() -> impl Iterator<Item = Fig11Case> {
    [2500, 5000].into_iter().flat_map(|n| {
        [Sampling::QuasiUniform, Sampling::Random(11)]
            .into_iter()
            .flat_map(move |sampling| {
                [0.01, 0.02, 0.03]
                    .into_iter()
                    .map(move |sigma| Fig11Case { n, sampling, sigma })
            })
    })
}

/// The 24 rows of the grid (exact and PCA normals) sliced at z = 1.2 with chord 0.001 on
/// the surface of `opts`, as docs/accuracy.md (a) slices them: the worst max/σ (∞ where
/// the slice is not one closed loop) and the rows below σ.
///
/// # Errors
/// A surface that cannot be built on a cloud of the grid.
pub fn fig11_worst(opts: SurfaceOptions) -> mls_core::Result<(Real, usize)> {
    let can = Nominal::new(synth::RevolvedShape::can());
    let mut worst: Real = 0.0;
    let mut below = 0;
    for recompute in [false, true] {
        for case in fig11_cases() {
            let surface =
                MlsSurface::new(case.cloud(&can), &opts.with_recompute_normals(recompute))?;
            let out = slice_z(&surface, 1.2, 1e-3);
            let closed = out.contours.len() == 1 && out.contours.iter().all(|c| c.closed);
            let max = out
                .contours
                .iter()
                .flat_map(|c| c.points.iter())
                .map(|p| can.distance(*p))
                .fold(0.0, Real::max);
            let ratio = if closed {
                max / case.sigma
            } else {
                Real::INFINITY
            };
            worst = worst.max(ratio);
            below += usize::from(ratio < 1.0);
        }
    }
    Ok((worst, below))
}
