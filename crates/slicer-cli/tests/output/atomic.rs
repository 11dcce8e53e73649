use mls_slicer::{Format, GcodeScripts, MachineSettings, OutputOptions, Payload, write_layers};

use crate::fixture::{sample, sample_with_nan};

fn dir_entries(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn failing_writes_keep_the_old_file_and_create_none() {
    let dir = tempfile::tempdir().unwrap();
    for format in Format::ALL {
        let existing = dir.path().join(format!("old.{format}"));
        std::fs::write(&existing, "old contents").unwrap();
        let err = write_layers(&existing, format, &sample_with_nan(), 1.0).unwrap_err();
        assert!(format!("{err:#}").contains("not finite"), "{err:#}");
        assert_eq!(std::fs::read_to_string(&existing).unwrap(), "old contents");

        let fresh = dir.path().join(format!("new.{format}"));
        assert!(write_layers(&fresh, format, &sample_with_nan(), 1.0).is_err());
        assert!(!fresh.exists());
    }
    // No temporary files are left behind.
    let names = dir_entries(dir.path());
    assert!(names.iter().all(|n| n.starts_with("old.")), "{names:?}");
}

#[test]
fn failing_checks_inside_the_writer_also_leave_nothing() {
    // Valid data but heights that round to one G-code Z (the sample in metres, written
    // as mm at 10⁻⁶ mm per unit): the error comes from the payload's check.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.gcode");
    std::fs::write(&path, "old").unwrap();
    let err = write_layers(&path, Format::Gcode, &sample(), 1e-6).unwrap_err();
    assert!(err.to_string().contains("does not rise"), "{err}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
    assert_eq!(dir_entries(dir.path()), ["out.gcode"]);
}

#[test]
fn successful_writes_replace_the_file_with_the_writer_output() {
    let dir = tempfile::tempdir().unwrap();
    let r = sample();
    let scripts = GcodeScripts::default();
    for format in Format::ALL {
        let path = dir.path().join(format!("out.{format}"));
        std::fs::write(&path, "old").unwrap();
        write_layers(&path, format, &r, 1.0).unwrap();
        let mut want = Vec::new();
        Payload::of_layers(&r, format, 1.0, &MachineSettings::default(), &scripts)
            .write(&mut want, format, &OutputOptions::DEFAULT)
            .unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), want, "{format}");
    }
    assert_eq!(dir_entries(dir.path()).len(), Format::ALL.len());
}

#[test]
fn layers_are_not_written_as_gcode_without_toolpaths() {
    let r = sample();
    let err = Payload::Layers(&r)
        .write(Vec::new(), Format::Gcode, &OutputOptions::DEFAULT)
        .unwrap_err();
    assert_eq!(err.kind(), std::io::ErrorKind::InvalidInput);
}
