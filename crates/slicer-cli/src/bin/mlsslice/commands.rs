//! The subcommands, each `fn(args, out) -> Result<ExitCode>`, writing reports to `out`.

use std::io::{IsTerminal as _, Write};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context as _, Result};
use mls_core::{
    MlsSurface, PlyEncoding, PointCloud, SpatialIndex, Vec3, density_spacing, point_spacing,
};
use slicer_cli::{
    CliOptions, Containment, GcodeOptions, OutputFormat, OutputOptions, ProcessOptions,
    SliceResult, slice,
};

use crate::args::{Cli, Command, InfoArgs, NormalsArgs, ProbeArgs, SliceArgs};
use crate::flags::{core_error, slice_error};
use crate::job::{
    load_input, load_input_report, parse_axis, parse_vec3, slice_settings, surface_options,
};
use crate::progress::Bar;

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
        Command::Synth(args) => crate::job::synth(&args, out),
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

/// Builds the MLS surface of a loaded cloud.
fn build_surface(cloud: PointCloud, opts: &mls_core::SurfaceOptions) -> Result<MlsSurface> {
    MlsSurface::new(cloud, opts)
        .map_err(core_error)
        .context("cannot build the MLS surface")
}

fn info(args: &InfoArgs, out: &mut dyn Write) -> Result<ExitCode> {
    let (mut cloud, outliers) = load_input_report(&args.input)?;
    cloud
        .validate(mls_core::MIN_POINTS)
        .map_err(core_error)
        .with_context(|| format!("{} is not a usable point cloud", args.input.input))?;
    // The spacing and h of the points the surface would be built from (as `slice` does,
    // exact copies merged: they would halve the spacing).
    let points = cloud.len();
    let duplicates = cloud.remove_duplicates();
    let bbox = cloud.bbox().context("empty cloud")?;
    let index = SpatialIndex::new(&cloud.positions).map_err(core_error)?;
    let spacing = density_spacing(&index, &cloud.positions, 16, 4096);
    let nn = point_spacing(&index, &cloud.positions, 4096);
    let suggested_h = args.h_factor * spacing;
    if args.json {
        let report = serde_json::json!({
            "points": points,
            "duplicates_removed": duplicates,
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
        writeln!(out, "points            {points}")?;
        if duplicates > 0 {
            writeln!(
                out,
                "duplicates        {duplicates} exact copies (merged for the spacing)"
            )?;
        }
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
        let report = slicer_cli::probe(&surface, q, axis);
        if report.is_failed() {
            failed += 1;
        }
        if args.json {
            writeln!(out, "{}", serde_json::to_string(&report)?)?;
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

fn normals(args: &NormalsArgs, out: &mut dyn Write) -> Result<ExitCode> {
    let cloud = load_input(&args.input)?;
    let surface = build_surface(cloud, &surface_options(&args.surface)?)?;
    let with_normals = PointCloud::with_normals(
        surface.positions().to_vec(),
        surface.point_normals().to_vec(),
    )
    .map_err(core_error)?;
    let encoding = if args.ascii {
        PlyEncoding::Ascii
    } else {
        PlyEncoding::BinaryLittleEndian
    };
    crate::interrupt::write_file(&args.output, |w| {
        Ok(mls_core::write_ply(w, &with_normals, encoding)?)
    })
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

fn slice_cmd(args: &SliceArgs, out: &mut dyn Write) -> Result<ExitCode> {
    let started = Instant::now();
    let format = match args.format {
        Some(f) => OutputFormat::from(f),
        None => OutputFormat::from_extension(&args.output).with_context(|| {
            format!(
                "cannot tell the output format from {:?}; use --format json|cli|cli-binary|svg|gcode or an extension .json .cli .clib .svg .gcode",
                args.output
            )
        })?,
    };
    // Every flag is checked before anything is read.
    let process = crate::job::process(args, format)?;
    let settings = slice_settings(args, process)?;
    let scripts = crate::job::gcode_scripts(args)?;
    if let Some(0) = args.threads {
        anyhow::bail!("--threads 0: give at least one thread (or leave it out for all cores)");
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
    // The process works in mm; the contours stay in input units and need no warning.
    let units_warning = match process {
        slicer_cli::Process::Contours => None,
        _ => units_warning(&surface, args.units),
    };
    if let Some(w) = &units_warning
        && !args.quiet
    {
        #[allow(clippy::print_stderr)] // a warning for the person at the terminal
        {
            eprintln!("{w}");
        }
    }

    let opts = settings
        .resolve(&surface)
        .map_err(|e| slice_error(e, &args.axis))?;
    let (mut result, _plan) = pool
        .install(|| slice(&surface, &opts, &bar))
        .map_err(|e| slice_error(e, &args.axis))?;
    if let Some(bar) = &bar.bar {
        bar.finish_and_clear();
    }
    result.stats.points_in = points_in;
    result.stats.seconds.read = Some(read_seconds);
    result.stats.seconds.surface = Some(surface_seconds);

    let units = args.units.unwrap_or(1.0);
    let output_opts = OutputOptions::default()
        .with_cli(CliOptions::default().with_units_mm(units))
        .with_gcode(
            GcodeOptions::default()
                .with_units_mm(units)
                .with_nozzle_diameter_mm(
                    args.nozzle
                        .unwrap_or(GcodeOptions::DEFAULT_NOZZLE_DIAMETER_MM),
                )
                .with_filament_diameter_mm(
                    args.filament
                        .unwrap_or(GcodeOptions::DEFAULT_FILAMENT_DIAMETER_MM),
                )
                .with_print_speed_mm_s(
                    args.print_speed
                        .unwrap_or(GcodeOptions::DEFAULT_PRINT_SPEED_MM_S),
                )
                .with_travel_speed_mm_s(
                    args.travel_speed
                        .unwrap_or(GcodeOptions::DEFAULT_TRAVEL_SPEED_MM_S),
                )
                .with_retract_mm(args.retract.unwrap_or(GcodeOptions::DEFAULT_RETRACT_MM)),
        );
    // The process stage, after the contours.
    let t = Instant::now();
    let toolpaths = match opts.process {
        ProcessOptions::Contours => None,
        process => Some(
            pool.install(|| slicer_cli::toolpaths(&result, &process, opts.units_mm))
                .map_err(|e| slice_error(e, &args.axis))?,
        ),
    };
    let toolpath_seconds = t.elapsed().as_secs_f64();
    if let (Some(tp), ProcessOptions::Fdm(o)) = (&toolpaths, &opts.process) {
        slicer_cli::bed_placement(tp, o).map_err(|e| {
            anyhow::anyhow!(
                "--bed-size: {}",
                e.to_string().trim_start_matches("bed_size: ")
            )
        })?;
    }

    let t = Instant::now();
    // Write once to learn the write time, with total filled as the time up to here.
    result.stats.seconds.total = Some(started.elapsed().as_secs_f64());
    match &toolpaths {
        None => write_output(&args.output, format, &result, &output_opts)?,
        Some(tp) => {
            let context = || format!("writing {format} to {}", args.output.display());
            slicer_cli::check_toolpaths(tp).with_context(context)?;
            crate::interrupt::write_file(&args.output, |w| {
                Ok(slicer_cli::write_toolpaths_to(
                    w,
                    format,
                    tp,
                    &opts.process,
                    &output_opts,
                    &scripts,
                )?)
            })
            .with_context(context)?;
        }
    }
    result.stats.seconds.write = Some(t.elapsed().as_secs_f64());
    result.stats.seconds.total = Some(started.elapsed().as_secs_f64());

    #[allow(clippy::print_stderr)] // warnings are for the person at the terminal
    for w in &result.stats.warnings {
        eprintln!("warning: {w}");
    }
    if !args.quiet {
        let mut summary = summary(&result, &surface, format, &args.output);
        use std::fmt::Write as _;
        if let Some(tp) = &toolpaths {
            process_summary(&mut summary, tp, &result, toolpath_seconds);
        }
        if surface.duplicates_removed() > 0 {
            let _ = writeln!(
                summary,
                "  duplicates        {} exact copies of points merged into one each",
                surface.duplicates_removed()
            );
        }
        if let Some(r) = outliers {
            let _ = writeln!(
                summary,
                "  outliers          {} of {} points removed (mean neighbour distance > {:.4e})",
                r.removed,
                r.kept + r.removed,
                r.threshold
            );
        }
        if let Some(w) = &units_warning {
            let _ = writeln!(summary, "  {w}");
        }
        #[allow(clippy::print_stderr)] // the summary is for the person at the terminal
        {
            eprint!("{summary}");
        }
    }
    let _ = out;
    Ok(ExitCode::SUCCESS)
}

/// The warning when `--units` is absent and the part's size in mm looks wrong.
fn units_warning(surface: &MlsSurface, units: Option<f64>) -> Option<String> {
    if units.is_some() {
        return None;
    }
    let (lo, hi) = surface.positions().iter().fold(
        (Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let size = (hi - lo).max_element();
    let s = slicer_cli::suggest_units(size)?;
    Some(format!(
        "warning: without --units the part is {:.4} mm across (1 unit = 1 mm), which is {}; \
         if the input is in {}, give --units {} ({:.1} mm)",
        s.size_mm,
        if s.size_mm < slicer_cli::PLAUSIBLE_PART_MM.0 {
            "very small"
        } else {
            "very large"
        },
        s.name,
        s.units,
        s.size_mm * s.units
    ))
}

/// The process stage's lines of the summary.
fn process_summary(s: &mut String, tp: &slicer_cli::Toolpaths, r: &SliceResult, seconds: f64) {
    use std::fmt::Write as _;
    let st = &tp.stats;
    let (hmin, hmax) = tp
        .layers
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(a, b), l| {
            (a.min(l.height), b.max(l.height))
        });
    let _ = writeln!(
        s,
        "  process           {}: {} layers {hmin:.3} … {hmax:.3} mm, {} islands, {:.0} mm of paths ({:.3} s, {:.0}% of the contours' time)",
        tp.process,
        tp.layers.len(),
        st.islands,
        st.path_length,
        seconds,
        100.0 * seconds / r.stats.seconds.contours.unwrap_or(f64::NAN).max(1e-9)
    );
    if tp.process == slicer_cli::Process::Fdm {
        let _ = writeln!(
            s,
            "  skins / infill    {:.0} mm² solid skin, {:.0} mm² sparse infill over all layers",
            st.skin_area, st.fill_area
        );
    } else {
        let _ = writeln!(s, "  hatches           {} segments", st.hatches);
    }
    let _ = writeln!(
        s,
        "  open contours     {} written as single lines (not offset)",
        st.open_lines
    );
    let _ = writeln!(
        s,
        "  dropped features  {} islands narrower than the line width ({:.3} mm² in all)",
        st.dropped_features, st.dropped_area
    );
    if st.empty_layers > 0 {
        let _ = writeln!(
            s,
            "  empty layers      {} (nothing to build)",
            st.empty_layers
        );
    }
}

/// Writes `r` to `path` atomically ([`slicer_cli::write_to`] through the signal-aware
/// [`crate::interrupt::write_file`]); bad data is refused before any file is made.
fn write_output(
    path: &std::path::Path,
    format: OutputFormat,
    r: &SliceResult,
    opts: &OutputOptions,
) -> Result<()> {
    let context = || format!("writing {format} to {}", path.display());
    // Bad data never even creates a temporary file.
    slicer_cli::check_result(r).with_context(context)?;
    crate::interrupt::write_file(path, |w| Ok(slicer_cli::write_to(w, format, r, opts)?))
        .with_context(context)
}

/// The one-screen summary printed after a slice.
#[must_use]
fn summary(
    r: &SliceResult,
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
        r.stats.max_chord_error, r.params.chord
    );
    match r.stats.measured {
        Some(m) => {
            let _ = writeln!(
                s,
                "  cusp              {:.4e} max measured on the surface (bound {:.4e}; {} layer(s) over it, {} split, {} run(s) restacked; planner's model {:.4e})",
                m.cusp,
                r.params.cusp,
                r.stats.cusp_violations,
                r.stats.splits,
                r.stats.restacked,
                r.stats.max_cusp
            );
        }
        None => {
            let _ = writeln!(
                s,
                "  cusp              not measured (projection method); planner's model {:.4e} (bound {:.4e})",
                r.stats.max_cusp, r.params.cusp
            );
        }
    }
    let containment = match r.params.containment {
        Containment::Mid => None,
        Containment::Excess => Some(("excess", "inside")),
        Containment::Deficient => Some(("deficient", "outside")),
    };
    if let (Some((mode, side)), Some(_)) = (containment, r.stats.measured) {
        let verdict = if r.stats.containment_violations == 0 {
            "every layer contained".to_string()
        } else {
            format!(
                "{} layer(s) not contained, up to {:.4e} {side} the surface",
                r.stats.containment_violations, r.stats.max_wrong_side
            )
        };
        let _ = writeln!(
            s,
            "  containment       {mode} (union/intersection of the sections over each layer): {verdict}; {} open contour(s) in {} layer(s) bound no area and are not contained",
            r.stats.uncontained_contours, r.stats.open_layers
        );
    }
    let _ = writeln!(
        s,
        "  planning samples  {} ({} dropped)",
        r.stats.samples, r.stats.samples_dropped
    );
    let times: Vec<String> = r
        .stats
        .seconds
        .stages()
        .iter()
        .filter_map(|(k, v)| v.map(|v| format!("{k} {v:.3}")))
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
