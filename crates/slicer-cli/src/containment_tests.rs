//! The containment outline on a sphere: every layer's walls on the side asked for, the
//! equator's layer included (one cut cannot contain it).

use mls_core::{MlsSurface, SurfaceOptions, Vec3, synth};

use crate::model::Containment;
use crate::pipeline::{Silent, SliceOptions, slice};
use crate::plan::PlanOptions;
use crate::verify::MEASURE_TOLERANCE;

fn sphere() -> MlsSurface {
    let cloud = synth::sphere(6000, 1.0, synth::Sampling::QuasiUniform);
    MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.12)).unwrap()
}

fn sliced(surface: &MlsSurface, containment: Containment) -> crate::SliceResult {
    sliced_with(surface, containment, 0.01)
}

fn sliced_with(surface: &MlsSurface, containment: Containment, cusp: f64) -> crate::SliceResult {
    let plan = PlanOptions::default()
        .with_cusp(cusp)
        .with_layer_limits(0.02, 0.3)
        .with_containment(containment);
    slice(surface, &SliceOptions::new(Vec3::Z, plan, 0.005), &Silent)
        .unwrap()
        .0
}

#[test]
fn excess_and_deficient_outlines_stay_on_their_side_at_the_equator() {
    let surface = sphere();
    let cusp = 0.01;
    let tolerance = MEASURE_TOLERANCE * cusp;
    for (containment, wrong) in [
        (Containment::Excess, "deficit"),
        (Containment::Deficient, "excess"),
    ] {
        let r = sliced(&surface, containment);
        assert_eq!(r.stats.containment_violations, 0, "{containment:?}");
        assert_eq!(r.stats.uncontained_contours, 0);
        let equator = r
            .layers
            .iter()
            .find(|l| l.bottom < 0.0 && l.top > 0.0)
            .expect("a layer holds the equator");
        let m = equator.measured.unwrap();
        let side = if wrong == "deficit" {
            m.deficit
        } else {
            m.excess
        };
        assert!(side <= tolerance, "{containment:?}: {wrong} {side}");
        // The outline is not the cut's: at the equator it reaches the widest section
        // (excess) or stays within the narrowest (deficient).
        let radius = equator.contours[0]
            .points
            .iter()
            .map(|p| p.truncate().length())
            .fold(0.0, f64::max);
        let cut = 1.0 - equator.slice_height * equator.slice_height;
        match containment {
            Containment::Excess => assert!(radius > cut.sqrt() + 1e-4, "{radius}"),
            _ => assert!(radius < cut.sqrt() + 1e-3, "{radius}"),
        }
    }
    // Mid: the equator's layer lies on both sides (nothing to contain).
    let r = sliced(&surface, Containment::Mid);
    assert_eq!(r.stats.uncontained_contours, 0);
    assert_eq!(r.stats.containment_violations, 0);
}

#[test]
fn a_deficient_layer_at_a_flat_cap_is_not_left_empty() {
    // The can's caps are flat: the section at the first layer's bottom (the last's top)
    // is the cap itself, empty. Under deficient the layers there still hold the part
    // between the fillets (radius 0.8 at the cap, about that on the MLS surface, reaching 1
    // at z = 0.2), inside the
    // nominal can but for the wall below the section's height, out by at most the share
    // of the cusp it was traced at.
    let cloud = synth::RevolvedShape::can().sample(12_000, synth::Sampling::QuasiUniform);
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default()).unwrap();
    let cusp = 0.01;
    let tolerance = MEASURE_TOLERANCE * cusp;
    let r = sliced_with(&surface, Containment::Deficient, cusp);
    let last = r.layers.len() - 1;
    for (i, layer) in r.layers.iter().enumerate() {
        let m = layer.measured.expect("measured");
        assert!(m.points > 0, "layer {i} measured on no point");
        let closed: Vec<_> = layer.contours.iter().filter(|c| c.closed).collect();
        assert_eq!(
            closed.len(),
            1,
            "layer {i}: {} contours",
            layer.contours.len()
        );
        if i == 0 || i == last {
            let radius = closed[0]
                .points
                .iter()
                .map(|p| p.truncate().length())
                .fold(0.0, f64::max);
            assert!(radius > 0.75 && radius < 1.0, "layer {i}: radius {radius}");
            let most = crate::pipeline::END_FACE_SHARES[2] * cusp + tolerance;
            assert!(m.excess <= most, "layer {i}: excess {}", m.excess);
        } else {
            assert!(m.excess <= tolerance, "layer {i}: excess {}", m.excess);
        }
    }
}

/// A closed square contour, corner `(x, y)`, side `side`, at height `z`.
fn square(x: f64, y: f64, side: f64, z: f64) -> crate::model::Contour {
    crate::model::Contour {
        closed: true,
        hole: false,
        points: vec![
            Vec3::new(x, y, z),
            Vec3::new(x + side, y, z),
            Vec3::new(x + side, y + side, z),
            Vec3::new(x, y + side, z),
        ],
    }
}

#[test]
fn a_deficient_outline_drops_crumbs_below_the_chord_and_excess_keeps_them() {
    // Two sections far from the surface's data (the vertices stay where they are): the
    // second has a speck inside the first, so their intersection is half the square and
    // the speck. Under deficient the speck, smaller than a disc of the chord tolerance,
    // is dropped; a union keeps its specks (dropping one could leave the part uncovered).
    let surface = sphere();
    let frame = crate::model::LayerFrame::from_axis(Vec3::Z);
    let z = 10.0;
    let sections = vec![
        (z, vec![square(0.0, 0.0, 1.0, z)]),
        (
            z + 0.01,
            vec![
                square(0.5, 0.0, 1.0, z + 0.01),
                square(0.1, 0.1, 1e-3, z + 0.01),
            ],
        ),
    ];
    let chord = 0.01;
    let closed = |sections: &[(f64, Vec<crate::model::Contour>)], containment| {
        super::contain(&surface, frame, containment, z, sections, chord)
            .expect("finite sections")
            .contours
            .iter()
            .filter(|c| c.closed)
            .count()
    };
    assert_eq!(closed(&sections, Containment::Deficient), 1);
    // The union keeps a speck of its own, outside the other section.
    let apart = vec![
        sections[0].clone(),
        (
            z + 0.01,
            vec![
                square(0.5, 0.0, 1.0, z + 0.01),
                square(3.0, 3.0, 1e-3, z + 0.01),
            ],
        ),
    ];
    assert_eq!(closed(&apart, Containment::Excess), 2);
    // A piece larger than the disc stays.
    let sections = vec![
        (z, vec![square(0.0, 0.0, 1.0, z)]),
        (
            z + 0.01,
            vec![
                square(0.5, 0.0, 1.0, z + 0.01),
                square(0.1, 0.1, 0.05, z + 0.01),
            ],
        ),
    ];
    let kept = super::contain(&surface, frame, Containment::Deficient, z, &sections, chord)
        .expect("finite sections");
    assert_eq!(kept.contours.iter().filter(|c| c.closed).count(), 2);
}
