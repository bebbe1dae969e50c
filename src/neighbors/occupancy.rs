//! Which cells of a grid hold a point of some chosen set, at every
//! power-of-two coarsening, as bitmaps: enough to show cheaply that none of
//! those points lies within a distance of a query.
//!
//! The isolated points of a cloud (flying pixels, far returns, far
//! outliers) usually find their k nearest among themselves; this shows for
//! each one that no other point of the cloud can be nearer than the k-th of
//! those, by looking at the few cells of one coarsening that the query's
//! ball touches rather than at the points in them.

use crate::neighbors::grid::NeighborGrid;
use crate::neighbors::search::FACE_MARGIN;

/// The finest coarsening kept has at most this many cells a point of the
/// grid (and at least [`FEWEST_BITS`]): the bitmaps stay a few bytes a
/// point.
const BITS_PER_POINT: usize = 16;

/// The finest coarsening may always have this many cells.
const FEWEST_BITS: usize = 1 << 16;

/// A query's ball is looked at on the finest coarsening whose cells are at
/// least its radius over this: finer cells bound the distance to their
/// points more tightly, coarser ones take fewer rows to read.
const CELLS_PER_RADIUS: f64 = 4.0;

/// One coarsening: a bit per cell, rows of x padded to whole words.
struct Level {
    /// How many fine cells along each axis a cell spans, as a power of two.
    shift: u32,
    dims: [u64; 3],
    words_per_row: usize,
    bits: Vec<u64>,
}

impl Level {
    fn empty(shift: u32, fine_dims: [u64; 3]) -> Self {
        let dims = fine_dims.map(|cells| cells.div_ceil(1 << shift));
        let words_per_row = dims[0].div_ceil(64) as usize;
        Level {
            shift,
            dims,
            words_per_row,
            bits: vec![0; words_per_row * (dims[1] * dims[2]) as usize],
        }
    }

    fn word_count(shift: u32, fine_dims: [u64; 3]) -> u64 {
        let dims = fine_dims.map(|cells| cells.div_ceil(1 << shift));
        dims[0]
            .div_ceil(64)
            .saturating_mul(dims[1])
            .saturating_mul(dims[2])
    }

    fn set(&mut self, [x, y, z]: [u64; 3]) {
        let word = (z * self.dims[1] + y) as usize * self.words_per_row + (x / 64) as usize;
        self.bits[word] |= 1 << (x % 64);
    }

    /// The same cells on the coarsening twice as coarse.
    fn coarser(&self, fine_dims: [u64; 3]) -> Level {
        let mut coarser = Level::empty(self.shift + 1, fine_dims);
        for row in 0..self.dims[1] * self.dims[2] {
            let [y, z] = [row % self.dims[1], row / self.dims[1]];
            let start = row as usize * self.words_per_row;
            for (index, &word) in self.bits[start..start + self.words_per_row].iter().enumerate() {
                let mut rest = word;
                while rest != 0 {
                    let x = index as u64 * 64 + u64::from(rest.trailing_zeros());
                    rest &= rest - 1;
                    coarser.set([x / 2, y / 2, z / 2]);
                }
            }
        }
        coarser
    }

    /// The marked cells among `low..=high` of the row at `y`, `z`, in order.
    fn row_marks(&self, [y, z]: [u64; 2], low: u64, high: u64) -> impl Iterator<Item = u64> + '_ {
        let start = (z * self.dims[1] + y) as usize * self.words_per_row;
        let row = &self.bits[start..start + self.words_per_row];
        (low / 64..=high / 64).flat_map(move |index| {
            let first = index * 64;
            let mut rest = row[index as usize];
            if first < low {
                rest &= u64::MAX << (low - first);
            }
            if high < first + 63 {
                rest &= u64::MAX >> (first + 63 - high);
            }
            std::iter::from_fn(move || {
                (rest != 0).then(|| {
                    let bit = rest.trailing_zeros();
                    rest &= rest - 1;
                    first + u64::from(bit)
                })
            })
        })
    }
}

/// The cells of a grid holding a point of a chosen set, at every
/// coarsening from the finest that fits [`BITS_PER_POINT`] up to one cell.
pub(crate) struct Occupancy {
    low: [f64; 3],
    cell_size: f64,
    levels: Vec<Level>,
}

impl Occupancy {
    /// The cells of `grid` holding a point at a position not in `excluded`
    /// (positions in `grid`, ascending).
    pub(crate) fn of_others(grid: &NeighborGrid, excluded: &[u32]) -> Self {
        let fine_dims = grid.dims;
        let most_words = (grid.ids().len() * BITS_PER_POINT).max(FEWEST_BITS) as u64 / 64;
        let mut shift = 0;
        while Level::word_count(shift, fine_dims) > most_words {
            shift += 1;
        }
        let mut finest = Level::empty(shift, fine_dims);
        let mut next_excluded = excluded.iter().peekable();
        for (cell, &key) in grid.cell_keys.iter().enumerate() {
            let end = grid.cell_starts[cell + 1];
            let mut excluded_here = 0;
            while next_excluded.next_if(|&&position| position < end).is_some() {
                excluded_here += 1;
            }
            if excluded_here < end - grid.cell_starts[cell] {
                finest.set(grid.cell_coordinates(key).map(|coordinate| coordinate >> shift));
            }
        }
        let mut levels = vec![finest];
        while levels
            .last()
            .is_some_and(|level| level.dims.iter().any(|&cells| cells > 1))
        {
            let coarser = levels.last().map(|level| level.coarser(fine_dims));
            levels.extend(coarser);
        }
        Occupancy {
            low: grid.low,
            cell_size: grid.cell_size,
            levels,
        }
    }

    /// Whether every marked point is surely farther from `query` than the
    /// f32 squared distance `reach`, as the search measures distances: no
    /// marked cell's box (unbounded beyond the grid's edge cells, which take
    /// the points a hair outside) comes within that distance, with the
    /// search's margin for the rounding of cell assignment and distances.
    pub(crate) fn none_within(&self, query: [f32; 3], reach: f32) -> bool {
        let radius = (f64::from(reach) / (1.0 - FACE_MARGIN)).sqrt() + self.cell_size * FACE_MARGIN;
        let level = self
            .levels
            .iter()
            .find(|level| self.cell_size * f64::from(1u32 << level.shift) * CELLS_PER_RADIUS >= radius)
            .unwrap_or_else(|| self.levels.last().expect("at least one level"));
        let size = self.cell_size * f64::from(1u32 << level.shift);
        let offsets: [f64; 3] = [0, 1, 2].map(|axis| (f64::from(query[axis]) - self.low[axis]) / size);
        let reach_cells = radius / size;
        let span = |axis: usize| {
            let last = level.dims[axis] - 1;
            let cell = |offset: f64| (offset.max(0.0) as u64).min(last);
            (
                cell(offsets[axis] - reach_cells),
                cell(offsets[axis] + reach_cells),
            )
        };
        let gap = |axis: usize, cell: u64| gap_to_cell(offsets[axis], cell, level.dims[axis]);
        let limit = reach_cells * reach_cells;
        let [(x_low, x_high), (y_low, y_high), (z_low, z_high)] = [0, 1, 2].map(span);
        for z in z_low..=z_high {
            let gap_z = gap(2, z);
            for y in y_low..=y_high {
                let gap_y = gap(1, y);
                let across = gap_y * gap_y + gap_z * gap_z;
                if across > limit {
                    continue;
                }
                if level
                    .row_marks([y, z], x_low, x_high)
                    .any(|x| across + gap(0, x) * gap(0, x) <= limit)
                {
                    return false;
                }
            }
        }
        true
    }
}

/// The gap along an axis, in cells, between a point at `offset` cells from
/// the grid's low corner and cell `cell` of the `cells` along that axis:
/// none beyond an edge cell, which takes the points a hair outside the
/// grid.
#[inline(always)]
pub(crate) fn gap_to_cell(offset: f64, cell: u64, cells: u64) -> f64 {
    let below = if cell == 0 { f64::NEG_INFINITY } else { cell as f64 };
    let above = if cell + 1 == cells {
        f64::INFINITY
    } else {
        (cell + 1) as f64
    };
    (below - offset).max(offset - above).max(0.0)
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    proptest! {
        #[test]
        fn nothing_within_means_every_other_point_is_farther(
            points in prop::collection::vec(prop::array::uniform3(-50.0f32..50.0), 2..300),
            excluded_every in 2usize..6,
            query_index in 0usize..300,
            reach in 0.0f32..2000.0,
            cell_size in 0.5f64..40.0,
        ) {
            let low = [-50.0; 3];
            let grid = NeighborGrid::new(&points, low, [50.0; 3], cell_size);
            let excluded: Vec<u32> = (0..points.len() as u32)
                .filter(|position| (grid.ids()[*position as usize] as usize).is_multiple_of(excluded_every))
                .collect();
            let occupancy = Occupancy::of_others(&grid, &excluded);
            let query = points[query_index % points.len()];
            let nearest_other = points
                .iter()
                .enumerate()
                .filter(|(index, _)| !index.is_multiple_of(excluded_every))
                .map(|(_, point)| {
                    let [dx, dy, dz] = [0, 1, 2].map(|axis| point[axis] - query[axis]);
                    (dx * dx + dy * dy) + dz * dz
                })
                .fold(f32::INFINITY, f32::min);
            if occupancy.none_within(query, reach) {
                prop_assert!(nearest_other > reach, "a point at {} within {}", nearest_other, reach);
            }
            // The chosen coarsening's cells are at most half the radius
            // (or the finest kept), and a box is nearer than its points by
            // at most a cell's diagonal.
            let radius = f64::from(reach).sqrt() * 1.001 + cell_size * 1e-3;
            let finest = cell_size * f64::from(1u32 << occupancy.levels[0].shift);
            if f64::from(nearest_other).sqrt() > radius + 3f64.sqrt() * finest.max(radius / 2.0) {
                prop_assert!(occupancy.none_within(query, reach));
            }
        }
    }
}
