//! Budgets of the work a job's settings ask for: [`check_budgets`], run by
//! [`crate::Job::run`] once the surface is built (the part's size and h are known) and
//! before the samples, the plan, the march or the process stage allocate anything.
//!
//! Each class of runaway work is estimated from the part's size and the resolved settings
//! and refused with an [`Error::InvalidValue`] naming the setting that asks for it, the
//! amount, the budget and the value that would fit:
//! - **layers**: height / thickness (uniform), height / max(layer_min, min(cusp / 2,
//!   layer_max)) (adaptive: the cusp bound never asks for layers much thinner than δ), at
//!   most [`MAX_LAYERS`];
//! - **contour points**: layers × perimeter / step, the perimeter π × the part's largest
//!   extent across the axis, the step of eq. 10 on the smallest radius the surface resolves
//!   (h, or `r_max` when smaller): √(8 ρ δs), at most 2 h;
//! - **toolpath points** (`fdm`, `slm`): perimeters, skirt and brim loops × the contour
//!   points, infill and skin lines (extent / line width per layer, two points each), hatch
//!   lines (extent / hatch spacing per layer, cut into stripes);
//! - **the machine** (`fdm`): the part in mm must be wider than one line and fit the bed.
//!
//! A count of points must be within [`Limits::max_points`] and, at
//! [`BYTES_PER_POINT`] bytes each, within [`Limits::max_memory`]: the same budgets as the
//! cloud's. The estimates are upper bounds of the order of what the run makes (the
//! default settings on a scan make 3–20 times fewer contour points than estimated), so
//! what they pass runs in the memory it was given.

use mls_core::{Limits, MlsSurface, Real, Vec3};

use crate::error::{Error, short};
use crate::field::Field;
use crate::model::LayerFrame;
use crate::output::BED_MARGIN;
use crate::pipeline::{Method, SliceOptions};
use crate::process::ProcessOptions;
use crate::settings::SliceSettings;

/// The most layers a job plans: 100 000 layers of FDM's thinnest (0.05 mm) make a 5 m
/// part, of SLM's (0.02 mm) a 2 m one; for contours, a layer 10⁻⁵ of the height is far
/// below any scan's noise.
pub const MAX_LAYERS: Real = 1e5;

/// Bytes a contour or toolpath point costs along the pipeline (position, normal, the
/// polygon copies of the process stage), for the memory budget.
pub const BYTES_PER_POINT: u64 = 48;

/// The part as the budgets see it, in input units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartSize {
    /// Height along the build axis.
    pub height: Real,
    /// Extents across the axis, along the layer frame's `u` and `v`.
    pub across: [Real; 2],
    /// The surface's Gaussian scale h: the smallest radius its sections resolve.
    pub h: Real,
    /// The surface's area, about: points × spacing².
    pub area: Real,
}

impl PartSize {
    /// The size of `surface`'s points along and across the unit `axis`.
    #[must_use]
    pub fn of(surface: &MlsSurface, axis: Vec3) -> Self {
        let frame = LayerFrame::from_axis(axis);
        let mut lo = Vec3::splat(Real::INFINITY);
        let mut hi = Vec3::splat(Real::NEG_INFINITY);
        for p in surface.positions() {
            let q = Vec3::new(p.dot(frame.u), p.dot(frame.v), p.dot(frame.axis));
            lo = lo.min(q);
            hi = hi.max(q);
        }
        let size = (hi - lo).max(Vec3::ZERO);
        #[expect(clippy::cast_precision_loss, reason = "an estimate")]
        let points = surface.positions().len() as Real;
        Self {
            height: size.z,
            across: [size.x, size.y],
            h: surface.h(),
            area: points * surface.spacing().powi(2),
        }
    }

    /// The largest extent across the axis.
    #[must_use]
    pub fn width(&self) -> Real {
        self.across[0].max(self.across[1])
    }
}

/// What [`check_budgets`] estimated: upper bounds of the order of the run's counts.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct WorkEstimate {
    /// Layers.
    pub layers: Real,
    /// Contour points, over all layers.
    pub contour_points: Real,
    /// Toolpath points of the process stage (0 for contours).
    pub path_points: Real,
}

/// A count as a message shows it: whole numbers plainly, large ones as `3.2e9`.
fn count(n: Real) -> String {
    if n < 1e7 {
        format!("{n:.0}")
    } else {
        format!("{n:.1e}")
    }
}

/// A length as a message shows it: three significant digits (`2`, `1.25e-10`).
fn len(x: Real) -> String {
    short(format!("{x:.2e}").parse().unwrap_or(x))
}

/// A lower bound as a message shows it: three significant digits, rounded up, so that the
/// value printed passes.
fn at_least(x: Real) -> String {
    if !(x.is_finite() && x > 0.0) {
        return short(x);
    }
    let unit = Real::powf(10.0, x.log10().floor() - 2.0);
    short(
        format!("{:.2e}", (x / unit).ceil() * unit)
            .parse()
            .unwrap_or(x),
    )
}

/// The most points `limits` allow (count and memory), and in what words.
fn point_budget(limits: &Limits) -> (Real, String) {
    #[expect(
        clippy::cast_precision_loss,
        reason = "budgets, compared approximately"
    )]
    let (by_count, by_memory) = (
        limits.max_points as Real,
        (limits.max_memory / BYTES_PER_POINT) as Real,
    );
    if by_count <= by_memory {
        (
            by_count,
            format!(
                "the budget is {} points (max_points, --max-points)",
                count(by_count)
            ),
        )
    } else {
        #[expect(clippy::cast_precision_loss, reason = "for the message")]
        let gib = limits.max_memory as Real / Real::from(1u32 << 30);
        (
            by_memory,
            format!(
                "the budget is {} points: {gib:.1} GiB at {BYTES_PER_POINT} bytes a point \
                 (max_memory, --max-memory)",
                count(by_memory)
            ),
        )
    }
}

/// Checks the work `opts` (resolved from `settings`) asks of a part of `part`'s size
/// against [`MAX_LAYERS`] and `limits`, and that the part fits the machine. See the
/// module docs.
///
/// # Errors
/// [`Error::InvalidValue`] naming the setting that asks for too much, the amount, the
/// budget, and a value that would fit.
pub fn check_budgets(
    settings: &SliceSettings,
    opts: &SliceOptions,
    part: &PartSize,
    limits: &Limits,
) -> Result<WorkEstimate, Error> {
    let plan = &opts.plan;
    let units = opts.units_mm;
    // The setting that sets the layers' thickness: the one given, else the cusp.
    let (layer_field, layer_value, thickness) = match plan.uniform {
        Some(t) => (Field::Uniform, t, t),
        None => {
            let thickness = plan.layer_min.max((0.5 * plan.cusp).min(plan.layer_max));
            let given = if settings.layer_min.is_some() && thickness <= plan.layer_min {
                (Field::LayerMin, plan.layer_min)
            } else if settings.cusp.is_none() && settings.units.is_some() {
                (Field::Units, units)
            } else {
                (Field::Cusp, plan.cusp)
            };
            (given.0, given.1, thickness)
        }
    };
    let layers = (part.height / thickness).ceil().max(1.0);
    if !(layers <= MAX_LAYERS) {
        return Err(Error::invalid_owned(
            layer_field,
            layer_value,
            format!(
                "makes about {} layers over the part's height {} (layers {} thick); at most \
                 {} are planned: {}, a layer at least {} thick here",
                count(layers),
                len(part.height),
                len(thickness),
                count(MAX_LAYERS),
                match layer_field {
                    Field::Uniform => "thicker uniform layers",
                    Field::LayerMin => "raise the thinnest layer",
                    Field::Units => "check the units",
                    _ => "raise the cusp",
                },
                at_least(part.height / MAX_LAYERS)
            ),
        ));
    }
    let (budget, budget_words) = point_budget(limits);

    // Contour points: the march's step on the smallest radius the surface resolves.
    let chord = opts.contour.chord;
    let radius = opts
        .contour
        .r_max
        .map_or(part.h, |r| r.min(part.h))
        .max(chord);
    let step_of = |chord: Real| (8.0 * radius * chord).sqrt().min(2.0 * part.h);
    // The sections' length over all layers: π × the width a layer, but no more than the
    // surface's area over the layers' thickness (plus one layer's worth), which is what
    // bounds a part of small pieces far apart.
    let perimeter = std::f64::consts::PI * part.width();
    let total_length = (layers * perimeter).min(part.area / thickness + perimeter);
    let per_layer = (total_length / layers / step_of(chord)).max(1.0);
    let contour_points = match opts.method {
        Method::Mls => layers * per_layer,
        Method::Projection { .. } => 0.0,
    };
    if !(contour_points <= budget) {
        let (field, value, fix) = if settings.chord.is_some() {
            // The step that fits, and the chord that gives it: δs = step² / (8 ρ).
            let step = total_length / budget;
            (
                Field::Chord,
                chord,
                format!(
                    "a chord of at least {} here",
                    at_least(step * step / (8.0 * radius))
                ),
            )
        } else if settings.r_max.is_some() && radius < part.h {
            (Field::RMax, radius, "a larger r_max".to_owned())
        } else {
            (
                layer_field,
                layer_value,
                "thicker layers or a coarser chord".to_owned(),
            )
        };
        return Err(Error::invalid_owned(
            field,
            value,
            format!(
                "makes about {} contour points ({} layers × {} points on sections of about \
                 {} at steps of {}); {budget_words}: {fix}",
                count(contour_points),
                count(layers),
                count(per_layer),
                len(total_length / layers),
                len(step_of(chord)),
            ),
        ));
    }

    let width_mm = part.width() * units;
    let path_points = match &opts.process {
        ProcessOptions::Contours => 0.0,
        ProcessOptions::Fdm(o) => {
            check_fit(settings, part, units, o.line_width, o.bed)?;
            let q = &o.quality;
            #[expect(clippy::cast_precision_loss, reason = "small counts")]
            let loops = [
                (Field::Perimeters, o.perimeters as Real * layers),
                (Field::SkirtLoops, q.skirt_loops as Real),
                (Field::BrimWidth, (q.brim_width / o.line_width).ceil()),
            ];
            let mut total = 0.0;
            for (field, n) in loops {
                let points = n * per_layer;
                if !(points <= budget) {
                    let value = match field {
                        Field::BrimWidth => q.brim_width,
                        #[expect(clippy::cast_precision_loss, reason = "small counts")]
                        Field::SkirtLoops => q.skirt_loops as Real,
                        #[expect(clippy::cast_precision_loss, reason = "small counts")]
                        _ => o.perimeters as Real,
                    };
                    return Err(Error::invalid_owned(
                        field,
                        value,
                        format!(
                            "makes about {} loops of about {} points each ({} points); \
                             {budget_words}",
                            count(n),
                            count(per_layer),
                            count(points)
                        ),
                    ));
                }
                total += points;
            }
            // Infill and skins: at most solid everywhere, a line per line width.
            let lines = layers * (width_mm / o.line_width).ceil();
            let points = 2.0 * lines;
            if !(points <= budget) {
                let (field, value) = if settings.machine.line_width.is_some() {
                    (Field::LineWidth, o.line_width)
                } else {
                    (Field::Units, units)
                };
                return Err(Error::invalid_owned(
                    field,
                    value,
                    format!(
                        "makes up to {} infill and skin lines ({} layers × a part {} mm wide / \
                         {} mm lines); {budget_words}",
                        count(lines),
                        count(layers),
                        len(width_mm),
                        len(o.line_width)
                    ),
                ));
            }
            total + points
        }
        ProcessOptions::Slm(o) => {
            let lines = layers * (width_mm / o.hatch_spacing).ceil();
            let pieces = o
                .stripe_width
                .map_or(1.0, |w| (width_mm / w).ceil().max(1.0));
            let points = 2.0 * lines * pieces + per_layer * layers;
            if !(points <= budget) {
                let m = &settings.machine;
                let (field, value, fix) = if m.hatch_stripes.is_some() && pieces > 1.0 {
                    (
                        Field::HatchStripes,
                        o.stripe_width.unwrap_or(Real::NAN),
                        format!("stripes wider than {} mm", len(width_mm)),
                    )
                } else if m.hatch_spacing.is_some() || settings.units.is_none() {
                    (
                        Field::HatchSpacing,
                        o.hatch_spacing,
                        format!(
                            "a hatch spacing of at least {} mm here",
                            at_least(2.0 * layers * width_mm * pieces / budget)
                        ),
                    )
                } else {
                    (Field::Units, units, String::from("check the units"))
                };
                return Err(Error::invalid_owned(
                    field,
                    value,
                    format!(
                        "makes about {} hatch lines ({} layers × a part {} mm wide / {} mm{}); \
                         {budget_words}: {fix}",
                        count(lines * pieces),
                        count(layers),
                        len(width_mm),
                        len(o.hatch_spacing),
                        if pieces > 1.0 {
                            format!(", cut into {} stripes", count(pieces))
                        } else {
                            String::new()
                        }
                    ),
                ));
            }
            points
        }
    };
    Ok(WorkEstimate {
        layers,
        contour_points,
        path_points,
    })
}

/// The part in mm against one line and the bed (FDM): refused before the slicing,
/// naming `--units` when given (else the line width or the bed).
fn check_fit(
    settings: &SliceSettings,
    part: &PartSize,
    units: Real,
    line_width: Real,
    bed: [Real; 2],
) -> Result<(), Error> {
    let [u, v] = part.across.map(|x| x * units);
    if u.max(v) < line_width {
        let (field, value) = if settings.units.is_none() && settings.machine.line_width.is_some() {
            (Field::LineWidth, line_width)
        } else {
            (Field::Units, units)
        };
        return Err(Error::invalid_owned(
            field,
            value,
            format!(
                "makes the part {} mm across at {} mm per input unit, narrower than one {} mm \
                 line: nothing to print (is the input in metres? then 1000)",
                len(u.max(v)),
                len(units),
                len(line_width)
            ),
        ));
    }
    let room = bed.map(|b| b - 2.0 * BED_MARGIN);
    if u > room[0] || v > room[1] {
        let (field, value) = if settings.units.is_some() || settings.machine.bed.is_none() {
            (Field::Units, units)
        } else {
            (Field::BedSize, bed[0].max(bed[1]))
        };
        return Err(Error::invalid_owned(
            field,
            value,
            format!(
                "makes the part {:.1} × {:.1} mm, which does not fit the {} × {} mm bed (less \
                 {BED_MARGIN} mm at each edge): check the units (--units) or give a larger \
                 bed (--bed-size)",
                u,
                v,
                len(bed[0]),
                len(bed[1])
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
#[path = "budget_tests.rs"]
mod tests;
