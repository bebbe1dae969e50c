//! The centroid of a cloud.

use nalgebra::{Point3, Vector3};

use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::kernel::finite::{first_non_finite, is_finite};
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
        let results = parallel::map_chunks(positions, |chunk_index, chunk| {
            let start = chunk_index * parallel::CHUNK_LEN;
            let mut sum = Vector3::<f64>::zeros();
            for (offset, point) in chunk.iter().enumerate() {
                if !is_finite(point) {
                    return Err(start + offset);
                }
                sum += point.coords.cast::<f64>();
            }
            Ok(sum)
        });
        let sums = first_non_finite(positions, results)?;
        let total: Vector3<f64> = sums.iter().sum();
        Ok(Point3::from(total / positions.len() as f64))
    }
}
