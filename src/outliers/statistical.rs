//! Statistical outlier removal: the mean distance of every point to its k
//! nearest other points (see [`crate::neighbors::means`]) against the global
//! mean plus a multiple of the standard deviation of those means.

use nalgebra::Point3;

use crate::check;
use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::kernel::fill;
use crate::kernel::parallel;
use crate::neighbors::centred::Centred;
use crate::neighbors::means::{self, NeighborMeans};

/// Parameters of statistical outlier removal
/// ([`PointCloud::remove_statistical_outliers`]): both are required, so
/// [`OutlierRemoval::new`] takes them; they are checked when the removal runs.
///
/// ```
/// let params = vitreous::OutlierRemoval::new(20, 2.0);
/// assert_eq!(params.num_neighbors, 20);
/// assert_eq!(params.standard_deviation_ratio, 2.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct OutlierRemoval {
    /// The neighbour count k (the SDK's `num_neighbors`): `> 0` and below the
    /// number of points.
    pub num_neighbors: usize,
    /// The multiple of the standard deviation (the SDK's
    /// `standard_deviation_ratio`): finite and `> 0`.
    pub standard_deviation_ratio: f64,
}

impl OutlierRemoval {
    /// A point is an outlier when its mean distance to its `num_neighbors`
    /// nearest other points exceeds the mean of those means plus
    /// `standard_deviation_ratio` standard deviations.
    ///
    /// ```
    /// let params = vitreous::OutlierRemoval::new(8, 1.5);
    /// assert_eq!(params.standard_deviation_ratio, 1.5);
    /// ```
    #[must_use]
    pub fn new(num_neighbors: usize, standard_deviation_ratio: f64) -> Self {
        OutlierRemoval {
            num_neighbors,
            standard_deviation_ratio,
        }
    }
}

impl PointCloud {
    /// The indices of the points statistical outlier removal keeps, ascending
    /// (see [`Partition::from_kept`](crate::Partition::from_kept) for both sides).
    ///
    /// For each point, the mean Euclidean (not squared) distance to its
    /// `num_neighbors` nearest other points is found exactly on uniform grids
    /// (a k-d tree takes the rare points they cannot settle; a point's exact
    /// duplicates count as neighbours at distance 0), and the distances are
    /// summed in exact fixed point, so the result does not depend on the
    /// search path or the thread count. With `m`
    /// and `s` the mean and the **sample** standard deviation (divisor
    /// `n - 1`, as PCL) of those means, points whose mean distance is
    /// `<= m + standard_deviation_ratio * s` are kept. Distances are computed
    /// about the cloud's centroid, so clouds far from the origin lose no
    /// precision. Working memory beyond the cloud is linear in the point
    /// count: a centred copy of the positions, the grid's columns, keys and
    /// ids, and one mean per point.
    ///
    /// # Errors
    /// `num_neighbors` 0 or not below the point count; `standard_deviation_ratio`
    /// not finite or `<= 0`; a non-finite position.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use vitreous::{OutlierRemoval, Partition, PointCloud};
    ///
    /// let mut positions: Vec<_> = (0..100).map(|i| Point3::new((i % 10) as f32, (i / 10) as f32, 0.0)).collect();
    /// positions.push(Point3::new(50.0, 50.0, 50.0));
    /// let cloud = PointCloud::new(positions);
    /// let kept = cloud.statistical_inlier_indices(&OutlierRemoval::new(4, 1.0))?;
    /// assert_eq!(Partition::from_kept(kept, cloud.len()).removed, vec![100]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn statistical_inlier_indices(&self, params: &OutlierRemoval) -> Result<Vec<usize>> {
        let k = params.num_neighbors;
        let ratio = params.standard_deviation_ratio;
        check::positive("standard_deviation_ratio", ratio)?;
        if k == 0 || k >= self.len().max(1) {
            return Err(Error::parameter(
                "num_neighbors",
                format!(
                    "must be > 0 and below the number of points ({}), got {k}",
                    self.len()
                ),
            ));
        }
        let found = mean_neighbor_distances(self.positions(), k)?;
        let n = found.means.len() as f64;
        let mean = chunked_sum(&found.means, |d| d) / n;
        let variance = chunked_sum(&found.means, |d| (d - mean) * (d - mean)) / (n - 1.0);
        Ok(within_limit(&found, mean + ratio * variance.sqrt()))
    }

    /// The points statistical outlier removal keeps, in input order with all
    /// attributes. See [`PointCloud::statistical_inlier_indices`].
    ///
    /// # Errors
    /// As [`PointCloud::statistical_inlier_indices`].
    ///
    /// ```
    /// let scene = vitreous::synthetic::tabletop_cans(5_000, 2);
    /// let clean = scene.remove_statistical_outliers(&vitreous::OutlierRemoval::new(10, 1.0))?;
    /// assert!(clean.len() < scene.len());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn remove_statistical_outliers(&self, params: &OutlierRemoval) -> Result<PointCloud> {
        let kept = self.statistical_inlier_indices(params)?;
        Ok(self.gather(&kept))
    }
}

/// The sum of `term` of every value: per work unit, then across units in
/// order, so the same whatever the thread count.
fn chunked_sum(values: &[f64], term: impl Fn(f64) -> f64 + Sync + Send) -> f64 {
    parallel::map_chunks(values, |_, chunk| {
        chunk.iter().map(|&value| term(value)).sum::<f64>()
    })
    .iter()
    .sum()
}

/// Parts of the grid order whose kept points are marked in bitmaps of
/// their own (see [`within_limit`]).
const MARKING_PARTS: usize = 4;

/// The sorted input indices of the points whose mean distance is `<= limit`:
/// marked in a bitmap over the input indices (one per part of the grid
/// order, ORed together, since a point's mark does not depend on the order
/// of marking), then read off it per work unit and joined in order. A
/// bitmap stays in cache where a list of kept indices would need sorting.
fn within_limit(found: &NeighborMeans, limit: f64) -> Vec<usize> {
    let len = found.means.len();
    let words = len.div_ceil(64);
    let parts = parallel::ranges(len, len.div_ceil(MARKING_PARTS).max(1));
    let bitmaps = parallel::map_parts(parts, |_, range| {
        let mut bits = vec![0u64; words];
        for (&mean, &index) in found.means[range.clone()].iter().zip(&found.indices[range]) {
            bits[index as usize / 64] |= u64::from(mean <= limit) << (index % 64);
        }
        bits
    });
    let merged = parallel::map_collect_enumerated(&bitmaps[0], |word, &first| {
        bitmaps[1..]
            .iter()
            .fold(first, |bits, bitmap| bits | bitmap[word])
    });
    let lens = parallel::map_chunks(&merged, |_, chunk| {
        chunk.iter().map(|bits| bits.count_ones() as usize).sum()
    });
    fill::fill_pieces(&lens, |unit, piece| {
        let start = unit * parallel::CHUNK_LEN;
        let end = (start + parallel::CHUNK_LEN).min(words);
        for (word, &bits) in (start..end).zip(&merged[start..end]) {
            let mut rest = bits;
            piece.extend(std::iter::from_fn(|| {
                (rest != 0).then(|| {
                    let bit = rest.trailing_zeros() as usize;
                    rest &= rest - 1;
                    word * 64 + bit
                })
            }));
        }
    })
}

/// Every point's mean distance to its `k` nearest other points, in f64,
/// measured about the cloud's centroid.
fn mean_neighbor_distances(positions: &[Point3<f32>], k: usize) -> Result<NeighborMeans> {
    let centred = Centred::of(positions)?;
    means::mean_neighbor_distances(&centred.points, centred.low, centred.high, k)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kept_indices_come_out_sorted_across_bitmap_parts_and_work_units() {
        // More points than one work unit of bitmap words covers, in an order
        // unrelated to the input's.
        let len = 64 * parallel::CHUNK_LEN + 1000;
        let indices: Vec<u32> = (0..len as u64).map(|i| (i * 7919 % len as u64) as u32).collect();
        let means: Vec<f64> = indices.iter().map(|&index| f64::from(index % 5)).collect();
        let found = NeighborMeans { means, indices };
        let expected: Vec<usize> = (0..len).filter(|index| index % 5 <= 2).collect();
        assert_eq!(within_limit(&found, 2.0), expected);
    }
}
