//! The centroid of a cloud.

use nalgebra::{Point3, Vector3};

use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::kernel::finite::{is_finite, non_finite_error};
use crate::kernel::parallel;

impl PointCloud {
    /// The mean position, summed in f64 per work unit and then across units
    /// in a fixed order, so it is the same whatever the thread count.
    ///
    /// # Errors
    /// [`Error::EmptyCloud`] for an empty cloud; [`Error::NonFinitePoint`] for
    /// the first NaN or infinite position.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// let cloud = vitreous::PointCloud::new(vec![Point3::new(0.0, 0.0, 0.0), Point3::new(2.0, 4.0, 6.0)]);
    /// assert_eq!(cloud.centroid()?, Point3::new(1.0, 2.0, 3.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn centroid(&self) -> Result<Point3<f64>> {
        if self.is_empty() {
            return Err(Error::EmptyCloud {
                operation: "centroid",
            });
        }
        let positions = self.positions();
        let sums = unit_sums(positions, |point| point.coords.cast::<f64>());
        let mut total = Vector3::<f64>::zeros();
        for (unit, sum) in sums.iter().enumerate() {
            // f32 coordinates summed in f64 cannot overflow, so a unit's sum
            // is finite exactly when all its points are: the points are
            // searched only when it is not.
            if !sum.iter().all(|value| value.is_finite()) {
                let start = unit * parallel::CHUNK_LEN;
                let offset = positions[start..]
                    .iter()
                    .position(|point| !is_finite(point))
                    .unwrap_or(0);
                return Err(non_finite_error(positions, start + offset));
            }
            total += sum;
        }
        Ok(Point3::from(total / positions.len() as f64))
    }
}

/// The f64 mean of `term(item)` over the (non-empty) `items`: summed per
/// work unit ([`parallel::CHUNK_LEN`] items), then across units in order, so
/// the same whatever the thread count. The cloud's centroid, the centring of
/// the neighbour search and the plane fits all use it, so the same points
/// always give the same mean.
pub(crate) fn mean_of<T: Sync>(items: &[T], term: impl Fn(&T) -> Vector3<f64> + Sync + Send) -> Vector3<f64> {
    unit_sums(items, term).iter().sum::<Vector3<f64>>() / items.len() as f64
}

/// The f64 sum of `term(item)` over each work unit of `items`, each in
/// order. The loop does nothing else: it is bound by the latency of the
/// additions, which must stay in order for the sum to be the same bytes.
fn unit_sums<T: Sync>(items: &[T], term: impl Fn(&T) -> Vector3<f64> + Sync + Send) -> Vec<Vector3<f64>> {
    parallel::map_chunks(items, |_, chunk| {
        let mut sum = Vector3::<f64>::zeros();
        for item in chunk {
            sum += term(item);
        }
        sum
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_non_finite_point_is_named_whatever_unit_holds_it() {
        let len = 3 * parallel::CHUNK_LEN + 17;
        let cloud_with = |bad: &[(usize, f32)]| {
            let mut positions = vec![Point3::new(1.0f32, -2.0, 3.0); len];
            for &(index, value) in bad {
                positions[index].y = value;
            }
            PointCloud::new(positions)
        };
        for (bad, first) in [
            (vec![(150_000, f32::NAN), (170_000, f32::INFINITY)], 150_000),
            (vec![(70_000, f32::INFINITY), (70_001, f32::NEG_INFINITY)], 70_000),
            (vec![(len - 1, f32::NEG_INFINITY)], len - 1),
            (vec![(0, f32::NAN)], 0),
        ] {
            match cloud_with(&bad).centroid() {
                Err(Error::NonFinitePoint { index, .. }) => assert_eq!(index, first),
                other => panic!("{other:?}"),
            }
        }
        let huge = PointCloud::new(vec![Point3::new(f32::MAX, f32::MAX, -f32::MAX); len]);
        let centroid = huge.centroid().unwrap();
        assert_eq!(
            centroid,
            Point3::new(f64::from(f32::MAX), f64::from(f32::MAX), -f64::from(f32::MAX))
        );
    }
}
