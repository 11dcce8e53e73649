//! The libraries name the options their errors are about by field ([`slicer_cli::Field`],
//! [`mls_core::MlsError::InvalidParameter`]'s `name`); this module says the same in the
//! command line's words, naming the flags.

use mls_core::MlsError;
use slicer_cli::{Field, PlanError, SliceError};

/// The flag that sets a slicer field.
fn slice_flag(field: Field) -> &'static str {
    match field {
        Field::Cusp => "--cusp",
        Field::Chord => "--chord",
        Field::LayerMin => "--layer-min",
        Field::LayerMax => "--layer-max",
        Field::Uniform => "--uniform",
        Field::Axis => "--axis",
        Field::CloseGaps => "--close-gaps",
        Field::HoleWeightRatio => "--hole-weight",
        Field::RMax => "--r-max",
        Field::Band => "--band",
        Field::Units => "--units",
        Field::Nozzle => "--nozzle",
        Field::LineWidth => "--line-width",
        Field::Perimeters => "--perimeters",
        Field::Infill => "--infill",
        Field::InfillAngle => "--infill-angle",
        Field::TopThickness => "--top-thickness",
        Field::BottomThickness => "--bottom-thickness",
        Field::FirstLayerHeight => "--first-layer-height",
        Field::ZStep => "--z-step",
        Field::Filament => "--filament",
        Field::Temperature => "--temperature",
        Field::BedTemperature => "--bed-temperature",
        Field::PrintSpeed => "--print-speed",
        Field::FirstLayerSpeed => "--first-layer-speed",
        Field::TravelSpeed => "--travel-speed",
        Field::Retract => "--retract",
        Field::RetractSpeed => "--retract-speed",
        Field::BedSize => "--bed-size",
        Field::BeamOffset => "--beam-offset",
        Field::HatchSpacing => "--hatch-spacing",
        Field::HatchAngle => "--hatch-angle",
        Field::HatchRotation => "--hatch-rotation",
        Field::HatchStripes => "--hatch-stripes",
        Field::StartGcode => "--start-gcode",
        Field::EndGcode => "--end-gcode",
        // Not a flag; the field name is the best there is.
        _ => field.name(),
    }
}

/// The flag that sets an mls-core option, by its field name.
fn core_flag(name: &str) -> Option<&'static str> {
    Some(match name {
        "h" => "--h",
        "factor" => "--h-factor",
        "cutoff" => "--cutoff",
        "normal_neighbors" => "--normal-neighbors",
        "neighbors" => "--outlier-neighbors",
        "std_ratio" => "--outliers",
        _ => return None,
    })
}

/// A slicer error, in the command line's words.
pub fn slice_error(err: SliceError, axis_text: &str) -> anyhow::Error {
    match err {
        SliceError::InvalidValue {
            field: Field::Axis,
            expected,
            ..
        } => anyhow::anyhow!("--axis {axis_text:?}: {expected}"),
        SliceError::InvalidValue {
            field,
            value,
            expected,
        }
        | SliceError::Plan(PlanError::InvalidValue {
            field,
            value,
            expected,
        }) => anyhow::anyhow!("{} {value}: {expected}", slice_flag(field)),
        SliceError::Plan(PlanError::ContradictoryLayerLimits {
            layer_min,
            layer_max,
        }) => anyhow::anyhow!(
            "--layer-min {layer_min} is larger than --layer-max {layer_max}: the thinnest layer cannot be thicker than the thickest"
        ),
        SliceError::OutsideProcessLimits {
            field,
            value,
            value_mm,
            units,
            process,
            machine,
            min_mm,
            max_mm,
        } => {
            // The first layer's flag is in mm; the layer flags in input units.
            let value = if field == Field::FirstLayerHeight {
                value_mm
            } else {
                value
            };
            let unit_note =
                if (units - 1.0).abs() < f64::EPSILON || field == Field::FirstLayerHeight {
                    String::new()
                } else {
                    format!(" ({value_mm} mm at --units {units})")
                };
            let hint = match field {
                Field::FirstLayerHeight => "",
                _ => " (the value is in input units; leave the flag out for the process's range)",
            };
            anyhow::anyhow!(
                "{} {value}{unit_note}: --process {process} {machine}builds layers from {min_mm} to {max_mm} mm{hint}",
                slice_flag(field)
            )
        }
        SliceError::NoWholeSteps {
            step_mm,
            min_mm,
            max_mm,
        } => anyhow::anyhow!(
            "--z-step {step_mm}: no whole number of steps lies between the layer limits {min_mm} and {max_mm} mm; give a finer step or wider --layer-min/--layer-max"
        ),
        SliceError::FlatAlongAxis { height, axis } => anyhow::anyhow!(
            "the cloud is flat across the build axis (height {height:e} along {axis}): there \
             are no layers to slice; choose an --axis along which the part has some height"
        ),
        SliceError::NoSurfaceSamples => anyhow::anyhow!(
            "no input point could be moved onto the MLS surface; check h (--h) and the normals"
        ),
        SliceError::Surface(e) => core_error(e),
        other => anyhow::Error::from(other),
    }
}

/// An mls-core error, in the command line's words.
pub fn core_error(err: MlsError) -> anyhow::Error {
    match err {
        MlsError::InvalidParameter { name, value, hint } => match core_flag(name) {
            Some("--h") => {
                anyhow::anyhow!(
                    "invalid --h {value}: {hint} (`--h auto` picks h from the point spacing)"
                )
            }
            Some(flag) => anyhow::anyhow!("invalid {flag} = {value}: {hint}"),
            None => anyhow::Error::from(MlsError::InvalidParameter { name, value, hint }),
        },
        other => anyhow::Error::from(other),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_become_flags() {
        let e = slice_error(
            SliceError::InvalidValue {
                field: Field::Cusp,
                value: -1.0,
                expected: "must be a positive length in input units",
            },
            "",
        );
        assert_eq!(
            e.to_string(),
            "--cusp -1: must be a positive length in input units"
        );
        let e = core_error(MlsError::invalid("std_ratio", -1, "positive"));
        assert_eq!(e.to_string(), "invalid --outliers = -1: positive");
        let e = core_error(MlsError::invalid("h", 50, "too large"));
        assert!(e.to_string().contains("--h 50") && e.to_string().contains("--h auto"));
    }
}
