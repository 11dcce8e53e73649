use super::*;
use crate::process::ProcessKind;
use crate::settings::MachineSettings;

/// A unit sphere as the budgets see it: height 2, 2 across, h 0.05.
const SPHERE: PartSize = PartSize {
    height: 2.0,
    across: [2.0, 2.0],
    h: 0.05,
    area: 12.6,
};

/// The bunny in metres: 0.15 tall, 0.155 across, h 3.2 mm.
const BUNNY: PartSize = PartSize {
    height: 0.15,
    across: [0.155, 0.12],
    h: 0.0032,
    area: 0.057,
};

const LIMITS: Limits = Limits::new(200_000_000, 8 << 30);

fn check(s: SliceSettings, part: &PartSize) -> Result<WorkEstimate, Error> {
    let opts = s.resolve_for(part.height, 0.01)?;
    check_budgets(&s, &opts, part, &LIMITS)
}

#[test]
fn defaults_pass_with_room() {
    let e = check(SliceSettings::default(), &SPHERE).unwrap();
    assert!(e.layers <= 1000.0 && e.contour_points < 1e6, "{e:?}");
    let fdm = SliceSettings::default()
        .with_process(ProcessKind::Fdm)
        .with_units(Some(1000.0));
    let e = check(fdm, &BUNNY).unwrap();
    assert!(e.layers <= 3000.0 && e.path_points < 1e8, "{e:?}");
    let slm = SliceSettings::default()
        .with_process(ProcessKind::Slm)
        .with_units(Some(1000.0));
    check(slm, &BUNNY).unwrap();
}

#[test]
fn too_many_layers_name_the_thickness() {
    let e = check(SliceSettings::default().with_uniform(Some(4e-6)), &SPHERE).unwrap_err();
    assert_eq!(e.field(), Some(Field::Uniform), "{e}");
    assert!(e.to_string().contains("500000 layers"), "{e}"); // 2 / 4e-6
    let e = check(SliceSettings::default().with_cusp(1e-9), &SPHERE).unwrap_err();
    assert_eq!(e.field(), Some(Field::Cusp), "{e}");
}

#[test]
fn a_fine_chord_names_the_chord_and_what_fits() {
    let e = check(SliceSettings::default().with_chord(1e-12), &SPHERE).unwrap_err();
    assert_eq!(e.field(), Some(Field::Chord), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("contour points") && text.contains("at least"),
        "{text}"
    );
    // The chord it suggests passes.
    let at_least: Real = text
        .rsplit("at least ")
        .next()
        .and_then(|t| t.split_whitespace().next())
        .unwrap()
        .parse()
        .unwrap();
    check(
        SliceSettings::default().with_chord(at_least * 1.01),
        &SPHERE,
    )
    .unwrap();
}

#[test]
fn process_lines_and_loops_are_counted() {
    let slm = |m: MachineSettings| {
        SliceSettings::default()
            .with_process(ProcessKind::Slm)
            .with_machine(m)
    };
    let e = check(
        slm(MachineSettings {
            hatch_spacing: Some(1e-9),
            ..MachineSettings::default()
        }),
        &SPHERE,
    )
    .unwrap_err();
    assert_eq!(e.field(), Some(Field::HatchSpacing), "{e}");
    let e = check(
        slm(MachineSettings {
            hatch_stripes: Some(1e-6),
            ..MachineSettings::default()
        }),
        &SPHERE,
    )
    .unwrap_err();
    assert_eq!(e.field(), Some(Field::HatchStripes), "{e}");
    let fdm = |m: MachineSettings| {
        SliceSettings::default()
            .with_process(ProcessKind::Fdm)
            .with_machine(m)
            .with_units(Some(50.0))
    };
    let e = check(
        fdm(MachineSettings {
            brim_width: Some(1e9),
            ..MachineSettings::default()
        }),
        &SPHERE,
    )
    .unwrap_err();
    assert_eq!(e.field(), Some(Field::BrimWidth), "{e}");
}

#[test]
fn a_part_must_fit_the_machine() {
    let fdm = SliceSettings::default().with_process(ProcessKind::Fdm);
    // The bunny in metres read as mm: 0.155 mm, under one line.
    let e = check(fdm, &BUNNY).unwrap_err();
    assert_eq!(e.field(), Some(Field::Units), "{e}");
    assert!(e.to_string().contains("narrower than one"), "{e}");
    // A unit sphere at 1 m per unit: 2 m across, over the 220 mm bed.
    let e = check(fdm.with_units(Some(1000.0)), &SPHERE).unwrap_err();
    assert_eq!(e.field(), Some(Field::Units), "{e}");
    assert!(e.to_string().contains("does not fit"), "{e}");
}

#[test]
fn small_pieces_far_apart_are_not_one_huge_loop() {
    // Two unit spheres 1.7e6 apart: the width is 1.7e6, the sections a few units long.
    let far = PartSize {
        height: 1.7e6,
        across: [1.7e6, 1.7e6],
        h: 0.1,
        area: 25.0,
    };
    let e = check(SliceSettings::default(), &far).unwrap();
    assert!(e.contour_points < 1e8, "{e:?}");
}

#[test]
fn counts_print_as_whole_numbers() {
    assert_eq!(count(500_000.0), "500000");
    assert_eq!(count(3.2e9), "3.2e9");
}
