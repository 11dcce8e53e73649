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

/// A polygon of `n` vertices on the MLS section of `surface` through `centre` (at its
/// height), the first at angle `phase`: each vertex the root of g on its ray from the
/// centre, bisected in `(inside, outside)` (distances along the ray).
fn section_polygon(
    surface: &MlsSurface,
    centre: Vec3,
    n: usize,
    phase: f64,
    (inside, outside): (f64, f64),
) -> crate::model::Contour {
    let points = (0..n)
        .map(|k| {
            #[allow(clippy::cast_precision_loss)] // small counts
            let angle = phase + std::f64::consts::TAU * k as f64 / n as f64;
            let at = |r: f64| centre + Vec3::new(angle.cos(), angle.sin(), 0.0) * r;
            let g = |r: f64| surface.implicit(at(r)).unwrap().g;
            let (mut inside, mut outside) = (inside, outside);
            assert!(g(inside) < 0.0 && g(outside) > 0.0);
            for _ in 0..60 {
                let mid = 0.5 * (inside + outside);
                if g(mid) < 0.0 {
                    inside = mid;
                } else {
                    outside = mid;
                }
            }
            at(inside)
        })
        .collect();
    crate::model::Contour {
        closed: true,
        hole: false,
        points,
    }
}

#[test]
fn every_outline_vertex_lies_on_its_bounding_section_in_both_containments() {
    // Two sections of the same radius (a sphere at ±0.05) as 24-gons half a step apart:
    // their booleans have a vertex at every crossing of two edges, on both chords, inside
    // both sections by about 0.0064. Each must be moved onto the section that bounds the
    // layer there; under deficient the crossings were left that deep inside (the walls a
    // chord's sag deeper into the part than the sections ask: the bottle of docs/plans.md
    // measured 1.21 δ where its sections allow 0.9 δ).
    let surface = sphere();
    let frame = crate::model::LayerFrame::from_axis(Vec3::Z);
    let n = 24;
    #[allow(clippy::cast_precision_loss)] // small counts
    let half_step = std::f64::consts::PI / n as f64;
    let sections = vec![
        (
            -0.05,
            vec![section_polygon(
                &surface,
                Vec3::Z * -0.05,
                n,
                0.0,
                (0.9, 1.1),
            )],
        ),
        (
            0.05,
            vec![section_polygon(
                &surface,
                Vec3::Z * 0.05,
                n,
                half_step,
                (0.9, 1.1),
            )],
        ),
    ];
    for containment in [Containment::Excess, Containment::Deficient] {
        let outline = super::contain(&surface, frame, containment, 0.0, &sections, 0.001)
            .expect("finite sections");
        let lifted: Vec<Vec3> = outline
            .lifted
            .iter()
            .flat_map(|c| c.points.clone())
            .collect();
        // The intersection's vertices are the 2n crossings; the union has the 2n sections'
        // vertices too.
        let vertices = if containment == Containment::Excess {
            4 * n
        } else {
            2 * n
        };
        assert_eq!(lifted.len(), vertices, "{containment:?}");
        for p in lifted {
            let f = surface.gradient(p).unwrap();
            let distance = f.g / f.gradient.length();
            assert!(
                distance.abs() < 1e-6,
                "{containment:?}: vertex {p} is {distance:.2e} off its section"
            );
            // And on the side asked of the other section.
            let other = Vec3::new(p.x, p.y, -p.z);
            let g = surface.implicit(other).unwrap().g;
            match containment {
                Containment::Excess => assert!(g > -1e-6, "{containment:?}: inside at {other}"),
                _ => assert!(g < 1e-6, "{containment:?}: outside at {other}"),
            }
        }
    }
}

#[test]
fn outline_vertices_stay_on_the_right_side_of_sections_that_cross() {
    // A cylinder of radius 1 leaning 0.3 rad from the axis: its sections at z = ±0.3 are
    // ellipses shifted apart by 0.19, which cross. A crossing vertex of their intersection
    // is inside both; moved straight onto one it can leave the other: it must stop where it
    // still lies inside both (deficient), and outside both for the union (excess).
    let (tilt, radius) = (0.3_f64, 1.0);
    let axis = Vec3::new(tilt.sin(), 0.0, tilt.cos());
    let (e1, e2) = (Vec3::new(tilt.cos(), 0.0, -tilt.sin()), Vec3::Y);
    let (mut positions, mut normals) = (Vec::new(), Vec::new());
    for i in 0..120 {
        for j in 0..160 {
            #[allow(clippy::cast_precision_loss)] // small counts
            let (s, angle) = (
                -1.5 + 3.0 * f64::from(i) / 119.0,
                std::f64::consts::TAU * f64::from(j) / 160.0,
            );
            let n = e1 * angle.cos() + e2 * angle.sin();
            positions.push(axis * s + n * radius);
            normals.push(n);
        }
    }
    let cloud = mls_core::PointCloud::with_normals(positions, normals).unwrap();
    let surface = MlsSurface::new(cloud, &SurfaceOptions::default().with_h(0.1)).unwrap();
    let frame = crate::model::LayerFrame::from_axis(Vec3::Z);
    // Each section as a 40-gon of its own points (rays from the section's centre).
    let section = |z: f64| {
        let centre = axis * (z / tilt.cos());
        let centre = Vec3::new(centre.x, centre.y, z);
        (
            z,
            vec![section_polygon(&surface, centre, 40, 0.0, (0.95, 1.1))],
        )
    };
    let sections = vec![section(-0.3), section(0.3)];
    let distance = |p: Vec3, z: f64| {
        let f = surface.gradient(Vec3::new(p.x, p.y, z)).unwrap();
        f.g / f.gradient.length()
    };
    for containment in [Containment::Excess, Containment::Deficient] {
        let outline = super::contain(&surface, frame, containment, 0.0, &sections, 0.001)
            .expect("finite sections");
        let mut on_one = 0;
        for p in outline.lifted.iter().flat_map(|c| c.points.iter().copied()) {
            let d = [distance(p, -0.3), distance(p, 0.3)];
            for d in d {
                match containment {
                    Containment::Excess => {
                        assert!(d > -1e-6, "{containment:?}: {p} inside by {d:.2e}");
                    }
                    _ => assert!(d < 1e-6, "{containment:?}: {p} outside by {d:.2e}"),
                }
            }
            if d.iter().any(|d| d.abs() < 1e-4) {
                on_one += 1;
            }
        }
        // And each as near its bounding section as that allows: on it to 10⁻⁴.
        let all = outline.lifted.iter().map(|c| c.points.len()).sum::<usize>();
        assert!(
            on_one * 10 >= all * 9,
            "{containment:?}: {on_one} of {all} on a section"
        );
    }
}
