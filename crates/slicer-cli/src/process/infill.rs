//! Rectilinear infill: parallel lines clipped to a region, joined into zigzags where the
//! join is short and stays inside.
//!
//! The lines of every layer lie on one grid anchored at the origin (line k at signed
//! distance (k + ½) × spacing from it, across the lines' direction), so sparse infill
//! stacks line on line from layer to layer, and a region covered by lines `spacing` apart
//! is covered exactly: each line stands for the strip of `spacing` around it, and
//! Σ length × spacing is the region's area up to the ends of the strips.

use mls_core::{DisjointSets, Real};

use crate::polygon::{Point2, PolygonError, Region, distance};

/// One clipped piece of grid line `line`, from `t0` to `t1` (`t0 < t1`) along the lines'
/// direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Grid line index.
    pub line: i64,
    /// Start, along the direction.
    pub t0: Real,
    /// End, along the direction.
    pub t1: Real,
}

/// The grid of lines at `angle` (radians from +u) `spacing` apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineGrid {
    /// Unit direction of the lines.
    pub dir: Point2,
    /// Unit normal (the direction the line index grows in).
    pub normal: Point2,
    /// Distance between lines.
    pub spacing: Real,
}

impl LineGrid {
    /// Lines at `angle` radians, `spacing` apart.
    #[must_use]
    pub fn new(angle: Real, spacing: Real) -> Self {
        let (s, c) = angle.sin_cos();
        Self {
            dir: [c, s],
            normal: [-s, c],
            spacing,
        }
    }

    /// The point at `t` along line `k`.
    #[must_use]
    pub fn point(&self, k: i64, t: Real) -> Point2 {
        #[expect(clippy::cast_precision_loss, reason = "line indices are small")]
        let c = (k as Real + 0.5) * self.spacing;
        [
            self.normal[0] * c + self.dir[0] * t,
            self.normal[1] * c + self.dir[1] * t,
        ]
    }

    /// Coordinates of `p` along the direction and across it.
    #[must_use]
    pub fn coords(&self, p: Point2) -> (Real, Real) {
        (
            p[0] * self.dir[0] + p[1] * self.dir[1],
            p[0] * self.normal[0] + p[1] * self.normal[1],
        )
    }

    /// The index of the line through `p` (nearest).
    #[must_use]
    pub fn line_of(&self, p: Point2) -> i64 {
        #[expect(clippy::cast_possible_truncation, reason = "line indices are small")]
        let k = (self.coords(p).1 / self.spacing - 0.5).round() as i64;
        k
    }

    /// Every grid line crossing `region`, clipped to it: pieces sorted by line, then
    /// along it.
    ///
    /// # Errors
    /// [`PolygonError::BadCoordinate`] for a non-finite grid (a zero spacing).
    pub fn clip(&self, region: &Region) -> Result<Vec<Piece>, PolygonError> {
        let Some(_) = region.bounds() else {
            return Ok(Vec::new());
        };
        let (mut t_lo, mut t_hi, mut c_lo, mut c_hi) = (
            Real::INFINITY,
            Real::NEG_INFINITY,
            Real::INFINITY,
            Real::NEG_INFINITY,
        );
        for ring in region.rings() {
            for &p in ring {
                let (t, c) = self.coords(p);
                t_lo = t_lo.min(t);
                t_hi = t_hi.max(t);
                c_lo = c_lo.min(c);
                c_hi = c_hi.max(c);
            }
        }
        #[expect(clippy::cast_possible_truncation, reason = "line indices are small")]
        let (k_lo, k_hi) = (
            (c_lo / self.spacing - 0.5).floor() as i64,
            (c_hi / self.spacing - 0.5).ceil() as i64,
        );
        let margin = 1.0 + 0.01 * (t_hi - t_lo);
        let lines: Vec<Vec<Point2>> = (k_lo..=k_hi)
            .map(|k| vec![self.point(k, t_lo - margin), self.point(k, t_hi + margin)])
            .collect();
        let mut pieces: Vec<Piece> = region
            .clip_polylines(&lines)?
            .into_iter()
            .filter_map(|pts| {
                let (a, b) = (*pts.first()?, *pts.last()?);
                let (ta, tb) = (self.coords(a).0, self.coords(b).0);
                let line = self.line_of([0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]);
                (tb != ta).then_some(Piece {
                    line,
                    t0: ta.min(tb),
                    t1: ta.max(tb),
                })
            })
            .collect();
        pieces.sort_by(|a, b| a.line.cmp(&b.line).then(a.t0.total_cmp(&b.t0)));
        Ok(pieces)
    }
}

/// A zigzag of infill lines: the polyline, and its joins (by the index of their first
/// point: segment i runs from point i to i + 1).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Zigzag {
    /// The points, (u, v) in mm.
    pub points: Vec<Point2>,
    /// The segments that join two lines, ascending.
    pub joins: Vec<usize>,
}

/// Rectilinear infill of `region`: lines at `angle` radians, `spacing` apart, clipped to
/// it and chained into zigzags. Consecutive lines are joined at the ends where the joint
/// is at most `max_join` long and lies inside the region (checked at its quarter points),
/// else a new path starts.
///
/// # Errors
/// As [`LineGrid::clip`].
pub fn rectilinear(
    region: &Region,
    angle: Real,
    spacing: Real,
    max_join: Real,
) -> Result<Vec<Zigzag>, PolygonError> {
    let grid = LineGrid::new(angle, spacing);
    let pieces = grid.clip(region)?;
    Ok(chain(&grid, &pieces, region, max_join))
}

/// Joins pieces into zigzag polylines (see [`rectilinear`]).
fn chain(grid: &LineGrid, pieces: &[Piece], region: &Region, max_join: Real) -> Vec<Zigzag> {
    let mut used = vec![false; pieces.len()];
    let mut paths = Vec::new();
    for start in 0..pieces.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let p = pieces[start];
        let mut path = vec![grid.point(p.line, p.t0), grid.point(p.line, p.t1)];
        let mut joins = Vec::new();
        let (mut line, mut at_end, mut forward) = (p.line, p.t1, true);
        let mut next = start + 1;
        loop {
            // The unused piece of the next line whose near end is closest to where the
            // path stands.
            while next < pieces.len() && pieces[next].line <= line {
                next += 1;
            }
            let mut best: Option<(usize, Real)> = None;
            let mut j = next;
            while j < pieces.len() && pieces[j].line == line + 1 {
                if !used[j] {
                    let q = pieces[j];
                    let near = if forward { q.t1 } else { q.t0 };
                    let d = (near - at_end).abs();
                    if best.is_none_or(|(_, bd)| d < bd) {
                        best = Some((j, d));
                    }
                }
                j += 1;
            }
            let Some((j, _)) = best else { break };
            let q = pieces[j];
            let (from_t, to_t) = if forward { (q.t1, q.t0) } else { (q.t0, q.t1) };
            let a = grid.point(line, at_end);
            let b = grid.point(q.line, from_t);
            if distance(a, b) > max_join || !join_inside(region, a, b) {
                break;
            }
            used[j] = true;
            joins.push(path.len() - 1);
            path.push(b);
            path.push(grid.point(q.line, to_t));
            line = q.line;
            at_end = to_t;
            forward = !forward;
        }
        paths.push(Zigzag {
            points: path,
            joins,
        });
    }
    paths
}

/// Rectilinear infill of `region` connected along its boundary (PrusaSlicer's
/// `infill_anchor_max`, Cura's "connect infill lines"): lines at `angle` radians,
/// `spacing` apart, each end on the boundary; two ends next to each other along a ring of
/// the boundary (no other line ends between them) are joined by the boundary's arc between
/// them when it is at most `max_arc` long and no longer than the longer of the two lines.
/// The arcs are taken shortest first, each end at
/// most once and never closing a loop, so the lines become open paths: a zigzag on a convex
/// region, and across a region's holes and notches the chains joined where the boundary
/// allows, where [`rectilinear`]'s straight joins break.
///
/// The lines are cut by the rings themselves (a crossing counted where a ring's edge has
/// one end at or below a line and the other above it, so every line crosses every closed
/// ring an even number of times), so each end knows the ring and the arc length it lies at.
#[must_use]
pub fn connected(region: &Region, angle: Real, spacing: Real, max_arc: Real) -> Vec<Zigzag> {
    let grid = LineGrid::new(angle, spacing);
    if !(spacing > 0.0 && spacing.is_finite()) {
        return Vec::new();
    }
    let rings: Vec<Ring> = region.rings().filter_map(Ring::new).collect();
    // Every crossing of a grid line with a ring edge.
    let mut crossings: Vec<Crossing> = Vec::new();
    for (r, ring) in rings.iter().enumerate() {
        let n = ring.points.len();
        for i in 0..n {
            let (a, b) = (ring.points[i], ring.points[(i + 1) % n]);
            let ((ta, ca), (tb, cb)) = (grid.coords(a), grid.coords(b));
            let (lo, hi) = (ca.min(cb), ca.max(cb));
            #[expect(clippy::cast_possible_truncation, reason = "line indices are small")]
            let (k_lo, k_hi) = (
                (lo / spacing - 0.5).ceil() as i64,
                (hi / spacing - 0.5).ceil() as i64,
            );
            for k in k_lo..k_hi.max(k_lo) {
                #[expect(clippy::cast_precision_loss, reason = "line indices are small")]
                let c = (k as Real + 0.5) * spacing;
                // Half-open: one end at or below the line, the other above it.
                if (ca <= c) == (cb <= c) {
                    continue;
                }
                let u = (c - ca) / (cb - ca);
                crossings.push(Crossing {
                    line: k,
                    t: ta + u * (tb - ta),
                    ring: r,
                    edge: i,
                    s: ring.arc[i] + u * (ring.arc[i + 1] - ring.arc[i]),
                });
            }
        }
    }
    crossings.sort_by(|a, b| a.line.cmp(&b.line).then(a.t.total_cmp(&b.t)));
    // Pieces between consecutive crossings of a line (even-odd); their ends, two a piece.
    let mut pieces: Vec<Piece> = Vec::new();
    let mut ends: Vec<Crossing> = Vec::new();
    let mut i = 0;
    while i < crossings.len() {
        let line = crossings[i].line;
        let mut j = i;
        while j < crossings.len() && crossings[j].line == line {
            j += 1;
        }
        for pair in crossings[i..j].chunks_exact(2) {
            if pair[1].t - pair[0].t > 1e-9 * spacing {
                pieces.push(Piece {
                    line,
                    t0: pair[0].t,
                    t1: pair[1].t,
                });
                ends.extend_from_slice(pair);
            }
        }
        i = j;
    }
    // Candidate arcs: neighbouring ends along each ring.
    let mut arcs: Vec<(Real, usize, usize)> = Vec::new();
    for (r, ring) in rings.iter().enumerate() {
        let mut on: Vec<usize> = (0..ends.len()).filter(|&e| ends[e].ring == r).collect();
        on.sort_by(|&a, &b| ends[a].s.total_cmp(&ends[b].s).then(a.cmp(&b)));
        let m = on.len();
        if m < 2 {
            continue;
        }
        for w in 0..m {
            let (a, b) = (on[w], on[(w + 1) % m]);
            let len = (ends[b].s - ends[a].s).rem_euclid(ring.length());
            // No longer than the longer line it joins: in a narrow band (lines as short as
            // the arcs between them) the arcs would double the lines' deposit.
            let line = |e: usize| pieces[e / 2].t1 - pieces[e / 2].t0;
            if a / 2 != b / 2 && len <= max_arc && len <= line(a).max(line(b)) {
                arcs.push((len, a, b));
            }
        }
    }
    arcs.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    let mut sets = DisjointSets::new(pieces.len());
    // For each end, the end it is joined to and whether the arc runs forward from it.
    let mut link: Vec<Option<(usize, bool)>> = vec![None; ends.len()];
    for &(_, a, b) in &arcs {
        if link[a].is_none() && link[b].is_none() && sets.union(a / 2, b / 2) {
            link[a] = Some((b, true));
            link[b] = Some((a, false));
        }
    }
    // Walk every chain from a free end.
    let point = |e: usize| {
        let p = pieces[e / 2];
        grid.point(p.line, if e.is_multiple_of(2) { p.t0 } else { p.t1 })
    };
    let mut seen = vec![false; pieces.len()];
    let mut paths = Vec::new();
    for start in 0..pieces.len() {
        if seen[start] {
            continue;
        }
        let Some(mut e) = [2 * start, 2 * start + 1]
            .into_iter()
            .find(|&e| link[e].is_none())
        else {
            continue; // inside a chain: reached from one of its free ends
        };
        let mut path = Zigzag::default();
        loop {
            seen[e / 2] = true;
            let other = e ^ 1;
            path.points.push(point(e));
            path.points.push(point(other));
            let Some((next, forward)) = link[other] else {
                break;
            };
            let (from, to) = if forward {
                (other, next)
            } else {
                (next, other)
            };
            let mut arc = rings[ends[from].ring].between(&ends[from], &ends[to]);
            if !forward {
                arc.reverse();
            }
            for p in arc {
                path.joins.push(path.points.len() - 1);
                path.points.push(p);
            }
            path.joins.push(path.points.len() - 1);
            e = next;
        }
        paths.push(path);
    }
    paths
}

/// Where a grid line crosses a ring's edge.
#[derive(Debug, Clone, Copy)]
struct Crossing {
    line: i64,
    /// Along the line.
    t: Real,
    ring: usize,
    /// The edge from point `edge` to the next.
    edge: usize,
    /// Arc length along the ring.
    s: Real,
}

/// A closed ring and the arc length at each of its points (`arc[n]` is its length).
struct Ring<'a> {
    points: &'a [Point2],
    arc: Vec<Real>,
}

impl<'a> Ring<'a> {
    fn new(points: &'a [Point2]) -> Option<Self> {
        if points.len() < 3 {
            return None;
        }
        let n = points.len();
        let mut arc = Vec::with_capacity(n + 1);
        arc.push(0.0);
        for i in 0..n {
            arc.push(arc[i] + distance(points[i], points[(i + 1) % n]));
        }
        (arc[n] > 0.0).then_some(Self { points, arc })
    }

    fn length(&self) -> Real {
        self.arc[self.points.len()]
    }

    /// The ring's points strictly between `a` and `b`, forward along the ring.
    fn between(&self, a: &Crossing, b: &Crossing) -> Vec<Point2> {
        let n = self.points.len();
        let total = self.length();
        let len = (b.s - a.s).rem_euclid(total);
        let mut out = Vec::new();
        for k in 1..=n {
            let v = a.edge + k;
            #[expect(clippy::cast_precision_loss, reason = "turns are 0 or 1")]
            let along = self.arc[v % n] + total * (v / n) as Real - a.s;
            if along >= len {
                break;
            }
            if along > 0.0 {
                out.push(self.points[v % n]);
            }
        }
        out
    }
}

/// Whether the joint from `a` to `b` stays inside `region` (at its quarter points).
fn join_inside(region: &Region, a: Point2, b: Point2) -> bool {
    [0.25, 0.5, 0.75]
        .iter()
        .all(|&s| region.contains([a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::{FillRule, polyline_length};

    fn disc(r: Real) -> Region {
        let ring: Vec<Point2> = (0..720)
            .map(|i| {
                let t = std::f64::consts::TAU * f64::from(i) / 720.0;
                [r * t.cos(), r * t.sin()]
            })
            .collect();
        Region::from_rings(&[ring], FillRule::EvenOdd).unwrap()
    }

    #[test]
    fn lines_cover_the_area_and_chain_into_one_zigzag_on_a_disc() {
        let region = disc(10.0);
        let spacing = 0.4;
        let grid = LineGrid::new(0.7, spacing);
        let pieces = grid.clip(&region).unwrap();
        let covered: Real = pieces.iter().map(|p| (p.t1 - p.t0) * spacing).sum();
        let area = region.area();
        assert!((covered - area).abs() < 0.005 * area, "{covered} vs {area}");
        let paths = rectilinear(&region, 0.7, spacing, 3.0 * spacing).unwrap();
        // A convex region is one zigzag, but where the boundary runs along the lines (the
        // first and last lines) the joins are too long.
        assert!(paths.len() <= 5, "{} paths", paths.len());
        let len: Real = paths.iter().map(|p| polyline_length(&p.points)).sum();
        assert!(paths.iter().any(|p| !p.joins.is_empty()));
        assert!(len > covered / spacing, "the joins add to the lines");
    }

    #[test]
    fn a_region_with_a_hole_keeps_lines_out_of_it() {
        let ring = disc(10.0).into_polygons().remove(0).outer;
        let hole: Vec<Point2> = disc(4.0).into_polygons().remove(0).outer;
        let region = Region::from_rings(&[ring, hole], FillRule::EvenOdd).unwrap();
        let paths = rectilinear(&region, 0.0, 1.0, 3.0).unwrap();
        assert!(paths.len() >= 2);
        for path in &paths {
            for w in path.points.windows(2) {
                let m = [0.5 * (w[0][0] + w[1][0]), 0.5 * (w[0][1] + w[1][1])];
                assert!(m[0].hypot(m[1]) > 4.0 - 1e-6, "{m:?}");
            }
        }
    }

    /// Whether every segment's midpoint lies in `region` grown by `tol`.
    fn within(region: &Region, paths: &[Zigzag], tol: Real) -> bool {
        let grown = region
            .offset(tol, crate::polygon::Join::Miter { limit: 3.0 })
            .unwrap();
        paths.iter().all(|p| {
            p.points
                .windows(2)
                .all(|w| grown.contains([0.5 * (w[0][0] + w[1][0]), 0.5 * (w[0][1] + w[1][1])]))
        })
    }

    #[test]
    fn connected_lines_cover_a_disc_in_one_path_along_its_boundary() {
        let region = disc(10.0);
        let spacing = 2.0;
        let paths = connected(&region, 0.7, spacing, 5.0 * spacing);
        assert_eq!(paths.len(), 1, "a disc is one chain");
        // The lines alone (joins left out) cover the disc's area, one strip a line.
        let p = &paths[0];
        let mut lines = 0.0;
        for (i, w) in p.points.windows(2).enumerate() {
            if !p.joins.contains(&i) {
                lines += distance(w[0], w[1]);
            }
        }
        let area = region.area();
        assert!(
            (lines * spacing - area).abs() < 0.03 * area,
            "{lines} × {spacing} vs {area}"
        );
        assert!(within(&region, &paths, 1e-6));
        // The same lines as the clipped grid.
        let pieces = LineGrid::new(0.7, spacing).clip(&region).unwrap();
        let clipped: Real = pieces.iter().map(|p| p.t1 - p.t0).sum();
        assert!(
            (lines - clipped).abs() < 1e-6 * clipped,
            "{lines} vs {clipped}"
        );
    }

    #[test]
    fn connected_lines_run_around_a_hole_where_straight_joins_break() {
        let ring = disc(10.0).into_polygons().remove(0).outer;
        let hole: Vec<Point2> = disc(4.0).into_polygons().remove(0).outer;
        let region = Region::from_rings(&[ring, hole], FillRule::EvenOdd).unwrap();
        let spacing = 2.0;
        let straight = rectilinear(&region, 0.3, spacing, 3.0 * spacing).unwrap();
        let joined = connected(&region, 0.3, spacing, 5.0 * spacing);
        assert!(
            joined.len() < straight.len(),
            "{} vs {}",
            joined.len(),
            straight.len()
        );
        assert!(joined.len() <= 3, "{} paths", joined.len());
        // Nothing crosses the hole.
        for path in &joined {
            for w in path.points.windows(2) {
                let m = [0.5 * (w[0][0] + w[1][0]), 0.5 * (w[0][1] + w[1][1])];
                assert!(m[0].hypot(m[1]) > 4.0 - 0.05, "{m:?}");
            }
        }
        assert!(within(&region, &joined, 1e-6));
        // Every join is an arc of the boundary no longer than the limit.
        for path in &joined {
            let mut run = 0.0;
            for (i, w) in path.points.windows(2).enumerate() {
                if path.joins.contains(&i) {
                    run += distance(w[0], w[1]);
                } else {
                    assert!(run <= 5.0 * spacing + 1e-9, "{run}");
                    run = 0.0;
                }
            }
        }
    }

    #[test]
    fn connected_lines_of_an_empty_region_or_a_bad_spacing_are_none() {
        assert!(connected(&Region::default(), 0.0, 1.0, 5.0).is_empty());
        assert!(connected(&disc(1.0), 0.0, 0.0, 5.0).is_empty());
        assert!(connected(&disc(1.0), 0.0, Real::NAN, 5.0).is_empty());
    }
}
