//! Point-to-plane ICP ([`PointCloud::register_point_to_plane`] with
//! [`PointToPlaneIcp`]) and its robust kernels ([`RobustKernel`]).

use crate::check;
use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::normals::{given_or_estimated, sdk_estimation};
use crate::registration::Registration;
use crate::registration::closed_form::PlaneSums;
use crate::registration::correspondences::Target;
use crate::registration::icp::{Criteria, iterate};
use crate::registration::motion::Motion;

/// A robust kernel of point-to-plane ICP: the weight of a pair by its
/// residual `r` (the signed distance to the target's plane) at the scale
/// `k`, as Open3D defines them, applied by iteratively reweighted least
/// squares (each step weighs the pairs at the residuals of the pass before
/// it).
///
/// ```
/// use vitreous::RobustKernel;
///
/// assert_eq!(RobustKernel::from_name("huber_loss")?, RobustKernel::Huber);
/// assert_eq!(RobustKernel::Tukey.weight(2.0, 1.0), 0.0);
/// assert_eq!(RobustKernel::Huber.weight(2.0, 1.0), 0.5);
/// assert_eq!(RobustKernel::Cauchy.weight(1.0, 1.0), 0.5);
/// assert!(RobustKernel::from_name("l1").unwrap_err().to_string().contains("tukey_loss"));
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RobustKernel {
    /// Tukey's biweight, `(1 - (r/k)²)²` within `k`, 0 beyond: pairs
    /// farther than `k` from the plane do not count. The SDK's
    /// `"tukey_loss"`.
    Tukey,
    /// Huber's, 1 within `k`, `k / |r|` beyond. The SDK's `"huber_loss"`.
    Huber,
    /// Cauchy's (Lorentzian), `1 / (1 + (r/k)²)`. The SDK's `"cauchy_loss"`.
    Cauchy,
}

impl RobustKernel {
    /// The SDK's names, in the order its docs list them.
    ///
    /// ```
    /// assert_eq!(vitreous::RobustKernel::NAMES[0], "tukey_loss");
    /// ```
    pub const NAMES: [&'static str; 3] = ["tukey_loss", "huber_loss", "cauchy_loss"];

    /// The kernel of an SDK `loss_type` name.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `loss_type` for any other name,
    /// listing the three.
    ///
    /// ```
    /// assert_eq!(vitreous::RobustKernel::from_name("cauchy_loss")?, vitreous::RobustKernel::Cauchy);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn from_name(loss_type: &str) -> Result<Self> {
        match loss_type {
            "tukey_loss" => Ok(RobustKernel::Tukey),
            "huber_loss" => Ok(RobustKernel::Huber),
            "cauchy_loss" => Ok(RobustKernel::Cauchy),
            other => Err(Error::parameter(
                "loss_type",
                format!("must be one of {:?}, got {other:?}", Self::NAMES),
            )),
        }
    }

    /// The weight of a pair of residual `residual` at scale `scale` (`> 0`).
    ///
    /// ```
    /// assert_eq!(vitreous::RobustKernel::Tukey.weight(0.0, 0.01), 1.0);
    /// ```
    #[must_use]
    pub fn weight(self, residual: f64, scale: f64) -> f64 {
        let ratio = residual / scale;
        match self {
            RobustKernel::Tukey if ratio.abs() <= 1.0 => (1.0 - ratio * ratio).powi(2),
            RobustKernel::Tukey => 0.0,
            RobustKernel::Huber if ratio.abs() <= 1.0 => 1.0,
            RobustKernel::Huber => 1.0 / ratio.abs(),
            RobustKernel::Cauchy => 1.0 / (1.0 + ratio * ratio),
        }
    }
}

/// How [`PointCloud::register_point_to_plane`] runs point-to-plane ICP
/// (Chen and Medioni 1992), with the SDK's names.
///
/// Pairs are found as in [`crate::PointToPointIcp`]; each step minimises
/// the squared distances of the moved source points to the planes through
/// their target points, linearised in the rotation angles (Low 2004) and
/// solved in f64, each pair weighted by `robust_kernel` at the scale
/// `noise_standard_deviation` when a kernel is given. The target's normals
/// are used when it has them; otherwise they are estimated from at most
/// `normal_max_neighbors` points within `normal_search_radius` (their
/// sign does not matter here). Fitness and RMSE are point-to-point, as
/// Open3D measures them. The stopping criteria are those of
/// point-to-point ICP; fewer than 6 pairs (the step's unknowns) stop it.
///
/// ```
/// use vitreous::{PointToPlaneIcp, RobustKernel};
///
/// let icp = PointToPlaneIcp::new(0.05).robust_kernel(Some(RobustKernel::Tukey)).noise_standard_deviation(0.01);
/// assert_eq!((icp.normal_max_neighbors, icp.normal_search_radius), (30, 0.05));
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct PointToPlaneIcp {
    /// Where the source starts: the result includes it. Default the
    /// identity.
    pub initial_transformation_matrix: Motion,
    /// Steps at most (`> 0`). Default 50, the SDK's.
    pub max_iterations: usize,
    /// The farthest a pair may be apart (finite, `> 0`).
    pub max_correspondence_distance: f64,
    /// Points per neighbourhood when the target's normals are estimated
    /// (at least 3). Default 30, the SDK's.
    pub normal_max_neighbors: usize,
    /// The neighbourhood's radius when the target's normals are estimated
    /// (finite, `> 0`). Default 0.05, the SDK's.
    pub normal_search_radius: f64,
    /// The kernel weighing the pairs, none for plain least squares (the
    /// SDK's `use_robust_kernel` and `loss_type`). Default none.
    pub robust_kernel: Option<RobustKernel>,
    /// The kernel's scale `k`, in the clouds' units (finite, `> 0` with a
    /// kernel; unused without). Default 0, the SDK's.
    pub noise_standard_deviation: f64,
    /// As [`crate::PointToPointIcp::relative_fitness`]. Default `1e-6`.
    pub relative_fitness: f64,
    /// As [`crate::PointToPointIcp::relative_rmse`]. Default `1e-6`.
    pub relative_rmse: f64,
}

impl PointToPlaneIcp {
    /// Point-to-plane ICP with pairs at most `max_correspondence_distance`
    /// apart and the SDK's other defaults.
    ///
    /// ```
    /// assert_eq!(vitreous::PointToPlaneIcp::new(0.02).robust_kernel, None);
    /// ```
    #[must_use]
    pub fn new(max_correspondence_distance: f64) -> Self {
        PointToPlaneIcp {
            initial_transformation_matrix: Motion::identity(),
            max_iterations: 50,
            max_correspondence_distance,
            normal_max_neighbors: 30,
            normal_search_radius: 0.05,
            robust_kernel: None,
            noise_standard_deviation: 0.0,
            relative_fitness: 1e-6,
            relative_rmse: 1e-6,
        }
    }

    /// Sets [`PointToPlaneIcp::initial_transformation_matrix`].
    ///
    /// ```
    /// use vitreous::{Motion, PointToPlaneIcp};
    /// let icp = PointToPlaneIcp::new(1.0).initial_transformation_matrix(Motion::identity());
    /// assert_eq!(icp.initial_transformation_matrix, Motion::identity());
    /// ```
    #[must_use]
    pub fn initial_transformation_matrix(mut self, initial_transformation_matrix: Motion) -> Self {
        self.initial_transformation_matrix = initial_transformation_matrix;
        self
    }

    /// Sets [`PointToPlaneIcp::max_iterations`].
    ///
    /// ```
    /// assert_eq!(vitreous::PointToPlaneIcp::new(1.0).max_iterations(5).max_iterations, 5);
    /// ```
    #[must_use]
    pub fn max_iterations(mut self, max_iterations: usize) -> Self {
        self.max_iterations = max_iterations;
        self
    }

    /// Sets [`PointToPlaneIcp::max_correspondence_distance`].
    ///
    /// ```
    /// let icp = vitreous::PointToPlaneIcp::new(1.0).max_correspondence_distance(2.0);
    /// assert_eq!(icp.max_correspondence_distance, 2.0);
    /// ```
    #[must_use]
    pub fn max_correspondence_distance(mut self, max_correspondence_distance: f64) -> Self {
        self.max_correspondence_distance = max_correspondence_distance;
        self
    }

    /// Sets [`PointToPlaneIcp::normal_max_neighbors`].
    ///
    /// ```
    /// assert_eq!(vitreous::PointToPlaneIcp::new(1.0).normal_max_neighbors(12).normal_max_neighbors, 12);
    /// ```
    #[must_use]
    pub fn normal_max_neighbors(mut self, normal_max_neighbors: usize) -> Self {
        self.normal_max_neighbors = normal_max_neighbors;
        self
    }

    /// Sets [`PointToPlaneIcp::normal_search_radius`].
    ///
    /// ```
    /// assert_eq!(vitreous::PointToPlaneIcp::new(1.0).normal_search_radius(3.0).normal_search_radius, 3.0);
    /// ```
    #[must_use]
    pub fn normal_search_radius(mut self, normal_search_radius: f64) -> Self {
        self.normal_search_radius = normal_search_radius;
        self
    }

    /// Sets [`PointToPlaneIcp::robust_kernel`].
    ///
    /// ```
    /// use vitreous::{PointToPlaneIcp, RobustKernel};
    /// let icp = PointToPlaneIcp::new(1.0).robust_kernel(Some(RobustKernel::Cauchy));
    /// assert_eq!(icp.robust_kernel, Some(RobustKernel::Cauchy));
    /// ```
    #[must_use]
    pub fn robust_kernel(mut self, robust_kernel: Option<RobustKernel>) -> Self {
        self.robust_kernel = robust_kernel;
        self
    }

    /// Sets [`PointToPlaneIcp::noise_standard_deviation`].
    ///
    /// ```
    /// let icp = vitreous::PointToPlaneIcp::new(1.0).noise_standard_deviation(0.1);
    /// assert_eq!(icp.noise_standard_deviation, 0.1);
    /// ```
    #[must_use]
    pub fn noise_standard_deviation(mut self, noise_standard_deviation: f64) -> Self {
        self.noise_standard_deviation = noise_standard_deviation;
        self
    }

    /// Sets [`PointToPlaneIcp::relative_fitness`].
    ///
    /// ```
    /// assert_eq!(vitreous::PointToPlaneIcp::new(1.0).relative_fitness(0.0).relative_fitness, 0.0);
    /// ```
    #[must_use]
    pub fn relative_fitness(mut self, relative_fitness: f64) -> Self {
        self.relative_fitness = relative_fitness;
        self
    }

    /// Sets [`PointToPlaneIcp::relative_rmse`].
    ///
    /// ```
    /// assert_eq!(vitreous::PointToPlaneIcp::new(1.0).relative_rmse(0.0).relative_rmse, 0.0);
    /// ```
    #[must_use]
    pub fn relative_rmse(mut self, relative_rmse: f64) -> Self {
        self.relative_rmse = relative_rmse;
        self
    }

    /// The kernel at its scale, checked.
    fn kernel(&self) -> Result<Option<(RobustKernel, f64)>> {
        match self.robust_kernel {
            Some(kernel) => {
                if !(self.noise_standard_deviation.is_finite() && self.noise_standard_deviation > 0.0) {
                    return Err(Error::parameter(
                        "noise_standard_deviation",
                        format!(
                            "must be finite and > 0 with a robust kernel (it is the kernel's scale), got {}",
                            self.noise_standard_deviation
                        ),
                    ));
                }
                Ok(Some((kernel, self.noise_standard_deviation)))
            }
            None => {
                check::non_negative("noise_standard_deviation", self.noise_standard_deviation)?;
                Ok(None)
            }
        }
    }
}

impl PointCloud {
    /// The motion carrying this (source) cloud onto `target` by
    /// point-to-plane ICP as `icp` says, with its fit.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming a parameter of `icp` out of range
    /// (a kernel without a positive `noise_standard_deviation` among them);
    /// [`Error::EmptyCloud`] or [`Error::NonFinitePoint`] for either cloud;
    /// [`Error::Registration`] when fewer than 6 source points have a
    /// target point within the distance at the start.
    ///
    /// ```
    /// use vitreous::{Motion, PointToPlaneIcp, synthetic};
    ///
    /// let target = synthetic::tabletop_cans(20_000, 3);
    /// let turn = nalgebra::Isometry3::new([10.0, -5.0, 3.0].into(), [0.0, 0.02, 0.04].into());
    /// let source = target.transformed(&Motion::Rigid(turn.inverse()).affine())?;
    /// let icp = PointToPlaneIcp::new(30.0).normal_search_radius(15.0);
    /// let fit = source.register_point_to_plane(&target, &icp)?;
    /// let error = fit.transformation.isometry().inverse() * turn;
    /// assert!(error.rotation.angle() < 1e-3 && error.translation.vector.norm() < 0.5);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn register_point_to_plane(
        &self,
        target: &PointCloud,
        icp: &PointToPlaneIcp,
    ) -> Result<Registration> {
        let criteria = Criteria::checked(
            icp.max_iterations,
            icp.max_correspondence_distance,
            icp.relative_fitness,
            icp.relative_rmse,
        )?;
        let kernel = icp.kernel()?;
        let estimation = sdk_estimation(
            ("normal_search_radius", icp.normal_search_radius),
            ("normal_max_neighbors", icp.normal_max_neighbors),
        )?;
        let indexed = Target::new(target)?;
        let normals = given_or_estimated(target, &indexed.index, &estimation, "target_point_cloud")?;
        iterate(
            "point-to-plane ICP",
            &indexed,
            self,
            icp.initial_transformation_matrix,
            &criteria,
            6,
            || PlaneSums::new(&normals, kernel),
            PlaneSums::linearised_step,
        )
    }
}
