//! The process stage against exact geometry: shapes of known volume, their exact volumes,
//! and the filament a G-code file deposits.

use std::f64::consts::PI;

use mls_core::synth::{ProfilePoint, ProfileSegment, RevolvedShape, Sampling};
use mls_core::{MlsSurface, Real, SurfaceOptions};
use mls_slicer::polygon::{FillRule, Point2, Region, distance, polyline_length};
use mls_slicer::process::LayerToolpaths;
use mls_slicer::process::Section;
use mls_slicer::{
    FdmOptions, GcodeScripts, LayerFrame, PathRole, ProcessOptions, Silent, SliceOptions,
    SliceResult, SliceSettings, Toolpaths, slice, toolpaths, write_fdm_gcode,
};

use crate::nominal::sphere_shape;

/// Exact volume enclosed by a surface of revolution around z whose profile is closed or
/// runs from the axis back to the axis: π |∮ ρ² dz|, integrated in closed form over every
/// line and arc of the profile.
#[must_use]
pub fn revolved_volume(shape: &RevolvedShape) -> Real {
    let mut sum = 0.0;
    for seg in shape.segments() {
        sum += match *seg {
            ProfileSegment::Line { start, end } => {
                let (r0, r1) = (start.x, end.x);
                (end.y - start.y) * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0
            }
            ProfileSegment::Arc {
                centre,
                radius: r,
                start_angle,
                sweep,
            } => {
                // ρ = c + r cos θ, dz = r cos θ dθ:
                // ∫ρ² dz = r [c² sin θ + c r (θ + sin θ cos θ) + r² (sin θ − sin³θ / 3)].
                let c = centre.x;
                let f = |t: Real| {
                    let (s, co) = t.sin_cos();
                    r * (c * c * s + c * r * (t + s * co) + r * r * (s - s * s * s / 3.0))
                };
                f(start_angle + sweep) - f(start_angle)
            }
        };
    }
    PI * sum.abs()
}

/// A hollow cup: outer radius 1, height 1.2, walls and floor 0.15 thick, the outer
/// bottom edge and the rim rounded (fillets 0.1 and 0.07), the inner corner 0.1. The
/// profile runs from the floor's centre outside round to the inside floor's centre.
///
/// # Errors
/// Never for these numbers (the profile is valid); the constructor's error otherwise.
pub fn hollow_cup() -> mls_core::Result<RevolvedShape> {
    let t = 0.15;
    let v = [
        ProfilePoint::new(0.0, 0.0),
        ProfilePoint::new(1.0, 0.0),
        ProfilePoint::new(1.0, 1.2),
        ProfilePoint::new(1.0 - t, 1.2),
        ProfilePoint::new(1.0 - t, t),
        ProfilePoint::new(0.0, t),
    ];
    RevolvedShape::filleted_polygon(&v, &[0.0, 0.1, 0.07, 0.07, 0.1, 0.0], false)
}

/// A torus around z: tube radius `r` around a circle of radius `big_r`, as a profile.
///
/// # Errors
/// For `r ≥ big_r` or non-positive radii.
pub fn torus_shape(big_r: Real, r: Real) -> mls_core::Result<RevolvedShape> {
    RevolvedShape::from_segments(
        vec![ProfileSegment::Arc {
            centre: ProfilePoint::new(big_r, 0.0),
            radius: r,
            start_angle: -0.5 * PI,
            sweep: 2.0 * PI,
        }],
        true,
    )
}

/// A shape of known volume for the process tests.
#[derive(Debug, Clone)]
pub struct ProcessShape {
    /// Its name.
    pub name: &'static str,
    /// The exact shape, unit-sized.
    pub shape: RevolvedShape,
    /// Its exact volume, cubic shape units.
    pub volume: Real,
}

/// The sphere (radius 1), the can of the seed (radius 1, height 2), a torus (R 1, r 0.4)
/// and the hollow cup, each with its exact volume (closed forms for the sphere, 4/3 π r³,
/// and torus, 2π² R r², checked against [`revolved_volume`]).
///
/// # Errors
/// Never for these shapes.
pub fn process_shapes() -> mls_core::Result<Vec<ProcessShape>> {
    let shapes = vec![
        ProcessShape {
            name: "sphere",
            shape: sphere_shape(1.0)?,
            volume: 4.0 / 3.0 * PI,
        },
        ProcessShape {
            name: "can",
            volume: revolved_volume(&RevolvedShape::can()),
            shape: RevolvedShape::can(),
        },
        ProcessShape {
            name: "torus",
            shape: torus_shape(1.0, 0.4)?,
            volume: 2.0 * PI * PI * 1.0 * 0.4 * 0.4,
        },
        ProcessShape {
            name: "cup",
            volume: revolved_volume(&hollow_cup()?),
            shape: hollow_cup()?,
        },
    ];
    Ok(shapes)
}

/// Slices `n` quasi-uniform points of `shape` along +z with `settings`.
///
/// # Errors
/// The surface's or the slicer's.
pub fn slice_shape(
    shape: &RevolvedShape,
    n: usize,
    settings: &SliceSettings,
) -> anyhow::Result<(SliceResult, SliceOptions)> {
    let cloud = shape.sample(n, Sampling::QuasiUniform);
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default())?;
    let opts = settings.resolve(&surface)?;
    let (result, _) = slice(&surface, &opts, &Silent)?;
    Ok((result, opts))
}

/// The filament volume a G-code file deposits in the part, mm³: the E of every extruding
/// move (`G0`/`G1` with X or Y and a positive E) after the start script (`;END_START`),
/// relative E (`M83`), × the filament's cross-section. Unretracts (E alone) are left out.
#[must_use]
pub fn deposited_volume(gcode: &str, filament_diameter: Real) -> Real {
    let mut in_part = false;
    let mut e = 0.0;
    for line in gcode.lines() {
        let code = line.split(';').next().unwrap_or("").trim();
        if line.starts_with(";END_START") {
            in_part = true;
            continue;
        }
        if !in_part || !(code.starts_with("G1 ") || code.starts_with("G0 ")) {
            continue;
        }
        let mut moves = false;
        let mut de = 0.0;
        for word in code.split_whitespace().skip(1) {
            match word.as_bytes().first() {
                Some(b'X' | b'Y') => moves = true,
                Some(b'E') => de = word[1..].parse().unwrap_or(0.0),
                _ => {}
            }
        }
        if moves && de > 0.0 {
            e += de;
        }
    }
    e * PI * 0.25 * filament_diameter * filament_diameter
}

/// The FDM toolpaths of `result` at this infill density (`units` mm per input unit), and
/// the filament volume (mm³) their G-code deposits ([`deposited_volume`] of the written
/// file, so the writer's E is what is measured).
///
/// # Errors
/// The process stage's or the G-code writer's.
pub fn deposited_at(
    result: &SliceResult,
    fdm: &FdmOptions,
    infill: Real,
    units: Real,
) -> anyhow::Result<(Real, Toolpaths)> {
    let mut o = *fdm;
    o.infill = infill;
    let t = toolpaths(result, &ProcessOptions::Fdm(o), units)?;
    // The part's volume: the skirt and brim are not the part.
    let mut part = t.clone();
    for l in &mut part.layers {
        l.paths.retain(|p| p.role != mls_slicer::PathRole::Skirt);
    }
    let mut gcode = Vec::new();
    write_fdm_gcode(&mut gcode, &part, &o, &GcodeScripts::default())?;
    Ok((deposited_volume(&String::from_utf8(gcode)?, o.filament), t))
}

/// Distance from `p` to a closed polyline.
#[must_use]
pub fn distance_to_ring(p: Point2, ring: &[Point2]) -> Real {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            let ab = [b[0] - a[0], b[1] - a[1]];
            let len2 = ab[0] * ab[0] + ab[1] * ab[1];
            let t = if len2 > 0.0 {
                (((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            distance(p, [a[0] + t * ab[0], a[1] + t * ab[1]])
        })
        .fold(Real::INFINITY, Real::min)
}

/// The largest deviation, mm, of an outer wall's vertex from half its width inside its
/// layer's contour (the distance to the nearest ring of the layer's section minus w/2),
/// over every layer of `paths` (the toolpaths of `result` at `units` mm per unit).
/// (An open wall is measured against half a line width, a closed one against half its
/// own: a thin ring's line is as wide as the ring.)
///
/// # Errors
/// A layer whose section cannot be built.
pub fn outer_wall_offset_error(
    result: &SliceResult,
    paths: &Toolpaths,
    line_width: Real,
    units: Real,
) -> anyhow::Result<Real> {
    let frame = LayerFrame::from_axis(result.axis);
    let mut worst: Real = 0.0;
    for (layer, lt) in result.layers.iter().zip(&paths.layers) {
        let section = Section::of_layer(layer, &frame, units)?;
        let rings: Vec<&[Point2]> = section.region.rings().collect();
        for path in lt.paths.iter().filter(|p| p.role == PathRole::WallOuter) {
            for &p in &path.points {
                let d = rings
                    .iter()
                    .map(|r| distance_to_ring(p, r))
                    .fold(Real::INFINITY, Real::min);
                // Half its own width: a thin ring's line is as wide as the ring.
                let half = if path.closed {
                    0.5 * path.width
                } else {
                    0.5 * line_width
                };
                worst = worst.max((d - half).abs());
            }
        }
    }
    Ok(worst)
}

/// One SLM layer's hatches against its compensated contours.
#[derive(Debug, Clone, Copy)]
pub struct HatchLayer {
    /// Total hatch length, mm.
    pub length: Real,
    /// Of it, the length inside the contours (i_overlay clip), mm.
    pub inside: Real,
    /// The contours' area, mm².
    pub area: Real,
    /// The contours' perimeter, mm.
    pub perimeter: Real,
}

/// The hatch measurement of one layer of SLM toolpaths: its contours as an even-odd region,
/// its hatch segments' length, and how much of it the region clips back.
///
/// # Errors
/// A contour or hatch with a non-finite point.
pub fn hatch_layer(layer: &LayerToolpaths) -> anyhow::Result<HatchLayer> {
    let of = |role: PathRole| -> Vec<Vec<Point2>> {
        layer
            .paths
            .iter()
            .filter(|p| p.role == role)
            .map(|p| p.points.clone())
            .collect()
    };
    let region = Region::from_rings(&of(PathRole::Contour), FillRule::EvenOdd)?;
    let segments = of(PathRole::Hatch);
    let length = segments.iter().map(|s| distance(s[0], s[1])).sum();
    let inside = region
        .clip_polylines(&segments)?
        .iter()
        .map(|p| polyline_length(p))
        .sum();
    Ok(HatchLayer {
        length,
        inside,
        area: region.area(),
        perimeter: region.perimeter(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_volumes_agree_with_the_profile_integral() {
        let sphere = sphere_shape(1.0).unwrap();
        assert!((revolved_volume(&sphere) - 4.0 / 3.0 * PI).abs() < 1e-9);
        let torus = torus_shape(1.0, 0.4).unwrap();
        assert!((revolved_volume(&torus) - 2.0 * PI * PI * 0.16).abs() < 1e-9);
        // The can is a cylinder of volume 2π less its rounded rims.
        let can = revolved_volume(&RevolvedShape::can());
        assert!(can < 2.0 * PI && can > 0.97 * 2.0 * PI, "{can}");
        // The cup: outer cylinder minus the inside, less and plus the fillets.
        let cup = revolved_volume(&hollow_cup().unwrap());
        let rough = PI * 1.2 - PI * 0.85 * 0.85 * 1.05;
        assert!((cup - rough).abs() < 0.02 * rough, "{cup} vs {rough}");
    }
}
