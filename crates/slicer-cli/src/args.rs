//! Raw command-line arguments, close to the flags. Validation into real types happens in
//! [`crate::job`].

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// Slice raw point clouds into manufacturing layers through an MLS surface.
#[derive(Debug, Parser)]
#[command(name = "mlsslice", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Point count, bounding box, spacing and a suggested h.
    Info(InfoArgs),
    /// Evaluate the MLS field at query points (projection, g, gradient, curvature).
    Probe(ProbeArgs),
    /// Compute (or normalise) oriented normals and write a PLY file with them.
    Normals(NormalsArgs),
}

/// Where the points come from.
#[derive(Debug, Args, Clone)]
pub struct InputArgs {
    /// The point cloud: a .ply, .xyz/.txt/.csv, .pcd or .obj file, or `synth:SHAPE` for a
    /// generated shape (sphere, torus, can, wine-glass, reducer), optionally
    /// `synth:SHAPE:N` for N points.
    pub input: String,
}

/// Options of the MLS surface.
#[derive(Debug, Args, Clone)]
pub struct SurfaceArgs {
    /// The Gaussian scale h in input units, or `auto` (h-factor × point spacing).
    #[arg(long, default_value = "auto", value_name = "H|auto")]
    pub h: String,
    /// Multiple of the point spacing for `--h auto`.
    #[arg(long, default_value_t = mls_core::SurfaceOptions::DEFAULT_AUTO_FACTOR)]
    pub h_factor: f64,
    /// Gaussian cutoff radius in units of h (the weight there is e^-c²).
    #[arg(long, default_value_t = mls_core::SurfaceOptions::DEFAULT_CUTOFF)]
    pub cutoff: f64,
    /// Recompute normals even when the input has them.
    #[arg(long)]
    pub recompute_normals: bool,
    /// Neighbours per point for normal estimation and orientation.
    #[arg(long, default_value_t = mls_core::SurfaceOptions::DEFAULT_NORMAL_NEIGHBORS)]
    pub normal_neighbors: usize,
}

/// `mlsslice info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    #[command(flatten)]
    /// Input.
    pub input: InputArgs,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Multiple of the point spacing for the suggested h.
    #[arg(long, default_value_t = mls_core::SurfaceOptions::DEFAULT_AUTO_FACTOR)]
    pub h_factor: f64,
}

/// `mlsslice probe`.
#[derive(Debug, Args)]
pub struct ProbeArgs {
    #[command(flatten)]
    /// Input.
    pub input: InputArgs,
    /// A query point `x,y,z` (repeatable).
    #[arg(long = "at", value_name = "X,Y,Z", required = true)]
    pub at: Vec<String>,
    /// Build axis `x,y,z` (normal of the section planes).
    #[arg(long, default_value = "0,0,1", value_name = "X,Y,Z")]
    pub axis: String,
    /// Print one JSON object per query (one per line).
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    /// Surface options.
    pub surface: SurfaceArgs,
}

/// `mlsslice normals`.
#[derive(Debug, Args)]
pub struct NormalsArgs {
    #[command(flatten)]
    /// Input.
    pub input: InputArgs,
    /// Output PLY file (written atomically).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Write ASCII PLY instead of binary little endian.
    #[arg(long)]
    pub ascii: bool,
    #[command(flatten)]
    /// Surface options.
    pub surface: SurfaceArgs,
}
