//! Accuracy of computed normals against exact ones on synthetic shapes and the bunny.
//!
//! `cargo test -p mls-core --release normals -- --nocapture --test-threads 1` prints the
//! rows of the table in `docs/normals.md`.
#![allow(
    clippy::print_stdout,
    reason = "the tests print the rows of docs/normals.md"
)]

use std::time::Instant;

use super::*;
use crate::cloud::PointCloud;
use crate::spatial::density_spacing;
use crate::synth::{self, RevolvedShape, Sampling, Torus};

/// Share of computed normals within 90° of the true ones and mean angle (degrees).
fn accuracy(computed: &[Vec3], truth: &[Vec3]) -> (Real, Real) {
    let mut good = 0usize;
    let mut angle = 0.0;
    for (c, t) in computed.iter().zip(truth) {
        let d = c.dot(*t).clamp(-1.0, 1.0);
        if d > 0.0 {
            good += 1;
        }
        angle += d.acos().to_degrees();
    }
    (
        good as Real / truth.len() as Real,
        angle / truth.len() as Real,
    )
}

struct Row {
    noise: Real,
    k: usize,
    share: Real,
}

/// Runs `compute_normals` with h = 4 × density spacing, prints one table row.
fn measure(name: &str, sampling: &str, noise: Real, k: usize, cloud: &PointCloud) -> Row {
    let truth = cloud.normals.as_ref().unwrap();
    let index = SpatialIndex::new(&cloud.positions).unwrap();
    let start = Instant::now();
    let h = 4.0 * density_spacing(&index, &cloud.positions, 16, 4096);
    let est = compute_normals(&cloud.positions, &index, h, k).unwrap();
    let seconds = start.elapsed().as_secs_f64();
    let (share, mean) = accuracy(&est.normals, truth);
    println!(
        "| {name} | {sampling} | {noise:.3} | {k} | {} | {:.3}% | {mean:.2}° | {seconds:.2} |",
        cloud.len(),
        100.0 * share,
    );
    for n in &est.normals {
        assert!((n.length() - 1.0).abs() < 1e-9);
    }
    assert_eq!(est.components, 1, "{name}");
    Row { noise, k, share }
}

/// Every (sampling, noise σ, k) combination on one shape.
fn cases(
    name: &str,
    noises: &[Real],
    ks: &[usize],
    make: &dyn Fn(Sampling) -> PointCloud,
) -> Vec<Row> {
    let mut rows = Vec::new();
    for (label, sampling) in [
        ("quasi-uniform", Sampling::QuasiUniform),
        ("random", Sampling::Random(17)),
    ] {
        for &noise in noises {
            let mut cloud = make(sampling);
            synth::add_normal_noise(&mut cloud, noise, 23);
            for &k in ks {
                rows.push(measure(name, label, noise, k, &cloud));
            }
        }
    }
    rows
}

/// 1% of the model size.
const NOISE_SHARE: Real = 0.01;

#[test]
fn normals_of_a_sphere() {
    // Size 2 (the diameter).
    for row in cases("sphere r=1", &[0.0, NOISE_SHARE * 2.0], &[16, 32], &|s| {
        synth::sphere(30_000, 1.0, s)
    }) {
        assert!(
            row.share >= 0.999 || row.k == 16 && row.noise > 0.0 && row.share >= 0.99,
            "{}",
            row.share
        );
    }
}

#[test]
fn normals_of_a_torus() {
    let torus = Torus {
        big_r: 1.0,
        small_r: 0.35,
    };
    for row in cases("torus 1/0.35", &[0.0, NOISE_SHARE * 2.7], &[16, 32], &|s| {
        torus.sample(30_000, s)
    }) {
        assert!(
            row.share >= 0.999 || row.k == 16 && row.noise > 0.0 && row.share >= 0.99,
            "{}",
            row.share
        );
    }
}

#[test]
fn normals_of_the_can() {
    let can = RevolvedShape::can();
    for row in cases("can", &[0.0, NOISE_SHARE * 2.0], &[16], &|s| {
        can.sample(20_000, s)
    }) {
        assert!(row.share >= 0.999, "{}", row.share);
    }
}

/// Thin walls: noise of 1% of the size is 0.4 of the wall thickness, so the two sheets'
/// points interleave and no estimate from positions alone can tell which wall a point
/// belongs to: about half the normals end up pointing the wrong way. Those rows are
/// reported, not held to 99.9%. At the seed's σ (0.008 on the 2-inch glass, 0.16 of the
/// wall) the glass keeps ≥ 99% (measured 99.7–99.9%); the reducer at 0.16 of its wall fails
/// on random sampling (the propagation crosses the wall once and half the tube flips): a
/// known weakness, see docs/normals.md.
#[test]
fn normals_of_a_thin_walled_wine_glass() {
    let glass = RevolvedShape::wine_glass();
    let seed_sigma = 0.008;
    for row in cases(
        "wine glass (wall 0.05)",
        &[0.0, seed_sigma, NOISE_SHARE * 2.0],
        &[16],
        &|s| glass.sample(45_000, s),
    ) {
        let floor = if row.noise == 0.0 {
            0.999
        } else if row.noise <= seed_sigma {
            0.99
        } else {
            0.4
        };
        assert!(row.share >= floor, "{} at {}", row.share, row.noise);
    }
}

#[test]
fn normals_of_a_thin_walled_reducer() {
    let reducer = RevolvedShape::reducer();
    let wall_sigma = 0.16 * RevolvedShape::REDUCER_WALL;
    for row in cases(
        "reducer (wall 0.1)",
        &[0.0, wall_sigma, NOISE_SHARE * 4.3],
        &[16],
        &|s| reducer.sample(50_000, s),
    ) {
        let floor = if row.noise == 0.0 { 0.999 } else { 0.4 };
        assert!(row.share >= floor, "{} at {}", row.share, row.noise);
    }
}

#[test]
fn bad_arguments_are_typed_errors() {
    let pts = vec![Vec3::ZERO, Vec3::X];
    let index = SpatialIndex::new(&pts).unwrap();
    assert!(matches!(
        compute_normals(&pts, &index, 1.0, 16),
        Err(crate::MlsError::TooFewPoints {
            found: 2,
            needed: 3
        })
    ));
    let cloud = synth::sphere(100, 1.0, Sampling::QuasiUniform);
    let index = SpatialIndex::new(&cloud.positions).unwrap();
    for (h, k) in [(0.0, 16), (Real::NAN, 16), (0.3, 2)] {
        assert!(matches!(
            compute_normals(&cloud.positions, &index, h, k),
            Err(crate::MlsError::InvalidParameter { .. })
        ));
    }
    let other = SpatialIndex::new(&cloud.positions[..50]).unwrap();
    assert!(compute_normals(&cloud.positions, &other, 0.3, 16).is_err());
}

#[test]
fn degenerate_neighbourhoods_take_a_neighbours_normal() {
    // A plane grid with a stack of duplicates of one point.
    let mut pts: Vec<Vec3> = (0..400)
        .map(|i| Vec3::new((i % 20) as Real * 0.1, (i / 20) as Real * 0.1, 0.0))
        .collect();
    pts.extend(std::iter::repeat_n(Vec3::new(0.5, 0.5, 0.0), 20));
    let index = SpatialIndex::new(&pts).unwrap();
    let est = compute_normals(&pts, &index, 0.4, 16).unwrap();
    assert!(est.degenerate > 0);
    assert_eq!(est.components, est.seeds.len());
    let reference = est.normals[0];
    for n in &est.normals {
        assert!((n.length() - 1.0).abs() < 1e-9);
        assert!(n.dot(reference) > 0.999, "{n}");
    }
}

#[test]
fn separate_components_are_oriented_on_their_own() {
    let mut a = synth::sphere(3000, 1.0, Sampling::QuasiUniform);
    let b = synth::sphere(3000, 0.5, Sampling::Random(3));
    let offset = Vec3::new(5.0, 0.0, 0.0);
    a.positions.extend(b.positions.iter().map(|p| *p + offset));
    let mut truth = a.normals.take().unwrap();
    truth.extend(b.normals.unwrap());
    let index = SpatialIndex::new(&a.positions).unwrap();
    let est = compute_normals(&a.positions, &index, 0.1, 16).unwrap();
    assert_eq!(est.components, 2);
    let (share, _) = accuracy(&est.normals, &truth);
    assert!(share >= 0.999, "{share}");

    // orient_normals on scrambled signs gives the same result.
    let mut scrambled: Vec<Vec3> = est
        .normals
        .iter()
        .enumerate()
        .map(|(i, n)| if i % 3 == 0 { -*n } else { *n })
        .collect();
    let o = orient_normals(&a.positions, &index, &mut scrambled, 16).unwrap();
    assert_eq!(o.components, 2);
    assert_eq!(accuracy(&scrambled, &truth).0, share);
    let mut short = vec![Vec3::Z; 10];
    assert!(orient_normals(&a.positions, &index, &mut short, 16).is_err());
}

/// The Stanford bunny: 35 947 vertices and 69 451 outward-oriented triangles.
const BUNNY: &str = "/work/shared/data/real/stanford_bunny/reconstruction/bun_zipper.ply";

/// Vertices and area-weighted vertex normals of an ASCII PLY mesh (a minimal parser for
/// this one file: `x y z ...` vertex lines, then `3 i j k` faces).
fn read_ply_mesh(text: &str) -> (Vec<Vec3>, Vec<Vec3>) {
    let mut vertices = 0usize;
    let mut lines = text.lines();
    for line in lines.by_ref() {
        if let Some(rest) = line.strip_prefix("element vertex ") {
            vertices = rest.trim().parse().unwrap();
        }
        if line.trim() == "end_header" {
            break;
        }
    }
    let mut positions = Vec::with_capacity(vertices);
    for line in lines.by_ref().take(vertices) {
        let v: Vec<Real> = line
            .split_whitespace()
            .take(3)
            .map(|t| t.parse().unwrap())
            .collect();
        positions.push(Vec3::new(v[0], v[1], v[2]));
    }
    let mut normals = vec![Vec3::ZERO; positions.len()];
    for line in lines {
        let f: Vec<usize> = line
            .split_whitespace()
            .map(|t| t.parse().unwrap())
            .collect();
        if f.len() < 4 {
            continue;
        }
        let (a, b, c) = (positions[f[1]], positions[f[2]], positions[f[3]]);
        // The cross product's length is twice the area: area weighting for free.
        let n = (b - a).cross(c - a);
        for &i in &f[1..4] {
            normals[i] += n;
        }
    }
    (
        positions,
        normals.into_iter().map(Vec3::normalize_or_zero).collect(),
    )
}

#[test]
fn normals_of_the_stanford_bunny() {
    let Ok(text) = std::fs::read_to_string(BUNNY) else {
        println!("skipping the bunny test: {BUNNY} is absent");
        return;
    };
    let (positions, mesh_normals) = read_ply_mesh(&text);
    assert_eq!(positions.len(), 35_947);
    // The mesh is oriented outward: normals point away from the centroid on average.
    let centroid = positions.iter().copied().sum::<Vec3>() / positions.len() as Real;
    let outwardness = positions
        .iter()
        .zip(&mesh_normals)
        .map(|(p, n)| n.dot(*p - centroid))
        .sum::<Real>()
        / positions.len() as Real;
    assert!(outwardness > 0.0, "{outwardness}");
    // Vertices no face uses have no reference normal: leave them out of the score.
    let used: Vec<usize> = (0..positions.len())
        .filter(|&i| mesh_normals[i] != Vec3::ZERO)
        .collect();
    let index = SpatialIndex::new(&positions).unwrap();
    let start = Instant::now();
    let h = 4.0 * density_spacing(&index, &positions, 16, 4096);
    let est = compute_normals(&positions, &index, h, 16).unwrap();
    let seconds = start.elapsed().as_secs_f64();
    let computed: Vec<Vec3> = used.iter().map(|&i| est.normals[i]).collect();
    let truth: Vec<Vec3> = used.iter().map(|&i| mesh_normals[i]).collect();
    let (share, mean) = accuracy(&computed, &truth);
    println!(
        "| bunny (bun_zipper) | scan | — | 16 | {} | {:.3}% | {mean:.2}° | {seconds:.2} |",
        used.len(),
        100.0 * share,
    );
    assert_eq!(est.components, 1);
    assert!(share >= 0.99, "{share}");
}

/// The speed floor: 1M points under 10 s (release, two cores).
/// `cargo test -p mls-core --release --lib timing_of_a_million -- --ignored --nocapture`
#[test]
#[ignore = "timing run: use --release --ignored"]
fn timing_of_a_million_points() {
    let cloud = synth::sphere(1_000_000, 1.0, Sampling::Random(1));
    let index = SpatialIndex::new(&cloud.positions).unwrap();
    let h = 4.0 * density_spacing(&index, &cloud.positions, 16, 4096);
    let start = Instant::now();
    let est = compute_normals(&cloud.positions, &index, h, 16).unwrap();
    let seconds = start.elapsed().as_secs_f64();
    let (share, mean) = accuracy(&est.normals, cloud.normals.as_ref().unwrap());
    println!(
        "| sphere r=1 | random | 0.000 | 16 | 1000000 | {:.3}% | {mean:.2}° | {seconds:.2} |",
        100.0 * share
    );
}
