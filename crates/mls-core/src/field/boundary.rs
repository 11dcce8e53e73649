//! Where the data stops: the edge of a scan (its holes, a cut, the end of a one-sided
//! scan), found from the points, for a point on the MLS surface.
//!
//! The MLS surface does not end where the points do: it continues smoothly for about h
//! past the last sample, until the weight sum fades. A slice that follows it there invents
//! geometry. [`MlsSurface::data_coverage`] measures, at a surface point x with unit normal
//! n, how the input points around it are spread over its tangent plane: the points within
//! [`DataEdge::radius`] local spacings whose normals face the same way (v·n > 0, so the
//! other side of a thin wall does not count) are projected onto the tangent plane, and
//!
//! - the **angular gap** is the widest angle around x with no projected point (the
//!   boundary criterion of PCL's `BoundaryEstimation`): small inside the data, π on a
//!   straight edge, up to 2π beyond it;
//! - the **centroid offset** is the distance of their Gaussian-weighted centroid from x,
//!   in units of the radius: about 0 inside, 1/√π ≈ 0.56 on a straight edge;
//! - the **nearest** distance to an input point,
//!
//! all against the local spacing at the nearest input point ([`DataCoverage::spacing`]).
//!
//! [`DataEdge`] turns them into a yes/no answer ([`MlsSurface::is_within_data`]): by
//! default the angular gap (the scan's edges) and the nearest distance (holes smaller than
//! the disc, whose rim surrounds their middle).

use std::cell::RefCell;
use std::f64::consts::{PI, TAU};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

use super::MlsSurface;
use crate::error::{MlsError, Result};
use crate::math::{Real, Vec3, any_perpendicular};
use crate::spatial::Neighbor;

/// How the points around one surface point cover its tangent disc
/// ([`MlsSurface::data_coverage`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DataCoverage {
    /// The widest angle (radians, in [0, 2π]) around the point's tangent plane with no
    /// projected input point: 2π when there is none.
    pub angular_gap: Real,
    /// The Gaussian-weighted centroid of the projected points, its distance from the point
    /// in units of the radius searched (weights exp(−d²/radius²)); 1 when there is none.
    pub centroid_offset: Real,
    /// The distance to the nearest input point (any normal), in input units.
    pub nearest: Real,
    /// How many points were projected.
    pub neighbors: usize,
    /// The local point spacing the distances are compared with: the cloud's
    /// [`MlsSurface::spacing`], or where the data is clearly sparser (by a quarter)
    /// √(π r₁₆²/32) at the nearest input point (r₁₆ the distance to its 16th neighbour:
    /// the density spacing with the area halved, as on a straight edge half the neighbours
    /// are missing); so that the sparser parts of a scan (one scan where elsewhere several
    /// overlap) are judged by their own spacing.
    pub spacing: Real,
}

/// Where the data ends: the options of [`MlsSurface::is_within_data`]. A point is within
/// the data when every test that is set passes. Plain data.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct DataEdge {
    /// Radius of the tangent disc searched, in local point spacings
    /// ([`DataCoverage::spacing`]). Default: [`DataEdge::DEFAULT_RADIUS`].
    pub radius: Real,
    /// Largest empty angle around a point within the data, radians (PCL's boundary
    /// criterion): finds the edges of the scan. Default: [`DataEdge::DEFAULT_MAX_GAP`].
    pub max_gap: Option<Real>,
    /// Largest offset of the neighbours' weighted centroid from a point within the data,
    /// in units of the radius. Default: `None` (measured, and it lost to the angular gap:
    /// `docs/accuracy.md`).
    pub max_offset: Option<Real>,
    /// Largest distance from a point within the data to the nearest input point, in
    /// spacings: finds holes smaller than the disc, whose rim surrounds their middle.
    /// Default: [`DataEdge::DEFAULT_MAX_DISTANCE`].
    pub max_distance: Option<Real>,
}

impl DataEdge {
    /// Default radius: 4 spacings (about 50 points on the disc). At 3 spacings the widest
    /// empty angle inside a noisy random sample reaches 0.94π in 20 000 places; at 4 it
    /// stays below 0.57π.
    pub const DEFAULT_RADIUS: Real = 4.0;
    /// Default angular-gap limit: 0.9π (a straight edge is π; the limit is reached about
    /// 4 cos(0.45π) ≈ 0.6 spacings inside the edge).
    pub const DEFAULT_MAX_GAP: Real = 0.9 * PI;
    /// Default distance limit: 1 spacing.
    pub const DEFAULT_MAX_DISTANCE: Real = 1.0;

    /// The defaults.
    pub const DEFAULT: Self = Self {
        radius: Self::DEFAULT_RADIUS,
        max_gap: Some(Self::DEFAULT_MAX_GAP),
        max_offset: None,
        max_distance: Some(Self::DEFAULT_MAX_DISTANCE),
    };

    /// With these limits (`None`: that test is off).
    #[must_use]
    pub const fn with_limits(
        mut self,
        max_gap: Option<Real>,
        max_offset: Option<Real>,
        max_distance: Option<Real>,
    ) -> Self {
        self.max_gap = max_gap;
        self.max_offset = max_offset;
        self.max_distance = max_distance;
        self
    }

    /// Checks the values.
    ///
    /// # Errors
    /// [`MlsError::InvalidParameter`] for a radius outside (0, 20] spacings, a gap outside
    /// (0, 2π), an offset outside (0, 1) or a distance that is not positive.
    pub fn validate(&self) -> Result<()> {
        if !(self.radius.is_finite() && self.radius > 0.0 && self.radius <= 20.0) {
            return Err(MlsError::invalid(
                "radius",
                self.radius,
                "the tangent disc's radius is in point spacings, in (0, 20]; 3 is usual",
            ));
        }
        if let Some(gap) = self.max_gap
            && !(gap > 0.0 && gap < TAU)
        {
            return Err(MlsError::invalid(
                "max_gap",
                gap,
                "an angle in radians in (0, 2π); π is a straight edge",
            ));
        }
        if let Some(offset) = self.max_offset
            && !(offset > 0.0 && offset < 1.0)
        {
            return Err(MlsError::invalid(
                "max_offset",
                offset,
                "a fraction of the radius in (0, 1); 0.56 is a straight edge",
            ));
        }
        if let Some(distance) = self.max_distance
            && !(distance.is_finite() && distance > 0.0)
        {
            return Err(MlsError::invalid(
                "max_distance",
                distance,
                "a positive number of point spacings",
            ));
        }
        Ok(())
    }

    /// Whether `c` is within the data by every test that is set: [`DataEdge::surrounds`]
    /// and [`DataEdge::is_near`].
    #[must_use]
    pub fn accepts(&self, c: &DataCoverage) -> bool {
        self.surrounds(c) && self.is_near(c)
    }

    /// The edge tests: the points surround the place (angular gap, centroid offset). False
    /// past the edge of a scan.
    #[must_use]
    pub fn surrounds(&self, c: &DataCoverage) -> bool {
        self.max_gap.is_none_or(|g| c.angular_gap <= g)
            && self.max_offset.is_none_or(|o| c.centroid_offset <= o)
    }

    /// The distance test: an input point within [`DataEdge::max_distance`] local spacings
    /// ([`DataCoverage::spacing`]). False inside a hole (and in the largest gaps of an
    /// irregular sampling).
    #[must_use]
    pub fn is_near(&self, c: &DataCoverage) -> bool {
        self.max_distance.is_none_or(|d| c.nearest <= d * c.spacing)
    }
}

impl Default for DataEdge {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl MlsSurface {
    /// How the input points cover the tangent disc of [`DataEdge::radius`] local spacings
    /// ([`DataCoverage::spacing`]) at the surface point `x` with unit normal `normal`; see
    /// the module docs. Only points whose normals face the same side (v·n > 0) are
    /// projected.
    #[must_use]
    pub fn data_coverage(&self, x: Vec3, normal: Vec3, edge: &DataEdge) -> DataCoverage {
        let nearest = self.index.nearest(x);
        let local = self.local_spacing(nearest.index);
        // It replaces the cloud's spacing only where it is clearly sparser (a single
        // point's r₁₆ fluctuates by ±10% on an even sampling).
        let spacing = if local.is_finite() && local > SPARSER * self.spacing {
            local
        } else {
            self.spacing
        };
        let radius = edge.radius * spacing;
        SCRATCH.with_borrow_mut(|(found, angles)| {
            self.coverage_in(x, normal, radius, spacing, nearest.dist2, found, angles)
        })
    }

    /// [`MlsSurface::data_coverage`] past the spacing: the points within `radius` of `x`,
    /// into the buffers `found` and `angles` (reused across calls).
    #[expect(
        clippy::too_many_arguments,
        reason = "one query's figures, and its buffers"
    )]
    fn coverage_in(
        &self,
        x: Vec3,
        normal: Vec3,
        radius: Real,
        spacing: Real,
        nearest_dist2: Real,
        found: &mut Vec<Neighbor>,
        angles: &mut Vec<Real>,
    ) -> DataCoverage {
        let e1 = any_perpendicular(normal);
        let e2 = normal.cross(e1);
        let inv_r2 = 1.0 / (radius * radius);
        angles.clear();
        let (mut sum_w, mut cu, mut cv) = (0.0, 0.0, 0.0);
        self.index.within_radius(x, radius, found);
        for nb in found.iter() {
            if !(self.normals[nb.index].dot(normal) > 0.0) {
                continue;
            }
            let d = self.positions[nb.index] - x;
            let (u, v) = (d.dot(e1), d.dot(e2));
            let w = (-(u * u + v * v) * inv_r2).exp();
            sum_w += w;
            cu += w * u;
            cv += w * v;
            if u != 0.0 || v != 0.0 {
                angles.push(v.atan2(u));
            }
        }
        DataCoverage {
            angular_gap: widest_gap(angles),
            centroid_offset: if sum_w > 0.0 {
                (cu.hypot(cv) / sum_w) / radius
            } else {
                1.0
            },
            nearest: nearest_dist2.sqrt(),
            neighbors: angles.len(),
            spacing,
        }
    }

    /// Whether the surface point `x` with unit normal `normal` lies within the data by
    /// `edge` (see the module docs): false past a scan's edge or inside a hole, where the
    /// MLS surface only extrapolates.
    #[must_use]
    pub fn is_within_data(&self, x: Vec3, normal: Vec3, edge: &DataEdge) -> bool {
        edge.accepts(&self.data_coverage(x, normal, edge))
    }
}

impl MlsSurface {
    /// The density spacing at the input point `i`, halved in area (on a straight edge half
    /// of its neighbours are missing, which would double the area each seems to own): from
    /// its [`LOCAL_NEIGHBORS`] nearest, found once per point ([`LocalSpacings`]); 0 for an
    /// index out of range.
    fn local_spacing(&self, i: usize) -> Real {
        let compute = || {
            self.positions.get(i).map_or(0.0, |q| {
                SCRATCH.with_borrow_mut(|(found, _)| {
                    self.index.k_nearest(*q, LOCAL_NEIGHBORS + 1, found);
                    let r2 = found.last().map_or(0.0, |n| n.dist2);
                    let k = found.len().saturating_sub(1).max(1) as Real;
                    (0.5 * PI * r2 / k).sqrt()
                })
            })
        };
        match self.local_spacings.slot(self.positions.len(), i) {
            Some(slot) => {
                let bits = slot.load(Ordering::Relaxed);
                if bits != LocalSpacings::UNSET {
                    return Real::from_bits(bits);
                }
                let local = compute();
                slot.store(local.to_bits(), Ordering::Relaxed);
                local
            }
            None => compute(),
        }
    }
}

/// The local spacing of [`MlsSurface::data_coverage`] per input point, each found the first
/// time the point is the nearest to a place asked about (a contour's stations, and the
/// stations of every trial layer traced near them, ask about the same few points again
/// and again; each asking was a sorted 17-nearest query). A pure function of the point, so the value stored is the
/// one a query would give, whichever thread stored it. Clouds of more than
/// [`LocalSpacings::MOST_POINTS`] points keep none (8 bytes a point) and query each time.
#[derive(Debug, Default)]
pub(super) struct LocalSpacings(OnceLock<Vec<AtomicU64>>);

impl LocalSpacings {
    /// Most points whose spacings are kept (32 MB).
    const MOST_POINTS: usize = 1 << 22;
    /// A slot not yet filled: a NaN no arithmetic produces (a square root's NaN has the
    /// quiet bit and no payload).
    const UNSET: u64 = u64::MAX;

    /// The slot of point `i` of a cloud of `len` points (made on first use); `None` past
    /// the size limit.
    fn slot(&self, len: usize, i: usize) -> Option<&AtomicU64> {
        if len > Self::MOST_POINTS {
            return None;
        }
        self.0
            .get_or_init(|| (0..len).map(|_| AtomicU64::new(Self::UNSET)).collect())
            .get(i)
    }
}

thread_local! {
    /// The neighbour and angle buffers of [`MlsSurface::data_coverage`], reused.
    static SCRATCH: RefCell<(Vec<Neighbor>, Vec<Real>)> = const { RefCell::new((Vec::new(), Vec::new())) };
}

/// Neighbours whose farthest sets the local spacing.
const LOCAL_NEIGHBORS: usize = 16;

/// The local spacing counts where it exceeds the cloud's by this factor.
const SPARSER: Real = 1.25;

/// The widest empty angle between consecutive angles (in (−π, π]), wrapping around; 2π
/// for none. Sorts `angles`.
fn widest_gap(angles: &mut [Real]) -> Real {
    if angles.is_empty() {
        return TAU;
    }
    angles.sort_unstable_by(Real::total_cmp);
    let wrap = angles[0] + TAU - angles[angles.len() - 1];
    angles.windows(2).map(|w| w[1] - w[0]).fold(wrap, Real::max)
}
