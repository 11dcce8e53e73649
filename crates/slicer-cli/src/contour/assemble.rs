//! From traced pieces to oriented, ordered contours: gap bridging, orientation, holes.

use mls_core::{Real, Vec3};

use crate::model::{Contour, LayerFrame};

/// A traced polyline, ordered along the march direction (a × ∇g).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Piece {
    pub points: Vec<Vec3>,
    pub closed: bool,
}

/// Signed area of a closed polygon in layer coordinates (positive: counter-clockwise).
pub(crate) fn signed_area(points: &[Vec3], frame: &LayerFrame) -> Real {
    let uv: Vec<[Real; 2]> = points.iter().map(|p| frame.to_layer(*p)).collect();
    let n = uv.len();
    (0..n)
        .map(|i| {
            let (a, b) = (uv[i], uv[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<Real>()
        * 0.5
}

/// Whether `p` lies inside the closed polygon (even–odd rule, layer coordinates).
pub(crate) fn contains(points: &[Vec3], p: Vec3, frame: &LayerFrame) -> bool {
    let [x, y] = frame.to_layer(p);
    let uv: Vec<[Real; 2]> = points.iter().map(|q| frame.to_layer(*q)).collect();
    let n = uv.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (uv[i], uv[(i + 1) % n]);
        if (a[1] > y) != (b[1] > y) {
            let cross = a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if x < cross {
                inside = !inside;
            }
        }
    }
    inside
}

/// Joins open pieces whose end and start are within `gap` (a piece with itself closes it),
/// nearest pairs first.
fn bridge_gaps(mut pieces: Vec<Piece>, gap: Real) -> Vec<Piece> {
    if gap <= 0.0 {
        return pieces;
    }
    loop {
        let mut best: Option<(Real, usize, usize)> = None;
        for (i, a) in pieces.iter().enumerate().filter(|(_, p)| !p.closed) {
            let Some(end) = a.points.last() else { continue };
            for (j, b) in pieces.iter().enumerate().filter(|(_, p)| !p.closed) {
                let Some(start) = b.points.first() else {
                    continue;
                };
                let d = end.distance(*start);
                if d <= gap && best.is_none_or(|(bd, _, _)| d < bd) {
                    best = Some((d, i, j));
                }
            }
        }
        let Some((_, i, j)) = best else {
            return pieces;
        };
        if i == j {
            pieces[i].closed = true;
        } else {
            let tail = std::mem::take(&mut pieces[j].points);
            pieces[i].points.extend(tail);
            pieces.remove(j);
        }
    }
}

/// Orients and orders: each outer loop (counter-clockwise), followed by the holes
/// (clockwise) it contains, largest first; open contours last.
pub(crate) fn assemble(pieces: Vec<Piece>, frame: LayerFrame, close_gaps: Real) -> Vec<Contour> {
    let pieces = bridge_gaps(pieces, close_gaps);
    let mut outers: Vec<(Real, Vec<Vec3>)> = Vec::new();
    let mut holes: Vec<(Real, Vec<Vec3>)> = Vec::new();
    let mut open: Vec<Vec<Vec3>> = Vec::new();
    for piece in pieces {
        if !piece.closed {
            open.push(piece.points);
            continue;
        }
        let area = signed_area(&piece.points, &frame);
        if area >= 0.0 {
            outers.push((area, piece.points));
        } else {
            holes.push((-area, piece.points));
        }
    }
    let by_area = |a: &(Real, Vec<Vec3>), b: &(Real, Vec<Vec3>)| b.0.total_cmp(&a.0);
    outers.sort_by(by_area);
    holes.sort_by(by_area);
    // Each hole goes with the smallest outer loop that contains it.
    let mut holes_of: Vec<Vec<Vec<Vec3>>> = vec![Vec::new(); outers.len()];
    let mut orphans = Vec::new();
    for (_, hole) in holes {
        let probe = hole.first().copied().unwrap_or_default();
        let owner = outers
            .iter()
            .enumerate()
            .filter(|(_, (_, outer))| contains(outer, probe, &frame))
            .min_by(|a, b| a.1.0.total_cmp(&b.1.0))
            .map(|(i, _)| i);
        match owner {
            Some(i) => holes_of[i].push(hole),
            None => orphans.push(hole),
        }
    }
    let mut contours = Vec::new();
    for ((_, outer), holes) in outers.into_iter().zip(holes_of) {
        contours.push(Contour {
            closed: true,
            hole: false,
            points: outer,
        });
        contours.extend(holes.into_iter().map(|points| Contour {
            closed: true,
            hole: true,
            points,
        }));
    }
    contours.extend(orphans.into_iter().map(|points| Contour {
        closed: true,
        hole: true,
        points,
    }));
    contours.extend(open.into_iter().map(|points| Contour {
        closed: false,
        hole: false,
        points,
    }));
    contours
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(c: Real, r: Real, ccw: bool) -> Vec<Vec3> {
        let mut pts = vec![
            Vec3::new(c - r, c - r, 0.0),
            Vec3::new(c + r, c - r, 0.0),
            Vec3::new(c + r, c + r, 0.0),
            Vec3::new(c - r, c + r, 0.0),
        ];
        if !ccw {
            pts.reverse();
        }
        pts
    }

    #[test]
    fn holes_follow_their_outer_loop() {
        let frame = LayerFrame::from_axis(Vec3::Z);
        let pieces = vec![
            Piece {
                points: square(0.0, 0.5, false),
                closed: true,
            },
            Piece {
                points: square(0.0, 2.0, true),
                closed: true,
            },
            Piece {
                points: vec![Vec3::new(5.0, 0.0, 0.0), Vec3::new(6.0, 0.0, 0.0)],
                closed: false,
            },
        ];
        let c = assemble(pieces, frame, 0.0);
        assert_eq!(c.len(), 3);
        assert!(c[0].closed && !c[0].hole && signed_area(&c[0].points, &frame) > 0.0);
        assert!(c[1].closed && c[1].hole && signed_area(&c[1].points, &frame) < 0.0);
        assert!(!c[2].closed);
    }

    #[test]
    fn gaps_are_bridged_up_to_the_limit() {
        let frame = LayerFrame::from_axis(Vec3::Z);
        let circle: Vec<Vec3> = (0..40)
            .map(|i| {
                let a = std::f64::consts::TAU * Real::from(i) / 40.0;
                Vec3::new(a.cos(), a.sin(), 0.0)
            })
            .collect();
        // Two halves with gaps of one chord (0.157) between them.
        let a = Piece {
            points: circle[..20].to_vec(),
            closed: false,
        };
        let b = Piece {
            points: circle[20..].to_vec(),
            closed: false,
        };
        let kept = assemble(vec![a.clone(), b.clone()], frame, 0.1);
        assert!(
            kept.len() == 2 && kept.iter().all(|c| !c.closed),
            "gaps of 0.157 stay open at 0.1"
        );
        let joined = assemble(vec![a, b], frame, 0.2);
        assert_eq!(joined.len(), 1);
        assert!(joined[0].closed && !joined[0].hole && joined[0].points.len() == 40);
    }
}
