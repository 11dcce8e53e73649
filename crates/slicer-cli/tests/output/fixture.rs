use std::path::PathBuf;

use mls_core::Vec3;
use mls_slicer::{
    Containment, Contour, Layer, LayerFrame, ResultParams, SliceResult, SliceStats, StageSeconds,
};

/// Thickness of every sample layer (exact in binary).
pub const THICKNESS: f64 = 0.25;

/// One contour in 2D: (closed, hole, points in (u, v)).
pub type Contour2 = (bool, bool, Vec<[f64; 2]>);

/// The 2D contours of the sample, per layer.
pub fn sample_contours() -> Vec<Vec<Contour2>> {
    let square = vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
    let hole = vec![[3.0, 3.0], [3.0, 7.0], [7.0, 7.0], [7.0, 3.0]];
    let open = vec![[12.0, 0.0], [12.0, 5.0], [14.5, 6.25]];
    let triangle = vec![[1.0, 1.0], [9.0, 1.0], [5.0, 8.5]];
    vec![
        vec![(true, false, square.clone()), (true, true, hole.clone())],
        vec![
            (true, false, square),
            (true, true, hole),
            (false, false, open),
        ],
        vec![(true, false, triangle)],
    ]
}

/// A small deterministic result: three layers of thickness 0.25 from height `z0` along
/// `axis`, an outer square (CCW), a hole (CW), an open polyline and a triangle.
pub fn sample_on(axis: Vec3, z0: f64) -> SliceResult {
    let frame = LayerFrame::from_axis(axis);
    let layers: Vec<Layer> = sample_contours()
        .into_iter()
        .enumerate()
        .map(|(index, contours)| {
            #[expect(clippy::cast_precision_loss)]
            let bottom = z0 + index as f64 * THICKNESS;
            let slice_height = bottom + 0.5 * THICKNESS;
            let contours = contours
                .into_iter()
                .map(|(closed, hole, pts)| {
                    let points = pts
                        .into_iter()
                        .map(|uv| frame.to_world(uv, slice_height))
                        .collect();
                    Contour::new(points, closed, hole)
                })
                .collect();
            let mut layer = Layer::new(index, bottom, bottom + THICKNESS, slice_height, contours);
            layer.thickness = THICKNESS;
            layer
        })
        .collect();
    let contours = layers.iter().map(|l| l.contours.len()).sum();
    let contour_points = layers
        .iter()
        .flat_map(|l| &l.contours)
        .map(|c| c.points.len())
        .sum();
    let params = ResultParams {
        h: 0.5,
        cusp: 0.05,
        chord: 0.01,
        containment: Containment::Mid,
        cutoff: 3.0,
        layer_min: 0.0125,
        layer_max: 0.5,
        ..ResultParams::default()
    };
    let seconds = StageSeconds {
        read: Some(0.125),
        contours: Some(0.5),
        total: Some(1.0),
        ..StageSeconds::default()
    };
    let mut stats = SliceStats::default();
    stats.points_in = 1234;
    stats.layers = layers.len();
    stats.contours = contours;
    stats.open_contours = 1;
    stats.contour_points = contour_points;
    stats.max_chord_error = 0.004;
    stats.max_cusp = 0.03;
    stats.seconds = seconds;
    SliceResult::new(axis, params, layers, stats)
}

/// The sample on the z axis, starting at height 0.
pub fn sample() -> SliceResult {
    sample_on(Vec3::Z, 0.0)
}

/// The sample with one NaN coordinate.
pub fn sample_with_nan() -> SliceResult {
    let mut r = sample();
    r.layers[1].contours[2].points[1].x = f64::NAN;
    r
}

/// Compares `actual` with `tests/golden/<name>`, or rewrites it when `UPDATE_GOLDEN=1`.
pub fn golden(name: &str, actual: &str) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name);
    if std::env::var_os("UPDATE_GOLDEN").is_some_and(|v| v == "1") {
        std::fs::write(&path, actual).unwrap();
        return;
    }
    let expected = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; run with UPDATE_GOLDEN=1 to create it",
            path.display()
        )
    });
    if expected != actual {
        let (mut line, mut shown) = (0, 0);
        for (a, b) in expected.lines().zip(actual.lines()) {
            line += 1;
            if a != b && shown < 5 {
                eprintln!("line {line}:\n  golden: {a}\n  actual: {b}");
                shown += 1;
            }
        }
        panic!(
            "{name} differs from its golden file ({} vs {} lines); UPDATE_GOLDEN=1 rewrites it",
            expected.lines().count(),
            actual.lines().count()
        );
    }
}
