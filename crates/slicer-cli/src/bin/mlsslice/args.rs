//! Raw command-line arguments, close to the flags. Validation into real types happens in
//! [`crate::job`]; defaults that depend on the part are the library's
//! ([`slicer_cli::SliceSettings`]).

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
    /// Slice a point cloud into layers and write them (JSON, CLI, SVG, G-code).
    Slice(Box<SliceArgs>),
    /// Write a synthetic test shape as a point cloud with exact normals.
    Synth(SynthArgs),
    /// Open the desktop viewer, `mlsslice-view` (installed separately:
    /// `cargo install --path crates/viewer`), passing it the arguments.
    View(ViewArgs),
}

/// `mlsslice view`: everything after it, `--help` included, goes to `mlsslice-view`.
#[derive(Debug, Args)]
#[command(disable_help_flag = true)]
pub struct ViewArgs {
    /// The viewer's arguments (see `mlsslice-view --help`).
    #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
    pub args: Vec<std::ffi::OsString>,
}

/// Where the points come from.
#[derive(Debug, Args, Clone)]
pub struct InputArgs {
    /// The point cloud: a .ply, .xyz/.txt/.csv, .pcd or .obj file, a Stanford .conf
    /// alignment (its scans merged into one frame), or `synth:SHAPE` for a generated shape
    /// (sphere, torus, can, wine-glass, reducer), optionally `synth:SHAPE:N` for N points.
    pub input: String,
    /// Drop statistical outliers first: points whose mean distance to their
    /// --outlier-neighbors nearest neighbours is more than N_SIGMA standard deviations above
    /// the cloud's mean (`--outliers` alone: 3). Put it after INPUT.
    #[arg(
        long,
        value_name = "N_SIGMA",
        num_args = 0..=1,
        default_missing_value = "3",
        allow_negative_numbers = true
    )]
    pub outliers: Option<f64>,
    /// Neighbours per point for --outliers.
    #[arg(long, default_value_t = mls_core::OutlierFilter::DEFAULT_NEIGHBORS)]
    pub outlier_neighbors: usize,
}

/// Options of the MLS surface.
#[derive(Debug, Args, Clone)]
pub struct SurfaceArgs {
    /// The Gaussian scale h in input units, or `auto` (h-factor × point spacing).
    #[arg(
        long,
        allow_negative_numbers = true,
        default_value = "auto",
        value_name = "H|auto"
    )]
    pub h: String,
    /// Multiple of the point spacing for `--h auto`.
    #[arg(long, allow_negative_numbers = true, default_value_t = mls_core::SurfaceOptions::DEFAULT_AUTO_FACTOR)]
    pub h_factor: f64,
    /// Gaussian cutoff radius in units of h (the weight there is e^-c²).
    #[arg(long, allow_negative_numbers = true, default_value_t = mls_core::SurfaceOptions::DEFAULT_CUTOFF)]
    pub cutoff: f64,
    /// Recompute normals even when the input has them.
    #[arg(long)]
    pub recompute_normals: bool,
    /// Neighbours per point for normal estimation and orientation.
    #[arg(long, allow_negative_numbers = true, default_value_t = mls_core::SurfaceOptions::DEFAULT_NORMAL_NEIGHBORS)]
    pub normal_neighbors: usize,
    /// Smoothing passes over computed normals: `auto` (2 when the scan looks noisy, else 0),
    /// or a number (2 for noisy scans, 0 for clean scans with sheets thinner than h).
    #[arg(long, default_value = "auto", value_name = "N|auto")]
    pub normal_smoothing: String,
    /// Curvature estimator for layer thickness and contour steps: `auto` (a quadric height
    /// field fitted to the points, and to their normals when the input has them; the most
    /// accurate), `closed` (the seed's closed formula; fastest, noisy on irregular samples),
    /// `quadric` (always with the normals), `smoothed`. The bounds are verified against the
    /// surface either way.
    #[arg(long, value_enum, default_value = "auto")]
    pub curvature: CurvatureArg,
}

/// Curvature estimators, as the CLI spells them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum CurvatureArg {
    /// The quadric fit, with the input's normals or, when they were computed, positions only.
    Auto,
    /// The closed formula on the exact Hessian.
    Closed,
    /// A quadric height field fitted to the points and normals.
    Quadric,
    /// The closed formula averaged over a disc of the surface.
    Smoothed,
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
    #[arg(long, allow_negative_numbers = true, default_value_t = mls_core::SurfaceOptions::DEFAULT_AUTO_FACTOR)]
    pub h_factor: f64,
}

/// `mlsslice probe`.
#[derive(Debug, Args)]
pub struct ProbeArgs {
    #[command(flatten)]
    /// Input.
    pub input: InputArgs,
    /// A query point `x,y,z` (repeatable).
    #[arg(
        long = "at",
        value_name = "X,Y,Z",
        required = true,
        allow_hyphen_values = true
    )]
    pub at: Vec<String>,
    /// Build axis `x,y,z` (normal of the section planes).
    #[arg(
        long,
        default_value = "0,0,1",
        value_name = "X,Y,Z",
        allow_hyphen_values = true
    )]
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

/// Layer containment, as the CLI spells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ContainmentArg {
    /// The layered part contains the nominal part (machining stock).
    Excess,
    /// The nominal part contains the layered part.
    Deficient,
    /// Mid-height slicing (what FDM slicers do).
    Mid,
}

/// Output formats, as the CLI spells them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FormatArg {
    /// The JSON layers document, format version 1.
    Json,
    /// Common Layer Interface, ASCII.
    Cli,
    /// Common Layer Interface, binary (long format).
    CliBinary,
    /// An SVG picture of the layers.
    Svg,
    /// Marlin G-code.
    Gcode,
}

impl From<FormatArg> for slicer_cli::OutputFormat {
    fn from(f: FormatArg) -> Self {
        match f {
            FormatArg::Json => Self::Json,
            FormatArg::Cli => Self::Cli,
            FormatArg::CliBinary => Self::CliBinary,
            FormatArg::Svg => Self::Svg,
            FormatArg::Gcode => Self::Gcode,
        }
    }
}

/// Contour method, as the CLI spells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// Intersect each plane with the MLS surface.
    Mls,
    /// The projection baseline: points within --band of the plane, chained.
    Projection,
}

/// `mlsslice slice`.
#[derive(Debug, Args)]
pub struct SliceArgs {
    #[command(flatten)]
    /// Input.
    pub input: InputArgs,
    /// Output file; the format comes from --format or the extension (.json, .cli, .clib,
    /// .svg, .gcode). Written atomically.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Output format (overrides the extension).
    #[arg(long, value_enum)]
    pub format: Option<FormatArg>,
    /// Cusp height bound δ in input units. Default: 0.5% of the model's height along the axis.
    #[arg(long, allow_negative_numbers = true)]
    pub cusp: Option<f64>,
    /// Chord error bound δs in input units. Default: half the cusp.
    #[arg(long, allow_negative_numbers = true)]
    pub chord: Option<f64>,
    /// Thinnest layer. Default: a quarter of the cusp.
    #[arg(long, allow_negative_numbers = true)]
    pub layer_min: Option<f64>,
    /// Thickest layer. Default: 25 × cusp, at most an eighth of the height.
    #[arg(long, allow_negative_numbers = true)]
    pub layer_max: Option<f64>,
    /// Uniform layers of this thickness instead of adaptive ones.
    #[arg(long, allow_negative_numbers = true)]
    pub uniform: Option<f64>,
    /// Containment of the layered part.
    #[arg(long, value_enum, default_value = "mid")]
    pub containment: ContainmentArg,
    /// Build axis x,y,z (the layers are stacked along it).
    #[arg(
        long,
        default_value = "0,0,1",
        value_name = "X,Y,Z",
        allow_hyphen_values = true
    )]
    pub axis: String,
    /// Worker threads for contour tracing (default: all cores). The output does not depend
    /// on it.
    #[arg(long, allow_negative_numbers = true)]
    pub threads: Option<usize>,
    /// Bridge gaps between open contour ends up to this length (input units).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub close_gaps: f64,
    /// Largest osculating radius used for the step length (input units).
    #[arg(long, allow_negative_numbers = true)]
    pub r_max: Option<f64>,
    /// A march stops (the contour is open there) where the weight sum drops below this
    /// fraction of the typical weight: the data ends. Lower values follow sparse edges
    /// further.
    #[arg(long, allow_negative_numbers = true, default_value_t = slicer_cli::ContourOptions::DEFAULT_HOLE_WEIGHT_RATIO)]
    pub hole_weight: f64,
    /// Contour method.
    #[arg(long, value_enum, default_value = "mls")]
    pub method: MethodArg,
    /// Band half-width Δd for --method projection. Default: 2 × point spacing.
    #[arg(long, allow_negative_numbers = true)]
    pub band: Option<f64>,
    /// Size of one input unit in mm (CLI $$UNITS, G-code coordinates).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub units: f64,
    /// G-code: nozzle diameter in mm.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.4)]
    pub nozzle: f64,
    /// G-code: filament diameter in mm.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.75)]
    pub filament: f64,
    /// G-code: printing speed in mm/s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 40.0)]
    pub print_speed: f64,
    /// G-code: travel speed in mm/s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 150.0)]
    pub travel_speed: f64,
    /// G-code: retraction length in mm.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.8)]
    pub retract: f64,
    /// No progress bar and no summary on stderr (`warning:` lines are still printed).
    #[arg(short, long)]
    pub quiet: bool,
    #[command(flatten)]
    /// Surface options.
    pub surface: SurfaceArgs,
}

/// `mlsslice synth`.
#[derive(Debug, Args)]
pub struct SynthArgs {
    /// The shape: sphere, torus, can, wine-glass, reducer.
    pub shape: String,
    /// Output point cloud (.ply, .xyz), with exact normals.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Number of points.
    #[arg(short, long, allow_negative_numbers = true, default_value_t = 20_000)]
    pub n: usize,
    /// Gaussian noise along the normal, standard deviation in input units.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub noise: f64,
    /// Sample i.i.d. at random with this seed instead of quasi-uniformly.
    #[arg(long)]
    pub random: Option<u64>,
}
