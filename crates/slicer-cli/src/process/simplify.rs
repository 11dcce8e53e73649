//! Toolpaths at the machine's resolution: every polyline and loop simplified within a
//! tolerance (PrusaSlicer's `gcode_resolution`, 0.0125 mm by default), so the G-code has no
//! swarm of tiny moves where the contours came from the MLS march's fine steps.
//!
//! Douglas–Peucker with a hard bound: the kept points are a subset of the path's own
//! points, and every dropped point lies within the tolerance of the segment that replaces
//! it. As the band of points within the tolerance of a segment is convex, the dropped
//! stretch of the path lies in it, and the new segment within the tolerance of the dropped
//! stretch: the Hausdorff distance between the path and its simplification is at most the
//! tolerance, both ways. Consecutive collinear (or nearly so) tiny moves merge into one.
//!
//! Open paths keep their ends, and the ends of their travel segments (the joins of sparse
//! infill); a loop is split at two of its points chosen from its shape alone (its lowest
//! (u, v) point and the point farthest from it), not at where it happens to start, so the
//! start leaves no artefact.

use mls_core::Real;

use super::toolpath::{Toolpath, Toolpaths};
use crate::polygon::Point2;

/// The default tolerance, mm: PrusaSlicer's `gcode_resolution`.
pub const DEFAULT_RESOLUTION: Real = 0.0125;

/// The distance from `p` to the segment `a`–`b` (to `a` when the segment is a point).
#[must_use]
pub fn segment_distance(p: Point2, a: Point2, b: Point2) -> Real {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

/// Douglas–Peucker over `idx` (indices into `points`, in path order), marking in `keep` the
/// indices that stay; the first and last of `idx` stay.
fn douglas_peucker(points: &[Point2], idx: &[usize], tolerance: Real, keep: &mut [bool]) {
    let (Some(&first), Some(&last)) = (idx.first(), idx.last()) else {
        return;
    };
    for i in [first, last] {
        if let Some(k) = keep.get_mut(i) {
            *k = true;
        }
    }
    // An explicit stack of (from, to) positions in `idx`: no recursion on long contours.
    let mut stack = vec![(0, idx.len() - 1)];
    while let Some((from, to)) = stack.pop() {
        if to <= from + 1 {
            continue;
        }
        let (Some(&a), Some(&b)) = (idx.get(from), idx.get(to)) else {
            continue;
        };
        let (Some(&pa), Some(&pb)) = (points.get(a), points.get(b)) else {
            continue;
        };
        let mut worst = (0.0, from);
        for (k, &i) in idx.iter().enumerate().take(to).skip(from + 1) {
            if let Some(&p) = points.get(i) {
                let d = segment_distance(p, pa, pb);
                if d > worst.0 {
                    worst = (d, k);
                }
            }
        }
        if worst.0 > tolerance {
            if let Some(k) = idx.get(worst.1).and_then(|&i| keep.get_mut(i)) {
                *k = true;
            }
            stack.push((from, worst.1));
            stack.push((worst.1, to));
        }
    }
}

/// An open polyline simplified within `tolerance`: its ends kept.
///
/// ```
/// use mls_slicer::process::simplify_polyline;
///
/// // Tiny collinear steps merge into one move; a real corner stays.
/// let line = [[0.0, 0.0], [0.01, 0.0], [0.02, 0.0], [1.0, 0.0], [1.0, 1.0]];
/// assert_eq!(simplify_polyline(&line, 0.0125), vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]);
/// ```
#[must_use]
pub fn simplify_polyline(points: &[Point2], tolerance: Real) -> Vec<Point2> {
    if points.len() <= 2 {
        return points.to_vec();
    }
    let idx: Vec<usize> = (0..points.len()).collect();
    let mut keep = vec![false; points.len()];
    douglas_peucker(points, &idx, tolerance, &mut keep);
    kept(points, &keep)
}

/// A closed ring (the last point joining the first, not repeated) simplified within
/// `tolerance`, its points in their order from the first kept one on. The ring is split at
/// its lowest point (least u, then v) and the point farthest from it, so where it starts
/// does not decide what stays.
#[must_use]
pub fn simplify_ring(points: &[Point2], tolerance: Real) -> Vec<Point2> {
    let n = points.len();
    if n <= 3 {
        return points.to_vec();
    }
    // Ties are broken by the points themselves, never by their place in the ring.
    let lexicographic = |p: Point2, q: Point2| p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1]));
    let lowest = (0..n)
        .min_by(|&i, &j| lexicographic(points[i], points[j]))
        .unwrap_or(0);
    let far = (0..n)
        .max_by(|&i, &j| {
            let d = |k: usize| crate::polygon::distance(points[lowest], points[k]);
            d(i).total_cmp(&d(j))
                .then_with(|| lexicographic(points[i], points[j]))
        })
        .unwrap_or(0);
    let mut keep = vec![false; n];
    if far == lowest {
        // Every point is the same point.
        return vec![points[lowest]];
    }
    // The two halves, lowest → far and far → lowest, going round.
    let half = |from: usize, to: usize| -> Vec<usize> {
        let len = (to + n - from) % n;
        (0..=len).map(|k| (from + k) % n).collect()
    };
    douglas_peucker(points, &half(lowest, far), tolerance, &mut keep);
    douglas_peucker(points, &half(far, lowest), tolerance, &mut keep);
    kept(points, &keep)
}

fn kept(points: &[Point2], keep: &[bool]) -> Vec<Point2> {
    points
        .iter()
        .zip(keep)
        .filter_map(|(&p, &k)| k.then_some(p))
        .collect()
}

/// `path` simplified within `tolerance`: a loop as [`simplify_ring`]; an open path as
/// [`simplify_polyline`] run by run between its travel segments, whose ends stay (the
/// travel indices renumbered).
pub fn simplify_toolpath(path: &mut Toolpath, tolerance: Real) {
    if path.closed {
        if path.travel.is_empty() {
            path.points = simplify_ring(&path.points, tolerance);
        }
        return;
    }
    if path.travel.is_empty() {
        path.points = simplify_polyline(&path.points, tolerance);
        return;
    }
    // Extruded runs: points `start..=end` joined by extruded segments.
    let mut points = Vec::with_capacity(path.points.len());
    let mut travel = Vec::with_capacity(path.travel.len());
    let mut start = 0;
    let n = path.points.len();
    for &t in path.travel.iter().chain(std::iter::once(&(n - 1))) {
        let end = t.min(n - 1);
        if end < start {
            continue;
        }
        let Some(run) = path.points.get(start..=end) else {
            break;
        };
        points.extend(simplify_polyline(run, tolerance));
        if end < n - 1 {
            // Segment end → end + 1 is a travel: from the last point pushed.
            travel.push(points.len() - 1);
        }
        start = end + 1;
    }
    path.points = points;
    path.travel = travel;
}

/// Every path of `t` simplified within `resolution` mm (see the module docs); the
/// process stats' path length updated.
pub fn simplify_toolpaths(t: &mut Toolpaths, resolution: Real) {
    if !(resolution > 0.0 && resolution.is_finite()) {
        return;
    }
    for layer in &mut t.layers {
        for path in &mut layer.paths {
            simplify_toolpath(path, resolution);
        }
    }
    t.stats.path_length = t
        .layers
        .iter()
        .flat_map(|l| &l.paths)
        .map(Toolpath::length)
        .sum();
}

/// The largest distance from a point of `original` to the path through `simplified`
/// (closed: the closing edge included), mm; what [`simplify_toolpath`] keeps within its
/// tolerance.
#[must_use]
pub fn max_deviation(original: &[Point2], simplified: &[Point2], closed: bool) -> Real {
    let n = simplified.len();
    let segments: Vec<(Point2, Point2)> = match n {
        0 => return Real::INFINITY,
        1 => vec![(simplified[0], simplified[0])],
        _ => {
            let mut s: Vec<_> = simplified.windows(2).map(|w| (w[0], w[1])).collect();
            if closed {
                s.push((simplified[n - 1], simplified[0]));
            }
            s
        }
    };
    original
        .iter()
        .map(|&p| {
            segments
                .iter()
                .map(|&(a, b)| segment_distance(p, a, b))
                .fold(Real::INFINITY, Real::min)
        })
        .fold(0.0, Real::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::process::PathRole;

    /// A circle of radius `r` in steps of `step` mm with a deterministic wobble of
    /// `noise` mm (as a march's stations scatter about the surface).
    fn circle(r: Real, step: Real, noise: Real) -> Vec<Point2> {
        let n = (std::f64::consts::TAU * r / step).ceil() as usize;
        (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as Real / n as Real;
                let rr = r + noise * ((i * 7919 % 13) as Real / 6.0 - 1.0);
                [rr * a.cos(), rr * a.sin()]
            })
            .collect()
    }

    #[test]
    fn a_finely_stepped_loop_keeps_few_points_within_the_tolerance() {
        let ring = circle(10.0, 0.02, 0.002);
        let s = simplify_ring(&ring, DEFAULT_RESOLUTION);
        assert!(s.len() < ring.len() / 10, "{} of {}", s.len(), ring.len());
        assert!(max_deviation(&ring, &s, true) <= DEFAULT_RESOLUTION);
        // The kept points are the ring's own.
        assert!(s.iter().all(|p| ring.contains(p)));
        // No move shorter than 0.05 mm on a 10 mm circle (chords of about 2√(2 r tol)).
        let short = (0..s.len())
            .filter(|&i| crate::polygon::distance(s[i], s[(i + 1) % s.len()]) < 0.05)
            .count();
        assert_eq!(short, 0, "{short} short moves of {}", s.len());
    }

    #[test]
    fn where_a_loop_starts_does_not_decide_what_stays() {
        let ring = circle(5.0, 0.03, 0.003);
        let a = simplify_ring(&ring, DEFAULT_RESOLUTION);
        let mut rotated = ring.clone();
        rotated.rotate_left(ring.len() / 3);
        let mut b = simplify_ring(&rotated, DEFAULT_RESOLUTION);
        // The same points, in the same cyclic order.
        let k = b.iter().position(|p| *p == a[0]).unwrap();
        b.rotate_left(k);
        assert_eq!(a, b);
    }

    #[test]
    fn open_paths_keep_their_ends_and_travel_joins() {
        // Two collinear runs of tiny steps joined by a travel: each run becomes one move.
        let mut pts: Vec<Point2> = (0..=100).map(|i| [0.01 * i as Real, 0.0]).collect();
        pts.extend((0..=100).map(|i| [1.0 - 0.01 * i as Real, 0.5]));
        let mut path = Toolpath {
            role: PathRole::Fill,
            closed: false,
            width: 0.45,
            points: pts,
            travel: vec![100],
        };
        simplify_toolpath(&mut path, DEFAULT_RESOLUTION);
        assert_eq!(
            path.points,
            vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.5], [0.0, 0.5]]
        );
        assert_eq!(path.travel, vec![1]);
        assert!((path.length() - 2.0).abs() < 1e-12);
        // An open polyline keeps both ends and its real corner.
        let l = vec![[0.0, 0.0], [0.5, 0.001], [1.0, 0.0], [1.0, 1.0]];
        assert_eq!(
            simplify_polyline(&l, DEFAULT_RESOLUTION),
            vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]
        );
    }

    #[test]
    fn a_point_farther_than_the_tolerance_stays() {
        let l = vec![[0.0, 0.0], [0.5, 0.013], [1.0, 0.0]];
        assert_eq!(simplify_polyline(&l, DEFAULT_RESOLUTION).len(), 3);
        let l = vec![[0.0, 0.0], [0.5, 0.012], [1.0, 0.0]];
        assert_eq!(simplify_polyline(&l, DEFAULT_RESOLUTION).len(), 2);
    }
}
