//! The library's one error type, [`Error`]: every failure of a [`crate::Job`], from reading
//! the points to writing the machine file. A bad value is always [`Error::InvalidValue`]
//! naming its setting ([`Field`]), however deep it was found, so an application can say
//! it in its own words (the `mlsslice` binary names its flags, the Python binding its
//! keyword arguments).

use std::borrow::Cow;
use std::path::PathBuf;

use mls_core::{MlsError, Real, Vec3};

use crate::field::Field;
use crate::output::{Format, TemplateError};
use crate::plan::PlanError;
use crate::process::ProcessKind;

/// Why a job failed. Bad values name their [`Field`]; the other variants say what to
/// change.
///
/// ```
/// use mls_slicer::{Error, Field, Job};
/// let points = [[0.0, 0.0, 0.0]; 3];
/// let err = Job::from_points(&points, None).and_then(|job| job.cusp(-1.0).run());
/// // Three copies of one point are no surface, and a negative cusp is no bound: the
/// // settings are checked first, before any point is looked at.
/// match err {
///     Err(Error::InvalidValue { field: Field::Cusp, .. }) => {}
///     other => panic!("{other:?}"),
/// }
/// ```
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The run was cancelled ([`crate::CancelToken::cancel`], or
    /// [`crate::Progress::cancelled`]). Nothing was computed that the caller could use.
    #[error("slicing was cancelled")]
    Cancelled,

    /// A setting has a value outside its range.
    ///
    /// How to fix: give a value that meets `expected`, or leave the setting automatic.
    #[error("{field} = {}: {expected}", short(*value))]
    InvalidValue {
        /// The setting.
        field: Field,
        /// The value given (NaN where it was not a number).
        value: Real,
        /// What the value must be.
        expected: Cow<'static, str>,
    },

    /// A count setting (loops, neighbours) is outside its range; `value` is the count as
    /// given, printed as a whole number.
    ///
    /// How to fix: give a count that meets `expected`.
    #[error("{field} = {value}: {expected}")]
    InvalidCount {
        /// The setting.
        field: Field,
        /// The count given.
        value: u64,
        /// What the count must be.
        expected: Cow<'static, str>,
    },

    /// A layer option (`layer_min`, `layer_max`, `uniform`, `first_layer_height`) asks
    /// for a thickness the process cannot build.
    ///
    /// How to fix: give a thickness inside the process's range (the values are in input
    /// units; the range is in mm through `units_mm`), or leave the option to its default.
    #[error(
        "{field} = {value} ({value_mm} mm at {units} mm per unit): {process} {machine}builds layers from {min_mm} to {max_mm} mm"
    )]
    OutsideProcessLimits {
        /// The option.
        field: Field,
        /// The value given, input units.
        value: Real,
        /// The value in mm.
        value_mm: Real,
        /// mm per input unit.
        units: Real,
        /// The process.
        process: ProcessKind,
        /// What sets the range (`"with a 0.4 mm nozzle "`), or empty.
        machine: String,
        /// Thinnest buildable layer, mm.
        min_mm: Real,
        /// Thickest buildable layer, mm.
        max_mm: Real,
    },

    /// No whole number of motor steps lies between the layer limits.
    ///
    /// How to fix: a finer `z_step`, or wider layer limits.
    #[error(
        "z_step {step_mm} mm: no whole number of steps lies between the layer limits {min_mm} and {max_mm} mm"
    )]
    NoWholeSteps {
        /// The step, mm.
        step_mm: Real,
        /// Thinnest layer, mm.
        min_mm: Real,
        /// Thickest layer, mm.
        max_mm: Real,
    },

    /// The input could not be read or is not a usable point cloud: a malformed file (the
    /// message names the line or byte and what was expected), NaN or infinite
    /// coordinates, too few points, a degenerate cloud.
    #[error("{0}")]
    Input(MlsError),

    /// The MLS surface refused the cloud or an evaluation (no neighbours within reach,
    /// a projection that did not converge, …).
    #[error("{0}")]
    Surface(MlsError),

    /// A file could not be read or written. `path` is empty for a stream.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },

    /// A machine file could not be written: bad data or options for the format (the
    /// message names them), or the file system's error.
    #[error("writing {format} to {}: {source}", path.display())]
    Write {
        /// The file (empty for a stream).
        path: PathBuf,
        /// The format.
        format: Format,
        /// The cause: [`std::io::ErrorKind::InvalidData`] for a non-finite number,
        /// [`std::io::ErrorKind::InvalidInput`] for bad options, or the file system's.
        source: std::io::Error,
    },

    /// A partial result of a slab-wise run (a `.slab` file) cannot be read, or does not
    /// join with the others: written by another version or with other settings, for
    /// another input or number of slabs, a slab missing or given twice.
    ///
    /// How to fix: as the message says; slice every slab with the same flags and input
    /// (`--slab K/N`, K from 1 to N) and merge them all.
    #[error("{}{message}", if path.as_os_str().is_empty() { String::new() } else { format!("{}: ", path.display()) })]
    Slab {
        /// The file (empty where the fault is in the set, not one file).
        path: PathBuf,
        /// What is wrong.
        message: Cow<'static, str>,
    },

    /// The output format cannot hold what the process makes (toolpaths as JSON, SLM as
    /// G-code), or a file name's extension names no format.
    ///
    /// How to fix: as the message says: another extension, or another process.
    #[error("{message}")]
    Format {
        /// What is wrong and what to do instead.
        message: Cow<'static, str>,
    },

    /// A G-code template has an unknown placeholder or an unmatched brace.
    #[error("{0}")]
    Template(#[from] TemplateError),

    /// A polygon operation of the process stage refused its input (a non-finite contour
    /// point: a bug upstream, or a hand-made result).
    #[error("process stage: {0}")]
    Polygon(#[from] crate::polygon::PolygonError),

    /// The part has no height along the build axis: there is nothing to stack layers on.
    ///
    /// How to fix: choose an axis along which the part has some height.
    #[error(
        "the cloud is flat across the build axis (height {height:e} along {axis}): there are no layers to slice; choose an axis along which the part has some height"
    )]
    FlatAlongAxis {
        /// The part's height along the axis.
        height: Real,
        /// The build axis.
        axis: Vec3,
    },

    /// No input point could be moved onto the MLS surface, so there is nothing to plan
    /// from.
    ///
    /// How to fix: check h (too small leaves points without neighbours) and the normals.
    #[error("no input point could be moved onto the MLS surface; check h and the normals")]
    NoSurfaceSamples,

    /// The layer plan could not be made (contradictory layer limits, too many layers, …).
    #[error("cannot plan the layers: {0}")]
    Plan(PlanError),
}

/// A number as a message shows it: plainly, but in exponent form when it is very small or
/// very large (`1e-300`, not three hundred zeros).
#[must_use]
pub fn short(v: Real) -> String {
    let a = v.abs();
    if a != 0.0 && a.is_finite() && !(1e-4..1e9).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

impl Error {
    /// The setting a bad value came from, when the error is about one.
    ///
    /// ```
    /// use mls_slicer::{Field, Job, Process};
    /// let points = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    /// let job = Job::from_points(&points, None).unwrap();
    /// let err = job.process(Process::fdm().nozzle(-0.4)).run().unwrap_err();
    /// assert_eq!(err.field(), Some(Field::Nozzle));
    /// assert!(err.to_string().starts_with("nozzle = -0.4"), "{err}");
    /// ```
    #[must_use]
    pub fn field(&self) -> Option<Field> {
        match self {
            Error::InvalidValue { field, .. }
            | Error::InvalidCount { field, .. }
            | Error::OutsideProcessLimits { field, .. } => Some(*field),
            Error::FlatAlongAxis { .. } => Some(Field::Axis),
            Error::NoWholeSteps { .. } => Some(Field::ZStep),
            Error::Plan(e) => e.field(),
            Error::Input(MlsError::InvalidParameter { name, .. })
            | Error::Surface(MlsError::InvalidParameter { name, .. }) => {
                Field::from_core_name(name)
            }
            _ => None,
        }
    }

    /// An [`Error::InvalidValue`].
    pub(crate) fn invalid(field: Field, value: Real, expected: &'static str) -> Self {
        Error::InvalidValue {
            field,
            value,
            expected: Cow::Borrowed(expected),
        }
    }

    /// An [`Error::InvalidValue`] with a message made at run time.
    pub(crate) fn invalid_owned(field: Field, value: Real, expected: String) -> Self {
        Error::InvalidValue {
            field,
            value,
            expected: Cow::Owned(expected),
        }
    }

    /// The MLS surface's error, as an [`Error`]: an invalid option becomes
    /// [`Error::InvalidValue`] when the option is a known [`Field`], file errors
    /// [`Error::Io`], the rest [`Error::Surface`].
    #[must_use]
    pub fn from_surface(e: MlsError) -> Self {
        Self::classify(e, Error::Surface)
    }

    /// A reader's error, as an [`Error`]: as [`Error::from_surface`], but the rest
    /// [`Error::Input`].
    #[must_use]
    pub fn from_input(e: MlsError) -> Self {
        Self::classify(e, Error::Input)
    }

    fn classify(e: MlsError, rest: fn(MlsError) -> Error) -> Self {
        match e {
            MlsError::InvalidParameter { name, value, hint } => match Field::from_core_name(name) {
                Some(field) => Error::InvalidValue {
                    field,
                    value: value.parse().unwrap_or(Real::NAN),
                    expected: Cow::Owned(hint),
                },
                None => rest(MlsError::InvalidParameter { name, value, hint }),
            },
            MlsError::Io { path, error } => Error::Io {
                path,
                source: error,
            },
            other => rest(other),
        }
    }
}

impl From<PlanError> for Error {
    /// A bad value found by the planner is [`Error::InvalidValue`] like any other.
    fn from(e: PlanError) -> Self {
        match e {
            PlanError::InvalidValue {
                field,
                value,
                expected,
            } => Error::invalid(field, value, expected),
            other => Error::Plan(other),
        }
    }
}

impl From<MlsError> for Error {
    /// The surface's and the readers' errors ([`Error::from_surface`]).
    fn from(e: MlsError) -> Self {
        Error::from_surface(e)
    }
}

impl From<std::io::Error> for Error {
    /// An I/O error without a file (a stream).
    fn from(source: std::io::Error) -> Self {
        Error::Io {
            path: PathBuf::new(),
            source,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bad_value_is_invalid_value_however_deep() {
        let deep = Error::from(PlanError::InvalidValue {
            field: Field::Cusp,
            value: -1.0,
            expected: "must be positive",
        });
        assert!(matches!(
            deep,
            Error::InvalidValue {
                field: Field::Cusp,
                ..
            }
        ));
        let core = Error::from_surface(MlsError::InvalidParameter {
            name: "normal_neighbors",
            value: "2".into(),
            hint: "at least 3".into(),
        });
        assert_eq!(core.field(), Some(Field::NormalNeighbors));
        assert!(matches!(core, Error::InvalidValue { value, .. } if value == 2.0));
        assert_eq!(core.to_string(), "normal_neighbors = 2: at least 3");
        let io = Error::from_input(MlsError::Io {
            path: "a.ply".into(),
            error: std::io::Error::other("gone"),
        });
        assert!(matches!(io, Error::Io { .. }));
        assert_eq!(io.to_string(), "a.ply: gone");
    }
}
