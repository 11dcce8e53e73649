//! [`Sliced`]: what a [`crate::Job`] made, and the one write path of every format.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use mls_core::{MlsSurface, OutlierReport};

use crate::error::Error;
use crate::model::{Layer, SliceResult, SliceStats};
use crate::output::{CliOptions, Format, GcodeScripts, OutputOptions, Payload};
use crate::pipeline::SliceOptions;
use crate::plan::LayerPlan;
use crate::process::{ProcessKind, Toolpaths};
use crate::settings::MachineSettings;

/// What [`Sliced::new`] is made of.
pub(crate) struct Parts {
    pub surface: Option<Arc<MlsSurface>>,
    pub slabs: Option<crate::slab::SlabsSummary>,
    pub result: SliceResult,
    pub plan: LayerPlan,
    pub toolpaths: Option<Toolpaths>,
    pub options: SliceOptions,
    pub machine: MachineSettings,
    pub scripts: GcodeScripts,
    pub outliers: Option<OutlierReport>,
    pub units_warning: Option<String>,
    pub toolpath_seconds: Option<f64>,
    pub started: Instant,
}

/// What [`Sliced::into_parts`] gives.
#[derive(Debug)]
#[non_exhaustive]
pub struct SlicedParts {
    /// The layers, parameters and statistics.
    pub result: SliceResult,
    /// The plan behind the layers.
    pub plan: LayerPlan,
    /// The toolpaths of `fdm` and `slm`.
    pub toolpaths: Option<Toolpaths>,
    /// The surface the layers were cut from; `None` for a result joined from slabs
    /// ([`crate::Job::run_slabs`], [`crate::Job::merge_slabs`]), each cut from its own.
    pub surface: Option<Arc<MlsSurface>>,
}

/// A finished slice: the layers, their statistics, the toolpaths where the process makes
/// them, and every format written from them the same way (the same bytes as the
/// `mlsslice` binary writes with the same settings: machine files hold no timestamps or
/// timings).
///
/// ```
/// use mls_slicer::{Format, Job};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let n = 3000;
/// let golden = std::f64::consts::PI * (3.0 - 5.0_f64.sqrt());
/// let points: Vec<[f64; 3]> = (0..n)
///     .map(|i| {
///         let z = 1.0 - (2.0 * f64::from(i) + 1.0) / f64::from(n);
///         let r = (1.0 - z * z).sqrt();
///         let (s, c) = (golden * f64::from(i)).sin_cos();
///         [r * c, r * s, z]
///     })
///     .collect();
/// let sliced = Job::from_points(&points, Some(&points))?.uniform(0.25).run()?;
/// assert_eq!(sliced.layers().len(), 8); // 2 / 0.25
/// assert!(sliced.layers().iter().all(|l| l.contours.iter().all(|c| c.closed)));
/// assert_eq!(sliced.stats().layers, 8);
///
/// let dir = tempfile::tempdir()?;
/// sliced.write(dir.path().join("ball.cli"))?; // the format from the extension
/// sliced.write_as(dir.path().join("ball.txt"), Format::Svg)?;
/// let mut json = Vec::new();
/// sliced.write_to(&mut json, Format::Json)?;
/// assert!(std::fs::read_to_string(dir.path().join("ball.cli"))?.starts_with("$$HEADERSTART"));
/// # Ok(()) }
/// ```
#[derive(Debug)]
pub struct Sliced {
    surface: Option<Arc<MlsSurface>>,
    slabs: Option<crate::slab::SlabsSummary>,
    result: SliceResult,
    plan: LayerPlan,
    toolpaths: Option<Toolpaths>,
    options: SliceOptions,
    machine: MachineSettings,
    scripts: GcodeScripts,
    outliers: Option<OutlierReport>,
    units_warning: Option<String>,
    toolpath_seconds: Option<f64>,
    started: Instant,
    write_seconds: Mutex<Option<f64>>,
}

impl Sliced {
    pub(crate) fn new(p: Parts) -> Self {
        Self {
            surface: p.surface,
            slabs: p.slabs,
            result: p.result,
            plan: p.plan,
            toolpaths: p.toolpaths,
            options: p.options,
            machine: p.machine,
            scripts: p.scripts,
            outliers: p.outliers,
            units_warning: p.units_warning,
            toolpath_seconds: p.toolpath_seconds,
            started: p.started,
            write_seconds: Mutex::new(None),
        }
    }

    /// The layers, bottom to top (input units).
    #[must_use]
    pub fn layers(&self) -> &[Layer] {
        &self.result.layers
    }

    /// The run's statistics (what the JSON's `stats` holds).
    #[must_use]
    pub fn stats(&self) -> &SliceStats {
        &self.result.stats
    }

    /// The whole result: layers, parameters, statistics.
    #[must_use]
    pub const fn result(&self) -> &SliceResult {
        &self.result
    }

    /// The result, taken.
    #[must_use]
    pub fn into_result(self) -> SliceResult {
        self.result
    }

    /// The result, the plan, the toolpaths and the surface, taken.
    #[must_use]
    pub fn into_parts(self) -> SlicedParts {
        SlicedParts {
            result: self.result,
            plan: self.plan,
            toolpaths: self.toolpaths,
            surface: self.surface,
        }
    }

    /// The layer plan behind the layers.
    #[must_use]
    pub const fn plan(&self) -> &LayerPlan {
        &self.plan
    }

    /// The surface the layers were cut from; `None` for a result joined from slabs
    /// ([`crate::Job::run_slabs`], [`crate::Job::merge_slabs`]), each slab cut from its own.
    #[must_use]
    pub const fn surface(&self) -> Option<&Arc<MlsSurface>> {
        self.surface.as_ref()
    }

    /// The thickest uniform stack whose cusp, measured on the surface as every layer of
    /// this slice is, meets the same bound: what these adaptive layers save
    /// ([`crate::uniform_for_bound`], a few uniform slices). `None` for a result joined
    /// from slabs, the projection method, a uniform slice, or when no count up to 65 536
    /// meets the bound.
    ///
    /// # Errors
    /// Those of [`crate::slice()`] (cancellation by `progress` among them).
    pub fn uniform_comparison(
        &self,
        progress: &dyn crate::Progress,
    ) -> Result<Option<crate::UniformStack>, Error> {
        match &self.surface {
            Some(surface) if self.options.plan.uniform.is_none() => {
                crate::uniform_for_bound(surface, &self.options, self.layers(), progress)
            }
            _ => Ok(None),
        }
    }

    /// How the result was cut into slabs and joined; `None` for a whole-cloud run.
    #[must_use]
    pub const fn slabs(&self) -> Option<&crate::slab::SlabsSummary> {
        self.slabs.as_ref()
    }

    /// The toolpaths (mm) of `fdm` and `slm`; `None` for contours.
    #[must_use]
    pub const fn toolpaths(&self) -> Option<&Toolpaths> {
        self.toolpaths.as_ref()
    }

    /// The resolved options the slice ran with.
    #[must_use]
    pub const fn options(&self) -> &SliceOptions {
        &self.options
    }

    /// Which process made it.
    #[must_use]
    pub const fn process(&self) -> ProcessKind {
        self.options.process.process()
    }

    /// What the outlier filter removed (`None` without it).
    #[must_use]
    pub const fn outliers(&self) -> Option<&OutlierReport> {
        self.outliers.as_ref()
    }

    /// The warning about an implausible part size without a unit (machine processes
    /// only), also given to [`crate::Progress::notice`] when it was found.
    #[must_use]
    pub fn units_warning(&self) -> Option<&str> {
        self.units_warning.as_deref()
    }

    /// Seconds the process stage took (`None` for contours).
    #[must_use]
    pub const fn toolpath_seconds(&self) -> Option<f64> {
        self.toolpath_seconds
    }

    /// Seconds the last write took, and the whole job up to its end.
    #[must_use]
    pub fn timings(&self) -> (Option<f64>, f64) {
        let write = self.write_seconds.lock().map_or(None, |w| *w);
        (write, self.started.elapsed().as_secs_f64())
    }

    /// Writes the file `path`, the format from its extension ([`Format::from_extension`]),
    /// atomically: a temporary file beside it, renamed over it only when everything was
    /// written, so a failure leaves the old file (or none). A target that is not a regular
    /// file (a device, a FIFO) is written into, never replaced, and `-` is standard
    /// output; a symbolic link to a file keeps the link and replaces the file.
    ///
    /// # Errors
    /// [`Error::Format`] for an extension that names no format or one the process cannot
    /// write; [`Error::Write`] for bad data or a file-system error.
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        let path = path.as_ref();
        let format = Format::from_extension(path).ok_or_else(|| Error::Format {
            message: format!(
                "cannot tell the output format from {}; use an extension {} or name the format",
                path.display(),
                Format::ALL.map(|f| format!(".{}", f.extension())).join(" ")
            )
            .into(),
        })?;
        self.write_as(path, format)
    }

    /// [`Sliced::write`] in `format`, whatever the extension.
    ///
    /// # Errors
    /// As [`Sliced::write`].
    pub fn write_as(&self, path: impl AsRef<Path>, format: Format) -> Result<(), Error> {
        self.write_as_registered(path, format, |_| ())
    }

    /// [`Sliced::write_as`], calling `register` with the temporary file's path once it
    /// exists and keeping what it returns until the file is complete (or removed): how an
    /// application that handles signals removes an unfinished temporary file (the
    /// `mlsslice` binary does; a library keeps no process-wide state).
    ///
    /// # Errors
    /// As [`Sliced::write`].
    pub fn write_as_registered<G>(
        &self,
        path: impl AsRef<Path>,
        format: Format,
        register: impl FnOnce(&Path) -> G,
    ) -> Result<(), Error> {
        let t = Instant::now();
        self.payload(format)?.write_file_registered(
            path.as_ref(),
            format,
            &self.output_options(),
            register,
        )?;
        if let Ok(mut w) = self.write_seconds.lock() {
            *w = Some(t.elapsed().as_secs_f64());
        }
        Ok(())
    }

    /// Writes `format` to `w` (unbuffered: give a file a [`std::io::BufWriter`]).
    ///
    /// # Errors
    /// [`Error::Format`] when the process cannot write the format; [`Error::Write`]
    /// (with an empty path) for bad data or `w`'s error.
    pub fn write_to(&self, w: impl Write, format: Format) -> Result<(), Error> {
        let payload = self.payload(format)?;
        let fail = |source| Error::Write {
            path: PathBuf::new(),
            format,
            source,
        };
        payload.check().map_err(fail)?;
        payload
            .write(w, format, &self.output_options())
            .map_err(fail)
    }

    /// The one-screen summary the binary prints after a slice, naming `format` and `path`
    /// as written.
    ///
    /// ```
    /// use mls_slicer::{Format, Job};
    /// let cloud = mls_core::synth::sphere(2000, 1.0, mls_core::synth::Sampling::QuasiUniform);
    /// let sliced = Job::from_cloud(cloud).uniform(0.5).run().unwrap();
    /// let text = sliced.summary(Format::Cli, "ball.cli".as_ref());
    /// assert!(text.starts_with("mlsslice: 2000 points → 4 layers"), "{text}");
    /// ```
    #[must_use]
    pub fn summary(&self, format: Format, path: &Path) -> String {
        super::summary::summary(self, format, path)
    }

    /// What `format` is written from: the toolpaths of the process, or the layers; the
    /// contours process writes G-code as the contours made into single perimeters.
    fn payload(&self, format: Format) -> Result<Payload<'_>, Error> {
        let kind = self.process();
        if !format.accepts(kind) {
            return Err(Error::Format {
                message: format.refusal(kind).into(),
            });
        }
        Ok(match &self.toolpaths {
            Some(tp) => Payload::Toolpaths {
                toolpaths: std::borrow::Cow::Borrowed(tp),
                process: Box::new(self.options.process),
                scripts: &self.scripts,
            },
            None => Payload::of_layers(
                &self.result,
                format,
                self.options.units_mm,
                &self.machine,
                &self.scripts,
            ),
        })
    }

    fn output_options(&self) -> OutputOptions {
        OutputOptions::default()
            .with_cli(CliOptions::default().with_units_mm(self.options.units_mm))
    }
}
