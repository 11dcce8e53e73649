//! Measurements against exact geometry, shared by the accuracy tests and the `accuracy`
//! example (which includes this file with `#[path]`).
//!
//! - [`Nominal`]: a surface of revolution around z (the sphere is one too) with its exact
//!   distance, sections and the cusp of a vertical layer wall against it.
//! - [`optimum_layers`]: the fewest layers any stack can have when every layer must be
//!   no thicker than the admissible thickness of the exact geometry inside it.
//! - [`chord_error_independent`]: the chord error of a contour, measured by projecting
//!   points of each segment onto the MLS section (not the marcher's estimate).
//! - [`Mesh`]: an ASCII PLY triangle mesh with exact point-to-triangle distance over a grid.

use std::f64::consts::PI;
use std::path::Path;

use mls_core::glam::DVec2;
use mls_core::synth::{ProfileSegment, RevolvedShape};
use mls_core::{MlsSurface, Real, Vec3};
use slicer_cli::{
    Containment, ContourOptions, CutAt, LayerFrame, PlanOptions, PlannedLayer, Seed, SliceContours,
    SliceResult, fewest_layers, max_thickness, seeds_near, trace_slice,
};

/// The unit-free sphere of radius `r` around the origin, as a profile arc.
pub fn sphere_shape(r: Real) -> RevolvedShape {
    let arc = ProfileSegment::Arc {
        centre: DVec2::ZERO,
        radius: r,
        start_angle: -PI / 2.0,
        sweep: PI,
    };
    RevolvedShape::from_segments(vec![arc], false).unwrap()
}

/// A revolved nominal shape with a dense polyline of its profile for section queries.
pub struct Nominal {
    /// The exact shape.
    pub shape: RevolvedShape,
    /// (arc length, profile point) at dense even steps.
    polyline: Vec<(Real, DVec2)>,
}

/// Largest deviation of a wall from the nominal surface on each side.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Deviation {
    /// Wall outside the nominal part (excess material).
    pub excess: Real,
    /// Wall inside the nominal part (missing material).
    pub deficit: Real,
}

impl Deviation {
    /// The cusp: the larger side.
    pub fn cusp(&self) -> Real {
        self.excess.max(self.deficit)
    }

    /// Side-wise maximum.
    pub fn max(self, o: Self) -> Self {
        Self {
            excess: self.excess.max(o.excess),
            deficit: self.deficit.max(o.deficit),
        }
    }
}

impl Nominal {
    /// Wraps a shape; the polyline has `4096` points per unit of profile length (at least
    /// 20 000).
    pub fn new(shape: RevolvedShape) -> Self {
        let len = shape.profile_length();
        let n = ((4096.0 * len) as usize).max(20_000);
        let polyline = (0..=n)
            .map(|i| {
                let s = len * i as Real / n as Real;
                (s, shape.frame(s).point)
            })
            .collect();
        Self { shape, polyline }
    }

    /// Unsigned distance of a 3D point to the surface.
    pub fn distance(&self, p: Vec3) -> Real {
        self.shape.distance(p)
    }

    /// The radii at which the profile crosses height `z` (the nominal section's circles).
    pub fn crossings(&self, z: Real) -> Vec<Real> {
        let mut out = Vec::new();
        for w in self.polyline.windows(2) {
            let ((s0, p0), (s1, p1)) = (w[0], w[1]);
            let (f0, f1) = (p0.y - z, p1.y - z);
            if f0 == 0.0 && f1 == 0.0 {
                continue; // a horizontal face at exactly this height: no wall crossing
            }
            if (f0 < 0.0) == (f1 < 0.0) && f1 != 0.0 {
                continue;
            }
            if f1 == 0.0 {
                // Counted once, by the window it starts.
                continue;
            }
            let (mut a, mut b, mut fa) = (s0, s1, f0);
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                let fm = self.shape.frame(m).point.y - z;
                if (fm < 0.0) == (fa < 0.0) {
                    a = m;
                    fa = fm;
                } else {
                    b = m;
                }
            }
            out.push(self.shape.frame(0.5 * (a + b)).point.x);
        }
        out
    }

    /// The deviation of the vertical wall at radius `rho` from `bottom` to `top` from the
    /// nominal surface: the largest signed distance of a wall point on each side (129
    /// evenly spaced wall points, then a golden-section refinement around each side's
    /// largest sample).
    pub fn wall(&self, rho: Real, bottom: Real, top: Real) -> Deviation {
        let f = |z: Real| self.shape.signed_distance(Vec3::new(rho, 0.0, z));
        const N: usize = 128;
        let zs: Vec<Real> = (0..=N)
            .map(|i| bottom + (top - bottom) * i as Real / N as Real)
            .collect();
        let vals: Vec<Real> = zs.iter().map(|&z| f(z)).collect();
        let refine = |sign: Real| -> Real {
            let (i, &v) = vals
                .iter()
                .enumerate()
                .max_by(|a, b| (sign * a.1).total_cmp(&(sign * b.1)))
                .unwrap();
            let mut best = sign * v;
            let (mut a, mut b) = (zs[i.saturating_sub(1)], zs[(i + 1).min(N)]);
            let g = 0.618_033_988_749_895;
            for _ in 0..40 {
                let c = b - g * (b - a);
                let d = a + g * (b - a);
                let (fc, fd) = (sign * f(c), sign * f(d));
                best = best.max(fc).max(fd);
                if fc > fd {
                    b = d;
                } else {
                    a = c;
                }
            }
            best.max(0.0)
        };
        Deviation {
            excess: refine(1.0),
            deficit: refine(-1.0),
        }
    }

    /// The worst wall deviation of a stack whose contour points are the given result's:
    /// for each layer and each contour point, the wall at the point's radius over the
    /// layer. Also the largest distance of a contour point to the nominal surface, and the
    /// height of that point.
    pub fn stack_at_contours(&self, result: &SliceResult) -> (Deviation, Real, Real) {
        let mut dev = Deviation::default();
        let mut own: Real = 0.0;
        let mut own_z = Real::NAN;
        for layer in &result.layers {
            for c in &layer.contours {
                for p in &c.points {
                    let rho = p.x.hypot(p.y);
                    dev = dev.max(self.wall(rho, layer.bottom, layer.top));
                    let d = self.distance(*p);
                    if d > own {
                        own = d;
                        own_z = p.z;
                    }
                }
            }
        }
        (dev, own, own_z)
    }

    /// The worst wall deviation of a stack cut through the *nominal* surface: each layer's
    /// nominal section at its slice height, walls over the layer.
    pub fn stack_nominal(&self, layers: &[PlannedLayer]) -> Deviation {
        let mut dev = Deviation::default();
        for l in layers {
            for rho in self.crossings(l.slice_height) {
                dev = dev.max(self.wall(rho, l.bottom, l.top));
            }
        }
        dev
    }
}

/// The layer limits the CLI uses by default: `[δ/4, min(25 δ, H/8)]`.
pub fn cli_layer_limits(cusp: Real, height: Real) -> (Real, Real) {
    let lo = 0.25 * cusp;
    (lo, (25.0 * cusp).min(height / 8.0).max(lo))
}

/// The fewest layers any stack over the nominal height range can have when no layer is
/// thicker than the admissible thickness of any profile point inside it.
///
/// The profile is sampled at even arc-length steps (`4096` per unit, at least 20 000
/// points; the polyline of [`Nominal`]); each point's admissible thickness is
/// [`max_thickness`] from its exact normal z-component and exact meridian (= vertical)
/// curvature, with the cut its facing asks for under `opts.containment` (as the planner
/// does), clamped to the layer limits. Heights are binned on a grid of `resolution` steps
/// (minimum per bin), and [`fewest_layers`] stacks greedily (optimal for such a bound).
pub fn optimum_layers(nominal: &Nominal, opts: &PlanOptions, resolution: usize) -> usize {
    let (_, lo, hi) = nominal.shape.extent();
    let dz = (hi - lo) / resolution as Real;
    let mut bins = vec![opts.layer_max; resolution + 1];
    for &(s, _) in &nominal.polyline {
        let f = nominal.shape.frame(s);
        let nz = f.normal.y;
        let cut = CutAt::for_containment(opts.containment, nz);
        let d = max_thickness(nz, f.meridian_curvature, opts.cusp, Containment::Mid, cut)
            .clamp(opts.layer_min, opts.layer_max);
        let i = (((f.point.y - lo) / dz).round() as usize).min(resolution);
        bins[i] = bins[i].min(d);
    }
    fewest_layers(
        |z| bins[(((z - lo) / dz).round() as usize).min(resolution)],
        (lo, hi),
        resolution,
    )
    .unwrap()
}

/// Seeds from a surface's input points, sorted by height along `axis` (as the pipeline
/// makes them).
pub fn cloud_seeds(surface: &MlsSurface, axis: Vec3) -> Vec<Seed> {
    slicer_cli::surface_seeds(surface, axis)
}

/// All contours of the horizontal plane `z = height`, traced with chord bound `chord`.
pub fn slice_z(surface: &MlsSurface, height: Real, chord: Real) -> SliceContours {
    let frame = LayerFrame::from_axis(Vec3::Z);
    let seeds = cloud_seeds(surface, Vec3::Z);
    let copts = ContourOptions::new(chord);
    let near = seeds_near(&seeds, height, copts.seed_band_for(surface));
    trace_slice(surface, frame, height, &near, &copts)
}

/// Largest ‖ψ(p) − p‖ over the points whose projection succeeds, and the number of
/// points whose projection fails (no valid surface point: too little data near p).
pub fn mls_residual(surface: &MlsSurface, points: &[Vec3]) -> (Real, usize) {
    let mut worst: Real = 0.0;
    let mut failed = 0;
    for p in points {
        match surface.project(*p) {
            Ok(q) => worst = worst.max(q.point.distance(*p)),
            Err(_) => failed += 1,
        }
    }
    (worst, failed)
}

/// The fewest layers for the planner's own surface samples: each sample's admissible
/// thickness as in [`optimum_layers`] (from its MLS normal and vertical curvature), binned
/// on `resolution` steps of `range`, stacked by [`fewest_layers`].
pub fn optimum_for_samples(
    samples: &[slicer_cli::SurfaceSample],
    range: (Real, Real),
    opts: &PlanOptions,
    resolution: usize,
) -> usize {
    let (lo, hi) = range;
    let dz = (hi - lo) / resolution as Real;
    let mut bins = vec![opts.layer_max; resolution + 1];
    for s in samples {
        let nz = s.normal.normalize().z;
        let cut = CutAt::for_containment(opts.containment, nz);
        let d = max_thickness(nz, s.vertical_curvature, opts.cusp, Containment::Mid, cut)
            .clamp(opts.layer_min, opts.layer_max);
        let i = (((s.height - lo) / dz).round().max(0.0) as usize).min(resolution);
        bins[i] = bins[i].min(d);
    }
    fewest_layers(
        |z| bins[(((z - lo) / dz).round().max(0.0) as usize).min(resolution)],
        range,
        resolution,
    )
    .unwrap()
}

/// The chord error of a contour in the plane `axis · x = height`, measured independently:
/// 10 points evenly inside each segment (and the closing one of a closed contour), each
/// moved to the MLS section by a safeguarded Newton root of g along the in-plane gradient
/// direction at the point; the error is the length of that move (an upper bound of the
/// in-plane distance to the section). ∞ where no root is found within 10 × `chord`.
pub fn chord_error_independent(
    surface: &MlsSurface,
    points: &[Vec3],
    closed: bool,
    axis: Vec3,
    chord: Real,
) -> Real {
    let n = points.len();
    let segments = if closed { n } else { n.saturating_sub(1) };
    let mut worst: Real = 0.0;
    for i in 0..segments {
        let (a, b) = (points[i], points[(i + 1) % n]);
        for k in 1..=10 {
            let x = a.lerp(b, k as Real / 11.0);
            worst = worst.max(in_plane_root_distance(surface, x, axis, 10.0 * chord));
        }
    }
    worst
}

/// Distance from `x` to the root of g on the line through `x` along the in-plane gradient.
fn in_plane_root_distance(surface: &MlsSurface, x: Vec3, axis: Vec3, reach: Real) -> Real {
    let Ok(mls_core::FieldGradient { gradient: grad, .. }) = surface.gradient(x) else {
        return Real::INFINITY;
    };
    let d = (grad - axis * grad.dot(axis)).normalize_or_zero();
    if d == Vec3::ZERO {
        return Real::INFINITY;
    }
    let g = |t: Real| surface.implicit(x + d * t).map_or(Real::NAN, |v| v.g);
    let g0 = g(0.0);
    if g0 == 0.0 {
        return 0.0;
    }
    // Widen symmetric brackets until g changes sign; bisect every side that does and keep
    // the nearest root.
    let mut prev = [0.0, 0.0];
    let mut step = reach / 64.0;
    while step <= reach * (1.0 + 1e-9) {
        let mut found: Option<Real> = None;
        for (side, t) in [(0usize, step), (1, -step)] {
            let gt = g(t);
            if gt.is_finite() && gt != 0.0 && gt.signum() != g0.signum() {
                let (mut a, mut b) = (prev[side], t);
                for _ in 0..200 {
                    let m = 0.5 * (a + b);
                    let gm = g(m);
                    if gm.signum() == g0.signum() {
                        a = m;
                    } else {
                        b = m;
                    }
                    if (b - a).abs() <= 1e-15 * (1.0 + a.abs()) {
                        break;
                    }
                }
                let root = (0.5 * (a + b)).abs();
                found = Some(found.map_or(root, |f| f.min(root)));
            } else if gt == 0.0 {
                found = Some(found.map_or(t.abs(), |f| f.min(t.abs())));
            }
            prev[side] = t;
        }
        if let Some(f) = found {
            return f;
        }
        step *= 2.0;
    }
    Real::INFINITY
}

/// An ASCII PLY triangle mesh with a uniform grid over the triangles' bounding boxes.
pub struct Mesh {
    tris: Vec<[Vec3; 3]>,
    origin: Vec3,
    cell: Real,
    dims: [usize; 3],
    cells: Vec<Vec<u32>>,
}

impl Mesh {
    /// Reads an ASCII PLY mesh ([`read_ascii_triangles`]) and indexes it.
    pub fn read_ascii_ply(path: &Path) -> Self {
        Self::new(read_ascii_triangles(path))
    }

    /// Builds the grid: cell about twice the mean edge length.
    pub fn new(tris: Vec<[Vec3; 3]>) -> Self {
        let mut lo = Vec3::splat(Real::INFINITY);
        let mut hi = Vec3::splat(Real::NEG_INFINITY);
        let mut edge = 0.0;
        for t in &tris {
            for p in t {
                lo = lo.min(*p);
                hi = hi.max(*p);
            }
            edge += t[0].distance(t[1]) + t[1].distance(t[2]) + t[2].distance(t[0]);
        }
        let cell = 2.0 * edge / (3.0 * tris.len().max(1) as Real);
        let origin = lo - Vec3::splat(cell);
        let size = hi - origin + Vec3::splat(cell);
        let dims = [
            (size.x / cell).ceil() as usize + 1,
            (size.y / cell).ceil() as usize + 1,
            (size.z / cell).ceil() as usize + 1,
        ];
        let mut cells = vec![Vec::new(); dims[0] * dims[1] * dims[2]];
        let mut mesh = Self {
            tris: Vec::new(),
            origin,
            cell,
            dims,
            cells: Vec::new(),
        };
        for (i, t) in tris.iter().enumerate() {
            let a = mesh.key(t[0].min(t[1]).min(t[2]));
            let b = mesh.key(t[0].max(t[1]).max(t[2]));
            for x in a[0]..=b[0] {
                for y in a[1]..=b[1] {
                    for z in a[2]..=b[2] {
                        cells[(x * dims[1] + y) * dims[2] + z].push(i as u32);
                    }
                }
            }
        }
        mesh.tris = tris;
        mesh.cells = cells;
        mesh
    }

    /// Triangle count.
    pub fn len(&self) -> usize {
        self.tris.len()
    }

    fn key(&self, p: Vec3) -> [usize; 3] {
        let q = (p - self.origin) / self.cell;
        [
            (q.x.floor().max(0.0) as usize).min(self.dims[0] - 1),
            (q.y.floor().max(0.0) as usize).min(self.dims[1] - 1),
            (q.z.floor().max(0.0) as usize).min(self.dims[2] - 1),
        ]
    }

    /// Exact distance from `p` to the nearest triangle: cubes of cells of growing radius
    /// around p's cell until the best distance is within the searched cube.
    pub fn distance(&self, p: Vec3) -> Real {
        self.distance_within(p, Real::INFINITY)
    }

    /// [`Mesh::distance`] when it is at most about `cap`; beyond, some value ≥ `cap` (the
    /// search stops there: far points would otherwise visit most of the grid).
    pub fn distance_within(&self, p: Vec3, cap: Real) -> Real {
        let c = self.key(p);
        let inside = self.origin.cmple(p).all()
            && p.cmplt(
                self.origin
                    + Vec3::new(
                        self.dims[0] as Real,
                        self.dims[1] as Real,
                        self.dims[2] as Real,
                    ) * self.cell,
            )
            .all();
        let mut max_r = self.dims[0].max(self.dims[1]).max(self.dims[2]);
        if cap.is_finite() {
            max_r = max_r.min((cap / self.cell).ceil() as usize + 1);
        }
        let mut best = Real::INFINITY;
        for r in 0..=max_r {
            let r = r as isize;
            for x in -r..=r {
                for y in -r..=r {
                    for z in -r..=r {
                        if x.abs().max(y.abs()).max(z.abs()) != r {
                            continue; // only the shell
                        }
                        let (i, j, k) = (c[0] as isize + x, c[1] as isize + y, c[2] as isize + z);
                        if i < 0
                            || j < 0
                            || k < 0
                            || i as usize >= self.dims[0]
                            || j as usize >= self.dims[1]
                            || k as usize >= self.dims[2]
                        {
                            continue;
                        }
                        let idx =
                            (i as usize * self.dims[1] + j as usize) * self.dims[2] + k as usize;
                        for &t in &self.cells[idx] {
                            let t = &self.tris[t as usize];
                            best = best.min(point_triangle_distance(p, t[0], t[1], t[2]));
                        }
                    }
                }
            }
            if inside && best <= r as Real * self.cell {
                return best;
            }
        }
        best
    }
}

/// Exact distance from `p` to the triangle `abc` (Ericson, Real-Time Collision Detection
/// §5.1.5: the closest point by Voronoi regions).
pub fn point_triangle_distance(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Real {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return p.distance(a);
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return p.distance(b);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return p.distance(a + ab * v);
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return p.distance(c);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return p.distance(a + ac * w);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return p.distance(b + (c - b) * w);
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    p.distance(a + ab * v + ac * w)
}

/// Heights (along y) of the bunny mesh's boundary loops: the scan's holes.
pub const BUNNY_HOLE_BANDS: [(Real, Real); 2] = [(0.033, 0.0396), (0.0558, 0.0592)];

/// The bunny reconstruction, if present.
pub fn bunny_path() -> Option<std::path::PathBuf> {
    let p = std::path::PathBuf::from(
        "/work/shared/data/real/stanford_bunny/reconstruction/bun_zipper.ply",
    );
    p.exists().then_some(p)
}

/// Nearest-rank quantile of a sorted slice.
pub fn quantile(sorted: &[Real], q: Real) -> Real {
    if sorted.is_empty() {
        return Real::NAN;
    }
    let i = ((q * sorted.len() as Real).ceil() as usize).clamp(1, sorted.len()) - 1;
    sorted[i]
}

/// `bun.conf` with every quaternion conjugated (scan paths made absolute): what the
/// reader would give with the other convention, R(q)·p + t.
#[allow(clippy::unwrap_used)] // a test helper: a bad file fails the test
pub fn write_conjugated_conf(conf: &Path, out: &Path) {
    let dir = conf.parent().unwrap();
    let text: String = std::fs::read_to_string(conf)
        .unwrap()
        .lines()
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            if w.first() != Some(&"bmesh") {
                return format!("{l}\n");
            }
            let neg = |s: &str| -s.parse::<Real>().unwrap();
            format!(
                "bmesh {} {} {} {} {} {} {} {}\n",
                dir.join(w[1]).display(),
                w[2],
                w[3],
                w[4],
                neg(w[5]),
                neg(w[6]),
                neg(w[7]),
                w[8]
            )
        })
        .collect();
    std::fs::write(out, text).unwrap();
}

/// The triangles of an ASCII PLY mesh: `element vertex N` (x y z first), `element face M`
/// (`3 i j k` lines).
#[allow(clippy::unwrap_used)] // a test helper: a bad file fails the test
pub fn read_ascii_triangles(path: &Path) -> Vec<[Vec3; 3]> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let (mut nv, mut nf) = (0usize, 0usize);
    for line in lines.by_ref() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.as_slice() {
            ["element", "vertex", n] => nv = n.parse().unwrap(),
            ["element", "face", n] => nf = n.parse().unwrap(),
            ["end_header"] => break,
            _ => {}
        }
    }
    let verts: Vec<Vec3> = lines
        .by_ref()
        .take(nv)
        .map(|l| {
            let v: Vec<Real> = l
                .split_whitespace()
                .take(3)
                .map(|x| x.parse().unwrap())
                .collect();
            Vec3::new(v[0], v[1], v[2])
        })
        .collect();
    lines
        .take(nf)
        .filter_map(|l| {
            let v: Vec<usize> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            (v.first() == Some(&3)).then(|| [verts[v[1]], verts[v[2]], verts[v[3]]])
        })
        .collect()
}
