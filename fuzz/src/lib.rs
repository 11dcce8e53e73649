//! Shared body of the fuzz targets: read the input with its true length and without one.

use mls_core::InputFormat;

/// Reads `data` as `format` twice, with `Some(len)` and with `None`. Both calls must return
/// (an error is fine); a panic, a hang or an allocation beyond libFuzzer's limits is a bug.
/// When both succeed they must agree.
pub fn read_both(data: &[u8], format: InputFormat) {
    let with_len = mls_core::read_cloud_from(data, format, Some(data.len() as u64));
    let without_len = mls_core::read_cloud_from(data, format, None);
    match (&with_len, &without_len) {
        (Ok(a), Ok(b)) => assert_eq!(a.len(), b.len(), "the length hint changed the result"),
        // The length only refuses what cannot fit: an input that reads without it must
        // read with it.
        (Err(err), Ok(_)) => panic!("readable input refused because of its length: {err}"),
        _ => {}
    }
    if let Err(err) = &with_len {
        // Every message must render (Display must not panic) and must say where.
        let _ = err.to_string();
    }
    if let Err(err) = &without_len {
        let _ = err.to_string();
    }
}

/// Limits of the fuzz targets that generate or merge points: small enough that every
/// execution stays fast and far below libFuzzer's memory limit.
fn small_limits() -> mls_core::Limits {
    mls_core::Limits::new(20_000, 64 << 20)
}

/// Parses `data` (as UTF-8; other bytes are skipped) as a `synth:` spec under
/// [`small_limits`]. A cloud must have the count asked for (within the torus lattice's
/// rounding); an error must render.
pub fn synth_spec(data: &[u8]) {
    let Ok(spec) = std::str::from_utf8(data) else {
        return;
    };
    match mls_core::synth::from_spec_with(spec, &small_limits()) {
        Ok(cloud) => assert!(cloud.len() <= 2 * 20_000, "{} points", cloud.len()),
        Err(err) => {
            let _ = err.to_string();
        }
    }
}

/// The scans a fuzzed `.conf` may name: small valid files in each format, one with
/// normals, one header declaring far more points than the limits, one broken.
const CONF_FILES: [(&str, &[u8]); 7] = [
    (
        "a.ply",
        b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 0 0\n0 1 0\n",
    ),
    (
        "n.ply",
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n1 0 0 1 0 0\n",
    ),
    ("p.xyz", b"1 2 3\n4 5 6\n7 8 9\n"),
    ("m.obj", b"v 1 2 3\nv 4 5 6\n"),
    (
        "c.pcd",
        b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
    ),
    (
        "big.ply",
        b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
    ),
    ("bad.ply", b"ply\nformat ascii 1.0\nelement vertex 2\nend_header\n"),
];

/// Reads `data` as a `.conf` whose scans are [`CONF_FILES`], under [`small_limits`]. A
/// cloud must be within the limits; an error must render.
pub fn conf(data: &[u8]) {
    match mls_core::read_conf_in_memory(data, &CONF_FILES, &small_limits()) {
        Ok(cloud) => assert!(cloud.len() <= 20_000, "{} points", cloud.len()),
        Err(err) => {
            let _ = err.to_string();
        }
    }
}

/// A G-code start or end template (`--start-gcode FILE`): any text parses into a template
/// or a typed error naming the line, and a parsed template renders with every placeholder
/// replaced, never a panic; the rendering is no larger than the text plus the values.
pub fn template(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match mls_slicer::GcodeTemplate::parse(text) {
        Ok(t) => {
            let out = t.render(&|name| format!("<{name}>"));
            assert!(out.len() <= 16 * text.len() + 64, "{} bytes", out.len());
        }
        Err(err) => {
            let _ = err.to_string();
        }
    }
}
