//! Masks over organised clouds: a camera's grid of points in row-major
//! order, one point a pixel, kept where a segmentation mask is non-zero.

use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::kernel::finite::is_finite;

/// A `width x height` mask in row-major order: `true` keeps the point of
/// that pixel.
///
/// ```
/// let mask = vitreous::ImageMask::from_values(2, 2, &[0u8, 3, 0, 255])?;
/// assert_eq!(mask.keep(), &[false, true, false, true]);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ImageMask {
    width: usize,
    height: usize,
    keep: Vec<bool>,
}

impl ImageMask {
    /// The mask of `width x height` flags, row-major.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `mask` when there are not
    /// `width * height` flags.
    ///
    /// ```
    /// assert!(vitreous::ImageMask::new(2, 2, vec![true; 3]).is_err());
    /// ```
    pub fn new(width: usize, height: usize, keep: Vec<bool>) -> Result<Self> {
        if width.checked_mul(height) != Some(keep.len()) {
            return Err(Error::parameter(
                "mask",
                format!("is {width} x {height} but has {} values", keep.len()),
            ));
        }
        Ok(ImageMask { width, height, keep })
    }

    /// The mask keeping the pixels whose value is not zero (any integer
    /// label image, or a boolean one), as the SDK reads a mask.
    ///
    /// # Errors
    /// As [`ImageMask::new`].
    ///
    /// ```
    /// let mask = vitreous::ImageMask::from_values(3, 1, &[0i32, -1, 7])?;
    /// assert_eq!(mask.keep(), &[false, true, true]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn from_values<T: Default + PartialEq>(width: usize, height: usize, values: &[T]) -> Result<Self> {
        let zero = T::default();
        Self::new(width, height, values.iter().map(|value| *value != zero).collect())
    }

    /// Columns.
    ///
    /// ```
    /// assert_eq!(vitreous::ImageMask::new(3, 2, vec![true; 6])?.width(), 3);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    ///
    /// ```
    /// assert_eq!(vitreous::ImageMask::new(3, 2, vec![true; 6])?.height(), 2);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn height(&self) -> usize {
        self.height
    }

    /// The flags, row-major.
    ///
    /// ```
    /// assert_eq!(vitreous::ImageMask::new(1, 1, vec![true])?.keep(), &[true]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn keep(&self) -> &[bool] {
        &self.keep
    }
}

impl PointCloud {
    /// The points of an organised cloud (one a pixel of `mask`, row-major)
    /// whose pixel is kept, in order with every attribute.
    ///
    /// Points with a non-finite coordinate, and points exactly at the
    /// camera origin `(0, 0, 0)`, are dropped even where the mask keeps
    /// them: they are how organised depth clouds mark pixels without a
    /// measurement (the SDK's docstring says so, though its client rejects
    /// non-finite clouds first). An empty result is an empty cloud, not an
    /// error (the SDK's service fails instead).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `mask` when the cloud does not
    /// have one point a pixel, stating both sizes.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use vitreous::{ImageMask, PointCloud};
    ///
    /// let grid = PointCloud::new(vec![
    ///     Point3::new(0.0, 0.0, 1.0), Point3::new(1.0, 0.0, 1.0),
    ///     Point3::new(f32::NAN, 0.0, 1.0), Point3::new(0.0, 0.0, 0.0),
    /// ]);
    /// let mask = ImageMask::new(2, 2, vec![false, true, true, true])?;
    /// assert_eq!(grid.mask_indices(&mask)?, vec![1]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn mask_indices(&self, mask: &ImageMask) -> Result<Vec<usize>> {
        if mask.keep.len() != self.len() {
            return Err(Error::parameter(
                "mask",
                format!(
                    "is {} x {} = {} pixels but point_cloud has {} points: it must be an organised cloud of one point a pixel",
                    mask.width,
                    mask.height,
                    mask.keep.len(),
                    self.len()
                ),
            ));
        }
        Ok(self
            .positions()
            .iter()
            .zip(&mask.keep)
            .enumerate()
            .filter(|&(_, (point, &keep))| {
                keep && is_finite(point) && point.coords != nalgebra::Vector3::zeros()
            })
            .map(|(index, _)| index)
            .collect())
    }

    /// The cloud of [`PointCloud::mask_indices`].
    ///
    /// # Errors
    /// As [`PointCloud::mask_indices`].
    ///
    /// ```
    /// use nalgebra::Point3;
    /// let grid = vitreous::PointCloud::new(vec![Point3::new(0.0, 0.0, 1.0), Point3::new(1.0, 0.0, 1.0)]);
    /// let kept = grid.filter_by_mask(&vitreous::ImageMask::new(2, 1, vec![true, false])?)?;
    /// assert_eq!(kept.positions(), &[Point3::new(0.0, 0.0, 1.0)]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn filter_by_mask(&self, mask: &ImageMask) -> Result<PointCloud> {
        self.select(&self.mask_indices(mask)?)
    }
}
