//! The exact neighbour search: [`index::NeighborIndex`] (public: k nearest,
//! radius and hybrid queries with indices) and the outlier removal's engine
//! (every point's mean distance to its k nearest other points), both on the
//! same uniform grid of centred coordinates, with a k-d tree for what the
//! grid's nearby cells cannot settle.
//!
//! The layers, each using only those below it:
//! - [`index`]: the public index. Gathers the runs of a block of cells per
//!   query cell, ranks candidates ([`ranking`]) by (squared distance, index)
//!   packed in a `u64` (for k nearest, first only those within the previous
//!   query's reach), widens the block or asks the tree when the block
//!   cannot settle (`isolated`: a coarser grid's blocks first, for the
//!   batch queries); [`lists`] holds what it returns, `hybrid` its hybrid
//!   query on the nearest cells first, `closest` its nearest-within query
//!   for points outside the cloud (registration's correspondences), which
//!   measures a query's 3 x 3 x 3 cells copied whole (`block_copy`).
//! - [`means`]: the driver. Sizes a fine grid, searches it, answers what it
//!   cannot settle among those points themselves where no other point can
//!   be nearer (`sparse`, with `occupancy`'s bitmaps of the other points'
//!   cells, and `ball`'s rows of cells around those beside a surface), and
//!   hands the rest to a coarse grid and then to the tree.
//! - [`search`]: one pass of queries over a grid: each query measured against
//!   the block of cells around its own, answered when no point outside the
//!   block can be nearer.
//! - [`grid`]: the points sorted into cells ([`radix_sort`]) and gathered
//!   into coordinate columns, with a table of each key's first occupied cell
//!   when the grid has few cells a point; [`scale`] estimates its cell size.
//! - [`candidates`], [`nearest`], [`wide`]: a block's points packed into
//!   padded columns, the k + 1 smallest distances selected without sorting,
//!   and the vectorised loops (AVX-512 or AVX2, with a scalar twin) under
//!   both and under the index's ranking.
//! - [`slots`]: where the parallel tasks record their answers; [`tree`]: the
//!   `kiddo` fallback; [`centred`]: the coordinates every layer measures.
//!
//! Every path measures the same f32 squared distances and sums the roots in
//! exact fixed point, so a point's answer does not depend on which path found
//! it or on the thread count.

mod ball;
pub(crate) mod batch;
mod block_copy;
pub(crate) mod candidates;
pub(crate) mod centred;
pub(crate) mod closest;
mod dense;
pub(crate) mod grid;
mod hybrid;
pub(crate) mod index;
mod isolated;
mod ladder;
pub(crate) mod lists;
pub(crate) mod means;
pub(crate) mod nearest;
mod occupancy;
pub(crate) mod radix_sort;
pub(crate) mod ranking;
pub(crate) mod scale;
pub(crate) mod search;
pub(crate) mod slots;
mod sparse;
pub(crate) mod tree;
pub(crate) mod wide;
