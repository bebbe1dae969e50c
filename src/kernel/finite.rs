//! Finiteness of positions, tested branch-free inside the kernels, and the
//! error naming the first non-finite one.

use nalgebra::{Point3, Vector3};

use crate::error::{Error, Result};

/// Whether all three coordinates are finite. Branch-free, from the exponent
/// bits, so that it vectorises inside the kernels (a chain of
/// `f32::is_finite` joined by `&&` does not).
#[inline(always)]
pub(crate) fn is_finite(point: &Point3<f32>) -> bool {
    !(is_non_finite(point.x) | is_non_finite(point.y) | is_non_finite(point.z))
}

/// Whether `value` is NaN or infinite: all its exponent bits are set.
#[inline(always)]
pub(crate) fn is_non_finite(value: f32) -> bool {
    const EXPONENT: u32 = 0x7f80_0000;
    value.to_bits() & EXPONENT == EXPONENT
}

/// The error for the first non-finite position, given per-chunk results in
/// chunk order whose `Err` holds the index of a chunk's first non-finite point.
pub(crate) fn first_non_finite<R>(
    positions: &[Point3<f32>],
    results: Vec<std::result::Result<R, usize>>,
) -> Result<Vec<R>> {
    results
        .into_iter()
        .map(|result| result.map_err(|index| non_finite_error(positions, index)))
        .collect()
}

/// The error for the non-finite position at `index`.
pub(crate) fn non_finite_error(positions: &[Point3<f32>], index: usize) -> Error {
    Error::NonFinitePoint {
        index,
        position: positions[index].into(),
    }
}

/// Every given normal must be finite: a NaN would spread through every
/// result that reads it. The error names the cloud parameter `name`.
pub(crate) fn check_finite_normals(name: &'static str, normals: &[Vector3<f32>]) -> Result<()> {
    match normals
        .iter()
        .position(|normal| !normal.iter().all(|c| c.is_finite()))
    {
        Some(index) => Err(Error::parameter(
            name,
            format!("normal {index} is not finite: {:?}", normals[index].as_slice()),
        )),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_test_matches_the_standard_library() {
        for value in [
            0.0,
            -0.0,
            1.0,
            f32::MAX,
            f32::MIN_POSITIVE,
            1e-45,
            f32::NAN,
            f32::INFINITY,
        ] {
            assert_eq!(is_non_finite(value), !value.is_finite(), "{value}");
            assert_eq!(is_non_finite(-value), !value.is_finite(), "{value}");
        }
    }
}
