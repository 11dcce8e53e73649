//! The cusp and the containment of a layer measured against the MLS surface itself,
//! independently of the planner's model: [`measure_layer`] → [`MeasuredDeviation`].
//!
//! A built layer is its slice contour extruded over `[bottom, top]`: through every contour
//! point a vertical wall runs from the slice height down to the bottom and up to the top.
//! The cusp is the largest distance of a wall point from the surface, outside it (*excess*:
//! the layered part sticks out) or inside (*deficit*: material is missing). The planner
//! predicts it from each sample's osculating circle (`plan::layer_deviation`) with the
//! estimated curvature that also chose the layer; here it is measured on the zero set of g,
//! with no curvature anywhere:
//!
//! - **Where.** Every point of every contour of the layer, on each half-wall (from the
//!   contour point down to the bottom, and up to the top) of length ℓ: at its end, and
//!   where it turns back. The signed distance f along a half-wall starts at 0 (the contour
//!   point is on the surface), ends at f(ℓ), and its slope there is n·e (n the normal at
//!   the end's foot, e the wall's direction); the parabola with these three values has its
//!   vertex inside the half-wall where the wall turns back towards the surface (a convex
//!   surface with the wall running inward, the "turn" case of `docs/cusp.md`), and there
//!   the distance is measured too. For a circular profile the parabola is exact to second
//!   order and the measured vertex is the maximum; `deviation_tests.rs` compares the result
//!   with 64 points per half-wall.
//! - **How far, near the surface.** From a wall point w, along the ray down the gradient
//!   of g at w to its root. φ(t) = |g| along the ray is known at 0 with its slope |∇g|; one
//!   more value at the first-order distance |g|/|∇g| fixes a quadratic, whose root is
//!   corrected by a Newton step on one more value of g. The error left after a correction
//!   e is about e²/h (Newton converges quadratically, at a rate φ''/φ' ~ 1/h); it must be
//!   below 10⁻⁴ δ (and the first-order distance below h/4), else the root is bracketed by steps
//!   of the first-order distance, at most h/4 (the next zero past the surface, the spurious
//!   one between sheets, is about h beyond it), and found by regula falsi to that
//!   tolerance. The distance is the ray's length, signed by g(w) (positive outside). Plain
//!   Newton steps would overshoot: g flattens away from the surface (at 0.34 h from a
//!   sphere |∇g| is a third of its value on it) and the second step lands on the spurious
//!   zero. Near the surface ∇g is along the normal of the nearest surface point to first
//!   order in the distance d, so the ray's length is the distance to a relative O((dκ)²),
//!   and never below it.
//! - **How far, farther out.** g describes the surface only near it: it stops growing
//!   along the normal at about h/√3, changes sign again beyond about h and then grows along
//!   the normal again. Where g grows against the normal field at w, the weight sum there is
//!   below 0.6 of the surface's typical one (about 0.7 h away), or the ray finds no root,
//!   the nearest input point is moved onto the surface (Newton steps) and slid along it
//!   (steps of at most h/4, each moved back onto the surface) until w lies on its normal;
//!   the distance is |w − s|, signed by that normal. Where that runs off the data (a scan's
//!   hole, its edge) the point counts as unmeasured.
//!
//! A face of the layer (its top or bottom where the contours above or below differ) is
//! measured at its edges only, through the walls' end points; a feature with no contour in
//! the layer at all (a dome wholly between two slice heights) is not seen here: the planner's
//! samples guard against it.
//!
//! Cost: one gradient and two values of g per wall point near the surface; one wall point
//! per half-wall, two where it turns; one half-wall per contour point for a bottom or top
//! cut, two for a middle one. The evaluations share the neighbour queries of one
//! [`mls_core::Patch`]. `docs/accuracy.md` gives the time against the contours'.

use mls_core::{MlsSurface, Patch, Real, Vec3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::model::{Containment, Contour, LayerFrame};

/// The deviation of one layer (or of a whole part) from the MLS surface, measured at the
/// walls of its contour points ([`measure_layer`]). In input units. Equality compares what
/// is written to the JSON (not the heights of the farthest points, working data of the
/// slicer that a result read back does not have).
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct MeasuredDeviation {
    /// The larger of `excess` and `deficit`: the measured cusp.
    pub cusp: Real,
    /// Largest distance of a wall point outside the surface (material in excess).
    pub excess: Real,
    /// Largest distance of a wall point inside the surface (material missing).
    pub deficit: Real,
    /// Wall points measured.
    pub points: usize,
    /// Wall points where the surface could not be reached (no data within the cutoff, a
    /// vanishing gradient, no convergence): not in the figures above.
    pub unmeasured: usize,
    /// Height along the axis of the wall point farthest outside (the lowest of equals);
    /// not written to the JSON.
    #[serde(skip)]
    pub excess_at: Real,
    /// Height along the axis of the wall point farthest inside (the lowest of equals); not
    /// written to the JSON.
    #[serde(skip)]
    pub deficit_at: Real,
}

impl PartialEq for MeasuredDeviation {
    fn eq(&self, other: &Self) -> bool {
        self.cusp == other.cusp
            && self.excess == other.excess
            && self.deficit == other.deficit
            && self.points == other.points
            && self.unmeasured == other.unmeasured
    }
}

impl MeasuredDeviation {
    /// Side-wise maximum, counts added.
    #[must_use]
    pub fn max(self, other: Self) -> Self {
        // The larger, and of equals the lower: the same whichever way the tasks combine.
        let larger = |a: (Real, Real), b: (Real, Real)| {
            if b.0 > a.0 || (b.0 == a.0 && b.1 < a.1) {
                b
            } else {
                a
            }
        };
        let (excess, excess_at) = larger(
            (self.excess, self.excess_at),
            (other.excess, other.excess_at),
        );
        let (deficit, deficit_at) = larger(
            (self.deficit, self.deficit_at),
            (other.deficit, other.deficit_at),
        );
        Self {
            cusp: excess.max(deficit),
            excess,
            deficit,
            points: self.points + other.points,
            unmeasured: self.unmeasured + other.unmeasured,
            excess_at,
            deficit_at,
        }
    }

    /// The height of the wall point farthest on the side `containment` forbids (see
    /// [`Self::wrong_side`]); `None` for mid or where no point lies on that side.
    #[must_use]
    pub fn wrong_side_at(&self, containment: Containment) -> Option<Real> {
        match containment {
            Containment::Excess if self.deficit > 0.0 => Some(self.deficit_at),
            Containment::Deficient if self.excess > 0.0 => Some(self.excess_at),
            _ => None,
        }
    }

    /// The deviation on the side `containment` forbids: the deficit for excess (the part
    /// must contain the surface), the excess for deficient, 0 for mid.
    #[must_use]
    pub fn wrong_side(&self, containment: Containment) -> Real {
        match containment {
            Containment::Excess => self.deficit,
            Containment::Deficient => self.excess,
            Containment::Mid => 0.0,
        }
    }

    /// One wall point, at `height` along the axis, `signed` its distance (positive
    /// outside; `None`: unmeasured).
    fn record(&mut self, signed: Option<Real>, height: Real) {
        let one = match signed {
            Some(d) if d > 0.0 => Self {
                excess: d,
                excess_at: height,
                points: 1,
                ..Self::default()
            },
            Some(d) => Self {
                deficit: -d,
                deficit_at: height,
                points: 1,
                ..Self::default()
            },
            None => Self {
                unmeasured: 1,
                ..Self::default()
            },
        };
        *self = self.max(one);
    }
}

/// The wall of one layer: its slab and where its contours were cut.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LayerWalls {
    /// Bottom of the slab along the axis.
    pub bottom: Real,
    /// Top of the slab.
    pub top: Real,
    /// Height of the slice plane the contours lie on.
    pub slice_height: Real,
}

/// Measures the deviation of the layer `walls` with contours `contours` from the MLS
/// surface: each contour point's wall runs from its own height (the slice plane for a slice
/// contour) down to the bottom and up to the top; see the module docs. `cusp` is the bound the layer was
/// planned for (it sets the distance tolerance, 10⁻⁴ of it).
#[must_use]
pub fn measure_layer(
    surface: &MlsSurface,
    frame: LayerFrame,
    walls: LayerWalls,
    contours: &[Contour],
    cusp: Real,
) -> MeasuredDeviation {
    // One neighbour query per contour point covers its wall, up to WALL_REACH × h, and the
    // rays from it to the surface (the first-order ray is at most h/4 long near the
    // surface). Longer walls (thick layers on a dense cloud) are not covered from the
    // contour point: a query reaching that far would return ever more candidates for each
    // evaluation to filter (the 10 M-point sphere: layers of 14 h); there the patch
    // recentres on the wall's far points (`Patch::select` recentres out of its reach).
    let h = surface.h();
    let reach = (walls.top - walls.bottom).min(WALL_REACH * h) + 0.35 * h;
    let points: Vec<Vec3> = contours
        .iter()
        .flat_map(|c| c.points.iter().copied())
        .collect();
    // In tasks of a fixed number of points, so that a restack's or a split's single layer
    // uses every thread too. Each point's walls are measured from its own neighbour query
    // (`Patch::recenter`), and the figures combine by maxima and counts: the result is the
    // same bits whatever the tasks and the threads.
    points
        .par_chunks(POINTS_PER_TASK)
        .map(|chunk| {
            let mut out = MeasuredDeviation::default();
            let Some(first) = chunk.first() else {
                return out;
            };
            // (The probe's patch starts centred on the first point.)
            let mut probe = WallProbe::new(surface, *first, reach, cusp);
            for (i, &p) in chunk.iter().enumerate() {
                // Each point's wall runs from its own height (the slice plane's for a slice
                // contour; a containment outline's points lie on the sections they came
                // from).
                let height = frame.height(p).clamp(walls.bottom, walls.top);
                let halves = [
                    height - walls.bottom, // down
                    walls.top - height,    // up
                ];
                if i > 0 {
                    probe.patch.recenter(p);
                }
                for (sign, length) in [(-1.0, halves[0]), (1.0, halves[1])] {
                    if length > 0.0 {
                        let wall = HalfWall {
                            from: p,
                            height,
                            sign,
                            length,
                        };
                        probe.half_wall(wall, frame.axis, &mut out);
                    }
                }
            }
            out
        })
        .reduce(MeasuredDeviation::default, MeasuredDeviation::max)
}

/// One half of a contour point's wall: from the point `from` (on the surface, at `height`
/// along the axis) down (`sign` −1) or up (+1) for `length`.
#[derive(Debug, Clone, Copy)]
struct HalfWall {
    from: Vec3,
    height: Real,
    sign: Real,
    length: Real,
}

/// The longest wall, in units of h, one neighbour query of [`measure_layer`] covers.
const WALL_REACH: Real = 2.0;

/// Contour points per task of [`measure_layer`].
const POINTS_PER_TASK: usize = 8;

/// The distance evaluations of one layer, sharing neighbour queries.
struct WallProbe<'a> {
    surface: &'a MlsSurface,
    patch: Patch<'a>,
    /// Weight sum below which the data does not support the field.
    min_weight: Real,
    /// The distance's tolerance.
    tolerance: Real,
    /// The surface's Gaussian scale.
    h: Real,
    /// Longest bracketing step (h/4).
    max_step: Real,
    /// Weight sum below which a point is too far from the surface for the ray: 0.6 of the
    /// surface's typical weight (at about 0.7 h from it).
    near_weight: Real,
    /// Farthest a surface point is looked for (the cutoff radius).
    max_distance: Real,
}

impl<'a> WallProbe<'a> {
    fn new(surface: &'a MlsSurface, near: Vec3, reach: Real, cusp: Real) -> Self {
        Self {
            surface,
            patch: surface.patch(near, reach),
            min_weight: surface.min_weight(),
            tolerance: 1e-4 * cusp,
            h: surface.h(),
            max_step: 0.25 * surface.h(),
            near_weight: 0.6 * surface.typical_weight(),
            max_distance: surface.cutoff_radius(),
        }
    }

    /// Measures the half-wall `wall` (`axis` the unit axis): at its end, and where the wall
    /// turns back towards the surface inside it.
    fn half_wall(&mut self, wall: HalfWall, axis: Vec3, out: &mut MeasuredDeviation) {
        let HalfWall {
            from: p,
            height,
            sign,
            length,
        } = wall;
        let dir = axis * sign;
        let Some((end, normal)) = self.signed_distance(p + dir * length) else {
            out.record(None, height + sign * length);
            return;
        };
        out.record(Some(end), height + sign * length);
        // The parabola f(t) = a t + b t² with f(0) = 0 (p is on the surface), f(ℓ) = end
        // and f'(ℓ) = n·dir (the signed distance grows along the normal at the foot): its
        // vertex inside the half-wall is where the wall turns back (or crosses the
        // surface and back); measure there.
        let slope = normal.dot(dir);
        let b = (slope * length - end) / (length * length);
        let a = slope - 2.0 * b * length;
        if b == 0.0 || !b.is_finite() {
            return;
        }
        let vertex = -a / (2.0 * b);
        let peak = a * vertex + b * vertex * vertex;
        if vertex > 0.0 && vertex < length && peak.abs() > self.tolerance {
            out.record(
                self.signed_distance(p + dir * vertex).map(|(d, _)| d),
                height + sign * vertex,
            );
        }
    }

    /// The signed distance from `w` to the surface (positive outside) and the unit normal
    /// there (to first order in the distance): along the ray down the gradient where `w` is
    /// within the field's reach of the surface, else from the nearest surface point
    /// ([`Self::far_distance`]); `None` where neither reaches a valid surface point.
    fn signed_distance(&mut self, w: Vec3) -> Option<(Real, Vec3)> {
        let Some(f) = self
            .patch
            .gradient(w)
            .ok()
            .filter(|f| f.weight_sum >= self.min_weight && f.g.is_finite())
        else {
            // Too far from the data for g (more than about 1.5 h): from the nearest point.
            return self.far_distance(w);
        };
        let slope = f.gradient.length();
        // Only near the surface does g describe it: where g grows along the normal field
        // (less than about h/√3 from the surface; beyond about h g even changes sign, and
        // grows along the normal again) and the weight is not much below the surface's
        // (it falls as e^(−d²/h²)).
        if !(slope > 0.0
            && slope.is_finite()
            && f.gradient.dot(f.normal) > 0.0
            && f.weight_sum >= self.near_weight)
        {
            return self.far_distance(w);
        }
        let normal = f.gradient / slope;
        if f.g == 0.0 {
            return Some((0.0, normal));
        }
        let side = f.g.signum();
        let dir = normal * -side;
        let first = f.g.abs() / slope;
        let quadratic = if first <= self.max_step {
            self.ray_quadratic(w, dir, f.g, slope, first)
        } else {
            None
        };
        quadratic
            .or_else(|| self.ray_root(w, dir, f.g, first.min(self.max_step)))
            .map(|t| (side * t, normal))
            .or_else(|| self.far_distance(w))
    }

    /// The root of g on the ray `w + t dir` from two values: φ(t) = |g| along the ray has
    /// φ(0) = |g(w)| = `slope` × `first` and φ'(0) = −`slope`; with φ(`first`) it fixes a
    /// quadratic, whose root t₂ is corrected by one Newton step on φ(t₂) (the quadratic's
    /// slope there). `None` (so the caller brackets) when the correction e leaves an error
    /// e²/h above the tolerance, or the quadratic has no root: far from the surface, or a
    /// kink in g.
    fn ray_quadratic(
        &mut self,
        w: Vec3,
        dir: Vec3,
        g0: Real,
        slope: Real,
        first: Real,
    ) -> Option<Real> {
        let side = g0.signum();
        let phi1 = side * self.g(w + dir * first)?;
        // φ(t) = φ₀ − slope t + c t², through (first, φ₁); φ₀ − slope·first = 0.
        let c = phi1 / (first * first);
        let disc = 1.0 - 4.0 * phi1 / (slope * first);
        if !(disc >= 0.0) {
            return None;
        }
        let t2 = 2.0 * first / (1.0 + disc.sqrt());
        let phi2 = side * self.g(w + dir * t2)?;
        let d2 = -slope + 2.0 * c * t2;
        if !(d2 < 0.0) {
            return None;
        }
        let t3 = t2 - phi2 / d2;
        // Newton converges quadratically, at a rate set by φ''/φ' ~ 1/h: after a step of
        // e the error is about e²/h.
        let e = t3 - t2;
        (e * e <= self.tolerance * self.h && t3 >= 0.0).then_some(t3)
    }

    /// The nearest root of g on the ray `w + t dir` (t ≥ 0, g(w) = `g0`), bracketed by
    /// steps of `step` (at most h/4: the next zero beyond the surface, the spurious one
    /// between sheets, is about h past it) up to the cutoff radius; `None` where the data
    /// thins out first.
    fn ray_root(&mut self, w: Vec3, dir: Vec3, g0: Real, step: Real) -> Option<Real> {
        let (mut a, mut ga) = (0.0, g0);
        let mut b = step;
        let gb = loop {
            let gb = self.g(w + dir * b)?;
            if gb.signum() != g0.signum() || gb == 0.0 {
                break gb;
            }
            (a, ga) = (b, gb);
            b += step;
            if b > self.max_distance {
                return None;
            }
        };
        self.illinois(w, dir, a, ga, b, gb)
    }

    /// The signed distance from `w` to the nearest surface point found from the nearest
    /// input point: that point moved onto the surface, then slid along the tangent plane
    /// towards the foot of `w` (each time moved back onto the surface) until `w − s` is
    /// normal to the surface at `s`; signed by the normal there. For wall points farther
    /// from the surface than g describes it (about h/√3); costlier than the ray.
    fn far_distance(&mut self, w: Vec3) -> Option<(Real, Vec3)> {
        let nearest = self.surface.index().nearest(w);
        let start = *self.surface.positions().get(nearest.index)?;
        let (mut s, mut normal) = self.onto_surface(start)?;
        for _ in 0..8 {
            let d = w - s;
            let tangential = d - normal * d.dot(normal);
            let length = tangential.length();
            if length <= self.tolerance {
                break;
            }
            let slide = tangential * (self.max_step.min(length) / length);
            (s, normal) = self.onto_surface(s + slide)?;
        }
        let d = w - s;
        Some((d.length().copysign(d.dot(normal)), normal))
    }

    /// `x` moved onto the surface by Newton steps along ∇g (x within the field's reach of
    /// it), with the unit normal there; `None` where it does not converge to a valid root.
    fn onto_surface(&mut self, mut x: Vec3) -> Option<(Vec3, Vec3)> {
        for _ in 0..12 {
            let f = self.patch.gradient(x).ok()?;
            let len2 = f.gradient.length_squared();
            if !(f.weight_sum >= self.min_weight && len2 > 0.0 && len2.is_finite()) {
                return None;
            }
            let step = f.gradient * (f.g / len2);
            x -= step;
            if step.length() <= self.tolerance {
                let normal = f.gradient / len2.sqrt();
                return (f.gradient.dot(f.normal) > 0.0).then_some((x, normal));
            }
        }
        None
    }

    /// g at `x` where the data supports it.
    fn g(&mut self, x: Vec3) -> Option<Real> {
        let v = self.patch.implicit(x).ok()?;
        (v.weight_sum >= self.min_weight && v.g.is_finite()).then_some(v.g)
    }

    /// The root of g on `w + t dir` in the bracket `[a, b]` (signs of `ga`, `gb` differ):
    /// regula falsi with the Illinois modification, to the tolerance.
    fn illinois(
        &mut self,
        w: Vec3,
        dir: Vec3,
        mut a: Real,
        mut ga: Real,
        mut b: Real,
        mut gb: Real,
    ) -> Option<Real> {
        let mut last = 0i8;
        for _ in 0..60 {
            if (b - a).abs() <= self.tolerance || gb == 0.0 {
                break;
            }
            let t = (a * gb - b * ga) / (gb - ga);
            let t = if t.is_finite() && t > a.min(b) && t < a.max(b) {
                t
            } else {
                0.5 * (a + b)
            };
            let gt = self.g(w + dir * t)?;
            if gt.signum() == gb.signum() {
                (b, gb) = (t, gt);
                if last == -1 {
                    ga *= 0.5;
                }
                last = -1;
            } else {
                (a, ga) = (t, gt);
                if last == 1 {
                    gb *= 0.5;
                }
                last = 1;
            }
        }
        // The bracket's end nearer the root by the linear interpolation.
        let t = if (ga - gb).abs() > 0.0 {
            (a * gb - b * ga) / (gb - ga)
        } else {
            0.5 * (a + b)
        };
        t.is_finite().then(|| t.clamp(a.min(b), a.max(b)))
    }
}

#[cfg(test)]
#[path = "deviation_tests.rs"]
mod deviation_tests;
