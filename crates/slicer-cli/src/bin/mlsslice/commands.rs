//! The subcommands, each `fn(args, out) -> Result<ExitCode>`, writing reports to `out`.

use std::io::{IsTerminal as _, Write};
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::{Context as _, Result};
use mls_core::{
    MlsSurface, PlyEncoding, PointCloud, SpatialIndex, Vec3, density_spacing, point_spacing,
};
use mls_slicer::Format;

use crate::args::{Cli, Command, InfoArgs, NormalsArgs, ProbeArgs, SliceArgs};
use crate::flags::{core_error, job_error};
use crate::job::{load_input, load_input_report, parse_axis, parse_vec3, surface_options};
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
        Command::Merge(args) => crate::slabs::merge(&args, out),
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
        let report = mls_slicer::probe(&surface, q, axis);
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
    if let Some(report) = surface.normals_reoriented() {
        #[allow(clippy::print_stderr)] // a warning for the person at the terminal
        {
            eprintln!("warning: {}", report.message());
        }
    }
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
    if let Some(slab) = &args.slab {
        return crate::slabs::slice_slab(args, slab);
    }
    let format = match args.format {
        Some(f) => Format::from(f),
        None => Format::from_extension(&args.output).with_context(|| {
            format!(
                "cannot tell the output format from {:?}; use --format json|cli|cli-binary|svg|gcode or an extension .json .cli .clib .svg .gcode",
                args.output
            )
        })?,
    };
    // Every flag is checked before anything is read.
    let bar = Arc::new(Bar::new(
        !args.quiet && std::io::stderr().is_terminal(),
        !args.quiet,
    ));
    let job = crate::job::slice_job(args, format)?.progress_shared(bar.clone());
    let sliced = match args.slabs {
        Some(n) => job.run_slabs(n),
        None => job.run(),
    }
    .map_err(|e| job_error(e, &args.axis))?;
    if let Some(bar) = &bar.bar {
        bar.finish_and_clear();
    }
    write_and_report(&sliced, &args.output, format, args.quiet, &args.axis)?;
    let _ = out;
    Ok(ExitCode::SUCCESS)
}

/// Writes `sliced` to `output` as `format` (atomically, the temp file registered for
/// Ctrl-C), then its warnings and, unless `quiet`, its summary on stderr: the end of
/// `slice` and of `merge`. `axis` is the `--axis` text, for errors in its words.
pub(crate) fn write_and_report(
    sliced: &mls_slicer::Sliced,
    output: &std::path::Path,
    format: Format,
    quiet: bool,
    axis: &str,
) -> Result<()> {
    sliced
        .write_as_registered(output, format, crate::interrupt::register)
        .map_err(|e| job_error(e, axis))?;
    #[allow(clippy::print_stderr)] // warnings are for the person at the terminal
    for w in &sliced.stats().warnings {
        eprintln!("warning: {w}");
    }
    if !quiet {
        #[allow(clippy::print_stderr)] // the summary is for the person at the terminal
        {
            eprint!("{}", sliced.summary(format, output));
        }
    }
    Ok(())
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
