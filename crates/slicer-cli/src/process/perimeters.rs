//! FDM perimeters: loops at constant distance inside an island's compensated outline.
//!
//! Loop 0 (the outer wall) runs on the compensated outline itself, so its centre line lies
//! half a line width inside the nominal contour and its outer edge on it. Loop k runs k
//! spacings further in, the spacing being the distance at which neighbouring lines fill
//! the plane exactly ([`super::extrusion::spacing`]). What is left inside the last loop
//! (half a spacing inside its centre line) is for the infill.

use mls_core::Real;

use super::compensation::JOIN;
use super::toolpath::{PathRole, Toolpath};
use crate::polygon::{PolygonError, Region};

/// The loops of one island and the region inside them.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Perimeters {
    /// The loops, level by level: `levels[0]` the outer wall (outer ring and hole rings),
    /// `levels[k]` the k-th inner wall.
    pub levels: Vec<Vec<Toolpath>>,
    /// The region inside the last loop, for the infill: half a spacing inside its centre
    /// line (with no loops: the compensated outline grown by half a spacing, what one line
    /// of the outer band covers).
    pub inside: Region,
    /// The gaps between the loops: where the next loop's strip did not fit (a neck, a
    /// taper narrower than two spacings), the region inside a loop's strip that neither
    /// the next loop's strip nor the inside covers — for gap fill.
    pub gaps: Region,
}

/// `count` loops inside `compensated` (the island inset by half the line `width`), each
/// `spacing` apart; an inner loop goes only where there is room for its strip (the next
/// level opened by half a spacing), and what is left inside the last loop is the
/// infill's.
///
/// # Errors
/// [`PolygonError::BadParameter`] for a non-finite spacing.
pub fn perimeters(
    compensated: &Region,
    count: usize,
    width: Real,
    spacing: Real,
) -> Result<Perimeters, PolygonError> {
    let mut levels = Vec::with_capacity(count);
    if compensated.is_empty() || count == 0 {
        return Ok(Perimeters {
            levels,
            inside: compensated.offset(0.5 * spacing, JOIN)?,
            gaps: Region::default(),
        });
    }
    // Level 0 is the compensated outline. Loop k ≥ 1 goes where the previous level
    // eroded by 1.5 spacings is (its own strip and half the next one's), grown back by half
    // a spacing: parts narrower than a spacing vanish, so two loops never overlap there.
    // The eroded region is also the inside of loop k (to the closing of it), the infill's.
    let loops = |level: &Region, role| -> Vec<Toolpath> {
        level
            .rings()
            .map(|ring| Toolpath {
                role,
                closed: true,
                width,
                points: ring.to_vec(),
                travel: Vec::new(),
            })
            .collect()
    };
    let mut level = compensated.clone();
    levels.push(loops(&level, PathRole::WallOuter));
    let mut inside = None;
    let mut gaps = Region::default();
    for _ in 1..count {
        let eroded = level.offset(-1.5 * spacing, JOIN)?;
        if eroded.is_empty() {
            break;
        }
        let next = eroded.offset(0.5 * spacing, JOIN)?;
        // Inside this loop's strip, less the next loop's strip and what it encloses (grown
        // by 2% of a spacing, so the two offsets' rounding leaves no hairline between).
        let gap = level
            .offset(-0.5 * spacing, JOIN)?
            .difference(&next.offset(0.52 * spacing, JOIN)?);
        if !gap.is_empty() {
            gaps = gaps.union(&gap);
        }
        level = next;
        levels.push(loops(&level, PathRole::WallInner));
        inside = Some(eroded);
    }
    let inside = match inside {
        Some(inside) => inside,
        None => level.offset(-0.5 * spacing, JOIN)?,
    };
    Ok(Perimeters {
        levels,
        inside,
        gaps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::FillRule;

    #[test]
    fn loops_are_a_spacing_apart_and_the_inside_half_a_spacing_further() {
        let side = 20.0;
        let sq = vec![[0.0, 0.0], [side, 0.0], [side, side], [0.0, side]];
        let compensated = Region::from_rings(&[sq], FillRule::EvenOdd).unwrap();
        let p = perimeters(&compensated, 3, 0.45, 0.4).unwrap();
        assert_eq!(p.levels.len(), 3);
        assert_eq!(p.levels[0][0].role, PathRole::WallOuter);
        assert_eq!(p.levels[2][0].role, PathRole::WallInner);
        let len = |k: usize| p.levels[k][0].length();
        assert!((len(0) - 80.0).abs() < 1e-6);
        assert!((len(1) - 4.0 * (side - 0.8)).abs() < 1e-6);
        let inner = side - 2.0 * (2.0 * 0.4 + 0.2);
        assert!(
            (p.inside.area() - inner * inner).abs() < 1e-6,
            "{}",
            p.inside.area()
        );
        // An island too narrow for a second loop has one, and the infill takes the rest:
        // a band 0.9 wide holds the outer loop's 0.4 and 0.5 of infill, not a second
        // loop overlapping the first.
        let band = vec![[0.0, 0.0], [side, 0.0], [side, 0.9], [0.0, 0.9]];
        let band = Region::from_rings(&[band], FillRule::EvenOdd).unwrap();
        let p = perimeters(&band, 3, 0.45, 0.4).unwrap();
        assert_eq!(p.levels.len(), 1);
        let inside = p.inside.bounds().unwrap();
        assert!(
            (inside[1][1] - inside[0][1] - 0.5).abs() < 1e-6,
            "{inside:?}"
        );
    }

    #[test]
    fn a_neck_too_narrow_for_the_second_loop_is_a_gap() {
        // Two 10 × 10 squares joined by a neck 1.0 wide from x = 10 to 15: the second
        // loop (1.5 spacings in: 0.6 from each side) does not fit the neck.
        let ring = vec![
            [0.0, 0.0],
            [10.0, 0.0],
            [10.0, 4.5],
            [15.0, 4.5],
            [15.0, 0.0],
            [25.0, 0.0],
            [25.0, 10.0],
            [15.0, 10.0],
            [15.0, 5.5],
            [10.0, 5.5],
            [10.0, 10.0],
            [0.0, 10.0],
        ];
        let region = Region::from_rings(&[ring], FillRule::EvenOdd).unwrap();
        let p = perimeters(&region, 2, 0.45, 0.4).unwrap();
        assert_eq!(p.levels.len(), 2);
        // In the neck: inside the outer loop's strip (0.2 from each side) 0.6 wide.
        let neck: Vec<_> = p
            .gaps
            .polygons()
            .iter()
            .filter(|g| {
                let b = crate::polygon::bounds_of(g.outer.iter().copied()).unwrap();
                b[0][0] > 9.0 && b[1][0] < 16.0
            })
            .collect();
        assert_eq!(neck.len(), 1, "{:?}", p.gaps);
        let area = neck[0].area();
        assert!((2.5..=3.3).contains(&area), "{area}");
        // A plain square has no gap worth filling (its corners' slivers aside).
        let sq = Region::from_rings(
            &[vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]]],
            FillRule::EvenOdd,
        )
        .unwrap();
        let p = perimeters(&sq, 2, 0.45, 0.4).unwrap();
        assert!(p.gaps.area() < 0.01, "{}", p.gaps.area());
    }
}
