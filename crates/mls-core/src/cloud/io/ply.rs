//! Stanford PLY: the header, ascii and binary (little and big endian) bodies, and the writer.
//!
//! Only the `vertex` element is read. Elements before it are skipped (lists parsed so that
//! binary offsets stay right); elements after it are never read. In ascii bodies each
//! element row is one line; blank lines are skipped.

use std::io::{BufRead, BufWriter, Write};

use crate::cloud::PointCloud;
use crate::error::{Location, MlsError, Result};
use crate::math::Vec3;

use super::band::Filter;
use super::lines::{ByteReader, LineReader, utf8};
use super::scalar::Scalar;
use super::{PlyEncoding, check_declared, check_one_more, initial_capacity, parse_number};
use crate::limits::Limits;

const FORMAT: &str = "PLY";

/// Names of the vertex properties we read, in slot order.
const SLOT_NAMES: [&str; 6] = ["x", "y", "z", "nx", "ny", "nz"];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Debug)]
struct Property {
    name: String,
    kind: Kind,
}

#[derive(Debug)]
struct Element {
    name: String,
    count: u64,
    props: Vec<Property>,
    /// Header line of the `element` keyword.
    line: usize,
}

impl Element {
    fn has_lists(&self) -> bool {
        self.props
            .iter()
            .any(|p| matches!(p.kind, Kind::List { .. }))
    }

    /// Bytes of one row without lists (`None` on overflow, impossible for real headers).
    fn fixed_stride(&self) -> Option<usize> {
        self.props.iter().try_fold(0usize, |acc, p| match p.kind {
            Kind::Scalar(s) => acc.checked_add(s.size()),
            Kind::List { .. } => None,
        })
    }

    /// The fewest bytes a row can take: binary with empty lists, or ascii with one
    /// character and one separator per value.
    fn min_row_bytes(&self, binary: bool) -> u64 {
        if !binary {
            return 2 * self.props.len() as u64;
        }
        self.props
            .iter()
            .map(|p| match p.kind {
                Kind::Scalar(s) | Kind::List { count: s, .. } => s.size() as u64,
            })
            .sum()
    }

    fn property_names(&self) -> String {
        let names: Vec<&str> = self.props.iter().map(|p| p.name.as_str()).collect();
        names.join(" ")
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Body {
    Ascii,
    Binary { big_endian: bool },
}

#[derive(Debug)]
struct Header {
    body: Body,
    elements: Vec<Element>,
    /// Line of `end_header`.
    end_line: usize,
}

/// A header value shown in a message: cut to 40 characters.
fn shown(text: &str) -> String {
    let mut out: String = text.chars().take(40).collect();
    if text.chars().nth(40).is_some() {
        out.push('…');
    }
    out
}

fn err(line: usize, message: impl Into<String>) -> MlsError {
    MlsError::parse(FORMAT, Location::Line(line), message)
}

fn parse_header<R: BufRead>(lines: &mut LineReader<R>) -> Result<Header> {
    let Some((_, first)) = lines.next_line()? else {
        return Err(err(
            1,
            "empty file: expected a PLY header starting with the line 'ply'",
        ));
    };
    if first.trim_ascii() != b"ply" {
        let found = String::from_utf8_lossy(first);
        return Err(err(
            1,
            format!(
                "expected 'ply' as the first line, found '{}'",
                shown(&found)
            ),
        ));
    }
    let mut body = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        let Some((line, bytes)) = lines.next_line()? else {
            return Err(err(
                lines.line(),
                "the file ends inside the header: expected 'end_header'",
            ));
        };
        let text = utf8(FORMAT, line, bytes)?;
        let mut tokens = text.split_ascii_whitespace();
        let Some(keyword) = tokens.next() else {
            continue;
        };
        match keyword {
            "comment" | "obj_info" => {}
            "format" => {
                let encoding = tokens.next().unwrap_or("");
                body = Some(match encoding {
                    "ascii" => Body::Ascii,
                    "binary_little_endian" => Body::Binary { big_endian: false },
                    "binary_big_endian" => Body::Binary { big_endian: true },
                    other => {
                        return Err(err(
                            line,
                            format!(
                                "expected 'format ascii|binary_little_endian|binary_big_endian \
                                 1.0', found format '{}'",
                                shown(other)
                            ),
                        ));
                    }
                });
            }
            "element" => {
                let (Some(name), Some(count)) = (tokens.next(), tokens.next()) else {
                    return Err(err(
                        line,
                        format!("expected 'element <name> <count>', found '{}'", shown(text)),
                    ));
                };
                let Ok(count) = count.parse::<u64>() else {
                    return Err(err(
                        line,
                        format!(
                            "expected a non-negative integer count for element '{}', found '{}'",
                            shown(name),
                            shown(count)
                        ),
                    ));
                };
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    props: Vec::new(),
                    line,
                });
            }
            "property" => {
                let property = parse_property(line, text, tokens)?;
                let Some(element) = elements.last_mut() else {
                    return Err(err(
                        line,
                        format!(
                            "property '{}' before any 'element' line",
                            shown(&property.name)
                        ),
                    ));
                };
                element.props.push(property);
            }
            "end_header" => {
                let Some(body) = body else {
                    return Err(err(
                        line,
                        "no 'format' line before 'end_header' (expected e.g. 'format ascii 1.0')",
                    ));
                };
                return Ok(Header {
                    body,
                    elements,
                    end_line: line,
                });
            }
            other => {
                return Err(err(
                    line,
                    format!(
                        "unknown header keyword '{}' (expected format, element, property, \
                         comment, obj_info or end_header)",
                        shown(other)
                    ),
                ));
            }
        }
    }
}

fn parse_type(line: usize, name: &str) -> Result<Scalar> {
    Scalar::from_ply_name(name).ok_or_else(|| {
        err(
            line,
            format!(
                "unknown property type '{}' (expected char, uchar, short, ushort, int, uint, \
                 float, double or int8 … float64)",
                shown(name)
            ),
        )
    })
}

fn parse_property<'a>(
    line: usize,
    text: &str,
    mut tokens: impl Iterator<Item = &'a str>,
) -> Result<Property> {
    let malformed = || {
        err(
            line,
            format!(
                "expected 'property <type> <name>' or 'property list <count type> <item type> \
                 <name>', found '{}'",
                shown(text)
            ),
        )
    };
    let first = tokens.next().ok_or_else(malformed)?;
    if first == "list" {
        let (Some(count), Some(item), Some(name)) = (tokens.next(), tokens.next(), tokens.next())
        else {
            return Err(malformed());
        };
        let count = parse_type(line, count)?;
        if !count.is_integer() {
            return Err(err(
                line,
                format!(
                    "the length type of list '{}' must be an integer type, found a float type",
                    shown(name)
                ),
            ));
        }
        let item = parse_type(line, item)?;
        Ok(Property {
            name: name.to_string(),
            kind: Kind::List { count, item },
        })
    } else {
        let scalar = parse_type(line, first)?;
        let name = tokens.next().ok_or_else(malformed)?;
        Ok(Property {
            name: name.to_string(),
            kind: Kind::Scalar(scalar),
        })
    }
}

/// Which slot (x y z nx ny nz) each vertex property fills, and whether normals are read.
fn vertex_slots(vertex: &Element) -> Result<(Vec<Option<usize>>, bool)> {
    let mut found: [Option<usize>; 6] = [None; 6];
    for (index, prop) in vertex.props.iter().enumerate() {
        let Some(slot) = SLOT_NAMES.iter().position(|n| *n == prop.name) else {
            continue;
        };
        if matches!(prop.kind, Kind::List { .. }) {
            return Err(err(
                vertex.line,
                format!(
                    "vertex property '{}' is a list; expected a number",
                    prop.name
                ),
            ));
        }
        if let Some(entry) = found.get_mut(slot) {
            if entry.is_some() {
                return Err(err(
                    vertex.line,
                    format!("vertex property '{}' is declared twice", prop.name),
                ));
            }
            *entry = Some(index);
        }
    }
    for (slot, name) in SLOT_NAMES.iter().enumerate().take(3) {
        if found.get(slot).copied().flatten().is_none() {
            return Err(err(
                vertex.line,
                format!(
                    "the vertex element has no '{name}' property (it has: {}); x, y and z are \
                     required",
                    vertex.property_names()
                ),
            ));
        }
    }
    let normal_count = found.iter().skip(3).filter(|f| f.is_some()).count();
    if normal_count != 0 && normal_count != 3 {
        return Err(err(
            vertex.line,
            format!(
                "the vertex element has only some of nx, ny, nz (it has: {}); give all three \
                 or none",
                vertex.property_names()
            ),
        ));
    }
    let mut slots = vec![None; vertex.props.len()];
    for (slot, index) in found.iter().enumerate() {
        if let Some(index) = index
            && let Some(entry) = slots.get_mut(*index)
        {
            *entry = Some(slot);
        }
    }
    Ok((slots, normal_count == 3))
}

/// Refuses header counts that the input's length cannot hold.
fn check_length(header: &Header, vertex_index: usize, header_bytes: u64, len: u64) -> Result<()> {
    let binary = matches!(header.body, Body::Binary { .. });
    let available = len.saturating_sub(header_bytes);
    let mut needed: u64 = 0;
    let mut overflow = false;
    for element in header.elements.iter().take(vertex_index + 1) {
        match element
            .count
            .checked_mul(element.min_row_bytes(binary))
            .and_then(|b| b.checked_add(needed))
        {
            Some(total) => needed = total,
            None => overflow = true,
        }
    }
    // In ASCII the very last value of the body needs no separator after it (a file may end
    // without a final newline), so the bound is one byte less.
    if !binary {
        needed = needed.saturating_sub(1);
    }
    let Some(vertex) = header.elements.get(vertex_index) else {
        return Ok(());
    };
    if overflow || needed > available {
        let before = if vertex_index > 0 {
            " (plus the elements before them)"
        } else {
            ""
        };
        let needed = if overflow {
            "more bytes than any file can hold".to_string()
        } else {
            format!("at least {needed} bytes")
        };
        return Err(err(
            vertex.line,
            format!(
                "header declares {} vertices{before}, which need {needed}, but the file has \
                 only {available} bytes after the header (is it truncated, or is the count \
                 wrong?)",
                vertex.count
            ),
        ));
    }
    Ok(())
}

/// The `vertex` element's declared count, from the header alone.
pub(super) fn declared<R: BufRead>(reader: R) -> Result<u64> {
    let mut lines = LineReader::new(reader, FORMAT);
    let header = parse_header(&mut lines)?;
    header
        .elements
        .iter()
        .find(|e| e.name == "vertex")
        .map(|e| e.count)
        .ok_or_else(|| {
            err(
                header.end_line,
                "the header has no 'vertex' element (expected 'element vertex <count>')",
            )
        })
}

pub(super) fn read<R: BufRead>(reader: R, len: Option<u64>, limits: &Limits) -> Result<PointCloud> {
    read_filtered(reader, len, limits, &mut Filter::all())
}

/// [`read`], keeping only the points `filter` keeps (streaming: the others are never
/// stored). Through a band, the header's count is not what is kept: the kept points are
/// checked against `limits` as they come, and preallocation is capped.
pub(super) fn read_filtered<R: BufRead>(
    reader: R,
    len: Option<u64>,
    limits: &Limits,
    filter: &mut Filter,
) -> Result<PointCloud> {
    let mut lines = LineReader::new(reader, FORMAT);
    let header = parse_header(&mut lines)?;
    let header_bytes = lines.offset();
    let Some(vertex_index) = header.elements.iter().position(|e| e.name == "vertex") else {
        return Err(err(
            header.end_line,
            "the header has no 'vertex' element (expected 'element vertex <count>')",
        ));
    };
    let Some(vertex) = header.elements.get(vertex_index) else {
        return Err(MlsError::Internal(
            "vertex element index out of range".into(),
        ));
    };
    let (slots, with_normals) = vertex_slots(vertex)?;
    if let Some(len) = len {
        check_length(&header, vertex_index, header_bytes, len)?;
    }
    // After the length check: a count the file cannot hold is better told as such.
    let banded = filter.is_band();
    if !banded {
        check_declared(limits, vertex.count, with_normals)?;
    }
    let capacity = initial_capacity(vertex.count, len.is_some() && !banded);
    let mut out = Points::new(capacity, with_normals, filter, banded.then_some(limits));
    let before = header.elements.get(..vertex_index).unwrap_or(&[]);
    match header.body {
        Body::Ascii => {
            for element in before {
                skip_ascii(&mut lines, element)?;
            }
            read_ascii_vertices(&mut lines, vertex, &slots, &mut out)?;
        }
        Body::Binary { big_endian } => {
            let mut bytes = ByteReader::new(lines.into_inner(), header_bytes);
            for element in before {
                skip_binary(&mut bytes, element, big_endian)?;
            }
            read_binary_vertices(&mut bytes, vertex, &slots, big_endian, &mut out)?;
        }
    }
    Ok(out.into_cloud())
}

/// Positions and normals as they are read, those `filter` keeps.
struct Points<'a> {
    positions: Vec<Vec3>,
    normals: Option<Vec<Vec3>>,
    filter: &'a mut Filter,
    /// The limits the kept points are checked against one by one (a band's read, whose
    /// header count is not what is kept).
    limits: Option<&'a Limits>,
}

impl<'a> Points<'a> {
    fn new(
        capacity: usize,
        with_normals: bool,
        filter: &'a mut Filter,
        limits: Option<&'a Limits>,
    ) -> Self {
        Self {
            positions: Vec::with_capacity(capacity),
            normals: with_normals.then(|| Vec::with_capacity(capacity)),
            filter,
            limits,
        }
    }

    fn push(&mut self, v: &[f64; 6]) -> Result<()> {
        let [x, y, z, nx, ny, nz] = *v;
        let p = Vec3::new(x, y, z);
        if !self.filter.keep(p) {
            return Ok(());
        }
        if let Some(limits) = self.limits {
            check_one_more(limits, self.positions.len(), self.normals.is_some())?;
        }
        self.positions.push(p);
        if let Some(normals) = &mut self.normals {
            normals.push(Vec3::new(nx, ny, nz));
        }
        Ok(())
    }

    fn into_cloud(self) -> PointCloud {
        PointCloud {
            positions: self.positions,
            normals: self.normals,
        }
    }
}

/// The next non-blank line, or an error saying which row of which element is missing.
fn next_row<'a, R: BufRead>(
    lines: &'a mut LineReader<R>,
    element: &Element,
    row: u64,
) -> Result<(usize, &'a [u8])> {
    let last = lines.line();
    lines.next_nonblank_line()?.ok_or_else(|| {
        err(
            last,
            format!(
                "the file ends after line {last}: expected {} {} rows, found {row}",
                element.count,
                quoted_name(element)
            ),
        )
    })
}

fn quoted_name(element: &Element) -> String {
    format!("'{}'", element.name)
}

fn skip_ascii<R: BufRead>(lines: &mut LineReader<R>, element: &Element) -> Result<()> {
    if element.props.is_empty() {
        return Ok(());
    }
    for row in 0..element.count {
        next_row(lines, element, row)?;
    }
    Ok(())
}

fn read_ascii_vertices<R: BufRead>(
    lines: &mut LineReader<R>,
    vertex: &Element,
    slots: &[Option<usize>],
    out: &mut Points<'_>,
) -> Result<()> {
    let has_lists = vertex.has_lists();
    let mut values = [0.0f64; 6];
    for row in 0..vertex.count {
        let (line, bytes) = next_row(lines, vertex, row)?;
        let text = utf8(FORMAT, line, bytes)?;
        let count_error = || {
            if has_lists {
                err(
                    line,
                    format!(
                        "vertex {row} does not match its properties ({}): a list is longer or \
                         shorter than its length says",
                        vertex.property_names()
                    ),
                )
            } else {
                err(
                    line,
                    format!(
                        "expected {} numbers for vertex {row} ({}), found {}",
                        vertex.props.len(),
                        vertex.property_names(),
                        text.split_ascii_whitespace().count()
                    ),
                )
            }
        };
        let mut tokens = text.split_ascii_whitespace();
        for (prop, slot) in vertex.props.iter().zip(slots) {
            let token = tokens.next().ok_or_else(count_error)?;
            match prop.kind {
                Kind::Scalar(_) => {
                    let Some(slot) = slot else { continue };
                    let Some(value) = parse_number(token) else {
                        return Err(err(
                            line,
                            format!(
                                "expected a number for property '{}' of vertex {row}, found '{}'",
                                prop.name,
                                shown(token)
                            ),
                        ));
                    };
                    if !value.is_finite() {
                        return Err(err(
                            line,
                            format!(
                                "non-finite value '{}' for property '{}' of vertex {row}; \
                                 remove invalid points",
                                shown(token),
                                prop.name
                            ),
                        ));
                    }
                    if let Some(entry) = values.get_mut(*slot) {
                        *entry = value;
                    }
                }
                Kind::List { .. } => {
                    let Ok(n) = token.parse::<u64>() else {
                        return Err(err(
                            line,
                            format!(
                                "expected a list length for property '{}' of vertex {row}, \
                                 found '{}'",
                                prop.name,
                                shown(token)
                            ),
                        ));
                    };
                    for _ in 0..n {
                        tokens.next().ok_or_else(count_error)?;
                    }
                }
            }
        }
        if tokens.next().is_some() {
            return Err(count_error());
        }
        out.push(&values)?;
    }
    Ok(())
}

/// A binary body ends too early.
fn truncated(at: u64, what: &str, row: u64, element: &Element, needed: u64, got: u64) -> MlsError {
    MlsError::parse(
        FORMAT,
        Location::Byte(at),
        format!(
            "the file ends inside {what} {row} of {}: its data needs {needed} more bytes, \
             found {got}",
            element.count
        ),
    )
}

/// What a row of an element is called in messages.
fn row_name(element: &Element) -> String {
    if element.name == "vertex" {
        "vertex".to_string()
    } else {
        format!("'{}' row", element.name)
    }
}

/// Reads one row property by property (the path for elements with lists), filling the
/// slots in `values`.
fn read_binary_row<R: BufRead>(
    bytes: &mut ByteReader<R>,
    element: &Element,
    row: u64,
    slots: &[Option<usize>],
    big_endian: bool,
    values: &mut [f64; 6],
) -> Result<()> {
    let mut scratch = [0u8; 8];
    for (index, prop) in element.props.iter().enumerate() {
        let (scalar, is_list) = match prop.kind {
            Kind::Scalar(s) => (s, false),
            Kind::List { count, .. } => (count, true),
        };
        let at = bytes.offset();
        let size = scalar.size();
        let buf = scratch.get_mut(..size).unwrap_or(&mut []);
        let got = bytes.fill(buf)?;
        if got < size {
            return Err(truncated(
                at + got as u64,
                &row_name(element),
                row,
                element,
                size as u64,
                got as u64,
            ));
        }
        if is_list {
            let Kind::List { item, .. } = prop.kind else {
                continue;
            };
            let n = match scalar.decode_count(buf, big_endian) {
                Some(Ok(n)) => n,
                Some(Err(value)) => {
                    return Err(MlsError::parse(
                        FORMAT,
                        Location::Byte(at),
                        format!(
                            "negative list length {value} for property '{}' of {} {row}",
                            prop.name,
                            row_name(element)
                        ),
                    ));
                }
                None => return Err(MlsError::Internal("list length buffer".into())),
            };
            let list_bytes = n.checked_mul(item.size() as u64).ok_or_else(|| {
                MlsError::parse(
                    FORMAT,
                    Location::Byte(at),
                    format!("list length {n} of property '{}' is too large", prop.name),
                )
            })?;
            let start = bytes.offset();
            let skipped = bytes.skip(list_bytes)?;
            if skipped < list_bytes {
                return Err(truncated(
                    start + skipped,
                    &row_name(element),
                    row,
                    element,
                    list_bytes,
                    skipped,
                ));
            }
        } else if let Some(Some(slot)) = slots.get(index) {
            let value = scalar
                .decode(buf, big_endian)
                .ok_or_else(|| MlsError::Internal("scalar buffer".into()))?;
            check_finite(value, at, prop, row)?;
            if let Some(entry) = values.get_mut(*slot) {
                *entry = value;
            }
        }
    }
    Ok(())
}

fn check_finite(value: f64, at: u64, prop: &Property, row: u64) -> Result<()> {
    if value.is_finite() {
        return Ok(());
    }
    Err(MlsError::parse(
        FORMAT,
        Location::Byte(at),
        format!(
            "non-finite value {value} for property '{}' of vertex {row}; remove invalid points",
            prop.name
        ),
    ))
}

fn skip_binary<R: BufRead>(
    bytes: &mut ByteReader<R>,
    element: &Element,
    big_endian: bool,
) -> Result<()> {
    if let Some(stride) = element.fixed_stride() {
        let start = bytes.offset();
        let total = element.count.checked_mul(stride as u64).ok_or_else(|| {
            err(
                element.line,
                format!(
                    "element '{}' declares {} rows: more bytes than any file can hold",
                    element.name, element.count
                ),
            )
        })?;
        let skipped = bytes.skip(total)?;
        if skipped < total {
            let row = if stride == 0 {
                0
            } else {
                skipped / stride as u64
            };
            return Err(truncated(
                start + skipped,
                &row_name(element),
                row,
                element,
                total - skipped,
                0,
            ));
        }
        return Ok(());
    }
    let mut unused = [0.0; 6];
    for row in 0..element.count {
        read_binary_row(bytes, element, row, &[], big_endian, &mut unused)?;
    }
    Ok(())
}

fn read_binary_vertices<R: BufRead>(
    bytes: &mut ByteReader<R>,
    vertex: &Element,
    slots: &[Option<usize>],
    big_endian: bool,
    out: &mut Points<'_>,
) -> Result<()> {
    let mut values = [0.0f64; 6];
    let Some(stride) = vertex.fixed_stride() else {
        for row in 0..vertex.count {
            read_binary_row(bytes, vertex, row, slots, big_endian, &mut values)?;
            out.push(&values)?;
        }
        return Ok(());
    };
    // Fast path: fixed-size records, decoded at precomputed offsets.
    let mut fields = Vec::new();
    let mut offset = 0usize;
    for (prop, slot) in vertex.props.iter().zip(slots) {
        if let (Kind::Scalar(scalar), Some(slot)) = (prop.kind, slot) {
            fields.push((offset, scalar, *slot, prop));
        }
        if let Kind::Scalar(scalar) = prop.kind {
            offset += scalar.size();
        }
    }
    let mut record = vec![0u8; stride];
    for row in 0..vertex.count {
        let start = bytes.offset();
        let got = bytes.fill(&mut record)?;
        if got < stride {
            return Err(truncated(
                start + got as u64,
                "vertex",
                row,
                vertex,
                stride as u64,
                got as u64,
            ));
        }
        for &(offset, scalar, slot, prop) in &fields {
            let value = record
                .get(offset..)
                .and_then(|b| scalar.decode(b, big_endian))
                .ok_or_else(|| MlsError::Internal("PLY record offset".into()))?;
            check_finite(value, start + offset as u64, prop, row)?;
            if let Some(entry) = values.get_mut(slot) {
                *entry = value;
            }
        }
        out.push(&values)?;
    }
    Ok(())
}

/// Writes `cloud` as PLY (`double` x y z, and nx ny nz when there are normals).
pub(super) fn write<W: Write>(
    w: W,
    cloud: &PointCloud,
    encoding: PlyEncoding,
) -> std::io::Result<()> {
    let normals = match &cloud.normals {
        Some(normals) if normals.len() != cloud.positions.len() => {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!(
                    "the cloud has {} normals for {} points",
                    normals.len(),
                    cloud.positions.len()
                ),
            ));
        }
        Some(normals) => Some(normals.as_slice()),
        None => None,
    };
    let mut w = BufWriter::new(w);
    let format = match encoding {
        PlyEncoding::Ascii => "ascii",
        PlyEncoding::BinaryLittleEndian => "binary_little_endian",
    };
    writeln!(w, "ply\nformat {format} 1.0\ncomment written by mlsslice")?;
    writeln!(w, "element vertex {}", cloud.positions.len())?;
    let names: &[&str] = if normals.is_some() {
        &SLOT_NAMES
    } else {
        &SLOT_NAMES[..3]
    };
    for name in names {
        writeln!(w, "property double {name}")?;
    }
    writeln!(w, "end_header")?;
    for (index, p) in cloud.positions.iter().enumerate() {
        let n = normals.and_then(|n| n.get(index));
        let values = [p.x, p.y, p.z];
        match encoding {
            PlyEncoding::Ascii => {
                write!(w, "{:?} {:?} {:?}", p.x, p.y, p.z)?;
                if let Some(n) = n {
                    write!(w, " {:?} {:?} {:?}", n.x, n.y, n.z)?;
                }
                writeln!(w)?;
            }
            PlyEncoding::BinaryLittleEndian => {
                for v in values
                    .iter()
                    .chain(n.map(|n| [n.x, n.y, n.z]).iter().flatten())
                {
                    w.write_all(&v.to_le_bytes())?;
                }
            }
        }
    }
    w.flush()
}
