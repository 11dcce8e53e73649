//! The experiments behind `docs/`: measurements of mlsslice against exact geometry, and
//! the programs that write the reports.
//!
//! An experiment slices a shape whose surface is known exactly (a surface of revolution
//! from [`mls_core::synth`], or the Stanford bunny against its reconstruction mesh) and
//! measures the result against that truth, not against the slicer's own estimates. This
//! library holds the measurements; the binaries of this crate (`src/bin/`, one per
//! report: `reproduce`, `accuracy`, `scans`, `curvature_table`, `curvature_effect`,
//! `verification`, `upsample`) and the accuracy tests (`tests/accuracy/`) share it. Run a
//! report with `cargo run --release -p mlsslice-experiments --bin NAME`.
//!
//! # Brief overview
//!
//! - [`Nominal`]: a surface of revolution around z (the sphere is one too) with its exact
//!   distance, sections and the cusp of a vertical layer wall against it ([`Deviation`]).
//! - [`optimum_layers`]: the fewest layers any stack can have when every layer must be
//!   no thicker than the admissible thickness of the exact geometry inside it.
//! - [`chord_error_independent`]: the chord error of a contour, measured by projecting
//!   points of each segment onto the MLS section (not the marcher's estimate).
//! - [`Mesh`]: an ASCII PLY triangle mesh with exact point-to-triangle distance over a
//!   grid, the reference for the real scans ([`bunny_path`]).
//!
//! # Example
//!
//! The layer stack of a noise-free sphere against the fewest layers its exact geometry
//! allows:
//!
//! ```
//! use mls_core::synth::{Sampling, sphere};
//! use mls_core::{MlsSurface, SurfaceOptions, Vec3};
//! use mlsslice_experiments::{Nominal, optimum_layers, sphere_shape};
//! use mls_slicer::{Silent, SliceSettings, slice};
//!
//! let nominal = Nominal::new(sphere_shape(1.0)?);
//! let surface = MlsSurface::new(
//!     sphere(4000, 1.0, Sampling::QuasiUniform),
//!     &SurfaceOptions::default(),
//! )?;
//! let cusp = 0.04;
//! // The command line's defaults for a part 2 high, but for the cusp.
//! let opts = SliceSettings::default().with_cusp(cusp).resolve_for(2.0, surface.spacing())?;
//! let (result, _) = slice(&surface, &opts, &Silent)?;
//! let optimum = optimum_layers(&nominal, &opts.plan, 10_000)?;
//! // Within 10 % of the fewest layers under the exact geometry (computed with a fixed-cut
//! // model of the cusp, not the surface measurement the planner meets: a reference, not a
//! // strict lower bound; here 15 layers against 16).
//! let ratio = result.layers.len() as f64 / optimum as f64;
//! assert!((0.9..=1.1).contains(&ratio), "{} layers, optimum {optimum}", result.layers.len());
//! // Every contour point lies near the exact sphere.
//! let (_, worst, _) = nominal.stack_at_contours(&result);
//! assert!(worst < 0.01, "{worst}");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Items that build shapes or clouds use [`mls_core::synth`]: [`sphere_shape`],
//! [`Nominal`] (its field and constructor take a `RevolvedShape`) and [`optimum_layers`].
#![deny(missing_docs)]
#![warn(clippy::print_stdout, clippy::print_stderr, clippy::expect_used)]

/// The chord error of a contour, measured independently.
mod chord;
/// The real data under `../shared/data`, and helpers to read it.
mod data;
/// The seed's Fig. 11 grid of noisy cans.
mod fig11;
/// `mlsslice slice` through the libraries.
mod like_cli;
/// Triangle meshes as exact references.
mod mesh;
/// Exact nominal surfaces of revolution.
mod nominal;
/// The fewest layers under the planner's cusp model.
mod optimum;
/// The process stage against exact geometry: volumes, shapes, deposited filament.
mod process;
/// Order statistics.
mod quantile;
/// Distances of points from the MLS projection's fixed points.
mod residual;
/// One horizontal section of an MLS surface.
mod section;
/// Exact test shapes: torus, bottle, thin-walled cup, two overlapping tori.
mod shapes;
/// Contour points against a reference mesh, ours and the mesh route's.
mod vs_mesh;

pub use crate::chord::chord_error_independent;
pub use crate::data::{
    BUNNY_DATA, BUNNY_HOLE_BANDS, bunny_conf_path, bunny_path, write_conjugated_conf,
};
pub use crate::fig11::{Fig11Case, fig11_cases, fig11_worst};
pub use crate::like_cli::{CliRun, slice_as_cli};
pub use crate::mesh::{
    Mesh, closest_point_on_triangle, point_triangle_distance, read_ascii_triangles,
};
pub use crate::nominal::{Deviation, Nominal, sphere_shape};
pub use crate::optimum::{
    DENSE_PER_WALL, dense_deviation, exact_envelope_greedy_layers, exact_greedy_layers,
    mls_envelope_greedy_layers, mls_greedy_layers, optimum_for_samples, optimum_layers,
    result_wrong_side,
};
pub use crate::process::{
    HatchLayer, ProcessShape, deposited_at, deposited_volume, distance_to_ring, hatch_layer,
    hollow_cup, outer_wall_offset_error, process_shapes, revolved_volume, slice_shape, torus_shape,
};
pub use crate::quantile::quantile;
pub use crate::residual::mls_residual;
pub use crate::section::{cloud_seeds, slice_z, slice_z_with};
pub use crate::shapes::{CUP_WALL, bottle, cup, two_tori};
pub use crate::vs_mesh::{
    DataCloud, MeshDistances, PoissonRoute, contour_points, mesh_distances, read_poisson_route,
};
