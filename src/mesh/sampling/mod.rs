//! Points on a mesh's surface: [`MeshSampling`], uniform by area
//! (`uniform.rs`) or thinned to a Poisson-disk set by weighted sample
//! elimination (`elimination.rs`).

mod elimination;
mod uniform;

use super::TriangleMesh;
use crate::cloud::PointCloud;
use crate::error::{Error, Result};

/// How [`TriangleMesh::sample_points`] spreads its points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshSamplingMethod {
    /// Independent points, each triangle drawn with probability
    /// proportional to its area, then a point uniform on it.
    Uniform,
    /// `initial_sampling_factor` times more uniform points (or the given
    /// initial cloud), thinned by weighted sample elimination (Yuksel 2015,
    /// as Open3D's `sample_points_poisson_disk`) to points that keep their
    /// distance from one another.
    PoissonDisk,
}

impl MeshSamplingMethod {
    /// The method of the SDK's `sampling_method` string.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `sampling_method` for a name
    /// other than `"uniform"` or `"poisson_disk"`.
    ///
    /// ```
    /// use vitreous::MeshSamplingMethod;
    /// assert_eq!(MeshSamplingMethod::from_name("poisson_disk")?, MeshSamplingMethod::PoissonDisk);
    /// assert!(MeshSamplingMethod::from_name("random").is_err());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "uniform" => Ok(MeshSamplingMethod::Uniform),
            "poisson_disk" => Ok(MeshSamplingMethod::PoissonDisk),
            other => Err(Error::parameter(
                "sampling_method",
                format!("must be \"uniform\" or \"poisson_disk\", got {other:?}"),
            )),
        }
    }
}

/// The parameters of [`TriangleMesh::sample_points`], named as the SDK's
/// `convert_mesh_to_point_cloud` names them (plus the seed it hides).
///
/// ```
/// use vitreous::{MeshSampling, MeshSamplingMethod};
///
/// let sampling = MeshSampling::new(500).sampling_method(MeshSamplingMethod::PoissonDisk).initial_sampling_factor(5);
/// assert_eq!(sampling.num_points, 500);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct MeshSampling {
    /// The number of points wanted (`> 0`).
    pub num_points: usize,
    /// Uniform (the default) or Poisson disk.
    pub sampling_method: MeshSamplingMethod,
    /// For Poisson disk: the uniform points drawn first, as a multiple of
    /// `num_points` (at least 2; the SDK's default of 1 fails on its
    /// server). Not used by uniform sampling.
    pub initial_sampling_factor: usize,
    /// For Poisson disk: the points to thin instead of the uniform draw
    /// (at least `num_points` of them). Not used by uniform sampling.
    pub initial_point_cloud: Option<PointCloud>,
    /// Each point's normal is its triangle's (true), or interpolated from
    /// the mesh's vertex normals (false, the default; the triangle's when
    /// the mesh has none).
    pub use_triangle_normal: bool,
    /// The seed of the uniform draw (the SDK's is fixed and hidden).
    pub seed: u64,
}

impl MeshSampling {
    /// The seed when none is given.
    pub const SDK_SEED: u64 = 0;

    /// `num_points` uniform points, vertex normals interpolated, seed
    /// [`MeshSampling::SDK_SEED`], and for Poisson disk a factor of 5.
    ///
    /// ```
    /// let sampling = vitreous::MeshSampling::new(1000);
    /// assert_eq!(sampling.seed, vitreous::MeshSampling::SDK_SEED);
    /// ```
    #[must_use]
    pub fn new(num_points: usize) -> Self {
        MeshSampling {
            num_points,
            sampling_method: MeshSamplingMethod::Uniform,
            initial_sampling_factor: 5,
            initial_point_cloud: None,
            use_triangle_normal: false,
            seed: Self::SDK_SEED,
        }
    }

    /// Sets [`MeshSampling::sampling_method`].
    ///
    /// ```
    /// let sampling = vitreous::MeshSampling::new(10).sampling_method(vitreous::MeshSamplingMethod::PoissonDisk);
    /// assert_eq!(sampling.sampling_method, vitreous::MeshSamplingMethod::PoissonDisk);
    /// ```
    #[must_use]
    pub fn sampling_method(mut self, sampling_method: MeshSamplingMethod) -> Self {
        self.sampling_method = sampling_method;
        self
    }

    /// Sets [`MeshSampling::initial_sampling_factor`].
    ///
    /// ```
    /// assert_eq!(vitreous::MeshSampling::new(10).initial_sampling_factor(3).initial_sampling_factor, 3);
    /// ```
    #[must_use]
    pub fn initial_sampling_factor(mut self, initial_sampling_factor: usize) -> Self {
        self.initial_sampling_factor = initial_sampling_factor;
        self
    }

    /// Sets [`MeshSampling::initial_point_cloud`].
    ///
    /// ```
    /// let seedling = vitreous::PointCloud::new(vec![nalgebra::Point3::origin(); 20]);
    /// assert!(vitreous::MeshSampling::new(10).initial_point_cloud(Some(seedling)).initial_point_cloud.is_some());
    /// ```
    #[must_use]
    pub fn initial_point_cloud(mut self, initial_point_cloud: Option<PointCloud>) -> Self {
        self.initial_point_cloud = initial_point_cloud;
        self
    }

    /// Sets [`MeshSampling::use_triangle_normal`].
    ///
    /// ```
    /// assert!(vitreous::MeshSampling::new(10).use_triangle_normal(true).use_triangle_normal);
    /// ```
    #[must_use]
    pub fn use_triangle_normal(mut self, use_triangle_normal: bool) -> Self {
        self.use_triangle_normal = use_triangle_normal;
        self
    }

    /// Sets [`MeshSampling::seed`].
    ///
    /// ```
    /// assert_eq!(vitreous::MeshSampling::new(10).seed(7).seed, 7);
    /// ```
    #[must_use]
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
}

impl TriangleMesh {
    /// `sampling.num_points` points on the surface, with normals (see
    /// [`MeshSampling::use_triangle_normal`]) and, when the mesh has vertex
    /// colours, colours interpolated like the normals (rounded). The same
    /// mesh, parameters and seed give the same bytes whatever the thread
    /// count.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `num_points` when 0,
    /// `initial_sampling_factor` below 2 for Poisson disk, `mesh` when it
    /// has no triangle of any area, `initial_point_cloud` when it holds
    /// fewer than `num_points` points.
    ///
    /// ```
    /// use vitreous::{MeshSampling, MeshSamplingMethod, TriangleMesh};
    ///
    /// let ball = TriangleMesh::sphere(1.0, 30)?;
    /// let points = ball.sample_points(&MeshSampling::new(2_000))?;
    /// assert_eq!(points.len(), 2_000);
    /// assert!(points.positions().iter().all(|p| (p.coords.norm() - 1.0).abs() < 0.01));
    /// let even = ball.sample_points(&MeshSampling::new(500).sampling_method(MeshSamplingMethod::PoissonDisk))?;
    /// assert_eq!(even.len(), 500);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn sample_points(&self, sampling: &MeshSampling) -> Result<PointCloud> {
        if sampling.num_points == 0 {
            return Err(Error::parameter("num_points", "must be > 0, got 0"));
        }
        match sampling.sampling_method {
            MeshSamplingMethod::Uniform => self.sample_uniformly(sampling.num_points, sampling),
            MeshSamplingMethod::PoissonDisk => {
                if sampling.initial_sampling_factor < 2 {
                    return Err(Error::parameter(
                        "initial_sampling_factor",
                        format!(
                            "must be at least 2 for \"poisson_disk\" (it thins that many times more points), got {}",
                            sampling.initial_sampling_factor
                        ),
                    ));
                }
                let initial = match &sampling.initial_point_cloud {
                    Some(cloud) if cloud.len() < sampling.num_points => {
                        return Err(Error::parameter(
                            "initial_point_cloud",
                            format!(
                                "has {} points, fewer than num_points ({})",
                                cloud.len(),
                                sampling.num_points
                            ),
                        ));
                    }
                    Some(cloud) => cloud.clone(),
                    None => {
                        let count = sampling
                            .num_points
                            .saturating_mul(sampling.initial_sampling_factor);
                        self.sample_uniformly(count, sampling)?
                    }
                };
                elimination::eliminate(&initial, sampling.num_points, self.surface_area())
            }
        }
    }
}
