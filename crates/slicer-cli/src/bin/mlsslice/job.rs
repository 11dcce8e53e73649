//! Validation of raw arguments into real types: parsed vectors, built options, loaded
//! clouds. Every failure is a message naming the flag or file and what was expected.

use anyhow::{Context as _, Result, bail};
use mls_core::{
    Limits, OutlierFilter, OutlierReport, PointCloud, Real, Scale, SurfaceKind, SurfaceOptions,
    Vec3, synth,
};
use mls_slicer::{
    Containment, Format, GcodeScripts, GcodeTemplate, Job, MachineSettings, MethodSetting, Process,
    ProcessKind, PrusaConfig, SliceSettings,
};

use crate::args::{ContainmentArg, InputArgs, MethodArg, SliceArgs, SurfaceArgs};
use crate::flags::{core_error, job_error};

/// Parses `x,y,z` (commas or spaces) into a vector of finite numbers.
///
/// # Errors
/// When there are not exactly three finite numbers.
pub fn parse_vec3(flag: &str, text: &str) -> Result<Vec3> {
    let parts: Vec<&str> = text
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .collect();
    let [x, y, z] = parts.as_slice() else {
        bail!(
            "--{flag} {text:?}: expected three numbers x,y,z, found {}",
            parts.len()
        );
    };
    let num = |s: &str| -> Result<Real> {
        let v: Real = s
            .parse()
            .with_context(|| format!("--{flag} {text:?}: {s:?} is not a number"))?;
        if !v.is_finite() {
            bail!("--{flag} {text:?}: {s:?} is not finite");
        }
        Ok(v)
    };
    Ok(Vec3::new(num(x)?, num(y)?, num(z)?))
}

/// Parses a build axis: three numbers, not all zero; returned unit length.
///
/// # Errors
/// Malformed text or a zero-length axis.
pub fn parse_axis(text: &str) -> Result<Vec3> {
    let axis = parse_vec3("axis", text)?;
    mls_slicer::unit_axis(axis).map_err(|e| crate::flags::job_error(e, text))
}

/// Builds the surface options from the flags.
///
/// # Errors
/// An `--h` that is neither `auto`, `data`, `local` nor a positive number.
pub fn surface_options(args: &SurfaceArgs) -> Result<SurfaceOptions> {
    let scale = if args.h.eq_ignore_ascii_case("auto") {
        match args.h_factor {
            Some(factor) => Scale::Auto { factor },
            None => SurfaceOptions::DEFAULT_SCALE,
        }
    } else if args.h.eq_ignore_ascii_case("data") {
        SurfaceOptions::DEFAULT_FROM_DATA
    } else if args.h.eq_ignore_ascii_case("local") {
        SurfaceOptions::DEFAULT_LOCAL
    } else {
        let h: Real = args.h.parse().with_context(|| {
            format!(
                "--h {:?}: expected a positive length, `auto`, `data` or `local`",
                args.h
            )
        })?;
        if !(h.is_finite() && h > 0.0) {
            bail!(
                "--h {h}: h must be a positive length in input units, or `auto`, `data` or `local`"
            );
        }
        Scale::Fixed(h)
    };
    let mut opts = SurfaceOptions::default()
        .with_kind(match args.surface {
            crate::args::SurfaceArg::Apss => SurfaceKind::Apss,
            crate::args::SurfaceArg::Ak => SurfaceKind::AmentaKil,
        })
        .with_scale(scale)
        .with_cutoff(args.cutoff)
        .with_recompute_normals(args.recompute_normals);
    opts.normal_neighbors = args.normal_neighbors;
    opts = opts.with_curvature(match args.curvature {
        crate::args::CurvatureArg::Auto => mls_core::CurvatureEstimator::Auto,
        crate::args::CurvatureArg::Closed => mls_core::CurvatureEstimator::ClosedForm,
        crate::args::CurvatureArg::Quadric => mls_core::CurvatureEstimator::DEFAULT,
        crate::args::CurvatureArg::Smoothed => mls_core::CurvatureEstimator::DEFAULT_SMOOTHED,
    });
    opts.normal_smoothing = if args.normal_smoothing.eq_ignore_ascii_case("auto") {
        None
    } else {
        match args.normal_smoothing.parse::<usize>() {
            Ok(n) if n <= 16 => Some(n),
            _ => bail!(
                "--normal-smoothing {:?}: expected `auto` or a number of passes from 0 to 16 (2 is usual)",
                args.normal_smoothing
            ),
        }
    };
    Ok(opts)
}

/// Loads the input: a file, or `synth:SHAPE[:N]`.
///
/// # Errors
/// Unreadable or malformed files (the message names the file and place), unknown shapes.
pub fn load_input(args: &InputArgs) -> Result<PointCloud> {
    load_input_report(args).map(|(cloud, _)| cloud)
}

/// [`load_input`], with what `--outliers` removed (`None` without the flag).
///
/// # Errors
/// As [`load_input`], and invalid `--outliers` parameters.
pub fn load_input_report(args: &InputArgs) -> Result<(PointCloud, Option<OutlierReport>)> {
    let limits = limits(args)?;
    let cloud = if let Some(spec) = args.input.strip_prefix("synth:") {
        synth_cloud(spec, &limits)?
    } else {
        let path = std::path::Path::new(&args.input);
        mls_core::read_cloud_with(path, &limits).map_err(core_error)?
    };
    let Some(std_ratio) = args.outliers else {
        return Ok((cloud, None));
    };
    let filter = OutlierFilter {
        neighbors: args.outlier_neighbors,
        std_ratio,
        ..OutlierFilter::default()
    };
    let (kept, report) = mls_core::remove_outliers(&cloud, &filter)
        .map_err(core_error)
        .with_context(|| format!("--outliers on {}", args.input))?;
    Ok((kept, Some(report)))
}

/// The generated clouds behind `synth:SHAPE[:N]`, within `limits`.
fn synth_cloud(spec: &str, limits: &Limits) -> Result<PointCloud> {
    synth::from_spec_with(spec, limits).map_err(|e| match e {
        // The limit's message names the spec and the flag already.
        e @ mls_core::MlsError::OverLimit { .. } => anyhow::Error::from(e),
        e => anyhow::Error::from(e).context(format!("synth:{spec}")),
    })
}

/// The budgets of `--max-points` and `--max-memory` (the defaults where absent).
///
/// # Errors
/// A malformed size, or a zero point count.
pub fn limits(args: &InputArgs) -> Result<Limits> {
    let mut limits = Limits::default();
    if let Some(n) = args.max_points {
        if n == 0 {
            bail!("--max-points 0: allow at least one point");
        }
        limits = limits.with_max_points(n);
    }
    if let Some(size) = &args.max_memory {
        let bytes = Limits::parse_memory(size).with_context(|| {
            format!("--max-memory {size:?}: expected a positive number of bytes or a size such as 512M or 8G")
        })?;
        limits = limits.with_max_memory(bytes);
    }
    Ok(limits)
}

/// The process the flags ask for: `--process`, else fdm for G-code and contours for every
/// other format.
///
/// # Errors
/// A process that cannot write the format (slm to G-code, fdm or slm to JSON).
pub fn process(args: &SliceArgs, format: Format) -> Result<ProcessKind> {
    let process = args
        .process
        .map_or(format.default_process(), ProcessKind::from);
    if !format.accepts(process) {
        bail!("{}", format.refusal(process));
    }
    Ok(process)
}

/// Parses `--bed-size X,Y`.
fn bed_size(text: &str) -> Result<[f64; 2]> {
    let parts: Vec<&str> = text
        .split(|c: char| c == ',' || c == 'x' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .collect();
    let [x, y] = parts.as_slice() else {
        bail!("--bed-size {text:?}: expected two numbers X,Y in mm, such as 220,220");
    };
    let num = |s: &str| -> Result<f64> {
        s.parse()
            .with_context(|| format!("--bed-size {text:?}: {s:?} is not a number"))
    };
    Ok([num(x)?, num(y)?])
}

/// The machine settings of the flags (mm, °C, mm/s, degrees; what they leave out is the
/// process's default).
fn machine(args: &SliceArgs) -> Result<MachineSettings> {
    let mut m = MachineSettings::default();
    m.nozzle = args.nozzle;
    m.line_width = args.line_width;
    m.perimeters = args.perimeters;
    m.infill = args.infill;
    m.infill_angle = args.infill_angle;
    m.top_thickness = args.top_thickness;
    m.bottom_thickness = args.bottom_thickness;
    m.first_layer_height = args.first_layer_height;
    m.z_step = args.z_step;
    m.layer_step = args.layer_step;
    m.shell = args.shell;
    m.filament = args.filament;
    m.temperature = args.temperature;
    m.bed_temperature = args.bed_temperature;
    m.print_speed = args.print_speed;
    m.first_layer_speed = args.first_layer_speed;
    m.travel_speed = args.travel_speed;
    m.retract = args.retract;
    m.retract_speed = args.retract_speed;
    m.bed = args.bed_size.as_deref().map(bed_size).transpose()?;
    m.beam_offset = args.beam_offset;
    m.hatch_spacing = args.hatch_spacing;
    m.hatch_angle = args.hatch_angle;
    m.hatch_rotation = args.hatch_rotation;
    m.hatch_stripes = args.hatch_stripes;
    m.resolution = args.resolution;
    m.seam = args.seam.map(mls_slicer::Seam::from);
    m.skirt_loops = args.skirt_loops;
    m.skirt_distance = args.skirt_distance;
    m.brim_width = args.brim_width;
    m.acceleration = args.acceleration;
    m.infill_overlap = args.infill_overlap;
    m.supports = args.supports.map(mls_slicer::SupportMode::from);
    m.support_angle = args.support_angle;
    m.support_spacing = args.support_spacing;
    m.support_interface_layers = args.support_interface_layers;
    m.support_z_gap = args.support_z_gap;
    m.support_xy_gap = args.support_xy_gap;
    m.bridge_speed = args.bridge_speed;
    Ok(m)
}

/// The largest G-code template read, bytes.
const MAX_TEMPLATE_BYTES: u64 = 1 << 20;

/// Reads and checks a G-code template named by `flag`.
fn template(flag: &str, path: Option<&std::path::Path>) -> Result<Option<GcodeTemplate>> {
    let Some(path) = path else {
        return Ok(None);
    };
    // A template is a small regular file: a device (/dev/zero) or a FIFO with no writer
    // would be read for ever.
    let meta = std::fs::metadata(path)
        .with_context(|| format!("{flag} {}: cannot read the template", path.display()))?;
    if !meta.is_file() {
        bail!(
            "{flag} {}: a template must be a regular file (not a device, FIFO or folder)",
            path.display()
        );
    }
    if meta.len() > MAX_TEMPLATE_BYTES {
        bail!(
            "{flag} {}: the template is {} bytes, more than {MAX_TEMPLATE_BYTES} (1 MiB); a start or end script is a few lines",
            path.display(),
            meta.len()
        );
    }
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{flag} {}: cannot read the template", path.display()))?;
    GcodeTemplate::parse(&text)
        .map(Some)
        .with_context(|| format!("{flag} {}", path.display()))
}

/// The start and end scripts of `--start-gcode` / `--end-gcode`, read and checked, else
/// the config's.
///
/// # Errors
/// A missing or unreadable file, or an unknown placeholder, named with its flag.
pub fn gcode_scripts(args: &SliceArgs, config: Option<&PrusaConfig>) -> Result<GcodeScripts> {
    let start = template("--start-gcode", args.start_gcode.as_deref())?
        .or_else(|| config.and_then(|c| c.start_gcode.clone()));
    let end = template("--end-gcode", args.end_gcode.as_deref())?
        .or_else(|| config.and_then(|c| c.end_gcode.clone()));
    Ok(GcodeScripts::default().with_start(start).with_end(end))
}

/// The `--config` file read, its one warning printed.
///
/// # Errors
/// An unreadable file, or one that is no PrusaSlicer config, named with the line.
pub fn prusa_config(args: &SliceArgs) -> Result<Option<PrusaConfig>> {
    let Some(path) = args.config.as_deref() else {
        return Ok(None);
    };
    let config = PrusaConfig::read(path).map_err(|e| anyhow::anyhow!("--config: {e}"))?;
    if let Some(w) = config.warning() {
        #[allow(clippy::print_stderr)] // a warning for the person at the terminal
        {
            eprintln!("warning: --config {}: {w}", path.display());
        }
    }
    Ok(Some(config))
}

/// The slicer settings the flags ask for (what they leave out stays automatic), checked
/// before anything is read.
///
/// # Errors
/// A value out of range, named by its flag.
pub fn slice_settings(
    args: &SliceArgs,
    process: ProcessKind,
    config: Option<&PrusaConfig>,
) -> Result<SliceSettings> {
    let mut settings = SliceSettings::default();
    settings.process = process;
    settings.units = args.units;
    settings.machine = match config {
        Some(c) => machine(args)?.or(&c.machine),
        None => machine(args)?,
    };
    settings.axis = parse_vec3("axis", &args.axis)?;
    settings.cusp = args.cusp;
    settings.chord = args.chord;
    settings.layer_min = args.layer_min;
    settings.layer_max = args.layer_max;
    settings.uniform = args.uniform;
    settings.containment = match args.containment {
        ContainmentArg::Excess => Containment::Excess,
        ContainmentArg::Deficient => Containment::Deficient,
        ContainmentArg::Mid => Containment::Mid,
    };
    settings.close_gaps = args.close_gaps;
    settings.hole_weight_ratio = args.hole_weight;
    settings.data_edge = match args.data_edge {
        Some(crate::args::Switch::On) => Some(Some(mls_core::DataEdge::DEFAULT)),
        Some(crate::args::Switch::Off) => Some(None),
        None => None,
    };
    settings.restack = match args.restack {
        crate::args::RestackArg::On => mls_slicer::Restack::Runs,
        crate::args::RestackArg::Off => mls_slicer::Restack::Off,
        crate::args::RestackArg::All => mls_slicer::Restack::All,
    };
    settings.r_max = args.r_max;
    settings.method = match args.method {
        MethodArg::Mls => MethodSetting::Mls,
        MethodArg::Projection => MethodSetting::Projection { band: args.band },
    };
    settings.validate().map_err(|e| job_error(e, &args.axis))?;
    Ok(settings)
}

/// The job the flags of `mlsslice slice` ask for, every flag checked before anything is
/// read (the input is read when the job runs).
///
/// # Errors
/// A value out of range or a process that cannot write `format`, named by its flag; an
/// unreadable template.
pub fn slice_job(args: &SliceArgs, format: Format) -> Result<Job> {
    slice_job_of(args, process(args, format)?, None)
}

/// [`slice_job`] for the process `kind`, on `points` instead of the flags' input when
/// given (a merge, whose input was read by the slabs' runs; the output is then not
/// checked against the flags' `-o`).
///
/// # Errors
/// As [`slice_job`].
pub fn slice_job_of(args: &SliceArgs, kind: ProcessKind, points: Option<Job>) -> Result<Job> {
    let config = prusa_config(args)?;
    let settings = slice_settings(args, kind, config.as_ref())?;
    let scripts = gcode_scripts(args, config.as_ref())?;
    let mut process = Process::of(kind).with_machine(settings.machine);
    if let Some(start) = scripts.start {
        process = process.start_gcode(start);
    }
    if let Some(end) = scripts.end {
        process = process.end_gcode(end);
    }
    let checks_output = points.is_none();
    let base = match points {
        Some(job) => job,
        None => Job::from_input(&args.input.input).map_err(|e| job_error(e, &args.axis))?,
    };
    let mut job = base
        .limits(limits(&args.input)?)
        .settings(settings)
        .process(process)
        .surface_options(surface_options(&args.surface)?)
        .threads(args.threads);
    if let Some(std_ratio) = args.input.outliers {
        job = job.outliers(std_ratio, args.input.outlier_neighbors);
    }
    job.check().map_err(|e| job_error(e, &args.axis))?;
    // The output is checked before the work too: its folder, and that it is not the input.
    if checks_output {
        job.check_output(&args.output)
            .map_err(|e| job_error(e, &args.axis))?;
    }
    Ok(job)
}

/// `mlsslice synth`: writes a synthetic shape.
///
/// # Errors
/// Unknown shapes, bad counts or noise, unwritable outputs.
pub fn synth(
    args: &crate::args::SynthArgs,
    out: &mut dyn std::io::Write,
) -> Result<std::process::ExitCode> {
    if args.n < mls_core::MIN_POINTS || args.n > 100_000_000 {
        bail!(
            "-n {}: the point count must be between {} and 100 000 000",
            args.n,
            mls_core::MIN_POINTS
        );
    }
    if !(args.noise.is_finite() && args.noise >= 0.0) {
        bail!(
            "--noise {}: the noise must be a standard deviation ≥ 0 in input units",
            args.noise
        );
    }
    let sampling = args
        .random
        .map_or(synth::Sampling::QuasiUniform, synth::Sampling::Random);
    let mut cloud = synth::named(&args.shape, args.n, sampling)?;
    synth::add_normal_noise(&mut cloud, args.noise, args.random.unwrap_or(0) ^ 0x5eed);
    use std::io::Write as _;
    let ext = args
        .output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("xyz" | "txt") => crate::interrupt::write_file(&args.output, |w| {
            let normals = cloud.normals.as_deref().unwrap_or_default();
            for (i, p) in cloud.positions.iter().enumerate() {
                match normals.get(i) {
                    Some(n) => writeln!(w, "{} {} {} {} {} {}", p.x, p.y, p.z, n.x, n.y, n.z)?,
                    None => writeln!(w, "{} {} {}", p.x, p.y, p.z)?,
                }
            }
            Ok(())
        })?,
        Some("ply") => crate::interrupt::write_file(&args.output, |w| {
            Ok(mls_core::write_ply(
                w,
                &cloud,
                mls_core::PlyEncoding::BinaryLittleEndian,
            )?)
        })?,
        _ => bail!("{}: write a .ply or .xyz file", args.output.display()),
    }
    writeln!(
        out,
        "wrote {} points of {} to {}",
        cloud.len(),
        args.shape,
        args.output.display()
    )?;
    Ok(std::process::ExitCode::SUCCESS)
}
