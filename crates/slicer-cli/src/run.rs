//! The subcommands, each `fn(args, out) -> Result<ExitCode>`, writing reports to `out`.

use std::io::Write;
use std::process::ExitCode;

use anyhow::{Context as _, Result};
use mls_core::{
    MlsSurface, PlyEncoding, PointCloud, SpatialIndex, Vec3, density_spacing, point_spacing,
};
use serde_json::json;

use crate::args::{Cli, Command, InfoArgs, NormalsArgs, ProbeArgs};
use crate::job::{load_input, parse_axis, parse_vec3, surface_options};

/// Runs a parsed command line, writing its report to `out`.
///
/// # Errors
/// Any failure, with a message that names its cause.
pub fn run(cli: Cli, out: &mut dyn Write) -> Result<ExitCode> {
    match cli.command {
        Command::Info(args) => info(&args, out),
        Command::Probe(args) => probe(&args, out),
        Command::Normals(args) => normals(&args, out),
    }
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
    let mut cloud = load_input(&args.input)?;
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
        });
        writeln!(out, "{report}")?;
    } else {
        let s = bbox.size();
        writeln!(out, "points            {}", cloud.len())?;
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
