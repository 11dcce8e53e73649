//! PCD reader tests: ascii, binary and binary_compressed built in memory, NaN dropping,
//! field layouts, and errors.

use super::{InputFormat, lzf, read_cloud_from};
use crate::cloud::PointCloud;
use crate::error::Result;
use crate::math::Vec3;

fn read(bytes: &[u8]) -> Result<PointCloud> {
    read_cloud_from(bytes, InputFormat::Pcd, Some(bytes.len() as u64))
}

fn read_unknown_len(bytes: &[u8]) -> Result<PointCloud> {
    read_cloud_from(bytes, InputFormat::Pcd, None)
}

fn error(bytes: &[u8]) -> String {
    match read(bytes) {
        Ok(cloud) => panic!("expected an error, read {} points", cloud.len()),
        Err(err) => err.to_string(),
    }
}

fn assert_contains(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(message.contains(part), "{message:?} lacks {part:?}");
    }
}

/// Fields of a PCL `PointXYZRGBNormal`-like point, in a shuffled order with a padding field.
const HEADER: &str = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n\
FIELDS rgb normal_z x _ y z normal_x normal_y\nSIZE 4 4 4 1 8 4 4 4\nTYPE U F F U F F F F\n\
COUNT 1 1 1 3 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n";

/// (x, y, z, normal): the second point is an invalid (NaN) return.
fn points() -> Vec<(f32, f64, f32, [f32; 3])> {
    vec![
        (1.0, 2.0, 3.0, [0.0, 0.0, 1.0]),
        (f32::NAN, f64::NAN, f32::NAN, [f32::NAN; 3]),
        (-4.5, 5.0, 6.0, [1.0, 0.0, 0.0]),
    ]
}

fn expected() -> PointCloud {
    PointCloud::with_normals(
        vec![Vec3::new(1.0, 2.0, 3.0), Vec3::new(-4.5, 5.0, 6.0)],
        vec![Vec3::Z, Vec3::X],
    )
    .unwrap()
}

/// One point's record in the field order of `HEADER`.
fn record((x, y, z, n): (f32, f64, f32, [f32; 3])) -> Vec<u8> {
    let mut r = Vec::new();
    r.extend(0x00ff_00ffu32.to_le_bytes());
    r.extend(n[2].to_le_bytes());
    r.extend(x.to_le_bytes());
    r.extend([7, 7, 7]);
    r.extend(y.to_le_bytes());
    r.extend(z.to_le_bytes());
    r.extend(n[0].to_le_bytes());
    r.extend(n[1].to_le_bytes());
    r
}

#[test]
fn ascii_drops_nan_points() {
    let mut text = format!("{HEADER}DATA ascii\n");
    for (x, y, z, n) in points() {
        text += &format!("16711935 {} {x} 7 7 7 {y} {z} {} {}\n", n[2], n[0], n[1]);
    }
    assert!(text.contains("NaN"));
    assert_eq!(read(text.as_bytes()).unwrap(), expected());
}

#[test]
fn binary_drops_nan_points() {
    let mut bytes = format!("{HEADER}DATA binary\n").into_bytes();
    for p in points() {
        bytes.extend(record(p));
    }
    assert_eq!(read(&bytes).unwrap(), expected());
    assert_eq!(read_unknown_len(&bytes).unwrap(), expected());
}

#[test]
fn binary_compressed_is_field_major_lzf() {
    let records: Vec<Vec<u8>> = points().into_iter().map(record).collect();
    // Field-major: each field's bytes for all points, field after field.
    let widths = [4usize, 4, 4, 3, 8, 4, 4, 4];
    let mut raw = Vec::new();
    let mut offset = 0;
    for w in widths {
        for r in &records {
            raw.extend(&r[offset..offset + w]);
        }
        offset += w;
    }
    let packed = lzf::store(&raw);
    let mut bytes = format!("{HEADER}DATA binary_compressed\n").into_bytes();
    bytes.extend(u32::try_from(packed.len()).unwrap().to_le_bytes());
    bytes.extend(u32::try_from(raw.len()).unwrap().to_le_bytes());
    bytes.extend(&packed);
    assert_eq!(read(&bytes).unwrap(), expected());

    // Lies about the sizes are refused before decompressing.
    let header = format!("{HEADER}DATA binary_compressed\n").into_bytes();
    let mut lie = header.clone();
    lie.extend(10u32.to_le_bytes());
    lie.extend(u32::try_from(raw.len() + 1).unwrap().to_le_bytes());
    lie.extend([0u8; 10]);
    assert_contains(
        &error(&lie),
        &["does not match POINTS × point size = 3 × 35"],
    );
    let mut lie = header.clone();
    lie.extend(1_000_000u32.to_le_bytes());
    lie.extend(u32::try_from(raw.len()).unwrap().to_le_bytes());
    lie.extend([0u8; 2]);
    assert_contains(&error(&lie), &["compressed size 1000000 is more than"]);
    let mut lie = header.clone();
    lie.extend(1u32.to_le_bytes());
    lie.extend(u32::try_from(raw.len()).unwrap().to_le_bytes());
    lie.extend([0u8; 2]);
    assert_contains(&error(&lie), &["impossible for 1 bytes of LZF data"]);
    // A POINTS count that even maximal LZF expansion of the file cannot give is refused
    // in the header, before anything is allocated.
    let mut short = header.clone();
    short.extend(1u32.to_le_bytes());
    short.extend(u32::try_from(raw.len()).unwrap().to_le_bytes());
    short.push(0);
    assert_contains(
        &error(&short),
        &["PCD line", "header declares 3 points", "only 9 bytes"],
    );
    let mut corrupt = header;
    corrupt.extend(u32::try_from(packed.len()).unwrap().to_le_bytes());
    corrupt.extend(u32::try_from(raw.len()).unwrap().to_le_bytes());
    let mut broken = packed.clone();
    broken[0] = 0x20; // a back-reference before any output
    corrupt.extend(&broken);
    assert_contains(&error(&corrupt), &["bad LZF data"]);
}

#[test]
fn v05_header_without_count_or_viewpoint() {
    let text = b"VERSION .5\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n";
    let cloud = read(text).unwrap();
    assert_eq!(cloud.len(), 2);
    assert!(cloud.normals.is_none());
    // POINTS defaults to WIDTH × HEIGHT (an organised 2 × 2 cloud with two invalid returns).
    let text = b"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nDATA ascii\n1 2 3\nnan nan nan\n4 5 6\nNaN 0 0\n";
    assert_eq!(read(text).unwrap().len(), 2);
}

#[test]
fn integer_fields_and_header_only() {
    let mut bytes =
        b"FIELDS x y z\nSIZE 2 1 8\nTYPE I U I\nWIDTH 1\nPOINTS 1\nDATA binary\n".to_vec();
    bytes.extend((-3i16).to_le_bytes());
    bytes.push(200);
    bytes.extend(5i64.to_le_bytes());
    assert_eq!(
        read(&bytes).unwrap().positions,
        vec![Vec3::new(-3.0, 200.0, 5.0)]
    );
    let empty = b"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 0\nPOINTS 0\nDATA binary\n";
    assert!(read(empty).unwrap().is_empty());
}

const XYZ_HEAD: &str = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";

#[test]
fn header_errors() {
    assert_contains(
        &error(b""),
        &["PCD line 1", "empty file", "expected a PCD header"],
    );
    assert_contains(
        &error(format!("{XYZ_HEAD}WIDTH 1\n").as_bytes()),
        &["PCD line 6", "ends inside the header"],
    );
    assert_contains(
        &error(format!("{XYZ_HEAD}WIDTH 1\nPOINTS 1\nDATA binary_packed\n").as_bytes()),
        &["PCD line 8", "found DATA 'binary_packed'"],
    );
    assert_contains(
        &error(b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n"),
        &[
            "PCD line 3",
            "SIZE has 2 entries but FIELDS (line 2) names 3 fields",
        ],
    );
    assert_contains(
        &error(b"FIELDS x y z\nSIZE 4 4 4\nWIDTH 1\nDATA ascii\n"),
        &["PCD line 4", "no TYPE line"],
    );
    assert_contains(
        &error(b"FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nWIDTH 1\nDATA ascii\n"),
        &["field 'z' has TYPE F with SIZE 2"],
    );
    assert_contains(
        &error(b"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 0 1\nWIDTH 1\nDATA ascii\n"),
        &["field 'y' has COUNT '0'"],
    );
    assert_contains(
        &error(b"FIELDS x y intensity\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n0 0 0\n"),
        &["PCD line 5", "no 'z' field (FIELDS x y intensity)"],
    );
    assert_contains(
        &error(format!("{XYZ_HEAD}WIDTH 2\nHEIGHT 1\nPOINTS 3\nDATA ascii\n").as_bytes()),
        &["PCD line 8", "POINTS 3 does not match WIDTH × HEIGHT = 2"],
    );
    assert_contains(
        &error(format!("{XYZ_HEAD}WIDTH 1\nFOO 1\n").as_bytes()),
        &["PCD line 7", "unknown header keyword 'FOO'"],
    );
    assert_contains(
        &error(
            b"FIELDS x y z normal_x\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 1\nDATA ascii\n0 0 0 0\n",
        ),
        &["only some of normal_x"],
    );
    assert_contains(
        &error(b"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 100000\nWIDTH 1\nDATA ascii\n"),
        &["at most 65536 values"],
    );
}

#[test]
fn body_errors_name_the_place() {
    let head = format!("{XYZ_HEAD}WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n");
    assert_contains(
        &error(format!("{head}1 2 3\n1 2         \n").as_bytes()),
        &[
            "PCD line 11",
            "expected 3 values for point 1 (x y z), found 2",
        ],
    );
    assert_contains(
        &error(format!("{head}1 2 3\n1 b 3\n").as_bytes()),
        &[
            "PCD line 11",
            "expected a number for field 'y' of point 1, found 'b'",
        ],
    );
    assert_contains(
        &error(format!("{head}1 2 3\n1 inf 3\n").as_bytes()),
        &["PCD line 11", "point 1 has a non-finite position"],
    );
    assert_contains(
        &read_unknown_len(format!("{head}1 2 3\n").as_bytes())
            .unwrap_err()
            .to_string(),
        &["PCD line 10", "POINTS declares 2 points, found 1"],
    );
    assert_contains(
        &error(format!("{XYZ_HEAD}WIDTH 4000000000\nDATA ascii\n1 2 3\n").as_bytes()),
        &[
            "PCD line 7",
            "header declares 4000000000 points",
            "only 6 bytes",
        ],
    );
    let bin_head = format!("{XYZ_HEAD}WIDTH 2\nDATA binary\n");
    let mut bytes = bin_head.clone().into_bytes();
    bytes.extend([0u8; 20]);
    assert_contains(&error(&bytes), &["declares 2 points", "at least 24 bytes"]);
    assert_contains(
        &read_unknown_len(&bytes).unwrap_err().to_string(),
        &[
            &format!("PCD byte {}", bin_head.len() + 20),
            "ends inside point 1 of 2: its record needs 12 bytes, found 8",
        ],
    );
    // A NaN normal on a valid point is an error, not a silent drop.
    let text = b"FIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\nTYPE F F F F F F\nWIDTH 1\nDATA ascii\n1 2 3 nan nan nan\n";
    assert_contains(&error(text), &["PCD line 6", "non-finite normal"]);
    let mut bad = format!("{XYZ_HEAD}WIDTH 1\nDATA ascii\n").into_bytes();
    bad.extend(b"1 \xff 3\n");
    assert_contains(&error(&bad), &["PCD line 8", "UTF-8"]);
}

#[test]
fn garbage_never_panics() {
    let mut seed = format!("{HEADER}DATA binary\n").into_bytes();
    for p in points() {
        seed.extend(record(p));
    }
    let mut ascii = format!("{HEADER}DATA ascii\n");
    ascii += "1 0 1 7 7 7 2 3 0 0\n1 0 1 7 7 7 2 3 0 0\n1 0 1 7 7 7 2 3 0 0\n";
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for base in [seed, ascii.into_bytes()] {
        for _ in 0..2000 {
            let mut bytes = base.clone();
            for _ in 0..(next() % 4 + 1) {
                let at = (next() % bytes.len() as u64) as usize;
                match next() % 3 {
                    0 => bytes[at] = next() as u8,
                    1 => bytes.truncate(at),
                    _ => bytes.insert(at, b"0 \n9_"[(next() % 5) as usize]),
                }
                if bytes.is_empty() {
                    break;
                }
            }
            let _ = read(&bytes);
            let _ = read_unknown_len(&bytes);
        }
    }
}

/// Found by the property tests (`prop_tests::pcd_headers_and_counts`): a compressed file
/// declaring 10^15 points skipped the length check, and the count, trusted because the
/// length was known, sized the first allocation (an abort: "memory allocation of … bytes
/// failed"). Now refused in the header.
#[test]
fn regression_compressed_points_allocation_bomb() {
    let bytes = b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000000000000000\nHEIGHT 1\nDATA binary_compressed\n\x01\0\0\0\x0c\0\0\0\0";
    assert_contains(
        &error(bytes),
        &["PCD line 7", "1000000000000000 points", "only 9 bytes"],
    );
    // Without a length the count is not trusted: the sizes are refused instead.
    let err = read_cloud_from(&bytes[..], InputFormat::Pcd, None)
        .unwrap_err()
        .to_string();
    assert!(err.contains("PCD byte"), "{err}");
}

/// Same bound as the PLY fuzzer finding: the last ASCII value needs no separator after it.
#[test]
fn shortest_ascii_body_without_final_newline_reads_with_its_length() {
    let bytes = b"VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\n\
HEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3";
    let with_len = read(bytes).expect("readable with its length");
    let without = read_unknown_len(bytes).expect("readable without a length");
    assert_eq!(with_len.len(), 1);
    assert_eq!(without.len(), 1);
    assert_eq!(with_len.positions[0], Vec3::new(1.0, 2.0, 3.0));
}
