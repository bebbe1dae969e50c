//! The points whose coarse block held too many points to measure, answered
//! on grids from just coarser than the fine one up to the coarse one.
//!
//! Such a point lies beside a dense part of the cloud (a flying pixel above
//! a table, an outlier near a scanned object): its k nearest are on that
//! part, farther than the fine grid's blocks reach, while the coarse grid,
//! sized for the isolated points, puts much of the part in its block. Grids
//! of whole fine cells two, four, eight, ... times as large, each searched
//! one and two cells around, settle most of them with blocks that hold a
//! small piece of the part (the k-d tree they would otherwise go to is
//! built over every point of the cloud).

use crate::neighbors::grid::NeighborGrid;
use crate::neighbors::means::grid_positions;
use crate::neighbors::search::{Slot, search};
use crate::neighbors::slots::MeanSlots;

/// At most this many points whose blocks held more than the ladder's cap
/// are measured without a cap, each on the grid where its block overflowed,
/// rather than going to the k-d tree: its build over every point of the
/// cloud costs more than measuring a few hundred such blocks.
const UNCAPPED_AT_MOST: usize = 1024;

/// Searches the `queries` (positions in `fine`) on grids of whole cells of
/// `fine` coarsened by two, four, ... up to `top` times (the first coarse
/// grid's factor), and on while few are left until one cell spans the
/// grid, measuring blocks of at most `cap` points; records the means it
/// finds and returns the positions in `fine` it leaves for the k-d tree:
/// those no grid settled, and those whose block held more than `cap`
/// points unless few enough to measure without a cap.
pub(crate) fn climb(
    fine: &NeighborGrid,
    mut queries: Vec<u32>,
    top: u64,
    (k, cap): (usize, usize),
    means: &MeanSlots,
) -> Vec<u32> {
    let mut overflowed: Vec<(u64, Vec<u32>)> = Vec::new();
    let widest = fine.dims.into_iter().max().unwrap_or(1);
    // Past the first coarse grid's factor only while few enough are left to
    // measure without a cap: each grid costs a pass over every point, worth
    // it for a few queries only when it spares them the k-d tree's build.
    let goes_on =
        |left: usize, factor: u64| factor <= top || (left <= UNCAPPED_AT_MOST && factor < 2 * widest);
    let mut factor = 2;
    while !queries.is_empty() && goes_on(queries.len(), factor) {
        let grid = fine.coarsened(factor);
        let (unsettled, overfull) = settle_on(&grid, &queries, (k, cap), means);
        if !overfull.is_empty() {
            overflowed.push((factor, overfull));
        }
        queries = unsettled;
        factor *= 2;
    }
    let overfull_count: usize = overflowed.iter().map(|(_, positions)| positions.len()).sum();
    if overfull_count <= UNCAPPED_AT_MOST {
        for (factor, positions) in overflowed {
            let grid = fine.coarsened(factor);
            queries.extend(settle_on(&grid, &positions, (k, usize::MAX), means).0);
        }
    } else {
        queries.extend(overflowed.into_iter().flat_map(|(_, positions)| positions));
    }
    queries.sort_unstable();
    queries
}

/// Searches `grid` (coarsened from the fine grid) one, then two cells
/// around the `queries` (positions in the fine grid), measuring blocks of at
/// most `cap` points; records the means it finds and returns, as positions
/// in the fine grid, ascending, the queries it did not settle and those
/// whose block held more than `cap` points.
fn settle_on(
    grid: &NeighborGrid,
    queries: &[u32],
    (k, cap): (usize, usize),
    means: &MeanSlots,
) -> (Vec<u32>, Vec<u32>) {
    let near = search(
        grid,
        &grid_positions(grid, queries),
        (k, 1, cap),
        f64::INFINITY,
        means,
        Slot::Id,
    );
    let wider = search(grid, &near.crowded, (k, 2, cap), f64::INFINITY, means, Slot::Id);
    let in_fine = |lists: &[&[u32]]| {
        let mut fine: Vec<u32> = lists
            .iter()
            .flat_map(|positions| positions.iter().map(|&position| grid.ids()[position as usize]))
            .collect();
        fine.sort_unstable();
        fine
    };
    (
        in_fine(&[&near.isolated, &wider.crowded, &wider.isolated]),
        in_fine(&[&near.overfull, &wider.overfull]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbors::means::tests::brute_force;

    /// A plate of 40 x 40 points one apart and, above its middle, points
    /// rising from 3 to 60 above it: their k nearest are on the plate, ever
    /// farther than a fine block reaches.
    fn plate_and_pixels() -> (Vec<[f32; 3]>, usize) {
        let mut points: Vec<[f32; 3]> = (0..1600)
            .map(|index| [(index % 40) as f32, (index / 40) as f32, 0.0])
            .collect();
        points.extend((0..20).map(|step| [19.5, 20.25, 3.0 + 3.0 * step as f32]));
        (points, 1600)
    }

    #[test]
    fn pixels_above_a_plate_climb_to_the_brute_force_means() {
        let (points, plate) = plate_and_pixels();
        let k = 8;
        let low = [0.0, 0.0, 0.0];
        let high = [39.0, 39.0, 60.0];
        let fine = NeighborGrid::new(&points, low, high, 2.0);
        let pixels: Vec<u32> = (0..points.len() as u32)
            .filter(|&position| fine.ids()[position as usize] as usize >= plate)
            .collect();
        for cap in [60, 400, usize::MAX] {
            let means = MeanSlots::new(points.len());
            let left = climb(&fine, pixels.clone(), 8, (k, cap), &means);
            assert!(left.is_empty(), "cap {cap}: {} left", left.len());
            let found = means.into_means();
            let expected = brute_force(&points, k);
            for &position in &pixels {
                let mean = expected[fine.ids()[position as usize] as usize];
                assert_eq!(found[position as usize].to_bits(), mean.to_bits(), "cap {cap}");
            }
        }
    }
}
