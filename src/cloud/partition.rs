//! [`Partition`]: a filter's kept and removed indices, and the two clouds they make.

use crate::cloud::PointCloud;
use crate::error::Result;
use crate::kernel::fill;
use crate::kernel::parallel;

/// The kept and removed points of a filter, as sorted indices into its input.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::{Partition, PointCloud};
///
/// let cloud = PointCloud::new(vec![Point3::origin(), Point3::new(1.0, 0.0, 0.0), Point3::new(2.0, 0.0, 0.0)]);
/// let split = Partition::from_kept(vec![0, 2], cloud.len());
/// assert_eq!(split.removed, vec![1]);
/// let (kept, removed) = cloud.partition(&split)?;
/// assert_eq!((kept.len(), removed.len()), (2, 1));
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Partition {
    /// Indices of the points the filter keeps.
    pub kept: Vec<usize>,
    /// Indices of the points it removes.
    pub removed: Vec<usize>,
}

impl Partition {
    /// The partition of `0..len` whose kept side is the sorted `kept`, without
    /// evaluating any filter again: the removed side is found per work unit
    /// of `0..len`, in parallel, and joined in order.
    ///
    /// ```
    /// let split = vitreous::Partition::from_kept(vec![1, 3], 5);
    /// assert_eq!(split.removed, vec![0, 2, 4]);
    /// ```
    #[must_use]
    pub fn from_kept(kept: Vec<usize>, len: usize) -> Self {
        let units = parallel::ranges(len, parallel::CHUNK_LEN);
        let removed_per_unit = parallel::map_parts(units, |_, unit| {
            let first_kept = kept.partition_point(|&index| index < unit.start);
            let mut next = kept[first_kept..].iter().copied().peekable();
            unit.filter(|&index| {
                let is_kept = next.peek() == Some(&index);
                if is_kept {
                    next.next();
                }
                !is_kept
            })
            .collect::<Vec<usize>>()
        });
        let parts: Vec<&[usize]> = removed_per_unit.iter().map(Vec::as_slice).collect();
        let removed = fill::concat(&parts);
        Partition { kept, removed }
    }
}

impl PointCloud {
    /// The two clouds a [`Partition`] describes: `(kept, removed)`, each in
    /// input order with every attribute.
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`](crate::Error::IndexOutOfRange) for an index not in this cloud.
    ///
    /// ```
    /// let cloud = vitreous::synthetic::tabletop_cans(1_000, 1);
    /// let table = vitreous::Plane::from_coefficients(vitreous::synthetic::TABLE_PLANE)?;
    /// let near = cloud.plane_distance_indices(&table, 4.0)?;
    /// let (on, off) = cloud.partition(&vitreous::Partition::from_kept(near, cloud.len()))?;
    /// assert_eq!(on.len() + off.len(), cloud.len());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn partition(&self, partition: &Partition) -> Result<(PointCloud, PointCloud)> {
        Ok((self.select(&partition.kept)?, self.select(&partition.removed)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn removed_indices_are_the_complement_across_work_units() {
        let len = parallel::CHUNK_LEN * 2 + 77;
        let kept: Vec<usize> = (0..len)
            .filter(|index| index % 3 == 0 || index % 7 == 1)
            .collect();
        let split = Partition::from_kept(kept.clone(), len);
        let expected: Vec<usize> = (0..len)
            .filter(|index| !(index % 3 == 0 || index % 7 == 1))
            .collect();
        assert_eq!(split.removed, expected);
        assert_eq!(split.kept, kept);
        assert!(Partition::from_kept(Vec::new(), 0).removed.is_empty());
    }
}
