//! The JSON layers document (format version 1, see DESIGN.md "Contracts").
//!
//! The document is [`SliceResult`] serialised as it is: vectors are `[x, y, z]` arrays,
//! points are 3D in input units on their slice plane. It is pretty-printed (two-space
//! indent) and ends with a newline. Numbers are written with the shortest representation
//! that reads back to the same `f64`.

use std::io::{self, Write};

use crate::model::SliceResult;

/// Writes `r` as the JSON layers document.
///
/// # Errors
/// [`io::ErrorKind::InvalidData`] when `r` holds a NaN or an infinity (JSON has no such
/// numbers, and `serde_json` would quietly write `null`) or a zero axis; otherwise the error
/// of `w`.
pub fn write_json<W: Write>(mut w: W, r: &SliceResult) -> io::Result<()> {
    super::validate(r)?;
    serde_json::to_writer_pretty(&mut w, r).map_err(io::Error::from)?;
    w.write_all(b"\n")?;
    w.flush()
}
