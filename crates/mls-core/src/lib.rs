//! # mls-core: point set surfaces with exact curvature
//!
//! A raw point cloud (a scan: noisy, irregular, with holes) defines a smooth surface
//! without any mesh: a *moving-least-squares* (MLS) surface. This crate builds that surface
//! and evaluates it exactly:
//!
//! 1. **Points** ([`PointCloud`]) are read from PLY, XYZ/CSV, PCD, OBJ, or a Stanford
//!    `.conf` alignment that merges several scans ([`read_cloud`]), and validated (no NaN,
//!    no degenerate cloud).
//! 2. A **k-d index** ([`SpatialIndex`]) answers radius and k-nearest queries and gives the
//!    point spacing.
//! 3. **Normals**, when the scan has none, come from Gaussian-weighted PCA and are oriented
//!    outward along a minimum spanning tree ([`compute_normals`]).
//! 4. The **implicit function** g(x), zero on the surface and growing outward, is evaluated
//!    by [`MlsSurface`] with its exact gradient and Hessian ([`FieldSample`]), for one of two
//!    surfaces ([`SurfaceKind`]): **APSS** (the default; Guennebaud & Gross 2007), where g(x)
//!    is the algebraic sphere fitted to the neighbours' positions and normals at x,
//!    evaluated at x — exact on spheres and planes, so a curved part keeps its size; or
//!    **Amenta–Kil** (the seed paper's), g(x) = n(x)ᵀ ∂e/∂y from the normal field n(x) and
//!    the energy e(y, a), a plane fit that rounds every bend by about h²κ/2.
//! 5. The **Gaussian scale** h is read from the data by default ([`Scale::FromNoise`]: the
//!    noise measured as the leave-one-out error, [`MlsSurface::leave_one_out`]), or per
//!    point ([`Scale::FromData`]; [`Scale::Local`], by local cross-validation: small on a
//!    clean scan's detail, wide where it is noisy), or given.
//! 6. The **projection** ψ ([`MlsSurface::project`]) moves a point onto the surface.
//! 7. **Curvature**, from the closed formulas on g: of the section by any plane, in any
//!    tangent direction, and principal ([`Curvature`]). Convex is negative. On irregular
//!    samples the closed formula is noisy; [`MlsSurface::curvature_at`] offers robust
//!    estimators ([`CurvatureEstimator`]: a smoothed closed form, and the default, a fitted
//!    height field) returning a [`LocalCurvature`] (see `docs/curvature.md`).
//! 8. **Where the data stops**: the surface extends past the last points; whether a surface
//!    point is within the data (surrounded by points, one of them near) is
//!    [`MlsSurface::is_within_data`] ([`DataEdge`], [`DataCoverage`]).
//!
//! ## Brief overview
//! - [`MlsSurface`]: the surface; built by [`MlsSurface::new`] from a cloud and
//!   [`SurfaceOptions`].
//! - [`FieldSample`]: g, ∇g, H at a point, with the curvature methods.
//! - [`Projection`]: the result of ψ.
//! - [`MlsError`]: every failure, typed, with a message that says how to fix it.
//!
//! ## Example
//! ```
//! use mls_core::{MlsSurface, PointCloud, SurfaceOptions, Vec3};
//!
//! // A unit sphere of 5000 evenly spread points (a Fibonacci lattice), with exact normals.
//! let n = 5000;
//! let golden_angle = std::f64::consts::PI * (3.0 - 5.0_f64.sqrt());
//! let points: Vec<Vec3> = (0..n)
//!     .map(|i| {
//!         let z = 1.0 - (2.0 * f64::from(i) + 1.0) / f64::from(n);
//!         let (sin, cos) = (golden_angle * f64::from(i)).sin_cos();
//!         Vec3::new(cos, sin, 0.0) * (1.0 - z * z).sqrt() + Vec3::Z * z
//!     })
//!     .collect();
//! let cloud = PointCloud::with_normals(points.clone(), points)?;
//! let surface = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.15))?;
//!
//! let p = surface.project(Vec3::new(0.3, 0.2, 1.1))?;
//! // The default surface (APSS) of a sampled sphere is the sphere itself.
//! assert!((p.point.length() - 1.0).abs() < 1e-9);
//!
//! let s = surface.sample(p.point)?;
//! let curvature = s.curvature().expect("the gradient does not vanish on the surface");
//! assert!((curvature.mean + 1.0).abs() < 0.05); // convex: −1/r
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Synthetic test shapes (spheres, tori, the seed paper's revolved shapes, noise) are in
//! `mls_core::synth`, behind the `synth` feature.
#![deny(missing_docs)]
#![forbid(unsafe_code)]
#![warn(clippy::print_stdout, clippy::print_stderr, clippy::expect_used)]

mod atomic;
#[cfg(test)]
mod bad_input_tests;
mod cloud;
mod error;
mod field;
mod limits;
mod math;
mod normals;
mod options;
mod outliers;
mod shape;
mod spatial;
#[cfg(any(test, feature = "synth"))]
pub mod synth;

pub use glam;

pub use crate::atomic::{
    AtomicFile, OutputMode, STDOUT_PATH, check_output, write_atomically, write_file_atomically,
};
pub use crate::cloud::{
    Aabb, Band, BandRead, InputFormat, MAX_LINE_BYTES, PlyEncoding, PointCloud, filter_whole,
    read_cloud, read_cloud_from, read_cloud_from_with, read_cloud_in_band, read_cloud_with,
    read_conf_in_memory, write_ply, write_ply_file,
};
pub use crate::error::{LimitKind, Location, MlsError, Result};
pub use crate::field::{
    Curvature, CurvatureField, DataCoverage, DataEdge, FieldGradient, FieldSample, FieldValue,
    LeaveOneOut, LocalCurvature, MIN_POINTS, MlsSurface, NormalFieldValue, Patch, Projection,
    ScaleOffset,
};
pub use crate::limits::Limits;
pub use crate::math::{
    Mat3, Real, Vec3, any_perpendicular, bilinear, exp_weight, exp_weights, outer, symmetric_eigen,
};
pub use crate::normals::{
    DEFAULT_SMOOTHING_PASSES, DisjointSets, INCONSISTENT_FRACTION as INCONSISTENT_NORMALS_FRACTION,
    NOISY_VARIATION, NormalEstimate, NormalsReport, Orientation, compute_normals,
    compute_normals_with, estimate_unoriented, orient_normals,
};
pub use crate::options::{CurvatureEstimator, Scale, SurfaceKind, SurfaceOptions};
pub use crate::outliers::{OutlierFilter, OutlierReport, remove_outliers};
pub use crate::shape::{CloudShape, SCATTERED_VARIATION};
pub use crate::spatial::{
    Neighbor, SpatialIndex, density_spacing, grid_cell, point_spacing, thin_on_grid,
};
