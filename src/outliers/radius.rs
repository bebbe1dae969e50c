//! Radius outlier removal: a point is kept when at least `num_points`
//! points lie within `neighborhood_radius` of it.

use crate::check;
use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::neighbors::index::NeighborIndex;
use crate::neighbors::lists::QuerySelf;

/// Parameters of radius outlier removal
/// ([`PointCloud::remove_radius_outliers`]), named as the SDK's.
///
/// The SDK counts the *other* points within the radius, so by default a
/// point does not count itself ([`QuerySelf::Excluded`]). Open3D's
/// `remove_radius_outlier` counts it: [`RadiusOutlierRemoval::query_self`]
/// with [`QuerySelf::Included`] gives Open3D's answer for the same
/// `nb_points`.
///
/// ```
/// use vitreous::{QuerySelf, RadiusOutlierRemoval};
/// let params = RadiusOutlierRemoval::new(5, 0.02).query_self(QuerySelf::Included);
/// assert_eq!((params.num_points, params.query_self), (5, QuerySelf::Included));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct RadiusOutlierRemoval {
    /// How many neighbours a point needs to be kept: `> 0`.
    pub num_points: usize,
    /// The radius they must lie within (inclusive): finite and `> 0`, in the
    /// cloud's units.
    pub neighborhood_radius: f64,
    /// Whether a point counts among its own neighbours (default: no, as the SDK).
    pub query_self: QuerySelf,
}

impl RadiusOutlierRemoval {
    /// Keep a point with at least `num_points` other points within
    /// `neighborhood_radius`.
    ///
    /// ```
    /// let params = vitreous::RadiusOutlierRemoval::new(3, 1.5);
    /// assert_eq!(params.query_self, vitreous::QuerySelf::Excluded);
    /// ```
    #[must_use]
    pub fn new(num_points: usize, neighborhood_radius: f64) -> Self {
        RadiusOutlierRemoval {
            num_points,
            neighborhood_radius,
            query_self: QuerySelf::Excluded,
        }
    }

    /// Sets [`RadiusOutlierRemoval::query_self`].
    ///
    /// ```
    /// use vitreous::{QuerySelf, RadiusOutlierRemoval};
    /// assert_eq!(RadiusOutlierRemoval::new(3, 1.5).query_self(QuerySelf::Included).query_self, QuerySelf::Included);
    /// ```
    #[must_use]
    pub fn query_self(mut self, query_self: QuerySelf) -> Self {
        self.query_self = query_self;
        self
    }
}

impl PointCloud {
    /// The ascending indices of the points radius outlier removal keeps
    /// (see [`Partition::from_kept`](crate::Partition::from_kept) for both
    /// sides). Distances are those of [`NeighborIndex`] (exact on its
    /// centred f32 coordinates, the radius inclusive); the search stops at
    /// `num_points` neighbours, so a large radius costs no more than needed.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `num_points` (0) or
    /// `neighborhood_radius` (not finite and positive);
    /// [`Error::NonFinitePoint`].
    ///
    /// ```
    /// use vitreous::{PointCloud, RadiusOutlierRemoval};
    /// let cloud = PointCloud::from(vec![[0.0f32; 3], [0.5, 0.0, 0.0], [1.0, 0.0, 0.0], [9.0, 0.0, 0.0]]);
    /// assert_eq!(cloud.radius_inlier_indices(&RadiusOutlierRemoval::new(1, 0.5))?, vec![0, 1, 2]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn radius_inlier_indices(&self, params: &RadiusOutlierRemoval) -> Result<Vec<usize>> {
        if params.num_points == 0 {
            return Err(Error::parameter("num_points", "must be > 0, got 0"));
        }
        check::positive("neighborhood_radius", params.neighborhood_radius)?;
        if self.is_empty() {
            return Ok(Vec::new());
        }
        let index = NeighborIndex::new(self)?;
        let lists = index.within_radius_of_each(
            params.neighborhood_radius,
            Some(params.num_points),
            params.query_self,
        )?;
        Ok((0..self.len())
            .filter(|&point| lists.of(point).len() >= params.num_points)
            .collect())
    }

    /// The points radius outlier removal keeps, in order with every
    /// attribute. See [`PointCloud::radius_inlier_indices`].
    ///
    /// # Errors
    /// As [`PointCloud::radius_inlier_indices`].
    ///
    /// ```
    /// let scan = vitreous::synthetic::tabletop_cans(20_000, 1);
    /// let kept = scan.remove_radius_outliers(&vitreous::RadiusOutlierRemoval::new(4, 8.0))?;
    /// assert!(kept.len() < scan.len());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn remove_radius_outliers(&self, params: &RadiusOutlierRemoval) -> Result<PointCloud> {
        self.select(&self.radius_inlier_indices(params)?)
    }
}
