//! Budgets checked before allocating: how many points and how many bytes an input or an
//! option may ask for.
//!
//! Every count that comes from outside (a header's `element vertex N`, a PCD's `POINTS`, a
//! `synth:SHAPE:N` spec, the scans of a `.conf`, a neighbour count) is checked against
//! [`Limits`] *before* the memory it implies is allocated; an excess is an
//! [`MlsError::OverLimit`] naming the input, the amount asked and the limit. The defaults
//! ([`Limits::default`]) follow the machine: half its physical memory.

use crate::error::{LimitKind, MlsError, Result};

/// How many points and bytes inputs and options may ask for. Plain data; see the module
/// docs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub struct Limits {
    /// Most points a cloud may have (read, merged from scans or generated).
    /// Default: [`Limits::DEFAULT_MAX_POINTS`].
    pub max_points: u64,
    /// Most bytes one allocation driven by the input may take (a cloud's points, a
    /// decompressed block, a neighbour graph). Default: half the machine's physical memory
    /// ([`Limits::machine_memory`]), or [`Limits::FALLBACK_MAX_MEMORY`] when it cannot be
    /// read.
    pub max_memory: u64,
}

impl Limits {
    /// Parses a memory size as `--max-memory` takes it: bytes, or a number with K, M, G or
    /// T (powers of 1024; `B`/`iB` may follow: `512M`, `8GiB`). `None` for anything else,
    /// zero, or a negative size.
    #[must_use]
    pub fn parse_memory(text: &str) -> Option<u64> {
        let t = text.trim();
        let (number, unit) = match t.find(|c: char| c.is_ascii_alphabetic()) {
            Some(i) => (&t[..i], t[i..].to_ascii_uppercase()),
            None => (t, String::new()),
        };
        let scale: u64 = match unit.trim_end_matches("IB").trim_end_matches('B') {
            "" => 1,
            "K" => 1 << 10,
            "M" => 1 << 20,
            "G" => 1 << 30,
            "T" => 1 << 40,
            _ => return None,
        };
        let value: f64 = number.trim().parse().ok()?;
        if !(value.is_finite() && value > 0.0) {
            return None;
        }
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            clippy::cast_precision_loss,
            reason = "a positive size, saturated"
        )]
        Some((value * scale as f64).min(u64::MAX as f64) as u64)
    }

    /// Default point limit: 2·10⁸ points, about 20 GB at the whole pipeline's ~100 bytes per
    /// point.
    pub const DEFAULT_MAX_POINTS: u64 = 200_000_000;
    /// Memory limit when the machine's memory is unknown: 8 GiB.
    pub const FALLBACK_MAX_MEMORY: u64 = 8 << 30;
    /// Bytes the whole pipeline needs per point, roughly (the cloud, its index, normals,
    /// weights and samples): for estimates before a surface is built.
    pub const BYTES_PER_POINT: u64 = 100;
    /// No limit at all (for tests and callers that bound their inputs themselves).
    pub const UNLIMITED: Self = Self {
        max_points: u64::MAX,
        max_memory: u64::MAX,
    };

    /// Limits of `max_points` points and `max_memory` bytes.
    #[must_use]
    pub const fn new(max_points: u64, max_memory: u64) -> Self {
        Self {
            max_points,
            max_memory,
        }
    }

    /// Sets the point limit.
    #[must_use]
    pub const fn with_max_points(mut self, max_points: u64) -> Self {
        self.max_points = max_points;
        self
    }

    /// Sets the memory limit, in bytes.
    #[must_use]
    pub const fn with_max_memory(mut self, max_memory: u64) -> Self {
        self.max_memory = max_memory;
        self
    }

    /// The machine's physical memory in bytes (`MemTotal` of `/proc/meminfo` on Linux);
    /// `None` elsewhere or when it cannot be read.
    #[must_use]
    pub fn machine_memory() -> Option<u64> {
        let text = std::fs::read_to_string("/proc/meminfo").ok()?;
        parse_mem_total(&text)
    }

    /// Checks `asked` points against [`Limits::max_points`], and `asked × bytes_per_point`
    /// against [`Limits::max_memory`]. `subject` names the file or spec (empty when the
    /// caller wraps the error with the file's name), `what` what asks ("the header
    /// declares").
    ///
    /// # Errors
    /// [`MlsError::OverLimit`] for the first limit exceeded.
    pub fn check_points(
        &self,
        subject: &str,
        what: &str,
        asked: u64,
        bytes_per_point: u64,
    ) -> Result<()> {
        if asked > self.max_points {
            return Err(over(
                subject,
                what,
                LimitKind::Points,
                asked,
                self.max_points,
            ));
        }
        self.check_memory(subject, what, asked.saturating_mul(bytes_per_point))
    }

    /// Checks `bytes` against [`Limits::max_memory`] (see [`Limits::check_points`]).
    ///
    /// # Errors
    /// [`MlsError::OverLimit`] when `bytes` exceeds the limit.
    pub fn check_memory(&self, subject: &str, what: &str, bytes: u64) -> Result<()> {
        if bytes > self.max_memory {
            return Err(over(
                subject,
                what,
                LimitKind::Memory,
                bytes,
                self.max_memory,
            ));
        }
        Ok(())
    }
}

impl Default for Limits {
    /// [`Limits::DEFAULT_MAX_POINTS`] and half the machine's memory.
    fn default() -> Self {
        Self {
            max_points: Self::DEFAULT_MAX_POINTS,
            max_memory: Self::machine_memory().map_or(Self::FALLBACK_MAX_MEMORY, |m| m / 2),
        }
    }
}

fn over(subject: &str, what: &str, kind: LimitKind, asked: u64, allowed: u64) -> MlsError {
    MlsError::OverLimit {
        subject: subject.to_string(),
        what: what.to_string(),
        kind,
        asked,
        allowed,
    }
}

/// `MemTotal:  16318712 kB` → bytes.
fn parse_mem_total(meminfo: &str) -> Option<u64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemTotal:"))?;
    let mut tokens = line.split_ascii_whitespace().skip(1);
    let value: u64 = tokens.next()?.parse().ok()?;
    let unit = match tokens.next() {
        Some("kB") => 1024,
        None => 1,
        Some(_) => return None,
    };
    value.checked_mul(unit).filter(|&b| b > 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memory_sizes_are_parsed() {
        assert_eq!(Limits::parse_memory("4096"), Some(4096));
        assert_eq!(Limits::parse_memory("512M"), Some(512 << 20));
        assert_eq!(Limits::parse_memory(" 8GiB "), Some(8 << 30));
        assert_eq!(Limits::parse_memory("1.5k"), Some(1536));
        for bad in ["", "0", "-1G", "12Q", "nanG", "G"] {
            assert_eq!(Limits::parse_memory(bad), None, "{bad:?}");
        }
    }

    #[test]
    fn meminfo_is_parsed() {
        let text = "MemFree: 10 kB\nMemTotal:       16318712 kB\n";
        assert_eq!(parse_mem_total(text), Some(16_318_712 * 1024));
        assert_eq!(parse_mem_total("MemTotal: lots"), None);
        assert_eq!(parse_mem_total(""), None);
        // The default follows the machine (on Linux), and is never zero.
        let d = Limits::default();
        assert!(d.max_memory > 0);
        if let Some(m) = Limits::machine_memory() {
            assert_eq!(d.max_memory, m / 2);
        }
    }

    #[test]
    fn over_limit_errors_name_subject_amounts_and_flag() {
        let limits = Limits::new(1000, 1 << 20);
        assert!(limits.check_points("x.ply", "declares", 1000, 24).is_ok());
        let m = limits
            .check_points("x.ply", "the header declares", 1001, 24)
            .unwrap_err()
            .to_string();
        assert!(
            m.starts_with("x.ply: the header declares 1001 points"),
            "{m}"
        );
        assert!(
            m.contains("limit of 1000 points") && m.contains("--max-points"),
            "{m}"
        );
        let m = limits
            .check_points("", "the header declares", 1000, 1 << 20)
            .unwrap_err()
            .to_string();
        assert!(m.starts_with("the header declares 1000 MiB"), "{m}");
        assert!(
            m.contains("1.00 MiB (1048576 bytes)") && m.contains("--max-memory"),
            "{m}"
        );
        // No overflow on absurd products.
        assert!(
            Limits::new(u64::MAX, 1)
                .check_points("", "", u64::MAX, u64::MAX)
                .is_err()
        );
        assert!(Limits::UNLIMITED.check_points("", "", u64::MAX, 1).is_ok());
    }
}
