//! SLM hatches: parallel scan vectors filling a compensated contour, at an angle that
//! turns from layer to layer, optionally cut into stripes.
//!
//! The lines lie on the grid of [`super::infill::LineGrid`] (line k at (k + ½) × spacing
//! from the origin), so their total length × spacing is the region's area up to the
//! ends. With stripes of width W the lines are cut at multiples of W along their
//! direction (the same cuts on every line, so the stripes are bands across the part), and
//! scanned stripe by stripe, each stripe back and forth.

use mls_core::Real;

use super::infill::LineGrid;
use crate::polygon::{Point2, PolygonError, Region};

/// The hatch segments of `region`: lines at `angle` radians, `spacing` apart, each cut at
/// multiples of `stripe` along the lines when given; in scan order (stripe by stripe,
/// line by line, alternating direction).
///
/// # Errors
/// As [`LineGrid::clip`].
pub fn hatches(
    region: &Region,
    angle: Real,
    spacing: Real,
    stripe: Option<Real>,
) -> Result<Vec<[Point2; 2]>, PolygonError> {
    let grid = LineGrid::new(angle, spacing);
    let pieces = grid.clip(region)?;
    // (stripe, line, t0, t1)
    let mut parts: Vec<(i64, i64, Real, Real)> = Vec::with_capacity(pieces.len());
    for p in pieces {
        match stripe {
            None => parts.push((0, p.line, p.t0, p.t1)),
            Some(w) => {
                #[expect(clippy::cast_possible_truncation, reason = "stripe indices are small")]
                let (first, last) = ((p.t0 / w).floor() as i64, (p.t1 / w).floor() as i64);
                for s in first..=last {
                    #[expect(clippy::cast_precision_loss, reason = "stripe indices are small")]
                    let (a, b) = ((s as Real * w).max(p.t0), ((s + 1) as Real * w).min(p.t1));
                    if b > a {
                        parts.push((s, p.line, a, b));
                    }
                }
            }
        }
    }
    parts.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.total_cmp(&b.2)));
    Ok(parts
        .iter()
        .map(|&(_, line, t0, t1)| {
            let (a, b) = (grid.point(line, t0), grid.point(line, t1));
            if line.rem_euclid(2) == 0 {
                [a, b]
            } else {
                [b, a]
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::{FillRule, distance};

    #[test]
    fn hatches_cover_the_region_and_stay_inside() {
        let ring: Vec<Point2> = (0..720)
            .map(|i| {
                let t = std::f64::consts::TAU * f64::from(i) / 720.0;
                [5.0 * t.cos() + 1.0, 3.0 * t.sin()]
            })
            .collect();
        let region = Region::from_rings(&[ring], FillRule::EvenOdd).unwrap();
        for stripe in [None, Some(2.0)] {
            let h = hatches(&region, 1.1, 0.1, stripe).unwrap();
            let covered: Real = h.iter().map(|s| distance(s[0], s[1]) * 0.1).sum();
            assert!(
                (covered - region.area()).abs() < 0.01 * region.area(),
                "{covered}"
            );
            for s in &h {
                let m = [0.5 * (s[0][0] + s[1][0]), 0.5 * (s[0][1] + s[1][1])];
                assert!(region.contains(m));
                if let Some(w) = stripe {
                    assert!(distance(s[0], s[1]) <= w + 1e-9);
                }
            }
        }
    }
}
