//! Thin walls (issue 29): a part of a layer narrower than two lines gets one line down its
//! middle, as wide as the part, instead of a loop whose two sides overlap (or, narrower
//! than one line, instead of nothing: today such an island is dropped and counted).
//!
//! An island is thin when it is a strip (no holes) whose mean width (that of the rectangle
//! of its area and perimeter, [`mean_width`]) is below [`THIN_FACTOR`] × the line width
//! after compensation (so below 1.5 lines nominal), or when compensation leaves nothing of
//! it and its nominal mean width is at least [`MIN_THIN_FRACTION`] of a line. Its centre
//! line joins the strip's two farthest points, midway between the two sides (each side
//! resampled by arc length, then each station moved to the middle of the cut across the
//! strip; the stations at the tips dropped), its ends then half the line's width inside
//! the tips so the line's round ends stay inside. It is written as an open outer wall
//! ([`PathRole::WallOuter`]) as wide as the strip's mean width.
//!
//! An island narrower still (below [`MIN_THIN_FRACTION`] of a line: the last sections of
//! an ear's tip) gets one line of that fraction's width between its farthest points
//! ([`tip_line`]), so a part's thin tips reach their height instead of vanishing.
//!
//! A strip that branches (a Y) or a thick island with a thin fin is not handled: the first
//! gets one line between its two farthest points, the second keeps its loop.

use mls_core::Real;

use super::compensation::JOIN;
use super::toolpath::{PathRole, Toolpath};
use crate::polygon::{FillRule, Point2, Polygon, PolygonError, Region, distance, polyline_length};

/// A compensated island is a thin wall below this mean width, × the line width.
pub const THIN_FACTOR: Real = 0.5;
/// A dropped island gets a thin wall from this mean width on, × the line width.
pub const MIN_THIN_FRACTION: Real = 0.4;
/// Stations along the centre line, at most this far apart, mm.
const STATION_STEP: Real = 0.1;

/// The mean width of a polygon: the width of the rectangle of its area and perimeter
/// (exact for a rectangle; about 2 × area / perimeter for a long strip).
#[must_use]
pub fn mean_width(p: &Polygon) -> Real {
    strip_width(p.area(), p.perimeter())
}

/// The narrower side of the rectangle of area `area` and perimeter `perimeter` (a
/// quarter of the perimeter when no rectangle has them: a square's side at most).
fn strip_width(area: Real, perimeter: Real) -> Real {
    if !(perimeter > 0.0) {
        return 0.0;
    }
    // w² − (P/2) w + A = 0.
    let half = 0.5 * perimeter;
    let disc = half * half - 4.0 * area;
    if disc > 0.0 {
        0.5 * (half - disc.sqrt())
    } else {
        0.25 * perimeter
    }
}

/// The point at arc length `s` along `line`.
fn at_length(line: &[Point2], s: Real) -> Point2 {
    let mut walked = 0.0;
    for w in line.windows(2) {
        let len = distance(w[0], w[1]);
        if walked + len >= s && len > 0.0 {
            let t = ((s - walked) / len).clamp(0.0, 1.0);
            return [
                w[0][0] + t * (w[1][0] - w[0][0]),
                w[0][1] + t * (w[1][1] - w[0][1]),
            ];
        }
        walked += len;
    }
    line.last().copied().unwrap_or([0.0, 0.0])
}

/// The centre line of a strip bounded by `ring`: from its point farthest from the others
/// (farthest from the centroid) to the point farthest from that, midway between the
/// ring's two sides.
#[must_use]
pub fn centre_line(ring: &[Point2]) -> Option<Vec<Point2>> {
    let n = ring.len();
    if n < 3 {
        return None;
    }
    #[expect(clippy::cast_precision_loss, reason = "ring sizes are small")]
    let centroid = {
        let (su, sv) = ring
            .iter()
            .fold((0.0, 0.0), |(a, b), p| (a + p[0], b + p[1]));
        [su / n as Real, sv / n as Real]
    };
    let far_from = |q: Point2| {
        (0..n)
            .max_by(|&i, &j| distance(ring[i], q).total_cmp(&distance(ring[j], q)))
            .unwrap_or(0)
    };
    let a = far_from(centroid);
    let b = far_from(ring[a]);
    if a == b {
        return None;
    }
    let side = |from: usize, to: usize| -> Vec<Point2> {
        let len = (to + n - from) % n;
        (0..=len).map(|k| ring[(from + k) % n]).collect()
    };
    let one = side(a, b);
    let mut other = side(b, a);
    other.reverse();
    let (l1, l2) = (polyline_length(&one), polyline_length(&other));
    let stations = ((l1.max(l2) / STATION_STEP).ceil() as usize).max(2);
    #[expect(clippy::cast_precision_loss, reason = "station counts are small")]
    let rough: Vec<Point2> = (0..=stations)
        .map(|k| {
            let f = k as Real / stations as Real;
            let (p, q) = (at_length(&one, f * l1), at_length(&other, f * l2));
            [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])]
        })
        .collect();
    // The pairing by arc length is skewed near the ends (one side turns round the tip
    // first): each station moves to the middle of the cut across the strip along the
    // line's normal there (any cut across two parallel sides has its middle on the
    // midline); stations whose cut misses a side (past the tips) go. Three passes, each
    // on the normals of the last.
    let width = strip_width(
        crate::polygon::signed_area(ring).abs(),
        crate::polygon::ring_length(ring),
    );
    let mut line = rough;
    for _ in 0..3 {
        line = recentred(ring, &line, 0.75 * width);
    }
    // Near the two anchors (corners of the tips) the cuts run across the tip: those
    // stations go, and the ends are fitted to the tips afterwards along the line.
    let (pa, pb) = (ring[a], ring[b]);
    line.retain(|&p| distance(p, pa) >= 1.5 * width && distance(p, pb) >= 1.5 * width);
    (line.len() >= 2).then_some(line)
}

/// Each station of `line` moved to the middle of the cut across `ring` along the line's
/// normal there.
/// Stations whose cut is shorter than `min_cut` (across a corner of a tip) go.
fn recentred(ring: &[Point2], line: &[Point2], min_cut: Real) -> Vec<Point2> {
    (0..line.len())
        .filter_map(|k| {
            let (prev, next) = (line[k.saturating_sub(1)], line[(k + 1).min(line.len() - 1)]);
            let (tu, tv) = (next[0] - prev[0], next[1] - prev[1]);
            let len = tu.hypot(tv);
            if len == 0.0 {
                return None;
            }
            let normal = [-tv / len, tu / len];
            let (lo, hi) = cut(ring, line[k], normal)?;
            if hi - lo < min_cut {
                return None;
            }
            let m = 0.5 * (lo + hi);
            Some([line[k][0] + m * normal[0], line[k][1] + m * normal[1]])
        })
        .collect()
}

/// `line`'s ends moved along its end directions to `half` inside `ring`'s boundary
/// (shortened, or lengthened up to it).
fn fit_ends(ring: &[Point2], mut line: Vec<Point2>, half: Real) -> Option<Vec<Point2>> {
    for _ in 0..2 {
        let n = line.len();
        if n < 2 {
            return None;
        }
        let (end, before) = (line[n - 1], line[n - 2]);
        let len = distance(end, before);
        if len > 0.0 {
            let dir = [(end[0] - before[0]) / len, (end[1] - before[1]) / len];
            if let Some((_, gap)) = cut(ring, end, dir) {
                let shift = (gap - half).max(-len);
                line[n - 1] = [end[0] + shift * dir[0], end[1] + shift * dir[1]];
            }
        }
        line.reverse();
    }
    (polyline_length(&line) > 0.0).then_some(line)
}

/// Where the line `p + λ normal` leaves `ring` on either side of `p`: the largest λ < 0
/// and the smallest λ > 0 at which it crosses an edge, `None` if a side has none.
fn cut(ring: &[Point2], p: Point2, normal: Point2) -> Option<(Real, Real)> {
    let n = ring.len();
    let (mut lo, mut hi) = (Real::NEG_INFINITY, Real::INFINITY);
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        // Solve p + λ normal = a + μ (b − a), μ in [0, 1].
        let e = [b[0] - a[0], b[1] - a[1]];
        let den = normal[0] * (-e[1]) - normal[1] * (-e[0]);
        if den.abs() < 1e-15 {
            continue;
        }
        let r = [a[0] - p[0], a[1] - p[1]];
        let lambda = (r[0] * (-e[1]) - r[1] * (-e[0])) / den;
        let mu = (normal[0] * r[1] - normal[1] * r[0]) / den;
        if (0.0..=1.0).contains(&mu) {
            if lambda < 0.0 {
                lo = lo.max(lambda);
            } else {
                hi = hi.min(lambda);
            }
        }
    }
    (lo.is_finite() && hi.is_finite()).then_some((lo, hi))
}

/// The thin wall of `nominal` (an island's polygon) `wall_width` wide: its centre line,
/// its ends half the width inside the polygon's tips, written `wall_width` wide.
#[must_use]
pub fn thin_wall(nominal: &Polygon, wall_width: Real) -> Option<Toolpath> {
    if !nominal.holes.is_empty() {
        return None;
    }
    let line = centre_line(&nominal.outer)?;
    let points = fit_ends(&nominal.outer, line, 0.5 * wall_width)?;
    Some(Toolpath {
        role: PathRole::WallOuter,
        closed: false,
        width: wall_width,
        points,
        travel: Vec::new(),
    })
}

/// The line of a tip: an island narrower than [`MIN_THIN_FRACTION`] of a line (an ear's
/// top, a spike's last sections) that no thin wall fits, which would otherwise be dropped
/// and leave the part short of its highest point. One line of [`MIN_THIN_FRACTION`] ×
/// `line_width` between the island's two farthest points (lengthened about its middle to
/// that width where it is shorter: a dot), so the tip is built to its height, a little
/// wider than the surface's section. `None` for a degenerate polygon.
#[must_use]
pub fn tip_line(nominal: &Polygon, line_width: Real) -> Option<Toolpath> {
    let ring = &nominal.outer;
    let mut best: Option<(Real, Point2, Point2)> = None;
    for (i, &a) in ring.iter().enumerate() {
        for &b in &ring[i + 1..] {
            let d = distance(a, b);
            if best.is_none_or(|(bd, _, _)| d > bd) {
                best = Some((d, a, b));
            }
        }
    }
    let (d, a, b) = best?;
    let width = MIN_THIN_FRACTION * line_width;
    let mid = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
    let dir = if d > 0.0 {
        [(b[0] - a[0]) / d, (b[1] - a[1]) / d]
    } else {
        [1.0, 0.0]
    };
    let half = 0.5 * d.max(width);
    let points = vec![
        [mid[0] - half * dir[0], mid[1] - half * dir[1]],
        [mid[0] + half * dir[0], mid[1] + half * dir[1]],
    ];
    (points.iter().all(|p| p[0].is_finite() && p[1].is_finite())).then_some(Toolpath {
        role: PathRole::WallOuter,
        closed: false,
        width,
        points,
        travel: Vec::new(),
    })
}

/// Whether a compensated island (`compensated`, inset by half of `width` from `nominal`)
/// is a thin wall; its line's width if so (the nominal mean width).
#[must_use]
pub fn thin_width(nominal: &Polygon, compensated: &[Polygon], width: Real) -> Option<Real> {
    let [c] = compensated else { return None };
    (c.holes.is_empty() && nominal.holes.is_empty() && mean_width(c) < THIN_FACTOR * width)
        .then(|| mean_width(nominal))
}

/// The width of one line that fills a strip `strip` wide in a layer `height` high: its
/// cross-section ([`super::cross_section`], a stadium) is `strip × height`, i.e. its
/// [`super::spacing`] is `strip` (PrusaSlicer's flow: `spacing = width − h (1 − π/4)`).
#[must_use]
pub fn filling_width(strip: Real, height: Real) -> Real {
    strip + height * (1.0 - std::f64::consts::FRAC_PI_4)
}

/// The mean width of a ring (a polygon with one hole): 2 A / P, as a ring has no ends
/// (the rectangle of [`mean_width`] would count two it does not have).
#[must_use]
pub fn ring_width(p: &Polygon) -> Real {
    let perimeter = p.perimeter();
    if perimeter > 0.0 {
        2.0 * p.area() / perimeter
    } else {
        0.0
    }
}

/// The closed line along the middle of ring `p`: its outer boundary moved in by half its
/// [`ring_width`]. `None` where that leaves no single loop.
///
/// # Errors
/// A polygon operation's refusal (non-finite data).
pub fn middle_loop(p: &Polygon) -> Result<Option<Vec<Point2>>, PolygonError> {
    let outer = Region::from_rings(std::slice::from_ref(&p.outer), FillRule::EvenOdd)?;
    let mid = outer.offset(-0.5 * ring_width(p), JOIN)?;
    let [m] = mid.polygons() else {
        return Ok(None);
    };
    Ok((m.outer.len() >= 3).then(|| m.outer.clone()))
}

/// A thin ring: an island with one hole (a tube's wall, a cup's side) narrower than two
/// perimeters, whose two loops of the line `width` (`spacing` apart) would overlap.
/// Where its compensated ring is narrower than [`THIN_FACTOR`] × `width` on average (the
/// nominal ring under 1.5 lines), one closed line along its middle (the compensated outer
/// boundary moved in by half its mean width) that fills the ring's mean width
/// ([`filling_width`] in a layer `height` high); where the nominal ring is narrower than
/// two spacings, two closed lines a quarter of its mean width W inside each side, each
/// filling W/2 — so a 0.6 mm tube wall deposits its volume, where two 0.45 mm loops
/// deposited +22%. Both are outer walls (each side of a tube is the part's surface).
/// Empty where the island is not such a ring.
///
/// # Errors
/// A polygon operation's refusal (non-finite data).
pub fn thin_ring(
    nominal: &Polygon,
    compensated: &[Polygon],
    width: Real,
    spacing: Real,
    height: Real,
) -> Result<Vec<Toolpath>, PolygonError> {
    let [c] = compensated else {
        return Ok(Vec::new());
    };
    if c.holes.len() != 1 || nominal.holes.len() != 1 {
        return Ok(Vec::new());
    }
    let wall = |points: Vec<Point2>, strip: Real| Toolpath {
        role: PathRole::WallOuter,
        closed: true,
        width: filling_width(strip, height),
        points,
        travel: Vec::new(),
    };
    let (wc, wn) = (ring_width(c), ring_width(nominal));
    if wc < THIN_FACTOR * width {
        return Ok(middle_loop(c)?
            .map(|points| wall(points, wn))
            .into_iter()
            .collect());
    }
    if !(wn < 2.0 * spacing) {
        return Ok(Vec::new());
    }
    // The compensated ring is half a line inside each side; a quarter of W is wanted.
    let quarter =
        Region::from_polygons(std::slice::from_ref(c))?.offset(0.5 * width - 0.25 * wn, JOIN)?;
    let [q] = quarter.polygons() else {
        return Ok(Vec::new());
    };
    let [hole] = q.holes.as_slice() else {
        return Ok(Vec::new());
    };
    if q.outer.len() < 3 || hole.len() < 3 {
        return Ok(Vec::new());
    }
    Ok(vec![
        wall(q.outer.clone(), 0.5 * wn),
        wall(hole.clone(), 0.5 * wn),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::{FillRule, Region, ring_length};

    fn strip(len: Real, w: Real) -> Polygon {
        Region::from_rings(
            &[vec![[0.0, 0.0], [len, 0.0], [len, w], [0.0, w]]],
            FillRule::EvenOdd,
        )
        .unwrap()
        .into_polygons()
        .remove(0)
    }

    #[test]
    fn a_strip_gets_one_line_down_its_middle() {
        let s = strip(10.0, 0.6);
        assert!((mean_width(&s) - 0.6).abs() < 1e-6);
        let wall = thin_wall(&s, 0.6).unwrap();
        assert!(!wall.closed);
        for p in &wall.points {
            assert!((p[1] - 0.3).abs() < 1e-9, "{p:?}");
        }
        let xs: Vec<Real> = wall.points.iter().map(|p| p[0]).collect();
        let (lo, hi) = (
            xs.iter().copied().fold(Real::INFINITY, Real::min),
            xs.iter().copied().fold(0.0, Real::max),
        );
        assert!(
            (lo - 0.3).abs() < 1e-6 && (hi - 9.7).abs() < 1e-6,
            "{lo} {hi}"
        );
        // Compensated by 0.225: a strip 0.15 wide is thin (mean width below 0.225).
        let c = Region::from_normalised(s.clone())
            .offset(-0.225, JOIN)
            .unwrap();
        assert!(thin_width(&s, c.polygons(), 0.45).is_some());
        let wide = strip(10.0, 1.2);
        let c = Region::from_normalised(wide.clone())
            .offset(-0.225, JOIN)
            .unwrap();
        assert!(thin_width(&wide, c.polygons(), 0.45).is_none());
    }

    #[test]
    fn a_thin_ring_gets_lines_that_fill_it() {
        let n = 96;
        let ring = |r: Real, ccw: bool| -> Vec<Point2> {
            (0..n)
                .map(|i| {
                    let t = std::f64::consts::TAU * Real::from(i) / Real::from(n);
                    let t = if ccw { t } else { -t };
                    [r * t.cos(), r * t.sin()]
                })
                .collect()
        };
        let (w, h) = (0.45, 0.2);
        let s = super::super::spacing(w, h);
        // A ring `outer` to `inner` and its compensation, half a line inside each side.
        let case = |outer: Real, inner: Real| {
            let nominal =
                Region::from_rings(&[ring(outer, true), ring(inner, false)], FillRule::EvenOdd)
                    .unwrap()
                    .into_polygons()
                    .remove(0);
            let comp = Region::from_rings(
                &[ring(outer - 0.5 * w, true), ring(inner + 0.5 * w, false)],
                FillRule::EvenOdd,
            )
            .unwrap();
            let paths = thin_ring(&nominal, comp.polygons(), w, s, h).unwrap();
            (nominal, paths)
        };
        // The deposit of the paths against the ring's area × height.
        let filled = |nominal: &Polygon, paths: &[Toolpath]| {
            let v: Real = paths
                .iter()
                .map(|p| super::super::cross_section(p.width, h) * ring_length(&p.points))
                .sum();
            v / (nominal.area() * h) - 1.0
        };
        // 0.6 mm (1.33 lines): one loop down the middle, filling it.
        let (nominal, paths) = case(10.0, 9.4);
        let [loop_] = paths.as_slice() else {
            panic!("{paths:?}")
        };
        assert!(loop_.closed);
        assert!(
            (loop_.width - filling_width(0.6, h)).abs() < 0.01,
            "{}",
            loop_.width
        );
        for p in &loop_.points {
            let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
            assert!((r - 9.7).abs() < 0.01, "{r}");
        }
        assert!(
            filled(&nominal, &paths).abs() < 0.01,
            "{}",
            filled(&nominal, &paths)
        );
        // 0.75 mm (1.67 lines, under two spacings): two loops a quarter inside each side.
        let (nominal, paths) = case(10.0, 9.25);
        let [a, b] = paths.as_slice() else {
            panic!("{paths:?}")
        };
        for (p, want) in [(a, 10.0 - 0.1875), (b, 9.25 + 0.1875)] {
            assert!(p.closed && p.role == PathRole::WallOuter);
            for q in &p.points {
                let r = (q[0] * q[0] + q[1] * q[1]).sqrt();
                assert!((r - want).abs() < 0.01, "{r} vs {want}");
            }
        }
        assert!(
            filled(&nominal, &paths).abs() < 0.01,
            "{}",
            filled(&nominal, &paths)
        );
        // Two spacings or wider keeps its perimeters.
        assert!(case(10.0, 10.0 - 2.0 * s - 0.01).1.is_empty());
    }

    #[test]
    fn a_tip_gets_a_line_through_its_farthest_points() {
        let tip = strip(0.1, 0.05);
        let line = tip_line(&tip, 0.45).unwrap();
        assert!((line.width - MIN_THIN_FRACTION * 0.45).abs() < 1e-12);
        // Shorter than the line is wide: a dot as long as the line is wide, about its middle.
        assert!(
            (line.length() - MIN_THIN_FRACTION * 0.45).abs() < 1e-9,
            "{line:?}"
        );
        let long = strip(0.5, 0.02);
        let line = tip_line(&long, 0.45).unwrap();
        assert!((line.length() - 0.5004).abs() < 1e-3, "{line:?}");
    }
}
