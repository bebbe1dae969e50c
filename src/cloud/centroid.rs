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
        let mean = mean_of(positions, |index, point| {
            if is_finite(point) {
                Ok(point.coords.cast::<f64>())
            } else {
                Err(index)
            }
        });
        mean.map(Point3::from)
            .map_err(|index| non_finite_error(positions, index))
    }
}

/// The f64 mean of `term(index, item)` over the (non-empty) `items`, or the
/// first error in index order. Summed per work unit, then across units in
/// order, so the same whatever the thread count: the cloud's centroid, the
/// centring of the neighbour search and the plane fits all use it, so the
/// same points always give the same mean.
pub(crate) fn mean_of<T: Sync, E: Send>(
    items: &[T],
    term: impl Fn(usize, &T) -> std::result::Result<Vector3<f64>, E> + Sync + Send,
) -> std::result::Result<Vector3<f64>, E> {
    let sums = parallel::map_chunks(items, |chunk_index, chunk| {
        let start = chunk_index * parallel::CHUNK_LEN;
        let mut sum = Vector3::<f64>::zeros();
        for (offset, item) in chunk.iter().enumerate() {
            sum += term(start + offset, item)?;
        }
        Ok(sum)
    });
    let mut total = Vector3::<f64>::zeros();
    for sum in sums {
        total += sum?;
    }
    Ok(total / items.len() as f64)
}
