//! [`Patch`]: the field near one place, with the neighbour query done once.
//!
//! Contour marching and root finding evaluate g many times within a small region. A patch
//! gathers the points within `cutoff + reach` of its centre once; any evaluation within
//! `reach` of the centre then filters that list by the exact cutoff, so it sees exactly the
//! neighbour set a fresh query would, and the results are identical to
//! [`MlsSurface::implicit`], [`MlsSurface::gradient`] and [`MlsSurface::sample`].

use super::kernel::Near;
use super::{FieldGradient, FieldSample, FieldValue, MlsSurface, SurfaceKind, apss};
use crate::error::{MlsError, Result};
use crate::math::{Real, Vec3, exp_weights};
use crate::spatial::Neighbor;

/// The field near a centre point; see the module docs.
#[derive(Debug)]
pub struct Patch<'a> {
    surface: &'a MlsSurface,
    center: Vec3,
    reach: Real,
    /// The reach asked for at creation: [`Patch::ensure_ball`] never goes below it.
    min_reach: Real,
    /// The candidates (points within `cutoff + reach` of the centre), structure of arrays:
    /// the cutoff test of every evaluation reads only the positions, in a loop the
    /// compiler vectorises.
    candidates: Candidates,
    /// Scratch: |x − qᵢ|² of every candidate for the current evaluation.
    dist2: Vec<Real>,
    /// Scratch: the exponents −αᵢ|x − qᵢ|² of the neighbours within the cutoff, then
    /// their weights θᵢ.
    exponents: Vec<Real>,
    /// Scratch: the indices of the candidates within the cutoff ([`Patch::select`]).
    selected: Vec<u32>,
    near: Vec<Near>,
    found: Vec<Neighbor>,
}

/// The candidates of a [`Patch`]: the positions one array per coordinate (for the
/// vectorised distance pass), and each point with its normal and scale (copied once per
/// query, so evaluations read them in order instead of across the whole cloud).
#[derive(Debug, Default)]
struct Candidates {
    x: Vec<Real>,
    y: Vec<Real>,
    z: Vec<Real>,
    /// αᵢ of each candidate (also in `points`), for the cutoff filter.
    alpha: Vec<Real>,
    points: Vec<Candidate>,
}

/// One candidate of a [`Patch`].
#[derive(Debug, Clone, Copy)]
struct Candidate {
    q: Vec3,
    v: Vec3,
    alpha: Real,
}

impl MlsSurface {
    /// A patch for evaluations within `reach` of `center`.
    #[must_use]
    pub fn patch(&self, center: Vec3, reach: Real) -> Patch<'_> {
        let mut patch = Patch {
            surface: self,
            center,
            reach: reach.max(0.0),
            min_reach: reach.max(0.0),
            candidates: Candidates::default(),
            dist2: Vec::new(),
            exponents: Vec::new(),
            selected: Vec::new(),
            near: Vec::new(),
            found: Vec::new(),
        };
        patch.recenter(center);
        patch
    }
}

impl Patch<'_> {
    /// Moves the patch to a new centre (one neighbour query).
    pub fn recenter(&mut self, center: Vec3) {
        let s = self.surface;
        self.center = center;
        s.index
            .within_radius(center, s.cutoff_radius + self.reach, &mut self.found);
        // The sums run in the tree's order from this centre, so a result may differ in the
        // last bits from a fresh query's; a fixed sequence of calls is still deterministic.
        let c = &mut self.candidates;
        c.x.clear();
        c.y.clear();
        c.z.clear();
        c.alpha.clear();
        c.points.clear();
        // Loops of known length (no capacity check per push).
        let found = &self.found;
        c.points.extend(found.iter().map(|n| Candidate {
            q: s.positions[n.index],
            v: s.normals[n.index],
            alpha: s.alphas.at(n.index),
        }));
        c.x.extend(c.points.iter().map(|p| p.q.x));
        c.y.extend(c.points.iter().map(|p| p.q.y));
        c.z.extend(c.points.iter().map(|p| p.q.z));
        c.alpha.extend(c.points.iter().map(|p| p.alpha));
    }

    /// Whether `x` is within reach of the centre (evaluations there are exact).
    #[must_use]
    pub fn covers(&self, x: Vec3) -> bool {
        x.distance_squared(self.center) <= self.reach * self.reach
    }

    /// Recentres on `x` if it is out of reach.
    pub fn ensure(&mut self, x: Vec3) {
        if !self.covers(x) {
            self.recenter(x);
        }
    }

    /// Makes the patch cover the whole ball of `radius` around `center` (every evaluation
    /// there then uses the one neighbour query): nothing if it already does, else one query
    /// centred on `center` with a reach of at least `radius` (and never less than the reach
    /// the patch was made with).
    pub fn ensure_ball(&mut self, center: Vec3, radius: Real) {
        let radius = radius.max(0.0);
        if center.distance(self.center) + radius <= self.reach {
            return;
        }
        self.reach = radius.max(self.min_reach);
        self.recenter(center);
    }

    /// The cutoff filter and the weights of the neighbours of `x`, without building the
    /// neighbour list: the selected candidates' indices in `selected`, their weights in
    /// `exponents` (both in candidate order, as [`Patch::gather`] would list them).
    fn select(&mut self, x: Vec3) {
        self.ensure(x);
        let s = self.surface;
        let cut2 = s.cutoff_radius * s.cutoff_radius;
        let c2 = s.options.cutoff * s.options.cutoff;
        let c = &self.candidates;
        let n = c.points.len();
        let (xs, ys, zs) = (&c.x[..n], &c.y[..n], &c.z[..n]);
        self.dist2.resize(n, 0.0);
        let dist2 = &mut self.dist2[..n];
        for i in 0..n {
            let (dx, dy, dz) = (x.x - xs[i], x.y - ys[i], x.z - zs[i]);
            dist2[i] = dx * dx + dy * dy + dz * dz;
        }
        // The filter without a branch on the test: every candidate is written at the next
        // free place, which moves on only for those kept (a branch per candidate that goes
        // either way was about 40 % of this function's time). The same entries in the same
        // order as pushing the kept ones.
        let alphas = &c.alpha[..n];
        self.selected.resize(n, 0);
        self.exponents.resize(n, 0.0);
        let (selected, exponents) = (&mut self.selected[..n], &mut self.exponents[..n]);
        // The adaptive test hoisted out of the loop (a test per candidate kept the loop
        // branching on it).
        let kept = if s.adaptive {
            compact(dist2, alphas, selected, exponents, |r2, alpha| {
                (r2 <= cut2) & (alpha * r2 <= c2)
            })
        } else {
            compact(dist2, alphas, selected, exponents, |r2, _| r2 <= cut2)
        };
        self.selected.truncate(kept);
        self.exponents.truncate(kept);
        exp_weights(&mut self.exponents);
    }

    /// The neighbours [`Patch::select`] chose, made on the fly: exactly the entries
    /// [`Patch::gather`] would list.
    fn selected_near(&self, x: Vec3) -> impl Iterator<Item = Near> + '_ {
        let points = &self.candidates.points;
        self.selected
            .iter()
            .zip(&self.exponents)
            .map(move |(&i, &theta)| {
                let cand = &points[i as usize];
                Near {
                    r: x - cand.q,
                    theta,
                    v: cand.v,
                    alpha: cand.alpha,
                }
            })
    }

    /// The neighbour list of `x` ([`Patch::select`]'s choice, built once into `near`).
    fn gather(&mut self, x: Vec3) {
        self.select(x);
        // The list's buffer is reused: taken out while the iterator borrows the patch.
        let mut near = std::mem::take(&mut self.near);
        near.clear();
        near.extend(self.selected_near(x));
        self.near = near;
    }

    /// g(x) and the weight sum, as [`MlsSurface::implicit`].
    ///
    /// # Errors
    /// [`crate::MlsError::NoSurfaceNearby`] where n(x) is undefined.
    pub fn implicit(&mut self, x: Vec3) -> Result<FieldValue> {
        if self.surface.options.kind == SurfaceKind::Apss {
            // APSS sums the neighbours once: no list is built for it.
            self.select(x);
            return apss::value_of(self.selected_near(x)).ok_or_else(|| {
                MlsError::NoSurfaceNearby {
                    point: x,
                    weight_sum: self.exponents.iter().sum(),
                }
            });
        }
        self.gather(x);
        self.surface.value_near(&self.near, x)
    }

    /// g, ∇g, n(x) and the weight sum, as [`MlsSurface::gradient`].
    ///
    /// # Errors
    /// [`crate::MlsError::NoSurfaceNearby`] where n(x) is undefined.
    pub fn gradient(&mut self, x: Vec3) -> Result<FieldGradient> {
        if self.surface.options.kind == SurfaceKind::Apss {
            self.select(x);
            return apss::value_gradient_of(self.selected_near(x)).ok_or(
                MlsError::NoSurfaceNearby {
                    point: x,
                    weight_sum: 0.0,
                },
            );
        }
        self.gather(x);
        self.surface.gradient_near(&self.near, x)
    }

    /// g with its exact gradient and Hessian, as [`MlsSurface::sample`].
    ///
    /// # Errors
    /// [`crate::MlsError::NoSurfaceNearby`] where n(x) is undefined.
    pub fn sample(&mut self, x: Vec3) -> Result<FieldSample> {
        self.gather(x);
        self.surface.sample_near(&self.near, x)
    }
}

/// The candidates `keep` accepts (of their squared distances `dist2` and scales `alphas`),
/// their indices into `selected` and exponents −α r² into `exponents`, in candidate order;
/// how many. Branch-free: each candidate is written at the next free place, which moves
/// on only when it is kept. All four slices have one length.
#[inline]
fn compact(
    dist2: &[Real],
    alphas: &[Real],
    selected: &mut [u32],
    exponents: &mut [Real],
    keep: impl Fn(Real, Real) -> bool,
) -> usize {
    let mut kept = 0;
    for (i, (&r2, &alpha)) in dist2.iter().zip(alphas).enumerate() {
        // `kept` ≤ `i` < the length: always in bounds.
        if let (Some(index), Some(exponent)) = (selected.get_mut(kept), exponents.get_mut(kept)) {
            *index = i as u32;
            *exponent = -alpha * r2;
        }
        kept += usize::from(keep(r2, alpha));
    }
    kept
}

#[cfg(test)]
mod tests {
    use crate::synth::{self, Sampling};
    use crate::{MlsSurface, SurfaceKind, SurfaceOptions, Vec3};

    #[test]
    fn patch_agrees_with_fresh_queries() {
        let cloud = synth::sphere(5000, 1.0, Sampling::Random(3));
        let opts = SurfaceOptions::default()
            .with_h(0.12)
            .with_kind(SurfaceKind::AmentaKil);
        let s = MlsSurface::new(cloud, &opts).unwrap();
        let mut patch = s.patch(Vec3::new(0.0, 0.6, 0.8), 0.06);
        for k in 0..50 {
            let t = f64::from(k) * 0.01;
            let x = Vec3::new(0.3 * t, 0.6 - 0.2 * t, 0.8 + 0.05 * t);
            let a0 = s.implicit(x).unwrap();
            let (g1, w1) = (a0.g, a0.weight_sum);
            let b0 = patch.implicit(x).unwrap();
            let (g2, w2) = (b0.g, b0.weight_sum);
            assert!((g1 - g2).abs() <= 1e-12 * w1 && (w1 - w2).abs() <= 1e-12 * w1);
            let a = s.sample(x).unwrap();
            let b = patch.sample(x).unwrap();
            assert_eq!(a.neighbors, b.neighbors);
            assert!((a.gradient - b.gradient).length() <= 1e-10 * a.gradient.length());
            assert!(
                (a.hessian - b.hessian)
                    .abs()
                    .to_cols_array()
                    .iter()
                    .all(|d| *d <= 1e-8 * w1)
            );
        }
    }

    /// APSS through the patch (g and g + ∇g summed from the selected candidates on the fly,
    /// no neighbour list) agrees with fresh queries, to the rounding of another sum order.
    #[test]
    fn apss_patch_agrees_with_fresh_queries() {
        let cloud = synth::sphere(5000, 1.0, Sampling::Random(5));
        let opts = SurfaceOptions::default()
            .with_h(0.12)
            .with_kind(SurfaceKind::Apss);
        let s = MlsSurface::new(cloud, &opts).unwrap();
        let mut patch = s.patch(Vec3::new(0.0, 0.6, 0.8), 0.06);
        for k in 0..50 {
            let t = f64::from(k) * 0.01;
            let x = Vec3::new(0.3 * t, 0.6 - 0.2 * t, 0.8 + 0.05 * t);
            let a = s.implicit(x).unwrap();
            let b = patch.implicit(x).unwrap();
            assert!(
                (a.g - b.g).abs() <= 1e-12
                    && (a.weight_sum - b.weight_sum).abs() <= 1e-12 * a.weight_sum
            );
            let a = s.gradient(x).unwrap();
            let b = patch.gradient(x).unwrap();
            assert!((a.g - b.g).abs() <= 1e-12);
            assert!((a.gradient - b.gradient).length() <= 1e-10 * a.gradient.length());
            assert!((a.normal - b.normal).length() <= 1e-12);
            // The full jet (through the neighbour list) agrees with the on-the-fly sums.
            let c = patch.sample(x).unwrap();
            assert!((c.g - b.g).abs() <= 1e-12 && (c.gradient - b.gradient).length() <= 1e-10);
        }
    }
}
