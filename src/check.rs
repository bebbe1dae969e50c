//! The checks of parameters that several skills share, each failing with an
//! error that names the SDK parameter and carries the value given.

use crate::error::{Error, Result};

/// `value` must be finite and `> 0`.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::parameter(
            name,
            format!("must be finite and > 0, got {value}"),
        ))
    }
}

/// `value` must be finite and `>= 0`.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Error::parameter(
            name,
            format!("must be finite and >= 0, got {value}"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_are_as_named_and_the_message_carries_the_value() {
        assert!(positive("voxel_size", 1e-300).is_ok());
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let error = positive("voxel_size", bad).unwrap_err().to_string();
            assert_eq!(error, format!("voxel_size must be finite and > 0, got {bad}"));
        }
        assert!(non_negative("sigma", 0.0).is_ok());
        assert!(non_negative("sigma", -0.5).is_err());
        assert!(non_negative("sigma", f64::NAN).is_err());
    }
}
