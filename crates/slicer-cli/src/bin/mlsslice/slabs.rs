//! `slice --slab K/N` (one slab, a `.slab` file) and `merge` (the slabs joined), over the
//! library's [`mls_slicer::Job::run_slab`] and [`mls_slicer::Job::merge_slabs`].

use std::io::{IsTerminal as _, Write};
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::{Context as _, Result, bail};
use clap::Parser as _;
use mls_slicer::{Format, Job, ProcessKind, SlabPart};

use crate::args::{Cli, Command, MergeArgs, SliceArgs};
use crate::flags::job_error;
use crate::progress::Bar;

/// Parses `K/N` (K from 1 to N).
///
/// # Errors
/// Anything else, named with the flag.
pub fn parse_slab(text: &str) -> Result<(usize, usize)> {
    let bad =
        || anyhow::anyhow!("--slab {text:?}: expected K/N, the slab K (from 1) of N, such as 2/8");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let k: usize = k.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if n == 0 || n > mls_slicer::slab::MAX_SLABS {
        bail!(
            "--slab {text:?}: N must be from 1 to {}",
            mls_slicer::slab::MAX_SLABS
        );
    }
    if k == 0 || k > n {
        bail!("--slab {text:?}: K must be from 1 to N = {n}");
    }
    Ok((k, n))
}

/// The process of a slab's run: `--process`, else contours (a `.slab` implies none).
fn slab_process(args: &SliceArgs) -> ProcessKind {
    args.process
        .map_or(ProcessKind::Contours, ProcessKind::from)
}

/// `mlsslice slice INPUT --slab K/N -o PART`: slab K alone, written as a `.slab` file
/// with the flags that made it.
///
/// # Errors
/// Bad flags, unreadable input, the slab's own errors, an unwritable output.
pub fn slice_slab(args: &SliceArgs, slab: &str) -> Result<ExitCode> {
    let (k, n) = parse_slab(slab)?;
    if args.format.is_some() {
        bail!("--format does not apply to --slab: the slab is written as a .slab file");
    }
    let bar = Arc::new(Bar::new(
        !args.quiet && std::io::stderr().is_terminal(),
        !args.quiet,
    ));
    let job =
        crate::job::slice_job_of(args, slab_process(args), None)?.progress_shared(bar.clone());
    let command: Vec<String> = std::env::args_os()
        .skip(1)
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    let part = job
        .run_slab(k, n)
        .map_err(|e| job_error(e, &args.axis))?
        .with_command(command);
    if let Some(bar) = &bar.bar {
        bar.finish_and_clear();
    }
    part.write_registered(&args.output, crate::interrupt::register)
        .map_err(|e| job_error(e, &args.axis))?;
    #[allow(clippy::print_stderr)] // warnings are for the person at the terminal
    for w in &part.result.stats.warnings {
        eprintln!("warning: slab {k}/{n}: {w}");
    }
    if !args.quiet {
        let h = &part.header;
        #[allow(clippy::cast_precision_loss, clippy::print_stderr)] // for the person
        {
            eprintln!(
                "mlsslice: slab {k}/{n} (heights {:.6} to {:.6}): {} points kept of {} → {} layers, written to {}; peak memory {}",
                h.bounds[0],
                h.bounds[1],
                h.points_kept,
                h.cloud.points,
                part.result.layers.len(),
                args.output.display(),
                h.peak_rss.map_or_else(
                    || "unknown".to_owned(),
                    |b| format!("{:.1} MiB", b as f64 / f64::from(1 << 20))
                )
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// `mlsslice merge PARTS -o OUT`: the slabs joined, the job rebuilt from the flags the
/// first part records.
///
/// # Errors
/// Unreadable or mismatched parts, a missing or repeated slab, the process stage's
/// errors, an unwritable output.
pub fn merge(args: &MergeArgs, out: &mut dyn Write) -> Result<ExitCode> {
    let format = match args.format {
        Some(f) => Format::from(f),
        None => Format::from_extension(&args.output).with_context(|| {
            format!(
                "cannot tell the output format from {:?}; use --format json|cli|cli-binary|svg|gcode or an extension .json .cli .clib .svg .gcode",
                args.output
            )
        })?,
    };
    let inputs: Vec<&std::path::Path> = args.parts.iter().map(AsRef::as_ref).collect();
    mls_core::check_output(&args.output, &inputs).map_err(crate::flags::core_error)?;
    let parts = args
        .parts
        .iter()
        .map(SlabPart::read)
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| job_error(e, ""))?;
    let Some(first) = parts.first() else {
        bail!("no slab to merge");
    };
    let Some(command) = first.header.command.clone() else {
        bail!(
            "{}: the slab records no mlsslice flags (it was written through the library or \
             Python): merge it there (Job::merge_slabs, mlsslice.distributed)",
            args.parts
                .first()
                .map_or_else(String::new, |p| p.display().to_string())
        );
    };
    let cli = Cli::try_parse_from(std::iter::once("mlsslice".to_owned()).chain(command))
        .with_context(|| {
            format!(
                "{}: cannot read the flags it records",
                args.parts
                    .first()
                    .map_or_else(String::new, |p| p.display().to_string())
            )
        })?;
    let Command::Slice(slice) = cli.command else {
        bail!("the slab records no `slice` command");
    };
    let kind = slab_process(&slice);
    if !format.accepts(kind) {
        bail!(
            "{} (the slabs were sliced with --process {kind})",
            format.refusal(kind)
        );
    }
    let job = crate::job::slice_job_of(
        &slice,
        kind,
        Some(Job::from_cloud(mls_core::PointCloud::default())),
    )
    .context("rebuilding the slabs' settings")?
    .threads(args.threads);
    let sliced = job
        .merge_slabs(parts)
        .map_err(|e| job_error(e, &slice.axis))?;
    crate::commands::write_and_report(&sliced, &args.output, format, args.quiet, &slice.axis)?;
    let _ = out;
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slabs_are_k_of_n() {
        assert_eq!(parse_slab("2/8").unwrap(), (2, 8));
        assert_eq!(parse_slab(" 1 / 1 ").unwrap(), (1, 1));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0", "-1/3", "1/20000"] {
            let msg = parse_slab(bad).unwrap_err().to_string();
            assert!(msg.starts_with("--slab"), "{bad}: {msg}");
        }
    }
}
