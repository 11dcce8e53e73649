//! [`Job`]: one slice from points to a machine file — read, build the surface, resolve the
//! settings, slice, make toolpaths, write — the sequence every caller (the binary, the
//! viewer, the experiments, the benches, the Python binding) runs, written once.
//!
//! Units: slicing lengths (cusp, chord, layer limits, gaps, h) are in the input's units;
//! machine lengths ([`Process`]'s settings) are in mm; [`Job::units_mm`] is the one
//! conversion (mm per input unit, 1 when not given).

mod process;
mod sliced;
mod summary;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use mls_core::{
    CurvatureEstimator, DataEdge, Limits, MlsSurface, OutlierFilter, OutlierReport, PointCloud,
    Real, Scale, SurfaceKind, SurfaceOptions, Vec3,
};

pub use process::Process;
pub(crate) use sliced::Parts as SlicedBuild;
pub use sliced::{Sliced, SlicedParts};

use crate::error::Error;
use crate::field::Field;
use crate::model::Containment;
use crate::output::GcodeScripts;
use crate::pipeline::{Progress, Stage};
use crate::process::{ProcessKind, ProcessOptions};
use crate::settings::{MethodSetting, SliceSettings};
use crate::verify::Restack;

/// Stops a running [`Job`] from any thread: [`Job::run`] then returns
/// [`Error::Cancelled`] at its next check (between stages and before each layer).
/// Clones share one flag.
///
/// ```
/// use mls_slicer::CancelToken;
/// let token = CancelToken::new();
/// let other = token.clone();
/// std::thread::spawn(move || other.cancel()).join().unwrap();
/// assert!(token.is_cancelled());
/// ```
#[derive(Debug, Clone, Default)]
pub struct CancelToken(Arc<AtomicBool>);

impl CancelToken {
    /// A token not yet cancelled.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Asks every job holding this token to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether [`CancelToken::cancel`] was called.
    #[must_use]
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// Where a job's points come from.
#[derive(Debug, Clone)]
pub(crate) enum Input {
    /// A file, read when the job runs.
    File(PathBuf),
    /// `synth:SHAPE[:N]`, generated when the job runs.
    #[cfg(feature = "synth")]
    Synth(String),
    /// Points in memory.
    Cloud(PointCloud),
    /// A surface already built (the viewer's, reused between slices).
    Surface(Arc<MlsSurface>),
}

/// One slice, from points to a machine file: builder methods that take and return the
/// job, then [`Job::run`].
///
/// ```
/// use mls_slicer::{Job, Process};
/// # fn main() -> Result<(), mls_slicer::Error> {
/// // A unit sphere of 4000 points with exact normals (a Fibonacci lattice).
/// let n = 4000;
/// let golden = std::f64::consts::PI * (3.0 - 5.0_f64.sqrt());
/// let points: Vec<[f64; 3]> = (0..n)
///     .map(|i| {
///         let z = 1.0 - (2.0 * f64::from(i) + 1.0) / f64::from(n);
///         let r = (1.0 - z * z).sqrt();
///         let (s, c) = (golden * f64::from(i)).sin_cos();
///         [r * c, r * s, z]
///     })
///     .collect();
/// let sliced = Job::from_points(&points, Some(&points))?
///     .cusp(0.02)                                // input units
///     .units_mm(20.0)                            // a 40 mm ball
///     .process(Process::fdm().infill(0.15))      // mm, °C, mm/s
///     .run()?;
/// assert!(sliced.layers().len() > 40);
/// assert!(sliced.toolpaths().is_some());
/// let mut gcode = Vec::new();
/// sliced.write_to(&mut gcode, mls_slicer::Format::Gcode)?;
/// assert!(String::from_utf8_lossy(&gcode).contains(";TYPE:WALL-OUTER"));
/// # Ok(()) }
/// ```
#[derive(Clone)]
#[must_use]
pub struct Job {
    pub(crate) input: Input,
    pub(crate) surface: SurfaceOptions,
    pub(crate) outliers: Option<OutlierFilter>,
    pub(crate) settings: SliceSettings,
    pub(crate) process: Process,
    threads: Option<usize>,
    pub(crate) limits: Limits,
    progress: Option<Arc<dyn Progress + Send + Sync>>,
    cancel: CancelToken,
}

/// The most worker threads a job starts, per core: more only queue.
pub const THREADS_PER_CORE: usize = 4;

impl std::fmt::Debug for Job {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Job")
            .field("input", &self.input)
            .field("surface", &self.surface)
            .field("outliers", &self.outliers)
            .field("settings", &self.settings)
            .field("process", &self.process)
            .field("threads", &self.threads)
            .finish_non_exhaustive()
    }
}

impl From<PointCloud> for Job {
    fn from(cloud: PointCloud) -> Self {
        Self::from_cloud(cloud)
    }
}

impl Job {
    fn new(input: Input) -> Self {
        Self {
            input,
            surface: SurfaceOptions::default(),
            outliers: None,
            settings: SliceSettings::default(),
            process: Process::default(),
            threads: None,
            limits: Limits::default(),
            progress: None,
            cancel: CancelToken::new(),
        }
    }

    /// A job on the points of a file (PLY, XYZ/CSV, PCD, OBJ, a Stanford `.conf`), read
    /// when the job runs.
    ///
    /// ```
    /// use mls_slicer::{Error, Job};
    /// // A missing file is found at once, before any setting is looked at.
    /// let err = Job::from_file("no/such/scan.ply").unwrap_err();
    /// assert!(matches!(err, Error::Io { .. }), "{err}");
    /// assert!(err.to_string().starts_with("no/such/scan.ply"));
    /// ```
    ///
    /// # Errors
    /// [`Error::Io`] when the path does not exist or is a folder.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        match std::fs::metadata(path) {
            Ok(m) if m.is_dir() => Err(Error::Io {
                path: path.to_path_buf(),
                source: std::io::Error::new(
                    std::io::ErrorKind::InvalidInput,
                    "is a folder, not a point cloud file",
                ),
            }),
            Ok(_) => Ok(Self::new(Input::File(path.to_path_buf()))),
            Err(source) => Err(Error::Io {
                path: path.to_path_buf(),
                source,
            }),
        }
    }

    /// A job on `input` as the binary reads it: a file, or `synth:SHAPE[:N]` (a
    /// generated test shape: sphere, torus, can, wine-glass, reducer).
    ///
    /// # Errors
    /// As [`Job::from_file`].
    #[cfg(feature = "synth")]
    pub fn from_input(input: &str) -> Result<Self, Error> {
        match input.strip_prefix("synth:") {
            Some(spec) => Ok(Self::new(Input::Synth(spec.to_owned()))),
            None => Self::from_file(input),
        }
    }

    /// A job on points in memory (input units), with a normal per point or none (then
    /// they are estimated).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for [`Field::Normals`] when there is not one normal per
    /// point. NaN, infinite, too few or degenerate points are found when the job runs
    /// ([`Error::Input`]).
    pub fn from_points(points: &[[f64; 3]], normals: Option<&[[f64; 3]]>) -> Result<Self, Error> {
        let positions: Vec<Vec3> = points.iter().copied().map(Vec3::from_array).collect();
        let cloud = match normals {
            None => PointCloud::new(positions),
            Some(n) if n.len() == points.len() => {
                let normals = n.iter().copied().map(Vec3::from_array).collect();
                PointCloud::with_normals(positions, normals).map_err(Error::from_input)?
            }
            Some(n) => {
                #[expect(clippy::cast_precision_loss, reason = "a count, for the message")]
                let value = n.len() as Real;
                return Err(Error::invalid(
                    Field::Normals,
                    value,
                    "must give one normal per point (or none)",
                ));
            }
        };
        Ok(Self::from_cloud(cloud))
    }

    /// A job on a cloud already made.
    pub fn from_cloud(cloud: PointCloud) -> Self {
        Self::new(Input::Cloud(cloud))
    }

    /// A job on a surface already built: no reading and no surface stage (the surface
    /// options of the job are not used).
    pub fn from_surface(surface: Arc<MlsSurface>) -> Self {
        Self::new(Input::Surface(surface))
    }

    // ---- the part and the layers (input units) ----

    /// The build axis, any length but zero. Default +z.
    pub fn axis(mut self, axis: [f64; 3]) -> Self {
        self.settings.axis = Vec3::from_array(axis);
        self
    }

    /// The size of one input unit in mm (1000 for a scan in metres, 25.4 for inches):
    /// the one conversion between the slicing lengths (input units) and the machine's
    /// (mm). Default 1.
    pub fn units_mm(mut self, mm_per_unit: f64) -> Self {
        self.settings.units = Some(mm_per_unit);
        self
    }

    /// What the layers are made into, with the machine's settings (mm). Default
    /// [`Process::contours`].
    pub fn process(mut self, process: Process) -> Self {
        self.process = process;
        self
    }

    /// The cusp height bound δ, input units. Default: 0.5% of the part's height for
    /// contours, a third of the thickest layer for `fdm` and `slm`.
    pub fn cusp(mut self, cusp: f64) -> Self {
        self.settings.cusp = Some(cusp);
        self
    }

    /// The chord error bound δs, input units. Default: half the cusp.
    pub fn chord(mut self, chord: f64) -> Self {
        self.settings.chord = Some(chord);
        self
    }

    /// The thinnest layer, input units. Default: a quarter of the cusp (contours), the
    /// process's thinnest (fdm 0.05 mm, slm 0.02 mm).
    pub fn layer_min(mut self, thickness: f64) -> Self {
        self.settings.layer_min = Some(thickness);
        self
    }

    /// The thickest layer, input units. Default: 25 × cusp, at most an eighth of the
    /// height (contours), the process's thickest (fdm 0.75 × nozzle, slm 0.06 mm).
    pub fn layer_max(mut self, thickness: f64) -> Self {
        self.settings.layer_max = Some(thickness);
        self
    }

    /// Uniform layers of this thickness (input units) instead of adaptive ones.
    pub fn uniform(mut self, thickness: f64) -> Self {
        self.settings.uniform = Some(thickness);
        self
    }

    /// Where the layered part lies against the surface. Default [`Containment::Mid`].
    pub fn containment(mut self, containment: Containment) -> Self {
        self.settings.containment = containment;
        self
    }

    /// Which layers are stacked again by measuring. Default [`Restack::Runs`].
    pub fn restack(mut self, restack: Restack) -> Self {
        self.settings.restack = restack;
        self
    }

    /// Bridge gaps between open contour ends up to this length, input units. Default 0.
    pub fn close_gaps(mut self, max_gap: f64) -> Self {
        self.settings.close_gaps = max_gap;
        self
    }

    /// The hole threshold, a fraction of the typical weight in [0, 1). Default 0.1.
    pub fn hole_weight(mut self, ratio: f64) -> Self {
        self.settings.hole_weight_ratio = ratio;
        self
    }

    /// Whether open contours end where the scan's points do (`true`) or only where the
    /// surface fades (`false`). Default: `true` for contours, `false` for fdm and slm.
    pub fn data_edge(mut self, on: bool) -> Self {
        self.settings.data_edge = Some(on.then_some(DataEdge::DEFAULT));
        self
    }

    /// The largest osculating radius of the contour step, input units. Default: the
    /// part's diagonal.
    pub fn r_max(mut self, r_max: f64) -> Self {
        self.settings.r_max = Some(r_max);
        self
    }

    /// The projection baseline instead of the MLS march: points within `band` (input
    /// units; `None` 2 × spacing) of the plane, chained.
    pub fn projection(mut self, band: Option<f64>) -> Self {
        self.settings.method = MethodSetting::Projection { band };
        self
    }

    /// All slicing settings at once (the process's kind and machine settings come from
    /// [`Job::process`]).
    pub fn settings(mut self, settings: SliceSettings) -> Self {
        self.settings = settings;
        self
    }

    // ---- the surface ----

    /// Which MLS surface. Default [`SurfaceKind::Apss`].
    pub fn surface(mut self, kind: SurfaceKind) -> Self {
        self.surface.kind = kind;
        self
    }

    /// A fixed Gaussian scale h, input units. Default: read from the data's noise.
    pub fn h(mut self, h: f64) -> Self {
        self.surface.scale = Scale::Fixed(h);
        self
    }

    /// h as this multiple of the point spacing.
    pub fn h_factor(mut self, factor: f64) -> Self {
        self.surface.scale = Scale::Auto { factor };
        self
    }

    /// h read from the data per point ([`SurfaceOptions::DEFAULT_FROM_DATA`]).
    pub fn h_from_data(mut self) -> Self {
        self.surface.scale = SurfaceOptions::DEFAULT_FROM_DATA;
        self
    }

    /// The kernel's cutoff, in units of h.
    pub fn cutoff(mut self, cutoff: f64) -> Self {
        self.surface.cutoff = cutoff;
        self
    }

    /// Estimate normals even when the input has them.
    pub fn recompute_normals(mut self, on: bool) -> Self {
        self.surface.recompute_normals = on;
        self
    }

    /// Neighbours of the normal estimate. Default 16.
    pub fn normal_neighbors(mut self, k: usize) -> Self {
        self.surface.normal_neighbors = k;
        self
    }

    /// Smoothing passes over estimated normals (`None`: chosen from the scan's noise).
    pub fn normal_smoothing(mut self, passes: Option<usize>) -> Self {
        self.surface.normal_smoothing = passes;
        self
    }

    /// The curvature estimator. Default [`CurvatureEstimator::Auto`].
    pub fn curvature(mut self, estimator: CurvatureEstimator) -> Self {
        self.surface.curvature = estimator;
        self
    }

    /// All surface options at once.
    pub fn surface_options(mut self, options: SurfaceOptions) -> Self {
        self.surface = options;
        self
    }

    /// Drop isolated points first: mean distance to the `neighbors` nearest above
    /// μ + `std_ratio`·σ (3 and 16 are usual).
    pub fn outliers(mut self, std_ratio: f64, neighbors: usize) -> Self {
        self.outliers = Some(OutlierFilter {
            neighbors,
            std_ratio,
            ..OutlierFilter::default()
        });
        self
    }

    // ---- the run ----

    /// Worker threads (`None`: rayon's pool as it is). The output is the same bytes for
    /// any count.
    pub fn threads(mut self, threads: Option<usize>) -> Self {
        self.threads = threads;
        self
    }

    /// The budgets checked before anything large is allocated: the most points read or
    /// generated, and the memory they may take ([`Limits`]; default: 2×10⁸ points, half
    /// the machine's memory).
    pub fn limits(mut self, limits: Limits) -> Self {
        self.limits = limits;
        self
    }

    /// Checks that `path` can take the output before the work: its folder exists, it is
    /// not a folder, and it is not the input (the same file through any alias). `-` is
    /// standard output.
    ///
    /// ```
    /// # fn main() -> Result<(), Box<dyn std::error::Error>> {
    /// let dir = tempfile::tempdir()?;
    /// let scan = dir.path().join("scan.xyz");
    /// std::fs::write(&scan, "0 0 0\n1 0 0\n0 1 0\n0 0 1\n")?;
    /// let job = mls_slicer::Job::from_file(&scan)?;
    /// assert!(job.check_output(dir.path().join("part.cli")).is_ok());
    /// assert!(job.check_output(&scan).is_err()); // the input itself
    /// assert!(job.check_output(dir.path().join("missing/part.cli")).is_err());
    /// assert!(job.check_output("-").is_ok()); // standard output
    /// # Ok(()) }
    /// ```
    ///
    /// # Errors
    /// [`Error::Io`] naming the path and what is wrong.
    pub fn check_output(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        let path = path.as_ref();
        let inputs: Vec<&Path> = match &self.input {
            Input::File(input) => vec![input.as_path()],
            _ => Vec::new(),
        };
        mls_core::check_output(path, &inputs).map_err(|e| match e {
            mls_core::MlsError::InvalidOutput { path, reason } => Error::Io {
                path,
                source: std::io::Error::new(std::io::ErrorKind::InvalidInput, reason),
            },
            other => Error::from_input(other),
        })
    }

    /// Where progress goes: stages, layers done, planning samples, notices.
    pub fn progress(mut self, progress: impl Progress + Send + 'static) -> Self {
        self.progress = Some(Arc::new(progress));
        self
    }

    /// [`Job::progress`] with a shared reporter.
    pub fn progress_shared(mut self, progress: Arc<dyn Progress + Send + Sync>) -> Self {
        self.progress = Some(progress);
        self
    }

    /// The token that stops this job from another thread.
    pub fn cancel_token(mut self, token: CancelToken) -> Self {
        self.cancel = token;
        self
    }

    /// The slicing settings as they stand (the process folded in).
    #[must_use]
    pub fn slice_settings(&self) -> SliceSettings {
        let mut s = self.settings;
        s.process = self.process.kind();
        s.machine = *self.process.machine();
        s
    }

    /// The process as it stands.
    pub const fn process_settings(&self) -> &Process {
        &self.process
    }

    /// Checks every setting given, before anything is read: what [`Job::run`] does first.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the setting, and the other checks of
    /// [`SliceSettings::validate`].
    pub fn check(&self) -> Result<(), Error> {
        self.slice_settings().validate()?;
        if self.threads == Some(0) {
            return Err(Error::invalid(
                Field::Threads,
                0.0,
                "give at least one thread (or leave it out for all cores)",
            ));
        }
        check_surface_options(&self.surface)
    }

    /// Runs the job: checks the settings, reads the points, builds the surface, slices,
    /// and makes the toolpaths of the process.
    ///
    /// A [`CancelToken`] cancelled before (or while) it runs stops it:
    /// ```
    /// use mls_slicer::{CancelToken, Error, Job};
    /// let cloud = mls_core::PointCloud::new(vec![mls_core::Vec3::ZERO; 4]);
    /// let token = CancelToken::new();
    /// token.cancel();
    /// let run = Job::from_cloud(cloud).cancel_token(token).run();
    /// assert!(matches!(run, Err(Error::Cancelled) | Err(Error::Input(_))));
    /// ```
    ///
    /// # Errors
    /// Any [`Error`]: a bad setting first (nothing read), then the input's, the surface's,
    /// the plan's, the process's; [`Error::Cancelled`] when the token was cancelled.
    pub fn run(self) -> Result<Sliced, Error> {
        self.check()?;
        self.in_pool(Self::run_in_pool)
    }

    /// Runs `work` in the job's worker threads (its own pool when [`Job::threads`] was
    /// given), with the job's progress and cancel token.
    pub(crate) fn in_pool<T: Send>(
        &self,
        work: impl FnOnce(&Self, &JobProgress, Instant) -> Result<T, Error> + Send,
    ) -> Result<T, Error> {
        let started = Instant::now();
        let progress = JobProgress {
            inner: self.progress.clone(),
            cancel: self.cancel.clone(),
        };
        let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
        let threads = self.threads.map(|n| {
            let cap = THREADS_PER_CORE * cores;
            if n > cap {
                progress.notice(&format!(
                    "warning: --threads {n} is more than {THREADS_PER_CORE} per core on this \
                     machine's {cores}; using {cap} (the output is the same for any count)"
                ));
            }
            n.min(cap)
        });
        let pool = match threads {
            Some(n) => Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .thread_name(|i| format!("mlsslice-{i}"))
                    .build()
                    .map_err(|e| Error::Io {
                        path: PathBuf::new(),
                        source: std::io::Error::other(format!(
                            "cannot start the worker threads: {e}"
                        )),
                    })?,
            ),
            None => None,
        };
        match &pool {
            Some(pool) => pool.install(|| work(self, &progress, started)),
            None => work(self, &progress, started),
        }
    }

    fn run_in_pool(&self, progress: &JobProgress, started: Instant) -> Result<Sliced, Error> {
        let settings = self.slice_settings();
        progress.stage(Stage::Read);
        let t = Instant::now();
        let (surface, read_seconds, surface_seconds, points_in, outliers) = match &self.input {
            Input::Surface(surface) => (
                Arc::clone(surface),
                None,
                None,
                surface.positions().len(),
                None,
            ),
            input => {
                let (cloud, outliers) = self.load(input)?;
                let read_seconds = t.elapsed().as_secs_f64();
                let points_in = cloud.len();
                if progress.cancelled() {
                    return Err(Error::Cancelled);
                }
                progress.stage(Stage::Surface {
                    estimating_normals: cloud.normals.is_none() || self.surface.recompute_normals,
                });
                let t = Instant::now();
                let mut options = self.surface;
                if options.limits.is_none() {
                    options.limits = Some(self.limits);
                }
                let surface = MlsSurface::new(cloud, &options).map_err(|e| match e {
                    // The reader's checks, made again on the way in (NaN, too few points).
                    e @ (mls_core::MlsError::NonFiniteCoordinate { .. }
                    | mls_core::MlsError::TooFewPoints { .. }
                    | mls_core::MlsError::DegenerateCloud { .. }) => Error::Input(e),
                    e => Error::from_surface(e),
                })?;
                (
                    Arc::new(surface),
                    Some(read_seconds),
                    Some(t.elapsed().as_secs_f64()),
                    points_in,
                    outliers,
                )
            }
        };
        if progress.cancelled() {
            return Err(Error::Cancelled);
        }
        let units_warning = match settings.process {
            ProcessKind::Contours => None,
            _ => units_warning(&surface, settings.units),
        };
        if let Some(w) = &units_warning {
            progress.notice(w);
        }
        let normals_warning = surface.normals_reoriented().map(|r| r.message());
        if let Some(w) = &normals_warning {
            progress.notice(&format!("warning: {w}"));
        }
        let opts = settings.resolve(&surface)?;
        // The work asked for, against the budgets, before anything long or large starts.
        crate::budget::check_budgets(
            &settings,
            &opts,
            &crate::budget::PartSize::of(&surface, opts.axis),
            &self.limits,
        )?;
        let (mut result, plan) = crate::pipeline::slice(&surface, &opts, progress)?;
        if let Some(message) = normals_warning {
            result.stats.warnings.insert(
                0,
                crate::model::SliceWarning {
                    kind: crate::model::WarningKind::NormalsReoriented,
                    message,
                },
            );
        }
        result.stats.points_in = points_in;
        result.stats.seconds.read = read_seconds;
        result.stats.seconds.surface = surface_seconds;

        let t = Instant::now();
        let toolpaths = process_stage(&mut result, &opts, progress)?;
        let toolpath_seconds = toolpaths.as_ref().map(|_| t.elapsed().as_secs_f64());
        result.stats.seconds.total = Some(started.elapsed().as_secs_f64());
        let scripts = self.scripts();
        Ok(Sliced::new(sliced::Parts {
            surface: Some(surface),
            slabs: None,
            result,
            plan,
            toolpaths,
            options: opts,
            machine: *self.process.machine(),
            scripts,
            outliers,
            units_warning,
            toolpath_seconds,
            started,
        }))
    }

    /// The G-code start and end scripts of the process.
    pub(crate) fn scripts(&self) -> GcodeScripts {
        GcodeScripts::default()
            .with_start(self.process.start_gcode_template().cloned())
            .with_end(self.process.end_gcode_template().cloned())
    }

    /// Reads (or generates) the cloud and drops outliers.
    fn load(&self, input: &Input) -> Result<(PointCloud, Option<OutlierReport>), Error> {
        let cloud = match input {
            Input::File(path) => {
                mls_core::read_cloud_with(path, &self.limits).map_err(Error::from_input)?
            }
            #[cfg(feature = "synth")]
            Input::Synth(spec) => {
                mls_core::synth::from_spec_with(spec, &self.limits).map_err(|e| match e {
                    mls_core::MlsError::UnknownShape { .. } => Error::Input(e),
                    e => Error::from_input(e),
                })?
            }
            Input::Cloud(cloud) => cloud.clone(),
            Input::Surface(_) => {
                return Err(Error::Input(mls_core::MlsError::Internal(
                    "a surface has no cloud to read".to_owned(),
                )));
            }
        };
        let Some(filter) = &self.outliers else {
            return Ok((cloud, None));
        };
        let (kept, report) =
            mls_core::remove_outliers(&cloud, filter).map_err(Error::from_input)?;
        Ok((kept, Some(report)))
    }
}

/// The process stage over the layers of `result` (`None` for contours): the toolpaths, the
/// bed placement check and, for FDM, the overhang figures and warning put into
/// `result`'s stats.
pub(crate) fn process_stage(
    result: &mut crate::model::SliceResult,
    opts: &crate::pipeline::SliceOptions,
    progress: &dyn Progress,
) -> Result<Option<crate::process::Toolpaths>, Error> {
    let process = match opts.process {
        ProcessOptions::Contours => return Ok(None),
        process => process,
    };
    progress.stage(Stage::Process);
    let tp = crate::pipeline::toolpaths(result, &process, opts.units_mm)?;
    if let ProcessOptions::Fdm(o) = &process {
        crate::output::bed_placement(&tp, o).map_err(|e| {
            Error::invalid_owned(
                Field::BedSize,
                Real::NAN,
                e.to_string().trim_start_matches("bed_size: ").to_owned(),
            )
        })?;
        // Overhangs (issue 30): their figures, and a warning where they print over air.
        let overhangs = crate::warnings::overhang_stats(&tp);
        // (Printed with the others at the end, also under --quiet.)
        if let Some(w) = crate::warnings::overhang_warning(&overhangs, &o.support) {
            result.stats.warnings.push(w);
        }
        result.stats.overhangs = Some(overhangs);
    }
    Ok(Some(tp))
}

/// The surface options' own checks, in the settings' names.
fn check_surface_options(o: &SurfaceOptions) -> Result<(), Error> {
    if let Scale::Fixed(h) = o.scale
        && !(h.is_finite() && h > 0.0)
    {
        return Err(Error::invalid(
            Field::H,
            h,
            "h must be a positive length in input units, or automatic",
        ));
    }
    if let Some(n) = o.normal_smoothing
        && n > 16
    {
        #[expect(clippy::cast_precision_loss, reason = "a small count, for the message")]
        return Err(Error::invalid(
            Field::NormalSmoothing,
            n as Real,
            "expected automatic or a number of passes from 0 to 16 (2 is usual)",
        ));
    }
    Ok(())
}

/// The warning when no unit was given and the part's size in mm looks wrong.
fn units_warning(surface: &MlsSurface, units: Option<f64>) -> Option<String> {
    if units.is_some() {
        return None;
    }
    let (lo, hi) = surface.positions().iter().fold(
        (Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    units_warning_for((hi - lo).max_element(), units)
}

/// [`units_warning`] for a part `size` across (its bounding box's largest side).
pub(crate) fn units_warning_for(size: Real, units: Option<f64>) -> Option<String> {
    if units.is_some() {
        return None;
    }
    let s = crate::settings::suggest_units(size)?;
    Some(format!(
        "warning: without --units the part is {:.4} mm across (1 unit = 1 mm), which is {}; \
         if the input is in {}, give --units {} ({:.1} mm)",
        s.size_mm,
        if s.size_mm < crate::settings::PLAUSIBLE_PART_MM.0 {
            "very small"
        } else {
            "very large"
        },
        s.name,
        s.units,
        s.size_mm * s.units
    ))
}

/// The caller's progress and the cancel token, as the pipeline sees them.
pub(crate) struct JobProgress {
    inner: Option<Arc<dyn Progress + Send + Sync>>,
    cancel: CancelToken,
}

impl Progress for JobProgress {
    fn stage(&self, stage: Stage) {
        if let Some(p) = &self.inner {
            p.stage(stage);
        }
    }

    fn layer_done(&self) {
        if let Some(p) = &self.inner {
            p.layer_done();
        }
    }

    fn cancelled(&self) -> bool {
        self.cancel.is_cancelled() || self.inner.as_ref().is_some_and(|p| p.cancelled())
    }

    fn samples_done(&self, done: usize, total: usize) {
        if let Some(p) = &self.inner {
            p.samples_done(done, total);
        }
    }

    fn notice(&self, message: &str) {
        if let Some(p) = &self.inner {
            p.notice(message);
        }
    }
}
