//! Interop: zero-copy flat views of the attributes, and conversions from and
//! to plain arrays.

use nalgebra::Point3;

use crate::cloud::PointCloud;

impl PointCloud {
    /// The positions as one flat `[x0, y0, z0, x1, ...]` slice of length 3N,
    /// without copying: ready for a GPU upload or another library.
    ///
    /// ```
    /// let cloud = vitreous::PointCloud::from(vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
    /// assert_eq!(cloud.positions_flat(), &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    /// ```
    #[must_use]
    pub fn positions_flat(&self) -> &[f32] {
        bytemuck::cast_slice(self.positions())
    }

    /// The normals, when present, as one flat slice of length 3N, without copying.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// let cloud = vitreous::PointCloud::from(vec![[0.0; 3]]).with_normals(vec![Vector3::z()])?;
    /// assert_eq!(cloud.normals_flat(), Some(&[0.0, 0.0, 1.0][..]));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn normals_flat(&self) -> Option<&[f32]> {
        self.normals().map(bytemuck::cast_slice)
    }

    /// The colours, when present, as one flat `[r0, g0, b0, r1, ...]` slice, without copying.
    ///
    /// ```
    /// let cloud = vitreous::PointCloud::from(vec![[0.0; 3]]).with_colors(vec![[1, 2, 3]])?;
    /// assert_eq!(cloud.colors_flat(), Some(&[1, 2, 3][..]));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn colors_flat(&self) -> Option<&[u8]> {
        self.colors().map(bytemuck::cast_slice)
    }
}

impl From<Vec<[f32; 3]>> for PointCloud {
    /// A cloud of these positions, reusing the vector's buffer.
    ///
    /// ```
    /// let cloud: vitreous::PointCloud = vec![[1.0, 2.0, 3.0]].into();
    /// assert_eq!(cloud.positions()[0].z, 3.0);
    /// ```
    fn from(positions: Vec<[f32; 3]>) -> Self {
        PointCloud::new(bytemuck::allocation::cast_vec::<[f32; 3], Point3<f32>>(positions))
    }
}

impl From<PointCloud> for Vec<[f32; 3]> {
    /// The positions, reusing the cloud's buffer (normals and colours are dropped).
    ///
    /// ```
    /// let cloud = vitreous::PointCloud::from(vec![[1.0, 2.0, 3.0]]);
    /// let positions: Vec<[f32; 3]> = cloud.into();
    /// assert_eq!(positions, vec![[1.0, 2.0, 3.0]]);
    /// ```
    fn from(cloud: PointCloud) -> Self {
        let (positions, _, _) = cloud.into_parts();
        bytemuck::allocation::cast_vec::<Point3<f32>, [f32; 3]>(positions)
    }
}
