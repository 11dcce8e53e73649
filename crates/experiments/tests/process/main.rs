//! The process stage against exact geometry (issue 11): deposited volume at full infill
//! against the exact volume of a sphere, a can, a torus and a hollow cup; the default
//! density against perimeters + skins + density × rest; the outer perimeter half a line
//! width inside the contour; layer heights within the process's limits; SLM hatches
//! inside their compensated contours and covering them. The figures are
//! `docs/process.md`'s (`cargo run --release -p mlsslice-experiments --bin process`).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stderr,
    reason = "tests: a failed unwrap is a failed test; the measured figures go to stderr"
)]

use mls_core::Real;
use mls_slicer::{
    FdmOptions, MachineSettings, PathRole, ProcessKind, ProcessLimits, ProcessOptions, SliceResult,
    SliceSettings, Toolpaths, toolpaths,
};
use mlsslice_experiments::{
    HatchLayer, ProcessShape, deposited_at, hatch_layer, outer_wall_offset_error, process_shapes,
    slice_shape,
};

/// mm per shape unit: the unit shapes become 20 mm parts.
const UNITS: Real = 10.0;
/// Points per shape.
const POINTS: usize = 20_000;

fn fdm(opts: &mls_slicer::SliceOptions) -> FdmOptions {
    match opts.process {
        ProcessOptions::Fdm(o) => o,
        other => panic!("not fdm: {other:?}"),
    }
}

/// The shape sliced for FDM with the defaults, in mm through `UNITS`.
fn fdm_slice(shape: &ProcessShape) -> (SliceResult, FdmOptions) {
    let settings = SliceSettings::default()
        .with_process(ProcessKind::Fdm)
        .with_units(Some(UNITS));
    let (result, opts) = slice_shape(&shape.shape, POINTS, &settings).unwrap();
    (result, fdm(&opts))
}

fn volume_at(result: &SliceResult, o: &FdmOptions, infill: Real) -> (Real, Toolpaths) {
    deposited_at(result, o, infill, UNITS).unwrap()
}

#[test]
fn fdm_volumes_perimeters_and_layer_heights_against_exact_shapes() {
    for shape in process_shapes().unwrap() {
        let (result, o) = fdm_slice(&shape);
        let exact = shape.volume * UNITS.powi(3);

        // Every layer within the process's limits.
        let limits = ProcessLimits::fdm(o.nozzle);
        for l in &result.layers {
            assert!(
                limits.admits(l.thickness * UNITS),
                "{}: layer {} is {} mm",
                shape.name,
                l.index,
                l.thickness * UNITS
            );
        }

        // Full infill: the deposited volume is the part's.
        let (full, _) = volume_at(&result, &o, 1.0);
        let err = full / exact - 1.0;
        eprintln!(
            "{}: exact {exact:.0} mm³, deposited at --infill 1 {full:.0} mm³ ({:+.2}%)",
            shape.name,
            100.0 * err
        );
        assert!(err.abs() < 0.10, "{}: {:+.2}%", shape.name, 100.0 * err);

        // The default density: perimeters + skins + density × the rest, i.e. linear in
        // the density between no infill (perimeters and skins) and full — for the plain
        // lines (`--infill-overlap 0`); the default anchors add their joins and overlap
        // on top, by design (reported, and tested in process/anchors.rs).
        let mut plain = o;
        plain.quality = plain.quality.with_infill_overlap(0.0);
        let (hollow, _) = volume_at(&result, &plain, 0.0);
        let (default, _) = volume_at(&result, &plain, MachineSettings::DEFAULT_INFILL);
        let (anchored, t) = volume_at(&result, &o, MachineSettings::DEFAULT_INFILL);
        eprintln!(
            "{}: the default anchors and overlap add {:+.2}% to the plain infill's deposit",
            shape.name,
            100.0 * (anchored / default - 1.0)
        );
        let expected = hollow + MachineSettings::DEFAULT_INFILL * (full - hollow);
        let rel = default / expected - 1.0;
        eprintln!(
            "{}: at --infill {} deposited {default:.0} mm³, perimeters + skins {hollow:.0} + {} × rest = {expected:.0} mm³ ({:+.2}%)",
            shape.name,
            MachineSettings::DEFAULT_INFILL,
            MachineSettings::DEFAULT_INFILL,
            100.0 * rel
        );
        assert!(rel.abs() < 0.05, "{}: {:+.2}%", shape.name, 100.0 * rel);

        // The outer perimeter's centre line half a line width inside the contour.
        let half = 0.5 * o.line_width;
        let worst = outer_wall_offset_error(&result, &t, o.line_width, UNITS).unwrap();
        eprintln!(
            "{}: outer perimeter vertices {half} mm inside the contour ± {worst:.4} mm",
            shape.name
        );
        assert!(worst <= 0.1 * o.line_width, "{}: {worst}", shape.name);
    }
}

#[test]
fn the_outer_perimeter_of_the_can_lies_half_a_width_inside_the_exact_wall() {
    let shapes = process_shapes().unwrap();
    let can = shapes.iter().find(|s| s.name == "can").unwrap();
    let (result, o) = fdm_slice(can);
    let t = toolpaths(&result, &ProcessOptions::Fdm(o), UNITS).unwrap();
    let want = UNITS - 0.5 * o.line_width;
    let mut checked = 0;
    for (layer, lt) in result.layers.iter().zip(&t.layers) {
        // The straight wall, between the rims' fillets (z 0.2 to 1.8).
        if !(0.3..1.7).contains(&layer.slice_height) {
            continue;
        }
        for path in lt.paths.iter().filter(|p| p.role == PathRole::WallOuter) {
            for p in &path.points {
                let r = p[0].hypot(p[1]);
                assert!(
                    (r - want).abs() <= 0.1 * o.line_width,
                    "layer {}: r {r} mm, want {want} ± {}",
                    layer.index,
                    0.1 * o.line_width
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 100, "{checked} vertices");
}

#[test]
fn slm_hatches_lie_inside_their_contours_and_cover_them() {
    let shapes = process_shapes().unwrap();
    let units = 4.0;
    for name in ["can", "cup"] {
        let shape = shapes.iter().find(|s| s.name == name).unwrap();
        let mut machine = MachineSettings::default();
        machine.z_step = Some(0.01);
        let settings = SliceSettings::default()
            .with_process(ProcessKind::Slm)
            .with_units(Some(units))
            .with_machine(machine);
        let (result, opts) = slice_shape(&shape.shape, POINTS, &settings).unwrap();
        let ProcessOptions::Slm(o) = opts.process else {
            panic!("not slm")
        };
        let limits = ProcessLimits::slm();
        for l in &result.layers {
            let mm = l.thickness * units;
            assert!(limits.admits(mm), "{name}: layer {} is {mm} mm", l.index);
            assert!(
                ((mm / 0.01) - (mm / 0.01).round()).abs() < 1e-6,
                "{mm} not whole steps"
            );
        }
        let t = toolpaths(&result, &opts.process, units).unwrap();
        let (mut area, mut covered, mut worst_layer): (Real, Real, Real) = (0.0, 0.0, 0.0);
        let mut slivers = 0;
        for layer in &t.layers {
            let HatchLayer {
                length,
                inside,
                area: a,
                perimeter,
            } = hatch_layer(layer).unwrap();
            assert!(
                inside >= length * (1.0 - 1e-6) - 1e-9,
                "{name} layer {}: {} of {length} mm of hatches inside",
                layer.index,
                inside
            );
            area += a;
            covered += length * o.hatch_spacing;
            // Per layer where the region is at least two hatch spacings wide on average
            // (2 × area / perimeter): a sliver narrower than that (the top of a rim's
            // fillet) is the contour scan's, and its few hatches say nothing of coverage.
            let mean_width = 2.0 * a / perimeter.max(1e-12);
            if mean_width >= 2.0 * o.hatch_spacing {
                worst_layer = worst_layer.max((length * o.hatch_spacing / a - 1.0).abs());
            } else {
                slivers += 1;
            }
        }
        let rel = covered / area - 1.0;
        eprintln!(
            "{name} (slm): {} layers, hatches × spacing / area {:+.3}% over all layers, worst layer {:.3}% ({slivers} sliver layers under 2 spacings wide left out)",
            t.layers.len(),
            100.0 * rel,
            100.0 * worst_layer
        );
        assert!(rel.abs() < 0.03, "{name}: {:+.3}%", 100.0 * rel);
        assert!(
            worst_layer < 0.03,
            "{name}: worst layer {:.3}%",
            100.0 * worst_layer
        );
    }
}

/// Issue 29, thin walls: the pipe reducer's walls (`RevolvedShape::REDUCER_WALL`, 0.1
/// units) at 6 mm per unit are 0.6 mm thick, 1.33 line widths: too thin for two loops.
/// Rings under 1.5 lines get one closed line down the middle, from 1.5 lines to two
/// spacings two loops a quarter of the width inside each side, each line as wide as fills
/// its strip (`thin_ring`, `filling_width`). At `--infill 1` the deposited volume is
/// within 10% of the sections' area × the layer heights, of the exact shell's volume, and,
/// for the layers under 1.5 lines, of theirs.
#[test]
fn a_shell_thinner_than_two_lines_deposits_its_volume() {
    use mls_core::synth::RevolvedShape;
    use mls_slicer::LayerFrame;
    use mls_slicer::process::Section;
    const SHELL_UNITS: Real = 6.0;
    let shape = RevolvedShape::reducer();
    let exact = mlsslice_experiments::revolved_volume(&shape) * SHELL_UNITS.powi(3);
    let settings = SliceSettings::default()
        .with_process(ProcessKind::Fdm)
        .with_units(Some(SHELL_UNITS));
    // 240 000 points: about 5 point spacings across the wall. At 60 000 (2.6 spacings) the
    // kernel spans both sides of the wall and the sections come out 13.6% too wide (the
    // process then deposits −1.4% of them, +12% of the exact volume).
    let (result, opts) = slice_shape(&shape, 240_000, &settings).unwrap();
    let o = fdm(&opts);
    let frame = LayerFrame::from_axis(result.axis);
    // Per layer: the section's area × height, and whether every island is under 1.5 lines.
    let mut thin_nominal = 0.0;
    let mut thin_layers = Vec::new();
    let mut all_nominal = 0.0;
    for (i, l) in result.layers.iter().enumerate() {
        let s = Section::of_layer(l, &frame, SHELL_UNITS).unwrap();
        let v = s.region.area() * l.thickness * SHELL_UNITS;
        all_nominal += v;
        let thin =
            s.region.polygons().iter().all(|p| {
                p.holes.len() == 1 && mls_slicer::process::mean_width(p) < 1.5 * o.line_width
            });
        if thin {
            thin_nominal += v;
            thin_layers.push(i);
        }
    }
    let (_, t) = deposited_at(&result, &o, 1.0, SHELL_UNITS).unwrap();
    // The volume the thin layers' paths deposit: Σ width × height × length.
    let deposited_in = |layers: &[usize]| -> Real {
        layers
            .iter()
            .map(|&i| {
                let l = &t.layers[i];
                l.paths
                    .iter()
                    .filter(|p| p.role != PathRole::Skirt)
                    .map(|p| mls_slicer::process::cross_section(p.width, l.height) * p.length())
                    .sum::<Real>()
            })
            .sum()
    };
    let thin_deposited = deposited_in(&thin_layers);
    let all: Vec<usize> = (0..t.layers.len()).collect();
    let all_deposited = deposited_in(&all);
    let err = thin_deposited / thin_nominal.max(1e-9) - 1.0;
    eprintln!(
        "0.6 mm shell: exact {exact:.1} mm³, sections {all_nominal:.1} mm³ ({:+.2}%), deposited {all_deposited:.1} mm³ ({:+.2}% of the sections); \
         layers under 1.5 lines: {} of {}, deposited {thin_deposited:.1} of {thin_nominal:.1} mm³ ({:+.2}%)",
        100.0 * (all_nominal / exact - 1.0),
        100.0 * (all_deposited / all_nominal - 1.0),
        thin_layers.len(),
        t.layers.len(),
        100.0 * err,
    );
    let process_err = all_deposited / all_nominal - 1.0;
    assert!(process_err.abs() <= 0.10, "{:+.2}%", 100.0 * process_err);
    // Issue 29: the shell deposits its volume within 10%, and so do its thin layers.
    let exact_err = all_deposited / exact - 1.0;
    assert!(
        exact_err.abs() <= 0.10,
        "{:+.2}% of the exact",
        100.0 * exact_err
    );
    assert!(
        thin_layers.len() * 2 > t.layers.len(),
        "{} thin layers",
        thin_layers.len()
    );
    assert!(err.abs() <= 0.10, "thin layers {:+.2}%", 100.0 * err);
}
