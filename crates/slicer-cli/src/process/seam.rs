//! Seams: where each closed outer wall starts (and ends), as PrusaSlicer's
//! `seam_position` chooses it, and the loops inside it entered there too.
//!
//! - [`Seam::Aligned`] (the default): the point of the loop nearest to the seam of the
//!   layer below (its nearest outer loop's, if within [`SEAM_FOLLOW`]), moved to a concave
//!   corner of the wall within [`SEAM_SNAP`] if there is one (the seam hides there); a loop
//!   with no seam below starts at its sharpest concave corner, or else at its rear. The
//!   seams of consecutive layers line up, one after another, in a sequential pass over the
//!   layers (after the parallel stage): the same for any number of threads.
//! - [`Seam::Nearest`]: where the travel order entered the loop (its vertex nearest to the
//!   nozzle).
//! - [`Seam::Rear`]: the loop's rearmost point (largest v, the printer's +Y).
//! - [`Seam::Random`]: a point chosen by a hash of the layer and the loop (the same every
//!   run).
//!
//! The walls of an island are consecutive closed loops in a layer's paths (inner walls,
//! then the outer ones, [`super::order`]); each inner loop is entered at its vertex nearest
//! to the island's nearest outer seam, so the travel to the outer wall is short. The paths
//! after them (skin, fill) are then ordered again from where the nozzle now ends.

use mls_core::Real;
use serde::{Deserialize, Serialize};

use super::toolpath::{PathRole, Toolpath, Toolpaths};
use super::travel::{entered, entry};
use crate::polygon::{Point2, distance};

/// Where the closed outer walls start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Seam {
    /// In line with the layer below, in a concave corner where there is one
    /// (PrusaSlicer's `aligned`).
    #[default]
    Aligned,
    /// Nearest to where the nozzle is.
    Nearest,
    /// At the rear (largest v).
    Rear,
    /// At a point chosen by a hash of the layer and the loop.
    Random,
}

/// A seam below is followed if it is this close to the loop, mm.
pub const SEAM_FOLLOW: Real = 3.0;
/// The seam moves to a concave corner this close to where it would be, mm.
pub const SEAM_SNAP: Real = 1.5;
/// A concave corner turns the wall by at least this much, degrees, measured between
/// points [`CORNER_WINDOW`] along the loop on either side.
pub const CORNER_ANGLE: Real = 40.0;
/// The window on either side of a vertex over which its turn is measured, mm.
pub const CORNER_WINDOW: Real = 0.5;
/// A seam is put on an edge (a new vertex) only this far from the edge's ends, mm; nearer,
/// it takes the end (no move shorter than this is made).
pub const SEAM_MIN_EDGE: Real = 0.05;

/// The signed turn of `ring` at vertex `i`, radians (positive: left, convex for material
/// on the left, as every ring of a region), between the points [`CORNER_WINDOW`] along the
/// loop before and after it.
fn turn(ring: &[Point2], i: usize) -> Real {
    let n = ring.len();
    let p = ring[i % n];
    let reach = |step: usize| -> Point2 {
        let mut walked = 0.0;
        let mut k = i;
        let mut q = p;
        for _ in 1..n {
            let next = (k + step) % n;
            walked += distance(ring[k], ring[next]);
            k = next;
            q = ring[k];
            if walked >= CORNER_WINDOW {
                break;
            }
        }
        q
    };
    let (before, after) = (reach(n - 1), reach(1));
    let (a, b) = (
        [p[0] - before[0], p[1] - before[1]],
        [after[0] - p[0], after[1] - p[1]],
    );
    let cross = a[0] * b[1] - a[1] * b[0];
    let dot = a[0] * b[0] + a[1] * b[1];
    cross.atan2(dot)
}

/// The concave corners of `ring`: (vertex, how sharp, radians), sharper than
/// [`CORNER_ANGLE`].
fn concave_corners(ring: &[Point2]) -> Vec<(usize, Real)> {
    let min = CORNER_ANGLE.to_radians();
    (0..ring.len())
        .filter_map(|i| {
            let t = -turn(ring, i);
            (t >= min).then_some((i, t))
        })
        .collect()
}

/// The point of `ring` nearest to `p`: (edge i, parameter t along i → i + 1, distance).
fn nearest_on_ring(ring: &[Point2], p: Point2) -> (usize, Real, Real) {
    let n = ring.len();
    let mut best = (0, 0.0, Real::INFINITY);
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 {
            (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let d = (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy);
        if d < best.2 {
            best = (i, t, d);
        }
    }
    best
}

/// The distance from `p` to the ring.
fn ring_distance(ring: &[Point2], p: Point2) -> Real {
    nearest_on_ring(ring, p).2
}

/// Makes the point `t` along edge `i` of `ring` a vertex (unless it is within
/// [`SEAM_MIN_EDGE`] of an end, which it then takes); returns its index.
fn vertex_at(ring: &mut Vec<Point2>, i: usize, t: Real) -> usize {
    let n = ring.len();
    let (a, b) = (ring[i], ring[(i + 1) % n]);
    let len = distance(a, b);
    if t * len < SEAM_MIN_EDGE {
        return i;
    }
    if (1.0 - t) * len < SEAM_MIN_EDGE {
        return (i + 1) % n;
    }
    ring.insert(i + 1, [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
    i + 1
}

/// The rearmost vertex (largest v; of equals, the one nearest the loop's middle in u).
fn rear(ring: &[Point2]) -> usize {
    let Some([lo, hi]) = crate::polygon::bounds_of(ring.iter().copied()) else {
        return 0;
    };
    let mid = 0.5 * (lo[0] + hi[0]);
    let tol = 1e-6 * (hi[1] - lo[1]).max(1.0);
    (0..ring.len())
        .filter(|&i| ring[i][1] >= hi[1] - tol)
        .min_by(|&i, &j| {
            (ring[i][0] - mid)
                .abs()
                .total_cmp(&(ring[j][0] - mid).abs())
        })
        .unwrap_or(0)
}

/// splitmix64: a fixed hash, so random seams are the same every run.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The aligned seam of `ring`, given the seams of the layer below.
fn aligned(ring: &mut Vec<Point2>, below: &[Point2]) -> usize {
    let corners = concave_corners(ring);
    let reference = below
        .iter()
        .map(|&s| (s, ring_distance(ring, s)))
        .filter(|&(_, d)| d <= SEAM_FOLLOW)
        .min_by(|a, b| a.1.total_cmp(&b.1));
    let Some((reference, _)) = reference else {
        // Nothing below to follow: the sharpest concave corner, or the rear.
        return corners
            .iter()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map_or_else(|| rear(ring), |c| c.0);
    };
    let (i, t, _) = nearest_on_ring(ring, reference);
    let n = ring.len();
    let at = [
        ring[i][0] + t * (ring[(i + 1) % n][0] - ring[i][0]),
        ring[i][1] + t * (ring[(i + 1) % n][1] - ring[i][1]),
    ];
    // A concave corner near it takes the seam: the nearest of the sharpest (within 10°).
    let near: Vec<(usize, Real)> = corners
        .into_iter()
        .filter(|&(c, _)| distance(ring[c], at) <= SEAM_SNAP)
        .collect();
    let sharpest = near.iter().map(|c| c.1).fold(0.0, Real::max);
    if let Some(&(c, _)) = near
        .iter()
        .filter(|c| c.1 >= sharpest - 10.0_f64.to_radians())
        .min_by(|a, b| distance(ring[a.0], at).total_cmp(&distance(ring[b.0], at)))
    {
        return c;
    }
    vertex_at(ring, i, t)
}

/// Where `path` (a closed outer wall, the `k`-th of layer `layer`) starts under `seam`,
/// given the seams of the layer below; may add the seam as a vertex.
fn seam_of(path: &mut Toolpath, seam: Seam, layer: usize, k: usize, below: &[Point2]) -> usize {
    match seam {
        Seam::Nearest => 0,
        Seam::Rear => rear(&path.points),
        Seam::Aligned => aligned(&mut path.points, below),
        Seam::Random => {
            let h = mix(mix(layer as u64) ^ k as u64);
            // The top 53 bits as a fraction of the loop's length.
            #[expect(clippy::cast_precision_loss, reason = "53 bits are exact in f64")]
            let f = (h >> 11) as Real / (1u64 << 53) as Real;
            let ring = &path.points;
            let n = ring.len();
            let total = crate::polygon::ring_length(ring);
            let mut walked = 0.0;
            for i in 0..n {
                let len = distance(ring[i], ring[(i + 1) % n]);
                if walked + len >= f * total && len > 0.0 {
                    let t = (f * total - walked) / len;
                    return vertex_at(&mut path.points, i, t);
                }
                walked += len;
            }
            0
        }
    }
}

fn is_wall_loop(p: &Toolpath) -> bool {
    p.closed && matches!(p.role, PathRole::WallOuter | PathRole::WallInner) && p.points.len() >= 3
}

/// Places the seams of every closed outer wall of `t` (see the module docs), layer after
/// layer; enters the inner walls near them and orders the paths after them again from
/// where the nozzle ends.
pub fn place_seams(t: &mut Toolpaths, seam: Seam) {
    let mut below: Vec<Point2> = Vec::new();
    for layer in &mut t.layers {
        let mut seams = Vec::new();
        let paths = &mut layer.paths;
        let mut k = 0;
        let mut outer_count = 0;
        while k < paths.len() {
            if !is_wall_loop(&paths[k]) {
                k += 1;
                continue;
            }
            let start = k;
            while k < paths.len() && is_wall_loop(&paths[k]) {
                k += 1;
            }
            // paths[start..k] is an island's walls.
            let mut group = Vec::new();
            for p in paths.get_mut(start..k).into_iter().flatten() {
                if p.role == PathRole::WallOuter {
                    let i = seam_of(p, seam, layer.index, outer_count, &below);
                    p.points.rotate_left(i);
                    outer_count += 1;
                    if let Some(s) = p.start() {
                        group.push(s);
                    }
                }
            }
            if seam != Seam::Nearest {
                for p in paths.get_mut(start..k).into_iter().flatten() {
                    if p.role != PathRole::WallInner {
                        continue;
                    }
                    let start = p.start().unwrap_or([0.0, 0.0]);
                    let Some(&s) = group
                        .iter()
                        .min_by(|a, b| distance(**a, start).total_cmp(&distance(**b, start)))
                    else {
                        continue;
                    };
                    let (_, i, _) = entry(p, s);
                    p.points.rotate_left(i);
                }
            }
            seams.extend(group);
        }
        reorder_after_walls(paths);
        below = seams;
    }
}

/// Orders every run of consecutive open paths of one role (not hatches) again, nearest
/// first from where the nozzle is (each entered at its nearer end), keeping the runs
/// where they are.
pub fn reorder_after_walls(paths: &mut [Toolpath]) {
    let Some(mut pos) = paths.first().and_then(Toolpath::start) else {
        return;
    };
    let mut k = 0;
    while k < paths.len() {
        let role = paths[k].role;
        if paths[k].closed || role == PathRole::Hatch {
            if let Some(end) = paths[k].end() {
                pos = end;
            }
            k += 1;
            continue;
        }
        let mut end = k;
        while end < paths.len() && !paths[end].closed && paths[end].role == role {
            end += 1;
        }
        for j in k..end {
            let (best, (_, i, rev)) = (j..end)
                .map(|m| (m, entry(&paths[m], pos)))
                .min_by(|a, b| a.1.0.total_cmp(&b.1.0))
                .unwrap_or((j, (0.0, 0, false)));
            paths.swap(j, best);
            let p = std::mem::replace(
                &mut paths[j],
                Toolpath {
                    role,
                    closed: false,
                    width: 0.0,
                    points: Vec::new(),
                    travel: Vec::new(),
                },
            );
            paths[j] = entered(p, i, rev);
            if let Some(e) = paths[j].end() {
                pos = e;
            }
        }
        k = end;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::process::{LayerToolpaths, ProcessStats, Toolpaths};

    fn wall(role: PathRole, points: Vec<Point2>) -> Toolpath {
        Toolpath {
            role,
            closed: true,
            width: 0.45,
            points,
            travel: Vec::new(),
        }
    }

    fn circle(c: Point2, r: Real, n: usize, phase: Real) -> Vec<Point2> {
        (0..n)
            .map(|i| {
                let a = phase + std::f64::consts::TAU * i as Real / n as Real;
                [c[0] + r * a.cos(), c[1] + r * a.sin()]
            })
            .collect()
    }

    fn layers(rings: Vec<Vec<Toolpath>>) -> Toolpaths {
        Toolpaths {
            process: crate::process::ProcessKind::Fdm,
            units_mm: 1.0,
            base: 0.0,
            layers: rings
                .into_iter()
                .enumerate()
                .map(|(index, paths)| LayerToolpaths {
                    index,
                    bottom: 0.2 * index as Real,
                    top: 0.2 * (index + 1) as Real,
                    height: 0.2,
                    paths,
                    hole_area: 0.0,
                    overhang: Vec::new(),
                })
                .collect(),
            stats: ProcessStats::default(),
        }
    }

    /// A cone's walls (radius shrinking, vertex phase turning layer by layer, as a march
    /// starts anywhere): the seams of consecutive layers.
    fn cone_seams(seam: Seam) -> Vec<Real> {
        let mut t = layers(
            (0..40)
                .map(|l| {
                    let r = 10.0 - 0.05 * l as Real;
                    let phase = 0.37 * l as Real;
                    vec![
                        wall(PathRole::WallInner, circle([0.0, 0.0], r - 0.4, 300, phase)),
                        wall(PathRole::WallOuter, circle([0.0, 0.0], r, 300, phase)),
                    ]
                })
                .collect(),
        );
        place_seams(&mut t, seam);
        let starts: Vec<Point2> = t
            .layers
            .iter()
            .map(|l| l.paths[1].start().unwrap())
            .collect();
        // Inner walls start next to their outer wall's seam.
        for l in &t.layers {
            if seam != Seam::Nearest {
                let d = distance(l.paths[0].start().unwrap(), l.paths[1].start().unwrap());
                assert!(d < 0.5, "{d}");
            }
        }
        starts.windows(2).map(|w| distance(w[0], w[1])).collect()
    }

    #[test]
    fn aligned_seams_line_up_on_a_smooth_part() {
        let steps = cone_seams(Seam::Aligned);
        let max = steps.iter().copied().fold(0.0, Real::max);
        assert!(max < 0.3, "{steps:?}");
        // Without seam placement the loops start wherever they were entered.
        let nearest = cone_seams(Seam::Nearest);
        assert!(nearest.iter().copied().fold(0.0, Real::max) > 1.0);
        // Rear: on the +v side.
        let rear = cone_seams(Seam::Rear);
        assert!(rear.iter().copied().fold(0.0, Real::max) < 0.3);
        // Random: scattered, the same every run.
        let random = cone_seams(Seam::Random);
        assert!(random.iter().copied().fold(0.0, Real::max) > 1.0);
        assert_eq!(random, cone_seams(Seam::Random));
    }

    #[test]
    fn aligned_seams_hide_in_a_concave_corner() {
        // An L-shaped wall (CCW): its one concave corner is at (5, 5).
        let l_shape = |shift: Real| {
            vec![
                [0.0 + shift, 0.0],
                [10.0, 0.0],
                [10.0, 5.0],
                [5.0, 5.0],
                [5.0, 10.0],
                [0.0 + shift, 10.0],
            ]
        };
        let mut t = layers(vec![
            vec![wall(PathRole::WallOuter, l_shape(0.0))],
            vec![wall(PathRole::WallOuter, l_shape(0.1))],
        ]);
        place_seams(&mut t, Seam::Aligned);
        for l in &t.layers {
            assert_eq!(l.paths[0].start(), Some([5.0, 5.0]));
        }
        // Rear: on the top edge.
        place_seams(&mut t, Seam::Rear);
        assert!(t.layers[0].paths[0].start().unwrap()[1] == 10.0);
    }

    #[test]
    fn the_paths_after_the_walls_start_from_the_seam() {
        let line = |a: Point2, b: Point2| Toolpath {
            role: PathRole::Fill,
            closed: false,
            width: 0.45,
            points: vec![a, b],
            travel: Vec::new(),
        };
        let mut t = layers(vec![vec![
            wall(PathRole::WallOuter, circle([0.0, 0.0], 5.0, 100, 0.0)),
            line([-1.0, -4.0], [1.0, -4.0]),
            line([-1.0, 4.0], [1.0, 4.0]),
        ]]);
        place_seams(&mut t, Seam::Rear);
        // The seam is at (0, 5): the fill line at v = 4 first.
        let p = &t.layers[0].paths;
        assert!((p[0].start().unwrap()[1] - 5.0).abs() < 1e-9);
        assert_eq!(p[1].points[0][1], 4.0);
    }
}
