//! The crate's typed error.
//!
//! Bad input (the caller's fault: a malformed file, a NaN coordinate, an `h` that does not
//! fit the cloud) is kept apart from [`MlsError::Internal`] (our bug). Every variant's
//! message names what is wrong and how to fix it, so the CLI can print it as it is.

use std::path::PathBuf;

use crate::math::{Real, Vec3, short, short_vec};

/// Where in an input file a problem was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// A 1-based line number of a text file.
    Line(usize),
    /// A 0-based byte offset of a binary file.
    Byte(u64),
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Location::Line(line) => write!(f, "line {line}"),
            Location::Byte(byte) => write!(f, "byte {byte}"),
        }
    }
}

/// Everything that can go wrong in mls-core. Each message is complete on its own: the
/// wrapping variants ([`MlsError::Io`], [`MlsError::InFile`]) include their cause.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MlsError {
    /// The file could not be opened, read or written.
    ///
    /// How to fix: check the path and its permissions.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The operating system's error (part of the message, not a separate `source`, so
        /// that a printed error chain names it once).
        error: std::io::Error,
    },

    /// The file's contents do not follow its format.
    ///
    /// How to fix: the message names the place and what was expected there; repair or
    /// re-export the file.
    #[error("{format} {location}: {message}")]
    Parse {
        /// The format being read (`"PLY"`, `"PCD"`, …).
        format: &'static str,
        /// Where the problem is.
        location: Location,
        /// What was found and what was expected.
        message: String,
    },

    /// An error while reading a named file: wraps the reader's error so the message names
    /// the file as well as the place inside it.
    ///
    /// How to fix: see the wrapped error; it names the line or byte and what was expected.
    #[error("{}: {error}", path.display())]
    InFile {
        /// The file being read.
        path: PathBuf,
        /// What went wrong inside it (part of the message).
        error: Box<MlsError>,
    },

    /// The file's format is not one we read, or a variant of it we do not support.
    ///
    /// How to fix: convert the file to PLY, XYZ, PCD (ascii/binary) or OBJ.
    #[error("unsupported input: {message}")]
    Unsupported {
        /// What is not supported, with a hint.
        message: String,
    },

    /// A coordinate or normal is NaN or infinite.
    ///
    /// How to fix: remove or repair the point; scanners write NaN for missing returns.
    #[error(
        "point {index} has a non-finite coordinate ({}); remove invalid returns from the scan",
        short_vec(*value)
    )]
    NonFiniteCoordinate {
        /// Index of the point (0-based, in file order).
        index: usize,
        /// The offending vector.
        value: Vec3,
    },

    /// The cloud has fewer points than the operation needs.
    ///
    /// How to fix: give a denser scan; an MLS surface needs a few points per `h`-ball.
    #[error(
        "the cloud has {found} point{} but at least {needed} are needed{}",
        if *found == 1 { "" } else { "s" },
        if *found == 0 { " (is the file empty?)" } else { ": a surface needs a scan with points spread over an area" }
    )]
    TooFewPoints {
        /// Points present.
        found: usize,
        /// Points needed.
        needed: usize,
    },

    /// The cloud spans no surface: all points coincide, or lie on one line.
    ///
    /// How to fix: the input is not a scan of a surface; check the export.
    #[error("degenerate cloud: {reason}")]
    DegenerateCloud {
        /// What the degeneracy is.
        reason: String,
    },

    /// An option is out of its valid range.
    ///
    /// How to fix: follow the hint in the message.
    #[error("invalid {name} = {value}: {hint}")]
    InvalidParameter {
        /// The option's field name in its options struct (`h`, `cutoff`,
        /// `normal_neighbors`, `std_ratio`, …), for an application to name in its own
        /// terms.
        name: &'static str,
        /// The value given.
        value: String,
        /// What the valid range is and what to try.
        hint: String,
    },

    /// A synthetic shape name that [`crate::synth`] does not know (only with its
    /// `synth` feature).
    ///
    /// How to fix: choose one of the names listed in the message.
    #[error("unknown shape {name:?}; choose one of {known}")]
    UnknownShape {
        /// The name given.
        name: String,
        /// The names known, comma-separated.
        known: String,
    },

    /// There is no MLS surface near the point: the Gaussian weights of all points within the
    /// cutoff sum to (almost) nothing.
    ///
    /// How to fix: query closer to the data, or use a larger `h`.
    #[error(
        "no surface near {}: weight sum {weight_sum:.3e} is below the threshold; query closer to the points or increase h",
        short_vec(*point)
    )]
    NoSurfaceNearby {
        /// The query point.
        point: Vec3,
        /// The weight sum found there.
        weight_sum: Real,
    },

    /// The Amenta–Kil projection did not settle.
    ///
    /// How to fix: the point is far from the surface or between two sheets; try a larger
    /// `h` or a point closer to the data.
    #[error(
        "projection from {} did not converge after {iterations} iterations (last step {residual:.3e})",
        short_vec(*point)
    )]
    ProjectionDidNotConverge {
        /// The query point.
        point: Vec3,
        /// Iterations spent.
        iterations: usize,
        /// Length of the last step.
        residual: Real,
    },

    /// A curvature estimate is not defined at the point: too few points for the fit, the
    /// fit is degenerate, or the surface gradient vanishes.
    ///
    /// How to fix: evaluate on the surface, within the data; use a larger `h` or a wider
    /// fit ([`crate::CurvatureEstimator`]).
    #[error("curvature undefined at {}: {reason}", short_vec(*point))]
    CurvatureUndefined {
        /// The query point.
        point: Vec3,
        /// Why.
        reason: String,
    },

    /// An output path that cannot (or must not) be written: its folder is missing or is
    /// not a folder, it names a folder, or it is one of the inputs
    /// ([`crate::check_output`]).
    ///
    /// How to fix: choose another output path; the message says what is wrong with this
    /// one.
    #[error("{}: {reason}", path.display())]
    InvalidOutput {
        /// The output path as given.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },

    /// An input (a file, a `synth:` spec, a `.conf`'s scans) or an option asks for more
    /// points or memory than the [`crate::Limits`] allow. Checked before the memory is
    /// allocated.
    ///
    /// How to fix: check the input (a header count may be wrong); if it is right and the
    /// machine can hold it, raise the limit the message names (`Limits::max_points`, the
    /// command line's `--max-points`; `Limits::max_memory`, `--max-memory`).
    #[error("{}", over_limit_message(subject, what, *kind, *asked, *allowed))]
    OverLimit {
        /// The file or spec concerned (empty when a wrapping [`MlsError::InFile`] names it).
        subject: String,
        /// What asks for the amount (`"the header declares"`, `"the 12 scans declare"`).
        what: String,
        /// Which limit.
        kind: LimitKind,
        /// The amount asked: points, or bytes.
        asked: u64,
        /// The limit: points, or bytes.
        allowed: u64,
    },

    /// A bug in this crate. Please report it with the input that caused it.
    #[error("internal error (a bug in mls-core, please report it): {0}")]
    Internal(String),
}

impl MlsError {
    /// Shorthand for a [`MlsError::Parse`] error.
    pub fn parse(format: &'static str, location: Location, message: impl Into<String>) -> Self {
        MlsError::Parse {
            format,
            location,
            message: message.into(),
        }
    }

    /// Shorthand for a [`MlsError::InvalidParameter`] error.
    pub fn invalid(
        name: &'static str,
        value: impl std::fmt::Display,
        hint: impl Into<String>,
    ) -> Self {
        // A float printed with `{}` can run to hundreds of digits (1e-300): shortened.
        let text = value.to_string();
        let value = match text.parse::<Real>() {
            Ok(x) if text.len() > 24 => short(x),
            _ => text,
        };
        MlsError::InvalidParameter {
            name,
            value,
            hint: hint.into(),
        }
    }
}

/// Which of the [`crate::Limits`] an [`MlsError::OverLimit`] exceeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum LimitKind {
    /// [`crate::Limits::max_points`]: a number of points.
    Points,
    /// [`crate::Limits::max_memory`]: a number of bytes.
    Memory,
}

impl LimitKind {
    /// The limit's field name and the command line's flag for it.
    #[must_use]
    pub const fn option(self) -> &'static str {
        match self {
            Self::Points => "max_points, --max-points",
            Self::Memory => "max_memory, --max-memory",
        }
    }

    /// An amount of this kind in words: "1234 points", "3.2 GiB (3435973837 bytes)".
    #[must_use]
    pub fn amount(self, n: u64) -> String {
        match self {
            Self::Points => format!("{n} point{}", if n == 1 { "" } else { "s" }),
            Self::Memory => format!("{} ({n} bytes)", human_bytes(n)),
        }
    }
}

/// Bytes in binary units with three significant digits: "512 B", "1.50 KiB", "16.0 GiB".
#[must_use]
pub(crate) fn human_bytes(n: u64) -> String {
    const UNITS: [&str; 6] = ["KiB", "MiB", "GiB", "TiB", "PiB", "EiB"];
    if n < 1024 {
        return format!("{n} B");
    }
    #[allow(clippy::cast_precision_loss)] // three digits are shown
    let mut value = n as f64 / 1024.0;
    let mut unit = UNITS[0];
    for next in UNITS.iter().skip(1) {
        if value < 1024.0 {
            break;
        }
        value /= 1024.0;
        unit = next;
    }
    if value < 10.0 {
        format!("{value:.2} {unit}")
    } else if value < 100.0 {
        format!("{value:.1} {unit}")
    } else {
        format!("{value:.0} {unit}")
    }
}

fn over_limit_message(
    subject: &str,
    what: &str,
    kind: LimitKind,
    asked: u64,
    allowed: u64,
) -> String {
    let subject = if subject.is_empty() {
        String::new()
    } else {
        format!("{subject}: ")
    };
    format!(
        "{subject}{what} {}, more than the limit of {} ({}); check the input, or raise the \
         limit if the machine can hold it",
        kind.amount(asked),
        kind.amount(allowed),
        kind.option()
    )
}

/// The crate's result type.
pub type Result<T, E = MlsError> = std::result::Result<T, E>;
