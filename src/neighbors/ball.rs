//! A query's k + 1 nearest when a squared reach holding at least k + 1
//! points is already known: every point of a grid's cells whose rows cross
//! the query's ball of that reach, read through a table of each row's
//! first occupied cell.
//!
//! An isolated point beside a surface (a flying pixel above a table) has
//! its k nearest on the surface, farther than the fine grid's blocks reach;
//! a cube of cells around it wide enough holds the surface's points across
//! the whole cube, while the ball's rows cross only the disc of the surface
//! inside the ball.

use std::ops::Range;

use crate::neighbors::grid::NeighborGrid;
use crate::neighbors::nearest;
use crate::neighbors::occupancy::gap_to_cell;
use crate::neighbors::search::FACE_MARGIN;
use crate::neighbors::wide::Wide;

/// The widest ball searched, in cells of the grid: a wider one crosses so
/// many rows that the coarse grids answer it for less.
const WIDEST_BALL: f64 = 32.0;

/// Points kept, in multiples of k + 1, before the farthest are dropped and
/// the reach shrinks to the rest.
const KEPT_BEFORE_SHRINKING: usize = 4;

/// A row table is built only for grids with at most this many rows of
/// cells a point: it takes four bytes a row.
const ROWS_PER_POINT: u64 = 4;

/// The rows of a grid's cells that balls cross.
pub(crate) struct BallSearch<'a> {
    grid: &'a NeighborGrid,
    /// For every row of cells (y, z), the position in the grid's occupied
    /// cells of its first, then the count of occupied cells.
    row_firsts: Vec<u32>,
    /// The offsets (y, z) of the rows around a query's own within
    /// [`WIDEST_BALL`] and a cell, nearest first.
    row_offsets: Vec<(i64, i64)>,
}

impl<'a> BallSearch<'a> {
    /// Searches `grid` through a table of its rows, if it has few enough
    /// for one: without it, each row would be found by a search of the
    /// occupied cells, and the coarse grids answer a ball's query for less.
    pub(crate) fn new(grid: &'a NeighborGrid) -> Option<Self> {
        let [nx, ny, nz] = grid.dims;
        let rows = ny * nz;
        if rows > ROWS_PER_POINT * grid.ids().len() as u64 {
            return None;
        }
        let mut row_firsts = Vec::with_capacity(rows as usize + 1);
        for (position, &key) in grid.cell_keys.iter().enumerate() {
            row_firsts.resize((key / nx) as usize + 1, position as u32);
        }
        row_firsts.resize(rows as usize + 1, grid.cell_keys.len() as u32);
        let reach = WIDEST_BALL.ceil() as i64 + 1;
        let mut row_offsets: Vec<(i64, i64)> = (-reach..=reach)
            .flat_map(|dz| (-reach..=reach).map(move |dy| (dy, dz)))
            .collect();
        row_offsets.sort_by_key(|&(dy, dz)| (dy * dy + dz * dz, dz, dy));
        Some(BallSearch {
            grid,
            row_firsts,
            row_offsets,
        })
    }

    /// The radius in cells of the ball of f32 squared distance `reach`,
    /// widened by the search's margin for the rounding of the cell
    /// assignment and of the distances.
    pub(crate) fn radius_in_cells(&self, reach: f32) -> f64 {
        let size = self.grid.cell_size;
        ((f64::from(reach) / (1.0 - FACE_MARGIN)).sqrt() + size * FACE_MARGIN) / size
    }

    /// The positions of the points in cells `low_x..=high_x` of the row at
    /// `y`, `z`.
    fn row_points(&self, [y, z]: [u64; 2], low_x: u64, high_x: u64) -> Range<usize> {
        let grid = self.grid;
        let [nx, ny, _] = grid.dims;
        let row = z * ny + y;
        let (start, end) = (row * nx + low_x, row * nx + high_x + 1);
        let cells = self.row_firsts[row as usize] as usize..self.row_firsts[row as usize + 1] as usize;
        if cells.is_empty() {
            return 0..0;
        }
        let keys = &grid.cell_keys[cells.clone()];
        let first = cells.start + keys.partition_point(|&key| key < start);
        let last = cells.start + keys.partition_point(|&key| key < end);
        grid.cell_starts[first] as usize..grid.cell_starts[last] as usize
    }

    /// The mean distance of `query` to its `k` nearest other points and
    /// the squared distance of the farthest of its k + 1 nearest (itself
    /// included), given a squared `reach` that at least k + 1 points of the
    /// grid are within; `None` when that ball is wider than
    /// [`WIDEST_BALL`] cells, or when fewer are found (never, when the reach
    /// holds them). `near` is a reusable buffer.
    pub(crate) fn mean_within(
        &self,
        query: [f32; 3],
        reach: f32,
        k: usize,
        near: &mut Vec<f32>,
    ) -> Option<(f64, f32)> {
        if self.radius_in_cells(reach) > WIDEST_BALL {
            return None;
        }
        self.gather_within(query, reach, k, near);
        if near.len() <= k {
            return None;
        }
        near.select_nth_unstable_by(k, f32::total_cmp);
        let nearest = &near[..=k];
        let farthest = nearest.iter().copied().fold(0.0, f32::max);
        Some((nearest::mean_root(Wide::new(false), nearest, k), farthest))
    }

    /// Into `near`, the squared distances from `query` of every point of the
    /// grid within the f32 squared distance `reach`, but for those beyond
    /// the k + 1 nearest that are dropped on the way.
    ///
    /// The rows are read nearest first, and the reach shrinks to the
    /// (k + 1)-th nearest found so far whenever enough are kept: the rows
    /// beyond it are never read, and the points beyond it never kept.
    fn gather_within(&self, query: [f32; 3], reach: f32, k: usize, near: &mut Vec<f32>) {
        let grid = self.grid;
        let mut reach = reach;
        let mut radius = self.radius_in_cells(reach);
        let offsets: [f64; 3] =
            [0, 1, 2].map(|axis| (f64::from(query[axis]) - grid.low[axis]) / grid.cell_size);
        let own = [0, 1, 2].map(|axis| (offsets[axis].max(0.0) as u64).min(grid.dims[axis] - 1) as i64);
        let cell = |axis: usize, offset: f64| (offset.max(0.0) as u64).min(grid.dims[axis] - 1);
        let gap = |axis: usize, at: u64| gap_to_cell(offsets[axis], at, grid.dims[axis]);
        let columns = grid.columns();
        near.clear();
        for &(dy, dz) in &self.row_offsets {
            // No point of a row this far from the query's own is nearer
            // than the offset less a cell's diagonal, and the offsets come
            // nearest first.
            let least = ((dy * dy + dz * dz) as f64).sqrt() - std::f64::consts::SQRT_2;
            if least > radius {
                break;
            }
            let (y, z) = (own[1] + dy, own[2] + dz);
            if !(0..grid.dims[1] as i64).contains(&y) || !(0..grid.dims[2] as i64).contains(&z) {
                continue;
            }
            let across = gap(1, y as u64).powi(2) + gap(2, z as u64).powi(2);
            if across > radius * radius {
                continue;
            }
            let half_chord = (radius * radius - across).sqrt();
            let (low_x, high_x) = (cell(0, offsets[0] - half_chord), cell(0, offsets[0] + half_chord));
            for at in self.row_points([y as u64, z as u64], low_x, high_x) {
                let [dx, dy, dz] = [0, 1, 2].map(|axis| columns[axis][at] - query[axis]);
                let squared = (dx * dx + dy * dy) + dz * dz;
                if squared <= reach {
                    near.push(squared);
                }
            }
            if near.len() > KEPT_BEFORE_SHRINKING * (k + 1) {
                near.select_nth_unstable_by(k, f32::total_cmp);
                near.truncate(k + 1);
                reach = near.iter().copied().fold(0.0, f32::max);
                radius = self.radius_in_cells(reach);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::neighbors::means::tests::brute_force;

    /// The f32 squared distances from `query` to `points`, ascending.
    fn sorted_squared(points: &[[f32; 3]], query: [f32; 3]) -> Vec<f32> {
        let mut squared: Vec<f32> = points
            .iter()
            .map(|point| {
                let [dx, dy, dz] = [0, 1, 2].map(|axis| point[axis] - query[axis]);
                (dx * dx + dy * dy) + dz * dz
            })
            .collect();
        squared.sort_by(f32::total_cmp);
        squared
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Points above a plate, as flying pixels above a table, each given
        /// a loose reach (its (k + 1)-th nearest among every third point):
        /// the ball gives the brute force's mean and reach.
        #[test]
        fn a_ball_gives_the_brute_force_mean(
            pixels in prop::collection::vec(
                (0.0f32..30.0, 0.0f32..30.0, 0.5f32..20.0).prop_map(|(x, y, z)| [x, y, z]),
                1..40,
            ),
            k in 1usize..24,
            cell_size in 1.0f64..4.0,
        ) {
            let mut points: Vec<[f32; 3]> = (0..900).map(|index| [(index % 30) as f32, (index / 30) as f32, 0.0]).collect();
            points.extend(&pixels);
            let grid = NeighborGrid::new(&points, [0.0; 3], [29.0, 29.0, 20.0], cell_size);
            let ball = BallSearch::new(&grid);
            prop_assert!(ball.is_some(), "a table of rows");
            let ball = ball.unwrap();
            let means = brute_force(&points, k);
            let mut near = Vec::new();
            for (index, &pixel) in points.iter().enumerate().skip(900) {
                let every_third: Vec<[f32; 3]> = points
                    .iter()
                    .enumerate()
                    .filter(|&(other, _)| other.is_multiple_of(3) && other != index)
                    .map(|(_, &point)| point)
                    .collect();
                let mut loose = sorted_squared(&every_third, pixel);
                loose.insert(0, 0.0);
                let reach = loose[k];
                let exact = sorted_squared(&points, pixel)[k];
                match ball.mean_within(pixel, reach, k, &mut near) {
                    Some((mean, farthest)) => {
                        prop_assert_eq!(mean.to_bits(), means[index].to_bits());
                        prop_assert_eq!(farthest, exact);
                    }
                    None => prop_assert!(ball.radius_in_cells(reach) > WIDEST_BALL),
                }
            }
        }
    }
}
