//! The seed's can as the experiments sample it: noisy, with exact or re-estimated normals.

use mls_core::synth::{self, RevolvedShape, Sampling};
use mls_core::{MlsSurface, Real, SurfaceOptions};

/// The MLS surface of `RevolvedShape::can()` sampled with `n` points, Gaussian noise of
/// `sigma` along the exact normal (seed 7), normals re-estimated from the noisy points if
/// `pca`, support radius `h`.
pub(crate) fn noisy_can(
    n: usize,
    sigma: Real,
    pca: bool,
    sampling: Sampling,
    h: Real,
) -> mls_core::Result<MlsSurface> {
    let mut cloud = RevolvedShape::can().sample(n, sampling);
    synth::add_normal_noise(&mut cloud, sigma, 7);
    let opts = SurfaceOptions::default()
        .with_h(h)
        .with_recompute_normals(pca);
    MlsSurface::new(cloud, &opts)
}
