//! Closed solids from open scans: a layer's open contours (where the scan has a hole, the
//! section ends where the data does) are joined end to start across the hole, so the
//! section is a closed outline and is built as a solid like any other (compensated, with
//! perimeters and infill, or hatched), not as bare single lines.
//!
//! Each bridge continues the section smoothly: a cubic Hermite curve from one end to the
//! other with the contour's own directions at both ends (the surface's section continued
//! with its tangents, as the MLS surface would continue if its data were there). Ends are
//! paired nearest first, an end only with a start (the contours keep the march's
//! direction, so the loop closes the way it turns), a contour's end with its own start
//! included; a bridge that would cross a contour of the layer (or an earlier bridge) is
//! tried straight instead, and refused when that crosses too, so a bridge stays inside the
//! hole's rim; a smooth bridge making more than [`MAX_BRIDGE_SHARE`] of its ring's perimeter
//! gives way to the straight one. What is not closed so stays an open line. A scan seen from one side is no solid with holes: the process stage
//! does not close its sections at all (see `--shell`).

use mls_core::Real;

use crate::polygon::{Point2, distance, polyline_length};

/// Most segments of one bridge.
const BRIDGE_SEGMENTS: usize = 32;

/// A bridge has one segment per this length, mm (at least one, at most
/// [`BRIDGE_SEGMENTS`]).
const BRIDGE_STEP: Real = 0.25;

/// A contour's direction at an end is taken over this share of the bridge's length (at
/// most half the contour).
const TANGENT_SHARE: Real = 0.1;

/// Most share of a closed ring's perimeter its bridges should make: a smooth bridge that
/// would make more (it overshoots where the contour's ends turn towards each other, as the
/// ends of a U) gives way to the straight one. The bunny's largest base hole is crossed by
/// a U-shaped section 31.5 mm long whose ends are 14.7 mm apart (0.32 by a chord); half a
/// circle closes by its diameter at 0.39.
pub const MAX_BRIDGE_SHARE: Real = 0.45;

/// What closing one layer's open contours did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Closed {
    /// The rings made (each closed by one bridge or more), mm.
    pub rings: Vec<Vec<Point2>>,
    /// The open contours left (no ring closed through them), mm, as they came.
    pub open: Vec<Vec<Point2>>,
    /// Bridges made in the rings.
    pub bridges: usize,
    /// Their length, mm.
    pub length: Real,
}

/// Closes the open contours `open` of a layer whose closed rings are `rings` (both mm), see
/// the module docs.
#[must_use]
pub fn close_open(rings: &[Vec<Point2>], open: Vec<Vec<Point2>>) -> Closed {
    let mut chains: Vec<Vec<Point2>> = open.into_iter().filter(|c| c.len() >= 2).collect();
    let mut out = Closed::default();
    // Segments a bridge must not cross: the rings', the open contours' (as they grow, the
    // bridges' too).
    let mut walls: Vec<[Point2; 2]> = Vec::new();
    for r in rings {
        for (i, &a) in r.iter().enumerate() {
            walls.push([a, r[(i + 1) % r.len()]]);
        }
    }
    for c in &chains {
        walls.extend(c.windows(2).map(|w| [w[0], w[1]]));
    }
    // Pairs that failed stay failed (the walls only grow).
    let mut refused: Vec<(usize, usize)> = Vec::new();
    let mut ids: Vec<usize> = (0..chains.len()).collect();
    // Per chain: its bridges' count and length, and the contours it joins (what stays
    // open goes out as those, without its bridges).
    let mut bridged: Vec<(usize, Real)> = vec![(0, 0.0); chains.len()];
    let mut parts: Vec<Vec<Vec<Point2>>> = chains.iter().map(|c| vec![c.clone()]).collect();
    let mut next_id = chains.len();
    loop {
        let mut candidates: Vec<(Real, usize, usize)> = Vec::new();
        for (i, a) in chains.iter().enumerate() {
            let Some(&end) = a.last() else { continue };
            for (j, b) in chains.iter().enumerate() {
                let Some(&start) = b.first() else { continue };
                if !refused.contains(&(ids[i], ids[j])) {
                    candidates.push((distance(end, start), i, j));
                }
            }
        }
        candidates.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut joined = false;
        for (_, i, j) in candidates {
            let fitting: Vec<Vec<Point2>> = bridges_between(&chains[i], &chains[j])
                .into_iter()
                .filter(|bridge| !crosses(bridge, &walls))
                .collect();
            // A ring closed now: its bridges a small share of it if they can be (the smooth
            // one where it is, else the straight one).
            let small = |bridge: &Vec<Point2>| {
                i != j || {
                    let spans = bridged[i].1 + polyline_length(bridge);
                    let perimeter = polyline_length(&chains[i]) + polyline_length(bridge);
                    spans <= MAX_BRIDGE_SHARE * perimeter
                }
            };
            let bridge = fitting
                .iter()
                .find(|b| small(b))
                .or_else(|| fitting.last())
                .cloned();
            if let Some(bridge) = bridge {
                let length = polyline_length(&bridge);
                walls.extend(bridge.windows(2).map(|w| [w[0], w[1]]));
                let inner = &bridge[1..bridge.len() - 1];
                if i == j {
                    let mut ring = std::mem::take(&mut chains[i]);
                    ring.extend_from_slice(inner);
                    out.rings.push(ring);
                    out.bridges += bridged[i].0 + 1;
                    out.length += bridged[i].1 + length;
                    chains.remove(i);
                    ids.remove(i);
                    bridged.remove(i);
                    parts.remove(i);
                } else {
                    let tail = std::mem::take(&mut chains[j]);
                    chains[i].extend_from_slice(inner);
                    chains[i].extend(tail);
                    bridged[i] = (
                        bridged[i].0 + bridged[j].0 + 1,
                        bridged[i].1 + bridged[j].1 + length,
                    );
                    let moved = std::mem::take(&mut parts[j]);
                    parts[i].extend(moved);
                    ids[i] = next_id;
                    next_id += 1;
                    chains.remove(j);
                    ids.remove(j);
                    bridged.remove(j);
                    parts.remove(j);
                }
                joined = true;
                break;
            }
            refused.push((ids[i], ids[j]));
        }
        if !joined {
            break;
        }
    }
    out.open = parts.into_iter().flatten().collect();
    out
}

/// The bridges from the end of `a` to the start of `b` (both ends included) to try, in
/// order: smooth, then straight.
fn bridges_between(a: &[Point2], b: &[Point2]) -> Vec<Vec<Point2>> {
    let (Some(&p0), Some(&p1)) = (a.last(), b.first()) else {
        return Vec::new();
    };
    let len = distance(p0, p1);
    if !len.is_finite() {
        return Vec::new();
    }
    if len == 0.0 {
        return vec![vec![p0, p1]];
    }
    let reach = TANGENT_SHARE * len;
    let t0 = tangent_at_start(a.iter().rev().copied(), reach).map(|[u, v]| [-u, -v]);
    let t1 = tangent_at_start(b.iter().copied(), reach);
    let mut tries = Vec::with_capacity(2);
    if let (Some(t0), Some(t1)) = (t0, t1) {
        // The tangents' length that makes the curve a circle's arc where the ends lie on
        // one (a turn φ between them: 2 c tan(φ/4) / sin(φ/2), c at φ → 0).
        let turn = (t0[0] * t1[0] + t0[1] * t1[1]).clamp(-1.0, 1.0).acos();
        let scale = if turn > 1e-6 {
            2.0 * (0.25 * turn).tan() / (0.5 * turn).sin()
        } else {
            1.0
        };
        tries.push(hermite(p0, t0, p1, t1, len, scale * len));
    }
    tries.push(vec![p0, p1]);
    tries
}

/// The contour's unit tangent at its first point, pointing into it: the directions to the
/// points `reach` and `2 reach` along it extrapolated to 0 (a secant's direction turns
/// from the tangent by half the arc it spans: linearly in its length).
fn tangent_at_start(points: impl Iterator<Item = Point2> + Clone, reach: Real) -> Option<Point2> {
    let near = direction(points.clone(), reach)?;
    let Some(far) = direction(points, 2.0 * reach) else {
        return Some(near);
    };
    let t = [2.0 * near[0] - far[0], 2.0 * near[1] - far[1]];
    let len = t[0].hypot(t[1]);
    Some(if len > 0.0 {
        [t[0] / len, t[1] / len]
    } else {
        near
    })
}

/// The unit direction from the first point of `points` to the point `reach` along them
/// (or their last, on a short contour: at most half its length), pointing into the
/// contour; `None` for a contour of no length.
fn direction(points: impl Iterator<Item = Point2> + Clone, reach: Real) -> Option<Point2> {
    let pts: Vec<Point2> = points.collect();
    let total = polyline_length(&pts);
    let reach = reach.min(0.5 * total);
    let first = *pts.first()?;
    let mut walked = 0.0;
    let mut far = first;
    for w in pts.windows(2) {
        walked += distance(w[0], w[1]);
        far = w[1];
        if walked >= reach {
            break;
        }
    }
    let d = distance(first, far);
    (d > 0.0).then(|| [(far[0] - first[0]) / d, (far[1] - first[1]) / d])
}

/// The cubic Hermite curve from `p0` leaving along `t0` to `p1` arriving along `t1`
/// (`len` apart), with tangents `tangent` long.
fn hermite(
    p0: Point2,
    t0: Point2,
    p1: Point2,
    t1: Point2,
    len: Real,
    tangent: Real,
) -> Vec<Point2> {
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "a small positive segment count"
    )]
    let n = ((len / BRIDGE_STEP).ceil() as usize).clamp(1, BRIDGE_SEGMENTS);
    (0..=n)
        .map(|k| {
            #[expect(clippy::cast_precision_loss, reason = "small counts")]
            let s = k as Real / n as Real;
            let (s2, s3) = (s * s, s * s * s);
            let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
            let h10 = s3 - 2.0 * s2 + s;
            let h01 = -2.0 * s3 + 3.0 * s2;
            let h11 = s3 - s2;
            [
                h00 * p0[0] + h10 * tangent * t0[0] + h01 * p1[0] + h11 * tangent * t1[0],
                h00 * p0[1] + h10 * tangent * t0[1] + h01 * p1[1] + h11 * tangent * t1[1],
            ]
        })
        .collect()
}

/// Whether the polyline `bridge` crosses one of `walls` (segments touching its own ends
/// do not count: the contours it joins start there).
fn crosses(bridge: &[Point2], walls: &[[Point2; 2]]) -> bool {
    let (Some(&p0), Some(&p1)) = (bridge.first(), bridge.last()) else {
        return false;
    };
    let at_end = |q: Point2| distance(q, p0) <= 1e-9 || distance(q, p1) <= 1e-9;
    bridge.windows(2).any(|s| {
        walls
            .iter()
            .filter(|w| !(at_end(w[0]) || at_end(w[1])))
            .any(|w| segments_cross(s[0], s[1], w[0], w[1]))
    })
}

/// Whether the segments `ab` and `cd` intersect (touching included).
fn segments_cross(a: Point2, b: Point2, c: Point2, d: Point2) -> bool {
    let orient = |p: Point2, q: Point2, r: Point2| {
        (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    };
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |p: Point2, q: Point2, r: Point2, o: Real| {
        o == 0.0
            && r[0] >= p[0].min(q[0])
            && r[0] <= p[0].max(q[0])
            && r[1] >= p[1].min(q[1])
            && r[1] <= p[1].max(q[1])
    };
    on(c, d, a, d1) || on(c, d, b, d2) || on(a, b, c, d3) || on(a, b, d, d4)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::signed_area;

    fn arc(from: Real, to: Real, r: Real, n: usize) -> Vec<Point2> {
        (0..=n)
            .map(|k| {
                #[expect(clippy::cast_precision_loss, reason = "small counts")]
                let a = from + (to - from) * k as Real / n as Real;
                [r * a.cos(), r * a.sin()]
            })
            .collect()
    }

    #[test]
    fn a_c_closes_along_its_circle() {
        // A circle of radius 10 with a hole of 60° (counter-clockwise, as outer contours run).
        let c = arc(0.5, std::f64::consts::TAU - 0.5, 10.0, 200);
        let closed = close_open(&[], vec![c]);
        assert_eq!(
            (closed.rings.len(), closed.open.len(), closed.bridges),
            (1, 0, 1)
        );
        let ring = &closed.rings[0];
        // The bridge follows the circle: the area is nearly the disc's (a chord would cut
        // the segment off: 100 (1 − sin 1) / 2 = 7.9 less).
        let area = signed_area(ring);
        let disc = std::f64::consts::PI * 100.0;
        assert!((area - disc).abs() < 1.0, "{area} vs {disc}");
        // Every bridge point within 0.1 of the circle.
        for p in ring {
            assert!((p[0].hypot(p[1]) - 10.0).abs() < 0.1, "{p:?}");
        }
    }

    #[test]
    fn two_arcs_join_into_one_loop() {
        let a = arc(0.2, 2.9, 5.0, 50);
        let b = arc(3.3, 6.0, 5.0, 50);
        let closed = close_open(&[], vec![b, a]);
        assert_eq!(
            (closed.rings.len(), closed.open.len(), closed.bridges),
            (1, 0, 2)
        );
        assert!(signed_area(&closed.rings[0]) > 70.0);
    }

    #[test]
    fn a_bridge_across_another_contour_is_refused() {
        // A C whose gap is blocked by a closed bar lying across it.
        let c = arc(0.5, std::f64::consts::TAU - 0.5, 10.0, 200);
        let wall = vec![[5.0, -0.1], [12.0, -0.1], [12.0, 0.1], [5.0, 0.1]];
        let closed = close_open(&[wall], vec![c]);
        assert_eq!((closed.rings.len(), closed.open.len()), (0, 1));
    }
}
