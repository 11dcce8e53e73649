use super::*;

const MK3S: &str = include_str!("../tests/data/prusa_mk3s.ini");

#[test]
fn an_exported_profile_sets_the_machine() {
    let c = PrusaConfig::parse(MK3S).unwrap();
    let m = &c.machine;
    assert_eq!(m.nozzle, Some(0.4));
    assert_eq!(m.filament, Some(1.75));
    assert_eq!(m.bed, Some([250.0, 210.0]));
    assert_eq!(m.temperature, Some(210.0));
    assert_eq!(m.bed_temperature, Some(60.0));
    assert_eq!(m.first_layer_height, Some(0.2));
    assert_eq!(m.perimeters, Some(2));
    assert!((m.infill.unwrap() - 0.15).abs() < 1e-12);
    assert_eq!(m.infill_angle, Some(45.0));
    // 5 top layers × 0.15 = 0.75 > 0.7; 4 × 0.15 = 0.6 > 0.5.
    assert!((m.top_thickness.unwrap() - 0.75).abs() < 1e-12);
    assert!((m.bottom_thickness.unwrap() - 0.6).abs() < 1e-12);
    assert_eq!(m.skirt_loops, Some(1));
    assert_eq!(m.skirt_distance, Some(2.0));
    assert_eq!(m.brim_width, Some(0.0));
    assert_eq!(m.print_speed, Some(45.0));
    assert!((m.first_layer_speed.unwrap() - 22.5).abs() < 1e-12);
    assert_eq!(m.travel_speed, Some(180.0));
    assert_eq!(m.retract, Some(0.8));
    assert_eq!(m.retract_speed, Some(35.0));
    // perimeter_extrusion_width = 0 is automatic: extrusion_width holds.
    assert_eq!(m.line_width, Some(0.45));
    assert_eq!(m.resolution, Some(0.0125));
    assert_eq!(m.seam, Some(Seam::Aligned));
    assert!((m.infill_overlap.unwrap() - 0.25).abs() < 1e-12);
    assert_eq!(m.acceleration, Some(1250.0));
    // What has no meaning here is listed, in the file's order.
    assert_eq!(c.ignored, ["avoid_crossing_perimeters", "wipe"]);
    let w = c.warning().unwrap();
    assert!(w.contains("2 key(s)") && w.contains("wipe"), "{w}");
}

#[test]
fn scripts_take_this_crates_placeholders_or_the_files_values() {
    let c = PrusaConfig::parse(MK3S).unwrap();
    let start = c.start_gcode.as_ref().unwrap();
    let text = start.render(&|name| match name {
        "temperature" => "199".into(),
        "bed_temperature" => "55".into(),
        other => format!("<{other}>"),
    });
    assert!(
        text.starts_with("M862.3 P \"MK3S\" ; printer model check\nG90"),
        "{text}"
    );
    // A flag's temperature reaches the script through the placeholder.
    assert!(text.contains("M104 S199 ; set extruder temp"), "{text}");
    assert!(text.contains("M190 S55 ; wait for bed temp"), "{text}");
    assert!(
        text.contains("M109 S199 ; wait for extruder temp"),
        "{text}"
    );
    // The end script's macro language cannot run here: the default is used, and said.
    assert!(c.end_gcode.is_none());
    assert_eq!(c.unusable_scripts.len(), 1);
    assert!(
        c.unusable_scripts[0].contains("end_gcode"),
        "{:?}",
        c.unusable_scripts
    );
    assert!(c.warning().unwrap().contains("the default script is used"));
}

#[test]
fn malformed_lines_and_values_name_the_line() {
    let e = PrusaConfig::parse("nozzle_diameter = 0.4\nthis is not a setting\n").unwrap_err();
    assert_eq!(
        e,
        ConfigError::NotKeyValue {
            line: 2,
            text: "this is not a setting".into()
        }
    );
    let e = PrusaConfig::parse("# c\n\nnozzle_diameter = wide\n").unwrap_err();
    assert!(
        matches!(&e, ConfigError::BadValue { line: 3, key, .. } if key == "nozzle_diameter"),
        "{e:?}"
    );
    assert!(e.to_string().contains("line 3"), "{e}");
    for bad in [
        "fill_density = lots",
        "bed_shape = 0x0,abc",
        "perimeters = -2",
        "seam_position = left",
    ] {
        assert!(PrusaConfig::parse(bad).is_err(), "{bad}");
    }
    // Empty values and sections read as nothing set.
    let c = PrusaConfig::parse("[printer:MK3S]\nnozzle_diameter = \ntemperature = nil\n").unwrap();
    assert_eq!(c.machine.nozzle, None);
    assert_eq!(c.machine.temperature, None);
}

#[test]
fn flags_win_over_the_profile() {
    let c = PrusaConfig::parse(MK3S).unwrap();
    let flags = MachineSettings {
        temperature: Some(230.0),
        ..MachineSettings::default()
    };
    let m = flags.or(&c.machine);
    assert_eq!(m.temperature, Some(230.0));
    assert_eq!(m.bed_temperature, Some(60.0));
    assert_eq!(m.nozzle, Some(0.4));
}
