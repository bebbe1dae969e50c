//! [`NeighborIndex`]: exact k-nearest, radius and hybrid search over a
//! cloud, on the uniform grid the outlier removal searches, with a k-d tree
//! for the queries the cells around them cannot settle. What the queries
//! return is in [`crate::neighbors::lists`], how candidates are ranked in
//! [`crate::neighbors::ranking`].

use std::num::NonZeroUsize;
use std::sync::OnceLock;

use kiddo::{KdTree, SquaredEuclidean};
use nalgebra::{Point3, Vector3};

use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::neighbors::centred::{Centred, centre};
use crate::neighbors::grid::NeighborGrid;
use crate::neighbors::lists::Neighbor;
use crate::neighbors::ranking::{Layer, Scratch, finish_radius, push_keys, take_nearest};
use crate::neighbors::scale::typical_kth_distance;
use crate::neighbors::search::block_limit;
use crate::neighbors::tree::NeighbourTree;
use crate::neighbors::wide::Wide;

/// Cell size of the grid, in typical distances to the 16th neighbour: a
/// query's 3 x 3 x 3 block then usually settles k up to a few dozen.
const CELL_NEIGHBORS: usize = 16;

/// Cell size in those distances (as the outlier removal's fine grid).
const CELLS_PER_DISTANCE: f64 = 2.0;

/// The widest block a k-nearest query tries before the k-d tree.
pub(super) const MAX_BLOCK_RADIUS: u64 = 3;

/// The previous query's squared reach times this is the first threshold a
/// k-nearest query tries: about 1.7 k candidates on a surface.
const REACH_MARGIN: f32 = 1.7;

/// Relative margin of the k-d tree's ball over its k-th distance.
const TREE_MARGIN: f32 = 1e-5;

/// An exact neighbour search over a cloud, built once and queried many
/// times: the k nearest of a point or of every point of the cloud, every
/// point within a radius, or at most k within a radius (Open3D's hybrid
/// search, the SDK's `*_max_neighbors` parameters).
///
/// The index borrows the cloud's positions and keeps a centred copy sorted
/// into a uniform grid (about 24 bytes a point). A query measures the points
/// of the cells around its own and answers when nothing outside them can be
/// nearer; a query the nearby cells cannot settle (an isolated point, a query
/// far outside the cloud) is answered by a k-d tree built on first need.
/// Batch queries run in parallel and give the same bytes for any thread
/// count. See [`Neighbor`] for how distances are measured and ordered.
///
/// ```
/// use vitreous::{NeighborIndex, PointCloud};
///
/// let cloud = PointCloud::from(vec![[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [5.0, 0.0, 0.0]]);
/// let index = NeighborIndex::new(&cloud)?;
/// let nearest = index.k_nearest([0.9, 0.0, 0.0], 2)?;
/// assert_eq!(nearest.iter().map(|n| n.index).collect::<Vec<_>>(), vec![1, 0]);
/// assert_eq!(index.within_radius([4.0, 0.0, 0.0], 1.0)?[0].index, 2);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub struct NeighborIndex<'a> {
    positions: &'a [Point3<f32>],
    /// The centroid the grid's coordinates are centred on.
    centroid: Vector3<f64>,
    pub(super) grid: NeighborGrid,
    tree: OnceLock<NeighbourTree>,
    /// A grid of cells [`crate::neighbors::isolated::ISOLATED_CELLS`] times
    /// as wide, built when a batch k-nearest query first needs it.
    pub(super) coarse: OnceLock<NeighborGrid>,
}

impl<'a> NeighborIndex<'a> {
    /// Indexes the positions of `cloud`.
    ///
    /// # Errors
    /// [`Error::EmptyCloud`] for an empty cloud; [`Error::NonFinitePoint`]
    /// for the first NaN or infinite position; [`Error::InvalidParameter`]
    /// naming `point_cloud` for more than `u32::MAX` points.
    ///
    /// ```
    /// let scene = vitreous::synthetic::tabletop_cans(2_000, 1);
    /// let index = vitreous::NeighborIndex::new(&scene)?;
    /// assert_eq!(index.len(), 2_000);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn new(cloud: &'a PointCloud) -> Result<Self> {
        let positions = cloud.positions();
        Self::check_cloud(positions)?;
        // The grid keeps the centred coordinates in its own columns; the
        // centred copy is dropped once the grid is built.
        let centred = Centred::of(positions)?;
        let cell_size = if positions.len() > CELL_NEIGHBORS {
            typical_kth_distance(&centred.points, CELL_NEIGHBORS) * CELLS_PER_DISTANCE
        } else {
            0.0
        };
        let grid = NeighborGrid::new(&centred.points, centred.low, centred.high, cell_size);
        Ok(NeighborIndex {
            positions,
            centroid: centred.centroid,
            grid,
            tree: OnceLock::new(),
            coarse: OnceLock::new(),
        })
    }

    /// The errors of [`NeighborIndex::new`] but a non-finite position's: an
    /// empty cloud, or one of 2^32 points or more.
    pub(crate) fn check_cloud(positions: &[Point3<f32>]) -> Result<()> {
        if positions.is_empty() {
            return Err(Error::EmptyCloud {
                operation: "neighbor index",
            });
        }
        if u32::try_from(positions.len()).is_err() {
            return Err(Error::parameter(
                "point_cloud",
                format!(
                    "has {} points; a neighbor index holds at most 2^32 - 1",
                    positions.len()
                ),
            ));
        }
        Ok(())
    }

    /// How many points the index holds.
    ///
    /// ```
    /// let cloud = vitreous::PointCloud::from(vec![[1.0f32, 2.0, 3.0]]);
    /// assert_eq!(vitreous::NeighborIndex::new(&cloud)?.len(), 1);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Always `false`: an index holds at least one point.
    ///
    /// ```
    /// let cloud = vitreous::PointCloud::from(vec![[1.0f32, 2.0, 3.0]]);
    /// assert!(!vitreous::NeighborIndex::new(&cloud)?.is_empty());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// The `k` points of the cloud nearest to `point`, nearest first (ties
    /// by index).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `k` when it is 0 or more than the
    /// cloud's points, or naming `point` when it is not finite.
    ///
    /// ```
    /// let cloud = vitreous::PointCloud::from(vec![[0.0f32; 3], [0.0, 0.0, 2.0], [0.0, 0.0, 2.0]]);
    /// let nearest = vitreous::NeighborIndex::new(&cloud)?.k_nearest([0.0, 0.0, 3.0], 2)?;
    /// assert_eq!((nearest[0].index, nearest[1].index), (1, 2));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn k_nearest(&self, point: impl Into<Point3<f64>>, k: usize) -> Result<Vec<Neighbor>> {
        self.check_k(k, self.len())?;
        let query = self.query_point(point.into())?;
        let mut scratch = Scratch::default();
        let mut found = Vec::with_capacity(k);
        let own_cell = self.grid.cell_of(query);
        if !self.k_nearest_in_blocks(query, own_cell, (None, false), k, &mut scratch, &mut found) {
            self.k_nearest_by_tree(query, None, k, &mut scratch, &mut found);
        }
        Ok(found)
    }

    /// Every point of the cloud within `radius` of `point` (inclusive),
    /// nearest first (ties by index).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `radius` unless it is finite and
    /// `> 0`, or naming `point` when it is not finite.
    ///
    /// ```
    /// let cloud = vitreous::PointCloud::from(vec![[0.0f32; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]);
    /// let near = vitreous::NeighborIndex::new(&cloud)?.within_radius([0.0, 0.0, 0.0], 1.0)?;
    /// assert_eq!(near.len(), 2);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn within_radius(&self, point: impl Into<Point3<f64>>, radius: f64) -> Result<Vec<Neighbor>> {
        crate::check::positive("radius", radius)?;
        let query = self.query_point(point.into())?;
        let mut found = Vec::new();
        self.search_radius(query, radius, &mut Scratch::default(), &mut found);
        Ok(found)
    }

    /// The points within `radius` of the centred `query` into `found`: on
    /// the grid's blocks when the radius spans few cells, else by the tree.
    fn search_radius(&self, query: [f32; 3], radius: f64, scratch: &mut Scratch, found: &mut Vec<Neighbor>) {
        if radius_span(&self.grid, radius) <= MAX_BLOCK_RADIUS {
            self.within_radius_of(Layer::fine(&self.grid), query, None, radius, None, scratch, found);
        } else {
            self.within_radius_by_tree(query, radius, scratch, found);
        }
    }

    pub(super) fn check_k(&self, k: usize, available: usize) -> Result<()> {
        if k == 0 || k > available {
            return Err(Error::parameter(
                "k",
                format!("must be > 0 and at most the {available} points available, got {k}"),
            ));
        }
        Ok(())
    }

    /// The f64 centroid of the indexed positions, which the search's
    /// coordinates are centred on.
    pub(crate) fn centroid(&self) -> Vector3<f64> {
        self.centroid
    }

    /// `point` in the index's centred frame.
    pub(super) fn query_point(&self, point: Point3<f64>) -> Result<[f32; 3]> {
        let centred = centre(&self.centroid, point);
        if centred.iter().all(|value| value.is_finite()) {
            Ok(centred)
        } else {
            Err(Error::parameter(
                "point",
                format!(
                    "must be finite (and within f32 range of the cloud), got {:?}",
                    point.coords.as_slice()
                ),
            ))
        }
    }

    /// The centred coordinates of the point at grid `position`.
    pub(super) fn grid_point(&self, position: usize) -> [f32; 3] {
        self.grid.coordinates.each_ref().map(|axis| axis[position])
    }

    /// The `k` nearest of `query` (skipping the point `skip`) into `found`,
    /// from blocks of 1 cell up to [`MAX_BLOCK_RADIUS`] around
    /// `cell`; `false` when none of them settles it. With `leave_sparse`,
    /// also `false` at once when the block of 1 cell holds fewer than `k`
    /// points in all: a batch query hands such a point (a flying pixel in
    /// empty space) to a coarser grid, which settles it for less than the
    /// 5 x 5 x 5 and 7 x 7 x 7 cells of this one would.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn k_nearest_in_blocks(
        &self,
        query: [f32; 3],
        cell: [u64; 3],
        (skip, leave_sparse): (Option<u32>, bool),
        k: usize,
        scratch: &mut Scratch,
        found: &mut Vec<Neighbor>,
    ) -> bool {
        for radius in 1..=MAX_BLOCK_RADIUS {
            // Only the points surely nearer than every point outside the
            // block can settle the query: k of them settle it, and the rest
            // of the block is never ranked (most of it, as the ball inside
            // a block is a fraction of its volume). The previous query's
            // reach, a little widened, is tried first: when k points are
            // within it, they are the k nearest, and far fewer are ranked.
            let (covers, limit) = block_limit(&self.grid, cell, radius, query);
            let guess = scratch
                .reach
                .map(|reach| reach * REACH_MARGIN)
                .filter(|&guess| guess < limit);
            for threshold in guess.into_iter().chain([limit]) {
                let enough = if radius == 1 {
                    scratch.copied_nearest_keys(&self.grid, (cell, query), skip, threshold, k)
                } else {
                    scratch.block_keys(Layer::fine(&self.grid), cell, radius, query, skip, threshold);
                    scratch.keys.len() >= k
                };
                if enough {
                    take_nearest(&mut scratch.keys, k, found);
                    scratch.reach = Some(found[found.len() - 1].squared_distance);
                    return true;
                }
            }
            if covers || (leave_sparse && radius == 1 && scratch.copied_len() < k) {
                break;
            }
        }
        false
    }

    /// The `k` nearest of `query` (skipping the point `skip`) from the k-d
    /// tree: its nearest one beyond the k wanted too, and when that one is
    /// clearly farther (far above any difference in rounding between the
    /// tree's distances and the grid's), the k are known and only measured
    /// again; otherwise every point within the k-th distance, so that ties
    /// are broken by index as on the grid.
    pub(super) fn k_nearest_by_tree(
        &self,
        query: [f32; 3],
        skip: Option<u32>,
        k: usize,
        scratch: &mut Scratch,
        found: &mut Vec<Neighbor>,
    ) {
        let tree = self.tree();
        let wanted = k + usize::from(skip.is_some());
        let nearest = tree
            .query(&query)
            .nearest_n::<SquaredEuclidean<f32>>(NonZeroUsize::new(wanted + 1).expect("k > 0"))
            .execute();
        let keys = &mut scratch.keys;
        if let [inner @ .., beyond] = &nearest[..]
            && inner.len() == wanted
            && inner[wanted - 1].distance * (1.0 + TREE_MARGIN) < beyond.distance
        {
            keys.clear();
            self.push_point_keys(query, inner.iter().map(|neighbor| neighbor.item), skip, keys);
        } else {
            let reach = nearest[..wanted.min(nearest.len())]
                .last()
                .map_or(0.0, |neighbor| neighbor.distance);
            self.keys_in_tree_ball(query, skip, reach, keys);
        }
        let k = k.min(keys.len());
        take_nearest(keys, k, found);
    }

    /// The tree over the grid's points (items are grid positions), built
    /// on first need.
    fn tree(&self) -> &NeighbourTree {
        self.tree.get_or_init(|| {
            let points: Vec<[f32; 3]> = (0..self.len())
                .map(|position| self.grid_point(position))
                .collect();
            KdTree::new_from_slice(&points).expect("the index holds fewer than 2^32 finite points")
        })
    }

    /// The sort keys of the points the tree finds within the squared
    /// distance `squared` of `query`, measured again as on the grid,
    /// skipping `skip`, into `keys`. The tree's ball is a little wider (far
    /// above any difference in rounding between its distances and these), so
    /// none is missed; the caller ranks and cuts them.
    fn keys_in_tree_ball(&self, query: [f32; 3], skip: Option<u32>, squared: f32, keys: &mut Vec<u64>) {
        let ball = (squared * (1.0 + TREE_MARGIN)).max(f32::MIN_POSITIVE);
        let answer = self
            .tree()
            .query(&query)
            .within::<SquaredEuclidean<f32>>(ball)
            .unsorted()
            .execute();
        keys.clear();
        self.push_point_keys(query, answer.iter().map(|neighbor| neighbor.item), skip, keys);
    }

    /// The sort keys of the points at grid `positions` (the tree's items),
    /// measured from `query` as on the grid, skipping `skip`, onto `keys`.
    fn push_point_keys(
        &self,
        query: [f32; 3],
        positions: impl Iterator<Item = u32>,
        skip: Option<u32>,
        keys: &mut Vec<u64>,
    ) {
        // One point at a time: the scalar loop.
        let scalar = Wide::new(false);
        for position in positions {
            let position = position as usize;
            push_keys(
                scalar,
                Layer::fine(&self.grid),
                query,
                std::slice::from_ref(&(position..position + 1)),
                skip,
                f32::INFINITY,
                keys,
            );
        }
    }

    /// Every point within `radius` of `query` (skipping `skip`), at most
    /// `max` of them, nearest first, into `found`: from the block of cells of
    /// `layer` that holds the whole ball.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn within_radius_of(
        &self,
        layer: Layer<'_>,
        query: [f32; 3],
        skip: Option<u32>,
        radius: f64,
        max: Option<usize>,
        scratch: &mut Scratch,
        found: &mut Vec<Neighbor>,
    ) {
        let cell = layer.grid.cell_of(query);
        let block = radius_span(layer.grid, radius);
        let threshold = ((radius * radius) as f32).next_up();
        scratch.block_keys(layer, cell, block, query, skip, threshold);
        finish_radius(&mut scratch.keys, radius, max, found);
    }

    /// [`NeighborIndex::within_radius_of`] from the k-d tree, for a radius
    /// of many cells.
    fn within_radius_by_tree(
        &self,
        query: [f32; 3],
        radius: f64,
        scratch: &mut Scratch,
        found: &mut Vec<Neighbor>,
    ) {
        self.keys_in_tree_ball(
            query,
            None,
            ((radius * radius) as f32).next_up(),
            &mut scratch.keys,
        );
        finish_radius(&mut scratch.keys, radius, None, found);
    }
}

/// How many cells of `grid` around a query's own the block holding a
/// ball of `radius` must reach: one more than the radius spans, with a
/// margin far above the rounding of the cell assignment.
pub(super) fn radius_span(grid: &NeighborGrid, radius: f64) -> u64 {
    (radius / grid.cell_size * (1.0 + 1e-5)).min(f64::from(u32::MAX)) as u64 + 1
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::neighbors::ranking::{key_of, neighbor_of};

    proptest! {
        #[test]
        fn the_trees_k_nearest_are_the_brute_force(
            // Whole coordinates tie at the k-th distance, so that both the
            // shortcut and the ball around the k-th are taken.
            points in prop_oneof![
                prop::collection::vec(prop::array::uniform3(-10.0f32..10.0), 2..200),
                prop::collection::vec(prop::array::uniform3((-3i32..3).prop_map(|v| v as f32)), 2..200),
            ],
            k in 1usize..24,
            excluded in any::<bool>(),
        ) {
            let cloud = PointCloud::from(points);
            let index = NeighborIndex::new(&cloud).unwrap();
            let ids = index.grid.ids();
            let k = k.min(index.len() - 1);
            let mut scratch = Scratch::default();
            let mut found = Vec::new();
            for position in 0..index.len() {
                let query = index.grid_point(position);
                let skip = excluded.then_some(ids[position]);
                found.clear();
                index.k_nearest_by_tree(query, skip, k, &mut scratch, &mut found);
                let mut keys: Vec<u64> = (0..index.len())
                    .filter(|&other| Some(ids[other]) != skip)
                    .map(|other| {
                        let point = index.grid_point(other);
                        let [dx, dy, dz] = [0, 1, 2].map(|axis| point[axis] - query[axis]);
                        key_of((dx * dx + dy * dy) + dz * dz, ids[other])
                    })
                    .collect();
                keys.sort_unstable();
                let expected: Vec<Neighbor> = keys[..k].iter().map(|&key| neighbor_of(key)).collect();
                prop_assert_eq!(&found, &expected, "position {}", position);
            }
        }
    }
}
