//! Rectilinear infill: parallel lines clipped to a region, joined into zigzags where the
//! join is short and stays inside.
//!
//! The lines of every layer lie on one grid anchored at the origin (line k at signed
//! distance (k + ½) × spacing from it, across the lines' direction), so sparse infill
//! stacks line on line from layer to layer, and a region covered by lines `spacing` apart
//! is covered exactly: each line stands for the strip of `spacing` around it, and
//! Σ length × spacing is the region's area up to the ends of the strips.

use mls_core::Real;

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
}
