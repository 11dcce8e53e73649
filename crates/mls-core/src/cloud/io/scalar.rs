//! Binary scalar types shared by PLY and PCD, decoded without panics.

/// A fixed-size binary number type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    I64,
    U64,
    F32,
    F64,
}

/// The first `N` bytes of `bytes` as an array.
fn array<const N: usize>(bytes: &[u8]) -> Option<[u8; N]> {
    bytes.get(..N)?.try_into().ok()
}

macro_rules! decode_as {
    ($t:ty, $bytes:expr, $big:expr) => {{
        let a = array::<{ size_of::<$t>() }>($bytes)?;
        if $big {
            <$t>::from_be_bytes(a)
        } else {
            <$t>::from_le_bytes(a)
        }
    }};
}

impl Scalar {
    /// A PLY type name (`char`…`double` and the `int8`…`float64` aliases).
    pub(super) fn from_ply_name(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Self::I8,
            "uchar" | "uint8" => Self::U8,
            "short" | "int16" => Self::I16,
            "ushort" | "uint16" => Self::U16,
            "int" | "int32" => Self::I32,
            "uint" | "uint32" => Self::U32,
            "float" | "float32" => Self::F32,
            "double" | "float64" => Self::F64,
            _ => return None,
        })
    }

    /// A PCD `TYPE` letter with its `SIZE`.
    pub(super) fn from_pcd(kind: &str, size: usize) -> Option<Self> {
        Some(match (kind, size) {
            ("I", 1) => Self::I8,
            ("U", 1) => Self::U8,
            ("I", 2) => Self::I16,
            ("U", 2) => Self::U16,
            ("I", 4) => Self::I32,
            ("U", 4) => Self::U32,
            ("I", 8) => Self::I64,
            ("U", 8) => Self::U64,
            ("F", 4) => Self::F32,
            ("F", 8) => Self::F64,
            _ => return None,
        })
    }

    /// Size in bytes.
    pub(super) fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::I64 | Self::U64 | Self::F64 => 8,
        }
    }

    /// Whether the type is an integer type (usable as a PLY list length).
    pub(super) fn is_integer(self) -> bool {
        !matches!(self, Self::F32 | Self::F64)
    }

    /// Decodes the value at the start of `bytes`; `None` when `bytes` is too short.
    #[allow(clippy::cast_precision_loss, reason = "64-bit integers as coordinates")]
    pub(super) fn decode(self, bytes: &[u8], big_endian: bool) -> Option<f64> {
        Some(match self {
            Self::I8 => f64::from(decode_as!(i8, bytes, big_endian)),
            Self::U8 => f64::from(decode_as!(u8, bytes, big_endian)),
            Self::I16 => f64::from(decode_as!(i16, bytes, big_endian)),
            Self::U16 => f64::from(decode_as!(u16, bytes, big_endian)),
            Self::I32 => f64::from(decode_as!(i32, bytes, big_endian)),
            Self::U32 => f64::from(decode_as!(u32, bytes, big_endian)),
            Self::I64 => decode_as!(i64, bytes, big_endian) as f64,
            Self::U64 => decode_as!(u64, bytes, big_endian) as f64,
            Self::F32 => f64::from(decode_as!(f32, bytes, big_endian)),
            Self::F64 => decode_as!(f64, bytes, big_endian),
        })
    }

    /// Decodes a list length: `None` when `bytes` is too short, `Some(Err(v))` when the
    /// value `v` is negative or the type is not an integer type.
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "checked non-negative integer of at most 32 bits (PLY list lengths)"
    )]
    pub(super) fn decode_count(self, bytes: &[u8], big_endian: bool) -> Option<Result<u64, f64>> {
        if self == Self::U64 {
            return Some(Ok(decode_as!(u64, bytes, big_endian)));
        }
        let value = self.decode(bytes, big_endian)?;
        if !self.is_integer() || value < 0.0 {
            return Some(Err(value));
        }
        Some(Ok(value as u64))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_both_endians() {
        assert_eq!(Scalar::I16.decode(&[0xff, 0xfe], false), Some(-257.0));
        assert_eq!(Scalar::I16.decode(&[0xff, 0xfe], true), Some(-2.0));
        assert_eq!(Scalar::F32.decode(&1.5f32.to_be_bytes(), true), Some(1.5));
        assert_eq!(Scalar::F64.decode(&[0; 7], false), None);
        assert_eq!(Scalar::U8.decode_count(&[7], false), Some(Ok(7)));
        assert_eq!(Scalar::I8.decode_count(&[0xff], false), Some(Err(-1.0)));
        assert_eq!(Scalar::I32.decode_count(&[1, 0], false), None);
        assert_eq!(Scalar::from_ply_name("float64"), Some(Scalar::F64));
        assert_eq!(Scalar::from_pcd("F", 2), None);
    }
}
