//! The points of a grid's crowded blocks answered on a finer grid of their
//! own region.
//!
//! A grid's cells are sized for the cloud's typical density; where a cloud
//! is many times denser (a lidar's near field, whose rings hold a hundred
//! times the points per area of its far field), the block around a cell
//! holds thousands of points and every query of it measures them all. Those
//! queries go instead to a grid of smaller cells built over just the points
//! of their blocks. Such a grid holds every point within one coarse cell of
//! its queries, so it settles only answers whose k-th distance is below the
//! coarse cell size (as well as inside its own block); the few it cannot
//! settle return to the coarse grid.

use crate::kernel::parallel;
use crate::neighbors::grid::NeighborGrid;
use crate::neighbors::scale::typical_kth_distance;
use crate::neighbors::search::{Slot, search};
use crate::neighbors::slots::MeanSlots;

/// A block holding more than this many times k + 1 points is crowded.
pub(crate) const CROWDED_BLOCK: usize = 64;

/// Cells whose blocks one task counts.
const CELLS_PER_PART: usize = 8192;

/// A finer grid is built only when its cells come out at most this fraction
/// of the coarse grid's: otherwise its blocks would hold nearly as many
/// points.
const FINER_AT_MOST: f64 = 0.5;

/// Cell size of the finer grid, in its queries' typical k-th neighbour
/// distance among themselves (as the coarse grid's).
const FINE_CELLS: f64 = 2.0;

/// Answers, on a finer grid, the points of `grid` (the cloud's first grid,
/// whose slots `means` are its positions) whose 3 x 3 x 3 block holds more
/// than `crowded` points (by default [`CROWDED_BLOCK`] times `k + 1`),
/// measuring finer blocks of at most `max_candidates` points. Returns the
/// positions in `grid` still to be searched there, ascending: all of them
/// when no block is crowded.
pub(crate) fn search_crowded_blocks(
    grid: &NeighborGrid,
    k: usize,
    (max_candidates, crowded): (usize, usize),
    means: &MeanSlots,
) -> Vec<u32> {
    let everything = || (0..grid.ids().len() as u32).collect();
    let fullest = grid
        .cell_starts
        .windows(2)
        .map(|cell| cell[1] - cell[0])
        .max()
        .unwrap_or(0) as usize;
    if fullest.saturating_mul(27) <= crowded {
        return everything();
    }
    let roles = block_roles(grid, crowded);
    let region: Vec<u32> = (0..roles.len() as u32)
        .filter(|&position| roles[position as usize] != Role::Outside)
        .collect();
    if region.len() <= k {
        return everything();
    }
    let columns = grid.columns();
    let points: Vec<[f32; 3]> = region
        .iter()
        .map(|&position| columns.map(|column| column[position as usize]))
        .collect();
    let queried: Vec<[f32; 3]> = region
        .iter()
        .zip(&points)
        .filter(|&(&position, _)| roles[position as usize] == Role::Query)
        .map(|(_, &point)| point)
        .collect();
    if queried.len() <= k {
        return everything();
    }
    let cell_size = typical_kth_distance(&queried, k) * FINE_CELLS;
    if cell_size > grid.cell_size * FINER_AT_MOST {
        return everything();
    }
    let (low, high) = extent(&points);
    let finer = NeighborGrid::new(&points, low, high, cell_size);
    let queries: Vec<u32> = (0..finer.ids().len() as u32)
        .filter(|&position| {
            let at = region[finer.ids()[position as usize] as usize];
            roles[at as usize] == Role::Query
        })
        .collect();
    let slot = Slot::Through(&region);
    let first = search(
        &finer,
        &queries,
        (k, 1, max_candidates),
        grid.cell_size,
        means,
        slot,
    );
    let second = search(
        &finer,
        &first.crowded,
        (k, 2, max_candidates),
        grid.cell_size,
        means,
        slot,
    );
    let mut left: Vec<u32> = [
        first.isolated,
        first.overfull,
        second.crowded,
        second.isolated,
        second.overfull,
    ]
    .concat()
    .into_iter()
    .map(|position| region[finer.ids()[position as usize] as usize])
    .collect();
    left.extend((0..roles.len() as u32).filter(|&position| roles[position as usize] != Role::Query));
    left.sort_unstable();
    left
}

/// What a point of the coarse grid is to the finer one.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Role {
    /// Not in it.
    Outside,
    /// In it, as a point near a query.
    Near,
    /// In it, and answered by it.
    Query,
}

/// Each position's role: the points of cells whose block holds more than
/// `crowded` points are queries, the other points of those blocks near.
fn block_roles(grid: &NeighborGrid, crowded: usize) -> Vec<Role> {
    let mut roles = vec![Role::Outside; grid.ids().len()];
    let parts: Vec<std::ops::Range<usize>> = parallel::ranges(grid.cell_keys.len(), CELLS_PER_PART);
    let crowded_cells: Vec<(usize, [u64; 3])> = parallel::map_parts(parts, |_, cells| {
        let mut cursors = [None; 9];
        let mut found = Vec::new();
        for cell in cells {
            let coordinates = grid.cell_coordinates(grid.cell_keys[cell]);
            let mut held = 0;
            for_each_block_row(grid, coordinates, &mut cursors, |run| held += run.len());
            if held > crowded {
                found.push((cell, coordinates));
            }
        }
        found
    })
    .concat();
    let mut cursors = [None; 9];
    for &(_, coordinates) in &crowded_cells {
        for_each_block_row(grid, coordinates, &mut cursors, |run| roles[run].fill(Role::Near));
    }
    for (cell, _) in crowded_cells {
        let run = grid.cell_starts[cell] as usize..grid.cell_starts[cell + 1] as usize;
        roles[run].fill(Role::Query);
    }
    roles
}

/// Calls `run` with each row's run of the 3 x 3 x 3 block around the cell at
/// `coordinates`, with one cursor per row of the block for cells visited in
/// ascending order.
#[inline(always)]
fn for_each_block_row(
    grid: &NeighborGrid,
    [x, y, z]: [u64; 3],
    cursors: &mut [Option<usize>; 9],
    mut run: impl FnMut(std::ops::Range<usize>),
) {
    let [nx, ny, nz] = grid.dims;
    let (low_x, high_x) = (x.saturating_sub(1), (x + 1).min(nx - 1));
    for row_z in z.saturating_sub(1)..=(z + 1).min(nz - 1) {
        for row_y in y.saturating_sub(1)..=(y + 1).min(ny - 1) {
            let row = ((row_z + 1 - z) * 3 + (row_y + 1 - y)) as usize;
            let row_start = (row_z * ny + row_y) * nx;
            run(grid.row_run(&mut cursors[row], row_start + low_x, row_start + high_x + 1));
        }
    }
}

/// The bounding box of `points`, in f64.
fn extent(points: &[[f32; 3]]) -> ([f64; 3], [f64; 3]) {
    let mut low = [f64::INFINITY; 3];
    let mut high = [f64::NEG_INFINITY; 3];
    for point in points {
        for axis in 0..3 {
            low[axis] = low[axis].min(f64::from(point[axis]));
            high[axis] = high[axis].max(f64::from(point[axis]));
        }
    }
    (low, high)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbors::means::tests::brute_force;

    /// A knot of points a hundred times denser than the patch around it.
    fn knot_in_a_patch() -> Vec<[f32; 3]> {
        let lattice = |count: usize, spacing: f32, at: f32| {
            (0..count * count * count).map(move |index| {
                let [x, y, z] = [index % count, index / count % count, index / count / count];
                [x, y, z].map(|coordinate| at + coordinate as f32 * spacing)
            })
        };
        lattice(12, 1.0, 0.0).chain(lattice(12, 0.05, 5.3)).collect()
    }

    #[test]
    fn a_knot_is_answered_on_its_own_grid_as_the_brute_force_answers_it() {
        let points = knot_in_a_patch();
        let k = 6;
        let (low, high) = extent(&points);
        let grid = NeighborGrid::new(&points, low, high, 2.0);
        let means = MeanSlots::new(points.len());
        let left = search_crowded_blocks(&grid, k, (usize::MAX, 500), &means);
        let found = means.into_means();
        let answered: Vec<usize> = (0..points.len())
            .filter(|&position| !found[position].is_nan())
            .collect();
        assert!(answered.len() >= 12 * 12 * 12, "{} answered", answered.len());
        assert_eq!(answered.len() + left.len(), points.len());
        let expected = brute_force(&points, k);
        for position in answered {
            let mean = expected[grid.ids()[position] as usize];
            assert_eq!(found[position].to_bits(), mean.to_bits());
        }
    }

    #[test]
    fn an_even_cloud_has_no_crowded_blocks() {
        let points: Vec<[f32; 3]> = (0..1000)
            .map(|index| [index % 10, index / 10 % 10, index / 100].map(|c| c as f32))
            .collect();
        let (low, high) = extent(&points);
        let grid = NeighborGrid::new(&points, low, high, 2.0);
        let means = MeanSlots::new(points.len());
        let left = search_crowded_blocks(&grid, 6, (usize::MAX, CROWDED_BLOCK * 7), &means);
        assert_eq!(left, (0..1000).collect::<Vec<u32>>());
    }
}
