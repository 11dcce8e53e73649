//! Supports and bridges (issue 30) on a sliced 34 mm sphere, whose underside overhangs:
//! every overhang lies over support, no support extrusion lies inside the part, travels
//! to and from supports retract, the G-code passes the checker, the result does not depend
//! on the thread count, and without supports the run warns naming `--supports`.

use mls_core::synth::{self, Sampling};
use mls_slicer::polygon::{FillRule, Point2, Region};
use mls_slicer::process::{Slab, support_top};
use mls_slicer::{Format, Job, PathRole, Process, Sliced, SupportMode, Toolpaths, WarningKind};

fn sphere(mode: SupportMode, threads: Option<usize>) -> Sliced {
    let cloud = synth::sphere(20_000, 1.0, Sampling::QuasiUniform);
    Job::from_cloud(cloud)
        .units_mm(17.0)
        .threads(threads)
        .process(Process::fdm().supports(mode))
        .run()
        .unwrap()
}

/// The region a layer's outer walls enclose (their centre lines, half a line inside the
/// part's outline).
fn walls(paths: &[mls_slicer::Toolpath]) -> Region {
    let rings: Vec<Vec<Point2>> = paths
        .iter()
        .filter(|p| p.role == PathRole::WallOuter && p.closed)
        .map(|p| p.points.clone())
        .collect();
    Region::from_rings(&rings, FillRule::EvenOdd).unwrap()
}

/// What the paths of `roles` hold up: each segment as a band `half` mm either side.
fn footprint(paths: &[mls_slicer::Toolpath], roles: &[PathRole], half: f64) -> Region {
    let mut bands = Vec::new();
    for p in paths.iter().filter(|p| roles.contains(&p.role)) {
        for (i, w) in p.points.windows(2).enumerate() {
            if p.is_travel(i) {
                continue;
            }
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len = dx.hypot(dy);
            if len < 1e-9 {
                continue;
            }
            let (nx, ny) = (-dy / len * half, dx / len * half);
            bands.push(vec![
                [a[0] + nx, a[1] + ny],
                [b[0] + nx, b[1] + ny],
                [b[0] - nx, b[1] - ny],
                [a[0] - nx, a[1] - ny],
            ]);
        }
    }
    Region::from_rings(&bands, FillRule::NonZero).unwrap()
}

fn slabs(t: &Toolpaths) -> Vec<Slab> {
    t.layers
        .iter()
        .map(|l| Slab {
            bottom: l.bottom,
            top: l.top,
        })
        .collect()
}

#[test]
fn with_supports_every_overhang_lies_over_support_or_a_bridge() {
    for mode in [SupportMode::Buildplate, SupportMode::Everywhere] {
        let sliced = sphere(mode, None);
        let t = sliced.toolpaths().unwrap();
        let slabs = slabs(t);
        let (mut over, mut held) = (0.0, 0.0);
        for (i, layer) in t.layers.iter().enumerate() {
            if layer.overhang.is_empty() {
                continue;
            }
            let o = Region::from_rings(&layer.overhang, FillRule::NonZero).unwrap();
            over += o.area();
            // The support under it (each line standing for the 2 mm strip round it),
            // or the layer's own bridges.
            let j = support_top(&slabs, i, 0.2).expect("an overhang above the first layer");
            let under = footprint(
                &t.layers[j].paths,
                &[PathRole::Support, PathRole::SupportInterface],
                1.0,
            )
            .union(&footprint(&layer.paths, &[PathRole::Bridge], 0.25));
            held += o.intersection(&under).area();
        }
        assert!(
            over > 30.0,
            "{mode}: the sphere's underside overhangs ({over} mm²)"
        );
        assert!(held >= 0.97 * over, "{mode}: {held} of {over} mm² held");
        let s = sliced.stats().overhangs.as_ref().unwrap();
        assert!(s.supported_area >= 0.97 * s.area, "{s:?}");
        assert!(
            sliced
                .stats()
                .warnings
                .iter()
                .all(|w| w.kind != WarningKind::UnsupportedOverhang)
        );
    }
}

#[test]
fn no_support_extrusion_lies_inside_the_part() {
    let sliced = sphere(SupportMode::Everywhere, None);
    let t = sliced.toolpaths().unwrap();
    let mut checked = 0;
    for layer in &t.layers {
        let part = walls(&layer.paths);
        for p in layer.paths.iter().filter(|p| p.role.is_support()) {
            for (i, w) in p.points.windows(2).enumerate() {
                let mid = [0.5 * (w[0][0] + w[1][0]), 0.5 * (w[0][1] + w[1][1])];
                for q in [w[0], w[1], mid] {
                    assert!(
                        !part.contains(q),
                        "layer {}: support point {q:?} (segment {i}) inside the part",
                        layer.index
                    );
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 100, "{checked} support points");
}

#[test]
fn travels_to_and_from_supports_retract_and_the_gcode_passes_the_checker() {
    let sliced = sphere(SupportMode::Buildplate, None);
    let mut gcode = Vec::new();
    sliced.write_to(&mut gcode, Format::Gcode).unwrap();
    let text = String::from_utf8(gcode).unwrap();
    super::fdm_gcode::check(&text).unwrap();
    assert!(text.contains(";TYPE:SUPPORT\n") && text.contains(";TYPE:SUPPORT-INTERFACE\n"));
    // Between an extrusion of the part and one of a support (either way) the filament is
    // retracted.
    let (mut support, mut last, mut retracted, mut switches) = (false, None, false, 0);
    for line in text.lines() {
        if let Some(t) = line.strip_prefix(";TYPE:") {
            support = t.starts_with("SUPPORT");
        } else if line.contains("; retract") {
            retracted = true;
        } else if line.starts_with("G1 ") && line.contains(" E") && !line.contains(" E-") {
            if line.contains("; unretract") {
                continue;
            }
            if last.is_some_and(|l| l != support) {
                assert!(
                    retracted,
                    "unretracted travel into or out of a support: {line}"
                );
                switches += 1;
            }
            last = Some(support);
            retracted = false;
        }
    }
    assert!(switches > 10, "{switches} switches");
}

#[test]
fn supports_are_the_same_for_any_thread_count() {
    let one = sphere(SupportMode::Buildplate, Some(1));
    let two = sphere(SupportMode::Buildplate, Some(2));
    assert_eq!(one.toolpaths(), two.toolpaths());
}

#[test]
fn without_supports_the_overhang_prints_over_air_with_a_warning_naming_the_flag() {
    let sliced = sphere(SupportMode::None, None);
    let t = sliced.toolpaths().unwrap();
    assert!(
        t.layers
            .iter()
            .flat_map(|l| &l.paths)
            .all(|p| !p.role.is_support())
    );
    assert!(t.stats.overhang_area > 30.0, "{:?}", t.stats);
    let w: Vec<_> = sliced
        .stats()
        .warnings
        .iter()
        .filter(|w| w.kind == WarningKind::UnsupportedOverhang)
        .collect();
    assert_eq!(w.len(), 1, "{:?}", sliced.stats().warnings);
    assert!(w[0].message.contains("--supports"), "{}", w[0].message);
    assert!(w[0].message.contains("mm² of overhang"), "{}", w[0].message);
    let per_layer = &sliced.stats().overhangs.as_ref().unwrap().per_layer;
    assert_eq!(per_layer.len(), t.layers.len());
    let sum: f64 = per_layer.iter().sum();
    assert!((sum - t.stats.overhang_area).abs() < 1e-6 * sum.max(1.0));
}
