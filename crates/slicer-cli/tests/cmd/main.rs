//! End-to-end tests of the `mlsslice` binary: real processes, real files.
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

mod bad_inputs;
/// Runaway work and machine values refused before the work, under a memory cap.
mod budgets;
/// `docs/cli.md` against the binary's `--help`.
mod cli_doc;
mod errors;
mod inspect;
mod interrupted;
/// Outputs never replaced, checked before the work.
mod outputs;
mod process;
/// Issue 27: `--slabs N`, `--slab K/N` and `merge`.
mod slabs;
mod slicing;
/// Issue 28: extremes kept, holes closed, shells.
mod solids;
mod util;
/// The warnings of `slice`: stderr lines and the JSON list.
mod warnings;
