//! The cusp of one layer wall against the osculating circle, and its inverse.
//!
//! # The model (paper §5.3, Dolenc & Mäkelä)
//!
//! Work in the vertical plane through a surface point `p` that contains the surface normal
//! `n`. Coordinates: `r` along the horizontal part of `n` (outward), `z` along the build
//! axis. `n = (cos θ, sin θ)`, θ the signed angle between the normal and the horizontal
//! plane, so `n_z = n·axis = sin θ` (> 0 up-facing). The vertical section of the surface is
//! replaced by its osculating circle of radius `ρ = 1/|κ|`, centre `c = p + n/κ` (κ < 0:
//! convex, centre inside the part; κ > 0: concave, centre outside; κ = 0: the tangent line).
//!
//! Within a layer the layered part's boundary is a vertical wall through the contour point,
//! here `p`. The **cusp** is the largest distance, along the circle's normal, between a wall
//! point and the circle, i.e. `|‖w − c‖ − ρ|` (for κ = 0: `|(w − p)·n|`). It is *excess*
//! where the wall lies outside the nominal part (material to machine away) and *deficit*
//! where it lies inside.
//!
//! ```text
//!        z (axis)                    wall running up from p (cut at the layer bottom):
//!        ^   |  w = p + t·e          s = n·e = sin θ; running down (cut at the top):
//!        |   | /                     s = −sin θ. A middle cut is both, each d/2 long.
//!        |   |/   n
//!        |   p ----> (cos θ, sin θ)
//!        |  /  ·
//!        | /     · c (convex: c = p − ρ n)
//! ```
//!
//! # One wall of length ℓ from p along `e` (`e = ±axis`, `s = n·e`)
//!
//! `‖w(t) − c‖² = t² − 2 s t/κ + ρ²`, hence the signed outward offset of `w(t)`
//!
//! ```text
//!   f(t) = (2 s t − κ t²) / (1 + √(1 − 2 s κ t + κ² t²))        (> 0: excess side)
//! ```
//!
//! (`f = ±(‖w − c‖ − ρ)`, written without cancellation: exact at κ = 0, where `f = s t`,
//! and for huge ρ). `f` starts with slope `s`; `|f|` is monotone unless `s κ > 0`, when the
//! wall first runs towards the centre: `|f|` rises to `ρ(1 − cos θ)` at `t* = s/κ`, falls to
//! 0 where the wall re-crosses the circle at `t = 2 s/κ`, and then grows on the other side.
//! With `a = |s|`, `k = |κ|`, the largest ℓ with cusp ≤ δ is
//!
//! * **no turn** (`s κ ≤ 0`: convex with the wall running outward, concave with the wall
//!   running inward, or flat): `ℓ = −ρa + √(ρ²a² + 2ρδ + δ²)`
//!   `= (2δ + δ²k)/(a + √(a² + 2δk + δ²k²))`; `k = 0` gives `δ/a`, `a = k = 0` gives ∞.
//!   The whole wall is on the side of `sign(s)` (for `s = 0`: excess if convex).
//! * **turn** (`s κ > 0`), when the near-side maximum `ρ(1 − cos θ) ≥ δ`:
//!   `ℓ = ρa − √(ρ²a² − 2ρδ + δ²) = (2δ − δ²k)/(a + √(a² − 2δk + δ²k²))`.
//! * **turn, negative discriminant** (`ρ(1 − cos θ) < δ`, i.e. `ρ²a² − 2ρδ + δ² < 0`): the
//!   near side never reaches δ. With containment required, the bound is where the wall
//!   re-crosses the circle, `ℓ = 2ρa` (beyond it the wall is on the wrong side); without, the
//!   far root `ℓ = ρa + √(ρ²a² + 2ρδ + δ²)`.
//!
//! A containment requirement that the wall violates from its first point (the wall starts on
//! the wrong side, `sign(s)` opposite) gives `ℓ = 0`.
//!
//! # The paper's four excess cases (its k > 0 is convex)
//!
//! (a) convex up-facing and (c) convex down-facing are the *no turn* case with
//! `a = |sin θ|`: (a) is right, (c) is not (`ρ sin θ − √(ρ² sin²θ − 2ρδ − δ²)` is no
//! circle–segment distance). (b) concave down-facing and (d) concave up-facing are the *turn*
//! case: (d) is right (missing the negative discriminant), (b) is not
//! (`+2ρδ − δ²` under the root is no circle–segment distance). See `docs/cusp.md`.

use mls_core::Real;

use crate::model::Containment;

/// Where, within a layer, the slice contour is cut.
///
/// The layer wall is the vertical extrusion of that contour over the layer, so the cut is
/// where the wall meets the nominal surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CutAt {
    /// At the layer's bottom: the wall runs up from the contour.
    Bottom,
    /// At the layer's top: the wall runs down from the contour.
    Top,
    /// At mid-height: the wall runs half the thickness up and half down.
    Middle,
}

impl CutAt {
    /// The slice height of a layer `[bottom, top]` cut this way.
    #[must_use]
    pub fn height(self, bottom: Real, top: Real) -> Real {
        match self {
            CutAt::Bottom => bottom,
            CutAt::Top => top,
            CutAt::Middle => 0.5 * (bottom + top),
        }
    }

    /// The cut that gives `containment` at a surface point with normal component `normal_z`
    /// along the build axis, when this point alone is considered.
    ///
    /// Excess: an up-facing surface (the part narrows upwards) needs the contour cut at the
    /// bottom, a down-facing one at the top. Deficient: the reverse. Mid: the middle.
    #[must_use]
    pub fn for_containment(containment: Containment, normal_z: Real) -> Self {
        let up = normal_z >= 0.0;
        match (containment, up) {
            (Containment::Mid, _) => CutAt::Middle,
            (Containment::Excess, true) | (Containment::Deficient, false) => CutAt::Bottom,
            (Containment::Excess, false) | (Containment::Deficient, true) => CutAt::Top,
        }
    }
}

/// The largest deviation of a layer wall from the nominal surface, on each side.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct WallDeviation {
    /// Largest distance where the wall lies outside the nominal part (excess material).
    /// Zero when the layered part contains the nominal part here.
    pub excess: Real,
    /// Largest distance where the wall lies inside the nominal part (missing material).
    /// Zero when the nominal part contains the layered part here.
    pub deficit: Real,
}

impl WallDeviation {
    /// The cusp height: the larger of the two sides.
    #[must_use]
    pub fn cusp(&self) -> Real {
        self.excess.max(self.deficit)
    }

    /// The side-wise maximum of two deviations.
    #[must_use]
    pub fn max(self, other: Self) -> Self {
        Self {
            excess: self.excess.max(other.excess),
            deficit: self.deficit.max(other.deficit),
        }
    }

    /// The deviation on the side that `containment` forbids (deficit for excess, excess for
    /// deficient, zero for mid).
    #[must_use]
    pub fn wrong_side(&self, containment: Containment) -> Real {
        match containment {
            Containment::Excess => self.deficit,
            Containment::Deficient => self.excess,
            Containment::Mid => 0.0,
        }
    }
}

/// Signed outward offset `f(t)` of the wall point at distance `t` from `p` (module docs).
fn signed_offset(t: Real, s: Real, kappa: Real) -> Real {
    let root = (1.0 - 2.0 * s * kappa * t + kappa * kappa * t * t)
        .max(0.0)
        .sqrt();
    (2.0 * s * t - kappa * t * t) / (1.0 + root)
}

/// Deviation of a wall of length `len` running from `p` in a direction `e` with `n·e = s`.
fn one_sided_deviation(len: Real, s: Real, kappa: Real) -> WallDeviation {
    let mut dev = WallDeviation::default();
    if len.is_nan() || len <= 0.0 {
        return dev;
    }
    let mut add = |f: Real| {
        if f > 0.0 {
            dev.excess = dev.excess.max(f);
        } else {
            dev.deficit = dev.deficit.max(-f);
        }
    };
    add(signed_offset(len, s, kappa));
    if kappa != 0.0 {
        // The wall point nearest to the centre, where |f| peaks on the near side.
        let t_star = s / kappa;
        if t_star > 0.0 && t_star < len {
            add(signed_offset(t_star, s, kappa));
        }
    }
    dev
}

/// Which deviations a thickness bound must keep within the cusp.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum SideRule {
    /// Excess only: the wall must never be inside the part.
    Excess,
    /// Deficit only: the wall must never be outside the part.
    Deficit,
    /// Either side, each at most the cusp.
    Either,
}

impl SideRule {
    fn of(containment: Containment) -> Self {
        match containment {
            Containment::Excess => SideRule::Excess,
            Containment::Deficient => SideRule::Deficit,
            Containment::Mid => SideRule::Either,
        }
    }

    /// Whether a wall starting on the excess (`true`) or deficit side is allowed at all.
    fn allows(self, excess_side: bool) -> bool {
        match self {
            SideRule::Excess => excess_side,
            SideRule::Deficit => !excess_side,
            SideRule::Either => true,
        }
    }
}

/// Largest length of a one-sided wall (direction with `n·e = s`) whose cusp is ≤ `delta`
/// and that respects `rule` (module docs, "One wall of length ℓ").
fn one_sided_bound(s: Real, kappa: Real, delta: Real, rule: SideRule) -> Real {
    let a = s.abs();
    let k = kappa.abs();
    if s * kappa > 0.0 {
        // Turn: the wall first runs towards the centre; near side = sign(s).
        if !rule.allows(s > 0.0) {
            return 0.0;
        }
        // Near-side maximum ρ(1 − cos θ) = a² / (k (1 + cos θ)), compared with δ as
        // δk ≤ 1 − cos θ to stay exact for huge ρ.
        let cos_theta = (1.0 - a * a).max(0.0).sqrt();
        let near_reaches_delta = delta * k <= a * a / (1.0 + cos_theta);
        if near_reaches_delta {
            let disc = (a * a - 2.0 * delta * k + delta * delta * k * k).max(0.0);
            (2.0 * delta - delta * delta * k) / (a + disc.sqrt())
        } else if rule == SideRule::Either {
            // Past the re-crossing, up to the far root.
            (a + (a * a + 2.0 * delta * k + delta * delta * k * k).sqrt()) / k
        } else {
            // Negative discriminant: the cusp never reaches δ before the wall re-crosses
            // the circle; beyond that point it would be on the wrong side.
            2.0 * a / k
        }
    } else {
        // No turn: |f| grows monotonically on one side.
        if a == 0.0 && k == 0.0 {
            return Real::INFINITY; // vertical flat wall: no deviation at all
        }
        let excess_side = if a > 0.0 { s > 0.0 } else { kappa < 0.0 };
        if !rule.allows(excess_side) {
            return 0.0;
        }
        (2.0 * delta + delta * delta * k)
            / (a + (a * a + 2.0 * delta * k + delta * delta * k * k).sqrt())
    }
}

fn clamp_unit(normal_z: Real) -> Real {
    normal_z.clamp(-1.0, 1.0)
}

/// The exact wall deviation of a layer of thickness `thickness` whose contour is cut `cut`
/// at a surface point with normal component `normal_z` along the axis and vertical normal
/// curvature `kappa` (negative where convex), against that point's osculating circle.
///
/// Non-finite input gives an infinite deviation (never NaN).
#[must_use]
pub fn wall_deviation(thickness: Real, normal_z: Real, kappa: Real, cut: CutAt) -> WallDeviation {
    if !(thickness.is_finite() && normal_z.is_finite() && kappa.is_finite()) {
        return WallDeviation {
            excess: Real::INFINITY,
            deficit: Real::INFINITY,
        };
    }
    let nz = clamp_unit(normal_z);
    match cut {
        CutAt::Bottom => one_sided_deviation(thickness, nz, kappa),
        CutAt::Top => one_sided_deviation(thickness, -nz, kappa),
        CutAt::Middle => one_sided_deviation(0.5 * thickness, nz, kappa).max(one_sided_deviation(
            0.5 * thickness,
            -nz,
            kappa,
        )),
    }
}

/// The exact cusp height of a layer of thickness `thickness` cut `cut` at a surface point
/// (`normal_z = n·axis`, `kappa` the vertical normal curvature, negative where convex):
/// the largest normal distance between the wall and the osculating circle.
///
/// The inverse of [`max_thickness`] with [`Containment::Mid`]: a flat sloped surface
/// gives `thickness · |normal_z|` (for a middle cut: half of it, on each side).
#[must_use]
pub fn cusp_height(thickness: Real, normal_z: Real, kappa: Real, cut: CutAt) -> Real {
    wall_deviation(thickness, normal_z, kappa, cut).cusp()
}

/// The largest layer thickness whose cusp at a surface point is at most `cusp`.
///
/// `normal_z = n·axis` (sin θ, > 0 up-facing), `kappa` the vertical normal curvature
/// (negative where convex, 0 for a flat section), `cut` where the layer's contour is cut.
/// `containment` restricts the side the wall may lie on: [`Containment::Excess`] (never
/// inside the part), [`Containment::Deficient`] (never outside), [`Containment::Mid`]
/// (either side, each at most `cusp`). Returns
/// - `Real::INFINITY` where nothing limits the layer (a vertical flat wall), so callers
///   clamp to their layer limits;
/// - `0.0` where no layer can meet the containment (the wall starts on the wrong side:
///   e.g. excess on an up-facing surface cut at the layer top), or for non-finite or
///   non-positive input. Never NaN.
///
/// Horizontal surfaces (`|normal_z| = 1`) give `cusp` (the layer rises straight above a
/// flat or dome-top point), or the crossing/far-root bounds for a concave pit.
#[must_use]
pub fn max_thickness(
    normal_z: Real,
    kappa: Real,
    cusp: Real,
    containment: Containment,
    cut: CutAt,
) -> Real {
    if !(normal_z.is_finite() && kappa.is_finite() && cusp.is_finite() && cusp > 0.0) {
        return 0.0;
    }
    let nz = clamp_unit(normal_z);
    let rule = SideRule::of(containment);
    match cut {
        CutAt::Bottom => one_sided_bound(nz, kappa, cusp, rule),
        CutAt::Top => one_sided_bound(-nz, kappa, cusp, rule),
        CutAt::Middle => {
            2.0 * one_sided_bound(nz, kappa, cusp, rule)
                .min(one_sided_bound(-nz, kappa, cusp, rule))
        }
    }
}

/// The wall deviation seen by a surface sample that is *not* at the cut: the sample sits at
/// height 0, the layer spans `[bottom, top]` and is cut at `cut_height` (all relative to the
/// sample's height).
///
/// The contour point is the point of the sample's osculating circle at `cut_height` on the
/// sample's side of the circle; its normal component is `n_z − κ·cut_height` (moving along
/// the circle). The wall through it is evaluated by [`wall_deviation`]'s formulas. When the
/// cut plane misses the circle (a dome top below a top cut, a pit bottom above a bottom cut,
/// or a flat horizontal face not at the cut), the layer is either empty there (convex, or
/// the face seen from its open side: a deficit) or solid (concave, or the face's closed side:
/// an excess), by the vertical extent of the nominal surface within the layer.
#[must_use]
pub fn layer_deviation(
    normal_z: Real,
    kappa: Real,
    bottom: Real,
    top: Real,
    cut_height: Real,
) -> WallDeviation {
    if !(normal_z.is_finite()
        && kappa.is_finite()
        && bottom.is_finite()
        && top.is_finite()
        && cut_height.is_finite())
    {
        return WallDeviation {
            excess: Real::INFINITY,
            deficit: Real::INFINITY,
        };
    }
    let nz = clamp_unit(normal_z);
    let nz_cut = nz - kappa * cut_height;
    let flat_face = kappa == 0.0 && nz.abs() >= 1.0 && cut_height != 0.0;
    if nz_cut.abs() <= 1.0 && !flat_face {
        return one_sided_deviation(top - cut_height, nz_cut, kappa).max(one_sided_deviation(
            cut_height - bottom,
            -nz_cut,
            kappa,
        ));
    }
    // The cut plane misses the local surface.
    let (centre, radius) = if kappa == 0.0 {
        (0.0, 0.0)
    } else {
        (nz / kappa, 1.0 / kappa.abs())
    };
    let above = cut_height > centre;
    let extent = if above {
        (top.min(centre + radius) - bottom).max(0.0)
    } else {
        (top - bottom.max(centre - radius)).max(0.0)
    };
    let empty = if kappa == 0.0 {
        // Up-facing face: open above; down-facing: open below.
        above == (nz > 0.0)
    } else {
        kappa < 0.0
    };
    if empty {
        WallDeviation {
            excess: 0.0,
            deficit: extent,
        }
    } else {
        WallDeviation {
            excess: extent,
            deficit: 0.0,
        }
    }
}

#[cfg(test)]
#[path = "cusp_tests.rs"]
mod cusp_tests;
