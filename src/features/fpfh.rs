//! Fast Point Feature Histograms (Rusu, Blodow and Beetz 2009) with
//! Open3D's definitions: [`PointCloud::fpfh_features`] and its options
//! [`Fpfh`].

use nalgebra::Point3;

use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::features::descriptors::Descriptors;
use crate::features::pair::{BINS, Histogram, LENGTH, Oriented, SUB_HISTOGRAM_SUM, simplified_histogram};
use crate::neighbors::batch::Neighborhood;
use crate::neighbors::index::NeighborIndex;
use crate::neighbors::lists::{Neighbor, QuerySelf};
use crate::normals::{NormalEstimation, given_or_estimated, sdk_estimation};

/// The neighbourhoods of [`PointCloud::fpfh_features`], with the SDK's
/// names and defaults (in the cloud's units, which the SDK's defaults
/// assume to be metres).
///
/// A point's feature neighbourhood is the point and its nearest neighbours
/// within `feature_radius` (inclusive), `feature_max_neighbors` points at
/// most counting itself: Open3D's `KDTreeSearchParamHybrid`, whose
/// `max_nn` counts the query point too. Normals the cloud already has are
/// used as they are; without normals they are estimated from the hybrid
/// neighbourhood of `normal_radius` and `normal_max_neighbors` (see
/// [`NormalEstimation`]), oriented towards the origin, as a sensor frame
/// would have it. The SDK does not say which it does; its registration
/// skills say normals are "estimated automatically if not already
/// present", and so here.
///
/// ```
/// let fpfh = vitreous::Fpfh::new().feature_radius(0.1).feature_max_neighbors(50);
/// assert_eq!((fpfh.feature_radius, fpfh.normal_radius), (0.1, 0.02));
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct Fpfh {
    /// The radius of the normal estimation (finite, `> 0`). Default 0.02.
    pub normal_radius: f64,
    /// Points in a normal's neighbourhood at most, itself included (at
    /// least 3: a plane needs 3 points). Default 20.
    pub normal_max_neighbors: usize,
    /// The radius of the feature neighbourhood (finite, `> 0`). Default
    /// 0.05.
    pub feature_radius: f64,
    /// Points in a feature neighbourhood at most, itself included (at
    /// least 1; with 1 no point has neighbours and every histogram is
    /// zero). Default 30.
    pub feature_max_neighbors: usize,
}

impl Default for Fpfh {
    fn default() -> Self {
        Fpfh {
            normal_radius: 0.02,
            normal_max_neighbors: 20,
            feature_radius: 0.05,
            feature_max_neighbors: 30,
        }
    }
}

impl Fpfh {
    /// The SDK's defaults: normals from 20 points within 0.02, features
    /// from 30 within 0.05.
    ///
    /// ```
    /// assert_eq!(vitreous::Fpfh::new().feature_max_neighbors, 30);
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets [`Fpfh::normal_radius`].
    ///
    /// ```
    /// assert_eq!(vitreous::Fpfh::new().normal_radius(0.5).normal_radius, 0.5);
    /// ```
    #[must_use]
    pub fn normal_radius(mut self, normal_radius: f64) -> Self {
        self.normal_radius = normal_radius;
        self
    }

    /// Sets [`Fpfh::normal_max_neighbors`].
    ///
    /// ```
    /// assert_eq!(vitreous::Fpfh::new().normal_max_neighbors(10).normal_max_neighbors, 10);
    /// ```
    #[must_use]
    pub fn normal_max_neighbors(mut self, normal_max_neighbors: usize) -> Self {
        self.normal_max_neighbors = normal_max_neighbors;
        self
    }

    /// Sets [`Fpfh::feature_radius`].
    ///
    /// ```
    /// assert_eq!(vitreous::Fpfh::new().feature_radius(0.2).feature_radius, 0.2);
    /// ```
    #[must_use]
    pub fn feature_radius(mut self, feature_radius: f64) -> Self {
        self.feature_radius = feature_radius;
        self
    }

    /// Sets [`Fpfh::feature_max_neighbors`].
    ///
    /// ```
    /// assert_eq!(vitreous::Fpfh::new().feature_max_neighbors(60).feature_max_neighbors, 60);
    /// ```
    #[must_use]
    pub fn feature_max_neighbors(mut self, feature_max_neighbors: usize) -> Self {
        self.feature_max_neighbors = feature_max_neighbors;
        self
    }

    /// Checks the parameters, giving the normal estimation for a cloud
    /// without normals.
    fn checked_estimation(&self) -> Result<NormalEstimation> {
        let estimation = sdk_estimation(
            ("normal_radius", self.normal_radius),
            ("normal_max_neighbors", self.normal_max_neighbors),
        )?;
        crate::check::positive("feature_radius", self.feature_radius)?;
        if self.feature_max_neighbors == 0 {
            return Err(Error::parameter("feature_max_neighbors", "must be > 0, got 0"));
        }
        Ok(estimation)
    }
}

impl PointCloud {
    /// One 33-bin FPFH descriptor per point, in cloud order, with the
    /// neighbourhoods of `fpfh`: Open3D's `compute_fpfh_feature` (and
    /// PCL's `FPFHEstimation`), bin for bin.
    ///
    /// Each point's *simplified* histogram (SPFH) bins, for every
    /// neighbour, the three angles of the Darboux frame of the pair (the
    /// frame taken at the point whose normal is nearer the line between
    /// them): 11 bins each for `theta` over `[-pi, pi)`, the cosines
    /// `alpha` and `phi` over `[-1, 1)`, the ends clamped, each
    /// sub-histogram summing to 100. A coincident neighbour, or one along
    /// the normal, has all three features 0. The FPFH of a point is the sum
    /// of its neighbours' SPFHs weighted by the inverse *squared* distance
    /// (Open3D's and PCL's weight; coincident neighbours left out), each
    /// sub-histogram scaled to sum to 100, plus the point's own SPFH: so
    /// each sub-histogram sums to 200, and a point without neighbours has
    /// a zero descriptor. Computed in f64; the same bytes for any thread
    /// count.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the parameter of `fpfh` out of
    /// range, or `point_cloud` when a given normal is not finite;
    /// [`Error::EmptyCloud`] and [`Error::NonFinitePoint`] as
    /// [`NeighborIndex::new`].
    ///
    /// ```
    /// let scene = vitreous::synthetic::tabletop_cans(5_000, 1);
    /// let fpfh = vitreous::Fpfh::new().normal_radius(15.0).feature_radius(30.0);
    /// let features = scene.fpfh_features(&fpfh)?;
    /// assert_eq!((features.len(), features.dimension()), (5_000, 33));
    /// let first: f32 = features.row(0)[..11].iter().sum();
    /// assert!((first - 200.0).abs() < 1e-3);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn fpfh_features(&self, fpfh: &Fpfh) -> Result<Descriptors> {
        let estimation = fpfh.checked_estimation()?;
        let index = NeighborIndex::new(self)?;
        let normals = given_or_estimated(self, &index, &estimation, "point_cloud")?;
        if fpfh.feature_max_neighbors == 1 {
            return Descriptors::new(LENGTH, vec![0.0; LENGTH * self.len()]);
        }
        let positions = self.positions();
        let neighborhood = Neighborhood::Within {
            radius: fpfh.feature_radius,
            max_neighbors: Some(fpfh.feature_max_neighbors - 1),
        };
        let oriented = |index: usize| Oriented {
            position: positions[index].coords.cast::<f64>(),
            normal: normals[index].cast::<f64>(),
        };
        let simplified = index.map_each(neighborhood, QuerySelf::Excluded, |point, neighbors| {
            simplified_histogram(
                oriented(point),
                neighbors.iter().map(|n| oriented(n.index as usize)),
            )
        })?;
        let fast = index.map_each(neighborhood, QuerySelf::Excluded, |point, neighbors| {
            fast_histogram(positions, &simplified, point, neighbors)
        })?;
        Descriptors::new(LENGTH, fast.iter().flat_map(|histogram| histogram.0).collect())
    }
}

/// The FPFH of `point` from the SPFHs `simplified` of every point.
fn fast_histogram(
    positions: &[Point3<f32>],
    simplified: &[Histogram],
    point: usize,
    neighbors: &[Neighbor],
) -> Histogram {
    if neighbors.is_empty() {
        return Histogram::default();
    }
    let at = |index: usize| positions[index].coords.cast::<f64>();
    let mut weighted = [0.0f64; LENGTH];
    for neighbor in neighbors {
        let index = neighbor.index as usize;
        let squared_distance = (at(index) - at(point)).norm_squared();
        if squared_distance == 0.0 {
            continue;
        }
        let weight = squared_distance.recip();
        for (sum, value) in weighted.iter_mut().zip(&simplified[index].0) {
            *sum += f64::from(*value) * weight;
        }
    }
    let scales: [f64; 3] = std::array::from_fn(|feature| {
        let sum: f64 = weighted[feature * BINS..(feature + 1) * BINS].iter().sum();
        if sum == 0.0 { 0.0 } else { SUB_HISTOGRAM_SUM / sum }
    });
    let own = &simplified[point].0;
    Histogram(std::array::from_fn(|bin| {
        (weighted[bin] * scales[bin / BINS] + f64::from(own[bin])) as f32
    }))
}
