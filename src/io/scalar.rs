//! PLY scalar types: sizes, binary decoding and ascii token parsing.

use ply_rs_bw::ply::ScalarType;

/// A PLY scalar type (both spellings map here: `char`/`int8`, ..., `double`/`float64`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl From<ScalarType> for Scalar {
    fn from(scalar: ScalarType) -> Self {
        match scalar {
            ScalarType::Char => Scalar::I8,
            ScalarType::UChar => Scalar::U8,
            ScalarType::Short => Scalar::I16,
            ScalarType::UShort => Scalar::U16,
            ScalarType::Int => Scalar::I32,
            ScalarType::UInt => Scalar::U32,
            ScalarType::Float => Scalar::F32,
            ScalarType::Double => Scalar::F64,
        }
    }
}

impl Scalar {
    /// Bytes of one binary value.
    pub(crate) fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    /// Whether the type is an integer type.
    pub(crate) fn is_integer(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }

    /// The type's name as PLY spells it.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Scalar::I8 => "char",
            Scalar::U8 => "uchar",
            Scalar::I16 => "short",
            Scalar::U16 => "ushort",
            Scalar::I32 => "int",
            Scalar::U32 => "uint",
            Scalar::F32 => "float",
            Scalar::F64 => "double",
        }
    }

    /// Decodes one binary value (exactly `self.size()` bytes) as f64, which
    /// holds every PLY scalar exactly.
    #[inline]
    pub(crate) fn decode(self, bytes: &[u8], big_endian: bool) -> f64 {
        macro_rules! read {
            ($t:ty) => {{
                let raw = bytes
                    .try_into()
                    .expect("caller passes exactly size() bytes");
                f64::from(if big_endian {
                    <$t>::from_be_bytes(raw)
                } else {
                    <$t>::from_le_bytes(raw)
                })
            }};
        }
        match self {
            Scalar::I8 => f64::from(bytes[0] as i8),
            Scalar::U8 => f64::from(bytes[0]),
            Scalar::I16 => read!(i16),
            Scalar::U16 => read!(u16),
            Scalar::I32 => read!(i32),
            Scalar::U32 => read!(u32),
            Scalar::F32 => read!(f32),
            Scalar::F64 => read!(f64),
        }
    }

    /// Parses one ascii token as a value of this type, widened to f64.
    /// Integers must be integers in the type's range; floats may be written
    /// `nan`, `inf` or `-inf`. Float tokens are rounded to the declared type
    /// once, straight from the decimal text.
    pub(crate) fn parse(self, token: &[u8]) -> Option<f64> {
        self.parse_prefix(token)
            .filter(|&(_, used)| used == token.len())
            .map(|(value, _)| value)
    }

    /// Parses the longest prefix of `text` that is a value of this type (as
    /// [`Scalar::parse`] reads a whole token): the value and the bytes used,
    /// or `None` when no prefix is a value or an integer is out of range.
    #[inline]
    pub(crate) fn parse_prefix(self, text: &[u8]) -> Option<(f64, usize)> {
        let integer = |low: i64, high: i64| {
            parse_integer_prefix(text)
                .filter(|(v, _)| (low..=high).contains(v))
                .map(|(v, used)| (v as f64, used))
        };
        match self {
            Scalar::I8 => integer(i8::MIN.into(), i8::MAX.into()),
            Scalar::U8 => integer(0, u8::MAX.into()),
            Scalar::I16 => integer(i16::MIN.into(), i16::MAX.into()),
            Scalar::U16 => integer(0, u16::MAX.into()),
            Scalar::I32 => integer(i32::MIN.into(), i32::MAX.into()),
            Scalar::U32 => integer(0, u32::MAX.into()),
            Scalar::F32 => fast_float2::parse_partial::<f32, _>(text)
                .ok()
                .map(|(v, used)| (f64::from(v), used)),
            Scalar::F64 => fast_float2::parse_partial::<f64, _>(text).ok(),
        }
    }
}

/// The decimal integer (optional sign, then digits) at the start of `text`
/// and the bytes it takes, or `None` when there is none or it does not fit
/// an `i64`.
#[inline]
fn parse_integer_prefix(text: &[u8]) -> Option<(i64, usize)> {
    let (negative, start) = match text.first()? {
        b'-' => (true, 1),
        b'+' => (false, 1),
        _ => (false, 0),
    };
    let digits = text[start..].iter().take_while(|b| b.is_ascii_digit()).count();
    if digits == 0 {
        return None;
    }
    let mut value: i64 = 0;
    for &digit in &text[start..start + digits] {
        value = value.checked_mul(10)?.checked_add(i64::from(digit - b'0'))?;
    }
    Some((if negative { -value } else { value }, start + digits))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_both_byte_orders() {
        assert_eq!(Scalar::I16.decode(&[0xff, 0xfe], false), -257.0);
        assert_eq!(Scalar::I16.decode(&[0xff, 0xfe], true), -2.0);
        assert_eq!(Scalar::F32.decode(&1.5f32.to_be_bytes(), true), 1.5);
        assert_eq!(Scalar::U32.decode(&u32::MAX.to_le_bytes(), false), 4294967295.0);
    }

    #[test]
    fn ascii_integers_must_fit_their_type() {
        assert_eq!(Scalar::I8.parse(b"-128"), Some(-128.0));
        assert_eq!(Scalar::I8.parse(b"128"), None);
        assert_eq!(Scalar::U8.parse(b"1.0"), None);
        assert!(Scalar::F32.parse(b"nan").unwrap().is_nan());
        assert_eq!(Scalar::F64.parse(b"-inf"), Some(f64::NEG_INFINITY));
        assert_eq!(Scalar::I32.parse(b"+17"), Some(17.0));
        assert_eq!(Scalar::U32.parse(b"-0"), Some(0.0));
        assert_eq!(Scalar::U32.parse(b"-1"), None);
        assert_eq!(Scalar::I32.parse(b"-"), None);
        assert_eq!(Scalar::I32.parse(b"99999999999999999999"), None);
        assert_eq!(Scalar::F32.parse(b"1e5x"), None);
        assert_eq!(Scalar::F32.parse(b"0.1"), Some(f64::from(0.1f32)));
    }

    #[test]
    fn prefixes_stop_where_the_value_does() {
        assert_eq!(Scalar::U8.parse_prefix(b"17 3"), Some((17.0, 2)));
        assert_eq!(Scalar::I16.parse_prefix(b"-5x"), Some((-5.0, 2)));
        assert_eq!(Scalar::U8.parse_prefix(b"256 "), None);
        assert_eq!(Scalar::F32.parse_prefix(b"1.5e3\t"), Some((1500.0, 5)));
        assert_eq!(Scalar::F64.parse_prefix(b"1e"), Some((1.0, 1)));
        assert_eq!(Scalar::F64.parse_prefix(b" 1"), None);
    }
}
