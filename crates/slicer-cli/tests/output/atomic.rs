use slicer_cli::{OutputFormat, OutputOptions, write_output, write_to};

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
    for format in OutputFormat::ALL {
        let existing = dir.path().join(format!("old.{format}"));
        std::fs::write(&existing, "old contents").unwrap();
        let err = write_output(
            &existing,
            format,
            &sample_with_nan(),
            &OutputOptions::DEFAULT,
        )
        .unwrap_err();
        assert!(format!("{err:#}").contains("not finite"), "{err:#}");
        assert_eq!(std::fs::read_to_string(&existing).unwrap(), "old contents");

        let fresh = dir.path().join(format!("new.{format}"));
        assert!(write_output(&fresh, format, &sample_with_nan(), &OutputOptions::DEFAULT).is_err());
        assert!(!fresh.exists());
    }
    // No temporary files are left behind.
    let names = dir_entries(dir.path());
    assert!(names.iter().all(|n| n.starts_with("old.")), "{names:?}");
}

#[test]
fn failing_option_checks_inside_the_writer_also_leave_nothing() {
    // Valid data but an invalid option: the error comes from inside the atomic write.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.gcode");
    std::fs::write(&path, "old").unwrap();
    let opts =
        OutputOptions::DEFAULT.with_gcode(slicer_cli::GcodeOptions::DEFAULT.with_units_mm(-1.0));
    assert!(write_output(&path, OutputFormat::Gcode, &sample(), &opts).is_err());
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
    assert_eq!(dir_entries(dir.path()), ["out.gcode"]);
}

#[test]
fn successful_writes_replace_the_file_with_the_writer_output() {
    let dir = tempfile::tempdir().unwrap();
    let r = sample();
    for format in OutputFormat::ALL {
        let path = dir.path().join(format!("out.{format}"));
        std::fs::write(&path, "old").unwrap();
        write_output(&path, format, &r, &OutputOptions::DEFAULT).unwrap();
        let mut want = Vec::new();
        write_to(&mut want, format, &r, &OutputOptions::DEFAULT).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), want, "{format}");
    }
    assert_eq!(dir_entries(dir.path()).len(), OutputFormat::ALL.len());
}
