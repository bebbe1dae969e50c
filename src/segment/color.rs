//! The points whose colour is near a target colour.

use crate::check;
use crate::cloud::PointCloud;
use crate::cloud::compaction;
use crate::error::{Error, Result};
use crate::kernel::{fill, parallel};

impl PointCloud {
    /// The ascending indices of the points whose RGB colour lies within
    /// `color_distance_threshold` of `target` (inclusive): the Euclidean
    /// distance over the three channels in 0-255 units, compared squared in
    /// f64.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `point_cloud` when the cloud has no
    /// colours, `target_color` when a channel is outside `[0, 255]`, or
    /// `color_distance_threshold` unless it is finite and `> 0`;
    /// [`Error::NonFinitePoint`] for the first NaN or infinite position (as
    /// the SDK checks it).
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use vitreous::PointCloud;
    ///
    /// let cloud = PointCloud::new(vec![Point3::origin(); 3]).with_colors(vec![[250, 10, 10], [0, 0, 255], [240, 0, 0]])?;
    /// assert_eq!(cloud.color_indices([255.0, 0.0, 0.0], 20.0)?, vec![0, 2]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn color_indices(&self, target: [f64; 3], color_distance_threshold: f64) -> Result<Vec<usize>> {
        let Some(colors) = self.colors() else {
            return Err(Error::parameter("point_cloud", "has no colors to segment by"));
        };
        if !target.iter().all(|channel| (0.0..=255.0).contains(channel)) {
            return Err(Error::parameter(
                "target_color",
                format!("must have channels in [0, 255], got {target:?}"),
            ));
        }
        check::positive("color_distance_threshold", color_distance_threshold)?;
        compaction::check_finite(self.positions())?;
        let limit = color_distance_threshold * color_distance_threshold;
        let near = |color: &[u8; 3]| {
            let [dr, dg, db] = [0, 1, 2].map(|channel| f64::from(color[channel]) - target[channel]);
            (dr * dr + dg * dg) + db * db <= limit
        };
        let counts = parallel::map_chunks(colors, |_, chunk| {
            chunk.iter().filter(|color| near(color)).count()
        });
        Ok(fill::fill_pieces(&counts, |unit, piece| {
            let start = unit * parallel::CHUNK_LEN;
            let chunk = &colors[start..(start + parallel::CHUNK_LEN).min(colors.len())];
            piece.extend(
                (start..)
                    .zip(chunk)
                    .filter(|(_, color)| near(color))
                    .map(|(index, _)| index),
            );
        }))
    }

    /// The points whose colour lies within `color_distance_threshold` of
    /// `target`, in input order with all attributes. See
    /// [`PointCloud::color_indices`].
    ///
    /// # Errors
    /// As [`PointCloud::color_indices`].
    ///
    /// ```
    /// let scene = vitreous::synthetic::tabletop_cans(5_000, 1);
    /// let reddish = scene.filter_by_color([200.0, 40.0, 40.0], 80.0)?;
    /// assert!(reddish.len() < scene.len());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn filter_by_color(&self, target: [f64; 3], color_distance_threshold: f64) -> Result<PointCloud> {
        let kept = self.color_indices(target, color_distance_threshold)?;
        Ok(self.gather(&kept))
    }
}
