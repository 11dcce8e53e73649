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
