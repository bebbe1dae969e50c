//! The points of the 3 x 3 x 3 block of cells around a query's cell, copied
//! into one contiguous run of columns padded to whole vectors, for the
//! nearest-within queries of registration and the k-nearest queries of the
//! index.
//!
//! Both visit their queries in cell order, so a block serves every query of
//! its cell: copied once, it is then measured in whole vectors with no
//! per-row bookkeeping, no partial vectors at the end of each row and no
//! second pass for the tie-break, which is what the row-by-row measure of
//! the block spends most of its time on.

use std::ops::Range;

use crate::kernel::simd;
use crate::neighbors::grid::NeighborGrid;
use crate::neighbors::ranking::Scratch;
use crate::neighbors::wide::Wide;

/// Lanes of the running (distance, index) minimum: whole AVX2 vectors of
/// f32 distances and u32 indices.
const LANES: usize = 8;

/// The copied block of one cell of one grid.
#[derive(Default)]
pub(crate) struct BlockCopy {
    /// The grid (by address) and the cell whose block this is.
    of: Option<(usize, [u64; 3])>,
    /// The block's positions, padded with infinities to whole vectors.
    columns: [Vec<f32>; 3],
    /// The block's point indices, padded with `u32::MAX`.
    ids: Vec<u32>,
    /// The planes bounding the block (as [`NeighborGrid::block_faces`]).
    faces: [(f64, f64); 3],
    /// Whether the block holds the whole grid.
    covers_grid: bool,
    /// How many points the block holds (before the padding).
    len: usize,
}

impl BlockCopy {
    /// The smallest squared distance from `query` among the points of the
    /// block around `cell` of `grid`, with the lowest index at that
    /// distance (infinity and `u32::MAX` for an empty block), measured as
    /// the ranking measures. The block is copied first unless it is this
    /// one's already.
    pub(crate) fn lowest_key(
        &mut self,
        grid: &NeighborGrid,
        cell: [u64; 3],
        query: [f32; 3],
        blocks: &mut Scratch,
    ) -> (f32, u32) {
        self.copy(grid, cell, blocks);
        let [xs, ys, zs] = &self.columns;
        simd::dispatch(LowestKey {
            columns: [xs, ys, zs],
            ids: &self.ids,
            query,
        })
    }

    /// The planes bounding the copied block (as
    /// [`NeighborGrid::block_faces`]).
    pub(crate) fn faces(&self) -> &[(f64, f64); 3] {
        &self.faces
    }

    /// How many points the copied block holds.
    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// Whether the copied block holds the whole grid.
    pub(crate) fn covers_grid(&self) -> bool {
        self.covers_grid
    }

    /// Makes this the copy of the block around `cell` of `grid` (kept when
    /// it is already).
    fn copy(&mut self, grid: &NeighborGrid, cell: [u64; 3], blocks: &mut Scratch) {
        if !self.holds(grid, cell) {
            self.fill(grid, cell, blocks.gather_runs(grid, cell, 1));
        }
    }

    /// Whether this is the copy of the block around `cell` of `grid`.
    pub(crate) fn holds(&self, grid: &NeighborGrid, cell: [u64; 3]) -> bool {
        self.of == Some((std::ptr::from_ref(grid) as usize, cell))
    }

    /// Makes this the copy of the block around `cell` of `grid`, whose
    /// runs of grid positions are `runs`.
    pub(crate) fn fill(&mut self, grid: &NeighborGrid, cell: [u64; 3], runs: &[Range<usize>]) {
        self.of = Some((std::ptr::from_ref(grid) as usize, cell));
        self.faces = grid.block_faces(cell, 1);
        self.covers_grid = grid.block_covers_grid(cell, 1);
        for column in &mut self.columns {
            column.clear();
        }
        self.ids.clear();
        let sources = grid.columns();
        let ids = grid.ids();
        for run in runs {
            for (column, source) in self.columns.iter_mut().zip(sources) {
                column.extend_from_slice(&source[run.clone()]);
            }
            self.ids.extend_from_slice(&ids[run.clone()]);
        }
        self.len = self.ids.len();
        let padded = self.len.next_multiple_of(LANES);
        for column in &mut self.columns {
            column.resize(padded, f32::INFINITY);
        }
        self.ids.resize(padded, u32::MAX);
    }

    /// The squared distances from `query` of the copied points within
    /// `threshold` of it, at the front of `near`, and their indices at the
    /// front of `near_ids`, measured as the ranking measures; returns how
    /// many.
    pub(crate) fn pack_within(
        &self,
        wide: Wide,
        (query, threshold): ([f32; 3], f32),
        near: &mut Vec<f32>,
        near_ids: &mut Vec<u32>,
    ) -> usize {
        let [xs, ys, zs] = &self.columns;
        wide.pack_within(
            ([xs, ys, zs], &self.ids),
            self.len,
            (query, threshold),
            near,
            near_ids,
        )
    }
}

/// The smallest (squared distance, index) pair from `query` of the points
/// in `columns` with indices `ids` (a whole number of vectors long): the
/// distance as the ranking measures it, ties to the lower index. A padding
/// lane, infinitely far, never wins.
struct LowestKey<'a> {
    columns: [&'a [f32]; 3],
    ids: &'a [u32],
    query: [f32; 3],
}

impl simd::Kernel for LowestKey<'_> {
    type Output = (f32, u32);

    #[inline(always)]
    fn run(self) -> (f32, u32) {
        let [xs, ys, zs] = self.columns;
        let [qx, qy, qz] = self.query;
        let mut distances = [f32::INFINITY; LANES];
        let mut indices = [u32::MAX; LANES];
        for (((x, y), z), id) in xs
            .chunks_exact(LANES)
            .zip(ys.chunks_exact(LANES))
            .zip(zs.chunks_exact(LANES))
            .zip(self.ids.chunks_exact(LANES))
        {
            for lane in 0..LANES {
                let [dx, dy, dz] = [x[lane] - qx, y[lane] - qy, z[lane] - qz];
                let squared = (dx * dx + dy * dy) + dz * dz;
                let nearer =
                    (squared < distances[lane]) | ((squared == distances[lane]) & (id[lane] < indices[lane]));
                distances[lane] = if nearer { squared } else { distances[lane] };
                indices[lane] = if nearer { id[lane] } else { indices[lane] };
            }
        }
        distances
            .into_iter()
            .zip(indices)
            .fold((f32::INFINITY, u32::MAX), |best, lane| {
                if lane.0 < best.0 || (lane.0 == best.0 && lane.1 < best.1) {
                    lane
                } else {
                    best
                }
            })
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;
    use proptest::prelude::*;

    use super::*;

    proptest! {
        #[test]
        fn the_lowest_key_is_the_brute_force_minimum(
            // Coarse coordinates make ties.
            points in prop::collection::vec(prop::array::uniform3((-4i32..4).prop_map(|v| v as f32 * 0.5)), 0..70),
            query in prop::array::uniform3(-3.0f32..3.0),
        ) {
            let len = points.len().next_multiple_of(LANES);
            let mut columns = [0, 1, 2].map(|axis| points.iter().map(|p| p[axis]).collect::<Vec<f32>>());
            for column in &mut columns {
                column.resize(len, f32::INFINITY);
            }
            // Indices in no particular order, as a block's are.
            let mut ids: Vec<u32> = (0..points.len() as u32).rev().collect();
            ids.resize(len, u32::MAX);
            let found = simd::dispatch(LowestKey {
                columns: [&columns[0], &columns[1], &columns[2]],
                ids: &ids,
                query,
            });
            let expected = points
                .iter()
                .zip(&ids)
                .map(|(p, &id)| {
                    let point = Point3::from(*p) - Point3::from(query);
                    ((point.x * point.x + point.y * point.y) + point.z * point.z, id)
                })
                .fold((f32::INFINITY, u32::MAX), |best, pair| {
                    if (pair.0, pair.1) < (best.0, best.1) { pair } else { best }
                });
            prop_assert_eq!(found, expected);
        }
    }
}
