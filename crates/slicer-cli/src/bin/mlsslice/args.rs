//! Raw command-line arguments, close to the flags. Validation into real types happens in
//! [`crate::job`]; defaults that depend on the part are the library's
//! ([`mls_slicer::SliceSettings`]).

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
    /// Join the partial results of `slice --slab K/N` (every slab once) into the output
    /// the one-machine `slice --slabs N` writes, byte for byte.
    Merge(MergeArgs),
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
    /// The most points read or generated (a header, a .conf or a synth: spec that implies
    /// more is refused before anything is allocated). Default: 200 000 000.
    #[arg(long, value_name = "N")]
    pub max_points: Option<u64>,
    /// The memory the points may take, bytes, or with a unit: 512M, 8G. Default: half of
    /// this machine's memory.
    #[arg(long, value_name = "SIZE")]
    pub max_memory: Option<String>,
}

/// Options of the MLS surface.
#[derive(Debug, Args, Clone)]
pub struct SurfaceArgs {
    /// The MLS surface: `apss` (spheres fitted to the points and normals, Guennebaud &
    /// Gross 2007: a curved part keeps its size) or `ak` (Amenta–Kil, the seed's: plane
    /// fits, which round every bend by about h²κ/2).
    #[arg(long, value_enum, default_value = "apss")]
    pub surface: SurfaceArg,
    /// The Gaussian scale h in input units; `auto`: read from the data's noise (2.5 ×
    /// point spacing on a clean scan, up to 4 × on a noisy one); `data`: per point, from
    /// the noise and the local features (slower); `local`: per point, the largest scale whose
    /// local cross-validation error is within 10% of the smallest (1.25 to 4 local
    /// spacings: small on clean detail, wide where noisy).
    #[arg(
        long,
        allow_negative_numbers = true,
        default_value = "auto",
        value_name = "H|auto|data|local"
    )]
    pub h: String,
    /// With `--h auto`: a fixed multiple of the point spacing instead of the noise rule.
    #[arg(long, allow_negative_numbers = true)]
    pub h_factor: Option<f64>,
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
    /// `quadric` (always with the normals), `smoothed`. Either way every chord is verified
    /// against the surface and every layer's cusp measured on it (runs of layers the model
    /// left well under the bound are stacked again by measuring; layers over it are split
    /// down to --layer-min). `probe` reports this estimator's curvatures.
    #[arg(long, value_enum, default_value = "auto")]
    pub curvature: CurvatureArg,
}

/// On or off.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Switch {
    /// On.
    On,
    /// Off.
    Off,
}

/// `--restack`, as the CLI spells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RestackArg {
    /// The runs the planner's model got wrong (the default).
    On,
    /// None.
    Off,
    /// Every layer.
    All,
}

/// MLS surfaces, as the CLI spells them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SurfaceArg {
    /// Algebraic point set surfaces (fitted spheres).
    Apss,
    /// Amenta–Kil (the seed's surface).
    Ak,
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

impl From<FormatArg> for mls_slicer::Format {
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

/// Seams, as the CLI spells them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SeamArg {
    /// In line with the layer below, in a concave corner where there is one.
    Aligned,
    /// Nearest to where the nozzle is.
    Nearest,
    /// At the rear of the part.
    Rear,
    /// At a point chosen by a hash of the layer and the loop (the same every run).
    Random,
}

impl From<SeamArg> for mls_slicer::Seam {
    fn from(s: SeamArg) -> Self {
        match s {
            SeamArg::Aligned => Self::Aligned,
            SeamArg::Nearest => Self::Nearest,
            SeamArg::Rear => Self::Rear,
            SeamArg::Random => Self::Random,
        }
    }
}

/// Where supports stand, as the CLI spells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SupportsArg {
    /// No supports: overhangs print over air (with a warning).
    None,
    /// Supports standing on the bed only.
    Buildplate,
    /// Supports on the bed and on the part below.
    Everywhere,
}

impl From<SupportsArg> for mls_slicer::SupportMode {
    fn from(s: SupportsArg) -> Self {
        match s {
            SupportsArg::None => Self::None,
            SupportsArg::Buildplate => Self::Buildplate,
            SupportsArg::Everywhere => Self::Everywhere,
        }
    }
}

/// Processes, as the CLI spells them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ProcessArg {
    /// The contours as sliced, no process stage.
    Contours,
    /// Fused deposition: perimeters, infill, skins, Marlin G-code.
    Fdm,
    /// Powder bed fusion: compensated contours and hatches, CLI.
    Slm,
}

impl From<ProcessArg> for mls_slicer::ProcessKind {
    fn from(p: ProcessArg) -> Self {
        match p {
            ProcessArg::Contours => Self::Contours,
            ProcessArg::Fdm => Self::Fdm,
            ProcessArg::Slm => Self::Slm,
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
    /// Containment of the layered part: `mid` (cut at mid-height, on both sides), `excess`
    /// (each layer's outline the union of the surface's sections over it: the layer lies
    /// outside the surface) or `deficient` (their intersection: inside). Open contours
    /// cannot be contained; they are counted and warned about.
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
    #[arg(long, allow_negative_numbers = true, default_value_t = mls_slicer::ContourOptions::DEFAULT_HOLE_WEIGHT_RATIO)]
    pub hole_weight: f64,
    /// `on`: open contours end where the data does (the points no longer surround the
    /// surface, or none is within a spacing for longer than a gap of the sampling), so no
    /// contour runs past a scan's edge or across a hole; `off`: only where the weight
    /// fades (--hole-weight), which follows the surface's extrapolation for about h.
    /// Default: `on` with `--process contours`, `off` with `fdm`/`slm` (a machine cannot
    /// fill an open outline; the surface's extrapolation closes small holes).
    #[arg(long, value_enum)]
    pub data_edge: Option<Switch>,
    /// `on`: where the measurement finds a run of layers well under the cusp bound that the
    /// planner's model put at it (an arc meeting a line: a rim, a shoulder), or over it (a
    /// crease, a containment outline), the run is stacked again by measuring and kept if it
    /// costs fewer layers than splitting would leave, and adjacent layers far under it are
    /// merged where their union is measured within it; then what is left (slivers, halves
    /// of a split) is stacked once more and slivers spread over their neighbours, within a
    /// budget of a tenth of the layers; `off`: faster, the planner's layers
    /// (still split where over the bound); `all`: every layer found by measuring, the
    /// thickest from its bottom whose measured cusp is within the bound (the fewest layers
    /// the bound admits where the measured cusp grows with the thickness; about ten trial
    /// layers per layer, several times slower).
    #[arg(long, value_enum, default_value = "on")]
    pub restack: RestackArg,
    /// Contour method.
    #[arg(long, value_enum, default_value = "mls")]
    pub method: MethodArg,
    /// Band half-width Δd for --method projection. Default: 2 × point spacing.
    #[arg(long, allow_negative_numbers = true)]
    pub band: Option<f64>,
    /// Size of one input unit in mm (CLI $$UNITS, G-code coordinates, the process's
    /// millimetres): 1000 for metres, 25.4 for inches. Default: 1 (input in mm), with a
    /// warning and a suggestion when the part would be under 2 mm or over 2 m.
    #[arg(long, allow_negative_numbers = true)]
    pub units: Option<f64>,
    /// What the layers are made into: `contours` (the contours as sliced), `fdm`
    /// (perimeters, infill, skins: G-code a Marlin printer runs), `slm` (compensated
    /// contours and hatches: CLI for a powder-bed machine). Default: fdm for G-code
    /// output, contours otherwise.
    #[arg(long, value_enum)]
    pub process: Option<ProcessArg>,
    /// Layers rounded to whole multiples of this motor step, mm (the layer limits hold).
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub z_step: Option<f64>,
    /// A PrusaSlicer config (`key = value` lines, as its Export Config writes): nozzle,
    /// filament, bed, temperatures, first layer, perimeters, infill, skins, skirt, speeds,
    /// retraction, start and end scripts. The flags given here win; keys with no meaning
    /// here are listed in one warning.
    #[arg(long, value_name = "FILE.ini")]
    pub config: Option<std::path::PathBuf>,
    /// Adjacent layers differ by at most this much, mm, by thinning layers of the cusp
    /// plan (the measured cusp bound holds; the first layer is exempt; 0: off). Default:
    /// fdm 0.05 (0.01 is Cura's variation step); slm and contours off.
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub layer_step: Option<f64>,
    /// Print the surface as a shell MM thick: the band within ±MM/2 of the MLS surface,
    /// ended at the data's edge, whose sections are closed loops. For a scan seen from one
    /// side (a single depth-camera view, a face, a relief), whose sections are open lines
    /// that no hole filling can close.
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub shell: Option<f64>,
    /// Height of the first layer, mm. Default: fdm half the nozzle (0.2 mm).
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub first_layer_height: Option<f64>,
    /// FDM (and the contours G-code): nozzle diameter in mm. Default: 0.4.
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub nozzle: Option<f64>,
    /// FDM: extrusion width in mm. Default: 1.125 × nozzle.
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub line_width: Option<f64>,
    /// FDM: number of perimeters. Default: 2.
    #[arg(long, allow_negative_numbers = true)]
    pub perimeters: Option<usize>,
    /// FDM: sparse infill density, 0 (hollow) to 1 (solid). Default: 0.2.
    #[arg(long, allow_negative_numbers = true, value_name = "DENSITY")]
    pub infill: Option<f64>,
    /// FDM: infill angle of even layers in degrees (odd layers turn by 90). Default: 45.
    #[arg(long, allow_negative_numbers = true, value_name = "DEG")]
    pub infill_angle: Option<f64>,
    /// FDM: solid skin under top surfaces, mm. Default: 0.8.
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub top_thickness: Option<f64>,
    /// FDM: solid skin over bottom surfaces, mm. Default: 0.6.
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub bottom_thickness: Option<f64>,
    /// FDM: nozzle temperature in °C. Default: 210.
    #[arg(long, allow_negative_numbers = true, value_name = "C")]
    pub temperature: Option<f64>,
    /// FDM: bed temperature in °C (0: unheated). Default: 60.
    #[arg(long, allow_negative_numbers = true, value_name = "C")]
    pub bed_temperature: Option<f64>,
    /// FDM: bed size X,Y in mm; the part is centred on it. Default: 220,220.
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub bed_size: Option<String>,
    /// FDM: the start G-code, a file with placeholders such as {temperature},
    /// {bed_temperature}, {first_layer_height}. Default: a built-in Marlin start (heat,
    /// home, wait, prime line).
    #[arg(long, value_name = "FILE")]
    pub start_gcode: Option<PathBuf>,
    /// FDM: the end G-code, a file with placeholders. Default: built in (retract, lift,
    /// heaters and motors off).
    #[arg(long, value_name = "FILE")]
    pub end_gcode: Option<PathBuf>,
    /// FDM (and the contours G-code): filament diameter in mm. Default: 1.75.
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub filament: Option<f64>,
    /// FDM (and the contours G-code): printing speed in mm/s. Default: 40.
    #[arg(long, allow_negative_numbers = true)]
    pub print_speed: Option<f64>,
    /// FDM: first-layer printing speed in mm/s. Default: 20.
    #[arg(long, allow_negative_numbers = true)]
    pub first_layer_speed: Option<f64>,
    /// FDM (and the contours G-code): travel speed in mm/s. Default: 150.
    #[arg(long, allow_negative_numbers = true)]
    pub travel_speed: Option<f64>,
    /// FDM (and the contours G-code): retraction length in mm. Default: 0.8.
    #[arg(long, allow_negative_numbers = true)]
    pub retract: Option<f64>,
    /// FDM: retraction speed in mm/s. Default: 35.
    #[arg(long, allow_negative_numbers = true)]
    pub retract_speed: Option<f64>,
    /// SLM: beam offset in mm (outer contours in, holes out). Default: 0.05.
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub beam_offset: Option<f64>,
    /// SLM: distance between hatch lines in mm. Default: 0.1.
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub hatch_spacing: Option<f64>,
    /// SLM: hatch angle of the first layer, degrees. Default: 0.
    #[arg(long, allow_negative_numbers = true, value_name = "DEG")]
    pub hatch_angle: Option<f64>,
    /// SLM: the hatch angle turns by this each layer, degrees. Default: 67.
    #[arg(long, allow_negative_numbers = true, value_name = "DEG")]
    pub hatch_rotation: Option<f64>,
    /// SLM: cut the hatches into stripes of this width, mm. Default: whole lines.
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub hatch_stripes: Option<f64>,
    /// FDM: simplify every path within this distance, mm, never moving a wall more (0:
    /// not simplified). Default: 0.0125 (PrusaSlicer's gcode_resolution).
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub resolution: Option<f64>,
    /// FDM: where the outer loops start: `aligned` (in line with the layer below, in a
    /// concave corner where there is one), `nearest`, `rear` or `random`. Default: aligned.
    #[arg(long, value_enum)]
    pub seam: Option<SeamArg>,
    /// FDM: skirt loops around the first layer (0: none). Default: 1.
    #[arg(long, value_name = "N")]
    pub skirt_loops: Option<usize>,
    /// FDM: the skirt's distance from the part (or its brim), mm. Default: 3.
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub skirt_distance: Option<f64>,
    /// FDM: a brim of this width around the first layer, mm (0: none). Default: 0.
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub brim_width: Option<f64>,
    /// FDM: the acceleration of the print-time estimate (;TIME: in the G-code), mm/s².
    /// Default: 1000.
    #[arg(long, allow_negative_numbers = true, value_name = "MM_S2")]
    pub acceleration: Option<f64>,
    /// FDM: sparse infill reaches this fraction of the line width into the inner wall.
    /// Default: 0.15.
    #[arg(long, allow_negative_numbers = true, value_name = "FRACTION")]
    pub infill_overlap: Option<f64>,
    /// FDM: supports under overhangs: `none` (overhangs print over air, with a warning),
    /// `buildplate` (standing on the bed only) or `everywhere` (also on the part); with
    /// supports, overhangs held on both sides print as bridges. Default: none.
    #[arg(long, value_enum)]
    pub supports: Option<SupportsArg>,
    /// FDM: a wall leaning out more than this from vertical overhangs, degrees (0–89).
    /// Default: 50 (Cura's).
    #[arg(long, allow_negative_numbers = true, value_name = "DEG")]
    pub support_angle: Option<f64>,
    /// FDM: distance between sparse support lines, mm. Default: 2.
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub support_spacing: Option<f64>,
    /// FDM: dense interface layers at the top of the supports. Default: 2.
    #[arg(long, value_name = "N")]
    pub support_interface_layers: Option<usize>,
    /// FDM: the layers within this distance under an overhang are left empty, so the
    /// support peels off, mm. Default: 0.2.
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub support_z_gap: Option<f64>,
    /// FDM: supports keep this far from the part beside them, mm. Default: 0.6 × the line
    /// width.
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub support_xy_gap: Option<f64>,
    /// FDM: speed of bridge lines, mm/s. Default: 25.
    #[arg(long, allow_negative_numbers = true, value_name = "MM_S")]
    pub bridge_speed: Option<f64>,
    /// No progress bar and no summary on stderr (`warning:` lines are still printed).
    #[arg(short, long)]
    pub quiet: bool,
    /// Slice in N slabs along the axis, one after the other, each from only its points and
    /// a halo of the kernel's support (streamed from PLY and XYZ/CSV): the peak memory
    /// follows the largest slab. The process stage runs over the joined layers. See
    /// docs/scale.md.
    #[arg(long, value_name = "N", conflicts_with = "slab")]
    pub slabs: Option<usize>,
    /// Slice only slab K of N (K from 1) and write it as a partial result (a `.slab` file,
    /// whatever the extension) for `mlsslice merge`. Give the process (`--process fdm`)
    /// as the merge's output will need it: a `.slab` implies none.
    #[arg(long, value_name = "K/N")]
    pub slab: Option<String>,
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

/// `mlsslice merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The partial results (`.slab` files of `slice --slab K/N`), every slab of one run once,
    /// in any order.
    #[arg(required = true, value_name = "PARTS")]
    pub parts: Vec<PathBuf>,
    /// Output file; the format comes from --format or the extension (.json, .cli, .clib,
    /// .svg, .gcode). Written atomically.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Output format (overrides the extension).
    #[arg(long, value_enum)]
    pub format: Option<FormatArg>,
    /// Worker threads for the process stage (default: all cores). The output does not
    /// depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// No summary on stderr (`warning:` lines are still printed).
    #[arg(short, long)]
    pub quiet: bool,
}
