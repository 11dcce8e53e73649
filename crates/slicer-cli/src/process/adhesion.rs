//! Bed adhesion on the first layer: a brim (loops touching the part's outline, outside
//! it) and a skirt (loops a gap away, which prime the nozzle), both [`PathRole::Skirt`]
//! (`;TYPE:SKIRT` as Cura marks them), printed first, the outermost loop first.
//!
//! The outline is the first layer's outer walls filled (holes left out: the brim goes
//! round the outside only, PrusaSlicer's default). Brim loop k runs (k + 1) line spacings
//! outside the outer wall's centre line, as many as fit in
//! [`QualityOptions::brim_width`]; the skirt's inner edge lies
//! [`QualityOptions::skirt_distance`] outside the brim's (or the part's) outer edge, its
//! loops a spacing apart.

use mls_core::Real;

use super::compensation::JOIN;
use super::extrusion::spacing;
use super::limits::FdmOptions;
use super::quality::QualityOptions;
use super::simplify::simplify_ring;
use super::toolpath::{PathRole, Toolpath, Toolpaths};
use super::travel::entry;
use crate::polygon::{FillRule, Join, Point2, PolygonError, Region};

/// The join of the skirt's offsets: round, a chord per 1/8 of a right angle at most.
pub const SKIRT_JOIN: Join = Join::Round {
    max_angle: std::f64::consts::FRAC_PI_8,
};

/// The first layer's outline: its closed outer walls' region, with its support lines (closed
/// over gaps up to 3 mm), the holes filled.
///
/// # Errors
/// A polygon operation's refusal (non-finite data).
pub fn first_layer_outline(paths: &[Toolpath]) -> Result<Region, PolygonError> {
    let rings: Vec<Vec<Point2>> = paths
        .iter()
        .filter(|p| p.closed && p.role == PathRole::WallOuter)
        .map(|p| p.points.clone())
        .collect();
    let mut region = Region::from_rings(&rings, FillRule::EvenOdd)?;
    // First-layer support (issue 30) is inside the skirt too: its lines as bands, closed
    // over the gaps between them.
    let bands: Vec<Vec<Point2>> = paths
        .iter()
        .filter(|p| p.role.is_support())
        .flat_map(|p| {
            let half = 0.5 * p.width;
            p.points
                .windows(2)
                .enumerate()
                .filter(|(i, _)| !p.is_travel(*i))
                .filter_map(move |(_, w)| {
                    let (a, b) = (w[0], w[1]);
                    let len = crate::polygon::distance(a, b);
                    (len > 1e-9).then(|| {
                        let n = [-(b[1] - a[1]) / len * half, (b[0] - a[0]) / len * half];
                        vec![
                            [a[0] + n[0], a[1] + n[1]],
                            [b[0] + n[0], b[1] + n[1]],
                            [b[0] - n[0], b[1] - n[1]],
                            [a[0] - n[0], a[1] - n[1]],
                        ]
                    })
                })
        })
        .collect();
    if !bands.is_empty() {
        let close = SUPPORT_CLOSE;
        let support = Region::from_rings(&bands, FillRule::NonZero)?
            .offset(close, JOIN)?
            .offset(-close, JOIN)?;
        region = region.union(&support);
    }
    let outers: Vec<Vec<Point2>> = region.polygons().iter().map(|p| p.outer.clone()).collect();
    Region::from_rings(&outers, FillRule::NonZero)
}

/// First-layer support lines this far apart or closer make one area inside the skirt, mm
/// (half the default support spacing and more).
const SUPPORT_CLOSE: Real = 1.5;

/// The skirt and brim loops of a first layer whose outer walls are in `paths` (centre
/// lines, `width` wide, the layer `height` thick), the outermost first.
///
/// # Errors
/// A polygon operation's refusal (non-finite data or options).
pub fn adhesion_loops(
    paths: &[Toolpath],
    q: &QualityOptions,
    width: Real,
    height: Real,
) -> Result<Vec<Toolpath>, PolygonError> {
    let want_brim = q.brim_width > 0.0;
    if q.skirt_loops == 0 && !want_brim {
        return Ok(Vec::new());
    }
    let outline = first_layer_outline(paths)?;
    if outline.is_empty() {
        return Ok(Vec::new());
    }
    let s = spacing(width, height);
    let ring_paths = |region: &Region| -> Vec<Toolpath> {
        region
            .polygons()
            .iter()
            .map(|p| Toolpath {
                role: PathRole::Skirt,
                closed: true,
                width,
                points: simplify_ring(&p.outer, QualityOptions::DEFAULT_RESOLUTION),
                travel: Vec::new(),
            })
            .collect()
    };
    // Brim loops that fit in the brim width (the first touches the outer wall).
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "a non-negative count of loops far below 2^32"
    )]
    let brim_loops = if want_brim {
        (q.brim_width / s + 1e-9).floor().max(0.0) as usize
    } else {
        0
    };
    let mut brim = Vec::with_capacity(brim_loops);
    for k in 0..brim_loops {
        #[expect(clippy::cast_precision_loss, reason = "a small count")]
        let d = (k + 1) as Real * s;
        brim.push(ring_paths(&outline.offset(d, JOIN)?));
    }
    let mut skirt = Vec::with_capacity(q.skirt_loops);
    // Centre line of skirt loop 0: the part's (or brim's) outer edge + the gap + half a
    // line; the outer wall's centre line is half a line inside the part's edge.
    #[expect(clippy::cast_precision_loss, reason = "a small count")]
    let brim_extent = brim_loops as Real * s;
    for k in 0..q.skirt_loops {
        #[expect(clippy::cast_precision_loss, reason = "a small count")]
        let d = width + brim_extent + q.skirt_distance.max(0.0) + k as Real * s;
        skirt.push(ring_paths(&outline.offset(d, SKIRT_JOIN)?));
    }
    Ok(skirt
        .into_iter()
        .rev()
        .chain(brim.into_iter().rev())
        .flatten()
        .collect())
}

/// Adds the skirt and brim of `q` to the first layer of `t` (before its paths), each loop
/// entered at its vertex nearest to where the nozzle is, from the corner of the loops'
/// box on.
///
/// # Errors
/// A polygon operation's refusal (non-finite data or options).
pub fn add_adhesion(
    t: &mut Toolpaths,
    q: &QualityOptions,
    fdm: &FdmOptions,
) -> Result<(), PolygonError> {
    let Some(layer) = t.layers.first_mut() else {
        return Ok(());
    };
    let mut loops = adhesion_loops(&layer.paths, q, fdm.line_width, layer.height)?;
    if loops.is_empty() {
        return Ok(());
    }
    let mut pos = crate::polygon::bounds_of(loops.iter().flat_map(|p| p.points.iter().copied()))
        .map_or([0.0, 0.0], |[lo, _]| lo);
    for p in &mut loops {
        let (_, i, _) = entry(p, pos);
        p.points.rotate_left(i);
        if let Some(s) = p.start() {
            pos = s;
        }
    }
    loops.append(&mut layer.paths);
    layer.paths = loops;
    super::seam::reorder_after_walls(&mut layer.paths);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::{ring_length, signed_area};

    fn square(side: Real) -> Toolpath {
        Toolpath {
            role: PathRole::WallOuter,
            closed: true,
            width: 0.45,
            points: vec![[0.0, 0.0], [side, 0.0], [side, side], [0.0, side]],
            travel: Vec::new(),
        }
    }

    #[test]
    fn the_skirt_lies_its_distance_outside_the_part() {
        let q = QualityOptions::default();
        let loops = adhesion_loops(&[square(10.0)], &q, 0.45, 0.2).unwrap();
        assert_eq!(loops.len(), 1);
        let skirt = &loops[0];
        assert_eq!(skirt.role, PathRole::Skirt);
        assert!(skirt.closed);
        // The wall's outer edge is at −0.225; the skirt's inner edge 3 mm out, its centre
        // line 0.225 further: 3.45 mm outside the wall's centre line.
        let [lo, hi] = crate::polygon::bounds_of(skirt.points.iter().copied()).unwrap();
        assert!(
            (lo[0] + 3.45).abs() < 1e-6 && (hi[1] - 13.45).abs() < 1e-6,
            "{lo:?} {hi:?}"
        );
        assert!(signed_area(&skirt.points) > 0.0);
        // Round corners: shorter than the square 6.9 mm larger.
        assert!(ring_length(&skirt.points) < 4.0 * 16.9);
    }

    #[test]
    fn a_brim_touches_the_part_and_pushes_the_skirt_out() {
        let q = QualityOptions::default()
            .with_brim_width(2.0)
            .with_skirt(2, 3.0);
        let s = spacing(0.45, 0.2);
        let loops = adhesion_loops(&[square(10.0)], &q, 0.45, 0.2).unwrap();
        let brim = (2.0 / s).floor() as usize;
        assert_eq!(loops.len(), 2 + brim);
        let lo = |p: &Toolpath| crate::polygon::bounds_of(p.points.iter().copied()).unwrap()[0][0];
        // Outermost first; the last brim loop a spacing outside the wall.
        let offsets: Vec<Real> = loops.iter().map(|p| -lo(p)).collect();
        assert!(offsets.windows(2).all(|w| w[0] > w[1]), "{offsets:?}");
        assert!((offsets[loops.len() - 1] - s).abs() < 1e-6);
        let brim_extent = brim as Real * s;
        assert!((offsets[1] - (0.45 + brim_extent + 3.0)).abs() < 1e-6);
        assert!((offsets[0] - offsets[1] - s).abs() < 1e-6);
        // None without skirt or brim.
        let none = QualityOptions::default().with_skirt(0, 3.0);
        assert!(
            adhesion_loops(&[square(10.0)], &none, 0.45, 0.2)
                .unwrap()
                .is_empty()
        );
    }
}
