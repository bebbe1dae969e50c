//! Depth images and their back-projection to a cloud.

use nalgebra::Point3;

use super::intrinsics::PinholeIntrinsics;
use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::kernel::fill;

/// Image rows per work unit of the back-projection.
const ROWS_PER_UNIT: usize = 16;

/// A depth image: `width x height` depths in row-major order (row 0 at the
/// top), in the units the cloud will have, with optional aligned RGB.
/// A depth that is zero, negative or not finite marks a pixel with no
/// measurement, as depth cameras write it.
///
/// ```
/// let image = vitreous::DepthImage::new(2, 1, vec![1.5, 0.0])?;
/// assert_eq!((image.width(), image.height(), image.depth()[0]), (2, 1, 1.5));
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct DepthImage {
    width: usize,
    height: usize,
    depth: Vec<f32>,
    colors: Option<Vec<[u8; 3]>>,
}

impl DepthImage {
    /// The image of `width x height` depths, row-major.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `depth_image` when the depths are
    /// not `width * height` (or that product overflows).
    ///
    /// ```
    /// assert!(vitreous::DepthImage::new(3, 2, vec![1.0; 5]).is_err());
    /// ```
    pub fn new(width: usize, height: usize, depth: Vec<f32>) -> Result<Self> {
        let pixels = pixel_count(width, height)?;
        if depth.len() != pixels {
            return Err(Error::parameter(
                "depth_image",
                format!(
                    "is {width} x {height} = {pixels} pixels but has {} depths",
                    depth.len()
                ),
            ));
        }
        Ok(DepthImage {
            width,
            height,
            depth,
            colors: None,
        })
    }

    /// The image of raw 16-bit depths times `depth_scale` (the units of one
    /// step: 0.001 for the millimetre depths of RealSense, Azure Kinect and
    /// ROS tools, to get metres). A raw 0 stays 0: no measurement.
    ///
    /// # Errors
    /// As [`DepthImage::new`]; `depth_scale` not finite and positive.
    ///
    /// ```
    /// let image = vitreous::DepthImage::from_raw(2, 1, &[1500, 0], 0.001)?;
    /// assert_eq!(image.depth(), &[1.5, 0.0]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn from_raw(width: usize, height: usize, raw: &[u16], depth_scale: f64) -> Result<Self> {
        crate::check::positive("depth_scale", depth_scale)?;
        let depth = raw
            .iter()
            .map(|&step| (f64::from(step) * depth_scale) as f32)
            .collect();
        Self::new(width, height, depth)
    }

    /// The image with RGB colours aligned to its pixels, row-major.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `depth_image` when there is not
    /// one colour a pixel.
    ///
    /// ```
    /// let image = vitreous::DepthImage::new(2, 1, vec![1.0, 2.0])?.with_colors(vec![[255, 0, 0], [0, 255, 0]])?;
    /// assert_eq!(image.colors().map(|c| c.len()), Some(2));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn with_colors(mut self, colors: Vec<[u8; 3]>) -> Result<Self> {
        if colors.len() != self.depth.len() {
            return Err(Error::parameter(
                "depth_image",
                format!(
                    "is {} x {} pixels but has {} colours",
                    self.width,
                    self.height,
                    colors.len()
                ),
            ));
        }
        self.colors = Some(colors);
        Ok(self)
    }

    /// Columns.
    ///
    /// ```
    /// assert_eq!(vitreous::DepthImage::new(4, 3, vec![0.0; 12])?.width(), 4);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    ///
    /// ```
    /// assert_eq!(vitreous::DepthImage::new(4, 3, vec![0.0; 12])?.height(), 3);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn height(&self) -> usize {
        self.height
    }

    /// The depths, row-major.
    ///
    /// ```
    /// assert_eq!(vitreous::DepthImage::new(2, 1, vec![1.0, 2.0])?.depth(), &[1.0, 2.0]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn depth(&self) -> &[f32] {
        &self.depth
    }

    /// The aligned colours, if any.
    ///
    /// ```
    /// assert!(vitreous::DepthImage::new(2, 1, vec![1.0, 2.0])?.colors().is_none());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn colors(&self) -> Option<&[[u8; 3]]> {
        self.colors.as_deref()
    }

    /// The cloud of the pixels with a measurement, back-projected through
    /// `intrinsics` (in f64, rounded once), in row-major pixel order, with
    /// the image's colours. See [`DepthImage::to_point_cloud_with_pixels`]
    /// for each point's pixel.
    ///
    /// ```
    /// use vitreous::{DepthImage, PinholeIntrinsics};
    /// let k = PinholeIntrinsics::from_matrix([[100.0, 0.0, 1.0], [0.0, 100.0, 0.0], [0.0, 0.0, 1.0]])?;
    /// let cloud = DepthImage::new(3, 1, vec![2.0, 0.0, 2.0])?.to_point_cloud(&k);
    /// assert_eq!(cloud.positions(), &[nalgebra::Point3::new(-0.02, 0.0, 2.0), nalgebra::Point3::new(0.02, 0.0, 2.0)]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn to_point_cloud(&self, intrinsics: &PinholeIntrinsics) -> PointCloud {
        let counts = self.measured_per_unit();
        let positions = self.back_projected(intrinsics, &counts);
        let colors = self
            .colors
            .as_ref()
            .map(|colors| self.gathered(&counts, |pixel| colors[pixel]));
        PointCloud::from_parts(positions, None, colors).expect("one colour a point by construction")
    }

    /// As [`DepthImage::to_point_cloud`], with each point's pixel index
    /// (`row * width + column`), ascending.
    ///
    /// ```
    /// use vitreous::{DepthImage, PinholeIntrinsics};
    /// let k = PinholeIntrinsics::from_matrix([[100.0, 0.0, 1.0], [0.0, 100.0, 0.0], [0.0, 0.0, 1.0]])?;
    /// let (_, pixels) = DepthImage::new(3, 1, vec![2.0, f32::NAN, 2.0])?.to_point_cloud_with_pixels(&k);
    /// assert_eq!(pixels, vec![0, 2]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn to_point_cloud_with_pixels(&self, intrinsics: &PinholeIntrinsics) -> (PointCloud, Vec<usize>) {
        let counts = self.measured_per_unit();
        (
            self.cloud_of(intrinsics, &counts),
            self.gathered(&counts, |pixel| pixel),
        )
    }

    /// The cloud of the measured pixels, given their count per work unit.
    fn cloud_of(&self, intrinsics: &PinholeIntrinsics, counts: &[usize]) -> PointCloud {
        let positions = self.back_projected(intrinsics, counts);
        let colors = self
            .colors
            .as_ref()
            .map(|colors| self.gathered(counts, |pixel| colors[pixel]));
        PointCloud::from_parts(positions, None, colors).expect("one colour a point by construction")
    }

    /// Pixels per work unit of [`ROWS_PER_UNIT`] rows.
    fn unit_len(&self) -> usize {
        ROWS_PER_UNIT * self.width.max(1)
    }

    /// The number of measured pixels in each work unit.
    fn measured_per_unit(&self) -> Vec<usize> {
        let units: Vec<&[f32]> = self.depth.chunks(self.unit_len()).collect();
        crate::kernel::parallel::map_collect(&units, |unit| unit.iter().filter(|&&z| measured(z)).count())
    }

    /// The back-projected measured pixels, unit by unit in parallel. The
    /// column's term `(u - cx) / fx` is tabled once and the row's terms once
    /// a row, so a pixel costs two products.
    fn back_projected(&self, intrinsics: &PinholeIntrinsics, counts: &[usize]) -> Vec<Point3<f32>> {
        let columns: Vec<f64> = (0..self.width)
            .map(|u| (u as f64 - intrinsics.cx()) / intrinsics.fx())
            .collect();
        let unit_len = self.unit_len();
        fill::fill_pieces(counts, |unit, piece| {
            let start = unit * unit_len;
            let end = (start + unit_len).min(self.depth.len());
            for (row_offset, row) in self.depth[start..end].chunks(self.width).enumerate() {
                let v = (start / self.width + row_offset) as f64;
                let y = (v - intrinsics.cy()) / intrinsics.fy();
                let shear = intrinsics.skew() * y / intrinsics.fx();
                piece.extend(
                    row.iter()
                        .zip(&columns)
                        .filter(|&(&z, _)| measured(z))
                        .map(|(&z, &x)| {
                            let z = f64::from(z);
                            Point3::new(((x - shear) * z) as f32, (y * z) as f32, z as f32)
                        }),
                );
            }
        })
    }

    /// `value(pixel)` of each measured pixel, in order.
    fn gathered<T: Copy + Send>(&self, counts: &[usize], value: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
        let unit_len = self.unit_len();
        fill::fill_pieces(counts, |unit, piece| {
            let start = unit * unit_len;
            let end = (start + unit_len).min(self.depth.len());
            piece.extend(
                (start..end)
                    .zip(&self.depth[start..end])
                    .filter(|&(_, &z)| measured(z))
                    .map(|(pixel, _)| value(pixel)),
            );
        })
    }
}

/// Whether a depth is a measurement: finite and positive.
#[inline(always)]
fn measured(z: f32) -> bool {
    z > 0.0 && z.is_finite()
}

/// `width * height`, or an error naming `depth_image` when it overflows.
pub(super) fn pixel_count(width: usize, height: usize) -> Result<usize> {
    width.checked_mul(height).ok_or_else(|| {
        Error::parameter(
            "depth_image",
            format!("of {width} x {height} pixels is too large"),
        )
    })
}
