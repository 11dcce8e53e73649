//! PCL's PCD (v0.5 and v0.7): header, `DATA ascii`, `binary` and `binary_compressed` (LZF,
//! field-major layout).
//!
//! Fields `x y z` are required, `normal_x normal_y normal_z` are optional (all three or
//! none), every other field is skipped according to its SIZE, TYPE and COUNT. `COUNT`
//! defaults to 1, `HEIGHT` to 1, `POINTS` to `WIDTH × HEIGHT`. A point whose x, y or z is
//! NaN is an invalid return (PCL writes them for organised clouds) and is dropped; any other
//! non-finite coordinate or normal is an error.

use std::io::BufRead;

use crate::cloud::PointCloud;
use crate::error::{Location, MlsError, Result};
use crate::math::{Vec3, short_vec};

use super::lines::{ByteReader, LineReader, utf8};
use super::scalar::Scalar;
use super::{check_declared, initial_capacity, lzf, parse_number};
use crate::limits::Limits;

const FORMAT: &str = "PCD";

/// Field names we read, in slot order.
const SLOT_NAMES: [&str; 6] = ["x", "y", "z", "normal_x", "normal_y", "normal_z"];

/// Most values per point accepted (sum of COUNT), and most bytes per point: far above any
/// real point type, low enough that a hostile header cannot make us allocate much.
const MAX_VALUES_PER_POINT: usize = 1 << 16;
const MAX_POINT_BYTES: usize = 1 << 20;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Data {
    Ascii,
    Binary,
    Compressed,
}

#[derive(Debug)]
struct Field {
    name: String,
    scalar: Scalar,
    count: usize,
}

#[derive(Debug)]
struct Header {
    fields: Vec<Field>,
    points: u64,
    data: Data,
    /// Line of the `DATA` keyword.
    data_line: usize,
}

/// Where a slot's value is.
#[derive(Debug, Clone, Copy)]
struct SlotPlace {
    /// Token index in an ascii row.
    token: usize,
    /// Byte offset in a binary record.
    byte: usize,
    /// Bytes of the whole field per point (size × count).
    width: usize,
    scalar: Scalar,
}

#[derive(Debug)]
struct Layout {
    slots: Vec<SlotPlace>,
    with_normals: bool,
    values_per_point: usize,
    stride: usize,
}

fn err(line: usize, message: impl Into<String>) -> MlsError {
    MlsError::parse(FORMAT, Location::Line(line), message)
}

fn shown(text: &str) -> String {
    text.chars().take(40).collect()
}

#[derive(Default)]
struct RawHeader {
    fields: Option<(usize, Vec<String>)>,
    sizes: Option<(usize, Vec<String>)>,
    types: Option<(usize, Vec<String>)>,
    counts: Option<(usize, Vec<String>)>,
    width: Option<u64>,
    height: Option<u64>,
    points: Option<(usize, u64)>,
}

fn parse_count(line: usize, keyword: &str, token: Option<&str>) -> Result<u64> {
    let token = token.unwrap_or("");
    token.parse::<u64>().map_err(|_| {
        err(
            line,
            format!(
                "expected a non-negative integer after {keyword}, found '{}'",
                shown(token)
            ),
        )
    })
}

fn parse_header<R: BufRead>(lines: &mut LineReader<R>) -> Result<Header> {
    let mut raw = RawHeader::default();
    let mut any_line = false;
    loop {
        let Some((line, bytes)) = lines.next_line()? else {
            if !any_line {
                return Err(err(
                    1,
                    "empty file: expected a PCD header (VERSION, FIELDS, SIZE, TYPE, COUNT, \
                     WIDTH, HEIGHT, POINTS, DATA)",
                ));
            }
            return Err(err(
                lines.line(),
                "the file ends inside the header: expected a 'DATA ascii|binary' line",
            ));
        };
        any_line = true;
        let bytes = bytes.trim_ascii();
        if bytes.is_empty() || bytes.starts_with(b"#") {
            continue;
        }
        let text = utf8(FORMAT, line, bytes)?;
        let mut tokens = text.split_ascii_whitespace();
        let keyword = tokens.next().unwrap_or("").to_ascii_uppercase();
        let rest = || tokens.clone().map(str::to_string).collect::<Vec<_>>();
        match keyword.as_str() {
            "VERSION" | "VIEWPOINT" => {}
            "FIELDS" | "COLUMNS" => raw.fields = Some((line, rest())),
            "SIZE" => raw.sizes = Some((line, rest())),
            "TYPE" => raw.types = Some((line, rest())),
            "COUNT" => raw.counts = Some((line, rest())),
            "WIDTH" => raw.width = Some(parse_count(line, "WIDTH", tokens.next())?),
            "HEIGHT" => raw.height = Some(parse_count(line, "HEIGHT", tokens.next())?),
            "POINTS" => raw.points = Some((line, parse_count(line, "POINTS", tokens.next())?)),
            "DATA" => {
                let data = match tokens.next().unwrap_or("") {
                    "ascii" => Data::Ascii,
                    "binary" => Data::Binary,
                    "binary_compressed" => Data::Compressed,
                    other => {
                        return Err(err(
                            line,
                            format!(
                                "expected 'DATA ascii', 'DATA binary' or 'DATA \
                                 binary_compressed', found DATA '{}'",
                                shown(other)
                            ),
                        ));
                    }
                };
                return finish_header(raw, data, line);
            }
            other => {
                return Err(err(
                    line,
                    format!(
                        "unknown header keyword '{}' (expected VERSION, FIELDS, SIZE, TYPE, \
                         COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS or DATA)",
                        shown(other)
                    ),
                ));
            }
        }
    }
}

fn finish_header(raw: RawHeader, data: Data, data_line: usize) -> Result<Header> {
    let Some((fields_line, names)) = raw.fields else {
        return Err(err(
            data_line,
            "no FIELDS line before DATA (expected e.g. 'FIELDS x y z')",
        ));
    };
    let n = names.len();
    let list = |entry: Option<(usize, Vec<String>)>, keyword: &str| -> Result<Vec<String>> {
        match entry {
            Some((_, values)) if values.len() == n => Ok(values),
            Some((line, values)) => Err(err(
                line,
                format!(
                    "{keyword} has {} entries but FIELDS (line {fields_line}) names {n} fields",
                    values.len()
                ),
            )),
            None => Err(err(
                data_line,
                format!("no {keyword} line before DATA (one entry per field is needed)"),
            )),
        }
    };
    let sizes = list(raw.sizes, "SIZE")?;
    let types = list(raw.types, "TYPE")?;
    let counts = match raw.counts {
        None => vec!["1".to_string(); n],
        some => list(some, "COUNT")?,
    };
    let mut fields = Vec::with_capacity(n);
    for (((name, size), kind), count) in names.into_iter().zip(sizes).zip(types).zip(counts) {
        let scalar = size
            .parse::<usize>()
            .ok()
            .and_then(|s| Scalar::from_pcd(&kind.to_ascii_uppercase(), s))
            .ok_or_else(|| {
                err(
                    data_line,
                    format!(
                        "field '{}' has TYPE {} with SIZE {}; expected F with 4 or 8, or I/U \
                         with 1, 2, 4 or 8",
                        shown(&name),
                        shown(&kind),
                        shown(&size)
                    ),
                )
            })?;
        let count = count
            .parse::<usize>()
            .ok()
            .filter(|c| *c > 0)
            .ok_or_else(|| {
                err(
                    data_line,
                    format!(
                        "field '{}' has COUNT '{}'; expected a positive integer",
                        shown(&name),
                        shown(&count)
                    ),
                )
            })?;
        fields.push(Field {
            name,
            scalar,
            count,
        });
    }
    let grid = match (raw.width, raw.height) {
        (Some(w), h) => {
            let h = h.unwrap_or(1);
            let Some(grid) = w.checked_mul(h) else {
                return Err(err(
                    data_line,
                    format!(
                        "WIDTH {w} × HEIGHT {h} overflows a 64-bit point count; one of them is \
                         wrong"
                    ),
                ));
            };
            Some(grid)
        }
        (None, _) => None,
    };
    let points = match (raw.points, grid) {
        (Some((line, p)), Some(g)) if p != g => {
            return Err(err(
                line,
                format!("POINTS {p} does not match WIDTH × HEIGHT = {g}"),
            ));
        }
        (Some((_, p)), _) => p,
        (None, Some(g)) => g,
        (None, None) => {
            return Err(err(
                data_line,
                "no POINTS or WIDTH line before DATA: the point count is unknown",
            ));
        }
    };
    Ok(Header {
        fields,
        points,
        data,
        data_line,
    })
}

fn layout(header: &Header) -> Result<Layout> {
    let line = header.data_line;
    let mut places: [Option<SlotPlace>; 6] = [None; 6];
    let mut token = 0usize;
    let mut byte = 0usize;
    for field in &header.fields {
        if let Some(slot) = SLOT_NAMES.iter().position(|n| *n == field.name)
            && let Some(place) = places.get_mut(slot)
        {
            *place = Some(SlotPlace {
                token,
                byte,
                width: field.scalar.size().saturating_mul(field.count),
                scalar: field.scalar,
            });
        }
        token = token.saturating_add(field.count);
        byte = field
            .count
            .checked_mul(field.scalar.size())
            .and_then(|b| b.checked_add(byte))
            .unwrap_or(usize::MAX);
    }
    if token > MAX_VALUES_PER_POINT || byte > MAX_POINT_BYTES {
        return Err(err(
            line,
            format!(
                "the fields make points of {token} values / {byte} bytes; at most \
                 {MAX_VALUES_PER_POINT} values and {MAX_POINT_BYTES} bytes are supported"
            ),
        ));
    }
    let names = || {
        header
            .fields
            .iter()
            .map(|f| f.name.as_str())
            .collect::<Vec<_>>()
            .join(" ")
    };
    let mut slots = Vec::with_capacity(6);
    for (place, name) in places.iter().zip(SLOT_NAMES).take(3) {
        let Some(place) = place else {
            return Err(err(
                line,
                format!(
                    "no '{name}' field (FIELDS {}); x, y and z are required",
                    names()
                ),
            ));
        };
        slots.push(*place);
    }
    let normal_count = places.iter().skip(3).filter(|p| p.is_some()).count();
    match normal_count {
        0 => {}
        3 => slots.extend(places.iter().skip(3).flatten()),
        _ => {
            return Err(err(
                line,
                format!(
                    "only some of normal_x, normal_y, normal_z are fields (FIELDS {}); give \
                     all three or none",
                    names()
                ),
            ));
        }
    }
    Ok(Layout {
        slots,
        with_normals: normal_count == 3,
        values_per_point: token,
        stride: byte,
    })
}

/// Refuses a POINTS count the input's length cannot hold.
fn check_length(header: &Header, layout: &Layout, available: u64) -> Result<()> {
    let (per_point, capacity, compressed) = match header.data {
        // At least one character and a separator per value.
        Data::Ascii => (2 * layout.values_per_point as u64, available, ""),
        Data::Binary => (layout.stride as u64, available, ""),
        // LZF expands at most MAX_RATIO times (the 8 size bytes hold no points). Without
        // this bound the count would also size the initial allocation unchecked.
        Data::Compressed => (
            layout.stride as u64,
            available.saturating_sub(8).saturating_mul(lzf::MAX_RATIO),
            " uncompressed",
        ),
    };
    // In ASCII the last value needs no separator (the file may end without a newline).
    let slack = u64::from(matches!(header.data, Data::Ascii));
    match header
        .points
        .checked_mul(per_point)
        .map(|n| n.saturating_sub(slack))
    {
        Some(needed) if needed <= capacity => Ok(()),
        needed => Err(err(
            header.data_line,
            format!(
                "header declares {} points, which need {}{compressed}, but the file has only \
                 {available} bytes after the header (is it truncated, or is POINTS wrong?)",
                header.points,
                needed.map_or_else(
                    || "more bytes than any file can hold".to_string(),
                    |n| format!("at least {n} bytes")
                )
            ),
        )),
    }
}

/// Collects points, dropping NaN-xyz returns and refusing other non-finite values.
struct Points {
    positions: Vec<Vec3>,
    normals: Option<Vec<Vec3>>,
}

impl Points {
    /// Adds a point from its slot values; `Err(message)` for a non-finite value.
    fn push(&mut self, v: &[f64; 6], index: u64) -> std::result::Result<(), String> {
        let [x, y, z, nx, ny, nz] = *v;
        let p = Vec3::new(x, y, z);
        if p.is_nan() {
            return Ok(());
        }
        if !p.is_finite() {
            return Err(format!(
                "point {index} has a non-finite position {}; remove invalid points",
                short_vec(p)
            ));
        }
        if let Some(normals) = &mut self.normals {
            let n = Vec3::new(nx, ny, nz);
            if !n.is_finite() {
                return Err(format!(
                    "point {index} at {} has a non-finite normal {}; remove the point or \
                     drop the normal fields (normals can be recomputed)",
                    short_vec(p),
                    short_vec(n)
                ));
            }
            normals.push(n);
        }
        self.positions.push(p);
        Ok(())
    }
}

/// The declared point count (`POINTS`, else `WIDTH × HEIGHT`), from the header alone.
pub(super) fn declared<R: BufRead>(reader: R) -> Result<u64> {
    let mut lines = LineReader::new(reader, FORMAT);
    Ok(parse_header(&mut lines)?.points)
}

pub(super) fn read<R: BufRead>(reader: R, len: Option<u64>, limits: &Limits) -> Result<PointCloud> {
    let mut lines = LineReader::new(reader, FORMAT);
    let header = parse_header(&mut lines)?;
    let layout = layout(&header)?;
    let header_bytes = lines.offset();
    let available = len.map(|l| l.saturating_sub(header_bytes));
    if let Some(available) = available {
        check_length(&header, &layout, available)?;
    }
    // After the length check: a count the file cannot hold is better told as such.
    check_declared(limits, header.points, layout.with_normals)?;
    if header.data == Data::Compressed {
        // The whole body is decompressed at once: its size, checked before anything is
        // read or allocated.
        let Some(bytes) = header.points.checked_mul(layout.stride as u64) else {
            return Err(err(
                header.data_line,
                format!(
                    "POINTS {} × the point size of {} bytes overflows a 64-bit size",
                    header.points, layout.stride
                ),
            ));
        };
        limits.check_memory(
            "",
            "the decompressed data (POINTS × point size) needs",
            bytes,
        )?;
    }
    let capacity = initial_capacity(header.points, len.is_some());
    let mut out = Points {
        positions: Vec::with_capacity(capacity),
        normals: layout.with_normals.then(|| Vec::with_capacity(capacity)),
    };
    match header.data {
        Data::Ascii => read_ascii(&mut lines, &header, &layout, &mut out)?,
        Data::Binary => {
            let mut bytes = ByteReader::new(lines.into_inner(), header_bytes);
            read_binary(&mut bytes, &header, &layout, &mut out)?;
        }
        Data::Compressed => {
            let mut bytes = ByteReader::new(lines.into_inner(), header_bytes);
            read_compressed(&mut bytes, &header, &layout, available, limits, &mut out)?;
        }
    }
    Ok(PointCloud {
        positions: out.positions,
        normals: out.normals,
    })
}

fn read_ascii<R: BufRead>(
    lines: &mut LineReader<R>,
    header: &Header,
    layout: &Layout,
    out: &mut Points,
) -> Result<()> {
    // For each token index, the slot it fills (tokens not listed are skipped).
    let mut token_slot = vec![None; layout.values_per_point];
    for (slot, place) in layout.slots.iter().enumerate() {
        if let Some(entry) = token_slot.get_mut(place.token) {
            *entry = Some(slot);
        }
    }
    let mut values = [0.0f64; 6];
    for index in 0..header.points {
        let last = lines.line();
        let Some((line, bytes)) = lines.next_nonblank_line()? else {
            return Err(err(
                last,
                format!(
                    "the data ends after line {last}: POINTS declares {} points, found {index}",
                    header.points
                ),
            ));
        };
        let text = utf8(FORMAT, line, bytes)?;
        let mut found = 0usize;
        for (token, slot) in text
            .split_ascii_whitespace()
            .zip(token_slot.iter().chain(std::iter::repeat(&None)))
        {
            found += 1;
            let Some(slot) = slot else { continue };
            let Some(value) = parse_number(token) else {
                return Err(err(
                    line,
                    format!(
                        "expected a number for field '{}' of point {index}, found '{}'",
                        SLOT_NAMES.get(*slot).unwrap_or(&"?"),
                        shown(token)
                    ),
                ));
            };
            if let Some(entry) = values.get_mut(*slot) {
                *entry = value;
            }
        }
        if found != layout.values_per_point {
            let names: Vec<&str> = header.fields.iter().map(|f| f.name.as_str()).collect();
            return Err(err(
                line,
                format!(
                    "expected {} values for point {index} ({}), found {found}",
                    layout.values_per_point,
                    names.join(" ")
                ),
            ));
        }
        out.push(&values, index).map_err(|m| err(line, m))?;
    }
    Ok(())
}

fn read_binary<R: BufRead>(
    bytes: &mut ByteReader<R>,
    header: &Header,
    layout: &Layout,
    out: &mut Points,
) -> Result<()> {
    let mut record = vec![0u8; layout.stride];
    let mut values = [0.0f64; 6];
    for index in 0..header.points {
        let start = bytes.offset();
        let got = bytes.fill(&mut record)?;
        if got < layout.stride {
            return Err(MlsError::parse(
                FORMAT,
                Location::Byte(start + got as u64),
                format!(
                    "the file ends inside point {index} of {}: its record needs {} bytes, \
                     found {got}",
                    header.points, layout.stride
                ),
            ));
        }
        for (slot, place) in layout.slots.iter().enumerate() {
            let value = record
                .get(place.byte..)
                .and_then(|b| place.scalar.decode(b, false))
                .ok_or_else(|| MlsError::Internal("PCD record offset".into()))?;
            if let Some(entry) = values.get_mut(slot) {
                *entry = value;
            }
        }
        out.push(&values, index)
            .map_err(|m| MlsError::parse(FORMAT, Location::Byte(start), m))?;
    }
    Ok(())
}

fn read_compressed<R: BufRead>(
    bytes: &mut ByteReader<R>,
    header: &Header,
    layout: &Layout,
    available: Option<u64>,
    limits: &Limits,
    out: &mut Points,
) -> Result<()> {
    let start = bytes.offset();
    let mut sizes = [0u8; 8];
    let got = bytes.fill(&mut sizes)?;
    let [c0, c1, c2, c3, u0, u1, u2, u3] = sizes;
    if got < sizes.len() {
        return Err(MlsError::parse(
            FORMAT,
            Location::Byte(start + got as u64),
            "the file ends before the compressed and uncompressed sizes (2 × 4 bytes)",
        ));
    }
    let compressed = u64::from(u32::from_le_bytes([c0, c1, c2, c3]));
    let uncompressed = u64::from(u32::from_le_bytes([u0, u1, u2, u3]));
    let expected = header.points.checked_mul(layout.stride as u64);
    if expected != Some(uncompressed) {
        return Err(MlsError::parse(
            FORMAT,
            Location::Byte(start + 4),
            format!(
                "uncompressed size {uncompressed} does not match POINTS × point size = {} × {}",
                header.points, layout.stride
            ),
        ));
    }
    if let Some(available) = available
        && compressed > available.saturating_sub(8)
    {
        return Err(MlsError::parse(
            FORMAT,
            Location::Byte(start),
            format!(
                "compressed size {compressed} is more than the {} bytes left in the file",
                available.saturating_sub(8)
            ),
        ));
    }
    if uncompressed > compressed.saturating_mul(lzf::MAX_RATIO) {
        return Err(MlsError::parse(
            FORMAT,
            Location::Byte(start),
            format!(
                "uncompressed size {uncompressed} is impossible for {compressed} bytes of LZF data"
            ),
        ));
    }
    limits.check_memory("", "the compressed data's size field declares", compressed)?;
    let data_start = bytes.offset();
    let packed = bytes.read_up_to(compressed)?;
    if (packed.len() as u64) < compressed {
        return Err(MlsError::parse(
            FORMAT,
            Location::Byte(bytes.offset()),
            format!(
                "the file ends inside the compressed data: {compressed} bytes declared, {} found",
                packed.len()
            ),
        ));
    }
    let size = usize::try_from(uncompressed).map_err(|_| MlsError::Unsupported {
        message: "compressed PCD too large".into(),
    })?;
    let data = lzf::decompress(&packed, size).map_err(|m| {
        MlsError::parse(
            FORMAT,
            Location::Byte(data_start),
            format!("bad LZF data: {m}"),
        )
    })?;
    drop(packed);
    // Field-major: field f of point i is at points·offset(f) + i·size(f).
    let points = usize::try_from(header.points).unwrap_or(usize::MAX);
    let mut values = [0.0f64; 6];
    for index in 0..points {
        for (slot, place) in layout.slots.iter().enumerate() {
            let at = points
                .checked_mul(place.byte)
                .and_then(|a| index.checked_mul(place.width)?.checked_add(a));
            let value = at
                .and_then(|at| data.get(at..))
                .and_then(|b| place.scalar.decode(b, false))
                .ok_or_else(|| MlsError::Internal("PCD compressed offset".into()))?;
            if let Some(entry) = values.get_mut(slot) {
                *entry = value;
            }
        }
        out.push(&values, index as u64)
            .map_err(|m| MlsError::parse(FORMAT, Location::Byte(data_start), m))?;
    }
    Ok(())
}
