//! Writers of a [`SliceResult`]: JSON, CLI (Common Layer Interface, ASCII and binary), SVG and
//! G-code.
//!
//! Every writer is generic over [`std::io::Write`] and checks the whole result first (no
//! NaN or infinite number anywhere, a non-zero axis), so nothing is written at all for bad
//! data. The writers do no buffering of their own: hand them a [`std::io::BufWriter`] when
//! writing to a file. [`write_output`] does that and writes atomically (a temporary file
//! renamed over the target only on success).
//!
//! Entry points: [`write_json`], [`write_cli_ascii`], [`write_cli_binary`], [`write_svg`],
//! [`write_gcode`], the dispatcher [`write_to`] and the file writer [`write_output`].
//!
//! 2D formats (CLI, SVG, G-code) use the layer frame's in-plane coordinates
//! `(u, v) = LayerFrame::from_axis(r.axis).to_layer(p)`; for `--axis z` that is plain (x, y).

mod cli_format;
mod fdm_gcode;
mod gcode;
mod json;
mod svg;
mod template;
mod toolpath_svg;

use std::fmt;
use std::io::{self, Write};
use std::path::Path;
use std::str::FromStr;

use mls_core::Real;

pub use cli_format::{
    CliOptions, write_cli_ascii, write_cli_binary, write_toolpaths_cli_ascii,
    write_toolpaths_cli_binary,
};
pub use fdm_gcode::write_fdm_gcode_with;
pub use fdm_gcode::{BED_MARGIN, GcodeScripts, bed_placement, check_toolpaths, write_fdm_gcode};
pub use gcode::{GcodeOptions, write_gcode};
pub use json::write_json;
pub use svg::{SvgLayout, SvgOptions, write_svg};
pub use template::{GcodeTemplate, PLACEHOLDERS, TemplateError};
pub use toolpath_svg::{role_colour, write_toolpaths_svg};

use crate::model::{Contour, LayerFrame, SliceResult};

/// An output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OutputFormat {
    /// The JSON layers document, format version 1 (`json`).
    Json,
    /// Common Layer Interface v2.0, ASCII (`cli`).
    Cli,
    /// Common Layer Interface v2.0, binary, long-format commands (`cli-binary`).
    CliBinary,
    /// An SVG 1.1 picture of the layers (`svg`).
    Svg,
    /// Marlin-flavoured G-code of the perimeters (`gcode`).
    Gcode,
}

impl OutputFormat {
    /// All formats, in the order of the names in [`OutputFormat::name`].
    pub const ALL: [OutputFormat; 5] = [
        OutputFormat::Json,
        OutputFormat::Cli,
        OutputFormat::CliBinary,
        OutputFormat::Svg,
        OutputFormat::Gcode,
    ];

    /// The format's name on the command line: `json`, `cli`, `cli-binary`, `svg`, `gcode`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            OutputFormat::Json => "json",
            OutputFormat::Cli => "cli",
            OutputFormat::CliBinary => "cli-binary",
            OutputFormat::Svg => "svg",
            OutputFormat::Gcode => "gcode",
        }
    }

    /// The format a file name's extension implies (case-insensitive): `.json`; `.cli`
    /// (ASCII CLI); `.clib` or `.clb` (binary CLI); `.svg`; `.gcode`, `.gco`, `.g`, `.nc`.
    /// `None` for anything else.
    #[must_use]
    pub fn from_extension(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "json" => Some(OutputFormat::Json),
            "cli" => Some(OutputFormat::Cli),
            "clib" | "clb" => Some(OutputFormat::CliBinary),
            "svg" => Some(OutputFormat::Svg),
            "gcode" | "gco" | "g" | "nc" => Some(OutputFormat::Gcode),
            _ => None,
        }
    }
}

impl fmt::Display for OutputFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The error of parsing an unknown format name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownFormat(pub String);

impl fmt::Display for UnknownFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown output format {:?}; expected one of json, cli, cli-binary, svg, gcode",
            self.0
        )
    }
}

impl std::error::Error for UnknownFormat {}

impl FromStr for OutputFormat {
    type Err = UnknownFormat;

    /// Parses a name of [`OutputFormat::name`] (case-insensitive; `cli_binary` and `clib`
    /// are accepted for `cli-binary`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let lower = s.to_ascii_lowercase();
        match lower.as_str() {
            "cli_binary" | "clib" => return Ok(OutputFormat::CliBinary),
            _ => {}
        }
        OutputFormat::ALL
            .into_iter()
            .find(|f| f.name() == lower)
            .ok_or_else(|| UnknownFormat(s.to_owned()))
    }
}

/// The options of all writers together, for [`write_to`] and [`write_output`].
#[derive(Debug, Clone, Default, PartialEq)]
#[non_exhaustive]
pub struct OutputOptions {
    /// Options of the CLI writers. Default: [`CliOptions::DEFAULT`].
    pub cli: CliOptions,
    /// Options of the SVG writer. Default: [`SvgOptions::DEFAULT`].
    pub svg: SvgOptions,
    /// Options of the G-code writer. Default: [`GcodeOptions::DEFAULT`].
    pub gcode: GcodeOptions,
}

impl OutputOptions {
    /// Every writer's defaults.
    pub const DEFAULT: Self = Self {
        cli: CliOptions::DEFAULT,
        svg: SvgOptions::DEFAULT,
        gcode: GcodeOptions::DEFAULT,
    };

    /// With these CLI options.
    #[must_use]
    pub fn with_cli(mut self, cli: CliOptions) -> Self {
        self.cli = cli;
        self
    }

    /// With these SVG options.
    #[must_use]
    pub fn with_svg(mut self, svg: SvgOptions) -> Self {
        self.svg = svg;
        self
    }

    /// With these G-code options.
    #[must_use]
    pub fn with_gcode(mut self, gcode: GcodeOptions) -> Self {
        self.gcode = gcode;
        self
    }
}

/// Writes `r` in `format` to `w`.
///
/// # Errors
/// As the format's writer: [`io::ErrorKind::InvalidData`] for a non-finite number in `r`,
/// [`io::ErrorKind::InvalidInput`] for bad options, or the error of `w`.
pub fn write_to<W: Write>(
    w: W,
    format: OutputFormat,
    r: &SliceResult,
    opts: &OutputOptions,
) -> io::Result<()> {
    match format {
        OutputFormat::Json => write_json(w, r),
        OutputFormat::Cli => write_cli_ascii(w, r, &opts.cli),
        OutputFormat::CliBinary => write_cli_binary(w, r, &opts.cli),
        OutputFormat::Svg => write_svg(w, r, &opts.svg),
        OutputFormat::Gcode => write_gcode(w, r, &opts.gcode),
    }
}

/// Writes process toolpaths in `format` to `w`: G-code (FDM toolpaths only, with
/// `scripts`), CLI ASCII or binary, or SVG. JSON holds contours, not toolpaths.
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for JSON, G-code of toolpaths that are not FDM's, or
/// bad options; otherwise as the format's writer.
pub fn write_toolpaths_to<W: Write>(
    w: W,
    format: OutputFormat,
    t: &crate::process::Toolpaths,
    process: &crate::process::ProcessOptions,
    opts: &OutputOptions,
    scripts: &GcodeScripts,
) -> io::Result<()> {
    match (format, process) {
        (OutputFormat::Gcode, crate::process::ProcessOptions::Fdm(o)) => {
            write_fdm_gcode(w, t, o, scripts)
        }
        (OutputFormat::Gcode, _) => Err(invalid_input(format!(
            "G-code is written for the fdm process, not {}",
            process.process()
        ))),
        (OutputFormat::Cli, _) => write_toolpaths_cli_ascii(w, t, &opts.cli),
        (OutputFormat::CliBinary, _) => write_toolpaths_cli_binary(w, t, &opts.cli),
        (OutputFormat::Svg, _) => write_toolpaths_svg(w, t, &opts.svg),
        (OutputFormat::Json, _) => Err(invalid_input(
            "JSON holds the contours, not toolpaths; write it with the contours process".to_owned(),
        )),
    }
}

/// Why [`write_output`] could not write a file. Its message names the format, the path and
/// the cause.
#[derive(Debug, thiserror::Error)]
#[error("writing {format} to {}: {error}", path.display())]
pub struct WriteError {
    /// The file that was to be written.
    pub path: std::path::PathBuf,
    /// The format.
    pub format: OutputFormat,
    /// The cause: [`io::ErrorKind::InvalidData`] for a non-finite number in the result,
    /// [`io::ErrorKind::InvalidInput`] for bad options, or the file system's error. Part of
    /// the message, not a separate `source`, so a printed chain names it once.
    pub error: io::Error,
}

/// Writes `r` in `format` to the file `path`, atomically: the data goes to a temporary file
/// beside `path`, which replaces `path` only when everything was written. On any error an
/// existing file at `path` is left as it was, and no file is created where none was.
///
/// # Errors
/// When the data or options are invalid (see [`write_to`]) or the file cannot be written;
/// the message names the path.
pub fn write_output(
    path: &Path,
    format: OutputFormat,
    r: &SliceResult,
    opts: &OutputOptions,
) -> Result<(), WriteError> {
    let fail = |error: io::Error| WriteError {
        path: path.to_path_buf(),
        format,
        error,
    };
    // Check before touching the file system, so bad data never even creates a temp file.
    check_result(r).map_err(fail)?;
    let mut file = mls_core::AtomicFile::create(path).map_err(|e| fail(io_error(e)))?;
    file.write_with(|w| {
        write_to(w, format, r, opts).map_err(|error| mls_core::MlsError::Io {
            path: path.to_path_buf(),
            error,
        })
    })
    .map_err(|e| fail(io_error(e)))?;
    file.commit().map_err(|e| fail(io_error(e)))
}

/// The I/O error inside an error of the atomic writer.
fn io_error(e: mls_core::MlsError) -> io::Error {
    match e {
        mls_core::MlsError::Io { error, .. } => error,
        other => io::Error::other(other.to_string()),
    }
}

/// Checks that every number of `r` is finite and the axis is not zero: what every writer
/// checks before it writes a byte.
///
/// # Errors
/// [`io::ErrorKind::InvalidData`] naming the first bad number.
pub fn check_result(r: &SliceResult) -> io::Result<()> {
    let bad = |what: String| Err(invalid_data(format!("{what} is not finite")));
    if !r.axis.is_finite() {
        return bad("the axis".to_owned());
    }
    if r.axis.length_squared() == 0.0 {
        return Err(invalid_data("the axis is zero".to_owned()));
    }
    for layer in &r.layers {
        let i = layer.index;
        for (name, x) in [
            ("bottom", layer.bottom),
            ("top", layer.top),
            ("thickness", layer.thickness),
            ("slice_height", layer.slice_height),
        ] {
            if !x.is_finite() {
                return bad(format!("layer {i}: {name}"));
            }
        }
        for (c, contour) in layer.contours.iter().enumerate() {
            if let Some(p) = contour.points.iter().position(|p| !p.is_finite()) {
                return bad(format!("layer {i} contour {c} point {p}"));
            }
        }
    }
    let s = &r.stats;
    if !s.max_chord_error.is_finite() {
        return bad("stats.max_chord_error".to_owned());
    }
    if !s.max_cusp.is_finite() {
        return bad("stats.max_cusp".to_owned());
    }
    if let Some((k, _)) = s
        .seconds
        .stages()
        .into_iter()
        .find(|(_, v)| v.is_some_and(|v| !v.is_finite()))
    {
        return bad(format!("stats.seconds.{k}"));
    }
    Ok(())
}

pub(crate) fn invalid_data(msg: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidData, msg)
}

pub(crate) fn invalid_input(msg: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, msg)
}

/// Checks that an option is finite and positive (or ≥ 0 with `allow_zero`).
pub(crate) fn check_option(name: &str, x: Real, allow_zero: bool) -> io::Result<()> {
    let ok = x.is_finite() && (x > 0.0 || (allow_zero && x == 0.0));
    if ok {
        Ok(())
    } else {
        let want = if allow_zero { "≥ 0" } else { "> 0" };
        Err(invalid_input(format!(
            "option {name} = {x} must be finite and {want}"
        )))
    }
}

/// A number with a fixed count of decimals, never printed as `-0.000`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fixed(pub Real, pub usize);

impl fmt::Display for Fixed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = format!("{:.*}", self.1, self.0);
        match s.strip_prefix('-') {
            Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => f.write_str(rest),
            _ => f.write_str(&s),
        }
    }
}

/// A contour's points in layer (u, v) coordinates.
pub(crate) fn contour_uv(frame: &LayerFrame, c: &Contour) -> Vec<[Real; 2]> {
    c.points.iter().map(|&p| frame.to_layer(p)).collect()
}

/// Twice the signed area of a closed polygon (positive when counter-clockwise).
pub(crate) fn signed_area2(pts: &[[Real; 2]]) -> Real {
    let n = pts.len();
    (0..n)
        .map(|i| {
            let a = pts[i];
            let b = pts[(i + 1) % n];
            a[0] * b[1] - b[0] * a[1]
        })
        .sum()
}

/// The (u, v) bounding box `[min, max]` of all contour points, `None` when there are none.
pub(crate) fn uv_bounds(frame: &LayerFrame, r: &SliceResult) -> Option<[[Real; 2]; 2]> {
    let mut bounds: Option<[[Real; 2]; 2]> = None;
    for p in r
        .layers
        .iter()
        .flat_map(|l| &l.contours)
        .flat_map(|c| &c.points)
    {
        let q = frame.to_layer(*p);
        let b = bounds.get_or_insert([q, q]);
        for k in 0..2 {
            b[0][k] = b[0][k].min(q[k]);
            b[1][k] = b[1][k].max(q[k]);
        }
    }
    bounds
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_never_prints_negative_zero() {
        assert_eq!(Fixed(-0.0001, 3).to_string(), "0.000");
        assert_eq!(Fixed(-0.0, 2).to_string(), "0.00");
        assert_eq!(Fixed(-1.25, 1).to_string(), "-1.2");
        assert_eq!(Fixed(2.0, 0).to_string(), "2");
        assert_eq!(Fixed(-0.4, 0).to_string(), "0");
    }

    #[test]
    fn formats_from_names_and_extensions() {
        for f in OutputFormat::ALL {
            assert_eq!(f.name().parse::<OutputFormat>().unwrap(), f);
        }
        assert!("pdf".parse::<OutputFormat>().is_err());
        let ext = |s: &str| OutputFormat::from_extension(Path::new(s));
        assert_eq!(ext("a/b.JSON"), Some(OutputFormat::Json));
        assert_eq!(ext("b.cli"), Some(OutputFormat::Cli));
        assert_eq!(ext("b.clib"), Some(OutputFormat::CliBinary));
        assert_eq!(ext("b.svg"), Some(OutputFormat::Svg));
        assert_eq!(ext("b.gco"), Some(OutputFormat::Gcode));
        assert_eq!(ext("b.nc"), Some(OutputFormat::Gcode));
        assert_eq!(ext("b.stl"), None);
        assert_eq!(ext("noext"), None);
    }

    #[test]
    fn signed_area_of_unit_square_is_positive_ccw() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert!((signed_area2(&sq) - 2.0).abs() < 1e-12);
        let mut cw = sq;
        cw.reverse();
        assert!((signed_area2(&cw) + 2.0).abs() < 1e-12);
    }
}
