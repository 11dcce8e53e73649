//! `mlsslice-view [INPUT] [--screenshot FILE.png | --bench-frames N] …`: parse, run the
//! eframe app, map the outcome to an exit code.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::{Arc, Mutex};

use clap::Parser;
use mlsslice_viewer::{Axis, ColorMode, Command, Model, RunMode, Source, ViewerApp, ViewerState};

/// An egui inspector for point clouds, MLS surfaces and slices.
#[derive(Debug, Parser)]
#[command(name = "mlsslice-view", version)]
struct Args {
    /// A point cloud (PLY, XYZ/CSV/TXT, PCD, OBJ), `synth:SHAPE[:N]`, or a JSON result.
    input: Option<String>,
    /// Render one frame (after loading and slicing) to this PNG and exit.
    #[arg(long, value_name = "FILE.png")]
    screenshot: Option<PathBuf>,
    /// Orbit this many frames once loaded and sliced, print the frame times, exit.
    #[arg(long, value_name = "N", conflicts_with = "screenshot")]
    bench_frames: Option<usize>,
    /// Window size in points, `WIDTHxHEIGHT`.
    #[arg(long, default_value = "1400x900")]
    size: String,
    /// Do not slice on opening (the Slice button does).
    #[arg(long)]
    no_slice: bool,
    /// Build axis.
    #[arg(long, value_parser = ["x", "y", "z"], default_value = "z")]
    axis: String,
    /// Cusp height δ (default: 0.5% of the height).
    #[arg(long)]
    cusp: Option<f64>,
    /// Gaussian scale h (default: automatic).
    #[arg(long)]
    h: Option<f64>,
    /// Colour the points by curvature instead of height.
    #[arg(long)]
    curvature: bool,
    /// Show the normals.
    #[arg(long)]
    normals: bool,
    /// Show the slicing planes.
    #[arg(long)]
    planes: bool,
    /// The layer to show first (default: the middle one in screenshots).
    #[arg(long)]
    layer: Option<usize>,
    /// What the layers are made into: `contours` (default), `fdm` or `slm` (the layer view
    /// shows the toolpaths).
    #[arg(long, value_parser = ["contours", "fdm", "slm"], default_value = "contours")]
    process: String,
    /// Size of one input unit in mm, for a process (1000 for metres).
    #[arg(long)]
    units: Option<f64>,
    /// FDM: where supports stand, as `mlsslice slice --supports`.
    #[arg(long, value_parser = ["none", "buildplate", "everywhere"], default_value = "none")]
    supports: String,
    /// FDM: outline the overhangs in the 3D view.
    #[arg(long)]
    overhangs: bool,
}

fn parse_size(text: &str) -> Option<[f32; 2]> {
    let (w, h) = text.split_once(['x', 'X'])?;
    let (w, h) = (w.trim().parse::<f32>().ok()?, h.trim().parse::<f32>().ok()?);
    (w >= 200.0 && h >= 150.0).then_some([w, h])
}

fn main() -> ExitCode {
    let args = Args::parse();
    let Some(size) = parse_size(&args.size) else {
        eprintln!(
            "mlsslice-view: --size {:?}: expected WIDTHxHEIGHT, at least 200x150",
            args.size
        );
        return ExitCode::from(2);
    };
    let mut state = ViewerState {
        auto_slice: !args.no_slice,
        ..ViewerState::default()
    };
    state.params.axis = match args.axis.as_str() {
        "x" => Axis::X,
        "y" => Axis::Y,
        _ => Axis::Z,
    };
    state.params.cusp = args.cusp;
    state.params.process = match args.process.as_str() {
        "fdm" => mls_slicer::ProcessKind::Fdm,
        "slm" => mls_slicer::ProcessKind::Slm,
        _ => mls_slicer::ProcessKind::Contours,
    };
    state.params.units = args.units;
    state.params.supports = match args.supports.as_str() {
        "buildplate" => mls_slicer::SupportMode::Buildplate,
        "everywhere" => mls_slicer::SupportMode::Everywhere,
        _ => mls_slicer::SupportMode::None,
    };
    state.view.overhangs = args.overhangs;
    state.params.h = args.h;
    state.view.normals = args.normals;
    state.view.planes = args.planes;
    if args.curvature {
        state.view.color = ColorMode::Curvature;
    }
    let mode = match (&args.screenshot, args.bench_frames) {
        (Some(path), _) => RunMode::Screenshot(path.clone()),
        (None, Some(n)) => RunMode::Bench(n.max(2)),
        (None, None) => RunMode::Interactive,
    };
    if mode != RunMode::Interactive && args.input.is_none() {
        eprintln!("mlsslice-view: --screenshot and --bench-frames need an INPUT");
        return ExitCode::from(2);
    }
    let mut model = Model::new(state);
    if let Some(input) = &args.input {
        model.apply(Command::Open(Source::parse(input)));
    }
    if mode != RunMode::Interactive {
        // Load and slice before the window opens, so the frames measure drawing only.
        model.wait_idle();
        let n = model.doc.result.as_ref().map_or(0, |r| r.layers.len());
        model.apply(Command::SelectLayer(args.layer.unwrap_or(n / 2)));
    } else if let Some(layer) = args.layer {
        model.state.layer = layer;
    }

    let outcome: mlsslice_viewer::Outcome = Arc::new(Mutex::new(None));
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("mlsslice-view")
            .with_inner_size(size)
            .with_drag_and_drop(true),
        renderer: eframe::Renderer::Glow,
        depth_buffer: 24,
        ..eframe::NativeOptions::default()
    };
    let shared = Arc::clone(&outcome);
    let run = eframe::run_native(
        "mlsslice-view",
        options,
        Box::new(move |cc| {
            // Screenshots look the same whatever the desktop's scale.
            if mode != RunMode::Interactive {
                cc.egui_ctx.set_pixels_per_point(1.0);
            }
            Ok(Box::new(ViewerApp::new(cc, model, mode, shared)))
        }),
    );
    if let Err(e) = run {
        eprintln!("mlsslice-view: cannot open a window: {e}");
        return ExitCode::FAILURE;
    }
    let result = outcome.lock().ok().and_then(|mut o| o.take());
    match result {
        Some(Ok(report)) => {
            println!("{report}");
            ExitCode::SUCCESS
        }
        Some(Err(e)) => {
            eprintln!("mlsslice-view: {e}");
            ExitCode::FAILURE
        }
        None if args.screenshot.is_some() || args.bench_frames.is_some() => {
            eprintln!("mlsslice-view: the window closed before the frame was rendered");
            ExitCode::FAILURE
        }
        None => ExitCode::SUCCESS,
    }
}
