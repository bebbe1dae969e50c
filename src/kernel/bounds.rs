//! The bounding box of a cloud's positions, in one vectorised pass that also
//! checks that every coordinate is finite.

use nalgebra::Point3;

use crate::error::Result;
use crate::kernel::finite::{first_non_finite, is_finite};
use crate::kernel::parallel;
use crate::kernel::simd::{self, Kernel};

/// Coordinates per block: eight points, so that lane `i` always holds axis
/// `i % 3` and each lane keeps its own running minimum and maximum, in three
/// AVX2 registers per running value (sixteen points spilled them).
const BLOCK_LEN: usize = 24;

/// The per-axis minimum and maximum of the positions, in f64.
///
/// # Errors
/// [`Error::NonFinitePoint`](crate::Error::NonFinitePoint) for the first
/// non-finite position.
pub(crate) fn bounding_box(positions: &[Point3<f32>]) -> Result<([f64; 3], [f64; 3])> {
    let boxes = parallel::map_chunks(positions, |chunk_index, chunk| {
        let coordinates: &[f32] = bytemuck::cast_slice(chunk);
        simd::dispatch(ChunkBounds { coordinates }).ok_or_else(|| {
            let offset = chunk.iter().position(|point| !is_finite(point));
            chunk_index * parallel::CHUNK_LEN + offset.expect("a chunk reported a non-finite coordinate")
        })
    });
    let boxes = first_non_finite(positions, boxes)?;
    let low = [0, 1, 2].map(|axis| f64::from(boxes.iter().map(|b| b.0[axis]).fold(f32::INFINITY, f32::min)));
    let high =
        [0, 1, 2].map(|axis| f64::from(boxes.iter().map(|b| b.1[axis]).fold(f32::NEG_INFINITY, f32::max)));
    Ok((low, high))
}

/// The bits of an f32 but its sign.
const MAGNITUDE: u32 = 0x7fff_ffff;

/// The exponent bits of an f32, all set in infinities and NaNs.
const EXPONENT: u32 = 0x7f80_0000;

/// The per-axis bounds of a run of `x, y, z` coordinates, or `None` when one
/// of them is not finite.
struct ChunkBounds<'a> {
    coordinates: &'a [f32],
}

impl Kernel for ChunkBounds<'_> {
    type Output = Option<([f32; 3], [f32; 3])>;

    #[inline(always)]
    fn run(self) -> Self::Output {
        let mut low = [f32::INFINITY; BLOCK_LEN];
        let mut high = [f32::NEG_INFINITY; BLOCK_LEN];
        // `f32::min` and `max` (not a comparison and select, which compiled
        // to masked stores to memory, far slower), and the largest magnitude's
        // bits per lane: a coordinate is not finite exactly when its
        // magnitude's bits reach the exponent mask.
        let mut magnitude = [0u32; BLOCK_LEN];
        let (blocks, tail) = self.coordinates.as_chunks::<BLOCK_LEN>();
        for block in blocks {
            for lane in 0..BLOCK_LEN {
                let value = block[lane];
                low[lane] = low[lane].min(value);
                high[lane] = high[lane].max(value);
                magnitude[lane] = magnitude[lane].max(value.to_bits() & MAGNITUDE);
            }
        }
        for (lane, &value) in tail.iter().enumerate() {
            low[lane] = low[lane].min(value);
            high[lane] = high[lane].max(value);
            magnitude[lane] = magnitude[lane].max(value.to_bits() & MAGNITUDE);
        }
        if magnitude.iter().any(|&bits| bits >= EXPONENT) {
            return None;
        }
        let axis_bounds = |lanes: &[f32; BLOCK_LEN], pick: fn(f32, f32) -> f32| {
            [0, 1, 2].map(|axis| {
                lanes
                    .iter()
                    .skip(axis)
                    .step_by(3)
                    .copied()
                    .reduce(pick)
                    .expect("lanes")
            })
        };
        Some((axis_bounds(&low, f32::min), axis_bounds(&high, f32::max)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    #[test]
    fn bounds_cover_every_block_and_tail_point() {
        for len in [1, 15, 16, 17, parallel::CHUNK_LEN + 21] {
            let positions: Vec<Point3<f32>> = (0..len)
                .map(|i| {
                    let t = i as f32;
                    Point3::new(t.sin() * 10.0, -t, t * 0.5 - 3.0)
                })
                .collect();
            let (low, high) = bounding_box(&positions).unwrap();
            for axis in 0..3 {
                let values = positions.iter().map(|p| f64::from(p[axis]));
                assert_eq!(
                    low[axis],
                    values.clone().fold(f64::INFINITY, f64::min),
                    "len {len} axis {axis}"
                );
                assert_eq!(
                    high[axis],
                    values.fold(f64::NEG_INFINITY, f64::max),
                    "len {len} axis {axis}"
                );
            }
        }
    }

    #[test]
    fn the_first_non_finite_point_is_named() {
        let mut positions = vec![Point3::new(1.0f32, 2.0, 3.0); parallel::CHUNK_LEN * 2 + 40];
        positions[parallel::CHUNK_LEN * 2 + 33].y = f32::NAN;
        positions[parallel::CHUNK_LEN + 5].z = f32::NEG_INFINITY;
        match bounding_box(&positions) {
            Err(Error::NonFinitePoint { index, .. }) => assert_eq!(index, parallel::CHUNK_LEN + 5),
            other => panic!("{other:?}"),
        }
    }
}
