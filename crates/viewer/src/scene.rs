//! The document: what was loaded and computed, and the geometry the views draw from it.

use std::collections::HashMap;
use std::sync::Arc;

use mls_core::{MlsSurface, PointCloud, Real, Vec3};
use mls_slicer::{LayerFrame, LayerPlan, SliceResult, SurfaceSample, UniformStack};

use crate::source::Source;
use crate::state::{ColorMode, ViewOptions};

/// Per-layer figures for the plots (the seed's Fig. 12(b)), and the uniform comparison.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Analysis {
    /// Per layer: mid height, thickness d, angle θ (degrees) between the limiting sample's
    /// normal and the horizontal plane, and that sample's vertical curvature k. θ and k
    /// are NaN where no sample limited the layer (the thickness limit did).
    pub rows: Vec<LayerRow>,
    /// The thickest uniform stack whose cusp, measured on the surface as the adaptive
    /// layers' is, meets the same bound ([`mls_slicer::uniform_for_bound`]; `None` for a
    /// uniform plan or when no count up to 65 536 does).
    pub uniform: Option<UniformStack>,
}

/// One row of [`Analysis::rows`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LayerRow {
    /// Mid height of the layer.
    pub z: Real,
    /// Thickness.
    pub d: Real,
    /// Normal angle against the horizontal plane, degrees.
    pub theta: Real,
    /// Vertical curvature.
    pub k: Real,
}

impl Analysis {
    /// The figures of a slice: θ and k of each layer's limiting sample, and the uniform
    /// stack meeting the same measured bound (found by the caller:
    /// [`mls_slicer::Sliced::uniform_comparison`]).
    #[must_use]
    pub fn new(
        result: &SliceResult,
        plan: &LayerPlan,
        samples: &[(Vec3, SurfaceSample)],
        uniform: Option<UniformStack>,
    ) -> Self {
        let axis = result.axis;
        let rows = plan
            .layers
            .iter()
            .zip(&plan.diagnostics)
            .map(|(l, diag)| {
                let (theta, k) = diag.limiting_sample.and_then(|i| samples.get(i)).map_or(
                    (Real::NAN, Real::NAN),
                    |(_, s)| {
                        let n = s.normal.normalize_or_zero();
                        (
                            n.dot(axis).clamp(-1.0, 1.0).asin().to_degrees(),
                            s.vertical_curvature,
                        )
                    },
                );
                LayerRow {
                    z: 0.5 * (l.bottom + l.top),
                    d: l.thickness(),
                    theta,
                    k,
                }
            })
            .collect();
        Self { rows, uniform }
    }
}

/// What is loaded and computed. Replaced as a whole when a file is opened.
#[derive(Debug, Default)]
pub struct Document {
    /// Where it came from.
    pub source: Option<Source>,
    /// The input cloud (`None` for a loaded JSON result).
    pub cloud: Option<Arc<PointCloud>>,
    /// The MLS surface of the last slice, and the h parameter it was built for (`None`:
    /// automatic).
    pub surface: Option<(Arc<MlsSurface>, Option<Real>)>,
    /// The slice result (computed or loaded).
    pub result: Option<SliceResult>,
    /// Figures for the plots (computed results only).
    pub analysis: Option<Analysis>,
    /// The planning samples of the last slice.
    pub samples: Vec<(Vec3, SurfaceSample)>,
    /// The toolpaths of the last slice, when a process was chosen.
    pub toolpaths: Option<mls_slicer::Toolpaths>,
    /// Bumped whenever what the 3D view draws changes, so the GPU buffers are re-uploaded
    /// only then.
    pub generation: u64,
}

impl Document {
    /// The points to draw: the cloud's, or none.
    #[must_use]
    pub fn positions(&self) -> &[Vec3] {
        self.cloud.as_ref().map_or(&[], |c| c.positions.as_slice())
    }

    /// The normals to draw: the surface's oriented ones, else the cloud's, else none.
    #[must_use]
    pub fn normals(&self) -> Option<&[Vec3]> {
        if let Some((s, _)) = &self.surface {
            return Some(s.point_normals());
        }
        self.cloud.as_ref()?.normals.as_deref()
    }

    /// The build axis: the result's, else `fallback`.
    #[must_use]
    pub fn axis(&self, fallback: Vec3) -> Vec3 {
        self.result.as_ref().map_or(fallback, |r| r.axis)
    }

    /// The bounding box of everything drawn (points, else contour points).
    #[must_use]
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let mut it: Box<dyn Iterator<Item = Vec3>> = if self.positions().is_empty() {
            Box::new(
                self.result
                    .iter()
                    .flat_map(|r| &r.layers)
                    .flat_map(|l| &l.contours)
                    .flat_map(|c| c.points.iter().copied()),
            )
        } else {
            Box::new(self.positions().iter().copied())
        };
        let first = it.next()?;
        Some(it.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p))))
    }

    /// The vertical curvature at each input point, from the nearest planning sample (the
    /// samples are one per cube of about h; a point takes the sample in its cell or a
    /// neighbouring one). `None` before slicing.
    #[must_use]
    pub fn point_curvature(&self) -> Option<Vec<Option<f32>>> {
        let (surface, _) = self.surface.as_ref()?;
        if self.samples.is_empty() {
            return None;
        }
        let cell = surface.h();
        let key = |p: Vec3| mls_core::grid_cell(p, cell);
        let mut grid: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
        for (i, (p, _)) in self.samples.iter().enumerate() {
            grid.entry(key(*p)).or_default().push(i);
        }
        let out = self
            .positions()
            .iter()
            .map(|p| {
                let (x, y, z) = key(*p);
                let mut best: Option<(Real, usize)> = None;
                for dx in -1..=1 {
                    for dy in -1..=1 {
                        for dz in -1..=1 {
                            for &i in grid.get(&(x + dx, y + dy, z + dz)).into_iter().flatten() {
                                let d = self.samples[i].0.distance_squared(*p);
                                if best.is_none_or(|(b, _)| d < b) {
                                    best = Some((d, i));
                                }
                            }
                        }
                    }
                }
                #[allow(clippy::cast_possible_truncation)] // colours need no f64
                best.map(|(_, i)| self.samples[i].1.vertical_curvature as f32)
            })
            .collect();
        Some(out)
    }
}

/// A colour as RGB in [0, 1] (gamma space, as egui).
pub type Rgb = [f32; 3];

/// A perceptual colour map (viridis-like, 5 stops) at `t` in [0, 1].
#[must_use]
pub fn colormap(t: f32) -> Rgb {
    const STOPS: [Rgb; 5] = [
        [0.267, 0.005, 0.329],
        [0.230, 0.322, 0.546],
        [0.128, 0.567, 0.551],
        [0.369, 0.789, 0.383],
        [0.993, 0.906, 0.144],
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * 4.0;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // 0 ≤ x ≤ 4
    let i = (x.floor() as usize).min(3);
    #[allow(clippy::cast_precision_loss)]
    let f = x - i as f32;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    [
        a[0] + (b[0] - a[0]) * f,
        a[1] + (b[1] - a[1]) * f,
        a[2] + (b[2] - a[2]) * f,
    ]
}

/// A diverging map for curvature: blue (concave, k > 0) – light grey (flat) – red (convex).
#[must_use]
pub fn diverging(t: f32) -> Rgb {
    let t = if t.is_finite() {
        t.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let grey = [0.85, 0.85, 0.85];
    let end = if t < 0.0 {
        [0.80, 0.15, 0.15]
    } else {
        [0.15, 0.35, 0.85]
    };
    let f = t.abs();
    [
        grey[0] + (end[0] - grey[0]) * f,
        grey[1] + (end[1] - grey[1]) * f,
        grey[2] + (end[2] - grey[2]) * f,
    ]
}

/// The colour of layer `i` of `n` (the layer colours of the 3D view).
#[must_use]
pub fn layer_color(i: usize, n: usize) -> Rgb {
    #[allow(clippy::cast_precision_loss)] // layer counts are far below 2^24
    let t = if n > 1 {
        i as f32 / (n - 1) as f32
    } else {
        0.5
    };
    // A rainbow-ish hue sweep that stays readable on a dark background.
    let h = 0.66 * (1.0 - t);
    hsv(h, 0.75, 1.0)
}

fn hsv(h: f32, s: f32, v: f32) -> Rgb {
    let h6 = (h.rem_euclid(1.0)) * 6.0;
    let c = v * s;
    let x = c * (1.0 - ((h6 % 2.0) - 1.0).abs());
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // 0 ≤ h6 < 6
    let (r, g, b) = match h6 as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = v - c;
    [r + m, g + m, b + m]
}

/// Vertex data for the 3D view, relative to `origin` (so f32 keeps precision): points and
/// line segments, each vertex `[x, y, z, r, g, b]`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Geometry {
    /// The shift subtracted from every position.
    pub origin: Vec3,
    /// Point vertices.
    pub points: Vec<[f32; 6]>,
    /// Line vertices, two per segment.
    pub lines: Vec<[f32; 6]>,
}

impl Geometry {
    /// Builds what the 3D view draws from the document and the display options.
    #[must_use]
    pub fn build(doc: &Document, view: &ViewOptions, axis_fallback: Vec3) -> Self {
        let Some((lo, hi)) = doc.bounds() else {
            return Self::default();
        };
        let origin = 0.5 * (lo + hi);
        let diag = (hi - lo).length().max(1e-12);
        let axis = doc.axis(axis_fallback);
        #[allow(clippy::cast_possible_truncation)] // drawing needs no f64
        let rel = |p: Vec3, c: Rgb| {
            let q = p - origin;
            [q.x as f32, q.y as f32, q.z as f32, c[0], c[1], c[2]]
        };
        let mut g = Self {
            origin,
            ..Self::default()
        };
        let positions = doc.positions();
        if view.points {
            let (hmin, hmax) = (
                lo.dot(axis).min(hi.dot(axis)),
                lo.dot(axis).max(hi.dot(axis)),
            );
            let curv = match view.color {
                ColorMode::Curvature => doc.point_curvature(),
                ColorMode::Height => None,
            };
            // Curvature scale: the 95th percentile of |k|, so a few noisy values do not
            // wash the picture out.
            let scale = curv.as_ref().map(|c| {
                let mut a: Vec<f32> = c.iter().flatten().map(|k| k.abs()).collect();
                a.sort_by(f32::total_cmp);
                #[allow(
                    clippy::cast_possible_truncation,
                    clippy::cast_sign_loss,
                    clippy::cast_precision_loss
                )]
                let i = ((a.len() as f32) * 0.95) as usize;
                a.get(i.min(a.len().saturating_sub(1)))
                    .copied()
                    .unwrap_or(1.0)
                    .max(1e-12)
            });
            g.points = positions
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    let color = match (&curv, scale) {
                        (Some(c), Some(s)) => c
                            .get(i)
                            .copied()
                            .flatten()
                            .map_or([0.45, 0.45, 0.45], |k| diverging(k / s)),
                        _ => {
                            #[allow(clippy::cast_possible_truncation)]
                            let t = ((p.dot(axis) - hmin) / (hmax - hmin).max(1e-12)) as f32;
                            colormap(t)
                        }
                    };
                    rel(*p, color)
                })
                .collect();
        }
        if view.normals
            && let Some(normals) = doc.normals()
        {
            // At most 5 000 normals, evenly spread, 3% of the diagonal long, dark at the
            // foot and light at the tip so the direction reads.
            let step = positions.len().div_ceil(5_000).max(1);
            let len = 0.03 * diag;
            for (p, n) in positions.iter().zip(normals).step_by(step) {
                g.lines.push(rel(*p, [0.2, 0.2, 0.25]));
                g.lines.push(rel(*p + *n * len, [0.85, 0.95, 1.0]));
            }
        }
        if let Some(result) = &doc.result {
            let n = result.layers.len();
            let frame = LayerFrame::from_axis(result.axis);
            if view.planes {
                // Each slicing plane as a rectangle over the bounding box.
                let corners = bbox_corners(lo, hi);
                let (mut umin, mut umax, mut vmin, mut vmax) = (
                    Real::INFINITY,
                    Real::NEG_INFINITY,
                    Real::INFINITY,
                    Real::NEG_INFINITY,
                );
                for c in corners {
                    let [u, v] = frame.to_layer(c);
                    umin = umin.min(u);
                    umax = umax.max(u);
                    vmin = vmin.min(v);
                    vmax = vmax.max(v);
                }
                for layer in &result.layers {
                    let h = layer.slice_height;
                    let quad = [
                        frame.to_world([umin, vmin], h),
                        frame.to_world([umax, vmin], h),
                        frame.to_world([umax, vmax], h),
                        frame.to_world([umin, vmax], h),
                    ];
                    let c = [0.35, 0.35, 0.4];
                    for k in 0..4 {
                        g.lines.push(rel(quad[k], c));
                        g.lines.push(rel(quad[(k + 1) % 4], c));
                    }
                }
            }
            if view.contours {
                for layer in &result.layers {
                    let c = layer_color(layer.index, n);
                    for contour in &layer.contours {
                        let pts = &contour.points;
                        for w in pts.windows(2) {
                            g.lines.push(rel(w[0], c));
                            g.lines.push(rel(w[1], c));
                        }
                        if contour.closed
                            && let (Some(first), Some(last)) = (pts.first(), pts.last())
                        {
                            g.lines.push(rel(*last, c));
                            g.lines.push(rel(*first, c));
                        }
                    }
                }
            }
            if view.overhangs
                && let Some(tp) = &doc.toolpaths
            {
                // Each overhang ring at its layer's bottom, in the input's units.
                let mm = tp.units_mm.max(1e-300);
                let c = [1.0, 0.25, 0.85];
                for layer in &tp.layers {
                    let h = tp.base + layer.bottom / mm;
                    for ring in &layer.overhang {
                        let world = |p: &[Real; 2]| frame.to_world([p[0] / mm, p[1] / mm], h);
                        for (k, p) in ring.iter().enumerate() {
                            let q = &ring[(k + 1) % ring.len()];
                            g.lines.push(rel(world(p), c));
                            g.lines.push(rel(world(q), c));
                        }
                    }
                }
            }
        }
        g
    }
}

fn bbox_corners(lo: Vec3, hi: Vec3) -> [Vec3; 8] {
    let mut out = [lo; 8];
    for (i, c) in out.iter_mut().enumerate() {
        *c = Vec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colour_maps_stay_in_range_and_vary() {
        for i in 0..=20 {
            #[allow(clippy::cast_precision_loss)]
            let t = i as f32 / 20.0;
            for c in [colormap(t), diverging(2.0 * t - 1.0), layer_color(i, 21)] {
                assert!(c.iter().all(|x| (0.0..=1.0).contains(x)), "{c:?}");
            }
        }
        assert_ne!(colormap(0.0), colormap(1.0));
        assert_ne!(diverging(-1.0), diverging(1.0));
        assert_ne!(layer_color(0, 10), layer_color(9, 10));
        assert_eq!(colormap(f32::NAN), colormap(0.0));
    }

    #[test]
    fn geometry_of_a_cloud_is_centred_and_coloured_by_height() {
        let cloud = PointCloud::new(vec![Vec3::new(0.0, 0.0, 0.0), Vec3::new(2.0, 2.0, 2.0)]);
        let doc = Document {
            cloud: Some(Arc::new(cloud)),
            ..Document::default()
        };
        let g = Geometry::build(&doc, &ViewOptions::default(), Vec3::Z);
        assert_eq!(g.origin, Vec3::splat(1.0));
        assert_eq!(g.points.len(), 2);
        assert_eq!(&g.points[0][..3], &[-1.0, -1.0, -1.0]);
        assert_eq!(&g.points[0][3..], &colormap(0.0));
        assert_eq!(&g.points[1][3..], &colormap(1.0));
        assert!(g.lines.is_empty());
    }
}
