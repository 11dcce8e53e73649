//! Headless UI tests with egui_kittest: no window, no GPU (the 3D view uses its CPU
//! fallback). They click and type through the accessibility tree and check the model.

use std::sync::{Arc, Mutex};
use std::time::Duration;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use mlsslice_viewer::panels::params::params_ui;
use mlsslice_viewer::{
    Command, LayerMode, Model, RunMode, SliceParams, Source, ViewerApp, ViewerState,
};

#[test]
fn choosing_uniform_layers_shows_the_thickness_field() {
    let mut harness = Harness::new_ui_state(
        |ui, p: &mut SliceParams| {
            params_ui(ui, p);
        },
        SliceParams::default(),
    );
    assert!(harness.query_by_label("thickness").is_none());
    harness.get_by_label("uniform").click();
    harness.run();
    assert_eq!(harness.state().mode, LayerMode::Uniform);
    assert!(harness.query_by_label("thickness").is_some());
    harness.get_by_label("y").click();
    harness.run();
    assert_eq!(harness.state().axis, mlsslice_viewer::Axis::Y);
}

#[test]
fn unticking_auto_gives_a_value() {
    let mut harness = Harness::new_ui_state(
        |ui, p: &mut SliceParams| {
            params_ui(ui, p);
        },
        SliceParams::default(),
    );
    // Three "auto" boxes: cusp, chord, h.
    let boxes = harness.get_all_by_label("auto").count();
    assert_eq!(boxes, 3);
    harness.get_all_by_label("auto").next().unwrap().click();
    harness.run();
    assert_eq!(harness.state().cusp, Some(0.01));
    assert_eq!(harness.state().chord, None);
}

fn app_harness(model: Model) -> Harness<'static, ViewerApp> {
    let outcome = Arc::new(Mutex::new(None));
    Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_eframe(move |cc| ViewerApp::new(cc, model, RunMode::Interactive, outcome))
}

/// Steps the UI until the model's job is done (the job runs on its own thread; the UI
/// keeps answering meanwhile, which is what this also checks).
fn step_until_idle(harness: &mut Harness<'_, ViewerApp>) {
    for _ in 0..6000 {
        harness.step();
        if !harness.state().model.busy() {
            harness.run_steps(3);
            return;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    panic!(
        "the job did not finish: {}",
        harness.state().model.status.text
    );
}

#[test]
fn open_a_shape_slice_it_and_move_through_the_layers() {
    let model = Model::new(ViewerState {
        auto_slice: true,
        ..ViewerState::default()
    });
    let mut harness = app_harness(model);
    harness.run_steps(2);
    assert!(!harness.state().has_gpu(), "kittest has no GL context");
    assert!(
        harness
            .query_by_label_contains("no GL: CPU fallback")
            .is_some()
    );
    // Slice is disabled until a cloud is open.
    assert!(harness.query_by_label("no layers yet").is_some());

    harness
        .get_by_role_and_label(egui::accesskit::Role::TextInput, "File")
        .focus();
    harness.run_steps(1);
    harness
        .get_by_role_and_label(egui::accesskit::Role::TextInput, "File")
        .type_text("synth:sphere:3000");
    harness.run_steps(2);
    harness.get_by_label("Open").click();
    harness.run_steps(2);
    step_until_idle(&mut harness);

    let n = harness
        .state()
        .model
        .doc
        .result
        .as_ref()
        .map_or(0, |r| r.layers.len());
    assert!(
        n > 10,
        "{} layers; status {:?}",
        n,
        harness.state().model.status
    );
    assert!(harness.query_by_label("no layers yet").is_none());
    assert!(
        harness
            .query_by_label_contains("uniform layers meet the same measured cusp bound from")
            .is_some(),
        "the plots show the uniform comparison"
    );
    assert!(harness.query_by_label_contains("layer 0 at").is_some());

    // Arrow keys move the layer (no widget has focus once the text field is left).
    harness.state_mut().model.apply(Command::SelectLayer(3));
    harness.run_steps(2);
    assert!(harness.query_by_label_contains("layer 3 at").is_some());
    harness.key_press(egui::Key::ArrowUp);
    harness.run_steps(2);
    assert_eq!(harness.state().model.state.layer, 4);
    assert!(harness.query_by_label_contains("layer 4 at").is_some());
    harness.key_press(egui::Key::ArrowDown);
    harness.run_steps(1);
    harness.key_press(egui::Key::ArrowDown);
    harness.run_steps(2);
    assert_eq!(harness.state().model.state.layer, 2);
    // The sphere's contours are closed loops: the summary says so.
    assert!(
        harness
            .query_by_label_contains("(0 holes, 0 open)")
            .is_some()
    );
}

#[test]
fn the_layer_slider_selects_a_layer() {
    let mut model = Model::new(ViewerState {
        auto_slice: true,
        ..ViewerState::default()
    });
    model.apply(Command::Open(Source::parse("synth:sphere:3000")));
    model.wait_idle();
    let n = model.doc.result.as_ref().map_or(0, |r| r.layers.len());
    assert!(n > 10);
    let mut harness = app_harness(model);
    harness.run_steps(2);
    harness
        .get_by_role_and_label(egui::accesskit::Role::Slider, "Layer")
        .set_value_accesskit(5.0);
    harness.run_steps(2);
    assert_eq!(harness.state().model.state.layer, 5);
    assert!(harness.query_by_label_contains("layer 5 at").is_some());
    // Out of range: clamped to the last layer.
    harness
        .get_by_role_and_label(egui::accesskit::Role::Slider, "Layer")
        .set_value_accesskit(1e6);
    harness.run_steps(2);
    assert_eq!(harness.state().model.state.layer, n - 1);
}

#[test]
fn cancel_stops_the_slicing() {
    let mut model = Model::new(ViewerState::default());
    model.apply(Command::Open(Source::parse("synth:sphere:20000")));
    model.wait_idle();
    // A fine cusp: many layers, so the run takes long enough to cancel.
    model.state.params.cusp = Some(0.0005);
    let mut harness = app_harness(model);
    harness.run_steps(2);
    harness.get_by_label("Slice").click();
    harness.run_steps(2);
    assert!(harness.state().model.busy());
    harness.get_by_label("Cancel").click();
    harness.run_steps(1);
    step_until_idle(&mut harness);
    let model = &harness.state().model;
    assert_eq!(model.status.text, "cancelled", "{:?}", model.status);
    assert!(model.doc.result.is_none());
}

/// Issue 30: with FDM chosen the panel offers the supports, and the choice reaches the
/// job's machine settings as `--supports` would.
#[test]
fn fdm_offers_supports_and_the_choice_reaches_the_job() {
    let mut harness = Harness::new_ui_state(
        |ui, p: &mut SliceParams| {
            params_ui(ui, p);
        },
        SliceParams::default(),
    );
    assert!(harness.query_by_label("buildplate").is_none());
    harness.get_by_label("fdm").click();
    harness.run();
    harness.get_by_label("buildplate").click();
    harness.run();
    assert_eq!(
        harness.state().supports,
        mls_slicer::SupportMode::Buildplate
    );
    let settings = harness.state().settings(1.0);
    assert_eq!(
        settings.machine.supports,
        Some(mls_slicer::SupportMode::Buildplate)
    );
}
