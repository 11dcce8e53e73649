//! The seed's Fig. 11 grid: the noisy can, sampled and perturbed the same way wherever it
//! is measured (docs/accuracy.md (a), docs/choices.md (a) and (f)).

use mls_core::synth::{self, Sampling};
use mls_core::{PointCloud, Real};

use crate::nominal::Nominal;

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
