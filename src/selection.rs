//! Order-keeping selection of the points that pass a test, in two parallel
//! passes: count per work unit, then write each unit's survivors straight into
//! its slot of the exact-size output.

use nalgebra::{Point3, Vector3};

use crate::cloud::{PointCloud, first_non_finite, is_finite};
use crate::error::Result;
use crate::parallel;

/// The sorted indices of the points for which `keep` holds.
///
/// # Errors
/// [`Error::NonFinitePoint`](crate::Error::NonFinitePoint) for the first NaN or
/// infinite position, found in the counting pass.
pub(crate) fn kept_indices<F>(positions: &[Point3<f32>], keep: F) -> Result<Vec<usize>>
where
    F: Fn(&Point3<f32>) -> bool + Sync + Send,
{
    let counts = count_kept(positions, &keep)?;
    Ok(write_kept(positions, &counts, &keep, 0, |index| index))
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
    let counts = count_kept(positions, &keep)?;
    let kept_positions = write_kept(positions, &counts, &keep, Point3::origin(), |index| {
        positions[index]
    });
    let normals = cloud.normals().map(|normals| {
        write_kept(positions, &counts, &keep, Vector3::zeros(), |index| {
            normals[index]
        })
    });
    let colors = cloud
        .colors()
        .map(|colors| write_kept(positions, &counts, &keep, [0; 3], |index| colors[index]));
    PointCloud::from_parts(kept_positions, normals, colors)
}

/// Pass 1: the number of kept points in each work unit.
fn count_kept<F>(positions: &[Point3<f32>], keep: &F) -> Result<Vec<usize>>
where
    F: Fn(&Point3<f32>) -> bool + Sync + Send,
{
    let results = parallel::map_chunks(positions, |chunk_index, chunk| {
        let start = chunk_index * parallel::CHUNK_LEN;
        let mut count = 0usize;
        for (offset, point) in chunk.iter().enumerate() {
            if !is_finite(point) {
                return Err(start + offset);
            }
            count += usize::from(keep(point));
        }
        Ok(count)
    });
    first_non_finite(positions, results)
}

/// Pass 2: `value(index)` of every kept point, written into its final slot.
fn write_kept<T, F, V>(positions: &[Point3<f32>], counts: &[usize], keep: &F, blank: T, value: V) -> Vec<T>
where
    T: Copy + Send + Sync,
    F: Fn(&Point3<f32>) -> bool + Sync + Send,
    V: Fn(usize) -> T + Sync + Send,
{
    let mut out = vec![blank; counts.iter().sum()];
    let parts = parallel::split_by_lengths(&mut out, counts);
    parallel::map_parts(parts, |chunk_index, part: &mut [T]| {
        let start = chunk_index * parallel::CHUNK_LEN;
        let end = (start + parallel::CHUNK_LEN).min(positions.len());
        let kept = (start..end).filter(|&index| keep(&positions[index]));
        for (slot, index) in part.iter_mut().zip(kept) {
            *slot = value(index);
        }
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn selection_spans_many_work_units() {
        let n = parallel::CHUNK_LEN * 3 + 17;
        let positions: Vec<_> = (0..n).map(|i| Point3::new(i as f32, 0.0, 0.0)).collect();
        let kept = kept_indices(&positions, |p| (p.x as usize) % 3 == 0).unwrap();
        assert_eq!(kept, (0..n).filter(|i| i % 3 == 0).collect::<Vec<_>>());
    }
}
