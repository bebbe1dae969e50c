//! The k nearest of a query that the blocks of the index's own grid cannot
//! settle: an isolated point (a flying pixel above a table, a far lidar
//! return), whose k nearest lie beyond the 7 x 7 x 7 cells around it. The
//! blocks of a grid of cells [`ISOLATED_CELLS`] times as wide, built once
//! for the index when a batch query first meets such a point, settle most
//! of them; the k-d tree answers the rest.
//!
//! A k-d tree query costs more than measuring a whole coarse block at the
//! density such points live in, and a scan with many flying pixels spent
//! much of its k-nearest batch in the tree. The coarse blocks measure the
//! same f32 distances and rank the same keys, so the answer does not depend
//! on which of them settles it.

use crate::neighbors::index::NeighborIndex;
use crate::neighbors::lists::Neighbor;
use crate::neighbors::ranking::{Layer, Scratch, take_nearest};
use crate::neighbors::search::{MAX_CANDIDATES, block_limit};

/// Cells of the coarse grid, in cells of the index's own grid along each
/// axis: its block of 2 cells reaches 8 of the fine grid's around the
/// query's, past the fine grid's widest block of 3.
pub(super) const ISOLATED_CELLS: u64 = 4;

/// The widest block of the coarse grid searched before the tree.
const ISOLATED_BLOCK_RADIUS: u64 = 2;

impl NeighborIndex<'_> {
    /// The `k` nearest of `query` (skipping the point `skip`) into `found`,
    /// nearest first, ties by index, for a query whose blocks of the
    /// index's own grid did not settle it: from the coarse grid's blocks,
    /// or else from the k-d tree.
    pub(super) fn k_nearest_of_isolated(
        &self,
        query: [f32; 3],
        skip: Option<u32>,
        k: usize,
        scratch: &mut Scratch,
        found: &mut Vec<Neighbor>,
    ) {
        let settled = scratch.coarse_tally.worth_trying() && {
            let settled = self.k_nearest_on_coarse(query, skip, k, scratch, found);
            scratch.coarse_tally.record(settled);
            settled
        };
        if !settled {
            self.k_nearest_by_tree(query, skip, k, scratch, found);
        }
    }

    /// The `k` nearest of `query` (skipping `skip`) into `found` from the
    /// coarse grid's blocks of 1 and 2 cells around the query's; `false`
    /// when neither settles it, or when a block holds more than
    /// [`MAX_CANDIDATES`] points (an isolated point beside a dense
    /// surface, which the tree answers for less). As for the fine grid, k
    /// points surely nearer than every point outside the block settle it.
    pub(super) fn k_nearest_on_coarse(
        &self,
        query: [f32; 3],
        skip: Option<u32>,
        k: usize,
        scratch: &mut Scratch,
        found: &mut Vec<Neighbor>,
    ) -> bool {
        let coarse = self.coarse.get_or_init(|| self.grid.coarsened(ISOLATED_CELLS));
        let layer = Layer {
            grid: coarse,
            through: Some(self.grid.ids()),
        };
        let cell = coarse.cell_of(query);
        for radius in 1..=ISOLATED_BLOCK_RADIUS {
            let candidates: usize = scratch
                .layer_runs(layer, cell, radius)
                .iter()
                .map(|run| run.len())
                .sum();
            if candidates > MAX_CANDIDATES {
                return false;
            }
            let (covers, limit) = block_limit(coarse, cell, radius, query);
            scratch.block_keys(layer, cell, radius, query, skip, limit);
            if scratch.keys.len() >= k {
                take_nearest(&mut scratch.keys, k, found);
                return true;
            }
            if covers {
                break;
            }
        }
        false
    }
}

/// Tries before a task judges whether the coarse grid pays.
const TRIAL_QUERIES: u32 = 32;

/// How often the coarse grid has settled a task's isolated queries: where
/// it mostly fails (the far outliers of an object scan, alone for many
/// coarse cells), each try only adds its cost to the tree's, so a task
/// stops trying once it has settled fewer than one in four. Queries in
/// grid order are near each other, so one task's points are alike. The
/// answers are the same either way.
#[derive(Default)]
pub(crate) struct CoarseTally {
    tries: u32,
    settled: u32,
}

impl CoarseTally {
    /// Whether the next isolated query should try the coarse grid.
    fn worth_trying(&self) -> bool {
        self.tries < TRIAL_QUERIES || self.settled * 4 >= self.tries
    }

    /// Counts a try and whether it settled its query.
    fn record(&mut self, settled: bool) {
        self.tries += 1;
        self.settled += u32::from(settled);
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;

    use crate::cloud::PointCloud;
    use crate::neighbors::index::NeighborIndex;
    use crate::neighbors::lists::QuerySelf;
    use crate::neighbors::ranking::Scratch;

    /// A dense patch and a point a few patch widths above it: its blocks of
    /// the fine grid hold nothing, the coarse grid's hold the patch.
    fn patch_and_point() -> PointCloud {
        let mut points: Vec<Point3<f32>> = (0..40)
            .flat_map(|x| (0..40).map(move |y| Point3::new(x as f32 * 0.1, y as f32 * 0.1, 0.0)))
            .collect();
        points.push(Point3::new(2.0, 2.0, 3.0));
        PointCloud::new(points)
    }

    #[test]
    fn the_coarse_grid_settles_an_isolated_point_as_the_brute_force() {
        let cloud = patch_and_point();
        let index = NeighborIndex::new(&cloud).unwrap();
        let lonely = cloud.len() - 1;
        let query = index.grid_point(
            index
                .grid
                .ids()
                .iter()
                .position(|&id| id as usize == lonely)
                .unwrap(),
        );
        let cell = index.grid.cell_of(query);
        let (mut scratch, mut found) = (Scratch::default(), Vec::new());
        let skip = Some(lonely as u32);
        assert!(!index.k_nearest_in_blocks(query, cell, (skip, false), 6, &mut scratch, &mut found));
        assert!(index.k_nearest_on_coarse(query, skip, 6, &mut scratch, &mut found));
        let expected = index.k_nearest_of_each(6, QuerySelf::Excluded).unwrap();
        let mut brute: Vec<(f32, u32)> = (0..lonely)
            .map(|at| {
                let point =
                    index.grid_point(index.grid.ids().iter().position(|&id| id as usize == at).unwrap());
                let [dx, dy, dz] = [0, 1, 2].map(|axis| point[axis] - query[axis]);
                ((dx * dx + dy * dy) + dz * dz, at as u32)
            })
            .collect();
        brute.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let pairs: Vec<(f32, u32)> = found.iter().map(|n| (n.squared_distance, n.index)).collect();
        assert_eq!(pairs, brute[..6]);
        assert_eq!(expected.of(lonely), &found[..]);
    }
}
