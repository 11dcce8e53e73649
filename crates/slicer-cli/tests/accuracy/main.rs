//! Accuracy tests: contours and layer stacks against exact geometry (see
//! `docs/accuracy.md` and `examples/accuracy.rs` for the full report).
#![allow(clippy::unwrap_used, clippy::print_stdout, clippy::print_stderr)]

#[allow(dead_code)] // shared with examples/accuracy.rs; each uses a part
mod measure;

mod bunny;
mod can;
mod chord;
mod scans;
mod stack;
