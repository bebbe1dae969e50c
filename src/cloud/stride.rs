//! Uniform downsampling by index: every `step`-th point.

use crate::cloud::PointCloud;
use crate::error::{Error, Result};

impl PointCloud {
    /// The points at indices `0, step, 2 step, ...`, with all attributes,
    /// whatever their positions (not density-aware: see
    /// [`PointCloud::voxel_downsample`] for that).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `step_size` when `step` is 0.
    ///
    /// ```
    /// let scene = vitreous::synthetic::engine_parts(1_000, 1);
    /// let thinned = scene.every_nth(10)?;
    /// assert_eq!(thinned.len(), 100);
    /// assert_eq!(thinned.positions()[1], scene.positions()[10]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn every_nth(&self, step: usize) -> Result<PointCloud> {
        if step == 0 {
            return Err(Error::parameter("step_size", "must be >= 1, got 0"));
        }
        let indices: Vec<usize> = (0..self.len()).step_by(step).collect();
        Ok(self.gather(&indices))
    }
}
