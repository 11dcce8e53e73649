//! The JSON layers document (format version 1, see DESIGN.md "Contracts").
//!
//! The document is [`SliceResult`] serialised as it is: vectors are `[x, y, z]` arrays,
//! points are 3D in input units on their slice plane. Numbers are written with the shortest
//! representation that reads back to the same `f64`.
//!
//! Layout: compact, except for line breaks before each top-level member, each layer and
//! each contour, so a file is small yet diffable and greppable line by line (one contour a
//! line). The file ends with a newline.

use std::io::{self, Write};

use serde::Serialize;
use serde_json::ser::Formatter;

use crate::model::SliceResult;

/// Writes `r` as the JSON layers document (format version 1): `r` serialised as it is,
/// vectors as `[x, y, z]` arrays, compact but with a line break before each top-level
/// member, each layer and each contour; a newline at the end.
///
/// # Errors
/// [`io::ErrorKind::InvalidData`] when `r` holds a NaN or an infinity (JSON has no such
/// numbers, and `serde_json` would quietly write `null`) or a zero axis; otherwise the error
/// of `w`.
pub fn write_json<W: Write>(mut w: W, r: &SliceResult) -> io::Result<()> {
    super::check_result(r)?;
    let mut ser = serde_json::Serializer::with_formatter(&mut w, LineFormatter::default());
    r.serialize(&mut ser).map_err(io::Error::from)?;
    w.write_all(b"\n")?;
    w.flush()
}

/// Where the formatter is: the open containers, outermost first.
#[derive(Debug, Clone, Copy)]
enum Open {
    Object,
    /// An array; `true` once an element that is an object has been put on its own line.
    Array(bool),
}

/// Compact JSON with a line break before each root member and before each object that is
/// an element of an array at depth ≤ [`LineFormatter::MAX_BROKEN_DEPTH`] (the layers and
/// their contours).
#[derive(Debug, Default)]
struct LineFormatter {
    open: Vec<Open>,
}

impl LineFormatter {
    /// Depth of the contours array: root object 1, layers 2, a layer 3, contours 4.
    const MAX_BROKEN_DEPTH: usize = 4;
}

impl Formatter for LineFormatter {
    fn begin_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        let depth = self.open.len();
        if let Some(Open::Array(broken)) = self.open.last_mut()
            && depth <= Self::MAX_BROKEN_DEPTH
        {
            *broken = true;
            w.write_all(b"\n")?;
        }
        self.open.push(Open::Object);
        w.write_all(b"{")
    }

    fn end_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.open.pop();
        if self.open.is_empty() {
            w.write_all(b"\n}")
        } else {
            w.write_all(b"}")
        }
    }

    fn begin_object_key<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        if !first {
            w.write_all(b",")?;
        }
        if self.open.len() == 1 {
            w.write_all(b"\n")?;
        }
        Ok(())
    }

    fn begin_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.open.push(Open::Array(false));
        w.write_all(b"[")
    }

    fn end_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        match self.open.pop() {
            Some(Open::Array(true)) => w.write_all(b"\n]"),
            _ => w.write_all(b"]"),
        }
    }
}
