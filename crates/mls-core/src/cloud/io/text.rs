//! Text columns: XYZ, TXT, CSV, PTS. The column rules are documented on
//! [`super::read_cloud_from`]:
//! - one point per line; fields separated by `,` or `;` when the line has one (fields are
//!   trimmed; one trailing separator is allowed), else by whitespace;
//! - blank lines and `#` / `//` comments are skipped (before UTF-8 decoding, so comments may
//!   be in any encoding);
//! - the first content line is a header when any of its fields is not a number; a header
//!   (or, without one, a comment line before the data) that names `x y z` picks the columns
//!   by name, also `nx ny nz` / `normal_x …` for normals;
//! - otherwise columns 1–3 are the position, and with ≥ 6 columns, columns 4–6 are a normal
//!   when the first data row's (c4, c5, c6) has a length within 10% of 1;
//! - every data row has the first data row's column count; only used columns must be numbers;
//! - a first data row that is a single integer (a `.pts` point count) is skipped.

use std::io::BufRead;

use crate::cloud::PointCloud;
use crate::error::{Location, MlsError, Result};
use crate::math::Vec3;

use super::band::Filter;
use super::lines::{LineReader, utf8};
use super::{check_one_more, parse_number};
use crate::limits::Limits;

const FORMAT: &str = "XYZ";

/// The fields of one line.
enum Fields<'a> {
    Separated(std::str::Split<'a, [char; 2]>),
    Whitespace(std::str::SplitAsciiWhitespace<'a>),
}

impl<'a> Iterator for Fields<'a> {
    type Item = &'a str;

    fn next(&mut self) -> Option<&'a str> {
        match self {
            Fields::Separated(split) => split.next().map(str::trim),
            Fields::Whitespace(split) => split.next(),
        }
    }
}

fn fields(text: &str) -> Fields<'_> {
    if text.contains([',', ';']) {
        Fields::Separated(text.split([',', ';']))
    } else {
        Fields::Whitespace(text.split_ascii_whitespace())
    }
}

/// Splits a line into fields, refusing empty fields other than a trailing one.
fn split_line<'a>(line: usize, text: &'a str, out: &mut Vec<&'a str>) -> Result<()> {
    out.clear();
    let mut pending_empty = false;
    for field in fields(text) {
        if pending_empty {
            return Err(MlsError::parse(
                FORMAT,
                Location::Line(line),
                format!("column {} is empty; expected a number", out.len() + 1),
            ));
        }
        if field.is_empty() {
            pending_empty = true;
            continue;
        }
        out.push(field);
    }
    Ok(())
}

/// Which columns hold what.
#[derive(Debug, Clone, Copy)]
struct Layout {
    /// Column count of every data row.
    columns: usize,
    position: [usize; 3],
    normal: Option<[usize; 3]>,
    /// Line of the first data row (for messages).
    first_line: usize,
}

/// A column name, normalised: no quotes, no comment prefix, lower case.
fn normalise(name: &str) -> String {
    name.trim()
        .trim_start_matches("//")
        .trim_start_matches('#')
        .trim()
        .trim_matches(['"', '\''])
        .trim()
        .to_ascii_lowercase()
}

const X_NAMES: [&str; 3] = ["x", "px", "pos_x"];
const Y_NAMES: [&str; 3] = ["y", "py", "pos_y"];
const Z_NAMES: [&str; 3] = ["z", "pz", "pos_z"];
const NX_NAMES: [&str; 3] = ["nx", "normal_x", "n_x"];
const NY_NAMES: [&str; 3] = ["ny", "normal_y", "n_y"];
const NZ_NAMES: [&str; 3] = ["nz", "normal_z", "n_z"];

/// Column indices picked by name: (position, normal), when the names include x, y and z.
fn named_columns(names: &[String]) -> Option<([usize; 3], Option<[usize; 3]>)> {
    let find = |candidates: &[&str]| names.iter().position(|n| candidates.contains(&n.as_str()));
    let position = [find(&X_NAMES)?, find(&Y_NAMES)?, find(&Z_NAMES)?];
    let normal = match (find(&NX_NAMES), find(&NY_NAMES), find(&NZ_NAMES)) {
        (Some(a), Some(b), Some(c)) => Some([a, b, c]),
        _ => None,
    };
    Some((position, normal))
}

fn column_names(fields: &[&str]) -> Vec<String> {
    fields.iter().map(|f| normalise(f)).collect()
}

pub(super) fn read<R: BufRead>(reader: R, limits: &Limits) -> Result<PointCloud> {
    read_filtered(reader, limits, &mut Filter::all())
}

/// [`read`], keeping only the points `filter` keeps (streaming: the others are never
/// stored; a row is still checked whole, its normal included, kept or not).
pub(super) fn read_filtered<R: BufRead>(
    reader: R,
    limits: &Limits,
    filter: &mut Filter,
) -> Result<PointCloud> {
    let mut lines = LineReader::new(reader, FORMAT);
    let mut positions = Vec::new();
    let mut normals: Vec<Vec3> = Vec::new();
    let mut layout: Option<Layout> = None;
    // Column names from a header row (first) or a comment line before the data.
    let mut header: Option<Vec<String>> = None;
    let mut comment_header: Option<Vec<String>> = None;
    let mut seen_content = false;
    let mut skipped_count_line = false;
    let mut any_line = false;
    // One allocation for the fields of every line (see `recycle`).
    let mut storage: Vec<&'static str> = Vec::with_capacity(16);
    while let Some((line, bytes)) = lines.next_line()? {
        any_line = true;
        let bytes = bytes.trim_ascii();
        if bytes.is_empty() {
            continue;
        }
        if bytes.starts_with(b"#") || bytes.starts_with(b"//") {
            let body = bytes
                .strip_prefix(b"//")
                .or_else(|| bytes.strip_prefix(b"#"))
                .unwrap_or(bytes);
            if layout.is_none()
                && let Ok(text) = std::str::from_utf8(body)
            {
                let mut parts = Vec::new();
                split_line(line, text, &mut parts).ok();
                let names = column_names(&parts);
                if named_columns(&names).is_some() {
                    comment_header = Some(names);
                }
            }
            continue;
        }
        let text = utf8(FORMAT, line, bytes)?;
        let mut row = recycle(std::mem::take(&mut storage));
        split_line(line, text, &mut row)?;
        if !seen_content {
            seen_content = true;
            if row.iter().any(|f| parse_number(f).is_none()) {
                header = Some(column_names(&row));
                continue;
            }
        }
        let layout = match layout {
            Some(layout) => layout,
            None => {
                if row.len() == 1
                    && !skipped_count_line
                    && row.first().is_some_and(|f| f.parse::<u64>().is_ok())
                {
                    skipped_count_line = true;
                    continue;
                }
                let chosen =
                    choose_layout(line, &row, header.as_ref().or(comment_header.as_ref()))?;
                layout = Some(chosen);
                chosen
            }
        };
        if row.len() != layout.columns {
            return Err(MlsError::parse(
                FORMAT,
                Location::Line(line),
                format!(
                    "expected {} columns like the first data row (line {}), found {}",
                    layout.columns,
                    layout.first_line,
                    row.len()
                ),
            ));
        }
        let p = read_vector(line, &row, layout.position, "x y z")?;
        let normal = match layout.normal {
            Some(columns) => Some(read_vector(line, &row, columns, "nx ny nz")?),
            None => None,
        };
        if filter.keep(p) {
            check_one_more(limits, positions.len(), layout.normal.is_some())?;
            positions.push(p);
            if let Some(n) = normal {
                normals.push(n);
            }
        }
        storage = recycle(row);
    }
    if !any_line {
        return Err(MlsError::parse(
            FORMAT,
            Location::Line(1),
            "empty file: expected lines of 'x y z [nx ny nz]'",
        ));
    }
    let with_normals = layout.is_some_and(|l| l.normal.is_some());
    Ok(PointCloud {
        positions,
        normals: with_normals.then_some(normals),
    })
}

/// An emptied vector of another lifetime, reusing the allocation.
fn recycle<'b>(mut fields: Vec<&str>) -> Vec<&'b str> {
    fields.clear();
    fields.into_iter().map(|_| "").collect()
}

fn choose_layout(line: usize, row: &[&str], names: Option<&Vec<String>>) -> Result<Layout> {
    let columns = row.len();
    if let Some(names) = names
        && let Some((position, normal)) = named_columns(names)
    {
        let used = position.iter().chain(normal.iter().flatten());
        if let Some(missing) = used.copied().find(|&c| c >= columns) {
            return Err(MlsError::parse(
                FORMAT,
                Location::Line(line),
                format!(
                    "the header names column {} '{}', but the first data row has only {columns} \
                     columns",
                    missing + 1,
                    names.get(missing).map_or("", String::as_str)
                ),
            ));
        }
        return Ok(Layout {
            columns,
            position,
            normal,
            first_line: line,
        });
    }
    if columns < 3 {
        return Err(MlsError::parse(
            FORMAT,
            Location::Line(line),
            format!("expected at least 3 columns (x y z), found {columns}"),
        ));
    }
    let mut normal = None;
    if columns >= 6 {
        let candidate = [3, 4, 5];
        if let Ok(n) = read_vector(line, row, candidate, "columns 4-6")
            && (0.9..=1.1).contains(&n.length())
        {
            normal = Some(candidate);
        }
    }
    Ok(Layout {
        columns,
        position: [0, 1, 2],
        normal,
        first_line: line,
    })
}

fn read_vector(line: usize, row: &[&str], columns: [usize; 3], what: &str) -> Result<Vec3> {
    let mut v = [0.0; 3];
    for (value, column) in v.iter_mut().zip(columns) {
        let field = row.get(column).copied().unwrap_or("");
        let parsed = parse_number(field).ok_or_else(|| {
            MlsError::parse(
                FORMAT,
                Location::Line(line),
                format!(
                    "expected a number in column {} ({what}), found '{}'",
                    column + 1,
                    field.chars().take(40).collect::<String>()
                ),
            )
        })?;
        if !parsed.is_finite() {
            return Err(MlsError::parse(
                FORMAT,
                Location::Line(line),
                format!(
                    "non-finite value '{field}' in column {} ({what}); remove invalid points",
                    column + 1
                ),
            ));
        }
        *value = parsed;
    }
    let [x, y, z] = v;
    Ok(Vec3::new(x, y, z))
}
