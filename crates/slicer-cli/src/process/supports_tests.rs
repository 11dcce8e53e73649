use super::*;
use crate::polygon::{FillRule, Point2};

fn rect(x0: Real, y0: Real, x1: Real, y1: Real) -> Region {
    let ring: Vec<Point2> = vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
    Region::from_rings(&[ring], FillRule::EvenOdd).unwrap()
}

fn slabs(n: usize, h: Real) -> Vec<Slab> {
    (0..n)
        .map(|i| {
            #[allow(clippy::cast_precision_loss)]
            let z = i as Real * h;
            Slab {
                bottom: z,
                top: z + h,
            }
        })
        .collect()
}

const W: Real = 0.45;

fn options(mode: SupportMode) -> SupportOptions {
    SupportOptions::new(W).with_mode(mode)
}

/// A 4 mm pillar 10 layers high under a 20 mm slab 5 layers thick (a T), 0.2 mm layers.
fn tee() -> (Vec<Region>, Vec<Slab>) {
    let mut regions = vec![rect(8.0, 8.0, 12.0, 12.0); 10];
    regions.extend(vec![rect(0.0, 0.0, 20.0, 20.0); 5]);
    (regions, slabs(15, 0.2))
}

fn plan(regions: &[Region], slabs: &[Slab], o: &SupportOptions) -> Vec<LayerSupport> {
    let needs: Vec<Region> = (0..regions.len())
        .map(|i| {
            let h = slabs[i].top - slabs[i].bottom;
            let below = i.checked_sub(1).map(|k| &regions[k]);
            let over = overhang(below, &regions[i], o.reach(h, W)).unwrap();
            below.map_or_else(Region::empty, |b| {
                support_need(&over, &regions[i], b, o.reach(h, W)).unwrap()
            })
        })
        .collect();
    let keep: Vec<Region> = regions
        .iter()
        .map(|r| r.offset(o.xy_gap, JOIN).unwrap())
        .collect();
    plan_supports(&needs, &keep, slabs, o, W).unwrap()
}

#[test]
fn a_slab_over_a_pillar_overhangs_all_round_but_a_steep_wall_does_not() {
    let (regions, _) = tee();
    let o = options(SupportMode::Buildplate);
    let reach = o.reach(0.2, W);
    let over = overhang(Some(&regions[9]), &regions[10], reach).unwrap();
    let expected = 400.0 - (4.0 + 2.0 * reach).powi(2);
    // The miter corners of the grown pillar are square: the area is exact.
    assert!((over.area() - expected).abs() < 1e-6, "{}", over.area());
    // A wall leaning out 0.1 mm over a 0.2 mm layer (27° from vertical) does not.
    let lean = overhang(
        Some(&rect(0.0, 0.0, 10.0, 10.0)),
        &rect(0.0, 0.0, 10.1, 10.0),
        reach,
    )
    .unwrap();
    assert!(lean.is_empty(), "{lean:?}");
    // The first layer lies on the bed.
    assert!(overhang(None, &regions[0], reach).unwrap().is_empty());
}

#[test]
fn supports_stand_under_the_overhang_clear_of_the_part_with_the_z_gap_left_empty() {
    let (regions, slabs) = tee();
    let o = options(SupportMode::Buildplate);
    let s = plan(&regions, &slabs, &o);
    // The slab starts at layer 10 (z 2.0): layer 9 (top 2.0) is the gap, 8 the top.
    assert!(s[9].support.is_empty(), "z gap layer has support");
    assert!(s[10..].iter().all(|l| l.support.is_empty()));
    let grown = regions[0].offset(o.xy_gap, JOIN).unwrap();
    for (j, l) in s.iter().enumerate().take(9) {
        assert!(!l.support.is_empty(), "layer {j} has no support");
        // Nowhere in the part nor within the xy gap of it.
        let inside = l.support.intersection(&grown).area();
        assert!(inside < 1e-9, "layer {j}: {inside} mm² inside");
        // Under the whole overhang but the xy gap round the pillar.
        let want = 400.0 - (4.0 + 2.0 * o.reach(0.2, W)).powi(2);
        assert!(
            l.support.area() > want - 1e-6,
            "layer {j}: {}",
            l.support.area()
        );
    }
    // The interface is the top two support layers, all of them.
    for j in [7, 8] {
        assert!((s[j].interface.area() - s[j].support.area()).abs() < 1e-6);
    }
    assert!(s[6].interface.is_empty());
    // Paths of both kinds, none inside the part.
    let islands = support_islands(&s[8], 0.2, W, &o).unwrap();
    let roles: Vec<PathRole> = islands.iter().flatten().flatten().map(|p| p.role).collect();
    assert!(roles.contains(&PathRole::SupportInterface));
    let islands = support_islands(&s[3], 0.2, W, &o).unwrap();
    let paths: Vec<&Toolpath> = islands.iter().flatten().flatten().collect();
    assert!(paths.iter().all(|p| p.role == PathRole::Support));
    assert!(!paths.is_empty());
    for p in paths {
        for q in &p.points {
            assert!(!grown.contains(*q), "{q:?} inside the part");
        }
    }
}

#[test]
fn buildplate_drops_a_column_that_meets_the_part_and_everywhere_rests_it_on_the_part() {
    // A ledge at layers 0..3 under part of the slab's overhang (x in 0..6).
    let (mut regions, slabs) = tee();
    for r in regions.iter_mut().take(3) {
        *r = r.union(&rect(0.0, 8.0, 6.0, 12.0));
    }
    let ledge = rect(0.0, 8.0, 6.0, 12.0);
    let plate = plan(&regions, &slabs, &options(SupportMode::Buildplate));
    let every = plan(&regions, &slabs, &options(SupportMode::Everywhere));
    for j in 3..9 {
        let over_ledge = plate[j].support.intersection(&ledge).area();
        assert!(over_ledge < 1e-9, "buildplate layer {j}: {over_ledge}");
        let over_ledge = every[j].support.intersection(&ledge).area();
        // Everywhere: over the ledge, less its xy gap, from layer 4 up (layer 3 is the z
        // gap over it).
        if j >= 4 {
            assert!(over_ledge > 10.0, "everywhere layer {j}: {over_ledge}");
        } else {
            assert!(
                over_ledge < 1e-9,
                "z gap over the ledge at {j}: {over_ledge}"
            );
        }
    }
    // Elsewhere both agree.
    assert!((plate[0].support.area() - every[0].support.area()).abs() < 1e-6);
}

#[test]
fn support_top_leaves_the_z_gap_for_any_layer_heights() {
    let s = [
        Slab {
            bottom: 0.0,
            top: 0.2,
        },
        Slab {
            bottom: 0.2,
            top: 0.3,
        },
        Slab {
            bottom: 0.3,
            top: 0.35,
        },
        Slab {
            bottom: 0.35,
            top: 0.45,
        },
    ];
    // Under layer 3 (bottom 0.35) the gap 0.2 leaves 0.15..0.35 empty: layer 0 is too
    // high (top 0.2), so the first layer holds it without a gap.
    assert_eq!(support_top(&s, 3, 0.2), Some(0));
    assert_eq!(support_top(&s, 0, 0.2), None);
    assert_eq!(support_top(&s, 9, 0.2), None);
    assert_eq!(support_top(&s, 3, 0.05), Some(1));
    assert_eq!(support_top(&s, 3, 0.0), Some(2));
}
