//! How far a point's k-th nearest neighbour typically is, estimated cheaply
//! to size the cells of the [`crate::neighbors::grid::NeighborGrid`].
//!
//! The k-th neighbour distance is measured exactly on two evenly strided
//! subsamples (one four times the other) and extrapolated to the whole cloud
//! by the power law `r ~ n^(-1/d)`, with the dimension `d` (2 for surfaces,
//! 3 for volumes) read off the two subsamples. A dimension below 2 is taken
//! as 2: in a cloud of many small parts (bin picking) a small subsample's
//! k-th neighbour lies in another part, which reads as a dimension near 1
//! and shrank the cells threefold; a true line of points is rarer and only
//! gets larger cells than it needs. The estimate only sets the speed of the
//! search, never its answers.

use std::num::NonZeroUsize;

use kiddo::{KdTree, SquaredEuclidean};

use crate::neighbors::tree::NeighbourTree;

/// Points in the smaller subsample.
const SMALL_SAMPLE: usize = 4096;

/// Query points per subsample.
const QUERIES: usize = 256;

/// The median distance from a point to its `k`-th nearest other point in
/// `points` (finite, at least `k + 1` of them), estimated.
pub(crate) fn typical_kth_distance(points: &[[f32; 3]], k: usize) -> f64 {
    typical_kth_scale(points, k).distance
}

/// What [`typical_kth_scale`] estimates.
pub(crate) struct Scale {
    /// The median k-th neighbour distance.
    pub(crate) distance: f64,
    /// The dimension read off the subsamples, between 2 and 3 (2 when the
    /// cloud is too small to read it).
    pub(crate) dimension: f64,
}

/// [`typical_kth_distance`] with the dimension it extrapolated by.
pub(crate) fn typical_kth_scale(points: &[[f32; 3]], k: usize) -> Scale {
    let large = (4 * SMALL_SAMPLE).min(points.len());
    let small = SMALL_SAMPLE.min(points.len());
    let near_large = median_kth_distance(points, large, k);
    if large == points.len() {
        return Scale {
            distance: near_large,
            dimension: 2.0,
        };
    }
    let near_small = median_kth_distance(points, small, k);
    let inverse_dimension = if near_large > 0.0 && near_small > near_large {
        ((near_small / near_large).ln() / (large as f64 / small as f64).ln()).clamp(1.0 / 3.0, 0.5)
    } else {
        0.5
    };
    Scale {
        distance: near_large * (large as f64 / points.len() as f64).powf(inverse_dimension),
        dimension: 1.0 / inverse_dimension,
    }
}

/// The median k-th neighbour distance within an evenly strided subsample
/// of `size` points, over [`QUERIES`] of its points.
fn median_kth_distance(points: &[[f32; 3]], size: usize, k: usize) -> f64 {
    let k = k.min(size - 1);
    let stride = points.len() / size;
    let sample: Vec<[f32; 3]> = (0..size).map(|i| points[i * stride]).collect();
    let tree: NeighbourTree = KdTree::new_from_slice(&sample).expect("a finite sample");
    let wanted = NonZeroUsize::new(k + 1).expect("k + 1 > 0");
    let query_stride = (size / QUERIES).max(1);
    let mut distances: Vec<f64> = (0..size)
        .step_by(query_stride)
        .map(|i| {
            let neighbors = tree
                .query(&sample[i])
                .nearest_n::<SquaredEuclidean<f32>>(wanted)
                .execute();
            neighbors.last().map_or(0.0, |n| f64::from(n.distance).sqrt())
        })
        .collect();
    let middle = distances.len() / 2;
    *distances.select_nth_unstable_by(middle, f64::total_cmp).1
}
