//! The finishing steps on a sphere sliced for FDM: moves at the machine's resolution,
//! aligned seams, the skirt, the same result for any number of threads.

use mls_core::{MlsSurface, Real, SurfaceOptions, synth};

use super::*;
use crate::pipeline::layer_toolpaths;
use crate::polygon::{Point2, distance};
use crate::process::{PathRole, ProcessOptions, max_deviation};
use crate::{GcodeScripts, Silent, SliceSettings, slice, write_fdm_gcode};

/// A sphere of radius 10 mm (as a unit sphere at 10 mm per unit) sliced for FDM with
/// the defaults, and its toolpaths as the process stage makes them.
fn sphere_toolpaths() -> (Toolpaths, FdmOptions) {
    let cloud = synth::sphere(3000, 1.0, synth::Sampling::QuasiUniform);
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.15)).unwrap();
    let opts = SliceSettings::default()
        .with_process(ProcessKind::Fdm)
        .with_units(Some(10.0))
        .resolve(&surface)
        .unwrap();
    let (result, _) = slice(&surface, &opts, &Silent).unwrap();
    let ProcessOptions::Fdm(o) = opts.process else {
        panic!("{:?}", opts.process)
    };
    (
        layer_toolpaths(&result, &opts.process, opts.units_mm).unwrap(),
        o,
    )
}

/// Lengths of the extruding XY moves of a G-code program (after the start script).
fn extrusion_moves(gcode: &str) -> Vec<Real> {
    let mut at: Option<Point2> = None;
    let mut out = Vec::new();
    let mut in_part = false;
    for line in gcode.lines() {
        if line.starts_with(";END_START") {
            in_part = true;
        }
        let code = line.split(';').next().unwrap_or("").trim();
        let mut words = code.split_whitespace();
        if !matches!(words.next(), Some("G0" | "G1")) {
            continue;
        }
        let (mut x, mut y, mut e) = (None, None, 0.0);
        for w in words {
            let v: Real = w[1..].parse().unwrap();
            match &w[..1] {
                "X" => x = Some(v),
                "Y" => y = Some(v),
                "E" => e = v,
                _ => {}
            }
        }
        let Some(prev) = at else {
            if let (Some(x), Some(y)) = (x, y) {
                at = Some([x, y]);
            }
            continue;
        };
        let to = [x.unwrap_or(prev[0]), y.unwrap_or(prev[1])];
        if in_part && e > 0.0 && to != prev {
            out.push(distance(prev, to));
        }
        at = Some(to);
    }
    out
}

fn short_share(gcode: &str) -> Real {
    let moves = extrusion_moves(gcode);
    moves.iter().filter(|&&l| l < 0.05).count() as Real / moves.len() as Real
}

fn gcode(t: &Toolpaths, o: &FdmOptions) -> String {
    let mut out = Vec::new();
    write_fdm_gcode(&mut out, t, o, &GcodeScripts::default()).unwrap();
    String::from_utf8(out).unwrap()
}

/// The start points of every layer's longest outer wall.
fn seams(t: &Toolpaths) -> Vec<Point2> {
    t.layers
        .iter()
        .filter_map(|l| {
            l.paths
                .iter()
                .filter(|p| p.role == PathRole::WallOuter && p.closed)
                .max_by(|a, b| a.length().total_cmp(&b.length()))
                .and_then(Toolpath::start)
        })
        .collect()
}

fn median(mut v: Vec<Real>) -> Real {
    v.sort_by(Real::total_cmp);
    v[v.len() / 2]
}

#[test]
fn finished_sphere_toolpaths_have_few_tiny_moves_aligned_seams_and_a_skirt() {
    let (raw, o) = sphere_toolpaths();
    let before = short_share(&gcode(&raw, &o));
    let q = QualityOptions::default();
    let mut t = raw.clone();
    finish_toolpaths(&mut t, &q, &o).unwrap();
    let after = short_share(&gcode(&t, &o));
    eprintln!(
        "moves under 0.05 mm: {:.2}% as made, {:.2}% finished",
        100.0 * before,
        100.0 * after
    );
    assert!(before > 0.05, "{before}");
    assert!(after <= 0.01, "{after}");

    // No point of a path moved by more than the resolution.
    let mut simplified = raw.clone();
    simplify_toolpaths(&mut simplified, q.resolution);
    let mut worst: Real = 0.0;
    for (a, b) in raw.layers.iter().zip(&simplified.layers) {
        for (p, s) in a.paths.iter().zip(&b.paths) {
            worst = worst.max(max_deviation(&p.points, &s.points, p.closed));
        }
    }
    assert!(worst <= q.resolution, "{worst}");
    // The extruded length barely changes (chords of a curve are a little shorter).
    let rel = simplified.stats.path_length / raw.stats.path_length - 1.0;
    assert!(rel.abs() < 1e-3, "{rel}");

    // Aligned seams: consecutive layers' outer walls start close together.
    let steps = |t: &Toolpaths| -> Vec<Real> {
        seams(t).windows(2).map(|w| distance(w[0], w[1])).collect()
    };
    let aligned = median(steps(&t));
    let mut nearest = raw.clone();
    finish_toolpaths(&mut nearest, &q.with_seam(Seam::Nearest), &o).unwrap();
    let unaligned = median(steps(&nearest));
    eprintln!("seam step median: {aligned:.3} mm aligned, {unaligned:.3} mm nearest");
    assert!(aligned < 0.5, "{aligned}");

    // A skirt on the first layer only, printed first.
    let first = &t.layers[0].paths;
    assert_eq!(first[0].role, PathRole::Skirt);
    let skirts = |l: &crate::process::LayerToolpaths| {
        l.paths.iter().filter(|p| p.role == PathRole::Skirt).count()
    };
    assert_eq!(skirts(&t.layers[0]), 1);
    assert!(t.layers[1..].iter().all(|l| skirts(l) == 0));
}

#[test]
fn finishing_is_the_same_for_any_number_of_threads() {
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let (mut t, o) = sphere_toolpaths();
                finish_toolpaths(&mut t, &QualityOptions::default(), &o).unwrap();
                t
            })
    };
    assert_eq!(run(1), run(3));
}

/// Issue 29, joined infill: the sphere's sparse infill is one chain a layer (its lines
/// joined along the wall, [`crate::process::connected`]), not islands of lines joined by
/// travel.
#[test]
fn a_spheres_sparse_infill_is_one_chain_a_layer() {
    let (t, _) = sphere_toolpaths();
    let mut with_fill = 0;
    let mut one_chain = 0;
    for l in &t.layers {
        let fill: Vec<_> = l
            .paths
            .iter()
            .filter(|p| p.role == PathRole::Fill)
            .collect();
        if fill.is_empty() {
            continue;
        }
        with_fill += 1;
        assert!(fill.iter().all(|p| p.travel.is_empty()), "joins extruded");
        if fill.len() == 1 {
            one_chain += 1;
        }
    }
    eprintln!("{one_chain} of {with_fill} layers with sparse infill in one chain");
    assert!(with_fill > 20, "{with_fill}");
    assert!(
        one_chain * 10 >= with_fill * 9,
        "{one_chain} of {with_fill}"
    );
}
