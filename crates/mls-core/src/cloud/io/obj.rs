//! Wavefront OBJ: the `v x y z` lines. A 4th value (w) or colour values after x y z are
//! ignored; `vn` (normals are indexed per face corner, not per vertex), faces and every
//! other statement are skipped. Lines that are not `v` lines are not even decoded, so
//! non-UTF-8 group or material names do no harm.

use std::io::BufRead;

use crate::cloud::PointCloud;
use crate::error::{Location, MlsError, Result};
use crate::math::Vec3;

use super::lines::{LineReader, utf8};
use super::{check_one_more, parse_number};
use crate::limits::Limits;

const FORMAT: &str = "OBJ";

pub(super) fn read<R: BufRead>(reader: R, limits: &Limits) -> Result<PointCloud> {
    let mut lines = LineReader::new(reader, FORMAT);
    let mut positions = Vec::new();
    let mut any_line = false;
    while let Some((line, bytes)) = lines.next_line()? {
        any_line = true;
        let bytes = bytes.trim_ascii_start();
        let is_vertex =
            bytes.starts_with(b"v") && bytes.get(1).is_some_and(u8::is_ascii_whitespace);
        if !is_vertex {
            continue;
        }
        let text = utf8(FORMAT, line, bytes)?;
        let mut tokens = text.split_ascii_whitespace().skip(1);
        let mut xyz = [0.0; 3];
        for (axis, value) in ["x", "y", "z"].iter().zip(&mut xyz) {
            let Some(token) = tokens.next() else {
                let found = text.split_ascii_whitespace().count().saturating_sub(1);
                return Err(MlsError::parse(
                    FORMAT,
                    Location::Line(line),
                    format!(
                        "expected 3 numbers after 'v' for vertex {} (x y z), found {found}",
                        positions.len()
                    ),
                ));
            };
            let parsed = parse_number(token).filter(|v| v.is_finite());
            let Some(parsed) = parsed else {
                return Err(MlsError::parse(
                    FORMAT,
                    Location::Line(line),
                    format!(
                        "expected a finite number for {axis} of vertex {}, found '{}'",
                        positions.len(),
                        token.chars().take(40).collect::<String>()
                    ),
                ));
            };
            *value = parsed;
        }
        let [x, y, z] = xyz;
        check_one_more(limits, positions.len(), false)?;
        positions.push(Vec3::new(x, y, z));
    }
    if !any_line {
        return Err(MlsError::parse(
            FORMAT,
            Location::Line(1),
            "empty file: expected 'v x y z' lines",
        ));
    }
    Ok(PointCloud::new(positions))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_v_lines_only() {
        let obj = b"# comment \xff\nmtllib x.mtl\no \xe9l\xe9phant\nv 1 2 3\nv 4 5 6 1.0\nv 7 8 9 0.5 0.5 0.5\nvn 0 0 1\nvt 0 0\nf 1 2 3\n  v\t-1e-3 0 2\n";
        let cloud = read(&obj[..], &Limits::UNLIMITED).unwrap();
        assert_eq!(
            cloud.positions,
            vec![
                Vec3::new(1.0, 2.0, 3.0),
                Vec3::new(4.0, 5.0, 6.0),
                Vec3::new(7.0, 8.0, 9.0),
                Vec3::new(-1e-3, 0.0, 2.0)
            ]
        );
        assert!(cloud.normals.is_none());
    }

    #[test]
    fn errors_name_the_line() {
        let e = read(&b"v 1 2 3\nv 1 2\n"[..], &Limits::UNLIMITED)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("OBJ line 2") && e.contains("expected 3 numbers") && e.contains("found 2"),
            "{e}"
        );
        let e = read(&b"v 1 2 3\n\nv 1 nan 3\n"[..], &Limits::UNLIMITED)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("OBJ line 3") && e.contains("'nan'") && e.contains("y of vertex 1"),
            "{e}"
        );
        let e = read(&b"v 1 2 \xff\n"[..], &Limits::UNLIMITED)
            .unwrap_err()
            .to_string();
        assert!(e.contains("OBJ line 1") && e.contains("UTF-8"), "{e}");
        let e = read(&b""[..], &Limits::UNLIMITED).unwrap_err().to_string();
        assert!(e.contains("empty file"), "{e}");
        // Faces only: a valid file with no points.
        assert!(
            read(&b"f 1 2 3\n"[..], &Limits::UNLIMITED)
                .unwrap()
                .is_empty()
        );
    }
}
