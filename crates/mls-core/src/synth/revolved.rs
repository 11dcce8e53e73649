//! Surfaces of revolution around the z axis, with exact geometry for test oracles.
//!
//! A [`RevolvedShape`] is a *profile* in the (ρ, z) half-plane (ρ ≥ 0, the distance from the
//! z axis) swept around the axis. The profile is a chain of line segments and circular arcs
//! ([`ProfileSegment`]), so every quantity is exact: points, outward normals, the distance
//! from any point to the surface, and the curvatures. [`RevolvedShape::filleted_polygon`]
//! builds G1 (tangent-continuous) profiles from a polygon whose corners are rounded.
//!
//! **Orientation.** The outward normal lies to the *right* of the direction of travel along
//! the profile, seen with ρ to the right and z up: traverse the material cross-section
//! counter-clockwise. A profile is either closed (a loop, e.g. a tube wall: a torus-like
//! surface) or open; an open profile whose ends lie on the axis (ρ = 0) sweeps a closed
//! surface (the can, the wine glass).
//!
//! **Curvature sign** (the crate's convention): negative where convex. The sphere of radius
//! r has −1/r in every direction.

use std::f64::consts::{PI, TAU};

use glam::DVec2;
use rand::{Rng as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;

use crate::cloud::PointCloud;
use crate::error::{MlsError, Result};
use crate::math::{Real, Vec3};

use super::{Sampling, r2};

/// A point in the (ρ, z) half-plane: `x` is ρ (distance from the axis), `y` is z.
pub type ProfilePoint = DVec2;

/// Tolerance on the joins of consecutive segments and on ρ ≥ 0, in profile units.
const JOIN_TOLERANCE: Real = 1e-9;

/// One piece of a profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ProfileSegment {
    /// A straight segment from `start` to `end`.
    Line {
        /// First end, (ρ, z).
        start: ProfilePoint,
        /// Second end, (ρ, z).
        end: ProfilePoint,
    },
    /// A circular arc: the points `centre + radius·(cos α, sin α)` for α from `start_angle`
    /// to `start_angle + sweep`. A positive sweep turns counter-clockwise (left): convex when
    /// the material is on the left.
    Arc {
        /// Centre, (ρ, z).
        centre: ProfilePoint,
        /// Radius (> 0).
        radius: Real,
        /// Angle of the first end, radians, from the +ρ direction.
        start_angle: Real,
        /// Signed swept angle, radians (|sweep| ≤ 2π).
        sweep: Real,
    },
}

impl ProfileSegment {
    /// Arc length of the segment.
    #[must_use]
    pub fn length(&self) -> Real {
        match *self {
            ProfileSegment::Line { start, end } => start.distance(end),
            ProfileSegment::Arc { radius, sweep, .. } => radius * sweep.abs(),
        }
    }

    /// Point at arc length `s` from the start (clamped to the segment).
    #[must_use]
    pub fn point(&self, s: Real) -> ProfilePoint {
        let s = s.clamp(0.0, self.length());
        match *self {
            ProfileSegment::Line { start, end } => {
                let len = start.distance(end);
                if len > 0.0 {
                    start + (end - start) * (s / len)
                } else {
                    start
                }
            }
            ProfileSegment::Arc {
                centre,
                radius,
                start_angle,
                sweep,
            } => {
                let a = start_angle + sweep.signum() * s / radius;
                centre + radius * DVec2::new(a.cos(), a.sin())
            }
        }
    }

    /// Unit tangent (direction of travel) at arc length `s`.
    #[must_use]
    pub fn tangent(&self, s: Real) -> DVec2 {
        match *self {
            ProfileSegment::Line { start, end } => (end - start).normalize_or_zero(),
            ProfileSegment::Arc {
                radius,
                start_angle,
                sweep,
                ..
            } => {
                let s = s.clamp(0.0, radius * sweep.abs());
                let a = start_angle + sweep.signum() * s / radius;
                sweep.signum() * DVec2::new(-a.sin(), a.cos())
            }
        }
    }

    /// Signed curvature of the profile curve, `(dT/ds)·N` with N the outward (right-hand)
    /// normal: −1/R on a counter-clockwise arc, +1/R on a clockwise one, 0 on a line.
    #[must_use]
    pub fn curvature(&self) -> Real {
        match *self {
            ProfileSegment::Line { .. } => 0.0,
            ProfileSegment::Arc { radius, sweep, .. } => -sweep.signum() / radius,
        }
    }

    /// ∫₀ˢ ρ ds′: the swept area up to `s` divided by 2π.
    fn rho_integral(&self, s: Real) -> Real {
        let s = s.clamp(0.0, self.length());
        match *self {
            ProfileSegment::Line { start, end } => {
                let len = start.distance(end);
                if len > 0.0 {
                    start.x * s + (end.x - start.x) * s * s / (2.0 * len)
                } else {
                    0.0
                }
            }
            ProfileSegment::Arc {
                centre,
                radius,
                start_angle,
                sweep,
            } => {
                // ρ(s) = cρ + R cos(α₀ + σ s/R), σ = sign(sweep).
                let sigma = sweep.signum();
                let a = start_angle + sigma * s / radius;
                centre.x * s + radius * radius * sigma * (a.sin() - start_angle.sin())
            }
        }
    }

    /// Closest point of the segment to `q`: (arc length there, distance).
    fn closest(&self, q: ProfilePoint) -> (Real, Real) {
        match *self {
            ProfileSegment::Line { start, end } => {
                let d = end - start;
                let len2 = d.length_squared();
                let t = if len2 > 0.0 {
                    ((q - start).dot(d) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (t * len2.sqrt(), q.distance(start + d * t))
            }
            ProfileSegment::Arc {
                centre,
                radius,
                start_angle,
                sweep,
            } => {
                let v = q - centre;
                // Angle of q measured from the start, in the direction of travel.
                let rel = (sweep.signum() * (v.y.atan2(v.x) - start_angle)).rem_euclid(TAU);
                let len = radius * sweep.abs();
                if v.length_squared() > 0.0 && rel <= sweep.abs() {
                    (rel * radius, (v.length() - radius).abs())
                } else {
                    let d0 = q.distance(self.point(0.0));
                    let d1 = q.distance(self.point(len));
                    if d0 <= d1 { (0.0, d0) } else { (len, d1) }
                }
            }
        }
    }

    /// The smallest ρ on the segment.
    fn min_rho(&self) -> Real {
        match *self {
            ProfileSegment::Line { start, end } => start.x.min(end.x),
            ProfileSegment::Arc {
                centre,
                radius,
                start_angle,
                sweep,
            } => {
                let len = radius * sweep.abs();
                let ends = self.point(0.0).x.min(self.point(len).x);
                // Does the arc pass through the angle π (leftmost point)?
                let rel = (sweep.signum() * (PI - start_angle)).rem_euclid(TAU);
                if rel <= sweep.abs() {
                    ends.min(centre.x - radius)
                } else {
                    ends
                }
            }
        }
    }
}

/// Exact local geometry of a [`RevolvedShape`] at one profile parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileFrame {
    /// The profile point (ρ, z).
    pub point: ProfilePoint,
    /// Unit tangent of the profile (direction of travel).
    pub tangent: DVec2,
    /// Unit outward normal in the (ρ, z) half-plane: the tangent turned clockwise.
    pub normal: DVec2,
    /// Normal curvature along the meridian (the vertical section through the axis), signed:
    /// negative where convex. Units 1/length.
    pub meridian_curvature: Real,
    /// Normal curvature in the horizontal (azimuthal) tangent direction, −n_ρ/ρ by Meusnier:
    /// the second principal curvature. Infinite on the axis only if n_ρ ≠ 0 there.
    pub azimuthal_curvature: Real,
    /// Curvature of the horizontal section (a circle of radius ρ) as a plane curve, signed
    /// against the surface normal projected into the plane: −1/ρ where the normal points away
    /// from the axis, +1/ρ where it points towards it. `None` where the surface is horizontal
    /// (|n_ρ| < 1e-9: the plane is tangent) or on the axis.
    pub section_curvature: Option<Real>,
    /// Angle between the outward normal and the horizontal plane, radians in [−π/2, π/2]:
    /// positive where the surface faces up.
    pub normal_elevation: Real,
}

/// A surface of revolution around the z axis, from a profile of lines and arcs.
#[derive(Debug, Clone, PartialEq)]
pub struct RevolvedShape {
    segments: Vec<ProfileSegment>,
    closed: bool,
    /// Arc length at the start of each segment, plus the total at the end.
    cumulative_length: Vec<Real>,
    /// ∫ρ ds at the start of each segment, plus the total at the end.
    cumulative_rho: Vec<Real>,
}

impl RevolvedShape {
    /// A shape from explicit segments, joined end to start.
    ///
    /// # Errors
    /// [`MlsError::InvalidParameter`] if there are no segments, a value is not finite, an
    /// arc has a non-positive radius or |sweep| > 2π, consecutive segments do not join
    /// (within 1e-9), a `closed` chain does not end where it starts, or the profile crosses
    /// to ρ < 0.
    pub fn from_segments(segments: Vec<ProfileSegment>, closed: bool) -> Result<Self> {
        if segments.is_empty() {
            return Err(MlsError::invalid(
                "profile",
                "no segments",
                "give at least one line or arc",
            ));
        }
        for (i, seg) in segments.iter().enumerate() {
            let finite = match *seg {
                ProfileSegment::Line { start, end } => start.is_finite() && end.is_finite(),
                ProfileSegment::Arc {
                    centre,
                    radius,
                    start_angle,
                    sweep,
                } => {
                    if radius.is_nan() || radius <= 0.0 || sweep.abs() > TAU + 1e-12 {
                        return Err(MlsError::invalid(
                            "profile",
                            format!("segment {i}: radius {radius}, sweep {sweep}"),
                            "an arc needs radius > 0 and |sweep| ≤ 2π",
                        ));
                    }
                    centre.is_finite()
                        && radius.is_finite()
                        && start_angle.is_finite()
                        && sweep.is_finite()
                }
            };
            if !finite {
                return Err(MlsError::invalid(
                    "profile",
                    format!("segment {i}"),
                    "every coordinate must be finite",
                ));
            }
            if seg.min_rho() < -JOIN_TOLERANCE {
                return Err(MlsError::invalid(
                    "profile",
                    format!("segment {i} reaches rho = {}", seg.min_rho()),
                    "the profile must stay in the half-plane rho >= 0",
                ));
            }
        }
        let joins = segments.windows(2).map(|w| (w[0], w[1]));
        let wrap = closed.then(|| (segments[segments.len() - 1], segments[0]));
        for (i, (a, b)) in joins.chain(wrap).enumerate() {
            let gap = a.point(a.length()).distance(b.point(0.0));
            if gap > JOIN_TOLERANCE {
                return Err(MlsError::invalid(
                    "profile",
                    format!("gap {gap:e} after segment {i}"),
                    "each segment must start where the previous one ends (and a closed profile end where it starts)",
                ));
            }
        }
        let mut cumulative_length = Vec::with_capacity(segments.len() + 1);
        let mut cumulative_rho = Vec::with_capacity(segments.len() + 1);
        let (mut length, mut rho) = (0.0, 0.0);
        for seg in &segments {
            cumulative_length.push(length);
            cumulative_rho.push(rho);
            length += seg.length();
            rho += seg.rho_integral(seg.length());
        }
        cumulative_length.push(length);
        cumulative_rho.push(rho);
        if rho.is_nan() || rho <= 0.0 {
            return Err(MlsError::invalid(
                "profile",
                "zero area",
                "the profile lies on the axis; move it to rho > 0",
            ));
        }
        Ok(Self {
            segments,
            closed,
            cumulative_length,
            cumulative_rho,
        })
    }

    /// A profile from a polygon whose corners are rounded by circular fillets: G1 wherever
    /// a corner has a radius > 0.
    ///
    /// `radii[i]` is the fillet radius at `vertices[i]` (0 keeps a sharp corner). For an
    /// open polygon the radii of the two ends are ignored.
    ///
    /// # Errors
    /// [`MlsError::InvalidParameter`] if `radii` and `vertices` differ in length, fewer
    /// than two vertices are given, two consecutive vertices coincide, two fillets overlap
    /// on an edge, or the result is not a valid profile (see [`Self::from_segments`]).
    pub fn filleted_polygon(
        vertices: &[ProfilePoint],
        radii: &[Real],
        closed: bool,
    ) -> Result<Self> {
        let n = vertices.len();
        if n < 2 || radii.len() != n {
            return Err(MlsError::invalid(
                "profile",
                format!("{n} vertices, {} radii", radii.len()),
                "give at least two vertices and one radius per vertex",
            ));
        }
        let at = |i: usize| vertices[i % n];
        // For each corner: (tangent point on the incoming edge, arc, tangent point on the
        // outgoing edge); at sharp corners and open ends both points are the vertex.
        let mut corners: Vec<(ProfilePoint, Option<ProfileSegment>, ProfilePoint)> =
            Vec::with_capacity(n);
        for (i, &r) in radii.iter().enumerate() {
            let v = at(i);
            let is_end = !closed && (i == 0 || i == n - 1);
            if is_end || r <= 0.0 {
                corners.push((v, None, v));
                continue;
            }
            let prev = at(i + n - 1);
            let next = at(i + 1);
            let d_in = (v - prev).normalize_or_zero();
            let d_out = (next - v).normalize_or_zero();
            if d_in == DVec2::ZERO || d_out == DVec2::ZERO {
                return Err(MlsError::invalid(
                    "profile",
                    format!("vertex {i}"),
                    "consecutive vertices must differ",
                ));
            }
            let turn = d_in.perp_dot(d_out).atan2(d_in.dot(d_out));
            if turn.abs() < 1e-12 {
                corners.push((v, None, v));
                continue;
            }
            let tau = r * (turn.abs() / 2.0).tan();
            let t1 = v - d_in * tau;
            let t2 = v + d_out * tau;
            // Centre to the left of the travel direction on a left turn, to the right otherwise.
            let centre = t1 + d_in.perp() * (r * turn.signum());
            let a0 = (t1 - centre).y.atan2((t1 - centre).x);
            corners.push((
                t1,
                Some(ProfileSegment::Arc {
                    centre,
                    radius: r,
                    start_angle: a0,
                    sweep: turn,
                }),
                t2,
            ));
        }
        let mut segments = Vec::with_capacity(2 * n);
        let edges = if closed { n } else { n - 1 };
        for i in 0..edges {
            let (_, arc, from) = corners[i];
            let (to, _, _) = corners[(i + 1) % n];
            // The arc of corner i precedes edge i; the open ends have none.
            if let Some(arc) = arc {
                segments.push(arc);
            }
            let edge = at(i + 1) - at(i);
            let used = (from - at(i)).length() + (at(i + 1) - to).length();
            if used > edge.length() + 1e-12 {
                return Err(MlsError::invalid(
                    "profile",
                    format!("edge {i} of length {} needs {used}", edge.length()),
                    "the fillets at the two ends of an edge overlap; use smaller radii",
                ));
            }
            if from.distance(to) > 1e-12 {
                segments.push(ProfileSegment::Line {
                    start: from,
                    end: to,
                });
            }
        }
        Self::from_segments(segments, closed)
    }

    /// The can of the seed's Table 1: radius 1, height 2 (z from 0 to 2), flat caps, rims
    /// rounded with fillets of radius 0.2. A closed surface; size 2×2×2 (inches).
    #[must_use]
    pub fn can() -> Self {
        let v = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 2.0),
            DVec2::new(0.0, 2.0),
        ];
        Self::filleted_polygon(&v, &[0.0, 0.2, 0.2, 0.0], false)
            .unwrap_or_else(|_| unreachable_profile())
    }

    /// Wall thickness of [`Self::wine_glass`].
    pub const WINE_GLASS_WALL: Real = 0.05;

    /// A thin-walled wine glass, 1.5×1.5×2.0: a foot of radius 0.65 and thickness 0.045 at
    /// the rim, a solid stem of radius 0.06, and a bowl with walls
    /// [`Self::WINE_GLASS_WALL`] thick up to a rim of radius 0.75 at z = 2, rounded. The
    /// profile runs from the foot's centre to the bottom of the bowl's inside, so the
    /// surface is closed.
    #[must_use]
    pub fn wine_glass() -> Self {
        let t = Self::WINE_GLASS_WALL;
        let stem_top = DVec2::new(0.06, 0.72);
        let bowl_corner = DVec2::new(0.5, 0.72);
        let rim_outer = DVec2::new(0.75, 2.0);
        let inner_corner = offset_corner(stem_top, bowl_corner, rim_outer, t);
        let wall = (rim_outer - bowl_corner).normalize_or_zero();
        let inner_rim = line_intersection(inner_corner, wall, rim_outer, DVec2::X);
        let v = [
            DVec2::new(0.0, 0.0),
            DVec2::new(0.65, 0.0),
            DVec2::new(0.65, 0.045),
            DVec2::new(0.06, 0.13),
            stem_top,
            bowl_corner,
            rim_outer,
            inner_rim,
            inner_corner,
            DVec2::new(0.0, 0.72 + t),
        ];
        let r = [
            0.0,
            0.015,
            0.015,
            0.05,
            0.08,
            0.4,
            0.024,
            0.024,
            0.4 - t,
            0.0,
        ];
        Self::filleted_polygon(&v, &r, false).unwrap_or_else(|_| unreachable_profile())
    }

    /// Wall thickness of [`Self::reducer`].
    pub const REDUCER_WALL: Real = 0.1;

    /// A concentric pipe reducer, 4.0×4.0×4.3: a tube of outer radius 2.0 (z from 0 to 1.5)
    /// joined by a cone to a tube of outer radius 1.2 (z from 2.8 to 4.3), with fillets of
    /// radius 0.4 at the cone and rounded rims; walls [`Self::REDUCER_WALL`] thick. A closed
    /// profile loop (the surface has the topology of a torus).
    #[must_use]
    pub fn reducer() -> Self {
        let t = Self::REDUCER_WALL;
        let a = DVec2::new(2.0, 0.0);
        let b = DVec2::new(2.0, 1.5);
        let c = DVec2::new(1.2, 2.8);
        let d = DVec2::new(1.2, 4.3);
        let v = [
            a,
            b,
            c,
            d,
            d - DVec2::X * t,
            offset_corner(b, c, d, t),
            offset_corner(a, b, c, t),
            a - DVec2::X * t,
        ];
        let rim = 0.49 * t;
        let r = [rim, 0.4, 0.4, rim, rim, 0.4 + t, 0.4 - t, rim];
        Self::filleted_polygon(&v, &r, true).unwrap_or_else(|_| unreachable_profile())
    }

    /// The segments of the profile.
    #[must_use]
    pub fn segments(&self) -> &[ProfileSegment] {
        &self.segments
    }

    /// Whether the profile is a closed loop.
    #[must_use]
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// Total arc length of the profile.
    #[must_use]
    pub fn profile_length(&self) -> Real {
        self.cumulative_length.last().copied().unwrap_or(0.0)
    }

    /// Exact surface area, 2π ∫ρ ds.
    #[must_use]
    pub fn area(&self) -> Real {
        TAU * self.cumulative_rho.last().copied().unwrap_or(0.0)
    }

    /// Largest ρ and the z range: `(rho_max, z_min, z_max)` (from the vertices and arcs'
    /// extreme points).
    #[must_use]
    pub fn extent(&self) -> (Real, Real, Real) {
        let (mut rho, mut lo, mut hi) = (0.0, Real::INFINITY, Real::NEG_INFINITY);
        for seg in &self.segments {
            let len = seg.length();
            for k in 0..=64 {
                let p = seg.point(len * k as Real / 64.0);
                rho = Real::max(rho, p.x);
                lo = Real::min(lo, p.y);
                hi = Real::max(hi, p.y);
            }
        }
        (rho, lo, hi)
    }

    /// The segment holding arc length `s` and the arc length within it.
    fn locate(&self, s: Real) -> (usize, Real) {
        let s = s.clamp(0.0, self.profile_length());
        let i = self
            .cumulative_length
            .partition_point(|&c| c <= s)
            .saturating_sub(1)
            .min(self.segments.len() - 1);
        (i, s - self.cumulative_length[i])
    }

    /// The exact local geometry at profile arc length `s` (clamped to the profile).
    #[must_use]
    pub fn frame(&self, s: Real) -> ProfileFrame {
        let (i, local) = self.locate(s);
        let seg = &self.segments[i];
        let point = seg.point(local);
        let tangent = seg.tangent(local);
        // Outward = right of travel: the tangent turned clockwise.
        let normal = DVec2::new(tangent.y, -tangent.x);
        let azimuthal_curvature = if point.x > 0.0 {
            -normal.x / point.x
        } else {
            // On the axis the surface is umbilic (for a smooth profile meeting the axis
            // at a right angle).
            seg.curvature()
        };
        let section_curvature =
            (point.x > 0.0 && normal.x.abs() >= 1e-9).then(|| -normal.x.signum() / point.x);
        ProfileFrame {
            point,
            tangent,
            normal,
            meridian_curvature: seg.curvature(),
            azimuthal_curvature,
            section_curvature,
            normal_elevation: normal.y.clamp(-1.0, 1.0).asin(),
        }
    }

    /// The 3D point and outward unit normal at profile arc length `s` and angle `phi` around
    /// the axis (from +x towards +y).
    #[must_use]
    pub fn point_normal(&self, s: Real, phi: Real) -> (Vec3, Vec3) {
        let f = self.frame(s);
        let (sin, cos) = phi.sin_cos();
        (
            Vec3::new(f.point.x * cos, f.point.x * sin, f.point.y),
            Vec3::new(f.normal.x * cos, f.normal.x * sin, f.normal.y),
        )
    }

    /// The profile arc length at which ∫₀ˢ ρ ds equals `w` times the total: the inverse of
    /// the area CDF, by bisection within the segment (exact to ~1e-15 of the length).
    #[must_use]
    pub fn arc_length_at_area_fraction(&self, w: Real) -> Real {
        let total = self.cumulative_rho.last().copied().unwrap_or(0.0);
        let target = w.clamp(0.0, 1.0) * total;
        let i = self
            .cumulative_rho
            .partition_point(|&c| c <= target)
            .saturating_sub(1)
            .min(self.segments.len() - 1);
        let seg = &self.segments[i];
        let want = target - self.cumulative_rho[i];
        let (mut lo, mut hi) = (0.0, seg.length());
        for _ in 0..64 {
            let mid = 0.5 * (lo + hi);
            if seg.rho_integral(mid) < want {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        self.cumulative_length[i] + 0.5 * (lo + hi)
    }

    /// `n` points spread by area, with exact outward normals.
    ///
    /// [`Sampling::QuasiUniform`] maps the R2 low-discrepancy sequence through (the inverse
    /// area CDF along the profile, the angle); [`Sampling::Random`] draws both uniformly.
    #[must_use]
    pub fn sample(&self, n: usize, sampling: Sampling) -> PointCloud {
        let (positions, normals): (Vec<Vec3>, Vec<Vec3>) = match sampling {
            Sampling::QuasiUniform => (0..n)
                .map(|i| {
                    let (a, b) = r2(i);
                    self.point_normal(self.arc_length_at_area_fraction(b), TAU * a)
                })
                .unzip(),
            Sampling::Random(seed) => {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                (0..n)
                    .map(|_| {
                        let w: Real = rng.random_range(0.0..1.0);
                        let phi: Real = rng.random_range(0.0..TAU);
                        self.point_normal(self.arc_length_at_area_fraction(w), phi)
                    })
                    .unzip()
            }
        };
        PointCloud {
            positions,
            normals: Some(normals),
        }
    }

    /// Closest profile point to a 3D point: (profile arc length, distance). Exact: the
    /// nearest surface point lies in the half-plane through `p` and the axis.
    #[must_use]
    pub fn closest(&self, p: Vec3) -> (Real, Real) {
        let q = DVec2::new(p.x.hypot(p.y), p.z);
        let mut best = (0.0, Real::INFINITY);
        for (seg, start) in self.segments.iter().zip(&self.cumulative_length) {
            let (s, d) = seg.closest(q);
            if d < best.1 {
                best = (start + s, d);
            }
        }
        best
    }

    /// Unsigned distance from `p` to the surface (exact for the line/arc profile).
    #[must_use]
    pub fn distance(&self, p: Vec3) -> Real {
        self.closest(p).1
    }

    /// Signed distance, positive outside (on the side the normals point to). Exact for
    /// tangent-continuous profiles (all of this module's shapes); at a sharp corner the
    /// sign comes from one of the two sides.
    #[must_use]
    pub fn signed_distance(&self, p: Vec3) -> Real {
        let (s, d) = self.closest(p);
        let f = self.frame(s);
        let q = DVec2::new(p.x.hypot(p.y), p.z);
        if (q - f.point).dot(f.normal) >= 0.0 {
            d
        } else {
            -d
        }
    }
}

/// Intersection of the lines `p + s·d` and `q + t·e` (p if parallel).
fn line_intersection(p: ProfilePoint, d: DVec2, q: ProfilePoint, e: DVec2) -> ProfilePoint {
    let den = d.perp_dot(e);
    if den.abs() < 1e-15 {
        return p;
    }
    p + d * ((q - p).perp_dot(e) / den)
}

/// The corner at `b` of the polyline a→b→c moved inward (to the left of travel) by `t`:
/// the intersection of the two edges' offset lines.
fn offset_corner(a: ProfilePoint, b: ProfilePoint, c: ProfilePoint, t: Real) -> ProfilePoint {
    let d1 = (b - a).normalize_or_zero();
    let d2 = (c - b).normalize_or_zero();
    line_intersection(a + d1.perp() * t, d1, b + d2.perp() * t, d2)
}

/// The built-in profiles are valid by construction (their tests check it); this keeps the
/// constructors infallible without a panic path: a unit sphere stands in.
fn unreachable_profile() -> RevolvedShape {
    let arc = ProfileSegment::Arc {
        centre: DVec2::ZERO,
        radius: 1.0,
        start_angle: -PI / 2.0,
        sweep: PI,
    };
    RevolvedShape {
        segments: vec![arc],
        closed: false,
        cumulative_length: vec![0.0, PI],
        cumulative_rho: vec![0.0, 2.0],
    }
}

#[cfg(test)]
#[path = "revolved_tests.rs"]
mod tests;
