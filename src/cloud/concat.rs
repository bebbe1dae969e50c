//! Joining two clouds end to end.

use crate::cloud::PointCloud;
use crate::kernel::fill;

/// Which attributes [`PointCloud::concatenated`] dropped because only one of
/// the two clouds had them.
///
/// ```
/// let dropped = vitreous::DroppedAttributes { normals: true, colors: false };
/// assert!(dropped.any());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DroppedAttributes {
    /// The normals of the one cloud that had them.
    pub normals: bool,
    /// The colours of the one cloud that had them.
    pub colors: bool,
}

impl DroppedAttributes {
    /// Whether anything was dropped.
    ///
    /// ```
    /// assert!(!vitreous::DroppedAttributes::default().any());
    /// ```
    #[must_use]
    pub fn any(&self) -> bool {
        self.normals || self.colors
    }
}

impl PointCloud {
    /// This cloud's points followed by `other`'s, both in order (no
    /// deduplication). An attribute is kept when both clouds have it and
    /// dropped otherwise, since the joined cloud must have it for every
    /// point or for none; the second value says which were dropped.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use vitreous::PointCloud;
    ///
    /// let a = PointCloud::new(vec![Point3::origin()]).with_colors(vec![[255, 0, 0]])?;
    /// let b = PointCloud::new(vec![Point3::new(1.0, 0.0, 0.0)]);
    /// let (joined, dropped) = a.concatenated(&b);
    /// assert_eq!(joined.len(), 2);
    /// assert!(joined.colors().is_none() && dropped.colors && !dropped.normals);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn concatenated(&self, other: &PointCloud) -> (PointCloud, DroppedAttributes) {
        let positions = fill::concat(&[self.positions(), other.positions()]);
        let normals = self
            .normals()
            .zip(other.normals())
            .map(|(a, b)| fill::concat(&[a, b]));
        let colors = self
            .colors()
            .zip(other.colors())
            .map(|(a, b)| fill::concat(&[a, b]));
        let dropped = DroppedAttributes {
            normals: normals.is_none() && (self.normals().is_some() || other.normals().is_some()),
            colors: colors.is_none() && (self.colors().is_some() || other.colors().is_some()),
        };
        let joined = PointCloud::from_parts(positions, normals, colors)
            .expect("joined attributes match the joined positions");
        (joined, dropped)
    }
}
