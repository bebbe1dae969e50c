//! Cloud subtraction: the points of one cloud farther than a threshold from
//! every point of another.

use crate::check;
use crate::cloud::PointCloud;
use crate::error::Result;
use crate::kernel::bounds::bounding_box;
use crate::neighbors::index::NeighborIndex;

/// How much wider than the threshold the search asks, so that no point
/// within it in f64 is missed by the index's f32 distances; each candidate
/// is then decided in f64.
const SEARCH_MARGIN: f64 = 1e-5;

impl PointCloud {
    /// The ascending indices of the points of `self` farther than
    /// `distance_threshold` from every point of `other`: a point within it
    /// (inclusive, by the f64 distance) of some point of `other` is dropped.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming
    /// `distance_threshold` (not finite and positive);
    /// [`Error::NonFinitePoint`](crate::Error::NonFinitePoint) in either
    /// cloud.
    ///
    /// ```
    /// use vitreous::PointCloud;
    /// let scene = PointCloud::from(vec![[0.0f32; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]);
    /// let background = PointCloud::from(vec![[1.0f32, 0.1, 0.0]]);
    /// assert_eq!(scene.indices_away_from(&background, 0.2)?, vec![0, 2]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn indices_away_from(&self, other: &PointCloud, distance_threshold: f64) -> Result<Vec<usize>> {
        check::positive("distance_threshold", distance_threshold)?;
        if self.is_empty() {
            return Ok(Vec::new());
        }
        bounding_box(self.positions())?;
        if other.is_empty() {
            return Ok((0..self.len()).collect());
        }
        let index = NeighborIndex::new(other)?;
        let search = distance_threshold * (1.0 + SEARCH_MARGIN);
        let threshold_squared = distance_threshold * distance_threshold;
        let near = index.decide_within_radius(self.positions(), search, |point, candidates| {
            let point = point.cast::<f64>();
            candidates.iter().any(|candidate| {
                let other_point = other.positions()[candidate.index as usize].cast::<f64>();
                (other_point - point).norm_squared() <= threshold_squared
            })
        })?;
        Ok((0..self.len()).filter(|&i| !near[i]).collect())
    }

    /// The points of `self` farther than `distance_threshold` from every
    /// point of `other`, in order with every attribute. See
    /// [`PointCloud::indices_away_from`].
    ///
    /// # Errors
    /// As [`PointCloud::indices_away_from`].
    ///
    /// ```
    /// let scan = vitreous::synthetic::tabletop_cans(5_000, 1);
    /// let half = scan.every_nth(2)?;
    /// assert!(scan.subtracted(&half, 1e-3)?.len() <= scan.len() - half.len());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn subtracted(&self, other: &PointCloud, distance_threshold: f64) -> Result<PointCloud> {
        self.select(&self.indices_away_from(other, distance_threshold)?)
    }
}
