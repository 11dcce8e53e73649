//! The surface's lowest and highest points along the axis, found by climbing: the planning
//! samples are input points moved onto the surface, and the highest of them is seldom the
//! surface's highest point (an ear tip's top input point projects 0.44 mm below it, and
//! the surface's top lies beside it). A process that builds the part needs its first
//! layer to start at the lowest point (the G-code's z = 0) and its last to end at the
//! highest.

use super::*;

/// Samples climbed from at each end: the highest (lowest) planning samples.
pub(crate) const CLIMB_STARTS: usize = 16;

/// Most accepted steps of one climb.
const CLIMB_STEPS: usize = 200;

/// A climb ends when the step it tries is shorter than this share of h.
const CLIMB_MIN_STEP: Real = 1e-6;

/// The surface's extreme heights along the axis as found by [`extremes`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Extremes {
    /// The lowest height reached, and the surface point there.
    pub lowest: (Real, Vec3),
    /// The highest height reached, and the surface point there.
    pub highest: (Real, Vec3),
}

/// The extreme heights of `surface` along the unit `axis`, climbing from the
/// [`CLIMB_STARTS`] highest and lowest of `samples` (surface points with their heights):
/// each start is moved up (down) the surface by a line search along the axis's tangent
/// component, every trial point projected back onto the surface and kept only where the
/// field is a valid root (and, with `edge`, within the data), until the tangent component
/// vanishes or no step gains height. Never worse than the samples themselves: `None`
/// only without samples. (A start that is itself outside the data by `edge` climbs
/// nowhere: the samples' own height stands.)
pub(crate) fn extremes(
    surface: &MlsSurface,
    axis: Vec3,
    samples: &[(Vec3, SurfaceSample)],
    edge: Option<&mls_core::DataEdge>,
) -> Option<Extremes> {
    let mut order: Vec<usize> = (0..samples.len()).collect();
    order.sort_by(|&a, &b| samples[a].1.height.total_cmp(&samples[b].1.height));
    let lowest = order.first()?;
    let highest = order.last()?;
    let mut out = Extremes {
        lowest: (samples[*lowest].1.height, samples[*lowest].0),
        highest: (samples[*highest].1.height, samples[*highest].0),
    };
    let starts = |from_top: bool| -> Vec<Vec3> {
        let take = order.len().min(CLIMB_STARTS);
        let picked: Vec<usize> = if from_top {
            order.iter().rev().take(take).copied().collect()
        } else {
            order.iter().take(take).copied().collect()
        };
        picked.into_iter().map(|i| samples[i].0).collect()
    };
    // Each climb is a pure function of its start: in parallel, reduced in start order.
    let up: Vec<Option<Vec3>> = starts(true)
        .into_par_iter()
        .map(|x| climb(surface, axis, x, edge))
        .collect();
    for p in up.into_iter().flatten() {
        let z = p.dot(axis);
        if z > out.highest.0 {
            out.highest = (z, p);
        }
    }
    let down: Vec<Option<Vec3>> = starts(false)
        .into_par_iter()
        .map(|x| climb(surface, -axis, x, edge))
        .collect();
    for p in down.into_iter().flatten() {
        let z = p.dot(axis);
        if z < out.lowest.0 {
            out.lowest = (z, p);
        }
    }
    Some(out)
}

/// A valid surface point near `x` (its projection, a valid root, within the data with
/// `edge`), and the unit surface normal there.
fn on_surface(
    surface: &MlsSurface,
    x: Vec3,
    edge: Option<&mls_core::DataEdge>,
) -> Option<(Vec3, Vec3)> {
    let p = surface.project(x).ok()?.point;
    let s = surface.gradient(p).ok()?;
    if !surface.is_valid_gradient_root(&s) {
        return None;
    }
    let len = s.gradient.length();
    if !(len > 0.0 && len.is_finite() && p.is_finite()) {
        return None;
    }
    let normal = s.gradient / len;
    if let Some(edge) = edge
        && !surface.is_within_data(p, normal, edge)
    {
        return None;
    }
    Some((p, normal))
}

/// The highest point along `up` reached from the surface point near `start`: steps along
/// the tangent component of `up`, doubled after a gain and halved after a loss.
fn climb(
    surface: &MlsSurface,
    up: Vec3,
    start: Vec3,
    edge: Option<&mls_core::DataEdge>,
) -> Option<Vec3> {
    let h = surface.h();
    let (mut x, mut normal) = on_surface(surface, start, edge)?;
    let mut step = 0.25 * h;
    let mut accepted = 0;
    while accepted < CLIMB_STEPS && step > CLIMB_MIN_STEP * h {
        let tangent = up - normal * up.dot(normal);
        let len = tangent.length();
        if !(len > 1e-12) {
            break;
        }
        let trial = on_surface(surface, x + tangent * (step / len), edge);
        match trial {
            Some((y, n)) if y.dot(up) > x.dot(up) => {
                x = y;
                normal = n;
                accepted += 1;
                step = (2.0 * step).min(h);
            }
            _ => step *= 0.5,
        }
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use mls_core::{SurfaceOptions, synth};

    use super::*;

    #[test]
    fn a_sphere_is_climbed_to_its_poles() {
        let cloud = synth::sphere(1500, 1.0, synth::Sampling::Random(7));
        let surface = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.15)).unwrap();
        let axis = Vec3::new(0.3, 0.2, 1.0).normalize();
        // Only samples well away from the poles: the climb must find them.
        let samples: Vec<(Vec3, SurfaceSample)> = surface
            .positions()
            .iter()
            .filter(|p| p.dot(axis).abs() < 0.8)
            .map(|&p| {
                (
                    p,
                    SurfaceSample {
                        height: p.dot(axis),
                        normal: p.normalize(),
                        vertical_curvature: -1.0,
                    },
                )
            })
            .collect();
        let e = extremes(&surface, axis, &samples, None).unwrap();
        // The APSS sphere of radius 1 (within its fit error).
        assert!((e.highest.0 - 1.0).abs() < 2e-3, "{:?}", e.highest);
        assert!((e.lowest.0 + 1.0).abs() < 2e-3, "{:?}", e.lowest);
        assert!(e.highest.1.normalize().dot(axis) > 0.999);
    }

    #[test]
    fn no_samples_no_extremes() {
        let cloud = synth::sphere(500, 1.0, synth::Sampling::QuasiUniform);
        let surface = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.2)).unwrap();
        assert!(extremes(&surface, Vec3::Z, &[], None).is_none());
    }
}
