//! Bounded line reading for the text formats and headers, and a counting byte reader for
//! binary bodies.

use std::io::{BufRead, Read};

use crate::error::{Location, MlsError, Result};

use super::stream_error;

/// The longest line a text reader accepts, in bytes (1 MiB). A longer "line" is not a
/// point cloud row; refusing it keeps memory bounded on binary garbage.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// Reads lines into one reused buffer, counting lines (1-based) and bytes.
pub(super) struct LineReader<R> {
    inner: R,
    buf: Vec<u8>,
    /// Number of the last line returned.
    line: usize,
    /// Bytes consumed so far.
    offset: u64,
    /// The current line's bytes are `buf[start..end]`.
    start: usize,
    end: usize,
    format: &'static str,
}

impl<R: BufRead> LineReader<R> {
    pub(super) fn new(inner: R, format: &'static str) -> Self {
        Self {
            inner,
            buf: Vec::with_capacity(256),
            line: 0,
            offset: 0,
            start: 0,
            end: 0,
            format,
        }
    }

    /// The next line, without its `\n` or `\r\n` (and without a leading byte order mark on
    /// line 1), with its 1-based number; `None` at the end of the input.
    pub(super) fn next_line(&mut self) -> Result<Option<(usize, &[u8])>> {
        if !self.advance()? {
            return Ok(None);
        }
        Ok(Some((self.line, self.current())))
    }

    /// The next line that is not blank (only whitespace), as [`Self::next_line`].
    pub(super) fn next_nonblank_line(&mut self) -> Result<Option<(usize, &[u8])>> {
        loop {
            if !self.advance()? {
                return Ok(None);
            }
            if !self.current().trim_ascii().is_empty() {
                return Ok(Some((self.line, self.current())));
            }
        }
    }

    /// The last line read, trimmed of its terminator.
    fn current(&self) -> &[u8] {
        self.buf.get(self.start..self.end).unwrap_or(&[])
    }

    /// Reads the next line into the buffer; `false` at the end of the input.
    fn advance(&mut self) -> Result<bool> {
        self.buf.clear();
        let limit = u64::try_from(MAX_LINE_BYTES)
            .unwrap_or(u64::MAX)
            .saturating_add(1);
        let n = (&mut self.inner)
            .take(limit)
            .read_until(b'\n', &mut self.buf)
            .map_err(stream_error)?;
        if n == 0 {
            self.start = 0;
            self.end = 0;
            return Ok(false);
        }
        self.line += 1;
        self.offset = self
            .offset
            .saturating_add(u64::try_from(n).unwrap_or(u64::MAX));
        let bytes = self.buf.as_slice();
        let mut end = bytes.len();
        if bytes.last() == Some(&b'\n') {
            end -= 1;
        } else if n > MAX_LINE_BYTES {
            return Err(MlsError::parse(
                self.format,
                Location::Line(self.line),
                format!("line is longer than {MAX_LINE_BYTES} bytes; is this a binary file?"),
            ));
        }
        if end > 0 && bytes.get(end - 1) == Some(&b'\r') {
            end -= 1;
        }
        let start = if self.line == 1 && bytes.starts_with(b"\xEF\xBB\xBF") {
            3.min(end)
        } else {
            0
        };
        self.start = start;
        self.end = end;
        Ok(true)
    }

    /// Number of the last line returned (0 before the first).
    pub(super) fn line(&self) -> usize {
        self.line
    }

    /// Bytes consumed so far: the offset of the next line.
    pub(super) fn offset(&self) -> u64 {
        self.offset
    }

    /// The underlying reader, positioned right after the last line returned.
    pub(super) fn into_inner(self) -> R {
        self.inner
    }
}

/// A line's bytes as text, or an error naming the line and the bad byte.
pub(super) fn utf8<'a>(format: &'static str, line: usize, bytes: &'a [u8]) -> Result<&'a str> {
    std::str::from_utf8(bytes).map_err(|err| {
        let at = err.valid_up_to();
        let byte = bytes.get(at).copied().unwrap_or(0);
        MlsError::parse(
            format,
            Location::Line(line),
            format!(
                "not valid UTF-8 text (byte 0x{byte:02x} at column {}); is this a binary file?",
                at + 1
            ),
        )
    })
}

/// A reader of a binary body that knows its byte offset from the start of the file.
pub(super) struct ByteReader<R> {
    inner: R,
    offset: u64,
}

impl<R: Read> ByteReader<R> {
    pub(super) fn new(inner: R, offset: u64) -> Self {
        Self { inner, offset }
    }

    /// Offset of the next byte, from the start of the file.
    pub(super) fn offset(&self) -> u64 {
        self.offset
    }

    /// Fills `buf` as far as the input allows; returns the bytes read (less than
    /// `buf.len()` only at the end of the input).
    pub(super) fn fill(&mut self, buf: &mut [u8]) -> Result<usize> {
        let mut done = 0;
        while let Some(rest) = buf.get_mut(done..) {
            if rest.is_empty() {
                break;
            }
            match self.inner.read(rest) {
                Ok(0) => break,
                Ok(n) => done += n,
                Err(err) if err.kind() == std::io::ErrorKind::Interrupted => {}
                Err(err) => return Err(stream_error(err)),
            }
        }
        self.offset = self
            .offset
            .saturating_add(u64::try_from(done).unwrap_or(u64::MAX));
        Ok(done)
    }

    /// Skips up to `n` bytes; returns the number skipped (less than `n` only at the end).
    pub(super) fn skip(&mut self, n: u64) -> Result<u64> {
        let skipped = std::io::copy(&mut (&mut self.inner).take(n), &mut std::io::sink())
            .map_err(stream_error)?;
        self.offset = self.offset.saturating_add(skipped);
        Ok(skipped)
    }

    /// Reads everything up to `n` bytes into a vector that grows only as data arrives.
    pub(super) fn read_up_to(&mut self, n: u64) -> Result<Vec<u8>> {
        let mut out = Vec::new();
        (&mut self.inner)
            .take(n)
            .read_to_end(&mut out)
            .map_err(stream_error)?;
        self.offset = self
            .offset
            .saturating_add(u64::try_from(out.len()).unwrap_or(u64::MAX));
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_numbered_and_trimmed() {
        let mut r = LineReader::new(&b"\xEF\xBB\xBFone\r\ntwo\n\nthree"[..], "XYZ");
        assert_eq!(r.next_line().unwrap(), Some((1, &b"one"[..])));
        assert_eq!(r.offset(), 8);
        assert_eq!(r.next_line().unwrap(), Some((2, &b"two"[..])));
        assert_eq!(r.next_line().unwrap(), Some((3, &b""[..])));
        assert_eq!(r.next_line().unwrap(), Some((4, &b"three"[..])));
        assert_eq!(r.next_line().unwrap(), None);
        assert_eq!(r.line(), 4);
    }

    #[test]
    fn overlong_lines_are_refused() {
        let data = vec![b'1'; MAX_LINE_BYTES + 10];
        let mut r = LineReader::new(data.as_slice(), "XYZ");
        let err = r.next_line().unwrap_err().to_string();
        assert!(
            err.contains("XYZ line 1") && err.contains("longer than"),
            "{err}"
        );
    }

    #[test]
    fn bad_utf8_names_the_column() {
        let err = utf8("OBJ", 7, b"v 1 \xff 2").unwrap_err().to_string();
        assert!(
            err.contains("OBJ line 7") && err.contains("0xff at column 5"),
            "{err}"
        );
    }

    #[test]
    fn byte_reader_counts() {
        let mut r = ByteReader::new(&[1u8, 2, 3, 4, 5][..], 100);
        let mut buf = [0u8; 2];
        assert_eq!(r.fill(&mut buf).unwrap(), 2);
        assert_eq!(r.skip(2).unwrap(), 2);
        assert_eq!(r.offset(), 104);
        assert_eq!(r.fill(&mut buf).unwrap(), 1);
        assert_eq!(r.skip(10).unwrap(), 0);
        assert_eq!(r.read_up_to(10).unwrap(), Vec::<u8>::new());
    }
}
