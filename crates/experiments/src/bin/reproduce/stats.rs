//! Summary statistics of measured values.

use mls_core::Real;

/// Max |d|, rms and count of the finite values.
pub(crate) fn stats(dev: impl Iterator<Item = Real>) -> (Real, Real, usize) {
    let v: Vec<Real> = dev.filter(|d| d.is_finite()).collect();
    let max = v.iter().fold(0.0, |m: Real, d| m.max(d.abs()));
    let rms = (v.iter().map(|d| d * d).sum::<Real>() / v.len().max(1) as Real).sqrt();
    (max, rms, v.len())
}

/// Smallest and largest finite value (∞, −∞ if there is none).
pub(crate) fn min_max(v: &[Real]) -> (Real, Real) {
    v.iter()
        .filter(|x| x.is_finite())
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), x| {
            (a.min(*x), b.max(*x))
        })
}
