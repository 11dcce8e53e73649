//! docs/process.md: the process stage against exact geometry (deposited volume, the outer
//! perimeter's offset, hatch coverage), the bunny turned into G-code, the stage's cost
//! against the slicing, and pictures of one layer's toolpaths (docs/img/process-*.svg).
//!
//! Run: `cargo run --release -p mlsslice-experiments --bin process > docs/process.md`
//! (about two minutes on two cores; the bunny's part is skipped without ../shared/data).

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use anyhow::Context as _;
use mls_core::{MlsSurface, Real, SurfaceOptions, Vec3, read_cloud};
use mls_slicer::{
    GcodeScripts, MachineSettings, ProcessKind, ProcessOptions, Silent, SliceSettings, SvgLayout,
    SvgOptions, toolpaths, write_fdm_gcode, write_toolpaths_svg,
};
use mlsslice_experiments::{
    HatchLayer, bunny_path, deposited_at, deposited_volume, hatch_layer, outer_wall_offset_error,
    process_shapes, slice_shape,
};

/// mm per unit of the unit-sized shapes.
const UNITS: Real = 10.0;

fn median(mut v: Vec<Real>) -> Real {
    v.sort_by(Real::total_cmp);
    v[v.len() / 2]
}

#[allow(clippy::too_many_lines)]
fn main() -> anyhow::Result<()> {
    let docs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs");
    let mut md = String::new();
    writeln!(md, "# The process stage: from contours to a buildable file")?;
    writeln!(md)?;
    writeln!(
        md,
        "Made by `cargo run --release -p mlsslice-experiments --bin process > docs/process.md`; the \
         same checks run as tests (`cargo test -p mlsslice-experiments --test process`, the G-code \
         checker in `crates/slicer-cli/tests/output/fdm_gcode.rs`, the colain reader in \
         `crates/conformance`)."
    )?;
    writeln!(md)?;
    writeln!(
        md,
        "Per layer: the closed contours as a region (i_overlay, even-odd) → compensation (outer \
         loops in and holes out by half the line width, or the SLM beam offset; islands narrower \
         than that are dropped and counted) → FDM: perimeters a spacing apart (PrusaSlicer's \
         spacing w − h(1 − π/4), an inner loop only where it fits), solid skins where the layers \
         within the skin thickness above or below (in mm, whatever their heights) do not cover, \
         rectilinear infill at 45°/135° on alternate layers, joined by travel inside the part; \
         SLM: the compensated contours and hatches rotating by 67° a layer. E of each move = its \
         length × ((w − h) h + π h²/4) / filament area."
    )?;
    writeln!(md)?;

    // 1. Volumes, perimeters.
    writeln!(
        md,
        "## Deposited volume against the exact volume (FDM, defaults)"
    )?;
    writeln!(md)?;
    writeln!(
        md,
        "Unit shapes of `mls_core::synth` at `--units {UNITS}` (20 000 quasi-uniform points with \
         exact normals), sliced with the FDM defaults (0.4 mm nozzle, 0.45 mm lines, layers \
         0.05–0.3 mm, cusp 0.1 mm, first layer 0.2 mm, 2 perimeters, 0.8/0.6 mm skins). Exact \
         volumes in closed form (sphere 4/3 π r³, torus 2π² R r²; the can and the cup as π ∮ ρ² dz \
         over their profile's lines and arcs). Deposited = Σ E × filament area of the G-code's \
         moves after the start script. \"Linear\" is perimeters + skins + 0.2 × rest: the \
         volume at `--infill 0` plus 0.2 × (full − that)."
    )?;
    writeln!(md)?;
    writeln!(
        md,
        "| shape | layers | exact mm³ | `--infill 1` mm³ | error | `--infill 0.2` mm³ | linear mm³ | error | outer wall − w/2 |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|")?;
    let mut fdm_result = None;
    for shape in process_shapes()? {
        let settings = SliceSettings::default()
            .with_process(ProcessKind::Fdm)
            .with_units(Some(UNITS));
        let (result, opts) = slice_shape(&shape.shape, 20_000, &settings)?;
        let ProcessOptions::Fdm(o) = opts.process else {
            anyhow::bail!("not fdm");
        };
        let volume = |infill: Real| deposited_at(&result, &o, infill, UNITS);
        let exact = shape.volume * UNITS.powi(3);
        let (full, _) = volume(1.0)?;
        let (hollow, _) = volume(0.0)?;
        let (default, t) = volume(MachineSettings::DEFAULT_INFILL)?;
        let linear = hollow + MachineSettings::DEFAULT_INFILL * (full - hollow);
        let worst = outer_wall_offset_error(&result, &t, o.line_width, UNITS)?;
        writeln!(
            md,
            "| {} | {} | {exact:.0} | {full:.0} | {:+.2}% | {default:.0} | {linear:.0} | {:+.2}% | ± {worst:.4} mm |",
            shape.name,
            result.layers.len(),
            100.0 * (full / exact - 1.0),
            100.0 * (default / linear - 1.0)
        )?;
        if shape.name == "cup" {
            fdm_result = Some((t, result.layers.len()));
        }
    }
    writeln!(md)?;
    writeln!(
        md,
        "The outer wall's centre line is measured at every vertex of every layer against the \
         layer's contour (tolerance in the tests: ±10% of the 0.45 mm width). The can's wall \
         against the exact radius: `cargo test -p mlsslice-experiments --test process` \
         (`the_outer_perimeter_of_the_can_lies_half_a_width_inside_the_exact_wall`)."
    )?;
    writeln!(md)?;

    // Picture of a cup layer.
    if let Some((t, n)) = &fdm_result {
        let svg_path = docs.join("img/process-cup-layer.svg");
        let layer = n / 3;
        let mut f = std::io::BufWriter::new(std::fs::File::create(&svg_path)?);
        write_toolpaths_svg(
            &mut f,
            t,
            &SvgOptions::default()
                .with_layout(SvgLayout::OneLayer(layer))
                .with_cell_px(640.0)
                .with_decimals(4),
        )?;
        writeln!(
            md,
            "![Layer {layer} of the hollow cup at --infill 0.2: outer walls (red), inner walls (orange), sparse infill (green)](img/process-cup-layer.svg)"
        )?;
        writeln!(md)?;
    }

    // 2. SLM hatches.
    writeln!(md, "## SLM: hatches inside their contours, covering them")?;
    writeln!(md)?;
    writeln!(
        md,
        "At `--units 4` (8 mm parts), `--process slm --z-step 0.01`: layers 0.02–0.06 mm on whole \
         0.01 mm steps, beam offset 0.05 mm, hatch spacing 0.1 mm rotating 67° a layer. Inside: the \
         length of every hatch segment inside its layer's compensated contours (i_overlay clip) \
         over its length. Coverage: Σ length × spacing / contour area, over all layers and the \
         worst layer at least two spacings wide on average (2 × area / perimeter; narrower \
         slivers, the top of a rim's fillet, are the contour scan's)."
    )?;
    writeln!(md)?;
    writeln!(
        md,
        "| shape | layers | hatches | inside | coverage, all layers | worst layer | slivers |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|")?;
    let mut slm_paths = None;
    for shape in process_shapes()? {
        let mut machine = MachineSettings::default();
        machine.z_step = Some(0.01);
        let settings = SliceSettings::default()
            .with_process(ProcessKind::Slm)
            .with_units(Some(4.0))
            .with_machine(machine);
        let (result, opts) = slice_shape(&shape.shape, 20_000, &settings)?;
        let ProcessOptions::Slm(o) = opts.process else {
            anyhow::bail!("not slm");
        };
        let t = toolpaths(&result, &opts.process, 4.0)?;
        let (mut area, mut covered, mut worst, mut inside_min, mut slivers): (
            Real,
            Real,
            Real,
            Real,
            usize,
        ) = (0.0, 0.0, 0.0, 1.0, 0);
        for layer in &t.layers {
            let HatchLayer {
                length,
                inside,
                area: a,
                perimeter,
            } = hatch_layer(layer)?;
            if length > 0.0 {
                inside_min = inside_min.min(inside / length);
            }
            area += a;
            covered += length * o.hatch_spacing;
            if 2.0 * a >= 2.0 * o.hatch_spacing * perimeter {
                worst = worst.max((length * o.hatch_spacing / a - 1.0).abs());
            } else {
                slivers += 1;
            }
        }
        writeln!(
            md,
            "| {} | {} | {} | {:.6} | {:+.3}% | {:.3}% | {slivers} |",
            shape.name,
            t.layers.len(),
            t.stats.hatches,
            inside_min,
            100.0 * (covered / area - 1.0),
            100.0 * worst
        )?;
        if shape.name == "can" {
            slm_paths = Some(t);
        }
    }
    writeln!(md)?;
    if let Some(t) = &slm_paths {
        let svg_path = docs.join("img/process-slm-layer.svg");
        let mut f = std::io::BufWriter::new(std::fs::File::create(&svg_path)?);
        write_toolpaths_svg(
            &mut f,
            t,
            &SvgOptions::default()
                .with_layout(SvgLayout::OneLayer(t.layers.len() / 2))
                .with_cell_px(480.0)
                .with_stroke_px(0.6),
        )?;
        writeln!(
            md,
            "![An SLM layer of the can: beam-compensated contour (blue) and hatches (cyan)](img/process-slm-layer.svg)"
        )?;
        writeln!(md)?;
    }

    // 3. The bunny.
    if let Some(bunny) = bunny_path() {
        writeln!(md, "## The bunny, scan to G-code")?;
        writeln!(md)?;
        writeln!(
            md,
            "`mlsslice slice bun_zipper.ply -o bunny.gcode --units 1000 --axis 0,1,0` (metres, +y up; \
             the FDM defaults). Times of `slice()` (samples, plan, contours) and of `toolpaths()` (the \
             process stage), the median of three runs each on the same pool, alternating; the \
             criterion benchmark is `cargo bench --bench process`."
        )?;
        writeln!(md)?;
        let cloud = read_cloud(&bunny).context("reading the bunny")?;
        let surface = MlsSurface::new(cloud, &SurfaceOptions::default())?;
        let opts = SliceSettings::default()
            .with_axis(Vec3::Y)
            .with_process(ProcessKind::Fdm)
            .with_units(Some(1000.0))
            .resolve(&surface)?;
        writeln!(
            md,
            "| threads | slice s | toolpaths s | toolpaths / slice |"
        )?;
        writeln!(md, "|---|---|---|---|")?;
        let mut kept = None;
        for threads in [1usize, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()?;
            let (mut ts, mut tt) = (Vec::new(), Vec::new());
            for _ in 0..3 {
                let t0 = Instant::now();
                let (result, _) = pool.install(|| mls_slicer::slice(&surface, &opts, &Silent))?;
                ts.push(t0.elapsed().as_secs_f64());
                let t0 = Instant::now();
                let paths = pool.install(|| toolpaths(&result, &opts.process, opts.units_mm))?;
                tt.push(t0.elapsed().as_secs_f64());
                kept = Some((result, paths));
            }
            let (s, t) = (median(ts), median(tt));
            writeln!(
                md,
                "| {threads} | {s:.2} | {t:.2} | {:.1}% |",
                100.0 * t / s
            )?;
        }
        writeln!(md)?;
        if let Some((result, paths)) = kept {
            let ProcessOptions::Fdm(o) = opts.process else {
                anyhow::bail!("not fdm");
            };
            let mut g = Vec::new();
            write_fdm_gcode(&mut g, &paths, &o, &GcodeScripts::default())?;
            let g = String::from_utf8(g)?;
            let st = paths.stats;
            let (hmin, hmax) = paths
                .layers
                .iter()
                .fold((Real::INFINITY, 0.0_f64), |(a, b), l| {
                    (a.min(l.height), b.max(l.height))
                });
            writeln!(
                md,
                "{} layers from {hmin:.3} to {hmax:.3} mm (first {:.3} mm), {} islands, {} open contours \
                 written as single lines (the scan's holes in the base), {} islands dropped as narrower than \
                 the line, {:.0} mm² of skin and {:.0} mm² of sparse infill over the layers; {} lines of \
                 G-code, {:.1} m of filament ({:.0} cm³).",
                result.layers.len(),
                paths.layers.first().map_or(0.0, |l| l.height),
                st.islands,
                st.open_lines,
                st.dropped_features,
                st.skin_area,
                st.fill_area,
                g.lines().count(),
                deposited_volume(&g, o.filament)
                    / (std::f64::consts::PI * 0.25 * o.filament * o.filament)
                    / 1000.0,
                deposited_volume(&g, o.filament) / 1000.0
            )?;
            writeln!(md)?;
            let layer = paths.layers.len() * 2 / 5;
            let svg_path = docs.join("img/process-bunny-layer.svg");
            let mut f = std::io::BufWriter::new(std::fs::File::create(&svg_path)?);
            write_toolpaths_svg(
                &mut f,
                &paths,
                &SvgOptions::default()
                    .with_layout(SvgLayout::OneLayer(layer))
                    .with_cell_px(720.0)
                    .with_decimals(3),
            )?;
            writeln!(
                md,
                "![Layer {layer} of the bunny: outer and inner walls, sparse infill, skin](img/process-bunny-layer.svg)"
            )?;
            writeln!(md)?;
        }
    } else {
        writeln!(
            md,
            "(The bunny's part is skipped: the data directory is absent.)"
        )?;
    }
    writeln!(md, "## What is not done")?;
    writeln!(md)?;
    writeln!(
        md,
        "- Thin walls between one and two line widths print as two overlapping outer loops (no \
           single-line thin-wall or gap fill).\n\
         - Open contours (scan holes) are single lines: a layer whose outline is open (the bunny's \
           base) gets no perimeters, skin or infill there; `--close-gaps` bridges gaps first.\n\
         - The process offsets the layer's outline as sliced: with `--containment excess` or \
           `deficient` that is the union or intersection of the sections over the layer, so the \
           compensated part stays outside or inside the scan up to the MLS deviation; open \
           contours are not contained.\n\
         - No supports, bridges, ironing, seam alignment or acceleration-aware speeds."
    )?;
    print!("{md}");
    Ok(())
}
