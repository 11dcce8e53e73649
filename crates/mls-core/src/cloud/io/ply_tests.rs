//! PLY reader and writer tests: round trips, every encoding and type, layout variants, and
//! one test per error with the message's place and content checked.

use super::{InputFormat, PlyEncoding, read_cloud_from, write_ply};
use crate::cloud::PointCloud;
use crate::error::{Location, MlsError, Result};
use crate::math::Vec3;

fn read(bytes: &[u8]) -> Result<PointCloud> {
    read_cloud_from(bytes, InputFormat::Ply, Some(bytes.len() as u64))
}

fn read_unknown_len(bytes: &[u8]) -> Result<PointCloud> {
    read_cloud_from(bytes, InputFormat::Ply, None)
}

/// The error message, asserting that reading fails.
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

fn sample_cloud(normals: bool) -> PointCloud {
    let positions = vec![
        Vec3::new(0.1, -0.2, 1.0 / 3.0),
        Vec3::new(1e-300, 1e20, -0.0),
        Vec3::new(-1.5, 2.25, 3.0),
        Vec3::new(f64::MAX, f64::MIN_POSITIVE, 7.0),
    ];
    let mut cloud = PointCloud::new(positions);
    if normals {
        cloud.normals = Some(vec![
            Vec3::Z,
            Vec3::new(0.6, 0.8, 0.0),
            Vec3::new(-1.0, 0.0, 0.0),
            Vec3::new(0.1, 0.2, 0.3),
        ]);
    }
    cloud
}

#[test]
fn round_trips_exactly() {
    for encoding in [PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian] {
        for normals in [false, true] {
            let cloud = sample_cloud(normals);
            let mut bytes = Vec::new();
            write_ply(&mut bytes, &cloud, encoding).unwrap();
            let back = read(&bytes).unwrap();
            assert_eq!(back, cloud, "{encoding:?}, normals {normals}");
            assert_eq!(read_unknown_len(&bytes).unwrap(), cloud);
        }
    }
}

#[test]
fn writer_header_and_mismatched_normals() {
    let mut bytes = Vec::new();
    write_ply(&mut bytes, &sample_cloud(true), PlyEncoding::Ascii).unwrap();
    let text = String::from_utf8(bytes).unwrap();
    assert!(text.starts_with("ply\nformat ascii 1.0\n"));
    assert!(text.contains("element vertex 4\nproperty double x\nproperty double y\nproperty double z\nproperty double nx\nproperty double ny\nproperty double nz\nend_header\n"));

    let mut bad = sample_cloud(false);
    bad.normals = Some(vec![Vec3::Z]);
    let err = write_ply(Vec::new(), &bad, PlyEncoding::Ascii).unwrap_err();
    assert_eq!(err.kind(), std::io::ErrorKind::InvalidInput);

    let mut bytes = Vec::new();
    write_ply(
        &mut bytes,
        &PointCloud::default(),
        PlyEncoding::BinaryLittleEndian,
    )
    .unwrap();
    assert!(read(&bytes).unwrap().is_empty());
}

/// A big-endian file with mixed types in shuffled order, an element with lists before the
/// vertices and faces after them.
#[test]
fn big_endian_mixed_types_shuffled_order() {
    let mut bytes = b"ply\nformat binary_big_endian 1.0\ncomment made by hand\nobj_info x\n\
element camera 2\nproperty list uchar float view\nproperty int id\n\
element vertex 2\nproperty uchar red\nproperty float nz\nproperty double z\nproperty short y\n\
property list ushort int extra\nproperty float nx\nproperty int8 x\nproperty float ny\n\
element face 1\nproperty list uchar int vertex_indices\nend_header\n"
        .to_vec();
    // Two camera rows: a list of 1 float + an int, a list of 0 floats + an int.
    bytes.extend([1u8]);
    bytes.extend(9.5f32.to_be_bytes());
    bytes.extend(7i32.to_be_bytes());
    bytes.extend([0u8]);
    bytes.extend((-7i32).to_be_bytes());
    for (red, n, z, y, x) in [
        (255u8, [0.0f32, 0.0, 1.0], 0.125f64, -3i16, -4i8),
        (0, [1.0, 0.0, 0.0], -1e10, 300, 127),
    ] {
        bytes.push(red);
        bytes.extend(n[2].to_be_bytes());
        bytes.extend(z.to_be_bytes());
        bytes.extend(y.to_be_bytes());
        bytes.extend(2u16.to_be_bytes());
        bytes.extend(11i32.to_be_bytes());
        bytes.extend(12i32.to_be_bytes());
        bytes.extend(n[0].to_be_bytes());
        bytes.extend(x.to_be_bytes());
        bytes.extend(n[1].to_be_bytes());
    }
    bytes.extend([3u8, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 2]);
    let cloud = read(&bytes).unwrap();
    assert_eq!(
        cloud.positions,
        vec![Vec3::new(-4.0, -3.0, 0.125), Vec3::new(127.0, 300.0, -1e10)]
    );
    assert_eq!(cloud.normals, Some(vec![Vec3::Z, Vec3::X]));
    // Faces are never read: cutting them off changes nothing.
    let cut = &bytes[..bytes.len() - 13];
    assert_eq!(read(cut).unwrap(), cloud);
}

#[test]
fn every_type_name_and_alias() {
    let types = [
        ("char", "int8", vec![0x80u8], -128.0),
        ("uchar", "uint8", vec![0xff], 255.0),
        ("short", "int16", (-2i16).to_le_bytes().to_vec(), -2.0),
        ("ushort", "uint16", 65535u16.to_le_bytes().to_vec(), 65535.0),
        (
            "int",
            "int32",
            i32::MIN.to_le_bytes().to_vec(),
            f64::from(i32::MIN),
        ),
        (
            "uint",
            "uint32",
            u32::MAX.to_le_bytes().to_vec(),
            f64::from(u32::MAX),
        ),
        ("float", "float32", 0.5f32.to_le_bytes().to_vec(), 0.5),
        ("double", "float64", 0.1f64.to_le_bytes().to_vec(), 0.1),
    ];
    for (name, alias, data, value) in types {
        for type_name in [name, alias] {
            let mut bytes = format!(
                "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty {type_name} x\n\
                 property {type_name} y\nproperty {type_name} z\nend_header\n"
            )
            .into_bytes();
            for _ in 0..3 {
                bytes.extend(&data);
            }
            let cloud = read(&bytes).unwrap();
            assert_eq!(cloud.positions, vec![Vec3::splat(value)], "{type_name}");
        }
    }
}

/// The layout of the Stanford files: extra properties, a list element after the vertices,
/// CRLF line ends, trailing spaces, blank lines.
#[test]
fn ascii_with_extras_lists_and_crlf() {
    let text = "ply\r\nformat ascii 1.0\r\ncomment zipper output\r\nelement vertex 3\r\n\
property float confidence\r\nproperty float z\r\nproperty list uchar int stuff\r\n\
property float y\r\nproperty float x\r\nproperty float intensity\r\n\
element range_grid 4\r\nproperty list uchar int vertex_indices\r\nend_header\r\n\
0.5 3 2 7 8 2 1 0.5 \r\n\r\n1 6 0 5 4 1\r\n1 9 1 1 8 7 1\r\n1 0\r\n0\r\n1 2\r\n0\r\n";
    let cloud = read(text.as_bytes()).unwrap();
    assert_eq!(
        cloud.positions,
        vec![
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(4.0, 5.0, 6.0),
            Vec3::new(7.0, 8.0, 9.0)
        ]
    );
    assert!(cloud.normals.is_none());
}

#[test]
fn ascii_elements_before_the_vertices_are_skipped() {
    let text = "ply\nformat ascii 1.0\nelement material 2\nproperty uchar r\n\
property list uchar float w\nelement empty 1000000\nelement vertex 1\nproperty float x\n\
property float y\nproperty float z\nend_header\n1 2 0.1 0.2\n3 0\n7 8 9\n";
    assert_eq!(
        read(text.as_bytes()).unwrap().positions,
        vec![Vec3::new(7.0, 8.0, 9.0)]
    );
}

#[test]
fn binary_elements_before_the_vertices_are_skipped() {
    // A fixed-size element, a list element and a property-less element with a huge count.
    let mut bytes = b"ply\nformat binary_little_endian 1.0\nelement a 2\nproperty short s\n\
element b 2\nproperty list uchar short l\nelement nothing 18446744073709551615\n\
element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
        .to_vec();
    bytes.extend([1, 0, 2, 0]);
    bytes.extend([2, 1, 0, 2, 0, 0]);
    for v in [1.0f32, 2.0, 3.0] {
        bytes.extend(v.to_le_bytes());
    }
    assert_eq!(
        read(&bytes).unwrap().positions,
        vec![Vec3::new(1.0, 2.0, 3.0)]
    );
    assert_eq!(
        read_unknown_len(&bytes).unwrap().positions,
        vec![Vec3::new(1.0, 2.0, 3.0)]
    );
}

#[test]
fn header_only_is_an_empty_cloud() {
    let text = b"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    assert!(read(text).unwrap().is_empty());
}

const XYZ: &str = "property float x\nproperty float y\nproperty float z\n";

fn ascii(vertex_count: usize, props: &str, body: &str) -> Vec<u8> {
    format!("ply\nformat ascii 1.0\nelement vertex {vertex_count}\n{props}end_header\n{body}")
        .into_bytes()
}

#[test]
fn header_errors() {
    assert_contains(
        &error(b""),
        &["PLY line 1", "empty file", "expected a PLY header"],
    );
    assert_contains(
        &error(b"solid cube\n"),
        &["PLY line 1", "expected 'ply'", "found 'solid cube'"],
    );
    assert_contains(
        &error(b"ply\nformat ascii 1.0\nelement vertex 1\n"),
        &["PLY line 3", "ends inside the header", "end_header"],
    );
    assert_contains(
        &error(format!("ply\nelement vertex 1\n{XYZ}end_header\n1 2 3\n").as_bytes()),
        &["PLY line 6", "no 'format' line"],
    );
    assert_contains(
        &error(b"ply\nformat binary_middle_endian 1.0\n"),
        &["PLY line 2", "binary_middle_endian"],
    );
    assert_contains(
        &error(b"ply\nformat ascii 1.0\nelment vertex 1\n"),
        &["PLY line 3", "unknown header keyword 'elment'"],
    );
    assert_contains(
        &error(b"ply\nformat ascii 1.0\nelement vertex many\n"),
        &["PLY line 3", "non-negative integer count", "found 'many'"],
    );
    assert_contains(
        &error(b"ply\nformat ascii 1.0\nproperty float x\n"),
        &["PLY line 3", "before any 'element'"],
    );
    assert_contains(
        &error(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\n"),
        &["PLY line 4", "unknown property type 'real'"],
    );
    assert_contains(
        &error(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty list float int x\n"),
        &["PLY line 4", "must be an integer type"],
    );
    assert_contains(
        &error(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float\n"),
        &["PLY line 4", "expected 'property <type> <name>'"],
    );
    assert_contains(
        &error(b"ply\nformat ascii 1.0\ncomment \xff\xfe\nelement vertex 1\n"),
        &["PLY line 3", "UTF-8"],
    );
}

#[test]
fn vertex_property_errors() {
    assert_contains(
        &error(&ascii(1, "property float x\nproperty float z\n", "1 2\n")),
        &["PLY line 3", "no 'y' property", "it has: x z"],
    );
    assert_contains(
        &error(&ascii(1, &format!("{XYZ}property float nx\n"), "1 2 3 4\n")),
        &["PLY line 3", "only some of nx, ny, nz"],
    );
    assert_contains(
        &error(&ascii(1, &format!("{XYZ}property float x\n"), "1 2 3 4\n")),
        &["'x' is declared twice"],
    );
    assert_contains(
        &error(&ascii(
            1,
            "property list uchar float x\nproperty float y\nproperty float z\n",
            "1 1 2 3\n",
        )),
        &["'x' is a list"],
    );
    assert_contains(
        &error(
            format!("ply\nformat ascii 1.0\nelement point 1\n{XYZ}end_header\n1 2 3\n").as_bytes(),
        ),
        &["PLY line 7", "no 'vertex' element"],
    );
}

#[test]
fn ascii_body_errors_name_the_line() {
    let props = format!("{XYZ}property float confidence\nproperty float intensity\n");
    assert_contains(
        &error(&ascii(
            3,
            &props,
            "1 2 3 4 5\n\n1 2 3 4 5\n4 5                 \n",
        )),
        &[
            "PLY line 13",
            "expected 5 numbers for vertex 2 (x y z confidence intensity), found 2",
        ],
    );
    assert_contains(
        &error(&ascii(1, XYZ, "1 2 3 4\n")),
        &["PLY line 8", "expected 3 numbers for vertex 0", "found 4"],
    );
    assert_contains(
        &error(&ascii(1, XYZ, "1 two 3\n")),
        &[
            "PLY line 8",
            "expected a number for property 'y' of vertex 0, found 'two'",
        ],
    );
    assert_contains(
        &error(&ascii(2, XYZ, "1 2 3\n1 2 nan\n")),
        &[
            "PLY line 9",
            "non-finite value 'nan' for property 'z' of vertex 1",
        ],
    );
    assert_contains(
        &error(&ascii(2, XYZ, "1 2 inf\n1 2 3\n")),
        &["PLY line 8", "non-finite value 'inf'"],
    );
    assert_contains(
        &error(&[&ascii(1, XYZ, "1 2 ")[..], b"\xff\n"].concat()),
        &["PLY line 8", "UTF-8"],
    );
    // A list whose length token is not an integer, and one that is too short.
    let with_list = format!("{XYZ}property list uchar int l\n");
    assert_contains(
        &error(&ascii(1, &with_list, "1 2 3 x           \n")),
        &[
            "PLY line 9",
            "expected a list length for property 'l' of vertex 0, found 'x'",
        ],
    );
    assert_contains(
        &error(&ascii(1, &with_list, "1 2 3 3 1 2       \n")),
        &["PLY line 9", "vertex 0 does not match its properties"],
    );
    // Truncated: rows missing at the end (unknown length, so no up-front check).
    let short = ascii(3, XYZ, "1 2 3\n4 5 6\n");
    let msg = read_unknown_len(&short).unwrap_err().to_string();
    assert_contains(
        &msg,
        &[
            "PLY line 9",
            "ends after line 9",
            "expected 3 'vertex' rows, found 2",
        ],
    );
}

#[test]
fn absurd_counts_are_refused_before_allocating() {
    let msg = error(&ascii(4_000_000_000, XYZ, "1 2 3\n"));
    assert_contains(
        &msg,
        &[
            "PLY line 3",
            "header declares 4000000000 vertices",
            "at least 23999999999 bytes", // 6 bytes a vertex, the last with no newline
            "only 6 bytes after the header",
        ],
    );
    let mut binary = b"ply\nformat binary_little_endian 1.0\nelement vertex 18446744073709551615\n\
property double x\nproperty double y\nproperty double z\nend_header\n"
        .to_vec();
    binary.extend([0u8; 24]);
    assert_contains(&error(&binary), &["more bytes than any file can hold"]);
    // A binary file needs the full stride per vertex: 2 vertices of 12 bytes in 20 bytes.
    let mut short = b"ply\nformat binary_little_endian 1.0\nelement vertex 2\n\
property float x\nproperty float y\nproperty float z\nend_header\n"
        .to_vec();
    short.extend([0u8; 20]);
    assert_contains(
        &error(&short),
        &["declares 2 vertices", "at least 24 bytes", "only 20 bytes"],
    );
    // Elements before the vertices count too.
    let before = b"ply\nformat ascii 1.0\nelement face 1000\nproperty list uchar int v\n\
element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n0\n1 2 3\n";
    assert_contains(&error(before), &["plus the elements before them"]);
    // Unknown length: the count is believed, but the data ends early with a clear error.
    let msg = read_unknown_len(&ascii(4_000_000_000, XYZ, "1 2 3\n"))
        .unwrap_err()
        .to_string();
    assert_contains(&msg, &["expected 4000000000 'vertex' rows, found 1"]);
}

#[test]
fn truncated_binary_names_the_byte_and_the_vertex() {
    let cloud = sample_cloud(true);
    let mut bytes = Vec::new();
    write_ply(&mut bytes, &cloud, PlyEncoding::BinaryLittleEndian).unwrap();
    let header = bytes.len() - 4 * 48;
    let cut = &bytes[..header + 2 * 48 + 10];
    let err = read_unknown_len(cut).unwrap_err();
    let MlsError::Parse { location, .. } = &err else {
        panic!("{err}");
    };
    assert_eq!(*location, Location::Byte((header + 2 * 48 + 10) as u64));
    assert_contains(
        &err.to_string(),
        &[
            "file ends inside vertex 2 of 4",
            "needs 48 more bytes, found 10",
        ],
    );
}

#[test]
fn binary_list_errors() {
    let head = b"ply\nformat binary_little_endian 1.0\nelement vertex 1\n\
property float x\nproperty float y\nproperty float z\nproperty list char int l\nend_header\n";
    let mut bytes = head.to_vec();
    for v in [1.0f32, 2.0, 3.0] {
        bytes.extend(v.to_le_bytes());
    }
    let mut negative = bytes.clone();
    negative.push(0xff);
    assert_contains(
        &read_unknown_len(&negative).unwrap_err().to_string(),
        &[
            &format!("PLY byte {}", head.len() + 12),
            "negative list length -1",
        ],
    );
    let mut short = bytes.clone();
    short.extend([2, 1, 0, 0, 0, 9]);
    assert_contains(
        &read_unknown_len(&short).unwrap_err().to_string(),
        &["ends inside vertex 0 of 1", "needs 8 more bytes, found 5"],
    );
    let mut good = bytes;
    good.extend([1, 1, 0, 0, 0]);
    assert_eq!(
        read(&good).unwrap().positions,
        vec![Vec3::new(1.0, 2.0, 3.0)]
    );
}

#[test]
fn binary_nan_names_the_byte() {
    let mut bytes = b"ply\nformat binary_little_endian 1.0\nelement vertex 2\n\
property float x\nproperty float y\nproperty float z\nend_header\n"
        .to_vec();
    let header = bytes.len();
    for v in [1.0f32, 2.0, 3.0, 4.0, f32::NAN, 6.0] {
        bytes.extend(v.to_le_bytes());
    }
    assert_contains(
        &error(&bytes),
        &[
            &format!("PLY byte {}", header + 16),
            "non-finite value NaN for property 'y' of vertex 1",
        ],
    );
}

#[test]
fn garbage_never_panics() {
    // Deterministic pseudo-random mutations of valid files, read with and without lengths.
    let mut seeds = Vec::new();
    for encoding in [PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian] {
        let mut bytes = Vec::new();
        write_ply(&mut bytes, &sample_cloud(true), encoding).unwrap();
        seeds.push(bytes);
    }
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for seed in &seeds {
        for _ in 0..2000 {
            let mut bytes = seed.clone();
            for _ in 0..(next() % 4 + 1) {
                let at = (next() % bytes.len() as u64) as usize;
                match next() % 3 {
                    0 => bytes[at] = next() as u8,
                    1 => bytes.truncate(at),
                    _ => bytes.insert(at, b"0 \n-e.9"[(next() % 7) as usize]),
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

/// Fuzzer finding (ply_ascii, CI): the tightest ASCII body, single-character values and no
/// final newline, is readable, so the length check must not refuse it.
#[test]
fn shortest_ascii_body_without_final_newline_reads_with_its_length() {
    let bytes = b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n\
property float z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n\
1 2 3 0 0 1";
    let with_len = read(bytes).expect("readable with its length");
    let without = read_unknown_len(bytes).expect("readable without a length");
    assert_eq!(with_len.len(), 1);
    assert_eq!(without.len(), 1);
    assert_eq!(with_len.positions[0], Vec3::new(1.0, 2.0, 3.0));
    // One byte fewer cannot hold the six values and is still refused by the length check.
    let short = &bytes[..bytes.len() - 2];
    assert_contains(
        &error(short),
        &["line 3", "at least 11 bytes", "only 9 bytes"],
    );
}
