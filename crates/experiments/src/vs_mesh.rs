//! Contour points against a reference mesh, for mlsslice and for the mesh route
//! (`scripts/poisson-route.py`: Open3D normals, orientation, screened Poisson, the mesh cut
//! at mlsslice's layer heights).

use std::path::Path;

use anyhow::Context as _;
use mls_core::{Real, SpatialIndex, Vec3};
use mls_slicer::SliceResult;

use crate::mesh::Mesh;
use crate::quantile::quantile;

/// Distances of a set of contour points to a reference mesh, and how many lie off the
/// data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshDistances {
    /// Points measured.
    pub points: usize,
    /// Median distance to the mesh.
    pub median: Real,
    /// 95th percentile (nearest rank).
    pub p95: Real,
    /// Largest distance.
    pub max: Real,
    /// The point at the largest distance (the origin if there are none).
    pub max_at: Vec3,
    /// Points farther from every input point than the local spacing there (the density
    /// spacing `sqrt(π r₁₆² / 16)` at the nearest input point).
    pub off_data: usize,
}

/// Every contour point of a slice result.
#[must_use]
pub fn contour_points(result: &SliceResult) -> Vec<Vec3> {
    result
        .layers
        .iter()
        .flat_map(|l| l.contours.iter().flat_map(|c| c.points.iter().copied()))
        .collect()
}

/// The input the contour points came from: its positions and their k-d tree.
pub struct DataCloud {
    positions: Vec<Vec3>,
    index: SpatialIndex,
}

impl DataCloud {
    /// Indexes `positions`.
    ///
    /// # Errors
    /// An empty or non-finite cloud.
    pub fn new(positions: Vec<Vec3>) -> anyhow::Result<Self> {
        let index = SpatialIndex::new(&positions)?;
        Ok(Self { positions, index })
    }

    /// The point spacing from local density ([`mls_core::density_spacing`], as the
    /// surface measures it).
    #[must_use]
    pub fn spacing(&self) -> Real {
        mls_core::density_spacing(&self.index, &self.positions, 16, 4096)
    }

    /// Whether `p` lies farther than the local spacing from every input point.
    #[must_use]
    pub fn is_off(&self, p: Vec3) -> bool {
        let nearest = self.index.nearest(p);
        let Some(q) = self.positions.get(nearest.index) else {
            return true;
        };
        let mut found = Vec::new();
        self.index.k_nearest(*q, 17, &mut found);
        let r2 = found.last().map_or(0.0, |n| n.dist2);
        let local = (std::f64::consts::PI * r2 / 16.0).sqrt();
        nearest.dist2 > local * local
    }
}

/// The distances of `points` to `mesh` ([`MeshDistances`]), `data` the input they came from.
#[must_use]
pub fn mesh_distances(points: &[Vec3], mesh: &Mesh, data: &DataCloud) -> MeshDistances {
    use rayon::prelude::*;
    let mut d: Vec<Real> = points.par_iter().map(|p| mesh.distance(*p)).collect();
    let max_at = d
        .iter()
        .zip(points)
        .max_by(|a, b| a.0.total_cmp(b.0))
        .map_or(Vec3::ZERO, |(_, p)| *p);
    d.sort_by(Real::total_cmp);
    let off_data = points.par_iter().filter(|p| data.is_off(**p)).count();
    MeshDistances {
        points: points.len(),
        median: quantile(&d, 0.5),
        p95: quantile(&d, 0.95),
        max: d.last().copied().unwrap_or(Real::NAN),
        max_at,
        off_data,
    }
}

/// What `scripts/poisson-route.py` wrote: the Poisson mesh's section points at the heights
/// of one mlsslice run.
#[derive(Debug, Clone)]
pub struct PoissonRoute {
    /// The slice heights the mesh was cut at.
    pub heights: Vec<Real>,
    /// Every vertex of the cut.
    pub points: Vec<Vec3>,
    /// Triangles of the Poisson mesh.
    pub triangles: usize,
    /// Input points the route read.
    pub input_points: usize,
    /// The route's seconds (read, normals, orientation, Poisson, cut).
    pub seconds: Real,
    /// Open3D's version.
    pub open3d: String,
}

/// Reads a `scripts/poisson-route.py` output.
///
/// # Errors
/// An unreadable file or one without the expected fields.
pub fn read_poisson_route(path: &Path) -> anyhow::Result<PoissonRoute> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
    let num = |key: &str| {
        v.get(key)
            .and_then(serde_json::Value::as_f64)
            .with_context(|| format!("{}: no number `{key}`", path.display()))
    };
    let heights = v
        .get("heights")
        .and_then(serde_json::Value::as_array)
        .with_context(|| format!("{}: no `heights`", path.display()))?
        .iter()
        .map(|h| h.as_f64().context("a height is not a number"))
        .collect::<anyhow::Result<Vec<Real>>>()?;
    let points = v
        .get("points")
        .and_then(serde_json::Value::as_array)
        .with_context(|| format!("{}: no `points`", path.display()))?
        .iter()
        .map(|p| {
            let c = p.as_array().context("a point is not an array")?;
            let at = |i: usize| {
                c.get(i)
                    .and_then(serde_json::Value::as_f64)
                    .context("a point coordinate is not a number")
            };
            Ok(Vec3::new(at(0)?, at(1)?, at(2)?))
        })
        .collect::<anyhow::Result<Vec<Vec3>>>()?;
    // Counts written by the script: whole, non-negative and far below 2⁵³.
    let count = |key: &str| num(key).map(|x| x as usize);
    Ok(PoissonRoute {
        heights,
        points,
        triangles: count("triangles")?,
        input_points: count("input_points")?,
        seconds: num("seconds")?,
        open3d: v
            .get("open3d")
            .and_then(serde_json::Value::as_str)
            .unwrap_or("?")
            .to_string(),
    })
}
