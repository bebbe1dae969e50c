//! The nearest point of an index within a radius of an outside query, for
//! the correspondences of registration: one answer per query, found without
//! a list, and no search at all for a query whose ball misses the cloud.

use nalgebra::Point3;

use crate::error::Result;
use crate::neighbors::index::{MAX_BLOCK_RADIUS, NeighborIndex, radius_span};
use crate::neighbors::lists::Neighbor;
use crate::neighbors::ranking::{Layer, Scratch};

/// Reusable buffers of one task's nearest-within queries.
#[derive(Default)]
pub(crate) struct ClosestScratch {
    scratch: Scratch,
    found: Vec<Neighbor>,
}

impl NeighborIndex<'_> {
    /// The point nearest to `point` among those within `radius` of it
    /// (inclusive; finite and `> 0`), ties by index, as
    /// [`NeighborIndex::within_radius`] cut to one: the same measure, the
    /// same limit, the same order.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming `point` when it is not
    /// finite.
    pub(crate) fn nearest_within(
        &self,
        point: Point3<f64>,
        radius: f64,
        buffers: &mut ClosestScratch,
    ) -> Result<Option<Neighbor>> {
        let query = self.query_point(point)?;
        if self.squared_distance_to_grid(query) > radius * radius {
            return Ok(None);
        }
        let ClosestScratch { scratch, found } = buffers;
        found.clear();
        if radius_span(&self.grid, radius) <= MAX_BLOCK_RADIUS {
            if !self.hybrid_in_blocks(query, None, radius, 1, scratch, found) {
                self.within_radius_of(Layer::fine(&self.grid), query, None, radius, Some(1), scratch, found);
            }
        } else {
            let cell = self.grid.cell_of(query);
            if !self.k_nearest_in_blocks(query, cell, None, 1, scratch, found) {
                self.k_nearest_by_tree(query, None, 1, scratch, found);
            }
            found.retain(|neighbor| f64::from(neighbor.squared_distance) <= radius * radius);
        }
        Ok(found.first().copied())
    }

    /// The squared distance from the centred `query` to the box of the
    /// grid's cells (which holds every point), a little less than exact so
    /// that a query it rejects is surely farther than any point.
    fn squared_distance_to_grid(&self, query: [f32; 3]) -> f64 {
        let grid = &self.grid;
        let squared: f64 = (0..3)
            .map(|axis| {
                let low = grid.low[axis];
                let high = low + grid.dims[axis] as f64 * grid.cell_size;
                let value = f64::from(query[axis]);
                let gap = (low - value).max(value - high).max(0.0);
                gap * gap
            })
            .sum();
        squared * (1.0 - 1e-6)
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::cloud::PointCloud;

    fn brute_force(points: &[[f32; 3]], query: [f64; 3], radius: f64) -> Option<u32> {
        let index = NeighborIndex::new(&PointCloud::from(points.to_vec())).unwrap();
        index
            .within_radius(query, radius)
            .unwrap()
            .first()
            .map(|neighbor| neighbor.index)
    }

    proptest! {
        #[test]
        fn the_nearest_within_is_the_radius_search_cut_to_one(
            points in prop::collection::vec(prop::array::uniform3(-10.0f32..10.0), 1..300),
            queries in prop::collection::vec(prop::array::uniform3(-30.0f64..30.0), 1..20),
            radius in prop_oneof![0.01f64..1.0, 1.0f64..50.0],
        ) {
            let cloud = PointCloud::from(points.clone());
            let index = NeighborIndex::new(&cloud).unwrap();
            let mut buffers = ClosestScratch::default();
            for query in queries {
                let found = index.nearest_within(query.into(), radius, &mut buffers).unwrap();
                prop_assert_eq!(found.map(|n| n.index), brute_force(&points, query, radius));
            }
        }
    }
}
