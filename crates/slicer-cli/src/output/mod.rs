//! Writers of the layers ([`SliceResult`]) and of their toolpaths: JSON, CLI (Common
//! Layer Interface, ASCII and binary), SVG and G-code.
//!
//! Every writer is generic over [`std::io::Write`] and checks its whole input first (no
//! NaN or infinite number anywhere, a non-zero axis, rising heights), so nothing is written
//! at all for bad data. The writers do no buffering of their own. One way in: a
//! [`Payload`] — the layers, or toolpaths with their process's options — written in a
//! [`Format`] by [`Payload::write`] or, atomically, [`Payload::write_file`];
//! [`crate::Sliced`] picks the payload for its process. There is one G-code writer
//! ([`write_fdm_gcode_with`]): the contours process's G-code is the contours made into
//! single perimeters ([`contour_toolpaths`]).
//!
//! 2D formats (CLI, SVG, G-code) use the layer frame's in-plane coordinates
//! `(u, v) = LayerFrame::from_axis(r.axis).to_layer(p)`; for `--axis z` that is plain (x, y).

mod cli_format;
mod fdm_gcode;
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
pub use json::write_json;
pub use svg::{SvgLayout, SvgOptions, write_svg};
pub use template::{GcodeTemplate, PLACEHOLDERS, TemplateError};
pub use toolpath_svg::{role_colour, write_toolpaths_svg};

use crate::model::{Contour, LayerFrame, SliceResult};
use crate::process::ProcessKind;

/// An output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Format {
    /// The JSON layers document, format version 1 (`json`).
    Json,
    /// Common Layer Interface v2.0, ASCII (`cli`).
    Cli,
    /// Common Layer Interface v2.0, binary, long-format commands (`cli-binary`).
    CliBinary,
    /// An SVG 1.1 picture of the layers (`svg`).
    Svg,
    /// Marlin-flavoured G-code (`gcode`): the FDM toolpaths, or the contours as single
    /// perimeters with the contours process.
    Gcode,
}

impl Format {
    /// All formats, in the order of the names in [`Format::name`].
    pub const ALL: [Format; 5] = [
        Format::Json,
        Format::Cli,
        Format::CliBinary,
        Format::Svg,
        Format::Gcode,
    ];

    /// The format's name on the command line: `json`, `cli`, `cli-binary`, `svg`, `gcode`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Format::Json => "json",
            Format::Cli => "cli",
            Format::CliBinary => "cli-binary",
            Format::Svg => "svg",
            Format::Gcode => "gcode",
        }
    }

    /// The extension a file of this format gets: `json`, `cli`, `clib`, `svg`, `gcode`.
    #[must_use]
    pub const fn extension(self) -> &'static str {
        match self {
            Format::Json => "json",
            Format::Cli => "cli",
            Format::CliBinary => "clib",
            Format::Svg => "svg",
            Format::Gcode => "gcode",
        }
    }

    /// Whether the format can hold what `process` makes: JSON holds contours only,
    /// G-code the contours or FDM toolpaths (not SLM's), CLI and SVG everything.
    ///
    /// ```
    /// use mls_slicer::{Format, ProcessKind};
    /// let f = Format::from_extension("part.GCODE".as_ref()).unwrap();
    /// assert_eq!((f, f.extension()), (Format::Gcode, "gcode"));
    /// assert!(f.accepts(ProcessKind::Fdm) && !f.accepts(ProcessKind::Slm));
    /// assert!(!Format::Json.accepts(ProcessKind::Fdm));
    /// assert_eq!(Format::Gcode.default_process(), ProcessKind::Fdm);
    /// assert_eq!("cli-binary".parse::<Format>().unwrap(), Format::CliBinary);
    /// ```
    #[must_use]
    pub const fn accepts(self, process: ProcessKind) -> bool {
        !matches!(
            (self, process),
            (Format::Json, ProcessKind::Fdm | ProcessKind::Slm) | (Format::Gcode, ProcessKind::Slm)
        )
    }

    /// Why the format cannot hold what `process` makes, and what to write instead (for
    /// [`Format::accepts`] false).
    #[must_use]
    pub fn refusal(self, process: ProcessKind) -> String {
        match (self, process) {
            (Format::Gcode, _) => "--process slm writes CLI (.cli, .clib) or SVG for a powder-bed machine, not G-code; use --process fdm for G-code".to_owned(),
            _ => format!(
                "--process {process}: JSON holds the contours, not toolpaths; write .gcode, .cli, .clib or .svg, or leave --process out"
            ),
        }
    }

    /// The process a file of this format gets when none is chosen: `fdm` for G-code
    /// (a printer runs it), `contours` for the rest.
    #[must_use]
    pub const fn default_process(self) -> ProcessKind {
        match self {
            Format::Gcode => ProcessKind::Fdm,
            _ => ProcessKind::Contours,
        }
    }

    /// The format a file name's extension implies (case-insensitive): `.json`; `.cli`
    /// (ASCII CLI); `.clib` or `.clb` (binary CLI); `.svg`; `.gcode`, `.gco`, `.g`, `.nc`.
    /// `None` for anything else.
    #[must_use]
    pub fn from_extension(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "json" => Some(Format::Json),
            "cli" => Some(Format::Cli),
            "clib" | "clb" => Some(Format::CliBinary),
            "svg" => Some(Format::Svg),
            "gcode" | "gco" | "g" | "nc" => Some(Format::Gcode),
            _ => None,
        }
    }
}

impl fmt::Display for Format {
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

impl FromStr for Format {
    type Err = UnknownFormat;

    /// Parses a name of [`Format::name`] (case-insensitive; `cli_binary` and `clib`
    /// are accepted for `cli-binary`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let lower = s.to_ascii_lowercase();
        match lower.as_str() {
            "cli_binary" | "clib" => return Ok(Format::CliBinary),
            _ => {}
        }
        Format::ALL
            .into_iter()
            .find(|f| f.name() == lower)
            .ok_or_else(|| UnknownFormat(s.to_owned()))
    }
}

/// The options of all writers together, for [`Payload::write`] and [`Payload::write_file`].
#[derive(Debug, Clone, Default, PartialEq)]
#[non_exhaustive]
pub struct OutputOptions {
    /// Options of the CLI writers. Default: [`CliOptions::DEFAULT`].
    pub cli: CliOptions,
    /// Options of the SVG writer. Default: [`SvgOptions::DEFAULT`].
    pub svg: SvgOptions,
}

impl OutputOptions {
    /// Every writer's defaults.
    pub const DEFAULT: Self = Self {
        cli: CliOptions::DEFAULT,
        svg: SvgOptions::DEFAULT,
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
}

/// What a format is written from: the layers as sliced, or the toolpaths a process made
/// of them. Every writer is reached through [`Payload::write`] (or
/// [`Payload::write_file`]); [`crate::Sliced`] picks the payload for its process.
#[derive(Debug, Clone)]
#[non_exhaustive]
#[expect(
    clippy::large_enum_variant,
    reason = "one payload is made per file written; its size on the stack does not matter"
)]
pub enum Payload<'a> {
    /// The layers and their contours (JSON, CLI, SVG).
    Layers(&'a SliceResult),
    /// Toolpaths (G-code, CLI, SVG), with the options of the process that made them and
    /// the G-code's start and end scripts.
    Toolpaths {
        /// The toolpaths, mm.
        toolpaths: std::borrow::Cow<'a, crate::process::Toolpaths>,
        /// The process's options (FDM's for G-code).
        process: Box<crate::process::ProcessOptions>,
        /// The G-code's start and end scripts.
        scripts: &'a GcodeScripts,
    },
}

impl Payload<'_> {
    /// Checks every number before a byte is written (no NaN or infinity, heights that
    /// rise).
    ///
    /// # Errors
    /// [`io::ErrorKind::InvalidData`] naming the first bad number.
    pub fn check(&self) -> io::Result<()> {
        match self {
            Payload::Layers(r) => check_result(r),
            Payload::Toolpaths { toolpaths, .. } => check_toolpaths(toolpaths),
        }
    }

    /// Writes the payload in `format` to `w` (unbuffered).
    ///
    /// # Errors
    /// As the format's writer; [`io::ErrorKind::InvalidInput`] for a format that cannot
    /// hold the payload (G-code of layers: make them toolpaths first, as
    /// [`contour_toolpaths`] does; JSON of toolpaths).
    pub fn write<W: Write>(&self, w: W, format: Format, opts: &OutputOptions) -> io::Result<()> {
        match self {
            Payload::Layers(r) => match format {
                Format::Json => write_json(w, r),
                Format::Cli => write_cli_ascii(w, r, &opts.cli),
                Format::CliBinary => write_cli_binary(w, r, &opts.cli),
                Format::Svg => write_svg(w, r, &opts.svg),
                Format::Gcode => Err(invalid_input(
                    "G-code is written from toolpaths: make the layers into toolpaths first"
                        .to_owned(),
                )),
            },
            Payload::Toolpaths {
                toolpaths,
                process,
                scripts,
            } => write_toolpaths_to(w, format, toolpaths, process, opts, scripts),
        }
    }

    /// Writes the file `path` atomically (a temporary file renamed over it when
    /// complete); bad data is refused before any file is made.
    ///
    /// # Errors
    /// [`crate::Error::Write`] naming the path and format.
    pub fn write_file(
        &self,
        path: &Path,
        format: Format,
        opts: &OutputOptions,
    ) -> Result<(), crate::Error> {
        self.write_file_registered(path, format, opts, |_| ())
    }

    /// [`Payload::write_file`], calling `register` with the temporary file's path once it
    /// exists and keeping what it returns until the file is complete: how an application
    /// that handles signals removes an unfinished temporary file. A target that is not a
    /// regular file (a device, a FIFO) is written into and `-` is standard output: no
    /// temporary file, nothing registered.
    ///
    /// # Errors
    /// [`crate::Error::Write`] naming the path and format.
    pub fn write_file_registered<G>(
        &self,
        path: &Path,
        format: Format,
        opts: &OutputOptions,
        register: impl FnOnce(&Path) -> G,
    ) -> Result<(), crate::Error> {
        let fail = |source: io::Error| crate::Error::Write {
            path: path.to_path_buf(),
            format,
            source,
        };
        // Bad data never even creates a temporary file.
        self.check().map_err(fail)?;
        let mut file = mls_core::AtomicFile::create_output(path).map_err(|e| fail(io_error(e)))?;
        let guard = file.temp_file().map(register);
        file.write_with(|w| {
            self.write(w, format, opts)
                .map_err(|error| mls_core::MlsError::Io {
                    path: path.to_path_buf(),
                    error,
                })
        })
        .map_err(|e| fail(io_error(e)))?;
        file.commit().map_err(|e| fail(io_error(e)))?;
        drop(guard);
        Ok(())
    }
}

/// Writes the layers `r` (a result made earlier, or read back from JSON) to the file
/// `path` in `format`, atomically, as a contours job would: G-code as the contours made
/// into single perimeters with the default machine settings, CLI in mm through
/// `units_mm`.
///
/// # Errors
/// [`crate::Error::Write`] naming the path and format.
pub fn write_layers(
    path: &Path,
    format: Format,
    r: &SliceResult,
    units_mm: Real,
) -> Result<(), crate::Error> {
    let scripts = GcodeScripts::default();
    let machine = crate::settings::MachineSettings::default();
    let opts = OutputOptions::default().with_cli(CliOptions::default().with_units_mm(units_mm));
    Payload::of_layers(r, format, units_mm, &machine, &scripts).write_file(path, format, &opts)
}

impl<'a> Payload<'a> {
    /// What `format` is written from for the layers `r` of the contours process: the
    /// layers themselves, or for G-code the contours made into single perimeters
    /// ([`contour_toolpaths`]) with `machine`'s FDM settings.
    #[must_use]
    pub fn of_layers(
        r: &'a SliceResult,
        format: Format,
        units_mm: Real,
        machine: &crate::settings::MachineSettings,
        scripts: &'a GcodeScripts,
    ) -> Self {
        if format == Format::Gcode {
            let fdm = machine.fdm_options();
            Payload::Toolpaths {
                toolpaths: std::borrow::Cow::Owned(contour_toolpaths(r, units_mm, fdm.line_width)),
                process: Box::new(crate::process::ProcessOptions::Fdm(fdm)),
                scripts,
            }
        } else {
            Payload::Layers(r)
        }
    }
}

/// The contours of `r` as toolpaths (mm, `units_mm` per input unit): each closed contour
/// one perimeter loop of `width`, each open one a single line, in the order sliced, heights
/// above the lowest layer's bottom. What the contours process writes as G-code.
#[must_use]
pub fn contour_toolpaths(
    r: &SliceResult,
    units_mm: Real,
    width: Real,
) -> crate::process::Toolpaths {
    use crate::process::{LayerToolpaths, PathRole, ProcessKind, Toolpath, Toolpaths};
    let frame = LayerFrame::from_axis(r.axis);
    let base = r
        .layers
        .iter()
        .map(|l| l.bottom)
        .reduce(Real::min)
        .unwrap_or(0.0);
    let layers = r
        .layers
        .iter()
        .map(|l| LayerToolpaths {
            index: l.index,
            bottom: (l.bottom - base) * units_mm,
            top: (l.top - base) * units_mm,
            height: l.thickness * units_mm,
            paths: l
                .contours
                .iter()
                .filter(|c| c.points.len() >= 2)
                .map(|c| Toolpath {
                    role: if c.closed {
                        PathRole::WallOuter
                    } else {
                        PathRole::OpenLine
                    },
                    closed: c.closed,
                    width,
                    points: contour_uv(&frame, c)
                        .into_iter()
                        .map(|[u, v]| [u * units_mm, v * units_mm])
                        .collect(),
                    travel: Vec::new(),
                })
                .collect(),
            hole_area: 0.0,
            overhang: Vec::new(),
        })
        .collect();
    Toolpaths {
        process: ProcessKind::Contours,
        units_mm,
        base,
        layers,
        stats: crate::process::ProcessStats::default(),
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
    format: Format,
    t: &crate::process::Toolpaths,
    process: &crate::process::ProcessOptions,
    opts: &OutputOptions,
    scripts: &GcodeScripts,
) -> io::Result<()> {
    match (format, process) {
        (Format::Gcode, crate::process::ProcessOptions::Fdm(o)) => {
            write_fdm_gcode_with(w, t, o, scripts, &o.quality)
        }
        (Format::Gcode, _) => Err(invalid_input(format!(
            "G-code is written for the fdm process, not {}",
            process.process()
        ))),
        (Format::Cli, _) => write_toolpaths_cli_ascii(w, t, &opts.cli),
        (Format::CliBinary, _) => write_toolpaths_cli_binary(w, t, &opts.cli),
        (Format::Svg, _) => write_toolpaths_svg(w, t, &opts.svg),
        (Format::Json, _) => Err(invalid_input(
            "JSON holds the contours, not toolpaths; write it with the contours process".to_owned(),
        )),
    }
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
        for f in Format::ALL {
            assert_eq!(f.name().parse::<Format>().unwrap(), f);
        }
        assert!("pdf".parse::<Format>().is_err());
        let ext = |s: &str| Format::from_extension(Path::new(s));
        assert_eq!(ext("a/b.JSON"), Some(Format::Json));
        assert_eq!(ext("b.cli"), Some(Format::Cli));
        assert_eq!(ext("b.clib"), Some(Format::CliBinary));
        assert_eq!(ext("b.svg"), Some(Format::Svg));
        assert_eq!(ext("b.gco"), Some(Format::Gcode));
        assert_eq!(ext("b.nc"), Some(Format::Gcode));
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
