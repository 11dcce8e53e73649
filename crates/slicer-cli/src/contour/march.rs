//! The march along one section curve, and the tracing of all curves of a slice.

use std::collections::HashMap;

use mls_core::{CurvatureEstimator, CurvatureField, DataEdge, MlsSurface, Patch, Real, Vec3};

use super::assemble::{Piece, assemble};
use super::seed::Seed;
use crate::model::{Contour, LayerFrame};

/// Options of contour tracing: plain data. Lengths are in input units; a length left
/// `None` is derived from the surface when tracing ([`ContourOptions::seed_band_for`] and
/// the like say how).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ContourOptions {
    /// The chord error bound δs: no segment deviates from the MLS section by more.
    /// Default: none (the caller sets it; see [`ContourOptions::new`]).
    pub chord: Real,
    /// Largest osculating radius used in eq. 10 (limits steps on flat parts).
    /// Default: `None` = the model's bounding-box diagonal.
    pub r_max: Option<Real>,
    /// Largest step, whatever the curvature. Default: `None` = `2 h`.
    pub max_step: Option<Real>,
    /// Seeds are the surface samples within this distance of the plane. Default: `None` =
    /// `2 × spacing`.
    pub seed_band: Option<Real>,
    /// A march stops where the weight sum falls below this fraction of the typical weight
    /// sum: the data ends there (a hole in the scan). Default:
    /// [`ContourOptions::DEFAULT_HOLE_WEIGHT_RATIO`].
    pub hole_weight_ratio: Real,
    /// Where the data ends ([`MlsSurface::is_within_data`]): a march that passes the
    /// data's edge, or runs into a hole (off the data longer or deeper than a gap of the
    /// sampling: [`ContourOptions::gap_length`]), is cut back to the data's edge and ends
    /// there, so an open contour stops where the scan stops instead of following the
    /// surface's extrapolation past it. `None`: only the weight threshold stops it.
    /// Default: `Some(DataEdge::DEFAULT)`.
    pub data_edge: Option<DataEdge>,
    /// The gaps of the sampling a contour crosses: a stretch off the data (no input point
    /// within [`DataEdge::max_distance`], though the points surround it) at most this
    /// long, in point spacings, and nowhere farther than [`ContourOptions::gap_depth`]
    /// from an input point. Longer or deeper, it is a hole: the contour ends at its edge.
    /// A gap crossed is spanned by one chord (within [`ContourOptions::chord`]) from where
    /// the curve leaves the data to where it meets it again, so that no contour point lies
    /// in it; where the surface bends too much for that, its vertices stay.
    /// Default: [`ContourOptions::DEFAULT_GAP_LENGTH`].
    pub gap_length: Real,
    /// See [`ContourOptions::gap_length`], in point spacings. Default:
    /// [`ContourOptions::DEFAULT_GAP_DEPTH`].
    pub gap_depth: Real,
    /// Bridge gaps between ends of open contours up to this length (0: never).
    /// Default: 0.
    pub close_gaps: Real,
    /// Roots on a line are found to this tolerance, in units of h.
    /// Default: [`ContourOptions::DEFAULT_ROOT_TOLERANCE`].
    pub root_tolerance: Real,
    /// How the section curvature of eq. 10 is estimated. Default: `None` = the surface's
    /// ([`mls_core::SurfaceOptions::curvature`]).
    pub curvature: Option<CurvatureEstimator>,
}

impl ContourOptions {
    /// Default hole threshold.
    pub const DEFAULT_HOLE_WEIGHT_RATIO: Real = 0.2;
    /// Default root tolerance (units of h).
    pub const DEFAULT_ROOT_TOLERANCE: Real = 1e-9;
    /// Default longest sampling gap crossed, in point spacings.
    pub const DEFAULT_GAP_LENGTH: Real = 3.0;
    /// Default deepest sampling gap crossed, in point spacings (the deepest along the
    /// noisy random cans' contours: 1.5).
    pub const DEFAULT_GAP_DEPTH: Real = 2.0;

    /// The defaults for a chord bound.
    #[must_use]
    pub const fn new(chord: Real) -> Self {
        Self {
            chord,
            r_max: None,
            max_step: None,
            seed_band: None,
            hole_weight_ratio: Self::DEFAULT_HOLE_WEIGHT_RATIO,
            data_edge: Some(DataEdge::DEFAULT),
            gap_length: Self::DEFAULT_GAP_LENGTH,
            gap_depth: Self::DEFAULT_GAP_DEPTH,
            close_gaps: 0.0,
            root_tolerance: Self::DEFAULT_ROOT_TOLERANCE,
            curvature: None,
        }
    }

    /// Sets the gap-bridging length.
    #[must_use]
    pub const fn with_close_gaps(mut self, gap: Real) -> Self {
        self.close_gaps = gap;
        self
    }

    /// Sets the largest osculating radius.
    #[must_use]
    pub const fn with_r_max(mut self, r_max: Real) -> Self {
        self.r_max = Some(r_max);
        self
    }

    /// Sets the data-edge test (`None`: none).
    #[must_use]
    pub const fn with_data_edge(mut self, edge: Option<DataEdge>) -> Self {
        self.data_edge = edge;
        self
    }

    /// Sets the hole threshold.
    #[must_use]
    pub const fn with_hole_weight_ratio(mut self, ratio: Real) -> Self {
        self.hole_weight_ratio = ratio;
        self
    }

    /// The seed band on `surface`: [`ContourOptions::seed_band`], or `2 × spacing`.
    #[must_use]
    pub fn seed_band_for(&self, surface: &MlsSurface) -> Real {
        self.seed_band.unwrap_or(2.0 * surface.spacing())
    }

    /// Every length made concrete for `surface`.
    fn resolve(&self, surface: &MlsSurface) -> Limits {
        Limits {
            chord: self.chord,
            r_max: self.r_max.unwrap_or_else(|| surface.bbox().diagonal()),
            max_step: self.max_step.unwrap_or(2.0 * surface.h()),
            seed_band: self.seed_band_for(surface),
            hole_weight_ratio: self.hole_weight_ratio,
            data_edge: self.data_edge,
            gap_length: self.gap_length * surface.spacing(),
            gap_depth: self.gap_depth,
            close_gaps: self.close_gaps,
            root_tolerance: self.root_tolerance,
            curvature: self.curvature.unwrap_or(surface.options().curvature),
        }
    }
}

/// [`ContourOptions`] with every default made concrete for one surface.
#[derive(Debug, Clone, Copy)]
struct Limits {
    chord: Real,
    r_max: Real,
    max_step: Real,
    seed_band: Real,
    hole_weight_ratio: Real,
    data_edge: Option<DataEdge>,
    /// In input units.
    gap_length: Real,
    /// In local spacings.
    gap_depth: Real,
    close_gaps: Real,
    root_tolerance: Real,
    curvature: CurvatureEstimator,
}

/// The contours of one slice with what was measured while tracing them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SliceContours {
    /// Oriented contours: outer loops counter-clockwise, holes clockwise (seen from +axis),
    /// then open contours.
    pub contours: Vec<Contour>,
    /// The largest chord error of an accepted segment, measured against the MLS section.
    pub max_chord_error: Real,
    /// Steps that were rejected and shortened because their chord error exceeded δs.
    pub refined_steps: usize,
    /// Seeds from which a root was searched (not already covered by a contour).
    pub seeds_tried: usize,
    /// Of those, seeds where no valid surface point was found on the plane.
    pub seeds_failed: usize,
}

/// A point of the march with its local geometry.
#[derive(Debug, Clone, Copy)]
struct Station {
    point: Vec3,
    /// Unit in-plane normal (∇g projected into the plane).
    normal: Vec3,
    /// Unit tangent a × ∇g (counter-clockwise around outward normals, seen from +a).
    tangent: Vec3,
    /// Section curvature (eq. 8), negative where convex.
    curvature: Real,
    /// Where it lies against the data ([`Tracer::data_side`]).
    data: DataSide,
    /// The local point spacing there ([`mls_core::DataCoverage::spacing`]).
    spacing: Real,
    /// |∇g projected into the plane|: the slope of g along `normal`, which starts the root
    /// search of the next step.
    slope: Real,
}

/// Where a station lies against the input points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum DataSide {
    /// Within the data ([`MlsSurface::is_within_data`]).
    Inside,
    /// In a gap of the sampling: surrounded by points, none near, none deeper than
    /// `gap_depth`.
    Gap,
    /// Past the data's edge, or deep in a hole.
    Outside,
}

struct Tracer<'a> {
    surface: &'a MlsSurface,
    /// Evaluations near the current march position share one neighbour query.
    patch: Patch<'a>,
    frame: LayerFrame,
    height: Real,
    opts: Limits,
    field: Option<&'a CurvatureField>,
    stop_weight: Real,
    tol: Real,
    max_chord_error: Real,
    refined_steps: usize,
}

/// Why a march ended.
enum End {
    /// Back at the start.
    Closed,
    /// The surface could not be followed further (data ends, or no valid root).
    Lost,
}

impl<'a> Tracer<'a> {
    fn on_plane(&self, p: Vec3) -> Vec3 {
        p - self.frame.axis * (self.frame.height(p) - self.height)
    }

    /// The geometry at a root, or `None` if it is not a valid surface point or lies where
    /// the data is too thin.
    fn station(&mut self, p: Vec3) -> Option<Station> {
        let s = self.patch.sample(p).ok()?;
        if !self.surface.is_valid_root(&s) || s.weight_sum < self.stop_weight {
            return None;
        }
        let (data, spacing) = self.data_side(p, s.surface_normal()?);
        let axis = self.frame.axis;
        let tangent = s.section_tangent(axis)?;
        let normal = tangent.cross(axis);
        let slope = (s.gradient - axis * s.gradient.dot(axis)).length();
        // A fit can be degenerate where the data thins out (a scan's edge): the closed form
        // then still sizes the step, which the chord check verifies anyway.
        let estimate = match self.field {
            Some(field) => field.curvature(self.surface, &s),
            None => (self.surface)
                .curvature_from_sample(&s, self.opts.curvature)
                .ok(),
        };
        let curvature = estimate
            .and_then(|c| c.section_curvature(axis))
            .or_else(|| s.section_curvature(axis))?;
        curvature.is_finite().then_some(Station {
            point: p,
            normal,
            tangent,
            curvature,
            data,
            spacing,
            slope,
        })
    }

    /// Where the surface point `p` (unit normal `normal`) lies against the data
    /// (`opts.data_edge`; always inside without a data-edge test), and the local spacing.
    fn data_side(&self, p: Vec3, normal: Vec3) -> (DataSide, Real) {
        let Some(edge) = &self.opts.data_edge else {
            return (DataSide::Inside, self.surface.spacing());
        };
        let c = self.surface.data_coverage(p, normal, edge);
        let side = if !edge.surrounds(&c) {
            DataSide::Outside
        } else if edge.is_near(&c) {
            DataSide::Inside
        } else if c.nearest <= self.opts.gap_depth * c.spacing {
            DataSide::Gap
        } else {
            DataSide::Outside
        };
        (side, c.spacing)
    }

    fn g(&mut self, p: Vec3) -> Option<Real> {
        let mls_core::FieldValue { g, weight_sum: w } = self.patch.implicit(p).ok()?;
        (w >= self.stop_weight && g.is_finite()).then_some(g)
    }

    /// The root of g on the line `c + t dir` nearest `c` within |t| ≤ `width`.
    ///
    /// (Secant steps from a Newton start, −g(c)/slope, reach the tolerance in 3–4
    /// evaluations instead of about ten, but they change which root is found often enough
    /// on sparse thin walls to change the contours there; docs/performance.md.)
    fn root_on_line(&mut self, c: Vec3, dir: Vec3, width: Real) -> Option<Vec3> {
        let g0 = self.g(c)?;
        if g0 == 0.0 {
            return Some(c);
        }
        self.bracket_root(c, dir, width, g0)
    }

    /// The root of g on the line `c + t dir` near `c` within |t| ≤ `width`, where
    /// `slope` ≈ dg/dt near `c` (known from the previous station or the seed's gradient).
    ///
    /// Secant steps from a Newton start (−g(c)/slope): near a simple root of a smooth g,
    /// 3–4 evaluations reach the tolerance where a bracket search and regula falsi take
    /// about ten. The steps must stay within `width` of `c`; where they leave it or do not
    /// converge, the bracket search decides.
    fn root_near(&mut self, c: Vec3, dir: Vec3, width: Real, slope: Real) -> Option<Vec3> {
        /// Secant steps before the bracket search takes over.
        const MAX_SECANT: usize = 8;
        let g0 = self.g(c)?;
        if g0 == 0.0 {
            return Some(c);
        }
        let (mut t_prev, mut g_prev) = (0.0, g0);
        let mut t = -g0 / slope;
        for _ in 0..MAX_SECANT {
            if !(t.is_finite() && t.abs() <= width) {
                break;
            }
            let Some(gt) = self.g(c + dir * t) else {
                break;
            };
            if gt == 0.0 {
                return Some(self.on_plane(c + dir * t));
            }
            let next = t - gt * (t - t_prev) / (gt - g_prev);
            if !(next.is_finite() && next.abs() <= width) {
                break;
            }
            if (next - t).abs() <= self.tol {
                return Some(self.on_plane(c + dir * next));
            }
            (t_prev, g_prev, t) = (t, gt, next);
        }
        self.bracket_root(c, dir, width, g0)
    }

    /// The root of g on the line `c + t dir` nearest `c` within |t| ≤ `width`, given
    /// `g0` = g(c) ≠ 0: a widening bracket search, then regula falsi.
    fn bracket_root(&mut self, c: Vec3, dir: Vec3, width: Real, g0: Real) -> Option<Vec3> {
        // Widen the search in both directions until g changes sign; keep the bracket whose
        // interpolated root is nearest c (never a farther sheet when a nearer one exists).
        let mut prev = [(0.0, g0), (0.0, g0)];
        for level in (0..5).rev() {
            let s = width / Real::from(1u32 << level);
            let mut found: Option<Bracket> = None;
            for (side, sign) in [(0usize, 1.0), (1, -1.0)] {
                let t = sign * s;
                let Some(gt) = self.g(c + dir * t) else {
                    continue;
                };
                let (t0, g_prev) = prev[side];
                if g_prev.signum() != gt.signum() {
                    let guess = t0 - g_prev * (t - t0) / (gt - g_prev);
                    if found.is_none_or(|f| guess.abs() < f.guess.abs()) {
                        found = Some(Bracket {
                            guess,
                            a: t0,
                            ga: g_prev,
                            b: t,
                            gb: gt,
                        });
                    }
                }
                prev[side] = (t, gt);
            }
            if let Some(f) = found {
                return self.illinois(c, dir, f.a, f.ga, f.b, f.gb);
            }
        }
        None
    }

    /// Regula falsi with the Illinois modification on a bracket [a, b] of the line.
    fn illinois(
        &mut self,
        c: Vec3,
        dir: Vec3,
        mut a: Real,
        mut ga: Real,
        mut b: Real,
        mut gb: Real,
    ) -> Option<Vec3> {
        let mut side = 0i32;
        for _ in 0..100 {
            let t = (a * gb - b * ga) / (gb - ga);
            let t = if t.is_finite() && t > a.min(b) && t < a.max(b) {
                t
            } else {
                0.5 * (a + b)
            };
            let gt = self.g(c + dir * t)?;
            if (b - a).abs() <= self.tol || gt == 0.0 {
                return Some(self.on_plane(c + dir * t));
            }
            if gt.signum() == gb.signum() {
                b = t;
                gb = gt;
                if side == -1 {
                    ga *= 0.5;
                }
                side = -1;
            } else {
                a = t;
                ga = gt;
                if side == 1 {
                    gb *= 0.5;
                }
                side = 1;
            }
            if (b - a).abs() <= self.tol {
                return Some(self.on_plane(c + dir * (0.5 * (a + b))));
            }
        }
        Some(self.on_plane(c + dir * (0.5 * (a + b))))
    }

    /// The section curve point nearest a seed projected onto the plane: one Newton step
    /// along the in-plane gradient predicts it, a bracketed root confirms it. `None` where
    /// the plane is nearly tangent to the surface (the in-plane gradient is under a tenth of
    /// the gradient), no surface supports the seed, or the root is farther than `width`.
    fn seed_root(&mut self, c: Vec3, width: Real) -> Option<Station> {
        let mls_core::FieldGradient {
            g,
            gradient: grad,
            weight_sum: w,
            ..
        } = self.patch.gradient(c).ok()?;
        if w < self.stop_weight {
            return None;
        }
        let axis = self.frame.axis;
        let in_plane = grad - axis * grad.dot(axis);
        let slope = in_plane.length();
        if !(slope > 0.1 * grad.length()) {
            return None;
        }
        let dir = in_plane / slope;
        let t0 = -g / slope;
        if !(t0.abs() <= width) {
            return None;
        }
        let search = (2.0 * t0.abs()).max(self.surface.spacing()).min(width);
        let root = self.root_near(self.on_plane(c + dir * t0), dir, search, slope)?;
        self.station(root).filter(|s| s.data == DataSide::Inside)
    }

    /// The largest in-plane distance from the chord `a`–`b` to the section curve, sampled at
    /// a quarter, half and three quarters (first-order distance |g| / |∇g in the plane|).
    fn chord_error(&mut self, a: Vec3, b: Vec3) -> Option<Real> {
        self.chord_error_in(a, b, 4)
    }

    /// [`Tracer::chord_error`] sampled at the `parts − 1` inner points that cut the chord
    /// into `parts` equal parts.
    fn chord_error_in(&mut self, a: Vec3, b: Vec3, parts: usize) -> Option<Real> {
        let axis = self.frame.axis;
        let mut worst: Real = 0.0;
        for k in 1..parts {
            let p = a.lerp(b, k as Real / parts as Real);
            let mls_core::FieldGradient {
                g, gradient: grad, ..
            } = self.patch.gradient(p).ok()?;
            let in_plane = (grad - axis * grad.dot(axis)).length();
            if !(in_plane > 0.0) {
                return None;
            }
            worst = worst.max(g.abs() / in_plane);
        }
        Some(worst)
    }

    /// Where the march comes back onto the data after crossing a gap of the sampling (the
    /// vertices after `points[off.last_inside]` lie in it, `back` is the station within
    /// the data again): the gap's vertices are replaced by one chord across the gap, if the
    /// chords stay within the bound (checked every quarter spacing along them). The MLS
    /// surface only interpolates there, with no input point within a spacing, and a vertex
    /// would place the part's outline where nothing was measured; the chord joins places
    /// that were. The chord runs from the last vertex within the data to `back`, or where
    /// that bends too much, from the last point of the curve within the data before the
    /// gap ([`OffData::edge`]) to the first after it, both vertices then. Where neither
    /// fits the bound, the vertices stay.
    fn bridge_gap(&mut self, points: &mut Vec<Vec3>, off: &OffData, back: &Station) {
        let from = off.last_inside;
        let Some(&last) = points.get(from + 1..).and_then(<[Vec3]>::last) else {
            return;
        };
        let (a, b) = (points[from], back.point);
        if self.bridge_with(points, from, &[a, b], back.spacing) {
            return;
        }
        // The vertices around the gap: where the curve leaves the data and where it comes
        // back (walked from the last vertex in the gap towards `back`).
        let leave = self.first_within_data(last, back);
        let path: Vec<Vec3> = std::iter::once(a)
            .chain(off.edge)
            .chain(leave)
            .chain(std::iter::once(b))
            .collect();
        self.bridge_with(points, from, &path, back.spacing);
    }

    /// Replaces the vertices after `points[from]` by the inner vertices of `path` (which
    /// runs from `points[from]` to the station back on the data) if each of its chords is
    /// within the bound ([`Tracer::bridge_error`]); whether it did.
    fn bridge_with(
        &mut self,
        points: &mut Vec<Vec3>,
        from: usize,
        path: &[Vec3],
        spacing: Real,
    ) -> bool {
        let mut worst: Real = 0.0;
        for w in path.windows(2) {
            match self.bridge_error(w[0], w[1], spacing) {
                Some(err) if err <= self.opts.chord => worst = worst.max(err),
                _ => return false,
            }
        }
        self.max_chord_error = self.max_chord_error.max(worst);
        points.truncate(from + 1);
        points.extend(path.iter().skip(1).take(path.len().saturating_sub(2)));
        true
    }

    /// The first point of the curve within the data on the way from `from` (off it) to the
    /// station `to`, in sub-steps of a quarter spacing; `None` when there is none before
    /// `to` (a bridge then runs straight to `to`).
    fn first_within_data(&mut self, from: Vec3, to: &Station) -> Option<Vec3> {
        let length = from.distance(to.point);
        let steps = ((length / (0.25 * to.spacing)).ceil() as usize).clamp(1, 64);
        (1..steps).find_map(|k| {
            let s = self.curve_point(from, to.point, k as Real / steps as Real)?;
            (s.data == DataSide::Inside).then_some(s.point)
        })
    }

    /// The station on the curve near the point a fraction `t` along the chord `a`–`b`
    /// (found on the line across the chord through it).
    fn curve_point(&mut self, a: Vec3, b: Vec3, t: Real) -> Option<Station> {
        let dir = (b - a).cross(self.frame.axis).try_normalize()?;
        let length = a.distance(b);
        let p = self.root_on_line(self.on_plane(a.lerp(b, t)), dir, 0.25 * length)?;
        self.station(p)
    }

    /// The chord error of `a`–`b` checked every quarter `spacing` (at least at the
    /// quarters).
    fn bridge_error(&mut self, a: Vec3, b: Vec3, spacing: Real) -> Option<Real> {
        let parts = ((a.distance(b) / (0.25 * spacing)).ceil() as usize).clamp(4, 64);
        self.chord_error_in(a, b, parts)
    }

    /// Eq. 10: Δp = 2√(2rδs − δs²), r = clamp(1/|k|, δs, r_max), capped at `max_step`.
    fn step_length(&self, curvature: Real) -> Real {
        let ds = self.opts.chord;
        let r = (1.0 / curvature.abs()).clamp(ds, self.opts.r_max.max(ds));
        (2.0 * (2.0 * r * ds - ds * ds).max(0.0).sqrt()).min(self.opts.max_step)
    }

    /// One verified step from `from` along `sign × tangent`, of at most `length`.
    fn step(&mut self, from: &Station, sign: Real, mut length: Real) -> Option<Station> {
        let min_step = 1e-3 * self.opts.chord.min(self.surface.spacing());
        while length >= min_step {
            let t = from.tangent * sign;
            // Predictor on the osculating circle: p + Δ t + ½ k Δ² n.
            let guess =
                from.point + t * length + from.normal * (0.5 * from.curvature * length * length);
            let width = 0.5 * length.min(self.surface.h());
            // Everything this step evaluates (the root search around the guess, the station,
            // the chord probes between `from` and the root) lies within this ball: one
            // neighbour query for the step.
            let mid = from.point.lerp(guess, 0.5);
            self.patch
                .ensure_ball(mid, 0.5 * from.point.distance(guess) + width);
            let next = self
                .root_near(self.on_plane(guess), from.normal, width, from.slope)
                .and_then(|p| self.station(p));
            if let Some(next) = next {
                // Same sheet: the normal turned by less than 60°, and we moved forward.
                let forward = (next.point - from.point).dot(t) > 0.0;
                if next.normal.dot(from.normal) > 0.5 && forward {
                    match self.chord_error(from.point, next.point) {
                        Some(err) if err <= self.opts.chord => {
                            self.max_chord_error = self.max_chord_error.max(err);
                            return Some(next);
                        }
                        Some(err) => {
                            // The sag grows with the square of the chord: shrink to just
                            // under the bound rather than halving blindly.
                            self.refined_steps += 1;
                            length *= (0.95 * (self.opts.chord / err).sqrt()).clamp(0.25, 0.9);
                            continue;
                        }
                        None => {}
                    }
                }
            }
            length *= 0.5;
        }
        None
    }

    /// Follows the curve from `start` in direction `sign` until back at the start, lost,
    /// or run off the data.
    fn march(&mut self, start: &Station, sign: Real, max_points: usize) -> (Vec<Vec3>, End) {
        let mut points = vec![start.point];
        let mut current = *start;
        let mut travelled = 0.0;
        let mut off = OffData::default();
        while points.len() < max_points {
            if off.length > self.opts.gap_length {
                Self::end_at_data_edge(&mut points, &off);
                return (points, End::Lost);
            }
            let length = self.step_length(current.curvature);
            let to_start = start.point - current.point;
            let dist = to_start.length();
            if travelled > 2.0 * length
                && dist < 1.5 * length
                && to_start.dot(current.tangent * sign) > 0.0
            {
                // Close if the last chord to the start is within the bound; else approach.
                if let Some(err) = self.chord_error(current.point, start.point)
                    && err <= self.opts.chord
                {
                    self.max_chord_error = self.max_chord_error.max(err);
                    self.bridge_gap(&mut points, &off, start);
                    return (points, End::Closed);
                }
                let Some(next) = self.step(&current, sign, 0.5 * dist) else {
                    Self::end_at_data_edge(&mut points, &off);
                    return (points, End::Lost);
                };
                travelled += (next.point - current.point).length();
                if next.data == DataSide::Inside {
                    self.bridge_gap(&mut points, &off, &next);
                }
                self.note_data(&mut off, &current, &next, points.len());
                points.push(next.point);
                current = next;
                continue;
            }
            let Some(next) = self.step(&current, sign, length) else {
                Self::end_at_data_edge(&mut points, &off);
                return (points, End::Lost);
            };
            travelled += (next.point - current.point).length();
            if next.data == DataSide::Inside {
                self.bridge_gap(&mut points, &off, &next);
            }
            self.note_data(&mut off, &current, &next, points.len());
            points.push(next.point);
            current = next;
        }
        (points, End::Lost)
    }

    /// Notes station `next`, stored at `index`, reached from `prev`: while off the data,
    /// the length of curve since the data's edge. A step that ends off the data is walked
    /// in sub-steps of a quarter of the local spacing (each point moved onto the curve),
    /// so that a long step over a short gap does not count as a long stretch off the data.
    fn note_data(&mut self, off: &mut OffData, prev: &Station, next: &Station, index: usize) {
        if next.data == DataSide::Inside {
            *off = OffData {
                last_inside: index,
                ..OffData::default()
            };
            return;
        }
        let (a, b) = (prev.point, next.point);
        let length = a.distance(b);
        let sub = 0.25 * next.spacing;
        let steps = ((length / sub).ceil() as usize).clamp(1, 64);
        let mut last = a;
        for k in 1..=steps {
            let t = k as Real / steps as Real;
            let (point, side) = if k == steps {
                (b, next.data)
            } else {
                match self.curve_point(a, b, t) {
                    Some(s) => (s.point, s.data),
                    None => (a.lerp(b, t), DataSide::Outside),
                }
            };
            match side {
                DataSide::Inside => {
                    off.length = 0.0;
                    off.edge = Some(point);
                }
                DataSide::Gap => off.length += point.distance(last),
                DataSide::Outside => off.length = Real::INFINITY,
            }
            last = point;
        }
    }

    /// A march that ends off the data (run off it too long, or lost there) is cut back to
    /// the last station within the data and ends at the last point of the curve within it.
    fn end_at_data_edge(points: &mut Vec<Vec3>, off: &OffData) {
        if off.length == 0.0 {
            return;
        }
        points.truncate(off.last_inside + 1);
        if let Some(edge) = off.edge {
            points.push(edge);
        }
    }
}

/// The march's stretch off the data (stations the input points do not surround).
#[derive(Debug, Default)]
struct OffData {
    /// Index of the last station within the data.
    last_inside: usize,
    /// The last point of the curve within the data after that station, if any.
    edge: Option<Vec3>,
    /// Length of curve off the data since it (0 within the data, ∞ once past an edge or
    /// deep in a hole).
    length: Real,
}

/// A sign change of g on a line: the interval [a, b] and the interpolated root.
#[derive(Debug, Clone, Copy)]
struct Bracket {
    guess: Real,
    a: Real,
    ga: Real,
    b: Real,
    gb: Real,
}

/// A uniform grid over the plane of traced points, for "is this seed already covered?".
struct Coverage {
    cell: Real,
    frame: LayerFrame,
    cells: HashMap<(i64, i64), Vec<(Vec3, Vec3)>>,
}

impl Coverage {
    fn key(&self, p: Vec3) -> (i64, i64) {
        let [u, v] = self.frame.to_layer(p);
        (
            (u / self.cell).floor() as i64,
            (v / self.cell).floor() as i64,
        )
    }

    fn insert(&mut self, p: Vec3, normal: Vec3) {
        let key = self.key(p);
        self.cells.entry(key).or_default().push((p, normal));
    }

    /// Whether a traced point with a compatible normal lies within `radius` (≤ cell) of p.
    fn covers(&self, p: Vec3, normal: Vec3, radius: Real) -> bool {
        let (i, j) = self.key(p);
        (-1..=1).any(|di| {
            (-1..=1).any(|dj| {
                self.cells.get(&(i + di, j + dj)).is_some_and(|pts| {
                    pts.iter().any(|(q, n)| {
                        q.distance_squared(p) <= radius * radius && n.dot(normal) > 0.0
                    })
                })
            })
        })
    }
}

/// Traces every contour of the plane `frame.height(x) = height`.
///
/// `seeds` are the surface samples near the plane (see [`super::seed::seeds_near`]).
/// Contour points lie on the plane and on the MLS surface (roots of g to
/// `root_tolerance × h`); every segment's chord error is at most `opts.chord`.
#[must_use]
pub fn trace_slice(
    surface: &MlsSurface,
    frame: LayerFrame,
    height: Real,
    seeds: &[Seed],
    opts: &ContourOptions,
) -> SliceContours {
    trace_slice_with(surface, frame, height, seeds, opts, None)
}

/// [`trace_slice`], taking the section curvature of eq. 10 from `field` where it can answer
/// (a robust estimate sampled once over the surface, [`CurvatureField`]) instead of
/// evaluating `opts.curvature` at every station. The chord check is the same either way.
#[must_use]
pub fn trace_slice_with(
    surface: &MlsSurface,
    frame: LayerFrame,
    height: Real,
    seeds: &[Seed],
    opts: &ContourOptions,
    field: Option<&CurvatureField>,
) -> SliceContours {
    let opts = &opts.resolve(surface);
    let stop_weight = surface
        .min_weight()
        .max(opts.hole_weight_ratio * surface.typical_weight());
    let mut tracer = Tracer {
        surface,
        patch: surface.patch(frame.axis * height, 0.5 * surface.h()),
        frame,
        height,
        opts: *opts,
        field,
        stop_weight,
        tol: opts.root_tolerance * surface.h(),
        max_chord_error: 0.0,
        refined_steps: 0,
    };
    let radius = surface.h().max(2.0 * opts.seed_band);
    let mut coverage = Coverage {
        cell: radius,
        frame,
        cells: HashMap::new(),
    };
    // The longest contour one slice can need: the bounding box's perimeter, walked at the
    // smallest step, with room to spare.
    let size = surface.bbox().size();
    let min_step = 2.0 * opts.chord;
    let max_points =
        ((4.0 * (size.x + size.y + size.z) / min_step) as usize).clamp(1000, 5_000_000);
    let axis = frame.axis;
    let mut pieces: Vec<Piece> = Vec::new();
    let (mut seeds_tried, mut seeds_failed) = (0, 0);
    let fail_radius = 2.0 * surface.spacing();
    let mut failed = Coverage {
        cell: fail_radius,
        frame,
        cells: HashMap::new(),
    };
    for seed in seeds {
        let seed_normal = seed.normal - axis * seed.normal.dot(axis);
        if seed_normal.length() < 1e-6 {
            continue; // horizontal surface: the plane grazes it, no section line here
        }
        let seed_normal = seed_normal.normalize();
        let seed_on_plane = tracer.on_plane(seed.point);
        if coverage.covers(seed_on_plane, seed_normal, radius) {
            continue;
        }
        // Seeds next to one that found no section point (the plane grazes the surface
        // there) would fail the same way: skip them.
        if failed.covers(seed_on_plane, seed_normal, fail_radius) {
            continue;
        }
        seeds_tried += 1;
        let Some(start) = tracer.seed_root(seed_on_plane, surface.h().max(opts.seed_band)) else {
            seeds_failed += 1;
            failed.insert(seed_on_plane, seed_normal);
            continue;
        };
        if coverage.covers(start.point, start.normal, 0.25 * radius) {
            continue;
        }
        let (forward, end) = tracer.march(&start, 1.0, max_points);
        let piece = match end {
            End::Closed => Piece {
                points: forward,
                closed: true,
            },
            End::Lost => {
                let (mut backward, _) = tracer.march(&start, -1.0, max_points);
                backward.reverse();
                backward.pop(); // the start, which `forward` holds
                backward.extend(forward);
                Piece {
                    points: backward,
                    closed: false,
                }
            }
        };
        // Mark along the segments, not only at the points, so long steps cover too; a
        // closed loop's closing segment included.
        let closing = piece
            .closed
            .then(|| {
                piece
                    .points
                    .last()
                    .copied()
                    .zip(piece.points.first().copied())
            })
            .flatten();
        let segments = piece.points.windows(2).map(|w| (w[0], w[1])).chain(closing);
        for (a, b) in segments {
            let n = (b - a).cross(axis).normalize_or_zero();
            let parts = ((a.distance(b) / (0.5 * radius)).ceil() as usize).max(1);
            for k in 0..parts {
                coverage.insert(a.lerp(b, k as Real / parts as Real), n);
            }
        }
        if let (Some(&last), 1) = (piece.points.last(), piece.points.len()) {
            coverage.insert(last, start.normal);
        }
        if piece.points.len() >= 2 {
            pieces.push(piece);
        }
    }
    SliceContours {
        contours: assemble(pieces, frame, opts.close_gaps),
        max_chord_error: tracer.max_chord_error,
        refined_steps: tracer.refined_steps,
        seeds_tried,
        seeds_failed,
    }
}
