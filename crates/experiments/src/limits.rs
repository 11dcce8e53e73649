//! The layer-thickness limits the `mlsslice` command line uses by default.

use mls_core::Real;

/// The layer limits the CLI uses by default: `[δ/4, min(25 δ, H/8)]` for the cusp bound
/// `cusp` = δ and the model's height `height` = H along the build axis.
#[must_use]
pub fn cli_layer_limits(cusp: Real, height: Real) -> (Real, Real) {
    let lo = 0.25 * cusp;
    (lo, (25.0 * cusp).min(height / 8.0).max(lo))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_upper_limit_is_never_below_the_lower_one() {
        assert_eq!(cli_layer_limits(0.02, 2.0), (0.005, 0.25));
        assert_eq!(cli_layer_limits(0.02, 1e-3), (0.005, 0.005));
    }
}
