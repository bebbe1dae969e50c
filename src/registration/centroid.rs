//! The translation between two clouds' centroids
//! ([`PointCloud::centroid_translation_to`]).

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use crate::cloud::PointCloud;
use crate::error::Result;
use crate::registration::motion::Motion;

impl PointCloud {
    /// `initial` followed by the translation that takes the centroid of
    /// this (source) cloud, moved by `initial`, onto the centroid of
    /// `target`: the whole motion, as the other registrations return it.
    /// Centroids are f64 means; the moved centroid is `initial` applied to
    /// the source's (a similarity keeps means), so no point is moved.
    ///
    /// # Errors
    /// [`crate::Error::EmptyCloud`] or [`crate::Error::NonFinitePoint`] for
    /// either cloud.
    ///
    /// ```
    /// use vitreous::{Motion, PointCloud};
    ///
    /// let source = PointCloud::from(vec![[0.0f32, 0.0, 0.0], [2.0, 0.0, 0.0]]);
    /// let target = PointCloud::from(vec![[10.0f32, 5.0, 0.0], [10.0, 7.0, 0.0]]);
    /// let motion = source.centroid_translation_to(&target, Motion::identity())?;
    /// assert_eq!(motion.rows()[0][3], 9.0);
    /// assert_eq!(motion.rows()[1][3], 6.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn centroid_translation_to(&self, target: &PointCloud, initial: Motion) -> Result<Motion> {
        let moved = initial.apply(self.centroid()?);
        let onto = target.centroid()?;
        let shift = Isometry3::from_parts(Translation3::from(onto - moved), UnitQuaternion::identity());
        Ok(Motion::Rigid(shift).after(&initial))
    }
}
