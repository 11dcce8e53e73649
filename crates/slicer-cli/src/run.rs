//! The subcommands, each `fn(args, out) -> Result<ExitCode>`, writing reports to `out`.

use std::io::{IsTerminal as _, Write};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context as _, Result};
use mls_core::{
    MlsSurface, PlyEncoding, PointCloud, SpatialIndex, Vec3, density_spacing, point_spacing,
};
use serde_json::json;

use crate::args::{
    Cli, Command, ContainmentArg, InfoArgs, MethodArg, NormalsArgs, ProbeArgs, SliceArgs,
};
use crate::job::{load_input, load_input_report, parse_axis, parse_vec3, surface_options};
use crate::model::{Containment, SliceResult};
use crate::output::{CliOptions, GcodeOptions, OutputFormat, OutputOptions, write_output};
use crate::pipeline::{Method, Progress, SliceOptions, Stage, slice};
use crate::plan::{LayerPlan, PlanOptions};

/// Runs a parsed command line, writing its report to `out`.
///
/// # Errors
/// Any failure, with a message that names its cause.
pub fn run(cli: Cli, out: &mut dyn Write) -> Result<ExitCode> {
    match cli.command {
        Command::Info(args) => info(&args, out),
        Command::Probe(args) => probe(&args, out),
        Command::Normals(args) => normals(&args, out),
        Command::Slice(args) => slice_cmd(&args, out),
        Command::Synth(args) => crate::job::synth_cmd(&args, out),
        Command::View(args) => view(&args.args),
    }
}

/// The viewer's executable name.
pub const VIEWER: &str = "mlsslice-view";

/// Where `mlsslice view` finds the viewer: beside `exe_dir` (the running `mlsslice`), else
/// in the directories of `path` (a `PATH` value). `None` when it is in neither.
#[must_use]
pub fn find_viewer(
    exe_dir: Option<&std::path::Path>,
    path: Option<&std::ffi::OsStr>,
) -> Option<std::path::PathBuf> {
    let name = format!("{VIEWER}{}", std::env::consts::EXE_SUFFIX);
    exe_dir
        .map(std::path::Path::to_path_buf)
        .into_iter()
        .chain(path.into_iter().flat_map(std::env::split_paths))
        .map(|dir| dir.join(&name))
        .find(|candidate| candidate.is_file())
}

/// `mlsslice view ARGS`: runs `mlsslice-view ARGS` and exits with its code.
fn view(args: &[std::ffi::OsString]) -> Result<ExitCode> {
    let exe_dir = std::env::current_exe()
        .ok()
        .and_then(|e| e.parent().map(std::path::Path::to_path_buf));
    let path = std::env::var_os("PATH");
    let Some(viewer) = find_viewer(exe_dir.as_deref(), path.as_deref()) else {
        anyhow::bail!(
            "the viewer is not installed: no {VIEWER} beside this mlsslice or on PATH; install \
             it with `cargo install --path crates/viewer` (it is a separate binary so that \
             mlsslice stays free of GUI dependencies)"
        );
    };
    let status = std::process::Command::new(&viewer)
        .args(args)
        .status()
        .with_context(|| format!("cannot run {}", viewer.display()))?;
    Ok(match status.code().and_then(|c| u8::try_from(c).ok()) {
        Some(0) => ExitCode::SUCCESS,
        Some(c) => ExitCode::from(c),
        None => ExitCode::FAILURE,
    })
}

fn surface_error(e: mls_core::MlsError) -> anyhow::Error {
    anyhow::anyhow!(e)
}

/// Builds the MLS surface of a loaded cloud.
///
/// # Errors
/// Invalid clouds or options, with the library's explanation.
pub fn build_surface(cloud: PointCloud, opts: &mls_core::SurfaceOptions) -> Result<MlsSurface> {
    MlsSurface::new(cloud, opts)
        .map_err(surface_error)
        .context("cannot build the MLS surface")
}

fn info(args: &InfoArgs, out: &mut dyn Write) -> Result<ExitCode> {
    let (mut cloud, outliers) = load_input_report(&args.input)?;
    cloud
        .validate(mls_core::MIN_POINTS)
        .map_err(surface_error)
        .with_context(|| format!("{} is not a usable point cloud", args.input.input))?;
    let bbox = cloud.bbox().context("empty cloud")?;
    let index = SpatialIndex::new(&cloud.positions).map_err(surface_error)?;
    let spacing = density_spacing(&index, &cloud.positions, 16, 4096);
    let nn = point_spacing(&index, &cloud.positions, 4096);
    let suggested_h = args.h_factor * spacing;
    if args.json {
        let report = json!({
            "points": cloud.len(),
            "bbox": {"min": bbox.min.to_array(), "max": bbox.max.to_array()},
            "size": bbox.size().to_array(),
            "spacing": spacing,
            "nearest_neighbor_spacing": nn,
            "suggested_h": suggested_h,
            "has_normals": cloud.normals.is_some(),
            "outliers_removed": outliers.map(|r| r.removed),
        });
        writeln!(out, "{report}")?;
    } else {
        let s = bbox.size();
        writeln!(out, "points            {}", cloud.len())?;
        if let Some(r) = outliers {
            writeln!(
                out,
                "outliers removed  {} (mean neighbour distance > {:.6e})",
                r.removed, r.threshold
            )?;
        }
        writeln!(
            out,
            "bbox min          {:.6} {:.6} {:.6}",
            bbox.min.x, bbox.min.y, bbox.min.z
        )?;
        writeln!(
            out,
            "bbox max          {:.6} {:.6} {:.6}",
            bbox.max.x, bbox.max.y, bbox.max.z
        )?;
        writeln!(
            out,
            "size              {:.6} × {:.6} × {:.6}",
            s.x, s.y, s.z
        )?;
        writeln!(
            out,
            "spacing           {spacing:.6e}  (from local density; nearest neighbour {nn:.6e})"
        )?;
        writeln!(
            out,
            "suggested h       {suggested_h:.6e}  ({} × spacing)",
            args.h_factor
        )?;
        writeln!(
            out,
            "normals           {}",
            if cloud.normals.is_some() {
                "yes"
            } else {
                "no (computed when needed)"
            }
        )?;
    }
    Ok(ExitCode::SUCCESS)
}

fn probe(args: &ProbeArgs, out: &mut dyn Write) -> Result<ExitCode> {
    let axis = parse_axis(&args.axis)?;
    let queries: Vec<Vec3> = args
        .at
        .iter()
        .map(|s| parse_vec3("at", s))
        .collect::<Result<_>>()?;
    let cloud = load_input(&args.input)?;
    let surface = build_surface(cloud, &surface_options(&args.surface)?)?;
    let mut failed = 0usize;
    for q in queries {
        let report = probe_one(&surface, q, axis);
        if report.get("error").is_some() {
            failed += 1;
        }
        if args.json {
            writeln!(out, "{report}")?;
        } else {
            writeln!(out, "{}", serde_json::to_string_pretty(&report)?)?;
        }
    }
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// The probe report of one query point (DESIGN.md contract).
#[must_use]
pub fn probe_one(surface: &MlsSurface, q: Vec3, axis: Vec3) -> serde_json::Value {
    let at_query = surface.sample(q);
    let projection = surface.project(q);
    let (Ok(field), Ok(p)) = (at_query, projection) else {
        let message = match (surface.sample(q), surface.project(q)) {
            (Err(e), _) | (_, Err(e)) => e.to_string(),
            _ => "unknown".to_string(),
        };
        return json!({"query": q.to_array(), "error": message});
    };
    let on_surface = match surface.sample(p.point) {
        Ok(s) => s,
        Err(e) => return json!({"query": q.to_array(), "error": e.to_string()}),
    };
    let curvature = on_surface.curvature();
    json!({
        "query": q.to_array(),
        "projected": p.point.to_array(),
        "normal": on_surface.surface_normal().map(|n| n.to_array()),
        "g": field.g,
        "gradient": field.gradient.to_array(),
        "hessian": field.hessian.transpose().to_cols_array_2d(),
        "normal_field": field.normal.to_array(),
        "weight_sum": field.weight_sum,
        "neighbors": field.neighbors,
        "g_projected": on_surface.g,
        "valid_root": surface.is_valid_root(&on_surface),
        "section_curvature": on_surface.section_curvature(axis),
        "vertical_curvature": on_surface.vertical_curvature(axis),
        "mean_curvature": curvature.map(|c| c.mean),
        "gaussian_curvature": curvature.map(|c| c.gaussian),
        "principal_curvatures": curvature.map(|c| [c.k1, c.k2]),
        "iterations": p.iterations,
        "h": surface.h(),
        "typical_weight": surface.typical_weight(),
    })
}

fn normals(args: &NormalsArgs, out: &mut dyn Write) -> Result<ExitCode> {
    let cloud = load_input(&args.input)?;
    let surface = build_surface(cloud, &surface_options(&args.surface)?)?;
    let with_normals = PointCloud::with_normals(
        surface.positions().to_vec(),
        surface.point_normals().to_vec(),
    )
    .map_err(surface_error)?;
    let encoding = if args.ascii {
        PlyEncoding::Ascii
    } else {
        PlyEncoding::BinaryLittleEndian
    };
    mls_core::write_ply_file(&args.output, &with_normals, encoding)
        .map_err(surface_error)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    writeln!(
        out,
        "wrote {} points with {} normals to {}{}",
        with_normals.len(),
        if surface.normals_computed() {
            "computed"
        } else {
            "given"
        },
        args.output.display(),
        if surface.normals_computed() {
            format!(" ({} connected component(s))", surface.normal_components())
        } else {
            String::new()
        }
    )?;
    Ok(ExitCode::SUCCESS)
}

fn containment(arg: ContainmentArg) -> Containment {
    match arg {
        ContainmentArg::Excess => Containment::Excess,
        ContainmentArg::Deficient => Containment::Deficient,
        ContainmentArg::Mid => Containment::Mid,
    }
}

/// A progress bar on stderr (only when it is a terminal): a ticking spinner with the
/// elapsed time through every stage (reading, the surface with its normals, planning), and
/// a count where the stage has one (surface samples, layers).
struct Bar {
    bar: Option<indicatif::ProgressBar>,
}

impl Bar {
    /// A bar when `show`, else a silent one.
    fn new(show: bool) -> Self {
        Self {
            bar: show.then(|| {
                let bar = indicatif::ProgressBar::new(0);
                bar.set_style(Self::style(false));
                // Redraw (spinner, elapsed time) during stages that report no count.
                bar.enable_steady_tick(std::time::Duration::from_millis(250));
                bar
            }),
        }
    }

    /// The look of a stage with a count (a bar, done/total) or without (a spinner).
    fn style(counted: bool) -> indicatif::ProgressStyle {
        let template = if counted {
            "{spinner} {msg:32} [{bar:30}] {pos}/{len} {elapsed_precise}"
        } else {
            "{spinner} {msg:32} {elapsed_precise}"
        };
        indicatif::ProgressStyle::with_template(template)
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> ")
    }

    /// A stage without a count begins.
    fn message(&self, message: &'static str) {
        if let Some(bar) = &self.bar {
            bar.set_style(Self::style(false));
            bar.set_length(0);
            bar.set_position(0);
            bar.set_message(message);
        }
    }

    /// A stage counting to `total` begins.
    fn counted(&self, message: &'static str, total: usize) {
        if let Some(bar) = &self.bar {
            bar.set_style(Self::style(true));
            bar.set_length(total as u64);
            bar.set_position(0);
            bar.set_message(message);
        }
    }
}

impl Drop for Bar {
    /// Clears the bar on every way out, errors included, so a message is not drawn over.
    fn drop(&mut self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

impl Progress for Bar {
    fn stage(&self, stage: Stage) {
        match stage {
            Stage::Samples => self.message("sampling the surface"),
            Stage::Plan => self.message("planning layers"),
            Stage::Contours { total } => self.counted("tracing contours (layers)", total),
        }
    }

    fn layer_done(&self) {
        if let Some(bar) = &self.bar {
            bar.inc(1);
        }
    }

    fn samples_done(&self, done: usize, total: usize) {
        if let Some(bar) = &self.bar {
            if bar.length() != Some(total as u64) {
                self.counted("sampling the surface (samples)", total);
            }
            // Reports from several threads may arrive out of order: never step back.
            if done as u64 > bar.position() {
                bar.set_position(done as u64);
            }
        }
    }
}

fn positive(flag: &str, value: Option<f64>) -> Result<Option<f64>> {
    match value {
        Some(v) if !(v.is_finite() && v > 0.0) => {
            anyhow::bail!("--{flag} {v}: must be a positive length in input units")
        }
        other => Ok(other),
    }
}

fn slice_cmd(args: &SliceArgs, out: &mut dyn Write) -> Result<ExitCode> {
    let started = Instant::now();
    let axis = parse_axis(&args.axis)?;
    let format = match args.format {
        Some(f) => f,
        None => OutputFormat::from_extension(&args.output).with_context(|| {
            format!(
                "cannot tell the output format from {:?}; use --format json|cli|cli-binary|svg|gcode or an extension .json .cli .clib .svg .gcode",
                args.output
            )
        })?,
    };
    let cusp = positive("cusp", args.cusp)?;
    let chord = positive("chord", args.chord)?;
    let layer_min = positive("layer-min", args.layer_min)?;
    let layer_max = positive("layer-max", args.layer_max)?;
    let uniform = positive("uniform", args.uniform)?;
    let band = positive("band", args.band)?;
    let close_gaps = if args.close_gaps.is_finite() && args.close_gaps >= 0.0 {
        args.close_gaps
    } else {
        anyhow::bail!("--close-gaps {}: must be a length ≥ 0", args.close_gaps);
    };
    if let Some(0) = args.threads {
        anyhow::bail!("--threads 0: give at least one thread (or leave it out for all cores)");
    }
    if !(args.units.is_finite() && args.units > 0.0) {
        anyhow::bail!(
            "--units {}: the size of one input unit in mm must be positive",
            args.units
        );
    }
    let surface_opts = surface_options(&args.surface)?;

    // Every parallel stage (normals, samples, contours) runs in this pool, so --threads
    // bounds the whole run.
    let mut pool = rayon::ThreadPoolBuilder::new().thread_name(|i| format!("mlsslice-{i}"));
    if let Some(n) = args.threads {
        pool = pool.num_threads(n);
    }
    let pool = pool.build().context("cannot start the worker threads")?;

    let bar = Bar::new(!args.quiet && std::io::stderr().is_terminal());
    bar.message("reading the input");
    let t = Instant::now();
    let (cloud, outliers) = load_input_report(&args.input)?;
    let read_seconds = t.elapsed().as_secs_f64();
    let points_in = cloud.len();
    bar.message(
        if cloud.normals.is_some() && !surface_opts.recompute_normals {
            "indexing the points"
        } else {
            "indexing, estimating normals"
        },
    );
    let t = Instant::now();
    let surface = pool.install(|| build_surface(cloud, &surface_opts))?;
    let surface_seconds = t.elapsed().as_secs_f64();

    let (lo, hi) = surface
        .positions()
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.dot(axis)), hi.max(p.dot(axis)))
        });
    let height = hi - lo;
    // A flat cloud is a valid surface, but one lying across the build axis has no height to
    // stack layers on (a flat part along the axis slices into open line contours).
    let first = surface.positions().first().copied().unwrap_or(Vec3::ZERO);
    let extent = surface
        .positions()
        .iter()
        .fold(0.0_f64, |m, p| m.max((*p - first).length()));
    if !(height > 1e-9 * extent) {
        anyhow::bail!(
            "the cloud is flat across the build axis (height {height:e} along {axis}): there are \
             no layers to slice; choose an --axis along which the part has some height"
        );
    }
    let cusp = cusp.unwrap_or(0.005 * height);
    let chord = chord.unwrap_or(0.5 * cusp);
    let layer_min = layer_min.unwrap_or(0.25 * cusp);
    let layer_max = layer_max.unwrap_or((25.0 * cusp).min(height / 8.0).max(layer_min));
    if layer_min > layer_max {
        anyhow::bail!(
            "--layer-min {layer_min} is larger than --layer-max {layer_max}: the thinnest layer cannot be thicker than the thickest"
        );
    }
    let plan = PlanOptions::default()
        .with_cusp(cusp)
        .with_containment(containment(args.containment))
        .with_layer_limits(layer_min, layer_max)
        .with_uniform(uniform);
    let mut opts = SliceOptions::new(axis, plan, chord);
    opts.close_gaps = close_gaps;
    if !(args.hole_weight.is_finite() && (0.0..1.0).contains(&args.hole_weight)) {
        anyhow::bail!(
            "--hole-weight {}: must be a fraction in [0, 1)",
            args.hole_weight
        );
    }
    opts.hole_weight_ratio = args.hole_weight;
    opts.r_max = positive("r-max", args.r_max)?;
    opts.method = match args.method {
        MethodArg::Mls => Method::Mls,
        MethodArg::Projection => Method::Projection {
            band: band.unwrap_or(2.0 * surface.spacing()),
        },
    };

    let (mut result, plan) = pool.install(|| slice(&surface, &opts, &bar))?;
    if let Some(bar) = &bar.bar {
        bar.finish_and_clear();
    }
    result.stats.points_in = points_in;
    result
        .stats
        .seconds
        .insert("read".to_string(), read_seconds);
    result
        .stats
        .seconds
        .insert("surface".to_string(), surface_seconds);

    let output_opts = OutputOptions::default()
        .with_cli(CliOptions::default().with_units_mm(args.units))
        .with_gcode(
            GcodeOptions::default()
                .with_units_mm(args.units)
                .with_nozzle_diameter_mm(args.nozzle)
                .with_filament_diameter_mm(args.filament)
                .with_print_speed_mm_s(args.print_speed)
                .with_travel_speed_mm_s(args.travel_speed)
                .with_retract_mm(args.retract),
        );
    let t = Instant::now();
    // Write once to learn the write time, with total filled as the time up to here.
    result
        .stats
        .seconds
        .insert("total".to_string(), started.elapsed().as_secs_f64());
    write_output(&args.output, format, &result, &output_opts)?;
    result
        .stats
        .seconds
        .insert("write".to_string(), t.elapsed().as_secs_f64());
    result
        .stats
        .seconds
        .insert("total".to_string(), started.elapsed().as_secs_f64());

    if !args.quiet {
        let mut summary = summary(&result, &plan, &surface, format, &args.output);
        if let Some(r) = outliers {
            use std::fmt::Write as _;
            let _ = writeln!(
                summary,
                "  outliers          {} of {} points removed (mean neighbour distance > {:.4e})",
                r.removed,
                r.kept + r.removed,
                r.threshold
            );
        }
        #[allow(clippy::print_stderr)] // the summary is for the person at the terminal
        {
            eprint!("{summary}");
        }
    }
    let _ = out;
    Ok(ExitCode::SUCCESS)
}

/// The one-screen summary printed after a slice.
#[must_use]
pub fn summary(
    r: &SliceResult,
    plan: &LayerPlan,
    surface: &MlsSurface,
    format: OutputFormat,
    path: &std::path::Path,
) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let thick = r.layers.iter().map(|l| l.thickness);
    let (tmin, tmax) = thick.fold((f64::INFINITY, 0.0_f64), |(a, b), t| (a.min(t), b.max(t)));
    let closed = r.stats.contours - r.stats.open_contours;
    let _ = writeln!(
        s,
        "mlsslice: {} points → {} layers, written as {format} to {}",
        r.stats.points_in,
        r.stats.layers,
        path.display()
    );
    let _ = writeln!(
        s,
        "  h                 {:.4e} (spacing {:.4e})",
        surface.h(),
        surface.spacing()
    );
    let _ = writeln!(
        s,
        "  contours          {} ({closed} closed, {} open)",
        r.stats.contours, r.stats.open_contours
    );
    let _ = writeln!(s, "  contour points    {}", r.stats.contour_points);
    let _ = writeln!(s, "  layer thickness   {tmin:.4e} … {tmax:.4e}");
    let _ = writeln!(
        s,
        "  chord error       {:.4e} max (bound {:.4e})",
        r.stats.max_chord_error,
        r.params
            .get("chord")
            .and_then(serde_json::Value::as_f64)
            .unwrap_or(f64::NAN)
    );
    let _ = writeln!(
        s,
        "  cusp              {:.4e} max over the surface samples (bound {:.4e}; {} layer(s) over it at the minimum thickness)",
        r.stats.max_cusp, plan.cusp, plan.cusp_violations
    );
    let stages = [
        "read", "surface", "samples", "plan", "contours", "write", "total",
    ];
    let times: Vec<String> = stages
        .iter()
        .filter_map(|k| r.stats.seconds.get(*k).map(|v| format!("{k} {v:.3}")))
        .collect();
    let _ = writeln!(s, "  seconds           {}", times.join(", "));
    s
}

#[cfg(test)]
mod view_tests {
    use super::*;

    #[test]
    fn the_viewer_is_found_beside_the_exe_first_then_on_path() {
        let beside = tempfile::tempdir().unwrap();
        let on_path = tempfile::tempdir().unwrap();
        let name = format!("{VIEWER}{}", std::env::consts::EXE_SUFFIX);
        let path = std::env::join_paths([on_path.path()]).unwrap();
        assert_eq!(find_viewer(Some(beside.path()), Some(&path)), None);
        std::fs::write(on_path.path().join(&name), b"").unwrap();
        assert_eq!(
            find_viewer(Some(beside.path()), Some(&path)),
            Some(on_path.path().join(&name))
        );
        std::fs::write(beside.path().join(&name), b"").unwrap();
        assert_eq!(
            find_viewer(Some(beside.path()), Some(&path)),
            Some(beside.path().join(&name))
        );
        assert_eq!(find_viewer(None, None), None);
    }
}
