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
