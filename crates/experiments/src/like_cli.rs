//! What `mlsslice slice` does with its default flags, through the libraries: for the
//! experiments that report the command line's results without running the binary.

use std::path::Path;
use std::time::Instant;

use mls_core::{OutlierFilter, Real, SurfaceOptions, Vec3};
use mls_slicer::{SliceResult, SliceSettings};

/// The flags of a run that differ from the defaults.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CliRun {
    /// `--outliers` (with its default threshold).
    pub outliers: bool,
    /// `--h H`.
    pub h: Option<Real>,
    /// `--close-gaps MAX`.
    pub close_gaps: Option<Real>,
    /// The surface flags (`--surface`, `--h`, `--h-factor`, …) as options; `None` = the
    /// defaults. `h` above, when given, overrides their scale.
    pub surface: Option<SurfaceOptions>,
    /// The slicing flags as settings (`--data-edge`, …); `None` = the defaults. The axis
    /// and `close_gaps` above override theirs.
    pub settings: Option<SliceSettings>,
}

/// `mlsslice slice INPUT --axis AXIS [flags of run]`: read (dropping outliers), build the
/// surface (automatic h unless given), slice with the defaults for the part, and the
/// result with every stage's time as the command records it (`write` is the time to
/// serialise the JSON in memory).
///
/// # Errors
/// Unreadable input, and every error the command would report.
pub fn slice_as_cli(input: &Path, axis: Vec3, run: &CliRun) -> anyhow::Result<SliceResult> {
    let started = Instant::now();
    let mut surface_opts = run.surface.unwrap_or_default();
    if let Some(h) = run.h {
        surface_opts = surface_opts.with_h(h);
    }
    let mut settings = run.settings.unwrap_or_default().with_axis(axis);
    if let Some(gap) = run.close_gaps {
        settings.close_gaps = gap;
    }
    // The command line's job: the same read, surface, defaults and slice.
    let mut job = mls_slicer::Job::from_file(input)?
        .surface_options(surface_opts)
        .settings(settings)
        .process(mls_slicer::Process::of(settings.process).with_machine(settings.machine));
    if run.outliers {
        let f = OutlierFilter::default();
        job = job.outliers(f.std_ratio, f.neighbors);
    }
    let mut result = job.run()?.into_result();
    let t = Instant::now();
    mls_slicer::write_json(std::io::sink(), &result)?;
    result.stats.seconds.write = Some(t.elapsed().as_secs_f64());
    result.stats.seconds.total = Some(started.elapsed().as_secs_f64());
    Ok(result)
}
