//! Statistical outlier removal: the mean distance of every point to its k
//! nearest other points (see [`crate::neighbor_means`]) against the global
//! mean plus a multiple of the standard deviation of those means.

use nalgebra::Point3;

use crate::bounds::bounding_box;
use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::fill;
use crate::neighbor_means;
use crate::parallel;
use crate::partition::Partition;

/// Parameters of [`PointCloud::statistical_outliers`].
///
/// ```
/// let params = vitreous::OutlierRemoval::new(20, 2.0);
/// assert_eq!(params.num_neighbors(), 20);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutlierRemoval {
    num_neighbors: usize,
    standard_deviation_ratio: f64,
}

impl OutlierRemoval {
    /// A point is an outlier when its mean distance to its `num_neighbors`
    /// nearest other points exceeds the mean of those means plus
    /// `standard_deviation_ratio` standard deviations.
    ///
    /// ```
    /// let params = vitreous::OutlierRemoval::new(8, 1.5);
    /// assert_eq!(params.standard_deviation_ratio(), 1.5);
    /// ```
    #[must_use]
    pub fn new(num_neighbors: usize, standard_deviation_ratio: f64) -> Self {
        OutlierRemoval {
            num_neighbors,
            standard_deviation_ratio,
        }
    }

    /// The neighbour count k.
    ///
    /// ```
    /// assert_eq!(vitreous::OutlierRemoval::new(8, 1.5).num_neighbors(), 8);
    /// ```
    #[must_use]
    pub fn num_neighbors(&self) -> usize {
        self.num_neighbors
    }

    /// The multiple of the standard deviation.
    ///
    /// ```
    /// assert_eq!(vitreous::OutlierRemoval::new(8, 1.5).standard_deviation_ratio(), 1.5);
    /// ```
    #[must_use]
    pub fn standard_deviation_ratio(&self) -> f64 {
        self.standard_deviation_ratio
    }
}

impl PointCloud {
    /// Which points statistical outlier removal keeps and which it removes.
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
    /// precision. Working memory peaks at about 63 bytes a point beyond the
    /// cloud (measured 60.9 at 1M points and 62.7 at 4M).
    ///
    /// # Errors
    /// `num_neighbors` 0 or not below the point count; `standard_deviation_ratio`
    /// not finite or `<= 0`; a non-finite position.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use vitreous::{OutlierRemoval, PointCloud};
    ///
    /// let mut positions: Vec<_> = (0..100).map(|i| Point3::new((i % 10) as f32, (i / 10) as f32, 0.0)).collect();
    /// positions.push(Point3::new(50.0, 50.0, 50.0));
    /// let split = PointCloud::new(positions).statistical_outliers(&OutlierRemoval::new(4, 1.0))?;
    /// assert_eq!(split.removed, vec![100]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn statistical_outliers(&self, params: &OutlierRemoval) -> Result<Partition> {
        let k = params.num_neighbors;
        let ratio = params.standard_deviation_ratio;
        if !(ratio.is_finite() && ratio > 0.0) {
            return Err(Error::parameter(
                "standard_deviation_ratio",
                format!("must be finite and > 0, got {ratio}"),
            ));
        }
        if k == 0 || k >= self.len().max(1) {
            return Err(Error::parameter(
                "num_neighbors",
                format!(
                    "must be > 0 and below the number of points ({}), got {k}",
                    self.len()
                ),
            ));
        }
        let mean_distances = mean_neighbor_distances(self.positions(), k)?;
        let n = mean_distances.len() as f64;
        let mean = chunked_sum(&mean_distances, |d| d) / n;
        let variance = chunked_sum(&mean_distances, |d| (d - mean) * (d - mean)) / (n - 1.0);
        let kept = within_limit(&mean_distances, mean + ratio * variance.sqrt());
        Ok(Partition::from_kept(kept, self.len()))
    }

    /// The points statistical outlier removal keeps, in input order with all
    /// attributes. See [`PointCloud::statistical_outliers`].
    ///
    /// # Errors
    /// As [`PointCloud::statistical_outliers`].
    ///
    /// ```
    /// let scene = vitreous::synthetic::tabletop_cans(5_000, 2);
    /// let clean = scene.remove_statistical_outliers(&vitreous::OutlierRemoval::new(10, 1.0))?;
    /// assert!(clean.len() < scene.len());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn remove_statistical_outliers(&self, params: &OutlierRemoval) -> Result<PointCloud> {
        let split = self.statistical_outliers(params)?;
        Ok(self.gather(&split.kept))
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

/// The sorted indices of the points whose mean distance is `<= limit`,
/// found per work unit and joined in order.
fn within_limit(mean_distances: &[f64], limit: f64) -> Vec<usize> {
    let per_unit = parallel::map_chunks(mean_distances, |chunk_index, chunk| {
        let start = chunk_index * parallel::CHUNK_LEN;
        (start..start + chunk.len())
            .filter(|&index| mean_distances[index] <= limit)
            .collect::<Vec<usize>>()
    });
    let parts: Vec<&[usize]> = per_unit.iter().map(Vec::as_slice).collect();
    fill::concat(&parts)
}

/// Every point's mean distance to its `k` nearest other points, in f64,
/// measured about the cloud's centroid.
fn mean_neighbor_distances(positions: &[Point3<f32>], k: usize) -> Result<Vec<f64>> {
    let (low, high) = bounding_box(positions)?;
    let sums = parallel::map_chunks(positions, |_, chunk| {
        chunk
            .iter()
            .map(|p| p.coords.cast::<f64>())
            .sum::<nalgebra::Vector3<f64>>()
    });
    let centroid = sums.iter().sum::<nalgebra::Vector3<f64>>() / positions.len() as f64;
    let centred: Vec<[f32; 3]> = parallel::map_collect(positions, |p| {
        (p.coords.cast::<f64>() - centroid).cast::<f32>().into()
    });
    let centred_low = [0, 1, 2].map(|axis| low[axis] - centroid[axis]);
    let centred_high = [0, 1, 2].map(|axis| high[axis] - centroid[axis]);
    neighbor_means::mean_neighbor_distances(&centred, centred_low, centred_high, k)
}
