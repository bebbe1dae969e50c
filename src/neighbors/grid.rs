//! Points sorted into a uniform grid of cubic cells, for the k-nearest
//! search of [`crate::neighbors::search`].
//!
//! Cell keys are row-major (x fastest), so the cells of a block that share
//! a y and a z are one contiguous run of the sorted points. Within a cell,
//! points follow the Morton order of 8 x 8 x 8 sub-cells, so consecutive
//! queries are close and each one's reach is a good guess for the next.

use crate::kernel::fill::{self, ElementMap};
use crate::kernel::parallel;
use crate::kernel::simd;
use crate::neighbors::radix_sort;
use crate::neighbors::wide::LANES;

/// At most 2^18 cells along an axis, so a cell key and its sub-cell fit 64 bits.
const MAX_CELL_BITS: u32 = 18;

/// Fine cells whose points one task moves into a coarser grid.
const CELLS_PER_PART: usize = 2048;

/// Bits of the Morton code that orders points within a cell (8 x 8 x 8 sub-cells).
const SUB_CELL_BITS: u32 = 9;

/// Points sorted by grid cell, with the occupied cells' keys and ranges.
pub(crate) struct NeighborGrid {
    pub(crate) low: [f64; 3],
    pub(crate) cell_size: f64,
    pub(crate) dims: [u64; 3],
    /// Occupied cells' keys, ascending.
    pub(crate) cell_keys: Vec<u64>,
    /// Start of each occupied cell in the sorted arrays, then the point count.
    pub(crate) cell_starts: Vec<u32>,
    /// For every key up to the grid's cell count, the position in
    /// `cell_keys` of the first occupied cell at or after it, when the grid
    /// has few enough cells to afford it: a row's run is then two loads
    /// instead of two searches of the occupied keys.
    first_at_or_after: Option<Vec<u32>>,
    /// The points' x, y and z coordinates, each in cell order, then
    /// [`LANES`] infinities.
    pub(crate) coordinates: [Vec<f32>; 3],
    /// Each sorted point's id: its input index, or in a coarsened grid its
    /// position in the grid it was coarsened from.
    ids: Vec<u32>,
}

impl NeighborGrid {
    /// Sorts `points` (at most `u32::MAX`, all finite) into cells of
    /// `cell_size` (> 0) over their bounding box `low`..`high`, enlarged where
    /// the cell count would not fit a 64-bit key.
    pub(crate) fn new(points: &[[f32; 3]], low: [f64; 3], high: [f64; 3], cell_size: f64) -> Self {
        let extent = (0..3).map(|axis| high[axis] - low[axis]).fold(0.0, f64::max);
        let cell_size = cell_size
            .max(extent / f64::from(1u32 << MAX_CELL_BITS))
            .max(f64::MIN_POSITIVE);
        let dims = [0, 1, 2].map(|axis| ((high[axis] - low[axis]) / cell_size) as u64 + 1);
        let indexer = CellIndexer::new(low, cell_size, dims);
        let (cell_keys, cell_starts, original) = match sort_by_cell(points, &indexer) {
            SortedByCell::Packed { packed, index_bits } => {
                let index_mask = (1u64 << index_bits) - 1;
                cells_and_indices(
                    &packed,
                    |&packed| packed >> index_bits >> SUB_CELL_BITS,
                    |&packed| (packed & index_mask) as u32,
                )
            }
            SortedByCell::Pairs(pairs) => {
                cells_and_indices(&pairs, |&(key, _)| key >> SUB_CELL_BITS, |&(_, index)| index)
            }
        };
        let coordinates = gather_columns(&original, |index| points[index as usize]);
        NeighborGrid {
            low,
            cell_size,
            dims,
            first_at_or_after: first_at_or_after(&cell_keys, dims, points.len()),
            cell_keys,
            cell_starts,
            coordinates,
            ids: original,
        }
    }

    /// The same points in cells `factor` (>= 1) times as large along each
    /// axis, each made of whole cells of this grid: built by listing whole
    /// cells in order rather than sorting points again. Its points' ids are
    /// their positions in this grid.
    pub(crate) fn coarsened(&self, factor: u64) -> NeighborGrid {
        let dims = self.dims.map(|cells| cells.div_ceil(factor));
        let [nx, ny, _] = dims;
        let mut order: Vec<(u64, u32)> = parallel::map_collect_enumerated(&self.cell_keys, |cell, &key| {
            let [x, y, z] = self.cell_coordinates(key).map(|coordinate| coordinate / factor);
            ((z * ny + y) * nx + x, cell as u32)
        });
        parallel::sort_unstable_by_key(&mut order, |&pair| pair);
        let points = self.ids.len();
        let run = |fine: u32| {
            self.cell_starts[fine as usize] as usize..self.cell_starts[fine as usize + 1] as usize
        };
        let mut cell_keys = Vec::new();
        let mut cell_starts = Vec::new();
        let mut moved = 0;
        for &(key, fine) in &order {
            if cell_keys.last() != Some(&key) {
                cell_keys.push(key);
                cell_starts.push(moved as u32);
            }
            moved += run(fine).len();
        }
        cell_starts.push(points as u32);
        // The points move in parallel, a part of consecutive fine cells each.
        let parts: Vec<&[(u64, u32)]> = order.chunks(CELLS_PER_PART).collect();
        let lens: Vec<usize> = parts
            .iter()
            .map(|part| part.iter().map(|&(_, fine)| run(fine).len()).sum())
            .collect();
        let ids = fill::fill_pieces(&lens, |part, piece| {
            for &(_, fine) in parts[part] {
                let positions = run(fine);
                piece.extend(positions.start as u32..positions.end as u32);
            }
        });
        let columns = gather_columns(&ids, |position| {
            self.coordinates
                .each_ref()
                .map(|column| column[position as usize])
        });
        NeighborGrid {
            low: self.low,
            cell_size: self.cell_size * factor as f64,
            dims,
            first_at_or_after: first_at_or_after(&cell_keys, dims, points),
            cell_keys,
            cell_starts,
            coordinates: columns,
            ids,
        }
    }

    /// The three coordinate columns.
    pub(crate) fn columns(&self) -> [&[f32]; 3] {
        self.coordinates.each_ref().map(Vec::as_slice)
    }

    /// The id of each point, in cell order (see [`NeighborGrid::coarsened`]).
    pub(crate) fn ids(&self) -> &[u32] {
        &self.ids
    }

    /// The ids, without the rest of the grid.
    pub(crate) fn into_ids(self) -> Vec<u32> {
        self.ids
    }

    /// The cell coordinates of the cell holding `point`, clamped to the
    /// grid (a point outside it takes the nearest edge cell).
    pub(crate) fn cell_of(&self, point: [f32; 3]) -> [u64; 3] {
        [0, 1, 2].map(|axis| {
            let offset = (f64::from(point[axis]) - self.low[axis]) / self.cell_size;
            // In f64, clamped before the conversion, as `CellIndexer::key`
            // assigns the grid's own points.
            offset.clamp(0.0, (self.dims[axis] - 1) as f64) as u64
        })
    }

    /// Calls `run` with each row's run of point positions in the block of
    /// cells within `radius` cells of the cell at `coordinates`, advancing
    /// one cursor per row (`cursors` holds `(2 radius + 1)^2` of them, `None`
    /// before the first block): consecutive blocks move a few cells, so the
    /// cursors stay in cache.
    #[inline(always)]
    pub(crate) fn for_each_block_run(
        &self,
        coordinates: [u64; 3],
        radius: u64,
        cursors: &mut [Option<usize>],
        mut run: impl FnMut(std::ops::Range<usize>),
    ) {
        let [nx, ny, nz] = self.dims;
        let low_x = coordinates[0].saturating_sub(radius);
        let high_x = (coordinates[0] + radius).min(nx - 1);
        let side = 2 * radius + 1;
        for z in coordinates[2].saturating_sub(radius)..=(coordinates[2] + radius).min(nz - 1) {
            for y in coordinates[1].saturating_sub(radius)..=(coordinates[1] + radius).min(ny - 1) {
                let row = ((z + radius - coordinates[2]) * side + (y + radius - coordinates[1])) as usize;
                let row_start = (z * ny + y) * nx;
                run(self.row_run(&mut cursors[row], row_start + low_x, row_start + high_x + 1));
            }
        }
    }

    /// The positions of the points in the cells with keys `start..end` (one
    /// row of a block), read from the table of first cells when the grid
    /// has one, else found from the row's `cursor`, which moves to the
    /// first of those cells.
    #[inline(always)]
    pub(crate) fn row_run(&self, cursor: &mut Option<usize>, start: u64, end: u64) -> std::ops::Range<usize> {
        let cells = self.row_cells(cursor, start, end);
        self.cell_starts[cells.start] as usize..self.cell_starts[cells.end] as usize
    }

    /// The occupied cells with keys `start..end`, as positions in
    /// `cell_keys`, found as [`NeighborGrid::row_run`] finds them; the
    /// cursor's targets must not move back.
    #[inline(always)]
    pub(crate) fn row_cells(
        &self,
        cursor: &mut Option<usize>,
        start: u64,
        end: u64,
    ) -> std::ops::Range<usize> {
        if let Some(first) = &self.first_at_or_after {
            return first[start as usize] as usize..first[end as usize] as usize;
        }
        let at = advance(&self.cell_keys, *cursor, start);
        *cursor = Some(at);
        at..advance(&self.cell_keys, Some(at), end)
    }

    /// The planes bounding the block within `radius` cells of the cell at
    /// `coordinates`, per axis (low, high); infinite on a side where the grid
    /// has no cell beyond.
    #[inline(always)]
    pub(crate) fn block_faces(&self, coordinates: [u64; 3], radius: u64) -> [(f64, f64); 3] {
        [0, 1, 2].map(|axis| {
            let cell = coordinates[axis];
            let low = if cell > radius {
                self.low[axis] + (cell - radius) as f64 * self.cell_size
            } else {
                f64::NEG_INFINITY
            };
            let high = if cell + radius + 1 < self.dims[axis] {
                self.low[axis] + (cell + radius + 1) as f64 * self.cell_size
            } else {
                f64::INFINITY
            };
            (low, high)
        })
    }

    /// Whether the block within `radius` cells of the cell at `coordinates`
    /// covers the whole grid.
    pub(crate) fn block_covers_grid(&self, coordinates: [u64; 3], radius: u64) -> bool {
        (0..3).all(|axis| coordinates[axis] <= radius && coordinates[axis] + radius + 1 >= self.dims[axis])
    }

    /// The cell coordinates of an occupied cell's key.
    pub(crate) fn cell_coordinates(&self, key: u64) -> [u64; 3] {
        let [nx, ny, _] = self.dims;
        [key % nx, key / nx % ny, key / (nx * ny)]
    }
}

/// Cells per point up to which a grid keeps a table of every key's first
/// occupied cell: at most this many u32 entries a point.
const DENSE_CELLS_PER_POINT: u64 = 4;

/// The table of [`NeighborGrid`]'s `first_at_or_after` for the ascending
/// occupied `cell_keys` of a grid of `dims` cells holding `points`, or
/// `None` when the grid has more than [`DENSE_CELLS_PER_POINT`] cells a
/// point.
fn first_at_or_after(cell_keys: &[u64], dims: [u64; 3], points: usize) -> Option<Vec<u32>> {
    let cells = dims[0].checked_mul(dims[1])?.checked_mul(dims[2])?;
    if cells > DENSE_CELLS_PER_POINT.saturating_mul(points as u64) || cells >= u64::from(u32::MAX) {
        return None;
    }
    let mut first = Vec::with_capacity(cells as usize + 1);
    for (position, &key) in cell_keys.iter().enumerate() {
        first.resize(key as usize + 1, position as u32);
    }
    first.resize(cells as usize + 1, cell_keys.len() as u32);
    Some(first)
}

/// The first position at or after `from` (the start when `None`) of the
/// ascending `keys` whose key is `>= target`, by galloping from `from`: the
/// cursors move a few cells at a time, so this stays in cache.
#[inline(always)]
fn advance(keys: &[u64], from: Option<usize>, target: u64) -> usize {
    let Some(at) = from else {
        return keys.partition_point(|&key| key < target);
    };
    let mut low = at;
    let mut step = 1;
    while low < keys.len() && keys[low] < target {
        let high = (low + step).min(keys.len());
        if high == keys.len() || keys[high] >= target {
            return low + 1 + keys[low + 1..high].partition_point(|&key| key < target);
        }
        low = high;
        step *= 2;
    }
    low
}

/// The distinct cells of points `sorted` by cell (`cell_of` each), where
/// each starts (then the point count), and the input index of each point
/// (`index_of` each). Cell starts are found per work unit (a cell starts
/// where the cell differs from the point before) and joined in order.
fn cells_and_indices<T: Sync>(
    sorted: &[T],
    cell_of: impl Fn(&T) -> u64 + Sync + Send,
    index_of: impl Fn(&T) -> u32 + Sync + Send,
) -> (Vec<u64>, Vec<u32>, Vec<u32>) {
    let per_unit = parallel::map_chunks(sorted, |chunk_index, chunk| {
        let start = chunk_index * parallel::CHUNK_LEN;
        (start..start + chunk.len())
            .filter(|&position| position == 0 || cell_of(&sorted[position]) != cell_of(&sorted[position - 1]))
            .map(|position| (cell_of(&sorted[position]), position as u32))
            .unzip::<_, _, Vec<u64>, Vec<u32>>()
    });
    let keys: Vec<&[u64]> = per_unit.iter().map(|(keys, _)| keys.as_slice()).collect();
    let starts: Vec<&[u32]> = per_unit.iter().map(|(_, starts)| starts.as_slice()).collect();
    let mut cell_starts = fill::concat(&starts);
    cell_starts.push(sorted.len() as u32);
    let original = parallel::map_collect(sorted, index_of);
    (fill::concat(&keys), cell_starts, original)
}

/// The x, y and z columns of the points `point(source)` of `sources`, each
/// followed by the [`LANES`] infinities the search reads past a run: one
/// gather of whole points (a cache miss each) written straight into the
/// three columns (which start zeroed by the allocator, not by a pass of
/// their own).
fn gather_columns(sources: &[u32], point: impl Fn(u32) -> [f32; 3] + Sync) -> [Vec<f32>; 3] {
    let len = sources.len();
    let mut columns = [(); 3].map(|_| vec![0.0f32; len + LANES]);
    let [xs, ys, zs] = &mut columns;
    let parts: Vec<_> = xs[..len]
        .chunks_mut(parallel::CHUNK_LEN)
        .zip(ys[..len].chunks_mut(parallel::CHUNK_LEN))
        .zip(zs[..len].chunks_mut(parallel::CHUNK_LEN))
        .collect();
    parallel::map_parts(parts, |part, ((xs, ys), zs)| {
        let start = part * parallel::CHUNK_LEN;
        for (at, &source) in sources[start..start + xs.len()].iter().enumerate() {
            let [x, y, z] = point(source);
            xs[at] = x;
            ys[at] = y;
            zs[at] = z;
        }
    });
    for column in &mut columns {
        column[len..].fill(f32::INFINITY);
    }
    columns
}

/// Points in cell order: each one's sorting key (its cell's key, then its
/// sub-cell) and input index.
enum SortedByCell {
    /// Key above index in one `u64`, the index in the low `index_bits`.
    Packed { packed: Vec<u64>, index_bits: u32 },
    /// `(key, index)` pairs.
    Pairs(Vec<(u64, u32)>),
}

/// Every point's sorting key and input index, in cell order. A grid with
/// no more cells than points is sorted by counting (points of a cell in
/// input order, sub-cells ignored); otherwise key and index are packed into
/// one `u64` (key above index) where both fit, in place of the keys, and
/// sorted by the key's bits alone (stably, so equal keys stay in index
/// order); pairs are sorted otherwise.
fn sort_by_cell(points: &[[f32; 3]], indexer: &CellIndexer) -> SortedByCell {
    let index_bits = usize::BITS - points.len().leading_zeros();
    let [nx, ny, nz] = indexer.dims;
    let cells = nx * ny * nz;
    let key_bits = u64::BITS - cells.leading_zeros() + SUB_CELL_BITS;
    let mut keys = fill::map_into_fresh(points, indexer).expect("every point has a cell");
    if cells <= points.len() as u64 {
        SortedByCell::Pairs(count_by_cell(&keys, cells as usize))
    } else if key_bits + index_bits <= u64::BITS {
        parallel::map_chunks_mut(&mut keys, |chunk_index, chunk| {
            let start = chunk_index * parallel::CHUNK_LEN;
            for (index, key) in (start..).zip(chunk.iter_mut()) {
                *key = *key << index_bits | index as u64;
            }
        });
        SortedByCell::Packed {
            packed: radix_sort::sort_by_bits(keys, index_bits..index_bits + key_bits),
            index_bits,
        }
    } else {
        let mut pairs = parallel::map_collect_enumerated(&keys, |index, &key| (key, index as u32));
        drop(keys);
        parallel::sort_unstable_by_key(&mut pairs, |&pair| pair);
        SortedByCell::Pairs(pairs)
    }
}

/// [`sort_by_cell`] for a grid of at most as many cells as points.
fn count_by_cell(keys: &[u64], cells: usize) -> Vec<(u64, u32)> {
    let mut next = vec![0u32; cells + 1];
    for &key in keys {
        next[(key >> SUB_CELL_BITS) as usize + 1] += 1;
    }
    for cell in 1..=cells {
        next[cell] += next[cell - 1];
    }
    let mut sorted = vec![(0, 0); keys.len()];
    for (index, &key) in keys.iter().enumerate() {
        let cell = key >> SUB_CELL_BITS;
        let slot = &mut next[cell as usize];
        sorted[*slot as usize] = (cell << SUB_CELL_BITS, index as u32);
        *slot += 1;
    }
    sorted
}

/// Maps coordinates to row-major cell keys.
struct CellIndexer {
    low: [f64; 3],
    inverse_size: f64,
    dims: [u64; 3],
}

impl CellIndexer {
    fn new(low: [f64; 3], cell_size: f64, dims: [u64; 3]) -> Self {
        CellIndexer {
            low,
            inverse_size: 1.0 / cell_size,
            dims,
        }
    }

    /// The cell key of `point`, then the Morton code of its sub-cell.
    #[inline(always)]
    fn key(&self, point: &[f32; 3]) -> u64 {
        let [nx, ny, _] = self.dims;
        let mut cell = [0u64; 3];
        let mut sub_cell = 0;
        for axis in 0..3 {
            // Clamped: a point rounded to f32 may sit a hair below `low`.
            let offset = ((f64::from(point[axis]) - self.low[axis]) * self.inverse_size).max(0.0);
            cell[axis] = u64::from(simd::floor_to_u32(offset)).min(self.dims[axis] - 1);
            let eighth = u64::from(simd::floor_to_u32((offset - cell[axis] as f64) * 8.0)) & 7;
            sub_cell |= spread_3(eighth) << axis;
        }
        ((cell[2] * ny + cell[1]) * nx + cell[0]) << SUB_CELL_BITS | sub_cell
    }
}

impl ElementMap for CellIndexer {
    type In = [f32; 3];
    type Out = u64;

    #[inline(always)]
    fn map(&self, point: &[f32; 3]) -> u64 {
        self.key(point)
    }

    #[inline(always)]
    fn is_valid(&self, _point: &[f32; 3]) -> bool {
        true
    }
}

/// The three low bits of `bits` spread two apart: bit i moves to bit 3i.
#[inline(always)]
fn spread_3(bits: u64) -> u64 {
    (bits & 1) | (bits & 2) << 2 | (bits & 4) << 4
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    proptest! {
        #[test]
        fn the_table_of_first_cells_finds_the_runs_the_search_finds(
            points in prop::collection::vec(prop::array::uniform3(-5.0f32..5.0), 1..200),
            cell_size in 0.3f64..3.0,
            rows in prop::collection::vec((0u64..4096, 0u64..64), 1..50),
        ) {
            let grid = NeighborGrid::new(&points, [-5.0; 3], [5.0; 3], cell_size);
            let cells = grid.dims.iter().product::<u64>();
            // Asked as for a cloud large enough to afford the table.
            let table = first_at_or_after(&grid.cell_keys, grid.dims, 1 << 20)
                .expect("a grid of at most 35^3 cells affords the table for 2^20 points");
            prop_assert_eq!(table.len() as u64, cells + 1);
            for (start, len) in rows {
                let start = start % cells;
                let end = (start + len).min(cells);
                let searched = advance(&grid.cell_keys, None, start)..advance(&grid.cell_keys, None, end);
                prop_assert_eq!(table[start as usize] as usize..table[end as usize] as usize, searched);
            }
        }
    }

    #[test]
    fn points_a_hair_outside_the_box_take_the_edge_cells() {
        let indexer = CellIndexer::new([0.0; 3], 1.0, [4, 4, 4]);
        let below = [-1e-7f32, 0.5, 3.999];
        let beyond = [4.0000005f32, 2.5, 0.0];
        assert_eq!(indexer.key(&below) >> SUB_CELL_BITS, (3 * 4) * 4);
        assert_eq!(indexer.key(&beyond) >> SUB_CELL_BITS, 2 * 4 + 3);
    }
}
