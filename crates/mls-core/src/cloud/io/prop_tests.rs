//! Property tests of the readers: random headers (counts, sizes, types, property lists),
//! random bodies and random truncation never panic, every error names a line or a byte,
//! and a header that is valid and matches its body always reads.

use proptest::prelude::*;

use super::{InputFormat, read_cloud_from};
use crate::error::MlsError;

/// Reads with the true length and without one; checks the error contract on both.
fn read_both(bytes: &[u8], format: InputFormat) -> Result<usize, String> {
    let with_len = read_cloud_from(bytes, format, Some(bytes.len() as u64));
    let without_len = read_cloud_from(bytes, format, None);
    for result in [&with_len, &without_len] {
        if let Err(err) = result {
            let message = err.to_string();
            let placed = matches!(err, MlsError::Parse { .. })
                && (message.contains(" line ") || message.contains(" byte "));
            assert!(placed, "error without a line or byte: {message}");
        }
    }
    match (with_len, without_len) {
        (Ok(a), Ok(b)) => {
            assert_eq!(a, b, "the length hint changed the cloud");
            Ok(a.len())
        }
        (Err(err), Ok(_)) => panic!("readable input refused because of its length: {err}"),
        (_, Err(err)) => Err(err.to_string()),
    }
}

/// A count as written in a header: small, huge, or not a count at all.
fn count_text() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (0u64..12).prop_map(|n| n.to_string()),
        1 => any::<u64>().prop_map(|n| n.to_string()),
        1 => prop::sample::select(vec![
            "-1", "-0", "1e3", "18446744073709551616", "0x10", "", "3.0", "+2", "１"
        ])
        .prop_map(str::to_string),
    ]
}

const PLY_TYPES: [&str; 18] = [
    "char", "uchar", "short", "ushort", "int", "uint", "float", "double", "int8", "uint8", "int16",
    "uint16", "int32", "uint32", "float32", "float64", "float128", "bool",
];

fn ply_size(name: &str) -> Option<usize> {
    Some(match name {
        "char" | "uchar" | "int8" | "uint8" => 1,
        "short" | "ushort" | "int16" | "uint16" => 2,
        "int" | "uint" | "float" | "int32" | "uint32" | "float32" => 4,
        "double" | "float64" => 8,
        _ => return None,
    })
}

fn is_float(name: &str) -> bool {
    matches!(name, "float" | "double" | "float32" | "float64")
}

#[derive(Debug, Clone)]
struct PlyProp {
    name: &'static str,
    scalar: &'static str,
    /// The length type of a list property.
    list: Option<&'static str>,
}

fn ply_prop() -> impl Strategy<Value = PlyProp> {
    let names = prop::sample::select(vec!["x", "y", "z", "nx", "ny", "nz", "red", "extra"]);
    let types = prop::sample::select(PLY_TYPES.to_vec());
    let list = prop::option::weighted(0.15, prop::sample::select(PLY_TYPES.to_vec()));
    (names, types, list).prop_map(|(name, scalar, list)| PlyProp { name, scalar, list })
}

/// The standard `x y z` properties first (most headers have them), then random extras.
fn ply_props() -> impl Strategy<Value = Vec<PlyProp>> {
    (any::<bool>(), prop::collection::vec(ply_prop(), 0..6)).prop_map(|(standard, extra)| {
        let mut props = Vec::new();
        if standard {
            for name in ["x", "y", "z"] {
                props.push(PlyProp {
                    name,
                    scalar: "float",
                    list: None,
                });
            }
        }
        props.extend(extra);
        props
    })
}

/// Whether the reader must accept this vertex element (see `vertex_slots`).
fn ply_header_valid(props: &[PlyProp]) -> bool {
    let types_ok = props.iter().all(|p| {
        ply_size(p.scalar).is_some() && p.list.is_none_or(|l| ply_size(l).is_some() && !is_float(l))
    });
    let slot_count = |n: &str| props.iter().filter(|p| p.name == n).count();
    let slots_scalar = props
        .iter()
        .filter(|p| ["x", "y", "z", "nx", "ny", "nz"].contains(&p.name))
        .all(|p| p.list.is_none());
    let xyz = ["x", "y", "z"].iter().all(|n| slot_count(n) == 1);
    let normals: Vec<usize> = ["nx", "ny", "nz"].iter().map(|n| slot_count(n)).collect();
    let normals_ok = normals.iter().all(|&c| c == 0) || normals.iter().all(|&c| c == 1);
    types_ok && slots_scalar && xyz && normals_ok
}

fn encode(value: u64, size: usize, big_endian: bool) -> Vec<u8> {
    let bytes = value.to_le_bytes();
    let mut out: Vec<u8> = bytes.iter().take(size).copied().collect();
    if big_endian {
        out.reverse();
    }
    out
}

/// A PLY file: header, then `rows` rows of small finite values (lists of length 1).
fn ply_file(encoding: u8, count: &str, props: &[PlyProp], rows: usize) -> Vec<u8> {
    let format = match encoding {
        0 => "ascii",
        1 => "binary_little_endian",
        _ => "binary_big_endian",
    };
    let mut out = format!("ply\nformat {format} 1.0\nelement vertex {count}\n");
    for p in props {
        match p.list {
            Some(l) => out.push_str(&format!("property list {l} {} {}\n", p.scalar, p.name)),
            None => out.push_str(&format!("property {} {}\n", p.scalar, p.name)),
        }
    }
    out.push_str("end_header\n");
    let mut bytes = out.into_bytes();
    for row in 0..rows {
        for (i, p) in props.iter().enumerate() {
            let value = (row + i) % 7 + 1;
            if encoding == 0 {
                if p.list.is_some() {
                    bytes.extend_from_slice(b"1 ");
                }
                bytes.extend_from_slice(format!("{value} ").as_bytes());
                continue;
            }
            let big_endian = encoding == 2;
            if let Some(l) = p.list {
                bytes.extend(encode(1, ply_size(l).unwrap_or(1), big_endian));
            }
            let size = ply_size(p.scalar).unwrap_or(1);
            let raw = match size {
                4 if is_float(p.scalar) => u64::from((value as f32).to_bits()),
                8 if is_float(p.scalar) => (value as f64).to_bits(),
                _ => value as u64,
            };
            bytes.extend(encode(raw, size, big_endian));
        }
        if encoding == 0 {
            bytes.push(b'\n');
        }
    }
    bytes
}

/// A PCD field: name, (TYPE, SIZE), COUNT.
type PcdField = (&'static str, (&'static str, i32), String);

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 512,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn ply_headers_and_counts(
        encoding in 0u8..3,
        count in count_text(),
        props in ply_props(),
        rows in 0usize..8,
        cut in prop::option::weighted(0.3, any::<prop::sample::Index>()),
    ) {
        let mut bytes = ply_file(encoding, &count, &props, rows);
        if let Some(cut) = cut {
            bytes.truncate(cut.index(bytes.len() + 1));
        }
        let result = read_both(&bytes, InputFormat::Ply);
        let consistent = count.parse::<usize>() == Ok(rows) && ply_header_valid(&props);
        if cut.is_none() && consistent {
            prop_assert_eq!(&result, &Ok(rows));
        }
        if count.parse::<u64>().is_ok_and(|c| c > rows as u64) {
            prop_assert!(result.is_err(), "more vertices declared than written");
        }
    }

    #[test]
    fn ply_random_bodies(
        encoding in 1u8..3,
        count in 0u64..64,
        props in ply_props(),
        body in prop::collection::vec(any::<u8>(), 0..256),
    ) {
        let mut bytes = ply_file(encoding, &count.to_string(), &props, 0);
        bytes.extend_from_slice(&body);
        let _ = read_both(&bytes, InputFormat::Ply);
    }

    #[test]
    fn pcd_headers_and_counts(
        fields in prop::collection::vec(
            (
                prop::sample::select(vec!["x", "y", "z", "normal_x", "normal_y", "normal_z", "rgb"]),
                prop::sample::select(vec![("F", 4), ("F", 8), ("U", 1), ("I", 2), ("U", 4), ("I", 8), ("F", 2), ("X", 4)]),
                prop_oneof![4 => Just("1".to_string()), 1 => count_text()],
            ),
            0..7,
        ),
        standard in any::<bool>(),
        width in count_text(),
        points in prop::option::of(count_text()),
        data in prop::sample::select(vec!["ascii", "binary", "binary_compressed", "bogus"]),
        rows in 0usize..6,
        body in prop::collection::vec(any::<u8>(), 0..128),
        cut in prop::option::weighted(0.3, any::<prop::sample::Index>()),
    ) {
        let mut fields = fields;
        if standard {
            for name in ["z", "y", "x"] {
                fields.insert(0, (name, ("F", 4), "1".to_string()));
            }
        }
        let column = |f: fn(&PcdField) -> String| {
            fields.iter().map(f).collect::<Vec<_>>().join(" ")
        };
        let mut text = format!(
            "# .PCD v0.7\nVERSION 0.7\nFIELDS {}\nSIZE {}\nTYPE {}\nCOUNT {}\nWIDTH {width}\nHEIGHT 1\n",
            column(|f| f.0.to_string()),
            column(|f| f.1.1.to_string()),
            column(|f| f.1.0.to_string()),
            column(|f| f.2.clone()),
        );
        if let Some(points) = &points {
            text.push_str(&format!("POINTS {points}\n"));
        }
        text.push_str(&format!("DATA {data}\n"));
        if data == "ascii" {
            for row in 0..rows {
                let values: Vec<String> = (0..fields.len()).map(|i| ((row + i) % 5).to_string()).collect();
                text.push_str(&values.join(" "));
                text.push('\n');
            }
        }
        let mut bytes = text.into_bytes();
        if data != "ascii" {
            bytes.extend_from_slice(&body);
        }
        if let Some(cut) = cut {
            bytes.truncate(cut.index(bytes.len() + 1));
        }
        let _ = read_both(&bytes, InputFormat::Pcd);
    }

    #[test]
    fn text_rows(
        rows in prop::collection::vec(
            prop::collection::vec(
                prop_oneof![
                    6 => (-1e6f64..1e6).prop_map(|v| v.to_string()),
                    1 => prop::sample::select(vec!["nan", "inf", "-inf", "x", "1e400", "", "1,5", "#"]).prop_map(str::to_string),
                ],
                0..8,
            ),
            0..10,
        ),
        separator in prop::sample::select(vec![" ", ",", ";", "\t", ", "]),
        format in prop::sample::select(vec![InputFormat::Xyz, InputFormat::Obj]),
    ) {
        let mut text = String::new();
        for row in &rows {
            if format == InputFormat::Obj {
                text.push_str("v ");
            }
            text.push_str(&row.join(separator));
            text.push('\n');
        }
        let _ = read_both(text.as_bytes(), format);
    }
}

#[test]
fn absurd_counts_fail_fast_in_small_inputs() {
    let ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0\0\0\0\0\0\0\0\0";
    let pcd = b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000000000000000\nDATA binary\n\0\0\0\0\0\0\0\0\0\0\0\0";
    for (bytes, format) in [(&ply[..], InputFormat::Ply), (&pcd[..], InputFormat::Pcd)] {
        let started = std::time::Instant::now();
        for len in [Some(bytes.len() as u64), None] {
            let err = read_cloud_from(bytes, format, len).unwrap_err().to_string();
            assert!(err.contains("byte") || err.contains("line"), "{err}");
        }
        assert!(started.elapsed().as_secs_f64() < 1.0);
    }
}
