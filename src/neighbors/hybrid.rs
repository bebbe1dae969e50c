//! The hybrid query of [`NeighborIndex`] (at most `max` neighbours within
//! a radius) on the nearest cells first: when the radius holds many more
//! points than `max`, the nearest `max` are settled by a small block, as a
//! k-nearest query, instead of ranking every point of the radius's block.

use crate::neighbors::index::{MAX_BLOCK_RADIUS, NeighborIndex};
use crate::neighbors::lists::Neighbor;
use crate::neighbors::ranking::{Layer, Scratch, neighbor_of, select_nearest};
use crate::neighbors::search::{inside_distance, squared_limit};

impl NeighborIndex<'_> {
    /// The nearest `max` points within `radius` of `query` (inclusive,
    /// skipping the point `skip`), nearest first, into `found`, from blocks
    /// of 1 cell up to [`MAX_BLOCK_RADIUS`] around the query's; `false`
    /// when none of them settles it. A block settles it when its `max`-th
    /// nearest is surely nearer than any point outside it, or when the
    /// whole ball lies inside it. The answer is the radius search's, cut to
    /// `max`: the same distances, the same limit, the same order.
    pub(super) fn hybrid_in_blocks(
        &self,
        query: [f32; 3],
        skip: Option<u32>,
        radius: f64,
        max: usize,
        scratch: &mut Scratch,
        found: &mut Vec<Neighbor>,
    ) -> bool {
        let cell = self.grid.cell_of(query);
        let limit = radius * radius;
        let threshold = (limit as f32).next_up();
        for block in 1..=MAX_BLOCK_RADIUS {
            scratch.block_keys(Layer::fine(&self.grid), cell, block, query, skip, threshold);
            let keys = &mut scratch.keys;
            keys.retain(|&key| f64::from(f32::from_bits((key >> 32) as u32)) <= limit);
            let covers = self.grid.block_covers_grid(cell, block);
            let surely_inside =
                squared_limit(inside_distance(query, &self.grid.block_faces(cell, block)).max(0.0));
            let settled = if keys.len() >= max {
                select_nearest(keys, max);
                keys.truncate(max);
                covers || f32::from_bits((keys[max - 1] >> 32) as u32) <= surely_inside
            } else {
                let all = keys.len();
                select_nearest(keys, all);
                covers || threshold <= surely_inside
            };
            if settled {
                found.extend(keys.iter().map(|&key| neighbor_of(key)));
                return true;
            }
        }
        false
    }
}
