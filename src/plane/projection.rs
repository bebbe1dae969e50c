//! Orthogonal projection of a cloud onto a plane.

use nalgebra::{Point3, Vector3};

use crate::cloud::PointCloud;
use crate::error::Result;
use crate::kernel::fill::{self, ElementMap};
use crate::kernel::finite::{first_non_finite, is_finite, non_finite_error};
use crate::kernel::parallel;
use crate::noise::WhiteNoise;
use crate::plane::Plane;

impl PointCloud {
    /// Every point moved to its closest point on `plane`, one-to-one and in
    /// input order, optionally with seeded Gaussian noise on each coordinate.
    ///
    /// Each projection is computed in f64 from the f32 input and rounded once
    /// to f32 (noise, when asked for, is added before that rounding). Colours
    /// are kept; normals, where the cloud has them, become the plane's unit
    /// normal. An empty cloud gives an empty cloud.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming
    /// `white_noise_standard_deviation` unless the noise's standard deviation
    /// is finite and `>= 0`; [`Error::NonFinitePoint`](crate::Error::NonFinitePoint)
    /// naming the first NaN or infinite position.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use vitreous::{Plane, PointCloud};
    ///
    /// let cloud = PointCloud::new(vec![Point3::new(1.0, 2.0, 3.0)]);
    /// let plane = Plane::from_coefficients([0.0, 0.0, 1.0, 0.0])?;
    /// let flat = cloud.project_onto_plane(&plane, None)?;
    /// assert_eq!(flat.positions()[0], Point3::new(1.0, 2.0, 0.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn project_onto_plane(&self, plane: &Plane, noise: Option<WhiteNoise>) -> Result<PointCloud> {
        if noise.is_some() {
            return self.clone().into_projected_onto_plane(plane, noise);
        }
        let projected = fill::map_into_fresh(self.positions(), &Projection(*plane))
            .map_err(|index| non_finite_error(self.positions(), index))?;
        let normals = self
            .normals()
            .map(|normals| vec![plane_normal_f32(plane); normals.len()]);
        PointCloud::from_parts(projected, normals, self.colors().map(<[_]>::to_vec))
    }

    /// [`PointCloud::project_onto_plane`] reusing this cloud's buffers: no
    /// allocation, which at 10M points saves most of the time a fresh buffer
    /// costs in page faults.
    ///
    /// # Errors
    /// As [`PointCloud::project_onto_plane`]; the cloud is consumed either way.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use vitreous::{Plane, PointCloud, WhiteNoise};
    ///
    /// let cloud = PointCloud::new(vec![Point3::new(0.0, 0.0, 3.0); 4]);
    /// let plane = Plane::from_point_normal([0.0, 0.0, 1.0], [0.0, 0.0, 1.0])?;
    /// let noisy = cloud.into_projected_onto_plane(&plane, Some(WhiteNoise::new(0.01, 7)))?;
    /// assert!(noisy.positions().iter().all(|p| (p.z - 1.0).abs() < 0.1));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn into_projected_onto_plane(
        mut self,
        plane: &Plane,
        noise: Option<WhiteNoise>,
    ) -> Result<PointCloud> {
        if let Some(noise) = &noise {
            noise.check()?;
        }
        match noise {
            None => fill::map_in_place(self.positions_mut(), &Projection(*plane))
                .map_err(|index| non_finite_error(self.positions(), index))?,
            Some(noise) => {
                let results = parallel::map_chunks_mut(self.positions_mut(), |chunk_index, chunk| {
                    project_chunk_with_noise(plane, noise, chunk_index, chunk)
                });
                first_non_finite(self.positions(), results)?;
            }
        }
        self.fill_normals(plane_normal_f32(plane));
        Ok(self)
    }
}

/// The plane's unit normal, rounded to f32.
fn plane_normal_f32(plane: &Plane) -> Vector3<f32> {
    plane.normal().cast::<f32>()
}

/// Orthogonal projection onto a plane, as an [`ElementMap`] for the
/// vectorised kernels: f64 arithmetic from the f32 input, rounded once.
struct Projection(Plane);

impl ElementMap for Projection {
    type In = Point3<f32>;
    type Out = Point3<f32>;

    #[inline(always)]
    fn map(&self, point: &Point3<f32>) -> Point3<f32> {
        let [x, y, z] = self.0.project_f32(point);
        Point3::new(x as f32, y as f32, z as f32)
    }

    #[inline(always)]
    fn is_valid(&self, point: &Point3<f32>) -> bool {
        is_finite(point)
    }
}

/// Projects one work unit in place and adds its noise stream; `Err` holds
/// the index of its first non-finite point (left unchanged, as is everything
/// after it).
fn project_chunk_with_noise(
    plane: &Plane,
    noise: WhiteNoise,
    chunk_index: usize,
    chunk: &mut [Point3<f32>],
) -> std::result::Result<(), usize> {
    let start = chunk_index * parallel::CHUNK_LEN;
    let mut sampler = noise.chunk_sampler(chunk_index);
    for (offset, point) in chunk.iter_mut().enumerate() {
        if !is_finite(point) {
            return Err(start + offset);
        }
        let [x, y, z] = plane.project_f32(point);
        *point = Point3::new(
            (x + sampler.sample()) as f32,
            (y + sampler.sample()) as f32,
            (z + sampler.sample()) as f32,
        );
    }
    Ok(())
}
