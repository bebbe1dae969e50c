//! The points the fine grid could not settle, answered among themselves
//! first.
//!
//! They are the cloud's isolated points (flying pixels through a depth
//! camera's volume, a lidar's far returns, an object scan's outliers), and
//! most of them are nearer to each other than to any point the fine grid
//! settled. The whole search, run over just them, finds each one's k
//! nearest among them; where the settled points' cells ([`Occupancy`]) all
//! lie beyond the k-th of those, no settled point can be nearer and the
//! answer is the cloud's. For the others (beside a surface) that k-th
//! distance still bounds the answer: the rows of fine cells crossing that
//! ball hold it ([`BallSearch`]), unless the ball is too wide or the grid
//! has too many rows for a table of them; those go on to the coarse grids.

use crate::error::Result;
use crate::kernel::parallel;
use crate::neighbors::ball::BallSearch;
use crate::neighbors::grid::NeighborGrid;
use crate::neighbors::means::means_and_reaches;
use crate::neighbors::occupancy::Occupancy;
use crate::neighbors::slots::MeanSlots;

/// Fewer unsettled points than this go straight to the coarse grids:
/// marking the settled cells costs a pass over every cell of the grid, and
/// a table of its rows one over every row.
pub(crate) const FEWEST: usize = 512;

/// The unsettled points are searched among themselves only while they are
/// at most this fraction of the grid's points: more are not isolated, and
/// their search would be the cloud's again.
const MOST_SHARE: usize = 2;

/// Unsettled points per work unit: some read a ball's rows, most a few
/// bitmap words.
const POINTS_PER_TASK: usize = 1024;

/// Answers those of the unsettled points of `fine` (positions in it,
/// ascending, in two disjoint lists: `pending` and `overfull`) that the
/// search among them settles, recording their means at their positions;
/// returns the others, each list in order. The search among them caps
/// blocks as `caps` (see [`means_and_reaches`]); no fewer than `fewest`
/// points are searched so (the tests lower [`FEWEST`]).
pub(crate) fn answer_among_themselves(
    fine: &NeighborGrid,
    (pending, overfull): (Vec<u32>, Vec<u32>),
    (k, fewest): (usize, usize),
    caps: (usize, usize),
    means: &MeanSlots,
) -> Result<(Vec<u32>, Vec<u32>)> {
    let count = pending.len() + overfull.len();
    if count < fewest.max(k + 1) || count > fine.ids().len() / MOST_SHARE {
        return Ok((pending, overfull));
    }
    let mut unsettled = [pending.as_slice(), overfull.as_slice()].concat();
    unsettled.sort_unstable();
    let columns = fine.columns();
    let sparse: Vec<[f32; 3]> = unsettled
        .iter()
        .map(|&position| columns.map(|column| column[position as usize]))
        .collect();
    let (sparse_means, reaches) = means_and_reaches(&sparse, k, caps)?;
    let others = Occupancy::of_others(fine, &unsettled);
    let ball = BallSearch::new(fine);
    let parts = parallel::ranges(sparse.len(), POINTS_PER_TASK);
    let answers: Vec<Option<(f64, f32)>> = parallel::map_parts(parts, |_, range| {
        let mut near = Vec::new();
        range
            .map(|index| {
                let (point, reach) = (sparse[index], reaches[index]);
                if others.none_within(point, reach) {
                    Some((sparse_means[index], reach))
                } else {
                    ball.as_ref()?.mean_within(point, reach, k, &mut near)
                }
            })
            .collect::<Vec<_>>()
    })
    .concat();
    let mut is_left = vec![false; fine.ids().len()];
    for (&position, answer) in unsettled.iter().zip(answers) {
        match answer {
            Some((mean, reach)) => means.set(position, mean, reach),
            None => is_left[position as usize] = true,
        }
    }
    let left = |positions: Vec<u32>| -> Vec<u32> {
        positions
            .into_iter()
            .filter(|&position| is_left[position as usize])
            .collect()
    };
    Ok((left(pending), left(overfull)))
}
