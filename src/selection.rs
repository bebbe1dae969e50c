//! Order-keeping selection of the points that pass a test: each work unit
//! compacts its survivors without branching into a chunk-local buffer, and
//! the buffers are joined in chunk order.

use nalgebra::Point3;

use crate::cloud::{PointCloud, first_non_finite, is_finite};
use crate::error::Result;
use crate::parallel::{self, CHUNK_LEN};

/// Survivors are staged in blocks of this many values on the stack.
const BLOCK_LEN: usize = 512;

/// The sorted indices of the points for which `keep` holds.
///
/// # Errors
/// [`Error::NonFinitePoint`](crate::Error::NonFinitePoint) for the first NaN or
/// infinite position, found in the same pass.
pub(crate) fn kept_indices<F>(positions: &[Point3<f32>], keep: F) -> Result<Vec<usize>>
where
    F: Fn(&Point3<f32>) -> bool + Sync + Send,
{
    compact(positions, &keep, 0, |index| index)
}

/// The number of points for which `keep` holds.
///
/// # Errors
/// As [`kept_indices`].
pub(crate) fn kept_count<F>(positions: &[Point3<f32>], keep: F) -> Result<usize>
where
    F: Fn(&Point3<f32>) -> bool + Sync + Send,
{
    let counts = parallel::map_chunks(positions, |chunk_index, chunk| {
        let mut count = 0;
        let mut all_finite = true;
        for point in chunk {
            all_finite &= is_finite(point);
            count += usize::from(keep(point));
        }
        if all_finite {
            Ok(count)
        } else {
            Err(chunk_index * CHUNK_LEN
                + chunk
                    .iter()
                    .position(|p| !is_finite(p))
                    .expect("a non-finite point was seen"))
        }
    });
    Ok(first_non_finite(positions, counts)?.into_iter().sum())
}

/// The points for which `keep` holds, in input order, with all attributes.
///
/// # Errors
/// As [`kept_indices`].
pub(crate) fn kept_cloud<F>(cloud: &PointCloud, keep: F) -> Result<PointCloud>
where
    F: Fn(&Point3<f32>) -> bool + Sync + Send,
{
    let positions = cloud.positions();
    let kept_positions = compact(positions, &keep, Point3::origin(), |index| positions[index])?;
    let normals = cloud
        .normals()
        .map(|normals| {
            compact(positions, &keep, nalgebra::Vector3::zeros(), |index| {
                normals[index]
            })
        })
        .transpose()?;
    let colors = cloud
        .colors()
        .map(|colors| compact(positions, &keep, [0; 3], |index| colors[index]))
        .transpose()?;
    PointCloud::from_parts(kept_positions, normals, colors)
}

/// `value(index)` of every point for which `keep` holds, in input order.
fn compact<T, F, V>(positions: &[Point3<f32>], keep: &F, blank: T, value: V) -> Result<Vec<T>>
where
    T: Copy + Send + Sync,
    F: Fn(&Point3<f32>) -> bool + Sync + Send,
    V: Fn(usize) -> T + Sync + Send,
{
    let parts = parallel::map_chunks(positions, |chunk_index, chunk| {
        let start = chunk_index * CHUNK_LEN;
        let mut kept = Vec::with_capacity(chunk.len());
        let mut block = [blank; BLOCK_LEN];
        let mut all_finite = true;
        for (block_index, points) in chunk.chunks(BLOCK_LEN).enumerate() {
            let block_start = start + block_index * BLOCK_LEN;
            let mut filled = 0;
            for (offset, point) in points.iter().enumerate() {
                all_finite &= is_finite(point);
                block[filled] = value(block_start + offset);
                filled += usize::from(keep(point));
            }
            kept.extend_from_slice(&block[..filled]);
        }
        if all_finite {
            Ok(kept)
        } else {
            Err(start
                + chunk
                    .iter()
                    .position(|p| !is_finite(p))
                    .expect("a non-finite point was seen"))
        }
    });
    let parts = first_non_finite(positions, parts)?;
    let mut joined = Vec::with_capacity(parts.iter().map(Vec::len).sum());
    for part in &parts {
        joined.extend_from_slice(part);
    }
    Ok(joined)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn selection_spans_many_work_units_and_blocks() {
        let n = CHUNK_LEN * 3 + BLOCK_LEN + 17;
        let positions: Vec<_> = (0..n).map(|i| Point3::new(i as f32, 0.0, 0.0)).collect();
        let kept = kept_indices(&positions, |p| (p.x as usize).is_multiple_of(3)).unwrap();
        assert_eq!(kept, (0..n).filter(|i| i % 3 == 0).collect::<Vec<_>>());
    }

    #[test]
    fn first_non_finite_point_is_found_whatever_its_block() {
        let mut positions = vec![Point3::new(1.0f32, 2.0, 3.0); CHUNK_LEN * 2];
        positions[CHUNK_LEN + BLOCK_LEN + 3].z = f32::NAN;
        positions[CHUNK_LEN + BLOCK_LEN + 9].x = f32::INFINITY;
        let error = kept_indices(&positions, |_| true).unwrap_err();
        assert!(
            matches!(error, crate::Error::NonFinitePoint { index, .. } if index == CHUNK_LEN + BLOCK_LEN + 3)
        );
    }
}
