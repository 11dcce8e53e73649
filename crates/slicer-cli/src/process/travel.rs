//! Travel order within a layer: island after island, nearest first; within an island its
//! paths class by class (inner walls, outer wall, skin, fill), each class nearest first.
//! A loop starts at its vertex nearest to where the nozzle stands (the seam), an open path
//! at its nearer end. Greedy nearest-neighbour: the nozzle does not zigzag across the
//! part between islands, and each island is finished before the next. SLM hatches keep
//! the order they were made in.

use mls_core::Real;

use super::toolpath::{PathRole, Toolpath};
use crate::polygon::{Point2, distance};

/// An island's paths, class by class in print order.
pub type IslandPaths = Vec<Vec<Toolpath>>;

/// The nearest entry into `path` from `pos`: (distance, vertex index, reversed).
pub(super) fn entry(path: &Toolpath, pos: Point2) -> (Real, usize, bool) {
    if path.closed {
        path.points
            .iter()
            .enumerate()
            .map(|(i, &p)| (distance(pos, p), i, false))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap_or((Real::INFINITY, 0, false))
    } else {
        let (Some(&a), Some(&b)) = (path.points.first(), path.points.last()) else {
            return (Real::INFINITY, 0, false);
        };
        let (da, db) = (distance(pos, a), distance(pos, b));
        if db < da {
            (db, 0, true)
        } else {
            (da, 0, false)
        }
    }
}

/// `path` entered as [`entry`] says: a loop rotated to start at vertex `i`, an open path
/// reversed.
pub(super) fn entered(mut path: Toolpath, i: usize, reversed: bool) -> Toolpath {
    if path.closed {
        path.points.rotate_left(i);
    } else if reversed {
        path.points.reverse();
        // Segment k (k to k + 1) is now segment n − 2 − k.
        let n = path.points.len();
        path.travel = path.travel.iter().rev().map(|&k| n - 2 - k).collect();
    }
    path
}

/// The distance from `pos` into an island: to the nearest entry of its first non-empty
/// class.
fn island_entry(island: &IslandPaths, pos: Point2) -> Real {
    island
        .iter()
        .find(|class| !class.is_empty())
        .map_or(Real::INFINITY, |class| {
            class
                .iter()
                .map(|p| entry(p, pos).0)
                .fold(Real::INFINITY, Real::min)
        })
}

/// Orders the islands' paths from `start`; returns them in print order and where the
/// nozzle ends.
#[must_use]
pub fn order(mut islands: Vec<IslandPaths>, start: Point2) -> (Vec<Toolpath>, Point2) {
    let mut pos = start;
    let mut out = Vec::new();
    while !islands.is_empty() {
        let (best, _) = islands
            .iter()
            .enumerate()
            .map(|(i, isl)| (i, island_entry(isl, pos)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0, 0.0));
        let island = islands.swap_remove(best);
        for mut class in island {
            // Hatches keep the scan order they were made in (stripe by stripe).
            if class.first().is_some_and(|p| p.role == PathRole::Hatch) {
                if let Some(end) = class.last().and_then(Toolpath::end) {
                    pos = end;
                }
                out.append(&mut class);
                continue;
            }
            while !class.is_empty() {
                let (k, (_, i, rev)) = class
                    .iter()
                    .enumerate()
                    .map(|(k, p)| (k, entry(p, pos)))
                    .min_by(|a, b| a.1.0.total_cmp(&b.1.0))
                    .unwrap_or((0, (0.0, 0, false)));
                let path = entered(class.swap_remove(k), i, rev);
                if let Some(end) = path.end() {
                    pos = end;
                }
                out.push(path);
            }
        }
    }
    (out, pos)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(a: Point2, b: Point2) -> Toolpath {
        Toolpath {
            role: PathRole::Fill,
            closed: false,
            width: 0.4,
            points: vec![a, b],
            travel: Vec::new(),
        }
    }

    #[test]
    fn islands_are_visited_nearest_first_and_paths_entered_at_their_near_end() {
        let far = vec![vec![line([10.0, 0.0], [11.0, 0.0])]];
        let near = vec![vec![
            line([2.0, 0.0], [1.0, 0.0]),
            line([5.0, 0.0], [6.0, 0.0]),
        ]];
        let (paths, end) = order(vec![far, near], [0.0, 0.0]);
        let starts: Vec<Point2> = paths.iter().filter_map(Toolpath::start).collect();
        assert_eq!(starts, vec![[1.0, 0.0], [5.0, 0.0], [10.0, 0.0]]);
        assert_eq!(end, [11.0, 0.0]);
        let square = Toolpath {
            role: PathRole::WallOuter,
            closed: true,
            width: 0.4,
            points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            travel: Vec::new(),
        };
        let (paths, end) = order(vec![vec![vec![square]]], [1.2, 1.1]);
        assert_eq!(paths[0].points[0], [1.0, 1.0]);
        assert_eq!(end, [1.0, 1.0]);
    }
}
