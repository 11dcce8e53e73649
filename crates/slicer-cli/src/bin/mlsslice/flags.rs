//! The libraries name the options their errors are about by field ([`mls_slicer::Field`],
//! [`mls_core::MlsError::InvalidParameter`]'s `name`); this module says the same in the
//! command line's words, naming the flags.

use mls_core::MlsError;
use mls_slicer::{Error, Field, PlanError, short};

/// The flag that sets a field ([`Field::flag`]; its name where no flag sets it).
fn slice_flag(field: Field) -> String {
    field.flag().unwrap_or_else(|| field.name().to_owned())
}

/// Whether the field is an mls-core option (its errors say `invalid --flag = value`).
const fn is_core(field: Field) -> bool {
    matches!(
        field,
        Field::H
            | Field::HFactor
            | Field::Cutoff
            | Field::NormalNeighbors
            | Field::NormalSmoothing
            | Field::OutlierNeighbors
            | Field::Outliers
    )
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

/// A job's error, in the command line's words (its flags).
pub fn job_error(err: Error, axis_text: &str) -> anyhow::Error {
    match err {
        Error::InvalidValue {
            field: Field::Axis,
            expected,
            ..
        } => anyhow::anyhow!("--axis {axis_text:?}: {expected}"),
        Error::InvalidValue {
            field: Field::H,
            value,
            expected,
        } => anyhow::anyhow!(
            "invalid --h {value}: {expected} (`--h auto` picks h from the point spacing)"
        ),
        Error::InvalidValue {
            field,
            value,
            expected,
        } if is_core(field) => {
            anyhow::anyhow!("invalid {} = {value}: {expected}", slice_flag(field))
        }
        Error::InvalidValue {
            field: Field::BedSize,
            value,
            expected,
        } if value.is_nan() => anyhow::anyhow!("--bed-size: {expected}"),
        Error::InvalidValue {
            field,
            value,
            expected,
        } => anyhow::anyhow!("{} {}: {expected}", slice_flag(field), short(value)),
        Error::InvalidCount {
            field,
            value,
            expected,
        } => anyhow::anyhow!("{} {value}: {expected}", slice_flag(field)),
        Error::Plan(PlanError::InvalidValue {
            field,
            value,
            expected,
        }) => anyhow::anyhow!("{} {value}: {expected}", slice_flag(field)),
        Error::Plan(PlanError::ContradictoryLayerLimits {
            layer_min,
            layer_max,
        }) => anyhow::anyhow!(
            "--layer-min {layer_min} is larger than --layer-max {layer_max}: the thinnest layer cannot be thicker than the thickest"
        ),
        Error::OutsideProcessLimits {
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
        Error::NoWholeSteps {
            step_mm,
            min_mm,
            max_mm,
        } => anyhow::anyhow!(
            "--z-step {step_mm}: no whole number of steps lies between the layer limits {min_mm} and {max_mm} mm; give a finer step or wider --layer-min/--layer-max"
        ),
        Error::FlatAlongAxis { height, axis } => anyhow::anyhow!(
            "the cloud is flat across the build axis (height {height:e} along {axis}): there \
             are no layers to slice; choose an --axis along which the part has some height"
        ),
        Error::NoSurfaceSamples => anyhow::anyhow!(
            "no input point could be moved onto the MLS surface; check h (--h) and the normals"
        ),
        Error::Surface(e) | Error::Input(e) => core_error(e),
        // The cause is in the message already: no chain to print it twice.
        e @ (Error::Io { .. } | Error::Write { .. }) => anyhow::anyhow!("{e}"),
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
        let e = job_error(
            Error::InvalidValue {
                field: Field::Cusp,
                value: -1.0,
                expected: "must be a positive length in input units".into(),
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
        // The same errors lifted into the library's one error type read the same.
        for core in [
            || MlsError::invalid("std_ratio", -1, "positive"),
            || MlsError::invalid("h", 50, "too large"),
        ] {
            assert_eq!(
                job_error(Error::from_surface(core()), "").to_string(),
                core_error(core()).to_string()
            );
        }
    }
}
