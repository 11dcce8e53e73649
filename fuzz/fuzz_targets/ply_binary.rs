//! Fuzzes the binary PLY bodies: an input starting with `ply` is read as it is; any other
//! input is a body put behind one of a few fixed binary headers (chosen by its first byte),
//! so that most executions reach the binary decoding instead of failing in the header.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mls_core::InputFormat;

const HEADERS: [&str; 4] = [
    "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n\
     property float y\nproperty float z\nend_header\n",
    "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty double x\n\
     property double y\nproperty double z\nproperty float nx\nproperty float ny\n\
     property float nz\nend_header\n",
    "ply\nformat binary_little_endian 1.0\nelement camera 1\nproperty list uchar int ids\n\
     element vertex 2\nproperty uchar red\nproperty short x\nproperty int y\n\
     property ushort z\nproperty list int float extra\nend_header\n",
    "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty int8 x\n\
     property uint32 y\nproperty float64 z\nelement face 1\n\
     property list uchar int vertex_indices\nend_header\n",
];

fuzz_target!(|data: &[u8]| {
    if data.starts_with(b"ply") {
        mlsslice_fuzz::read_both(data, InputFormat::Ply);
        return;
    }
    let Some((&pick, body)) = data.split_first() else {
        return;
    };
    let header = HEADERS[usize::from(pick) % HEADERS.len()];
    let mut input = header.as_bytes().to_vec();
    input.extend_from_slice(body);
    mlsslice_fuzz::read_both(&input, InputFormat::Ply);
});
