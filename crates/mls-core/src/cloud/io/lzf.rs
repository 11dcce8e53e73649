//! LZF decompression (Marc Lehmann's liblzf format), as used by PCD `binary_compressed`.

/// The largest output-to-input ratio LZF can reach: a 3-byte back-reference expands to at
/// most 264 bytes. A declared size beyond it is a lie, refused before allocating.
pub(super) const MAX_RATIO: u64 = 88;

/// Decompresses `input`, which must expand to exactly `expected` bytes.
///
/// # Errors
/// A message saying what is wrong with the stream.
pub(super) fn decompress(input: &[u8], expected: usize) -> Result<Vec<u8>, String> {
    let mut out = Vec::with_capacity(expected);
    let mut i = 0usize;
    let overrun = || "the compressed data stops in the middle of an instruction".to_string();
    while let Some(&ctrl) = input.get(i) {
        let ctrl = usize::from(ctrl);
        i += 1;
        if ctrl < 32 {
            // A run of ctrl + 1 literal bytes.
            let n = ctrl + 1;
            let literal = input.get(i..i + n).ok_or_else(overrun)?;
            if out.len() + n > expected {
                return Err(too_long(expected));
            }
            out.extend_from_slice(literal);
            i += n;
        } else {
            // A back-reference: length in the top 3 bits (7 = one more length byte).
            let mut n = ctrl >> 5;
            if n == 7 {
                n += usize::from(*input.get(i).ok_or_else(overrun)?);
                i += 1;
            }
            n += 2;
            let low = usize::from(*input.get(i).ok_or_else(overrun)?);
            i += 1;
            let distance = ((ctrl & 0x1f) << 8) + low + 1;
            let Some(start) = out.len().checked_sub(distance) else {
                return Err(format!(
                    "a back-reference points {distance} bytes back, before the start of the data"
                ));
            };
            if out.len() + n > expected {
                return Err(too_long(expected));
            }
            // Byte by byte: the source may overlap what is being written.
            for k in start..start + n {
                let byte = *out.get(k).ok_or_else(overrun)?;
                out.push(byte);
            }
        }
    }
    if out.len() != expected {
        return Err(format!(
            "the data decompresses to {} bytes, but the header promises {expected}",
            out.len()
        ));
    }
    Ok(out)
}

fn too_long(expected: usize) -> String {
    format!("the data decompresses to more than the {expected} bytes the header promises")
}

/// A valid LZF stream of literal runs only (for tests and writers that do not compress).
#[cfg(test)]
pub(super) fn store(data: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    for chunk in data.chunks(32) {
        out.push(u8::try_from(chunk.len() - 1).unwrap());
        out.extend_from_slice(chunk);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literals_and_back_references() {
        // "abc" then a back-reference of length 6 at distance 3: "abcabcabc".
        let stream = [2, b'a', b'b', b'c', (4 << 5), 2];
        assert_eq!(decompress(&stream, 9).unwrap(), b"abcabcabc");
        // A long reference: length 7 + 10 + 2 = 19, distance 1.
        let stream = [0, b'z', (7 << 5), 10, 0];
        assert_eq!(decompress(&stream, 20).unwrap(), vec![b'z'; 20]);
        let data: Vec<u8> = (0..100).collect();
        assert_eq!(decompress(&store(&data), 100).unwrap(), data);
    }

    #[test]
    fn corrupt_streams_are_errors() {
        assert!(decompress(&[5, 1, 2], 6).is_err());
        assert!(decompress(&[(1 << 5), 9], 3).is_err());
        assert!(decompress(&[0, 1, (7 << 5)], 10).is_err());
        assert!(decompress(&[0, 1], 5).unwrap_err().contains("promises 5"));
        assert!(decompress(&[0, 1, (4 << 5), 0], 2).is_err());
    }
}
