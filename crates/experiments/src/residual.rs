//! How far points are from being fixed points of the MLS projection ψ.

use mls_core::{MlsSurface, Real, Vec3};

/// Largest ‖ψ(p) − p‖ over the points whose projection succeeds, and the number of
/// points whose projection fails (no valid surface point: too little data near p).
#[must_use]
pub fn mls_residual(surface: &MlsSurface, points: &[Vec3]) -> (Real, usize) {
    let mut worst: Real = 0.0;
    let mut failed = 0;
    for p in points {
        match surface.project(*p) {
            Ok(q) => worst = worst.max(q.point.distance(*p)),
            Err(_) => failed += 1,
        }
    }
    (worst, failed)
}
