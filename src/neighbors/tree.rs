//! The k-d tree (`kiddo`) that answers the points the grids cannot settle,
//! and that the scale estimate measures its subsamples with.

use std::num::NonZeroUsize;

use kiddo::leaf_strategy::VecOfArenas;
use kiddo::{Eytzinger, KdTree, SquaredEuclidean};

use crate::error::{Error, Result};
use crate::kernel::parallel;
use crate::neighbors::nearest;
use crate::neighbors::slots::MeanSlots;
use crate::neighbors::wide::Wide;

/// kiddo's immutable tree with leaves of 16 points rather than its default
/// 32, which answer 21-nearest queries faster (re-tune with the
/// `statistical_outliers` bench's k-d tree reference).
pub(crate) type NeighbourTree = KdTree<f32, u32, Eytzinger, VecOfArenas<f32, u32, 3, 16>, 3, 16>;

/// Answers the points at the `slots` of the fine grid (input indices
/// `indices[slot]`) with a k-d tree over all of `points`.
pub(crate) fn answer_with_tree(
    points: &[[f32; 3]],
    indices: &[u32],
    slots: &[u32],
    k: usize,
    means: &MeanSlots,
) -> Result<()> {
    let tree: NeighbourTree = KdTree::new_from_slice(points).map_err(|error| Error::SpatialIndex {
        message: format!("{error:?}"),
    })?;
    let wanted = NonZeroUsize::new(k + 1).expect("k + 1 > 0");
    let answers = parallel::map_collect(slots, |&slot| {
        let neighbors = tree
            .query(&points[indices[slot as usize] as usize])
            .nearest_n::<SquaredEuclidean<f32>>(wanted)
            .execute();
        let squared: Vec<f32> = neighbors.iter().map(|neighbor| neighbor.distance).collect();
        let reach = squared.iter().copied().fold(0.0, f32::max);
        (nearest::mean_root(Wide::new(false), &squared, k), reach)
    });
    for (&slot, (mean, reach)) in slots.iter().zip(answers) {
        means.set(slot, mean, reach);
    }
    Ok(())
}
