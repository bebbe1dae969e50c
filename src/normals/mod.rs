//! Surface normals by principal component analysis of each point's
//! neighbourhood: [`PointCloud::estimate_normals`] and
//! [`PointCloud::normal_estimates`], with the choices in
//! [`NormalEstimation`].
//!
//! The SDK estimates normals inside its FPFH, global registration and
//! point-to-plane ICP skills without naming the step; here it is a method
//! of its own, as in Open3D (`estimate_normals`) and PCL
//! (`NormalEstimation`).

mod eigen;
mod orient;

use std::borrow::Cow;

use nalgebra::{Matrix3, Point3, Vector3};

use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::neighbors::batch::Neighborhood;
use crate::neighbors::index::NeighborIndex;
use crate::neighbors::lists::{Neighbor, QuerySelf};

/// How the sign of each normal is chosen: a surface has two, and only the
/// scene can say which faces out.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NormalOrientation {
    /// Each normal faces this point, `n . (viewpoint - p) >= 0`: right for
    /// a scan in its sensor's frame, the sensor sitting at the origin. A
    /// normal exactly across the line of sight keeps the solver's sign.
    TowardsViewpoint(Point3<f64>),
    /// Consistent along the surface (Hoppe et al. 1992, Open3D's
    /// `orient_normals_consistent_tangent_plane(k)`): signs propagate along
    /// a minimum spanning tree of the `neighbors`-nearest graph weighted by
    /// `1 - |n_i . n_j|`, each normal flipped to agree with its parent's. Each connected part
    /// starts from its highest point (largest `z`, lowest index on ties),
    /// whose normal is turned to `+z`.
    ConsistentTangentPlane {
        /// Neighbours per point in the graph (at least 1).
        neighbors: usize,
    },
}

/// How [`PointCloud::estimate_normals`] finds each point's neighbourhood
/// and orients its normal.
///
/// The neighbourhood is the point itself and its nearest neighbours, at
/// most `max_neighbors` of them in all, only those within `search_radius`
/// (inclusive) when it is given: Open3D's `KDTreeSearchParamKNN` or, with a
/// radius, `KDTreeSearchParamHybrid`. The normal is the unit eigenvector of
/// the smallest eigenvalue of the neighbourhood's covariance (about its
/// mean, in f64), and the curvature the surface variation
/// `l0 / (l0 + l1 + l2)` of the eigenvalues `l0 <= l1 <= l2` (PCL's). A
/// neighbourhood of fewer than 3 points, or one along a line, has no plane:
/// its point gets a zero normal and a zero curvature (counted by
/// [`NormalEstimates::undetermined`]).
///
/// ```
/// use vitreous::{NormalEstimation, NormalOrientation};
///
/// let estimation = NormalEstimation::new()
///     .max_neighbors(20)
///     .search_radius(Some(0.05))
///     .orientation(NormalOrientation::TowardsViewpoint([0.0, 0.0, 1.0].into()));
/// assert_eq!(estimation.max_neighbors, 20);
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct NormalEstimation {
    /// Points in a neighbourhood at most, the point itself included
    /// (at least 3). Default 30.
    pub max_neighbors: usize,
    /// Only neighbours within this radius, when given (finite, `> 0`).
    /// Default `None`.
    pub search_radius: Option<f64>,
    /// How the normals are signed. Default towards the origin.
    pub orientation: NormalOrientation,
}

impl Default for NormalEstimation {
    fn default() -> Self {
        NormalEstimation {
            max_neighbors: 30,
            search_radius: None,
            orientation: NormalOrientation::TowardsViewpoint(Point3::origin()),
        }
    }
}

impl NormalEstimation {
    /// The defaults: 30 nearest points, no radius, towards the origin.
    ///
    /// ```
    /// assert_eq!(vitreous::NormalEstimation::new().max_neighbors, 30);
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets [`NormalEstimation::max_neighbors`].
    ///
    /// ```
    /// assert_eq!(vitreous::NormalEstimation::new().max_neighbors(10).max_neighbors, 10);
    /// ```
    #[must_use]
    pub fn max_neighbors(mut self, max_neighbors: usize) -> Self {
        self.max_neighbors = max_neighbors;
        self
    }

    /// Sets [`NormalEstimation::search_radius`].
    ///
    /// ```
    /// let estimation = vitreous::NormalEstimation::new().search_radius(Some(0.02));
    /// assert_eq!(estimation.search_radius, Some(0.02));
    /// ```
    #[must_use]
    pub fn search_radius(mut self, search_radius: Option<f64>) -> Self {
        self.search_radius = search_radius;
        self
    }

    /// Sets [`NormalEstimation::orientation`].
    ///
    /// ```
    /// use vitreous::NormalOrientation;
    /// let consistent = NormalOrientation::ConsistentTangentPlane { neighbors: 10 };
    /// assert_eq!(vitreous::NormalEstimation::new().orientation(consistent).orientation, consistent);
    /// ```
    #[must_use]
    pub fn orientation(mut self, orientation: NormalOrientation) -> Self {
        self.orientation = orientation;
        self
    }

    fn check(&self) -> Result<()> {
        if self.max_neighbors < 3 {
            return Err(Error::parameter(
                "max_neighbors",
                format!(
                    "must be at least 3 (a plane needs 3 points), got {}",
                    self.max_neighbors
                ),
            ));
        }
        if let Some(radius) = self.search_radius {
            crate::check::positive("search_radius", radius)?;
        }
        match self.orientation {
            NormalOrientation::TowardsViewpoint(viewpoint) if !viewpoint.iter().all(|c| c.is_finite()) => {
                Err(Error::parameter(
                    "orientation",
                    format!("the viewpoint must be finite, got {viewpoint}"),
                ))
            }
            NormalOrientation::ConsistentTangentPlane { neighbors: 0 } => Err(Error::parameter(
                "orientation",
                "the consistent orientation needs at least 1 neighbour, got 0",
            )),
            _ => Ok(()),
        }
    }
}

/// Each point's estimated normal and curvature, from
/// [`PointCloud::normal_estimates`].
///
/// ```
/// let scene = vitreous::synthetic::tabletop_cans(5_000, 1);
/// let estimates = scene.normal_estimates(&vitreous::NormalEstimation::new())?;
/// assert_eq!(estimates.normals().len(), scene.len());
/// assert!(estimates.curvatures().iter().all(|&c| (0.0..=1.0 / 3.0 + 1e-6).contains(&c)));
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct NormalEstimates {
    normals: Vec<Vector3<f32>>,
    curvatures: Vec<f32>,
    undetermined: usize,
}

impl NormalEstimates {
    /// The unit normals in cloud order (zero where undetermined).
    ///
    /// ```
    /// let scene = vitreous::synthetic::tabletop_cans(2_000, 1);
    /// let estimates = scene.normal_estimates(&vitreous::NormalEstimation::new())?;
    /// assert!(estimates.normals().iter().all(|n| (n.norm() - 1.0).abs() < 1e-6 || n.norm() == 0.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn normals(&self) -> &[Vector3<f32>] {
        &self.normals
    }

    /// The surface variation `l0 / (l0 + l1 + l2)` in cloud order: 0 on a
    /// plane, at most 1/3 (zero where undetermined).
    ///
    /// ```
    /// let scene = vitreous::synthetic::tabletop_cans(2_000, 1);
    /// let estimates = scene.normal_estimates(&vitreous::NormalEstimation::new())?;
    /// assert_eq!(estimates.curvatures().len(), 2_000);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn curvatures(&self) -> &[f32] {
        &self.curvatures
    }

    /// How many points had no plane (fewer than 3 neighbours, or all of
    /// them along a line).
    ///
    /// ```
    /// let line = vitreous::PointCloud::from((0..10).map(|i| [i as f32, 0.0, 0.0]).collect::<Vec<_>>());
    /// let estimates = line.normal_estimates(&vitreous::NormalEstimation::new().max_neighbors(4))?;
    /// assert_eq!(estimates.undetermined(), 10);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn undetermined(&self) -> usize {
        self.undetermined
    }

    /// The normals, for [`PointCloud::with_normals`].
    ///
    /// ```
    /// let scene = vitreous::synthetic::tabletop_cans(2_000, 1);
    /// let normals = scene.normal_estimates(&vitreous::NormalEstimation::new())?.into_normals();
    /// assert_eq!(normals.len(), 2_000);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn into_normals(self) -> Vec<Vector3<f32>> {
        self.normals
    }
}

/// One point's normal before orientation.
#[derive(Debug, Clone, Copy, Default)]
struct Estimate {
    normal: Vector3<f64>,
    curvature: f64,
    determined: bool,
}

impl PointCloud {
    /// The cloud with normals estimated as `estimation` says (replacing
    /// any it had); positions and colours unchanged.
    ///
    /// # Errors
    /// As [`PointCloud::normal_estimates`].
    ///
    /// ```
    /// use vitreous::{NormalEstimation, NormalOrientation};
    ///
    /// // A floor seen from a sensor above it: normals face up.
    /// let floor = vitreous::PointCloud::from(
    ///     (0..400).map(|i| [(i % 20) as f32 * 0.01, (i / 20) as f32 * 0.01, 0.0]).collect::<Vec<_>>(),
    /// );
    /// let sensor = NormalOrientation::TowardsViewpoint([0.1, 0.1, 1.0].into());
    /// let with_normals = floor.estimate_normals(&NormalEstimation::new().orientation(sensor))?;
    /// assert!(with_normals.normals().unwrap().iter().all(|n| (n.z - 1.0).abs() < 1e-6));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn estimate_normals(&self, estimation: &NormalEstimation) -> Result<PointCloud> {
        let normals = self.normal_estimates(estimation)?.into_normals();
        self.clone().with_normals(normals)
    }

    /// Each point's normal and curvature as `estimation` says (see
    /// [`NormalEstimation`] for the definitions), in cloud order; the same
    /// bytes for any thread count.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `max_neighbors` (below 3),
    /// `search_radius` (not finite and `> 0`) or `orientation` (a
    /// non-finite viewpoint, zero graph neighbours); [`Error::EmptyCloud`]
    /// and [`Error::NonFinitePoint`] as [`NeighborIndex::new`].
    ///
    /// ```
    /// let scene = vitreous::synthetic::tabletop_cans(5_000, 1);
    /// let estimates = scene.normal_estimates(&vitreous::NormalEstimation::new())?;
    /// assert_eq!(estimates.undetermined(), 0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn normal_estimates(&self, estimation: &NormalEstimation) -> Result<NormalEstimates> {
        estimation.check()?;
        normal_estimates_on(&NeighborIndex::new(self)?, self.positions(), estimation)
    }
}

/// The normal estimation of a skill that estimates normals only when the
/// cloud has none (the SDK's FPFH and registration skills): at most
/// `max_neighbors` points within `radius`, towards the origin, each checked
/// against the SDK name it is given with.
pub(crate) fn sdk_estimation(
    (radius_name, radius): (&'static str, f64),
    (max_name, max_neighbors): (&'static str, usize),
) -> Result<NormalEstimation> {
    crate::check::positive(radius_name, radius)?;
    if max_neighbors < 3 {
        return Err(Error::parameter(
            max_name,
            format!("must be at least 3 (a plane needs 3 points), got {max_neighbors}"),
        ));
    }
    Ok(NormalEstimation::new()
        .max_neighbors(max_neighbors)
        .search_radius(Some(radius)))
}

/// The normals of `cloud` (indexed by `index`) when it has them, checked
/// finite (an error naming `name`), else estimated as `estimation` says.
pub(crate) fn given_or_estimated<'c>(
    cloud: &'c PointCloud,
    index: &NeighborIndex<'_>,
    estimation: &NormalEstimation,
    name: &'static str,
) -> Result<Cow<'c, [Vector3<f32>]>> {
    match cloud.normals() {
        Some(normals) => {
            crate::kernel::finite::check_finite_normals(name, normals)?;
            Ok(Cow::Borrowed(normals))
        }
        None => Ok(Cow::Owned(
            normal_estimates_on(index, cloud.positions(), estimation)?.into_normals(),
        )),
    }
}

/// [`PointCloud::normal_estimates`] on an index already built over
/// `positions`, for skills that search the same cloud again afterwards.
/// `estimation` must be checked.
pub(crate) fn normal_estimates_on(
    index: &NeighborIndex<'_>,
    positions: &[Point3<f32>],
    estimation: &NormalEstimation,
) -> Result<NormalEstimates> {
    let neighborhood = match estimation.search_radius {
        Some(radius) => Neighborhood::Within {
            radius,
            max_neighbors: Some(estimation.max_neighbors),
        },
        None => Neighborhood::Nearest(estimation.max_neighbors.min(positions.len())),
    };
    let mut estimates = index.map_each(neighborhood, QuerySelf::Included, |_, neighbors| {
        estimate(positions, neighbors)
    })?;
    match estimation.orientation {
        NormalOrientation::TowardsViewpoint(viewpoint) => {
            orient::towards(positions, &mut estimates, viewpoint);
        }
        NormalOrientation::ConsistentTangentPlane { neighbors } => {
            orient::consistently(index, positions, &mut estimates, neighbors)?;
        }
    }
    Ok(NormalEstimates {
        normals: estimates.iter().map(|e| e.normal.cast::<f32>()).collect(),
        curvatures: estimates.iter().map(|e| e.curvature as f32).collect(),
        undetermined: estimates.iter().filter(|e| !e.determined).count(),
    })
}

/// The normal and curvature of the points `neighbors` of `positions`.
fn estimate(positions: &[Point3<f32>], neighbors: &[Neighbor]) -> Estimate {
    if neighbors.len() < 3 {
        return Estimate::default();
    }
    let at = |neighbor: &Neighbor| positions[neighbor.index as usize].coords.cast::<f64>();
    let mean = neighbors.iter().map(at).sum::<Vector3<f64>>() / neighbors.len() as f64;
    let mut covariance = Matrix3::zeros();
    for neighbor in neighbors {
        let offset = at(neighbor) - mean;
        covariance += offset * offset.transpose();
    }
    match eigen::smallest_eigenvector(&covariance) {
        Some((normal, [smallest, middle, largest])) => Estimate {
            normal,
            curvature: (smallest / (smallest + middle + largest)).max(0.0),
            determined: true,
        },
        None => Estimate::default(),
    }
}
