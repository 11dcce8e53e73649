//! Slab-wise slicing with bounded memory: [`Job::run_slabs`] (one machine),
//! [`Job::run_slab`] (one slab, a [`SlabPart`] to write) and [`Job::merge_slabs`] (the
//! parts joined: the same bytes as [`Job::run_slabs`]).
//!
//! **The cut.** A first streaming pass over the input measures the cloud along the axis
//! (its points, lowest and highest heights, bounding box; nothing kept). The part is cut at
//! fixed heights from that extent, `lo + (hi − lo)·i/N`: the same for any thread count,
//! machine or order of the slabs.
//!
//! **One h for every slab.** A scale read from the data (the default, from its noise, or
//! `h_factor` × spacing) is read once, on a reference band: the points within half a
//! slab's height of the middle height (the whole cloud for one slab). Every slab then
//! uses that h, fixed, so its field is the whole cloud's where its points reach. A fixed
//! `h` is used as given; per-point scales (`adaptive`, `data`) stay per point.
//!
//! **Each slab** keeps only its points and a halo of [`HALO_SUPPORTS`] kernel supports
//! (cutoff × h) on each side (streamed for PLY and XYZ/CSV: see
//! [`mls_core::read_cloud_in_band`]), builds its own surface on them, plans its own
//! layers from its own planning samples (those inside the slab), from its bottom to its
//! top (the first slab from the surface's lowest point, the last to its highest, as a
//! whole-cloud run), and traces, measures and smooths them. The slicing settings'
//! defaults (cusp, layer limits) come from the whole cloud's height, the contours'
//! `r_max` from its diagonal, so that every slab plans as a whole-cloud run would.
//!
//! **The join.** The slabs' layers are joined bottom-up, and the process stage (skins,
//! supports, bridges, seams: everything that looks across layers) runs once over the
//! joined stack: the simplest correct halo of layers. Its memory is the toolpaths', not
//! the cloud's; the surface, the large part, follows the largest slab. Layer-step
//! smoothing (`--layer-step`) works within each slab: at a boundary two adjacent layers
//! may differ by more than the step.
//!
//! **The `.slab` file** ([`SlabPart`], format [`FORMAT`] version [`VERSION`]) is one JSON
//! object `{"header": {…}, "result": {…}, "plan": {…}}`. The header: `format`, `version`, `mlsslice` (the writer's version), `settings` (every
//! setting of the job that shapes the output, as text) and `settings_hash` (its FNV-1a
//! 64-bit hash), `slab` (K, from 1) and `slabs` (N), `axis`, `cloud` (the first pass:
//! `points`, `lowest`, `highest`, `min`, `max`), `bounds` (the slab's heights), `h`,
//! `spacing` and `halo` (of the reference band), `points_kept`, `duplicates_removed`,
//! `peak_rss` (bytes, where the system tells), optionally `command` (the flags that
//! made it, for `mlsslice merge`). Then `result` (the slab's layers, parameters and
//! statistics, as the JSON layers document) and `plan` (its layer plan). Numbers are
//! written in the shortest form that reads back to the same `f64`, so a merge from
//! files is the same bytes as one in memory. It is written atomically.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use mls_core::{Band, BandRead, MlsSurface, OutlierReport, PointCloud, Real, Scale, Vec3};
use serde::{Deserialize, Serialize};

use crate::error::Error;
use crate::field::Field;
use crate::job::{Input, Job, JobProgress, Sliced, SlicedBuild, process_stage};
use crate::model::{SliceResult, SliceStats, SliceWarning, StageSeconds, WarningKind};
use crate::options::HeightWindow;
use crate::pipeline::{Progress, Stage};
use crate::plan::LayerPlan;
use crate::process::ProcessKind;

/// The `format` of a `.slab` file.
pub const FORMAT: &str = "mlsslice-slab";

/// The version of the `.slab` format this build writes and reads.
pub const VERSION: u32 = 1;

/// The halo of a slab on each side, in kernel supports (cutoff × h): the points whose
/// weight reaches the slab's heights, and as many again for their normals and for the
/// field a little off the slab's planes (contours' chords, measured walls).
pub const HALO_SUPPORTS: Real = 2.0;

/// The most slabs a run cuts a part into.
pub const MAX_SLABS: usize = 10_000;

/// What the first pass measured of the whole cloud.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CloudExtent {
    /// Points read.
    pub points: u64,
    /// The lowest height along the axis.
    pub lowest: Real,
    /// The highest height along the axis.
    pub highest: Real,
    /// The bounding box's smallest coordinates.
    pub min: Vec3,
    /// The bounding box's largest coordinates.
    pub max: Vec3,
}

impl CloudExtent {
    fn of(read: &BandRead) -> Self {
        Self {
            points: read.points,
            lowest: read.lowest,
            highest: read.highest,
            min: read.min,
            max: read.max,
        }
    }

    /// The part's height along the axis.
    #[must_use]
    pub fn height(&self) -> Real {
        self.highest - self.lowest
    }

    /// The bounding box's diagonal.
    #[must_use]
    pub fn diagonal(&self) -> Real {
        (self.max - self.min).length()
    }

    /// The `i`-th cut of `n` (0: the lowest height, `n`: the highest).
    #[must_use]
    pub fn cut(&self, i: usize, n: usize) -> Real {
        if i == 0 {
            self.lowest
        } else if i >= n {
            self.highest
        } else {
            #[expect(clippy::cast_precision_loss, reason = "slab counts are small")]
            let t = i as Real / n as Real;
            self.lowest + (self.highest - self.lowest) * t
        }
    }
}

/// The head of a `.slab` file: what the slab is of and how it was made (see the module
/// docs for the fields).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct SlabHeader {
    /// [`FORMAT`].
    pub format: String,
    /// [`VERSION`].
    pub version: u32,
    /// The version of mlsslice that wrote it.
    pub mlsslice: String,
    /// The FNV-1a 64-bit hash of `settings`, hex.
    pub settings_hash: String,
    /// Every setting that shapes the output, as text ([`Job::settings_record`]).
    pub settings: String,
    /// K, from 1.
    pub slab: usize,
    /// N.
    pub slabs: usize,
    /// The build axis (unit).
    pub axis: Vec3,
    /// The whole cloud, from the first pass.
    pub cloud: CloudExtent,
    /// The slab's bottom and top heights.
    pub bounds: [Real; 2],
    /// The h every slab uses (the reference band's, or the one given).
    pub h: Real,
    /// The reference band's point spacing.
    pub spacing: Real,
    /// The halo kept on each side of the slab, input units.
    pub halo: Real,
    /// Points kept for the slab (its own and its halo's).
    pub points_kept: usize,
    /// Exact copies merged by the slab's surface.
    pub duplicates_removed: usize,
    /// The process's peak resident memory when the slab was done, bytes (`None` where
    /// the system does not tell).
    pub peak_rss: Option<u64>,
    /// The command-line flags that made the slab (the binary's, for `mlsslice merge`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub command: Option<Vec<String>>,
}

/// One slab of a slab-wise run: its layers and what they were cut from, to be written as a
/// `.slab` file and joined by [`Job::merge_slabs`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SlabPart {
    /// What the slab is of and how it was made.
    pub header: SlabHeader,
    /// The slab's layers (indexed from 0 within the slab), parameters and statistics.
    pub result: SliceResult,
    /// The slab's layer plan.
    pub plan: LayerPlan,
    /// Where it was read from (for messages; not written).
    #[serde(skip)]
    source: Option<PathBuf>,
}

impl SlabPart {
    /// K, from 1.
    #[must_use]
    pub const fn slab(&self) -> usize {
        self.header.slab
    }

    /// N.
    #[must_use]
    pub const fn slabs(&self) -> usize {
        self.header.slabs
    }

    /// The part with the command-line flags that made it recorded (what `mlsslice merge`
    /// rebuilds the job from).
    #[must_use]
    pub fn with_command(mut self, command: Vec<String>) -> Self {
        self.header.command = Some(command);
        self
    }

    /// Writes the `.slab` file, atomically (a temporary file renamed over `path`).
    ///
    /// # Errors
    /// [`Error::Io`] naming the path.
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        self.write_registered(path, |_| ())
    }

    /// [`SlabPart::write`], calling `register` with the temporary file's path while it
    /// exists (as [`Sliced::write_as_registered`]).
    ///
    /// # Errors
    /// As [`SlabPart::write`].
    pub fn write_registered<G>(
        &self,
        path: impl AsRef<Path>,
        register: impl FnOnce(&Path) -> G,
    ) -> Result<(), Error> {
        let path = path.as_ref();
        let io = |e: mls_core::MlsError| match e {
            mls_core::MlsError::Io { path, error } => Error::Io {
                path,
                source: error,
            },
            other => Error::Io {
                path: path.to_path_buf(),
                source: std::io::Error::other(other.to_string()),
            },
        };
        let mut file = mls_core::AtomicFile::create_output(path).map_err(io)?;
        let guard = file.temp_file().map(register);
        file.write_with(|w| {
            serde_json::to_writer(&mut *w, self)
                .map_err(std::io::Error::from)
                .and_then(|()| w.write_all(b"\n"))
                .map_err(|error| mls_core::MlsError::Io {
                    path: path.to_path_buf(),
                    error,
                })
        })
        .map_err(io)?;
        file.commit().map_err(io)?;
        drop(guard);
        Ok(())
    }

    /// Reads a `.slab` file.
    ///
    /// # Errors
    /// [`Error::Io`] when it cannot be read; [`Error::Slab`] when it is no `.slab` file,
    /// or one of another format version.
    pub fn read(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let mut part = Self::from_slice(&bytes).map_err(|e| match e {
            Error::Slab { message, .. } => Error::Slab {
                path: path.to_path_buf(),
                message,
            },
            e => e,
        })?;
        part.source = Some(path.to_path_buf());
        Ok(part)
    }

    /// Reads a `.slab` file's bytes.
    ///
    /// # Errors
    /// As [`SlabPart::read`] (the path empty).
    pub fn from_slice(bytes: &[u8]) -> Result<Self, Error> {
        #[derive(Deserialize, Default)]
        struct Head {
            format: Option<String>,
            version: Option<u32>,
            mlsslice: Option<String>,
        }
        #[derive(Deserialize)]
        struct Probe {
            #[serde(default)]
            header: Head,
        }
        let bad = |message: String| Error::Slab {
            path: PathBuf::new(),
            message: message.into(),
        };
        let head = serde_json::from_slice::<Probe>(bytes)
            .map(|p| p.header)
            .map_err(|e| {
                bad(format!(
                    "not a .slab file (a partial result of `mlsslice slice --slab K/N`): {e}"
                ))
            })?;
        if head.format.as_deref() != Some(FORMAT) {
            return Err(bad(format!(
                "not a .slab file: its format is {:?}, expected {FORMAT:?}",
                head.format.unwrap_or_default()
            )));
        }
        if head.version != Some(VERSION) {
            return Err(bad(format!(
                "a .slab file of format version {} (written by mlsslice {}); this mlsslice \
                 ({}) reads version {VERSION}: slice the slabs again with one version",
                head.version
                    .map_or_else(|| "?".to_owned(), |v| v.to_string()),
                head.mlsslice.unwrap_or_default(),
                env!("CARGO_PKG_VERSION")
            )));
        }
        serde_json::from_slice(bytes).map_err(|e| bad(format!("a damaged .slab file: {e}")))
    }

    fn shown(&self) -> String {
        self.source.as_ref().map_or_else(
            || format!("slab {}/{}", self.header.slab, self.header.slabs),
            |p| p.display().to_string(),
        )
    }
}

/// How a result was cut into slabs and joined ([`Sliced::slabs`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SlabsSummary {
    /// N.
    pub slabs: usize,
    /// Points of the whole cloud.
    pub points: u64,
    /// Points kept by the largest slab, its halo's included.
    pub largest_slab: usize,
    /// The halo on each side, input units.
    pub halo: Real,
    /// The reference band's point spacing.
    pub spacing: Real,
    /// Exact copies merged, summed over the slabs (a copy in a halo counted by each
    /// slab keeping it).
    pub duplicates_removed: usize,
    /// The largest peak resident memory of the processes that made the slabs and
    /// joined them, bytes (`None` where the system does not tell).
    pub peak_rss: Option<u64>,
}

/// The summary's lines of a slab-wise run.
pub(crate) fn summary_lines(s: &mut String, slabs: &SlabsSummary) {
    #[expect(clippy::cast_precision_loss, reason = "a byte count, for the summary")]
    let peak = slabs.peak_rss.map_or_else(
        || "unknown".to_owned(),
        |b| format!("{:.1} MiB", b as f64 / f64::from(1 << 20)),
    );
    let _ = writeln!(
        s,
        "  slabs             {} (largest {} of {} points, its halo of {:.4e} included); peak memory {peak}",
        slabs.slabs, slabs.largest_slab, slabs.points, slabs.halo
    );
}

/// The process's peak resident memory so far, bytes: `VmHWM` of `/proc/self/status`
/// (`None` on systems without it).
#[must_use]
pub fn peak_rss() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line
        .trim_start_matches("VmHWM:")
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kb * 1024)
}

/// FNV-1a, 64 bits: a stable hash of the settings' text.
fn fnv1a(text: &str) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{hash:016x}")
}

/// What every slab of a run shares: the cloud's extent and the reference band's scale.
#[derive(Debug, Clone, Copy)]
struct Context {
    axis: Vec3,
    slabs: usize,
    cloud: CloudExtent,
    /// The scale every slab's surface uses.
    scale: Scale,
    h: Real,
    spacing: Real,
    halo: Real,
}

/// A count check for `--slabs` / `--slab`.
fn bad_count(field: Field, value: usize, expected: &'static str) -> Error {
    Error::InvalidCount {
        field,
        value: u64::try_from(value).unwrap_or(u64::MAX),
        expected: expected.into(),
    }
}

fn check_slabs(slabs: usize) -> Result<(), Error> {
    if slabs == 0 || slabs > MAX_SLABS {
        return Err(bad_count(
            Field::Slabs,
            slabs,
            "give a number of slabs from 1 to 10000",
        ));
    }
    Ok(())
}

fn set_error(message: String) -> Error {
    Error::Slab {
        path: PathBuf::new(),
        message: message.into(),
    }
}

impl Job {
    /// Every setting of the job that shapes its output, as text: the slicing and machine
    /// settings, the process (its G-code scripts included), the surface options and the
    /// outlier filter; not the input, the thread count, the budgets or the progress.
    /// Slabs made with other settings refuse to merge.
    #[must_use]
    pub fn settings_record(&self) -> String {
        let mut surface = self.surface;
        surface.limits = None;
        format!(
            "{:?}; {:?}; {:?}; {:?}",
            self.slice_settings(),
            self.process,
            surface,
            self.outliers
        )
    }

    /// Slices the part in `slabs` slabs, one after the other (each in the job's threads),
    /// and joins them (see the [module docs](crate::slab)): the peak memory follows the
    /// largest slab. The same bytes for any thread count, and as [`Job::run_slab`] for
    /// every slab then [`Job::merge_slabs`].
    ///
    /// ```
    /// use mls_slicer::Job;
    /// # fn main() -> Result<(), mls_slicer::Error> {
    /// let cloud = mls_core::synth::sphere(6000, 1.0, mls_core::synth::Sampling::QuasiUniform);
    /// let joined = Job::from_cloud(cloud.clone()).cusp(0.01).run_slabs(3)?;
    /// let parts = (1..=3)
    ///     .map(|k| Job::from_cloud(cloud.clone()).cusp(0.01).run_slab(k, 3))
    ///     .collect::<Result<Vec<_>, _>>()?;
    /// let merged = Job::from_cloud(cloud).cusp(0.01).merge_slabs(parts)?;
    /// assert_eq!(joined.layers(), merged.layers());
    /// assert_eq!(joined.slabs().map(|s| s.slabs), Some(3));
    /// # Ok(()) }
    /// ```
    ///
    /// # Errors
    /// As [`Job::run`]; [`Error::InvalidCount`] for [`Field::Slabs`] out of 1–10000;
    /// [`Error::Slab`] for a slab without surface (a gap across the whole part: fewer
    /// slabs) or a job on a surface already built.
    pub fn run_slabs(self, slabs: usize) -> Result<Sliced, Error> {
        self.check()?;
        check_slabs(slabs)?;
        self.in_pool(|job, progress, started| {
            let context = job.slab_context(slabs, progress)?;
            let mut parts = Vec::with_capacity(slabs);
            for k in 1..=slabs {
                parts.push(job.slab_with(&context, k, progress)?);
            }
            job.merge_with(parts, progress, started)
        })
    }

    /// Slices slab `slab` (from 1) of `slabs` alone: the partial result to write
    /// ([`SlabPart::write`]) and join with the others ([`Job::merge_slabs`]). Every job of
    /// the same input and settings cuts at the same heights, on any machine.
    ///
    /// # Errors
    /// As [`Job::run_slabs`]; [`Error::InvalidCount`] for [`Field::Slab`] out of 1–N.
    pub fn run_slab(self, slab: usize, slabs: usize) -> Result<SlabPart, Error> {
        self.check()?;
        check_slabs(slabs)?;
        if slab == 0 || slab > slabs {
            return Err(bad_count(
                Field::Slab,
                slab,
                "give the slab as K/N with K from 1 to N",
            ));
        }
        self.in_pool(|job, progress, _| {
            let context = job.slab_context(slabs, progress)?;
            job.slab_with(&context, slab, progress)
        })
    }

    /// Joins the slabs of a slab-wise run sliced with this job's settings (its input is
    /// not read) into the result [`Job::run_slabs`] gives: the same layers, toolpaths and
    /// bytes.
    ///
    /// # Errors
    /// [`Error::Slab`] when the parts were made with other settings (or by another
    /// version), of another input or number of slabs, or a slab is missing or given
    /// twice; then the process stage's errors.
    pub fn merge_slabs(self, parts: Vec<SlabPart>) -> Result<Sliced, Error> {
        self.check()?;
        self.in_pool(|job, progress, started| job.merge_with(parts, progress, started))
    }

    /// The first pass and the reference band.
    fn slab_context(&self, slabs: usize, progress: &JobProgress) -> Result<Context, Error> {
        progress.stage(Stage::Read);
        let axis = crate::settings::unit_axis(self.settings.axis)?;
        let first = self.read_band(&Band::none(axis))?.0;
        let cloud = CloudExtent::of(&first);
        let height = cloud.height();
        if !(height.is_finite() && height > 0.0) {
            return Err(Error::FlatAlongAxis {
                height: if height.is_finite() { height } else { 0.0 },
                axis,
            });
        }
        if progress.cancelled() {
            return Err(Error::Cancelled);
        }
        // The reference band: half a slab's height each side of the middle.
        let middle = 0.5 * (cloud.lowest + cloud.highest);
        #[expect(clippy::cast_precision_loss, reason = "slab counts are small")]
        let half = 0.5 * height / slabs as Real;
        let reference = Band::new(axis, middle - half, middle + half);
        let options = self.surface;
        let (scale, h, spacing, radius) = match options.scale {
            Scale::Fixed(h) => {
                let (mut cloud, _) = self.read_band(&reference)?.1;
                cloud.remove_duplicates();
                let index =
                    mls_core::SpatialIndex::new(&cloud.positions).map_err(Error::from_input)?;
                let spacing = mls_core::density_spacing(&index, &cloud.positions, 16, 4096);
                (options.scale, h, spacing, options.cutoff * h)
            }
            scale => {
                progress.stage(Stage::Surface {
                    estimating_normals: true,
                });
                let (cloud, _) = self.read_band(&reference)?.1;
                let surface = self.surface_of(cloud)?;
                let fixed = match scale {
                    Scale::Adaptive { .. } | Scale::FromData { .. } | Scale::Local { .. } => scale,
                    _ => Scale::Fixed(surface.h()),
                };
                (
                    fixed,
                    surface.h(),
                    surface.spacing(),
                    surface.cutoff_radius(),
                )
            }
        };
        Ok(Context {
            axis,
            slabs,
            cloud,
            scale,
            h,
            spacing,
            halo: HALO_SUPPORTS * radius,
        })
    }

    /// Reads the points of `band` (and drops outliers among them): what the first pass
    /// measured of every point, and the cloud kept.
    fn read_band(
        &self,
        band: &Band,
    ) -> Result<(BandRead, (PointCloud, Option<OutlierReport>)), Error> {
        let mut read = match &self.input {
            Input::File(path) => {
                mls_core::read_cloud_in_band(path, &self.limits, band).map_err(Error::from_input)?
            }
            #[cfg(feature = "synth")]
            Input::Synth(spec) => {
                let cloud =
                    mls_core::synth::from_spec_with(spec, &self.limits).map_err(|e| match e {
                        mls_core::MlsError::UnknownShape { .. } => Error::Input(e),
                        e => Error::from_input(e),
                    })?;
                mls_core::filter_whole(&cloud, band)
            }
            Input::Cloud(cloud) => mls_core::filter_whole(cloud, band),
            Input::Surface(_) => {
                return Err(set_error(
                    "a job on a surface already built cannot be cut into slabs: give it the \
                     points or the file"
                        .to_owned(),
                ));
            }
        };
        let cloud = std::mem::take(&mut read.cloud);
        let kept = match &self.outliers {
            Some(filter) if cloud.len() >= mls_core::MIN_POINTS => {
                let (kept, report) =
                    mls_core::remove_outliers(&cloud, filter).map_err(Error::from_input)?;
                (kept, Some(report))
            }
            _ => (cloud, None),
        };
        Ok((read, kept))
    }

    /// The surface of a slab's (or the reference band's) points, with the job's options
    /// and `scale`.
    fn surface_of(&self, cloud: PointCloud) -> Result<MlsSurface, Error> {
        let mut options = self.surface;
        if options.limits.is_none() {
            options.limits = Some(self.limits);
        }
        MlsSurface::new(cloud, &options).map_err(|e| match e {
            e @ (mls_core::MlsError::NonFiniteCoordinate { .. }
            | mls_core::MlsError::DegenerateCloud { .. }) => Error::Input(e),
            e => Error::from_surface(e),
        })
    }

    /// The settings every slab and the join resolve: the job's, with the contours' `r_max`
    /// from the whole cloud's diagonal where not given.
    fn slab_settings(&self, cloud: &CloudExtent) -> crate::settings::SliceSettings {
        let mut settings = self.slice_settings();
        if settings.r_max.is_none() {
            settings.r_max = Some(cloud.diagonal());
        }
        settings
    }

    /// Slab `k` of the context's.
    fn slab_with(
        &self,
        context: &Context,
        k: usize,
        progress: &JobProgress,
    ) -> Result<SlabPart, Error> {
        let n = context.slabs;
        let (bottom, top) = (context.cloud.cut(k - 1, n), context.cloud.cut(k, n));
        progress.stage(Stage::Read);
        let t = Instant::now();
        let band = Band::new(context.axis, bottom - context.halo, top + context.halo);
        let (cloud, _) = self.read_band(&band)?.1;
        let read_seconds = t.elapsed().as_secs_f64();
        let points_kept = cloud.len();
        let no_surface = || {
            set_error(format!(
                "slab {k}/{n} (heights {bottom} to {top}) holds {points_kept} points: too few \
                 for a surface (the part has a gap along the axis there); cut it into fewer \
                 slabs"
            ))
        };
        if points_kept < mls_core::MIN_POINTS {
            return Err(no_surface());
        }
        if progress.cancelled() {
            return Err(Error::Cancelled);
        }
        progress.stage(Stage::Surface {
            estimating_normals: cloud.normals.is_none() || self.surface.recompute_normals,
        });
        let t = Instant::now();
        let mut job = self.clone();
        job.surface.scale = context.scale;
        let surface = job.surface_of(cloud)?;
        let surface_seconds = t.elapsed().as_secs_f64();
        let settings = self.slab_settings(&context.cloud);
        let mut opts = settings.resolve_for(context.cloud.height(), context.spacing)?;
        opts.window = Some(HeightWindow {
            bottom: (k > 1).then_some(bottom),
            top: (k < n).then_some(top),
        });
        crate::budget::check_budgets(
            &settings,
            &opts,
            &crate::budget::PartSize::of(&surface, opts.axis),
            &self.limits,
        )?;
        let (mut result, plan) = match crate::pipeline::slice(&surface, &opts, progress) {
            Err(Error::NoSurfaceSamples) => return Err(no_surface()),
            other => other?,
        };
        if let Some(r) = surface.normals_reoriented() {
            result.stats.warnings.insert(
                0,
                SliceWarning {
                    kind: WarningKind::NormalsReoriented,
                    message: r.message(),
                },
            );
        }
        result.stats.points_in = points_kept;
        result.stats.seconds.read = Some(read_seconds);
        result.stats.seconds.surface = Some(surface_seconds);
        let record = self.settings_record();
        Ok(SlabPart {
            header: SlabHeader {
                format: FORMAT.to_owned(),
                version: VERSION,
                mlsslice: env!("CARGO_PKG_VERSION").to_owned(),
                settings_hash: fnv1a(&record),
                settings: record,
                slab: k,
                slabs: n,
                axis: context.axis,
                cloud: context.cloud,
                bounds: [bottom, top],
                h: context.h,
                spacing: context.spacing,
                halo: context.halo,
                points_kept,
                duplicates_removed: surface.duplicates_removed(),
                peak_rss: peak_rss(),
                command: None,
            },
            result,
            plan,
            source: None,
        })
    }

    /// Checks the parts against the job and each other, and puts them in slab order.
    fn check_parts(&self, mut parts: Vec<SlabPart>) -> Result<Vec<SlabPart>, Error> {
        let Some(first) = parts.first() else {
            return Err(set_error("no slab to merge".to_owned()));
        };
        let record = self.settings_record();
        let hash = fnv1a(&record);
        let n = first.header.slabs;
        for part in &parts {
            let h = &part.header;
            let f = &first.header;
            let refuse = |message: String| Error::Slab {
                path: part.source.clone().unwrap_or_default(),
                message: message.into(),
            };
            if h.mlsslice != env!("CARGO_PKG_VERSION") {
                return Err(refuse(format!(
                    "written by mlsslice {}, not this {}: slice every slab with one version",
                    h.mlsslice,
                    env!("CARGO_PKG_VERSION")
                )));
            }
            if h.settings_hash != hash || h.settings != record {
                let at = h
                    .settings
                    .bytes()
                    .zip(record.bytes())
                    .position(|(a, b)| a != b)
                    .unwrap_or_else(|| h.settings.len().min(record.len()));
                let from = h.settings.get(at.saturating_sub(40)..).unwrap_or_default();
                let shown: String = from.chars().take(100).collect();
                return Err(refuse(format!(
                    "sliced with other settings than the merge's (settings hash {}, expected \
                     {hash}); they differ at …{shown}…: slice every slab with the same flags",
                    h.settings_hash
                )));
            }
            if h.slabs != n {
                return Err(refuse(format!(
                    "slab {}/{} of a run in {} slabs, but {} is of {n}: merge the slabs of one \
                     run",
                    h.slab,
                    h.slabs,
                    h.slabs,
                    first.shown()
                )));
            }
            if h.cloud != f.cloud || h.axis != f.axis {
                return Err(refuse(format!(
                    "cut from another input than {} ({} points from {} to {} along the axis, \
                     not {} from {} to {})",
                    first.shown(),
                    h.cloud.points,
                    h.cloud.lowest,
                    h.cloud.highest,
                    f.cloud.points,
                    f.cloud.lowest,
                    f.cloud.highest
                )));
            }
        }
        parts.sort_by_key(SlabPart::slab);
        for pair in parts.windows(2) {
            if let [a, b] = pair
                && a.slab() == b.slab()
            {
                return Err(set_error(format!(
                    "slab {}/{n} is given twice ({} and {}): give each slab once",
                    a.slab(),
                    a.shown(),
                    b.shown()
                )));
            }
        }
        let missing: Vec<String> = (1..=n)
            .filter(|k| parts.binary_search_by_key(k, SlabPart::slab).is_err())
            .map(|k| format!("{k}/{n}"))
            .collect();
        if !missing.is_empty() {
            return Err(set_error(format!(
                "slab(s) {} missing: {} of {n} given; slice them with --slab K/{n} and merge \
                 all {n}",
                missing.join(", "),
                parts.len()
            )));
        }
        Ok(parts)
    }

    /// The join of checked parts, and the process stage over it.
    fn merge_with(
        &self,
        parts: Vec<SlabPart>,
        progress: &JobProgress,
        started: Instant,
    ) -> Result<Sliced, Error> {
        let parts = self.check_parts(parts)?;
        let Some(first) = parts.first() else {
            return Err(set_error("no slab to merge".to_owned()));
        };
        let head = first.header.clone();
        let params = first.result.params;
        let axis = first.result.axis;
        let settings = self.slab_settings(&head.cloud);
        let opts = settings.resolve_for(head.cloud.height(), head.spacing)?;
        let solid = settings.process != ProcessKind::Contours;

        let summary = SlabsSummary {
            slabs: head.slabs,
            points: head.cloud.points,
            largest_slab: parts
                .iter()
                .map(|p| p.header.points_kept)
                .max()
                .unwrap_or(0),
            halo: head.halo,
            spacing: head.spacing,
            duplicates_removed: parts.iter().map(|p| p.header.duplicates_removed).sum(),
            peak_rss: parts
                .iter()
                .filter_map(|p| p.header.peak_rss)
                .chain(peak_rss())
                .max(),
        };
        let extremes = match (
            parts.first().and_then(|p| p.result.stats.extremes),
            parts.last().and_then(|p| p.result.stats.extremes),
        ) {
            (Some([lowest, _]), Some([_, highest])) if solid => Some([lowest, highest]),
            _ => None,
        };
        let mut stats = SliceStats {
            points_in: usize::try_from(head.cloud.points).unwrap_or(usize::MAX),
            extremes,
            data_extremes: extremes.map(|_| [head.cloud.lowest, head.cloud.highest]),
            ..SliceStats::default()
        };
        let mut seconds = StageSeconds::default();
        let add = |a: Option<Real>, b: Option<Real>| match (a, b) {
            (Some(a), Some(b)) => Some(a + b),
            (a, b) => a.or(b),
        };
        let mut layers = Vec::new();
        let mut plan: Option<LayerPlan> = None;
        let mut shape: Vec<SliceWarning> = Vec::new();
        let mut normals: Vec<SliceWarning> = Vec::new();
        for part in parts {
            let s = &part.result.stats;
            stats.max_chord_error = stats.max_chord_error.max(s.max_chord_error);
            stats.splits += s.splits;
            stats.restacked += s.restacked;
            stats.samples += s.samples;
            stats.samples_dropped += s.samples_dropped;
            stats.uncontained_contours += s.uncontained_contours;
            stats.unsmoothed_layers += s.unsmoothed_layers;
            stats.layer_steps_over += s.layer_steps_over;
            let p = &s.seconds;
            seconds.read = add(seconds.read, p.read);
            seconds.surface = add(seconds.surface, p.surface);
            seconds.samples = add(seconds.samples, p.samples);
            seconds.plan = add(seconds.plan, p.plan);
            seconds.contours = add(seconds.contours, p.contours);
            seconds.measure = add(seconds.measure, p.measure);
            for w in &s.warnings {
                let list = match w.kind {
                    WarningKind::NotASurface | WarningKind::FlatPatch => &mut shape,
                    WarningKind::NormalsReoriented => &mut normals,
                    _ => continue,
                };
                if list.iter().all(|x| x.kind != w.kind) {
                    list.push(w.clone());
                }
            }
            plan = Some(match plan {
                None => part.plan,
                Some(mut joined) => {
                    let p = part.plan;
                    joined.layers.extend(p.layers);
                    joined.diagnostics.extend(p.diagnostics);
                    joined.max_cusp = joined.max_cusp.max(p.max_cusp);
                    joined.max_wrong_side = joined.max_wrong_side.max(p.max_wrong_side);
                    joined.cusp_violations += p.cusp_violations;
                    joined.containment_violations += p.containment_violations;
                    joined.greedy_layers += p.greedy_layers;
                    joined.splits += p.splits;
                    joined.samples_used += p.samples_used;
                    joined.samples_outside_range += p.samples_outside_range;
                    joined
                }
            });
            layers.extend(part.result.layers);
        }
        let Some(plan) = plan else {
            return Err(set_error("no slab to merge".to_owned()));
        };
        for (index, layer) in layers.iter_mut().enumerate() {
            layer.index = index;
        }
        stats.layers = layers.len();
        stats.contours = layers.iter().map(|l| l.contours.len()).sum();
        stats.open_contours = layers
            .iter()
            .flat_map(|l| &l.contours)
            .filter(|c| !c.closed)
            .count();
        stats.contour_points = layers
            .iter()
            .flat_map(|l| &l.contours)
            .map(|c| c.points.len())
            .sum();
        stats.max_cusp = plan.max_cusp;
        stats.seconds = seconds;
        crate::verify::summarise(&mut stats, &layers, &opts.plan);
        let mut warnings = normals;
        warnings.extend(crate::warnings::collect_with(shape, &stats, &params));
        stats.warnings = warnings;
        if solid && opts.shell.is_none() {
            let open = stats.open_layers;
            crate::warnings::one_sided(&mut stats, open);
        }
        let mut result = SliceResult::new(axis, params, layers, stats);
        let units_warning = match settings.process {
            ProcessKind::Contours => None,
            _ => crate::job::units_warning_for(
                (head.cloud.max - head.cloud.min).max_element(),
                settings.units,
            ),
        };
        if let Some(w) = &units_warning {
            progress.notice(w);
        }
        let t = Instant::now();
        let toolpaths = process_stage(&mut result, &opts, progress)?;
        let toolpath_seconds = toolpaths.as_ref().map(|_| t.elapsed().as_secs_f64());
        result.stats.seconds.total = Some(started.elapsed().as_secs_f64());
        Ok(Sliced::new(SlicedBuild {
            surface: None,
            slabs: Some(summary),
            result,
            plan,
            toolpaths,
            options: opts,
            machine: *self.process.machine(),
            scripts: self.scripts(),
            outliers: None,
            units_warning,
            toolpath_seconds,
            started,
        }))
    }
}

#[cfg(test)]
mod tests;
