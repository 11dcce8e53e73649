//! The app model without any window: open, slice, select, export, read back.

use std::path::Path;

use mls_slicer::Format;
use mlsslice_viewer::panels::params::extension;
use mlsslice_viewer::{ColorMode, Command, Geometry, LayerMode, Model, Source, ViewerState};

fn sliced_sphere() -> Model {
    let mut model = Model::new(ViewerState {
        auto_slice: true,
        ..ViewerState::default()
    });
    model.apply(Command::Open(Source::parse("synth:sphere:3000")));
    model.wait_idle();
    assert!(!model.status.error, "{:?}", model.status);
    model
}

#[test]
fn opening_a_shape_slices_it_and_analyses_the_layers() {
    let model = sliced_sphere();
    let result = model.doc.result.as_ref().unwrap();
    assert_eq!(model.doc.positions().len(), 3000);
    assert!(result.layers.len() > 10);
    assert_eq!(result.stats.open_contours, 0);
    let analysis = model.doc.analysis.as_ref().unwrap();
    assert_eq!(analysis.rows.len(), result.layers.len());
    // A sphere needs more uniform layers than adaptive ones for the same measured cusp
    // bound, and the uniform stack meets it.
    let stack = analysis.uniform.unwrap();
    let uniform = stack.layers;
    let bound = result.params.cusp * (1.0 + mls_slicer::MEASURE_TOLERANCE);
    assert!(stack.measured_cusp <= bound, "{stack:?}");
    assert!(
        uniform > result.layers.len(),
        "{uniform} uniform vs {}",
        result.layers.len()
    );
    // θ is steep at the poles and near 0 at the equator.
    let (lo, hi) = analysis
        .rows
        .iter()
        .filter(|r| r.theta.is_finite())
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), r| {
            (lo.min(r.theta.abs()), hi.max(r.theta.abs()))
        });
    assert!(lo < 20.0 && hi > 60.0, "|θ| from {lo} to {hi}");
}

#[test]
fn layer_selection_is_clamped() {
    let mut model = sliced_sphere();
    let n = model.doc.result.as_ref().unwrap().layers.len();
    model.apply(Command::SelectLayer(10_000));
    assert_eq!(model.state.layer, n - 1);
    model.apply(Command::StepLayer(5));
    assert_eq!(model.state.layer, n - 1);
    model.apply(Command::StepLayer(-3));
    assert_eq!(model.state.layer, n - 4);
    model.apply(Command::StepLayer(-1_000_000));
    assert_eq!(model.state.layer, 0);
    assert_eq!(model.layer().unwrap().index, 0);
}

#[test]
fn every_format_is_exported_and_json_reads_back() {
    let mut model = sliced_sphere();
    let dir = tempfile::tempdir().unwrap();
    for format in Format::ALL {
        let path = dir.path().join(format!("out.{}", extension(format)));
        model.apply(Command::Export {
            path: path.clone(),
            format,
        });
        assert!(!model.status.error, "{format}: {:?}", model.status);
        assert!(std::fs::metadata(&path).unwrap().len() > 100, "{format}");
        // Atomic: no temporary file is left beside it.
        let leftovers = std::fs::read_dir(dir.path())
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .ends_with(".partial")
            })
            .count();
        assert_eq!(leftovers, 0);
    }
    // The JSON is the CLI's own writer's output, byte for byte.
    let original = model.doc.result.clone().unwrap();
    let mut expected = Vec::new();
    mls_slicer::write_json(&mut expected, &original).unwrap();
    let json = dir.path().join("out.json");
    assert_eq!(std::fs::read(&json).unwrap(), expected);

    // Opening it gives the same result, without a cloud.
    let mut reopened = Model::new(ViewerState::default());
    reopened.apply(Command::Open(Source::parse(json.to_str().unwrap())));
    reopened.wait_idle();
    assert!(!reopened.status.error, "{:?}", reopened.status);
    assert_eq!(reopened.doc.result.as_ref(), Some(&original));
    assert!(reopened.doc.cloud.is_none());
    // A loaded result cannot be re-sliced, and says so.
    reopened.apply(Command::Slice);
    assert!(reopened.status.error);
    assert!(reopened.status.text.contains("open a point cloud"));
    // Its contours are still drawn.
    let g = Geometry::build(&reopened.doc, &reopened.state.view, reopened.axis());
    assert!(g.points.is_empty());
    assert!(!g.lines.is_empty());
}

#[test]
fn bad_inputs_give_a_status_error() {
    let mut model = Model::new(ViewerState::default());
    model.apply(Command::Open(Source::parse("/nonexistent/cloud.ply")));
    model.wait_idle();
    assert!(model.status.error);
    assert!(
        model.status.text.contains("cloud.ply"),
        "{}",
        model.status.text
    );

    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, "{\"version\": 1}").unwrap();
    model.apply(Command::Open(Source::Result(bad)));
    model.wait_idle();
    assert!(model.status.error);
    assert!(
        model.status.text.contains("not a JSON slice result"),
        "{}",
        model.status.text
    );

    model.apply(Command::Export {
        path: dir.path().join("x.cli"),
        format: Format::Cli,
    });
    assert!(model.status.error);
    assert!(!Path::new(&dir.path().join("x.cli")).exists());
}

#[test]
fn uniform_mode_and_reuse_of_the_surface() {
    let mut model = sliced_sphere();
    let surface = model
        .doc
        .surface
        .as_ref()
        .map(|(s, _)| std::sync::Arc::clone(s))
        .unwrap();
    model.state.params.mode = LayerMode::Uniform;
    model.state.params.uniform = Some(0.25);
    model.apply(Command::Slice);
    model.wait_idle();
    let result = model.doc.result.as_ref().unwrap();
    // About 1.97 high (the MLS sphere lies a little inside the samples): 8 layers, the
    // last one thinner.
    assert_eq!(result.layers.len(), 8);
    let t: Vec<f64> = result.layers.iter().map(|l| l.thickness).collect();
    let (last, rest) = t.split_last().unwrap();
    assert!(rest.iter().all(|d| (d - 0.25).abs() < 1e-9), "{t:?}");
    assert!(*last <= 0.25 + 1e-9, "{t:?}");
    assert!(model.doc.analysis.as_ref().unwrap().uniform.is_none());
    // Same h: the surface was reused, not rebuilt.
    let again = model.doc.surface.as_ref().map(|(s, _)| s).unwrap();
    assert!(std::sync::Arc::ptr_eq(&surface, again));
}

#[test]
fn geometry_follows_the_display_options() {
    let mut model = sliced_sphere();
    let (g, rev) = model.geometry();
    assert_eq!(g.points.len(), 3000);
    let contour_lines = g.lines.len();
    assert!(contour_lines > 0);
    // Same options: the same geometry, not rebuilt.
    let (g2, rev2) = model.geometry();
    assert_eq!(rev, rev2);
    assert!(std::sync::Arc::ptr_eq(&g, &g2));

    model.state.view.normals = true;
    model.state.view.planes = true;
    let (g3, rev3) = model.geometry();
    assert_ne!(rev, rev3);
    let layers = model.doc.result.as_ref().unwrap().layers.len();
    // 3000 points: every one gets a normal (at most 5000 are drawn).
    assert_eq!(g3.lines.len(), contour_lines + 2 * 3000 + 8 * layers);

    model.state.view.color = ColorMode::Curvature;
    let (g4, _) = model.geometry();
    assert_ne!(g4.points[0][3..], g.points[0][3..]);
    // A sphere's vertical curvature is about −1 everywhere: every point got a sample's
    // value (none left grey) and they are all on the convex (red) side.
    assert!(
        g4.points.iter().all(|v| v[3] > v[5]),
        "convex points are red"
    );
}

#[test]
fn with_a_process_the_layer_view_has_toolpaths() {
    use mls_slicer::{PathRole, ProcessKind};
    let mut state = ViewerState {
        auto_slice: true,
        ..ViewerState::default()
    };
    state.params.process = ProcessKind::Fdm;
    state.params.units = Some(10.0);
    let mut model = Model::new(state);
    model.apply(Command::Open(Source::parse("synth:sphere:3000")));
    model.wait_idle();
    assert!(!model.status.error, "{:?}", model.status);
    let n = model.doc.result.as_ref().unwrap().layers.len();
    let toolpaths = model.doc.toolpaths.as_ref().unwrap();
    assert_eq!(toolpaths.layers.len(), n);
    model.apply(Command::SelectLayer(n / 2));
    let layer = model.layer_toolpaths().unwrap();
    assert!(layer.paths.iter().any(|p| p.role == PathRole::WallOuter));
    assert!(layer.paths.iter().any(|p| p.role == PathRole::Fill));
    assert!(
        mlsslice_viewer::panels::layer::layer_summary(&model)
            .unwrap()
            .contains("toolpaths")
    );
    // Back to contours: no toolpaths after the next slice.
    model.state.params.process = ProcessKind::Contours;
    model.apply(Command::Slice);
    model.wait_idle();
    assert!(model.doc.toolpaths.is_none());
}

/// Issue 30, the 3D view's overhangs: an FDM slice of a sphere has overhangs (its lower
/// cap), and turning `overhangs` on adds their outlines to the lines drawn, each at a
/// layer's height within the part.
#[test]
fn the_3d_view_outlines_the_overhangs_of_an_fdm_slice() {
    let mut state = ViewerState {
        auto_slice: true,
        ..ViewerState::default()
    };
    state.params.process = mls_slicer::ProcessKind::Fdm;
    state.params.units = Some(20.0);
    let mut model = Model::new(state);
    model.apply(Command::Open(Source::parse("synth:sphere:3000")));
    model.wait_idle();
    assert!(!model.status.error, "{:?}", model.status);
    let tp = model
        .doc
        .toolpaths
        .as_ref()
        .expect("an FDM slice has toolpaths");
    let rings: usize = tp.layers.iter().map(|l| l.overhang.len()).sum();
    assert!(rings > 0, "a sphere's lower cap overhangs");
    let mut view = model.state.view;
    view.overhangs = false;
    let off = Geometry::build(&model.doc, &view, model.axis()).lines.len();
    view.overhangs = true;
    let on = Geometry::build(&model.doc, &view, model.axis()).lines.len();
    let segments: usize = tp
        .layers
        .iter()
        .flat_map(|l| &l.overhang)
        .map(Vec::len)
        .sum();
    assert_eq!(on - off, 2 * segments, "{on} vs {off} lines");
}

/// Issue 30, the layer view's supports: a sphere sliced for FDM with buildplate supports
/// has support and interface paths under its lower cap, none without.
#[test]
fn supports_chosen_in_the_viewer_are_drawn_in_the_layer_view() {
    use mls_slicer::{PathRole, SupportMode};
    let mut state = ViewerState {
        auto_slice: true,
        ..ViewerState::default()
    };
    state.params.process = mls_slicer::ProcessKind::Fdm;
    state.params.units = Some(20.0);
    state.params.supports = SupportMode::Buildplate;
    let mut model = Model::new(state);
    model.apply(Command::Open(Source::parse("synth:sphere:3000")));
    model.wait_idle();
    assert!(!model.status.error, "{:?}", model.status);
    let count = |model: &Model, role: PathRole| -> usize {
        model.doc.toolpaths.as_ref().map_or(0, |tp| {
            tp.layers
                .iter()
                .flat_map(|l| &l.paths)
                .filter(|p| p.role == role)
                .count()
        })
    };
    assert!(
        count(&model, PathRole::Support) > 0,
        "support under the cap"
    );
    assert!(
        count(&model, PathRole::SupportInterface) > 0,
        "an interface"
    );
    model.state.params.supports = SupportMode::None;
    model.apply(Command::Slice);
    model.wait_idle();
    assert_eq!(count(&model, PathRole::Support), 0);
}
