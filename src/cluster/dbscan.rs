//! DBSCAN (Ester, Kriegel, Sander and Xu 1996) in three parallel passes
//! whose outcome does not depend on their order: which points are core, the
//! connected parts of the core points, and the cluster each border point
//! joins. On a grid of cells whose diagonal is the radius
//! ([`super::cells`]) where the cloud's extent allows one; else on the
//! neighbour index, whose searches find the same neighbours.

use super::cells::labels_on_cells;
use super::parts::{self, NOISE};
use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::neighbors::batch::Neighborhood;
use crate::neighbors::centred::Centred;
use crate::neighbors::index::NeighborIndex;
use crate::neighbors::lists::QuerySelf;

/// DBSCAN's two parameters, for [`PointCloud::dbscan_labels`] and
/// [`PointCloud::dbscan_clusters`].
///
/// A point is *core* when at least `min_points` points lie within
/// `max_distance` of it (inclusive), the point itself counted, as
/// scikit-learn's `DBSCAN` and Open3D's `cluster_dbscan` count (the SDK
/// does not say). Core points within `max_distance` of each other share a
/// cluster; a point that is not core but lies within `max_distance` of a
/// core point is a *border* point of that core point's cluster; the rest
/// is noise. Distances are the neighbour index's (see
/// [`crate::Neighbor`]).
///
/// ```
/// let dbscan = vitreous::Dbscan::new(0.5, 10);
/// assert_eq!((dbscan.max_distance, dbscan.min_points), (0.5, 10));
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct Dbscan {
    /// The neighbourhood radius (finite, `> 0`).
    pub max_distance: f64,
    /// Points within the radius, the point itself included, that make a
    /// point core (at least 1).
    pub min_points: usize,
}

impl Dbscan {
    /// The parameters, checked when they are used.
    ///
    /// ```
    /// assert_eq!(vitreous::Dbscan::new(2.0, 5).min_points, 5);
    /// ```
    pub fn new(max_distance: f64, min_points: usize) -> Self {
        Dbscan {
            max_distance,
            min_points,
        }
    }

    fn check(&self) -> Result<()> {
        crate::check::positive("max_distance", self.max_distance)?;
        if self.min_points == 0 {
            return Err(Error::parameter("min_points", "must be > 0, got 0"));
        }
        Ok(())
    }
}

impl PointCloud {
    /// Each point's DBSCAN cluster (`None` for noise), in cloud order.
    ///
    /// Clusters are numbered `0, 1, ...` in the order of their lowest core
    /// point's index, so the labels are the same on every run and for any
    /// thread count. A border point within reach of core points of several
    /// clusters joins the one with the lowest number (scikit-learn gives it
    /// to whichever cluster its scan reached first).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `max_distance` (not finite and
    /// `> 0`) or `min_points` (0); [`Error::EmptyCloud`] and
    /// [`Error::NonFinitePoint`] as [`NeighborIndex::new`].
    ///
    /// ```
    /// use vitreous::{Dbscan, PointCloud};
    ///
    /// let cloud = PointCloud::from(vec![
    ///     [0.0f32, 0.0, 0.0], [0.1, 0.0, 0.0], [0.2, 0.0, 0.0],
    ///     [5.0, 0.0, 0.0],
    ///     [9.0, 0.0, 0.0], [9.1, 0.0, 0.0], [9.2, 0.0, 0.0],
    /// ]);
    /// let labels = cloud.dbscan_labels(&Dbscan::new(0.15, 3))?;
    /// assert_eq!(labels, vec![Some(0), Some(0), Some(0), None, Some(1), Some(1), Some(1)]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn dbscan_labels(&self, dbscan: &Dbscan) -> Result<Vec<Option<usize>>> {
        dbscan.check()?;
        NeighborIndex::check_cloud(self.positions())?;
        let centred = Centred::of(self.positions())?;
        let numbers = match labels_on_cells(&centred, dbscan.max_distance, dbscan.min_points) {
            Some(numbers) => numbers,
            None => {
                drop(centred);
                self.labels_by_index(dbscan)?
            }
        };
        Ok(numbers
            .into_iter()
            .map(|number| (number != NOISE).then_some(number as usize))
            .collect())
    }

    /// [`PointCloud::dbscan_labels`]'s numbers ([`NOISE`] for noise) from
    /// the neighbour index's searches: for clouds whose extent is too large
    /// against the radius for a grid of cells that small.
    pub(super) fn labels_by_index(&self, dbscan: &Dbscan) -> Result<Vec<u32>> {
        let index = NeighborIndex::new(self)?;
        let around = Neighborhood::Within {
            radius: dbscan.max_distance,
            max_neighbors: None,
        };
        // A point is core when its nearest `min_points` within the radius
        // are all there: the hybrid search settles that from the nearest
        // cells, without ranking the whole ball.
        let nearest = Neighborhood::Within {
            radius: dbscan.max_distance,
            max_neighbors: Some(dbscan.min_points),
        };
        let core = index.map_each(nearest, QuerySelf::Included, |_, neighbors| {
            neighbors.len() >= dbscan.min_points
        })?;
        let parent = parts::singletons(self.len());
        index.map_each_where(
            around,
            QuerySelf::Excluded,
            |point| core[point],
            |point, neighbors| {
                for neighbor in neighbors.iter().filter(|n| core[n.index as usize]) {
                    parts::link(&parent, point as u32, neighbor.index);
                }
            },
        )?;
        let numbers = parts::numbered(&core, &parent);
        let border = index.map_each_where(
            around,
            QuerySelf::Excluded,
            |point| !core[point],
            |_, neighbors| {
                neighbors
                    .iter()
                    .filter(|n| core[n.index as usize])
                    .map(|n| numbers[n.index as usize])
                    .min()
                    .unwrap_or(NOISE)
            },
        )?;
        Ok((0..self.len())
            .map(|point| {
                if core[point] {
                    numbers[point]
                } else {
                    border[point]
                }
            })
            .collect())
    }

    /// The DBSCAN clusters as clouds, numbered as
    /// [`PointCloud::dbscan_labels`] numbers them, each in cloud order with
    /// every attribute; noise dropped, and no clusters when everything is
    /// noise.
    ///
    /// # Errors
    /// As [`PointCloud::dbscan_labels`].
    ///
    /// ```
    /// let scene = vitreous::synthetic::tabletop_cans(5_000, 1);
    /// let clusters = scene.dbscan_clusters(&vitreous::Dbscan::new(20.0, 10))?;
    /// assert!(!clusters.is_empty());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn dbscan_clusters(&self, dbscan: &Dbscan) -> Result<Vec<PointCloud>> {
        let labels = self.dbscan_labels(dbscan)?;
        let count = labels.iter().flatten().max().map_or(0, |&last| last + 1);
        let mut members: Vec<Vec<usize>> = vec![Vec::new(); count];
        for (point, label) in labels.iter().enumerate() {
            if let Some(label) = label {
                members[*label].push(point);
            }
        }
        members.iter().map(|indices| self.select(indices)).collect()
    }
}
