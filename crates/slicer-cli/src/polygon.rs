//! Planar polygon work in layer coordinates: booleans (union, intersection, difference),
//! offsets (buffering) and clipping of polylines by a region, on the i_overlay library
//! (pure Rust, the engine under `geo`'s booleans). No i_overlay type is public: moving to
//! another engine touches this file only.
//!
//! Coordinates are `[u, v]` pairs in one plane, usually a layer's
//! ([`crate::LayerFrame::to_layer`], scaled to millimetres by the process stage). A
//! [`Region`] is a set of disjoint [`Polygon`]s with holes, normalised as the JSON contours
//! are: outer rings counter-clockwise, holes clockwise, seen from +axis (positive (u, v)
//! area for outer rings). Every operation returns a normalised region; none panics on
//! data that passed [`Region::from_rings`] (which refuses non-finite or huge coordinates).
//!
//! Entry points: [`Region::from_rings`] (rings with a [`FillRule`], e.g. a layer's closed
//! contours), [`Region::union`], [`Region::intersection`], [`Region::difference`],
//! [`Region::union_all`] / [`Region::intersection_all`] (e.g. a containment outline over
//! the sections of a layer), [`Region::offset`], [`Region::clip_polylines`],
//! [`Region::area`], [`Region::contains`].
//!
//! Precision: the engine snaps each operation's input onto an integer grid spanning its
//! bounding box with 2³⁰ steps (0.15 nm for a 150 mm part), so results are exact to that
//! grid and consistent between operations.
//!
//! ```
//! use mls_slicer::polygon::{FillRule, Join, Region};
//!
//! let square = vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
//! let hole = vec![[4.0, 4.0], [4.0, 6.0], [6.0, 6.0], [6.0, 4.0]];
//! let part = Region::from_rings(&[square, hole], FillRule::EvenOdd)?;
//! assert!((part.area() - 96.0).abs() < 1e-9);
//! // Inset by 1: the outer ring shrinks, the hole grows.
//! let inset = part.offset(-1.0, Join::Miter { limit: 3.0 })?;
//! assert!((inset.area() - (64.0 - 16.0)).abs() < 1e-6);
//! // A line across is clipped to the parts inside.
//! let pieces = inset.clip_polylines(&[vec![[-5.0, 5.0], [15.0, 5.0]]])?;
//! assert_eq!(pieces.len(), 2);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use i_overlay::core::fill_rule::FillRule as EngineFill;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::core::solver::Solver;
use i_overlay::float::clip::FloatClip as _;
use i_overlay::float::simplify::SimplifyShape as _;
use i_overlay::float::single::SingleFloatOverlay as _;
use i_overlay::mesh::float::outline::offset::OutlineOffset as _;
use i_overlay::mesh::float::style::{LineJoin, OutlineStyle};
use i_overlay::string::clip::ClipRule;
use mls_core::Real;

/// A point of the plane, `[u, v]`.
pub type Point2 = [Real; 2];

/// Largest coordinate (and offset) accepted: far inside the engine's limit (2⁵⁰⁰ for f64),
/// far beyond any part.
pub const MAX_COORDINATE: Real = 1e100;

/// How overlapping or nested rings make a region in [`Region::from_rings`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FillRule {
    /// Inside where a ray crosses an odd number of rings: nesting decides, orientation does
    /// not (robust to a ring traced the wrong way round).
    #[default]
    EvenOdd,
    /// Inside where the winding number is not zero: orientation decides (outer rings
    /// counter-clockwise, holes clockwise).
    NonZero,
}

impl FillRule {
    fn engine(self) -> EngineFill {
        match self {
            FillRule::EvenOdd => EngineFill::EvenOdd,
            FillRule::NonZero => EngineFill::NonZero,
        }
    }
}

/// How an offset joins the moved edges at a corner that opens up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Join {
    /// Sharp corners, cut off (bevelled) where the miter would reach further than `limit`
    /// × the offset distance (Clipper's miter limit; PrusaSlicer's perimeters use 3).
    Miter {
        /// The miter limit, ≥ 1.
        limit: Real,
    },
    /// Circular arcs, each chord at most `max_angle` radians of arc.
    Round {
        /// Largest angle of one chord of the arc, radians in (0, π/4].
        max_angle: Real,
    },
    /// Corners cut off straight.
    Bevel,
}

/// A polygon with holes: an outer ring (counter-clockwise) and hole rings (clockwise),
/// each implicitly closed (the last point connects to the first, which is not repeated).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Polygon {
    /// The outer boundary, counter-clockwise.
    pub outer: Vec<Point2>,
    /// The holes, clockwise.
    pub holes: Vec<Vec<Point2>>,
}

impl Polygon {
    /// Length of every ring (outer and holes).
    #[must_use]
    pub fn perimeter(&self) -> Real {
        self.rings().map(ring_length).sum()
    }

    /// Area: the outer ring's minus the holes'.
    #[must_use]
    pub fn area(&self) -> Real {
        signed_area(&self.outer) + self.holes.iter().map(|h| signed_area(h)).sum::<Real>()
    }

    /// The outer ring first, then the holes.
    pub fn rings(&self) -> impl Iterator<Item = &[Point2]> {
        std::iter::once(self.outer.as_slice()).chain(self.holes.iter().map(Vec::as_slice))
    }

    /// Whether `p` is inside (on the outer ring's side of every ring; boundary points
    /// either way).
    #[must_use]
    pub fn contains(&self, p: Point2) -> bool {
        self.rings().filter(|r| crosses(r, p)).count() % 2 == 1
    }
}

/// Mean width, as a share of an offset's distance, below which [`Region::offset`] takes a
/// polygon or a hole for the booleans' debris and leaves it out. Grown, a spike (a ring
/// out and back along one line, no area) would become a band twice the distance wide where
/// the region has none, and the engine's outline of a few hundred of them takes seconds (a
/// bunny layer's sparse infill: 164 spikes beside its one polygon, 15 s for one offset).
pub const DEBRIS_WIDTH: Real = 1e-3;

/// Why a polygon operation refused its input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PolygonError {
    /// A coordinate is NaN, infinite or larger than [`MAX_COORDINATE`].
    ///
    /// How to fix: the data has a bad point; check the input.
    #[error("point {point} of ring {ring} is not finite or too large")]
    BadCoordinate {
        /// Index of the ring (or polyline).
        ring: usize,
        /// Index of the point in it.
        point: usize,
    },
    /// An offset distance or join parameter is NaN, infinite or out of range.
    #[error("{what} = {value} is out of range")]
    BadParameter {
        /// Which parameter.
        what: &'static str,
        /// Its value.
        value: Real,
    },
}

/// A region of the plane: disjoint polygons with holes, outer rings counter-clockwise and
/// holes clockwise. Built from rings by [`Region::from_rings`]; every operation returns a
/// new region.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Region {
    polygons: Vec<Polygon>,
}

/// The engine's shapes: per polygon, the outer ring then the holes.
type Shapes = Vec<Vec<Vec<Point2>>>;

impl Region {
    /// The empty region.
    #[must_use]
    pub const fn empty() -> Self {
        Self {
            polygons: Vec::new(),
        }
    }

    /// The region `rings` enclose under `rule`; rings may overlap, nest or cross
    /// themselves (the rule resolves them). Rings of fewer than three points enclose
    /// nothing.
    ///
    /// # Errors
    /// [`PolygonError::BadCoordinate`] for a non-finite or huge coordinate.
    pub fn from_rings(rings: &[Vec<Point2>], rule: FillRule) -> Result<Self, PolygonError> {
        check_paths(rings)?;
        let rings: Vec<Vec<Point2>> = rings.iter().filter(|r| r.len() >= 3).cloned().collect();
        if rings.is_empty() {
            return Ok(Self::empty());
        }
        Ok(Self::from_shapes(rings.simplify_shape(rule.engine())))
    }

    /// The region of `polygons` (which may overlap; their union is taken).
    ///
    /// # Errors
    /// As [`Region::from_rings`].
    pub fn from_polygons(polygons: &[Polygon]) -> Result<Self, PolygonError> {
        let shapes: Shapes = polygons.iter().map(polygon_to_shape).collect();
        for shape in &shapes {
            check_paths(shape)?;
        }
        if shapes.is_empty() {
            return Ok(Self::empty());
        }
        Ok(Self::from_shapes(
            shapes.simplify_shape(EngineFill::NonZero),
        ))
    }

    /// The region of one polygon taken from a region (already normalised and disjoint),
    /// without an engine pass.
    #[must_use]
    pub fn from_normalised(polygon: Polygon) -> Self {
        Self {
            polygons: vec![polygon],
        }
    }

    /// The region of the polygons `keep` accepts (a subset of disjoint polygons stays
    /// normalised, without an engine pass).
    #[must_use]
    pub fn filtered(&self, keep: impl Fn(&Polygon) -> bool) -> Self {
        Self {
            polygons: self.polygons.iter().filter(|p| keep(p)).cloned().collect(),
        }
    }

    fn from_shapes(shapes: Shapes) -> Self {
        let polygons = shapes
            .into_iter()
            .filter_map(|shape| {
                let mut rings = shape.into_iter();
                let outer = rings.next()?;
                (outer.len() >= 3).then(|| Polygon {
                    outer,
                    holes: rings.filter(|h| h.len() >= 3).collect(),
                })
            })
            .collect();
        Self { polygons }
    }

    fn shapes(&self) -> Shapes {
        self.polygons.iter().map(polygon_to_shape).collect()
    }

    /// [`Self::shapes`] less the booleans' debris: polygons and holes whose mean width
    /// (2 × area / length) is under `width` — a spike out and back along one line, a
    /// sliver below the engine's resolution.
    fn shapes_without_debris(&self, width: Real) -> Shapes {
        let solid = |ring: &[Point2]| 2.0 * signed_area(ring).abs() >= width * ring_length(ring);
        self.polygons
            .iter()
            .filter(|p| solid(&p.outer))
            .map(|p| {
                std::iter::once(p.outer.clone())
                    .chain(p.holes.iter().filter(|h| solid(h)).cloned())
                    .collect()
            })
            .collect()
    }

    /// The polygons.
    #[must_use]
    pub fn polygons(&self) -> &[Polygon] {
        &self.polygons
    }

    /// The polygons, by value.
    #[must_use]
    pub fn into_polygons(self) -> Vec<Polygon> {
        self.polygons
    }

    /// Whether the region covers nothing.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.polygons.is_empty()
    }

    /// Every ring: per polygon the outer ring, then its holes.
    pub fn rings(&self) -> impl Iterator<Item = &[Point2]> {
        self.polygons.iter().flat_map(Polygon::rings)
    }

    /// Area covered.
    #[must_use]
    pub fn area(&self) -> Real {
        self.polygons.iter().map(Polygon::area).sum()
    }

    /// Total length of every ring (outer and holes).
    #[must_use]
    pub fn perimeter(&self) -> Real {
        self.rings().map(ring_length).sum()
    }

    /// The bounding box `[min, max]`, `None` when empty.
    #[must_use]
    pub fn bounds(&self) -> Option<[Point2; 2]> {
        bounds_of(self.polygons.iter().flat_map(|p| p.outer.iter().copied()))
    }

    /// Whether `p` lies inside (boundary points either way).
    #[must_use]
    pub fn contains(&self, p: Point2) -> bool {
        self.polygons.iter().any(|poly| poly.contains(p))
    }

    fn overlay(&self, other: &Region, rule: OverlayRule) -> Region {
        Self::from_shapes(
            self.shapes()
                .overlay(&other.shapes(), rule, EngineFill::NonZero),
        )
    }

    /// Points in `self` or in `other`.
    #[must_use]
    pub fn union(&self, other: &Region) -> Region {
        match (self.is_empty(), other.is_empty()) {
            (true, _) => other.clone(),
            (_, true) => self.clone(),
            _ => self.overlay(other, OverlayRule::Union),
        }
    }

    /// Points in both.
    #[must_use]
    pub fn intersection(&self, other: &Region) -> Region {
        if self.is_empty() || other.is_empty() {
            return Region::empty();
        }
        self.overlay(other, OverlayRule::Intersect)
    }

    /// Points in `self` but not in `other`.
    #[must_use]
    pub fn difference(&self, other: &Region) -> Region {
        if self.is_empty() || other.is_empty() {
            return self.clone();
        }
        self.overlay(other, OverlayRule::Difference)
    }

    /// The union of all `regions` in one operation.
    #[must_use]
    pub fn union_all<'a>(regions: impl IntoIterator<Item = &'a Region>) -> Region {
        let shapes: Shapes = regions.into_iter().flat_map(Region::shapes).collect();
        if shapes.is_empty() {
            return Region::empty();
        }
        Self::from_shapes(shapes.simplify_shape(EngineFill::NonZero))
    }

    /// The intersection of all `regions`; `None` for no regions at all (the whole plane).
    #[must_use]
    pub fn intersection_all<'a>(regions: impl IntoIterator<Item = &'a Region>) -> Option<Region> {
        let mut regions = regions.into_iter();
        let mut acc = regions.next()?.clone();
        for r in regions {
            if acc.is_empty() {
                break;
            }
            acc = acc.intersection(r);
        }
        Some(acc)
    }

    /// The region grown by `delta` (> 0) or shrunk by `-delta` (< 0): outer rings move
    /// out and holes in by `delta`. Parts narrower than `2 |delta|` vanish when shrinking;
    /// close parts merge when growing.
    ///
    /// # Errors
    /// [`PolygonError::BadParameter`] for a non-finite or huge `delta`, or a miter limit
    /// below 1 or a round-join angle outside (0, π/4].
    pub fn offset(&self, delta: Real, join: Join) -> Result<Region, PolygonError> {
        if !(delta.is_finite() && delta.abs() <= MAX_COORDINATE) {
            return Err(PolygonError::BadParameter {
                what: "offset",
                value: delta,
            });
        }
        let line_join = match join {
            Join::Miter { limit } => {
                if !(limit >= 1.0 && limit.is_finite()) {
                    return Err(PolygonError::BadParameter {
                        what: "miter limit",
                        value: limit,
                    });
                }
                // A corner of interior angle θ has a miter of delta / sin(θ/2): longer
                // than limit × delta below θ = 2 asin(1/limit).
                LineJoin::Miter(2.0 * (1.0 / limit).asin())
            }
            Join::Round { max_angle } => {
                if !(max_angle > 0.0 && max_angle <= std::f64::consts::FRAC_PI_4) {
                    return Err(PolygonError::BadParameter {
                        what: "round join angle",
                        value: max_angle,
                    });
                }
                LineJoin::Round(max_angle)
            }
            Join::Bevel => LineJoin::Bevel,
        };
        if self.is_empty() {
            return Ok(Region::empty());
        }
        if delta == 0.0 {
            return Ok(self.clone());
        }
        let style = OutlineStyle::new(delta).line_join(line_join);
        let shapes = self.shapes_without_debris(DEBRIS_WIDTH * delta.abs());
        if shapes.is_empty() {
            return Ok(Region::empty());
        }
        Ok(Self::from_shapes(shapes.outline(&style)))
    }

    /// The parts of `polylines` inside the region, each a polyline (two or more points).
    /// Pieces along the boundary are left out.
    ///
    /// # Errors
    /// [`PolygonError::BadCoordinate`] for a non-finite or huge coordinate.
    pub fn clip_polylines(
        &self,
        polylines: &[Vec<Point2>],
    ) -> Result<Vec<Vec<Point2>>, PolygonError> {
        check_paths(polylines)?;
        if self.is_empty() || polylines.is_empty() {
            return Ok(Vec::new());
        }
        let rule = ClipRule {
            invert: false,
            boundary_included: false,
        };
        let lines: Vec<Vec<Point2>> = polylines.iter().filter(|l| l.len() >= 2).cloned().collect();
        // The segment tree: many parallel lines against a ring make the engine's default
        // (pairwise lists below 2000 segments) about four times slower.
        Ok(lines
            .clip_by_with_solver(&self.shapes(), EngineFill::NonZero, rule, Solver::TREE)
            .into_iter()
            .filter(|p| p.len() >= 2)
            .collect())
    }
}

/// The signed area of a closed ring (positive when counter-clockwise).
#[must_use]
pub fn signed_area(ring: &[Point2]) -> Real {
    let n = ring.len();
    if n < 3 {
        return 0.0;
    }
    let mut sum = 0.0;
    for i in 0..n {
        let a = ring[i];
        let b = ring[(i + 1) % n];
        sum += a[0] * b[1] - b[0] * a[1];
    }
    0.5 * sum
}

/// Length of a closed ring, the closing edge included.
#[must_use]
pub fn ring_length(ring: &[Point2]) -> Real {
    let n = ring.len();
    if n < 2 {
        return 0.0;
    }
    (0..n).map(|i| distance(ring[i], ring[(i + 1) % n])).sum()
}

/// Length of an open polyline.
#[must_use]
pub fn polyline_length(line: &[Point2]) -> Real {
    line.windows(2).map(|w| distance(w[0], w[1])).sum()
}

/// Distance between two points.
#[must_use]
pub fn distance(a: Point2, b: Point2) -> Real {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

/// The bounding box `[min, max]` of points, `None` for none.
#[must_use]
pub fn bounds_of(points: impl IntoIterator<Item = Point2>) -> Option<[Point2; 2]> {
    let mut out: Option<[Point2; 2]> = None;
    for p in points {
        let b = out.get_or_insert([p, p]);
        for k in 0..2 {
            b[0][k] = b[0][k].min(p[k]);
            b[1][k] = b[1][k].max(p[k]);
        }
    }
    out
}

/// Whether a ray from `p` towards +u crosses the ring an odd number of times.
fn crosses(ring: &[Point2], p: Point2) -> bool {
    let n = ring.len();
    let mut inside = false;
    for i in 0..n {
        let a = ring[i];
        let b = ring[(i + 1) % n];
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let t = (p[1] - a[1]) / (b[1] - a[1]);
            if p[0] < a[0] + t * (b[0] - a[0]) {
                inside = !inside;
            }
        }
    }
    inside
}

fn polygon_to_shape(p: &Polygon) -> Vec<Vec<Point2>> {
    p.rings().map(<[Point2]>::to_vec).collect()
}

fn check_paths(paths: &[Vec<Point2>]) -> Result<(), PolygonError> {
    for (ring, path) in paths.iter().enumerate() {
        if let Some(point) = path
            .iter()
            .position(|p| !p.iter().all(|x| x.is_finite() && x.abs() <= MAX_COORDINATE))
        {
            return Err(PolygonError::BadCoordinate { ring, point });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_offset_leaves_out_the_booleans_spikes_and_slivers() {
        let mut part = Polygon {
            outer: square(0.0, 0.0, 10.0),
            holes: Vec::new(),
        };
        let clean = Region {
            polygons: vec![part.clone()],
        };
        // A hole that is a spike (no area), and beside the square spikes out and back along
        // a line and a sliver a micrometre wide, as the booleans leave them.
        part.holes.push(vec![
            [2.0, 2.0],
            [2.0, 6.0],
            [2.0 + 1e-9, 6.0],
            [2.0 + 1e-9, 2.0],
        ]);
        let mut polygons = vec![part];
        for k in 0..40 {
            let y = 0.2 * Real::from(k);
            polygons.push(Polygon {
                outer: vec![[12.0, y], [15.0, y], [15.0, y + 1e-10], [12.0, y + 1e-10]],
                holes: Vec::new(),
            });
        }
        polygons.push(Polygon {
            outer: vec![
                [-5.0, -3.0],
                [5.0, -3.0],
                [5.0, -3.0 + 1e-6],
                [-5.0, -3.0 + 1e-6],
            ],
            holes: Vec::new(),
        });
        let debris = Region { polygons };
        for delta in [0.5, -0.5] {
            let want = clean.offset(delta, Join::Miter { limit: 3.0 }).unwrap();
            let got = debris.offset(delta, Join::Miter { limit: 3.0 }).unwrap();
            assert_eq!(got.polygons().len(), want.polygons().len(), "delta {delta}");
            assert!(
                (got.area() - want.area()).abs() < 1e-9,
                "delta {delta}: {} against {}",
                got.area(),
                want.area()
            );
        }
        // A thin strip that is a feature (a tenth of the distance wide) is kept.
        let strip = Region {
            polygons: vec![Polygon {
                outer: vec![[0.0, 0.0], [5.0, 0.0], [5.0, 0.05], [0.0, 0.05]],
                holes: Vec::new(),
            }],
        };
        assert!(
            strip
                .offset(0.5, Join::Miter { limit: 3.0 })
                .unwrap()
                .area()
                > 5.0
        );
    }

    fn square(x0: Real, y0: Real, side: Real) -> Vec<Point2> {
        vec![
            [x0, y0],
            [x0 + side, y0],
            [x0 + side, y0 + side],
            [x0, y0 + side],
        ]
    }

    fn circle(r: Real, n: usize) -> Vec<Point2> {
        (0..n)
            .map(|i| {
                #[expect(clippy::cast_precision_loss, reason = "small counts")]
                let t = std::f64::consts::TAU * i as Real / n as Real;
                [r * t.cos(), r * t.sin()]
            })
            .collect()
    }

    #[test]
    fn rings_become_normalised_polygons_whatever_their_orientation() {
        let mut outer = square(0.0, 0.0, 10.0);
        outer.reverse(); // clockwise: even-odd does not care
        let hole = square(2.0, 2.0, 2.0);
        let r = Region::from_rings(&[outer, hole], FillRule::EvenOdd).unwrap();
        assert_eq!(r.polygons().len(), 1);
        let p = &r.polygons()[0];
        assert!(signed_area(&p.outer) > 0.0);
        assert_eq!(p.holes.len(), 1);
        assert!(signed_area(&p.holes[0]) < 0.0);
        assert!((r.area() - 96.0).abs() < 1e-9);
        assert!(r.contains([1.0, 1.0]) && !r.contains([3.0, 3.0]) && !r.contains([11.0, 1.0]));
    }

    #[test]
    fn booleans_of_squares_have_the_right_areas() {
        let a = Region::from_rings(&[square(0.0, 0.0, 2.0)], FillRule::EvenOdd).unwrap();
        let b = Region::from_rings(&[square(1.0, 1.0, 2.0)], FillRule::EvenOdd).unwrap();
        assert!((a.union(&b).area() - 7.0).abs() < 1e-9);
        assert!((a.intersection(&b).area() - 1.0).abs() < 1e-9);
        assert!((a.difference(&b).area() - 3.0).abs() < 1e-9);
        let far = Region::from_rings(&[square(5.0, 5.0, 1.0)], FillRule::EvenOdd).unwrap();
        assert!(a.intersection(&far).is_empty());
        assert_eq!(Region::union_all([&a, &b, &far]).polygons().len(), 2);
        let all = Region::intersection_all([&a, &b, &a]).unwrap();
        assert!((all.area() - 1.0).abs() < 1e-9);
        assert!(Region::intersection_all(std::iter::empty()).is_none());
        assert_eq!(a.union(&Region::empty()), a);
        assert!(a.intersection(&Region::empty()).is_empty());
    }

    #[test]
    fn offsets_move_every_boundary_by_the_distance() {
        let disc = Region::from_rings(&[circle(10.0, 720)], FillRule::EvenOdd).unwrap();
        let inset = disc.offset(-1.0, Join::Miter { limit: 3.0 }).unwrap();
        let r_in = (inset.area() / std::f64::consts::PI).sqrt();
        assert!((r_in - 9.0).abs() < 1e-3, "{r_in}");
        for p in &inset.polygons()[0].outer {
            assert!((p[0].hypot(p[1]) - 9.0).abs() < 1e-3, "{p:?}");
        }
        let grown = disc.offset(1.0, Join::Round { max_angle: 0.1 }).unwrap();
        assert!(((grown.area() / std::f64::consts::PI).sqrt() - 11.0).abs() < 1e-3);
        // A hole grows when the region shrinks.
        let ring =
            Region::from_rings(&[circle(10.0, 720), circle(5.0, 720)], FillRule::EvenOdd).unwrap();
        let inset = ring.offset(-1.0, Join::Miter { limit: 3.0 }).unwrap();
        let expected = std::f64::consts::PI * (81.0 - 36.0);
        assert!((inset.area() - expected).abs() < 0.01 * expected);
        // A part narrower than twice the inset vanishes.
        let thin = Region::from_rings(
            &[vec![[0.0, 0.0], [10.0, 0.0], [10.0, 1.5], [0.0, 1.5]]],
            FillRule::EvenOdd,
        )
        .unwrap();
        assert!(
            thin.offset(-0.8, Join::Miter { limit: 3.0 })
                .unwrap()
                .is_empty()
        );
        assert!(matches!(
            disc.offset(f64::NAN, Join::Bevel),
            Err(PolygonError::BadParameter { .. })
        ));
        assert!(disc.offset(1.0, Join::Miter { limit: 0.5 }).is_err());
    }

    #[test]
    fn clipped_lines_keep_the_inside_parts() {
        let ring = Region::from_rings(
            &[square(0.0, 0.0, 10.0), square(4.0, 4.0, 2.0)],
            FillRule::EvenOdd,
        )
        .unwrap();
        let lines = vec![
            vec![[-1.0, 5.0], [11.0, 5.0]],
            vec![[-1.0, 1.0], [11.0, 1.0]],
        ];
        let pieces = ring.clip_polylines(&lines).unwrap();
        let total: Real = pieces.iter().map(|p| polyline_length(p)).sum();
        assert_eq!(pieces.len(), 3);
        assert!((total - 18.0).abs() < 1e-9, "{total}");
        for p in &pieces {
            for q in p {
                assert!((0.0..=10.0).contains(&q[0]));
            }
        }
    }

    #[test]
    fn bad_coordinates_are_refused() {
        let e = Region::from_rings(
            &[vec![[0.0, 0.0], [1.0, f64::NAN], [1.0, 1.0]]],
            FillRule::EvenOdd,
        )
        .unwrap_err();
        assert_eq!(e, PolygonError::BadCoordinate { ring: 0, point: 1 });
        let a = Region::from_rings(&[square(0.0, 0.0, 1.0)], FillRule::EvenOdd).unwrap();
        assert!(
            a.clip_polylines(&[vec![[0.0, 0.0], [f64::INFINITY, 0.0]]])
                .is_err()
        );
        // Degenerate rings enclose nothing.
        assert!(
            Region::from_rings(&[vec![[0.0, 0.0], [1.0, 1.0]]], FillRule::EvenOdd)
                .unwrap()
                .is_empty()
        );
    }
}
