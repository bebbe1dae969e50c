//! The nearest point of an index within a radius of an outside query, for
//! the correspondences of registration: one answer per query, found without
//! a list, and no search at all for a query whose ball misses the cloud.

use std::ops::Range;

use nalgebra::Point3;

use crate::error::Result;
use crate::kernel::{parallel, simd};
use crate::neighbors::block_copy::BlockCopy;
use crate::neighbors::centred::centre;
use crate::neighbors::index::{MAX_BLOCK_RADIUS, NeighborIndex};
use crate::neighbors::lists::Neighbor;
use crate::neighbors::radix_sort;
use crate::neighbors::ranking::{Scratch, key_of, neighbor_of};
use crate::neighbors::search::{inside_distance, squared_limit};

/// Lanes of the running minimum: wide enough for the compiler to keep
/// whole vectors of distances in flight.
const MINIMUM_LANES: usize = 8;

/// The squared distance of `point` from `query`, measured as the ranking
/// measures it.
#[inline(always)]
fn squared_distance(point: [f32; 3], query: [f32; 3]) -> f32 {
    let [dx, dy, dz] = [point[0] - query[0], point[1] - query[1], point[2] - query[2]];
    (dx * dx + dy * dy) + dz * dz
}

/// The smallest squared distance from `query` of the points of each of
/// `runs` (each into `minima`, infinity for an empty run), and
/// of them all: lane-wise minima that the compiler turns into vector code
/// when [`simd::dispatch`] compiles this for the CPU's vector instructions.
struct BlockMinimum<'a> {
    columns: [&'a [f32]; 3],
    runs: &'a [Range<usize>],
    query: [f32; 3],
    minima: &'a mut Vec<f32>,
}

impl simd::Kernel for BlockMinimum<'_> {
    type Output = f32;

    #[inline(always)]
    fn run(self) -> f32 {
        let [xs, ys, zs] = self.columns;
        self.minima.clear();
        let mut nearest = f32::INFINITY;
        for run in self.runs {
            let minimum = run_minimum([&xs[run.clone()], &ys[run.clone()], &zs[run.clone()]], self.query);
            self.minima.push(minimum);
            nearest = nearest.min(minimum);
        }
        nearest
    }
}

/// The smallest squared distance from `query` of the points in the three
/// coordinate `columns` (infinity for none).
#[inline(always)]
fn run_minimum(columns: [&[f32]; 3], query: [f32; 3]) -> f32 {
    let [xs, ys, zs] = columns;
    let mut lanes = [f32::INFINITY; MINIMUM_LANES];
    let whole = xs.len() / MINIMUM_LANES * MINIMUM_LANES;
    let (xs_whole, ys_whole, zs_whole) = (&xs[..whole], &ys[..whole], &zs[..whole]);
    for ((x, y), z) in xs_whole
        .chunks_exact(MINIMUM_LANES)
        .zip(ys_whole.chunks_exact(MINIMUM_LANES))
        .zip(zs_whole.chunks_exact(MINIMUM_LANES))
    {
        for lane in 0..MINIMUM_LANES {
            let squared = squared_distance([x[lane], y[lane], z[lane]], query);
            lanes[lane] = if squared < lanes[lane] {
                squared
            } else {
                lanes[lane]
            };
        }
    }
    let mut minimum = lanes.into_iter().fold(f32::INFINITY, f32::min);
    for at in whole..xs.len() {
        minimum = minimum.min(squared_distance([xs[at], ys[at], zs[at]], query));
    }
    minimum
}

/// A block's answer to a nearest-within query, when it settles it: the
/// sort key of its nearest point from `query` (squared distance `nearest`,
/// the lowest index at that distance from `lowest`) when that is within
/// the squared `threshold`, else `Some(None)`. The block, bounded by
/// `faces`, settles the query when nothing outside it can be nearer than
/// its nearest or, with none within the ball, when the ball lies inside;
/// and always when it `covers_grid`. `None` when it does not.
fn settled_by_block(
    query: [f32; 3],
    threshold: f32,
    nearest: f32,
    lowest: impl FnOnce() -> u32,
    faces: &[(f64, f64); 3],
    covers_grid: bool,
) -> Option<Option<u64>> {
    let best = (nearest <= threshold).then(|| key_of(nearest, lowest()));
    let reach = if best.is_some() { nearest } else { threshold };
    let surely_inside = squared_limit(inside_distance(query, faces).max(0.0));
    (covers_grid || reach <= surely_inside).then_some(best)
}

/// Reusable buffers of one task's nearest-within queries.
#[derive(Default)]
pub(crate) struct ClosestScratch {
    blocks: Scratch,
    /// The block of 1 cell around the last query's cell, copied whole.
    near: BlockCopy,
    /// Each run's smallest squared distance, for the tie-break.
    minima: Vec<f32>,
    found: Vec<Neighbor>,
}

impl NeighborIndex<'_> {
    /// `points` in the index's centred frame, as the nearest-within
    /// queries take them: computed once for a registration pass, which
    /// also orders them by cell.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming `point` for the first
    /// point that is not finite (or not within f32 range of the cloud).
    pub(crate) fn centred_queries(&self, points: &[Point3<f64>]) -> Result<Vec<[f32; 3]>> {
        let centroid = self.centroid();
        let queries = parallel::map_collect(points, |&point| centre(&centroid, point));
        match queries
            .iter()
            .position(|query| !query.iter().all(|value| value.is_finite()))
        {
            Some(first) => Err(self
                .query_point(points[first])
                .expect_err("the point is not finite")),
            None => Ok(queries),
        }
    }

    /// The point nearest to the centred `query` (from
    /// [`NeighborIndex::centred_queries`]) among those within `radius` of
    /// it (inclusive; finite and `> 0`), ties by index, as
    /// [`NeighborIndex::within_radius`] cut to one: the same measure, the
    /// same limit, the same order.
    pub(crate) fn nearest_within(
        &self,
        query: [f32; 3],
        radius: f64,
        buffers: &mut ClosestScratch,
    ) -> Option<Neighbor> {
        let limit = radius * radius;
        if self.squared_distance_to_grid(query) > limit {
            return None;
        }
        let threshold = (limit as f32).next_up();
        let ClosestScratch {
            blocks,
            near,
            minima,
            found,
        } = buffers;
        let cell = self.grid.cell_of(query);
        let (nearest, lowest) = near.lowest_key(&self.grid, cell, query, blocks);
        let settled = settled_by_block(
            query,
            threshold,
            nearest,
            || lowest,
            near.faces(),
            near.covers_grid(),
        )
        .or_else(|| self.nearest_in_blocks(query, cell, threshold, blocks, minima));
        let key = match settled {
            Some(key) => key,
            None => {
                found.clear();
                self.k_nearest_by_tree(query, None, 1, blocks, found);
                found
                    .first()
                    .map(|neighbor| key_of(neighbor.squared_distance, neighbor.index))
            }
        };
        key.map(neighbor_of)
            .filter(|neighbor| f64::from(neighbor.squared_distance) <= limit)
    }

    /// The smallest sort key within the squared distance `threshold` of
    /// `query`, from the blocks of 2 cells up to [`MAX_BLOCK_RADIUS`]
    /// around its `cell`, those of 1 cell that [`BlockCopy`] measures
    /// having left it open, as [`settled_by_block`] judges each; `None`
    /// when none settles it. One running minimum, no list: a
    /// correspondence needs one neighbour.
    fn nearest_in_blocks(
        &self,
        query: [f32; 3],
        cell: [u64; 3],
        threshold: f32,
        blocks: &mut Scratch,
        minima: &mut Vec<f32>,
    ) -> Option<Option<u64>> {
        let [xs, ys, zs] = self.grid.columns();
        let ids = self.grid.ids();
        for block in 2..=MAX_BLOCK_RADIUS {
            let runs = blocks.gather_runs(&self.grid, cell, block);
            let nearest = simd::dispatch(BlockMinimum {
                columns: [xs, ys, zs],
                runs,
                query,
                minima,
            });
            let lowest = || {
                runs.iter()
                    .zip(minima.iter())
                    .filter(|&(_, &minimum)| minimum == nearest)
                    .flat_map(|(run, _)| run.clone())
                    .filter(|&at| squared_distance([xs[at], ys[at], zs[at]], query) == nearest)
                    .map(|at| ids[at])
                    .min()
                    .expect("the minimum was found among these points")
            };
            let faces = self.grid.block_faces(cell, block);
            let settled = settled_by_block(
                query,
                threshold,
                nearest,
                lowest,
                &faces,
                self.grid.block_covers_grid(cell, block),
            );
            if settled.is_some() {
                return settled;
            }
        }
        None
    }

    /// The indices of the centred `queries` in the order of the grid cells
    /// they fall in (then by index): queries in that order meet the cells
    /// of their neighbours one after another, so the gathered block is
    /// reused and stays in cache. `previous`, an order of the same queries
    /// before they moved a little, is where the sort starts from: the order
    /// found is the same, and found faster.
    pub(crate) fn query_order(&self, queries: &[[f32; 3]], previous: Option<&[u32]>) -> Vec<u32> {
        let [nx, ny, nz] = self.grid.dims;
        let cells = nx.saturating_mul(ny).saturating_mul(nz);
        if previous.is_none() && cells <= u64::from(u32::MAX) {
            // Cell keys above indices already ascending: a stable radix
            // sort by the key's bits gives the same order for less than
            // comparing whole pairs.
            let key_bits = (u64::BITS - (cells.max(2) - 1).leading_zeros()).max(1);
            let packed = parallel::map_collect_enumerated(queries, |index, &query| {
                let [x, y, z] = self.grid.cell_of(query);
                ((z * ny + y) * nx + x) << 32 | index as u64
            });
            let sorted = radix_sort::sort_by_bits(packed, 32..32 + key_bits);
            return parallel::map_collect(&sorted, |&value| value as u32);
        }
        let keyed_at = |index: usize| {
            let [x, y, z] = self.grid.cell_of(queries[index]);
            ((z * ny + y) * nx + x, index as u32)
        };
        let mut keyed: Vec<(u64, u32)> = match previous {
            Some(order) if order.len() == queries.len() => {
                parallel::map_collect(order, |&index| keyed_at(index as usize))
            }
            _ => parallel::map_collect_enumerated(queries, |index, _| keyed_at(index)),
        };
        parallel::sort_by_key(&mut keyed, |&pair| pair);
        keyed.into_iter().map(|(_, index)| index).collect()
    }

    /// The squared distance from the centred `query` to the box of the
    /// grid's cells (which holds every point), a little less than exact so
    /// that a query it rejects is surely farther than any point.
    fn squared_distance_to_grid(&self, query: [f32; 3]) -> f64 {
        let grid = &self.grid;
        let squared: f64 = (0..3)
            .map(|axis| {
                let low = grid.low[axis];
                let high = low + grid.dims[axis] as f64 * grid.cell_size;
                let value = f64::from(query[axis]);
                let gap = (low - value).max(value - high).max(0.0);
                gap * gap
            })
            .sum();
        squared * (1.0 - 1e-6)
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::cloud::PointCloud;

    proptest! {
        #[test]
        fn the_nearest_within_is_the_first_of_the_radius_search(
            // Coarse coordinates make duplicates and ties.
            points in prop_oneof![
                prop::collection::vec(prop::array::uniform3(-10.0f32..10.0), 1..300),
                prop::collection::vec(prop::array::uniform3((-8i32..8).prop_map(|v| v as f32 * 0.5)), 1..300),
            ],
            queries in prop::collection::vec(prop::array::uniform3(-12.0f64..12.0), 1..60),
            radius in prop_oneof![0.01f64..1.0, 1.0f64..50.0],
        ) {
            let cloud = PointCloud::from(points.clone());
            let index = NeighborIndex::new(&cloud).unwrap();
            let mut buffers = ClosestScratch::default();
            // In the order registration visits them too, where the blocks'
            // row cursors move only forward.
            let points: Vec<Point3<f64>> = queries.iter().map(|&q| q.into()).collect();
            let centred = index.centred_queries(&points).unwrap();
            let order = index.query_order(&centred, None);
            let reversed: Vec<u32> = (0..points.len() as u32).rev().collect();
            prop_assert_eq!(&index.query_order(&centred, Some(&reversed)), &order);
            for at in (0..queries.len()).chain(order.iter().map(|&i| i as usize)) {
                let found = index.nearest_within(centred[at], radius, &mut buffers);
                let listed = index.within_radius(queries[at], radius).unwrap();
                prop_assert_eq!(found, listed.first().copied());
            }
        }
    }
}
