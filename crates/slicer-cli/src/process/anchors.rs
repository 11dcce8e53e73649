//! Sparse infill bonded to the walls (issue 29, PrusaSlicer's `infill_overlap` and infill
//! anchors): the lines reach [`crate::process::QualityOptions::infill_overlap`] of the
//! line width into the innermost wall, and consecutive lines are joined by extruded
//! anchors along it (the zigzag's joins, at most [`super::MAX_JOIN_SPACINGS`] line
//! spacings long and inside the part) instead of travel moves, so the infill runs in long
//! unbroken zigzags held at both ends. Solid skins keep travel joins (an extruded join
//! there would overfill the strip the lines' ends already fill).

use mls_core::Real;

use super::bridges::Bridge;
use super::compensation::Section;
use super::fdm::{LayerWork, fdm_layer_styled};
use super::limits::FdmOptions;
use super::quality::QualityOptions;
use super::skins::Cover;
use crate::polygon::PolygonError;

/// How an FDM layer's sparse infill and thin parts are drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LayerStyle {
    /// The lines reach this far into the innermost wall, mm.
    pub overlap: Real,
    /// Whether the joins of the lines are extruded (anchors) rather than travelled.
    pub anchors: bool,
    /// Whether islands narrower than two lines get one line down the middle
    /// ([`super::thin_wall`]) instead of a loop (or of nothing, below one line).
    pub thin_walls: bool,
}

impl LayerStyle {
    /// [`super::fdm_layer`]'s: lines end at the wall, joins travelled.
    pub const PLAIN: Self = Self {
        overlap: 0.0,
        anchors: false,
        thin_walls: false,
    };

    /// Overlapping the wall by `overlap` × the line `width`, anchored, with thin walls.
    #[must_use]
    pub fn anchored(overlap: Real, width: Real) -> Self {
        Self {
            overlap: (overlap * width).max(0.0),
            anchors: true,
            thin_walls: true,
        }
    }
}

/// [`super::fdm_layer`] with the sparse infill overlapping the innermost wall by
/// [`QualityOptions::infill_overlap`] × the line width and anchored along it (see the
/// module docs), and thin walls ([`super::thin_wall`]) where an island is narrower than
/// two lines. The process stage's orchestration ([`crate::toolpaths`]) calls
/// [`super::fdm_layer`]; this is its replacement once the quality options reach it.
///
/// # Errors
/// As [`super::fdm_layer`].
pub fn fdm_layer_with(
    section: &Section,
    cover: &Cover,
    height: Real,
    index: usize,
    o: &FdmOptions,
    q: &QualityOptions,
) -> Result<LayerWork, PolygonError> {
    fdm_layer_bridged(section, cover, height, index, o, q, &[])
}

/// [`fdm_layer_with`] with the solid area within reach of `bridges` (the layer's, from
/// [`super::find_bridges`]) printed as bridge lines across their span.
///
/// # Errors
/// As [`super::fdm_layer`].
pub fn fdm_layer_bridged(
    section: &Section,
    cover: &Cover,
    height: Real,
    index: usize,
    o: &FdmOptions,
    q: &QualityOptions,
    bridges: &[Bridge],
) -> Result<LayerWork, PolygonError> {
    // `infill_overlap` 0 is the plain infill: lines end at the wall, joins travelled
    // (thin walls still get their line).
    let style = if q.infill_overlap > 0.0 {
        LayerStyle::anchored(q.infill_overlap, o.line_width)
    } else {
        LayerStyle {
            thin_walls: true,
            ..LayerStyle::PLAIN
        }
    };
    fdm_layer_styled(section, cover, height, index, o, style, bridges)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::{FillRule, Region};
    use crate::process::{PathRole, Toolpath, fdm_layer};

    fn options() -> FdmOptions {
        let opts = crate::SliceSettings::default()
            .with_process(crate::ProcessKind::Fdm)
            .resolve_for(20.0, 0.1)
            .unwrap();
        match opts.process {
            crate::ProcessOptions::Fdm(o) => o,
            other => panic!("{other:?}"),
        }
    }

    fn disc(r: Real) -> Section {
        let ring: Vec<_> = (0..720)
            .map(|i| {
                let t = std::f64::consts::TAU * f64::from(i) / 720.0;
                [r * t.cos(), r * t.sin()]
            })
            .collect();
        Section {
            region: Region::from_rings(&[ring], FillRule::EvenOdd).unwrap(),
            open: Vec::new(),
        }
    }

    fn fill(work: &LayerWork) -> Vec<&Toolpath> {
        work.islands
            .iter()
            .flatten()
            .flatten()
            .filter(|p| p.role == PathRole::Fill)
            .collect()
    }

    #[test]
    fn anchored_infill_reaches_into_the_wall_in_long_extruded_runs() {
        let o = options();
        let section = disc(10.0);
        let plain = fdm_layer(&section, &Cover::Everything, 0.2, 3, &o).unwrap();
        let q = QualityOptions::default();
        let anchored = fdm_layer_with(&section, &Cover::Everything, 0.2, 3, &o, &q).unwrap();
        let (a, b) = (fill(&plain), fill(&anchored));
        // Joins extruded: no travel segment left, and as few paths.
        assert!(a.iter().any(|p| !p.travel.is_empty()));
        assert!(b.iter().all(|p| p.travel.is_empty()));
        assert!(b.len() <= a.len());
        // The extruded runs (split at travels) are longer.
        let runs = |paths: &[&Toolpath]| -> (usize, Real) {
            let n: usize = paths.iter().map(|p| p.travel.len() + 1).sum();
            (n, paths.iter().map(|p| p.length()).sum())
        };
        let ((na, la), (nb, lb)) = (runs(&a), runs(&b));
        assert!(
            lb / nb as Real > 2.0 * la / na as Real,
            "{la}/{na} vs {lb}/{nb}"
        );
        // The lines reach 15% of the width further out: the farthest point of the fill
        // from the centre.
        let reach = |paths: &[&Toolpath]| {
            paths
                .iter()
                .flat_map(|p| &p.points)
                .map(|p| p[0].hypot(p[1]))
                .fold(0.0, Real::max)
        };
        let grown = reach(&b) - reach(&a);
        assert!(
            (grown - 0.15 * o.line_width).abs() < 0.02,
            "{grown} vs {}",
            0.15 * o.line_width
        );
    }

    #[test]
    fn narrow_islands_get_one_line_instead_of_a_loop_or_nothing() {
        let o = options();
        let w = o.line_width;
        let band = |y0: Real, width: Real| {
            vec![[0.0, y0], [10.0, y0], [10.0, y0 + width], [0.0, y0 + width]]
        };
        // 1.2 lines wide (a loop's sides would overlap), 0.6 lines (dropped today), 3
        // lines (a loop).
        let section = Section {
            region: Region::from_rings(
                &[band(0.0, 1.2 * w), band(5.0, 0.6 * w), band(10.0, 3.0 * w)],
                FillRule::EvenOdd,
            )
            .unwrap(),
            open: Vec::new(),
        };
        let plain = fdm_layer(&section, &Cover::Everything, 0.2, 3, &o).unwrap();
        assert_eq!(plain.stats.dropped_features, 1);
        let q = QualityOptions::default();
        let work = fdm_layer_with(&section, &Cover::Everything, 0.2, 3, &o, &q).unwrap();
        assert_eq!(work.stats.dropped_features, 0);
        let walls: Vec<&Toolpath> = work
            .islands
            .iter()
            .flatten()
            .flatten()
            .filter(|p| p.role == PathRole::WallOuter)
            .collect();
        let thin: Vec<&&Toolpath> = walls.iter().filter(|p| !p.closed).collect();
        assert_eq!(thin.len(), 2, "{walls:?}");
        for p in thin {
            let v = p.points[0][1];
            let (y0, nominal) = if v < 2.0 {
                (0.0, 1.2 * w)
            } else {
                (5.0, 0.6 * w)
            };
            // Down the middle, filling the band (its mean width: 2 A / P) in a 0.2 mm layer.
            assert!(
                p.points
                    .iter()
                    .all(|q| (q[1] - (y0 + 0.5 * nominal)).abs() < 1e-6)
            );
            let want = crate::process::filling_width(nominal, 0.2);
            assert!(
                (p.width - want).abs() < 0.02 * nominal,
                "{} vs {want}",
                p.width
            );
        }
        // The wide band keeps its loop.
        assert!(walls.iter().any(|p| p.closed));
    }

    #[test]
    fn a_neck_too_narrow_for_two_loops_gets_gap_fill() {
        let o = options();
        let w = o.line_width;
        // Two squares joined by a neck 2.2 lines wide: the outer loops fit, the inner
        // loop does not, a gap of 2.2 lines less the outer loop's width and spacing is
        // left between (0.13 mm).
        let n = 2.2 * w;
        let ring = vec![
            [0.0, 0.0],
            [10.0, 0.0],
            [10.0, 5.0 - 0.5 * n],
            [15.0, 5.0 - 0.5 * n],
            [15.0, 0.0],
            [25.0, 0.0],
            [25.0, 10.0],
            [15.0, 10.0],
            [15.0, 5.0 + 0.5 * n],
            [10.0, 5.0 + 0.5 * n],
            [10.0, 10.0],
            [0.0, 10.0],
        ];
        let section = Section {
            region: Region::from_rings(&[ring], FillRule::EvenOdd).unwrap(),
            open: Vec::new(),
        };
        let in_neck = |work: &LayerWork| -> Vec<Toolpath> {
            work.islands
                .iter()
                .flatten()
                .flatten()
                .filter(|p| {
                    p.role == PathRole::WallInner
                        && !p.closed
                        && p.points.iter().all(|q| (9.5..=15.5).contains(&q[0]))
                })
                .cloned()
                .collect()
        };
        let plain = fdm_layer(&section, &Cover::Everything, 0.2, 3, &o).unwrap();
        assert!(in_neck(&plain).is_empty());
        let q = QualityOptions::default();
        let work = fdm_layer_with(&section, &Cover::Everything, 0.2, 3, &o, &q).unwrap();
        let gap = in_neck(&work);
        assert_eq!(gap.len(), 1, "{gap:?}");
        // Down the neck's middle, about its length, filling the gap left.
        assert!(
            gap[0].points.iter().all(|p| (p[1] - 5.0).abs() < 0.05),
            "{gap:?}"
        );
        assert!(
            (5.0..=6.0).contains(&gap[0].length()),
            "{}",
            gap[0].length()
        );
        let left = n - w - crate::process::spacing(w, 0.2);
        let want = crate::process::filling_width(left, 0.2);
        assert!(
            (gap[0].width - want).abs() < 0.05 * w,
            "{} vs {want}",
            gap[0].width
        );
    }

    #[test]
    fn a_narrow_band_of_infill_is_one_line_that_fills_it() {
        let o = options();
        let (w, h) = (o.line_width, 0.2);
        let sp = crate::process::spacing(w, h);
        // A tube wall leaving a 0.5 mm band inside its two loops on each side.
        let band = 0.5;
        let wall = band + w + 3.0 * sp;
        let ring = |r: Real, ccw: bool| -> Vec<[Real; 2]> {
            (0..720)
                .map(|i| {
                    let t = std::f64::consts::TAU * Real::from(i) / 720.0;
                    let t = if ccw { t } else { -t };
                    [r * t.cos(), r * t.sin()]
                })
                .collect()
        };
        let section = Section {
            region: Region::from_rings(
                &[ring(10.0, true), ring(10.0 - wall, false)],
                FillRule::EvenOdd,
            )
            .unwrap(),
            open: Vec::new(),
        };
        let plain = fdm_layer(&section, &Cover::Everything, h, 3, &o).unwrap();
        assert!(!fill(&plain).is_empty(), "dashes of infill without it");
        let q = QualityOptions::default();
        let work = fdm_layer_with(&section, &Cover::Everything, h, 3, &o, &q).unwrap();
        assert!(fill(&work).is_empty());
        let mid = 10.0 - 0.5 * wall;
        let lines: Vec<&Toolpath> = work
            .islands
            .iter()
            .flatten()
            .flatten()
            .filter(|p| {
                p.role == PathRole::WallInner
                    && p.closed
                    && p.points
                        .iter()
                        .all(|q| (q[0].hypot(q[1]) - mid).abs() < 0.02)
            })
            .collect();
        assert_eq!(lines.len(), 1);
        let want = crate::process::filling_width(band, h);
        assert!(
            (lines[0].width - want).abs() < 0.02,
            "{} vs {want}",
            lines[0].width
        );
    }
}
