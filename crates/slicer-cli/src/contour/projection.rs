//! The projection baseline of the seed's refs. 1–4: input points within Δd of the slice
//! plane are projected onto it and chained into polylines by nearest neighbours.
//!
//! It exists so users and tests can reproduce the seed's Fig. 2 comparison: a wide band
//! smears the contour (projection error), a narrow one leaves gaps (truncation error).

use mls_core::{Real, Vec3};

use super::assemble::{Piece, assemble};
use crate::model::{Contour, LayerFrame};

/// Contours from the points within `band` of the plane at `height`, chained greedily by
/// nearest neighbour with links no longer than `link` (a chain whose ends are within
/// `link` is closed). `points` must be sorted by height along `frame.axis`.
#[must_use]
pub fn projection_contours(
    points: &[Vec3],
    frame: LayerFrame,
    height: Real,
    band: Real,
    link: Real,
) -> Vec<Contour> {
    let lo = points.partition_point(|p| frame.height(*p) < height - band);
    let hi = points.partition_point(|p| frame.height(*p) <= height + band);
    let projected: Vec<Vec3> = points
        .get(lo..hi)
        .unwrap_or_default()
        .iter()
        .map(|p| *p - frame.axis * (frame.height(*p) - height))
        .collect();
    let mut used = vec![false; projected.len()];
    let mut pieces = Vec::new();
    let link2 = link * link;
    for start in 0..projected.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let mut chain = vec![projected[start]];
        let mut current = projected[start];
        loop {
            let next = projected
                .iter()
                .enumerate()
                .filter(|(i, q)| !used[*i] && q.distance_squared(current) <= link2)
                .min_by(|a, b| {
                    a.1.distance_squared(current)
                        .total_cmp(&b.1.distance_squared(current))
                })
                .map(|(i, _)| i);
            let Some(i) = next else { break };
            used[i] = true;
            current = projected[i];
            chain.push(current);
        }
        if chain.len() < 2 {
            continue;
        }
        let closed = chain.len() >= 3 && chain[0].distance_squared(current) <= link2;
        pieces.push(Piece {
            points: chain,
            closed,
        });
    }
    assemble(pieces, frame, 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ring_of_points_becomes_one_loop() {
        let frame = LayerFrame::from_axis(Vec3::Z);
        let mut pts: Vec<Vec3> = (0..100)
            .map(|i| {
                let a = std::f64::consts::TAU * Real::from(i) / 100.0;
                Vec3::new(a.cos(), a.sin(), 0.01 * (Real::from(i) * 0.7).sin())
            })
            .collect();
        pts.sort_by(|a, b| a.z.total_cmp(&b.z));
        let c = projection_contours(&pts, frame, 0.0, 0.02, 0.2);
        assert_eq!(c.len(), 1);
        assert!(c[0].closed && c[0].points.len() == 100);
        assert!(c[0].points.iter().all(|p| p.z == 0.0));
        // A narrow band keeps few points: truncation, open pieces.
        let narrow = projection_contours(&pts, frame, 0.0, 0.001, 0.2);
        let kept: usize = narrow.iter().map(|c| c.points.len()).sum();
        assert!(kept < 30);
    }
}
