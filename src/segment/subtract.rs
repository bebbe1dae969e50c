//! Cloud subtraction: the points of one cloud farther than a threshold from
//! every point of another.

use nalgebra::Point3;

use crate::check;
use crate::cloud::PointCloud;
use crate::error::Result;
use crate::kernel::bounds::bounding_box;
use crate::kernel::parallel;
use crate::neighbors::closest::ClosestScratch;
use crate::neighbors::index::NeighborIndex;
use crate::neighbors::lists::Neighbor;

/// How much wider than the threshold the search asks, so that no point
/// within it in f64 is missed by the index's f32 distances; each candidate
/// is then decided in f64.
const SEARCH_MARGIN: f64 = 1e-5;

/// Query points per parallel task, visited in the order of the other
/// cloud's grid cells so that consecutive queries share their cells' block.
const QUERIES_PER_TASK: usize = 4096;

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
        let within_threshold = |point: &Point3<f32>, candidate: &Neighbor| {
            let other_point = other.positions()[candidate.index as usize].cast::<f64>();
            (other_point - point.cast::<f64>()).norm_squared() <= threshold_squared
        };
        let points = parallel::map_collect(self.positions(), |point| point.cast::<f64>());
        let queries = index.centred_queries(&points)?;
        let order = index.query_order(&queries, None);
        let tasks = parallel::ranges(order.len(), QUERIES_PER_TASK);
        let near = parallel::map_parts(tasks, |_, task| {
            let mut buffers = ClosestScratch::default();
            let mut near = Vec::new();
            for &at in &order[task] {
                let point = &self.positions()[at as usize];
                // The nearest point within the search settles nearly every
                // query; one nearest in f32 but beyond the threshold in f64
                // (a point in the margin's thin shell) has every candidate
                // of the search decided in f64, as a tie in f32 may hide one
                // within it.
                let is_near = match index.nearest_within(queries[at as usize], search, &mut buffers) {
                    None => false,
                    Some(nearest) if within_threshold(point, &nearest) => true,
                    Some(_) => index
                        .within_radius(points[at as usize], search)?
                        .iter()
                        .any(|candidate| within_threshold(point, candidate)),
                };
                if is_near {
                    near.push(at);
                }
            }
            Ok(near)
        });
        let mut away = vec![true; self.len()];
        for at in near.into_iter().collect::<Result<Vec<Vec<u32>>>>()?.concat() {
            away[at as usize] = false;
        }
        Ok((0..self.len()).filter(|&i| away[i]).collect())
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

#[cfg(test)]
mod tests {
    use crate::cloud::PointCloud;

    #[test]
    fn points_in_the_margins_shell_are_decided_in_f64() {
        let scene = PointCloud::from(vec![[0.0f32; 3], [10.0, 0.0, 0.0], [20.0, 0.0, 0.0]]);
        // Exactly at the threshold of the first point (inclusive), just
        // beyond it for the second, whose nearest lies inside the search's
        // margin but outside the threshold; the third is far from both.
        let other = PointCloud::from(vec![[0.0f32, 0.5, 0.0], [10.0, 0.500_001, 0.0]]);
        assert_eq!(scene.indices_away_from(&other, 0.5).unwrap(), vec![1, 2]);
        assert_eq!(
            scene.indices_away_from(&other, f64::from(0.500_001f32)).unwrap(),
            vec![2]
        );
    }
}
