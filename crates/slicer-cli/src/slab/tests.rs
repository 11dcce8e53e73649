use mls_core::synth;

use super::*;
use crate::Format;

fn sphere() -> PointCloud {
    synth::sphere(6000, 1.0, synth::Sampling::QuasiUniform)
}

fn job() -> Job {
    Job::from_cloud(sphere()).cusp(0.01)
}

#[test]
fn the_cuts_are_fixed_heights_from_the_extent() {
    let e = CloudExtent {
        points: 10,
        lowest: -1.0,
        highest: 3.0,
        min: Vec3::splat(-1.0),
        max: Vec3::splat(3.0),
    };
    assert_eq!(e.cut(0, 4), -1.0);
    assert_eq!(e.cut(1, 4), 0.0);
    assert_eq!(e.cut(2, 4), 1.0);
    assert_eq!(e.cut(4, 4), 3.0);
    assert_eq!(fnv1a(""), "cbf29ce484222325");
}

#[test]
fn a_part_reads_back_to_the_same_bits() {
    let part = job().run_slab(2, 3).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("p.slab");
    part.write(&path).unwrap();
    let back = SlabPart::read(&path).unwrap();
    assert_eq!(back.header, part.header);
    assert_eq!(back.result, part.result);
    assert_eq!(back.plan, part.plan);
    let bottom = part.result.layers.first().unwrap().bottom;
    let top = part.result.layers.last().unwrap().top;
    assert_eq!([bottom, top], part.header.bounds);
}

#[test]
fn merged_parts_give_the_bytes_of_the_one_machine_run_in_any_order() {
    let joined = job().run_slabs(3).unwrap();
    let mut parts: Vec<SlabPart> = (1..=3).map(|k| job().run_slab(k, 3).unwrap()).collect();
    parts.reverse();
    let merged = job().merge_slabs(parts).unwrap();
    let bytes = |s: &Sliced| {
        let mut out = Vec::new();
        s.write_to(&mut out, Format::Cli).unwrap();
        out
    };
    assert_eq!(bytes(&joined), bytes(&merged));
    assert_eq!(joined.layers(), merged.layers());
    // The layers join without gaps.
    for pair in joined.layers().windows(2) {
        assert_eq!(pair[0].top, pair[1].bottom);
    }
}

#[test]
fn merge_refuses_missing_duplicate_and_mismatched_slabs() {
    let parts: Vec<SlabPart> = (1..=3).map(|k| job().run_slab(k, 3).unwrap()).collect();
    let msg = |r: Result<Sliced, Error>| r.unwrap_err().to_string();
    let missing = msg(job().merge_slabs(vec![parts[0].clone(), parts[2].clone()]));
    assert!(missing.contains("2/3 missing"), "{missing}");
    let twice = msg(job().merge_slabs(vec![
        parts[0].clone(),
        parts[1].clone(),
        parts[1].clone(),
        parts[2].clone(),
    ]));
    assert!(twice.contains("given twice"), "{twice}");
    let other = msg(job().cusp(0.02).merge_slabs(parts.clone()));
    assert!(other.contains("other settings"), "{other}");
    let four = job().run_slab(1, 4).unwrap();
    let mixed = msg(job().merge_slabs(vec![four, parts[1].clone(), parts[2].clone()]));
    assert!(mixed.contains("slabs"), "{mixed}");
    let none = msg(job().merge_slabs(Vec::new()));
    assert!(none.contains("no slab"), "{none}");
    assert!(matches!(
        job().run_slab(4, 3),
        Err(Error::InvalidCount {
            field: Field::Slab,
            ..
        })
    ));
    assert!(matches!(
        job().run_slabs(0),
        Err(Error::InvalidCount {
            field: Field::Slabs,
            ..
        })
    ));
    let junk = SlabPart::from_slice(br#"{"header":{"format":"x"}}"#).unwrap_err();
    assert!(junk.to_string().contains("not a .slab file"), "{junk}");
}

#[test]
fn slab_contours_agree_with_the_whole_cloud_run_away_from_the_cuts() {
    // Uniform layers: the same planes in both runs, so the contours compare directly.
    let whole = Job::from_cloud(sphere()).uniform(0.05).run().unwrap();
    let slabs = Job::from_cloud(sphere())
        .uniform(0.05)
        .run_slabs(3)
        .unwrap();
    let mut worst: Real = 0.0;
    for l in slabs.layers() {
        let Some(w) = whole
            .layers()
            .iter()
            .find(|w| (w.slice_height - l.slice_height).abs() < 1e-9)
        else {
            continue;
        };
        // Radius of each contour point from the axis against the whole run's nearest.
        for c in &l.contours {
            for p in &c.points {
                let d = w
                    .contours
                    .iter()
                    .flat_map(|c| &c.points)
                    .map(|q| (*p - *q).length())
                    .fold(Real::INFINITY, Real::min);
                worst = worst.max(d);
            }
        }
    }
    // The chord of the coarser polyline bounds the distance between two tracings of one
    // curve; the surfaces themselves agree far closer (h is the same).
    assert!(worst < 0.05, "worst {worst}");
}
