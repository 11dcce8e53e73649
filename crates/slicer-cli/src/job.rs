//! Validation of raw arguments into real types: parsed vectors, built options, loaded
//! clouds. Every failure is a message naming the flag or file and what was expected.

use anyhow::{Context as _, Result, bail};
use mls_core::{PointCloud, Real, Scale, SurfaceOptions, Vec3, synth};

use crate::args::{InputArgs, SurfaceArgs};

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
    let len = axis.length();
    if !(len > 1e-12) {
        bail!("--axis {text:?}: the build axis has zero length; give a direction such as 0,0,1");
    }
    Ok(axis / len)
}

/// Builds the surface options from the flags.
///
/// # Errors
/// An `--h` that is neither `auto` nor a positive number.
pub fn surface_options(args: &SurfaceArgs) -> Result<SurfaceOptions> {
    let scale = if args.h.eq_ignore_ascii_case("auto") {
        Scale::Auto {
            factor: args.h_factor,
        }
    } else {
        let h: Real = args
            .h
            .parse()
            .with_context(|| format!("--h {:?}: expected a positive length or `auto`", args.h))?;
        if !(h.is_finite() && h > 0.0) {
            bail!("--h {h}: h must be a positive length in input units, or `auto`");
        }
        Scale::Fixed(h)
    };
    let mut opts = SurfaceOptions::default()
        .with_scale(scale)
        .with_cutoff(args.cutoff)
        .with_recompute_normals(args.recompute_normals);
    opts.normal_neighbors = args.normal_neighbors;
    Ok(opts)
}

/// Loads the input: a file, or `synth:SHAPE[:N]`.
///
/// # Errors
/// Unreadable or malformed files (the message names the file and place), unknown shapes.
pub fn load_input(args: &InputArgs) -> Result<PointCloud> {
    if let Some(spec) = args.input.strip_prefix("synth:") {
        return synth_cloud(spec);
    }
    let path = std::path::Path::new(&args.input);
    mls_core::read_cloud(path).map_err(anyhow::Error::from)
}

/// The generated clouds behind `synth:SHAPE[:N]`.
fn synth_cloud(spec: &str) -> Result<PointCloud> {
    let (name, count) = match spec.split_once(':') {
        Some((name, n)) => (
            name,
            n.parse::<usize>()
                .ok()
                .filter(|&n| n >= mls_core::MIN_POINTS)
                .with_context(|| {
                    format!(
                        "synth:{spec}: the point count {n:?} must be a whole number ≥ {}",
                        mls_core::MIN_POINTS
                    )
                })?,
        ),
        None => (spec, 20_000),
    };
    let cloud = match name {
        "sphere" => synth::sphere(count, 1.0, synth::Sampling::QuasiUniform),
        "torus" => synth::Torus {
            big_r: 1.0,
            small_r: 0.35,
        }
        .sample(count, synth::Sampling::QuasiUniform),
        other => bail!("synth:{other}: unknown shape; choose sphere or torus"),
    };
    Ok(cloud)
}
