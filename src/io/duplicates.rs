//! Exact-duplicate detection for clouds of millions of points, on the
//! crate's hash shards: the first occurrence of each position is the one
//! kept, whatever the thread count.

use std::collections::HashSet;

use nalgebra::Point3;

use crate::kernel::parallel;
use crate::kernel::shards::{Place, SHARDS, SKIPPED, ShardOf, Shards, shard_of_words, table_hasher};

/// The sorted indices of the points (among those for which `considered`
/// holds) whose position equals that of an earlier considered point.
/// `-0.0` equals `0.0`.
pub(crate) fn duplicate_indices<C>(positions: &[Point3<f32>], considered: C) -> Vec<usize>
where
    C: Fn(&Point3<f32>) -> bool + Sync + Send,
{
    // Records hold the index alone (4 bytes a point): at 100M points the
    // memory matters more than gathering each position back.
    let shards = Shards::scatter(positions, &ByBits(considered), |index, _, _| index as u32);
    let per_shard = parallel::map_parts((0..SHARDS).collect(), |_, shard| {
        let mut seen = HashSet::with_capacity_and_hasher(shards.len(shard), table_hasher());
        shards
            .records(shard)
            .map(|&index| index as usize)
            .filter(|&index| !seen.insert(key(&positions[index])))
            .collect::<Vec<usize>>()
    });
    let mut duplicates: Vec<usize> = per_shard.into_iter().flatten().collect();
    duplicates.sort_unstable();
    duplicates
}

/// Shards considered points by the bits of their position.
struct ByBits<C>(C);

impl<C: Fn(&Point3<f32>) -> bool + Sync> ShardOf for ByBits<C> {
    type Item = Point3<f32>;

    #[inline(always)]
    fn place(&self, point: &Point3<f32>) -> Place {
        Place::shard(if (self.0)(point) {
            shard_of_words(bits(point))
        } else {
            SKIPPED
        })
    }
}

/// The bit patterns of a position's coordinates, with `-0.0` made `0.0`.
#[inline(always)]
fn bits(point: &Point3<f32>) -> [u32; 3] {
    [point.x, point.y, point.z].map(|v| (v + 0.0).to_bits())
}

/// The bit pattern of a position as one integer, with `-0.0` made `0.0`.
fn key(point: &Point3<f32>) -> u128 {
    let [x, y, z] = bits(point).map(u128::from);
    x | y << 32 | z << 64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn later_copies_are_duplicates_across_work_units() {
        let n = parallel::CHUNK_LEN * 2 + 5;
        let positions: Vec<Point3<f32>> = (0..n)
            .map(|i| Point3::new((i % 1000) as f32, -0.0, 1.0))
            .collect();
        let duplicates = duplicate_indices(&positions, |_| true);
        assert_eq!(duplicates, (1000..n).collect::<Vec<_>>());
        let signed_zero = [Point3::new(0.0, -0.0, 0.0), Point3::new(-0.0, 0.0, 0.0)];
        assert_eq!(duplicate_indices(&signed_zero, |_| true), vec![1]);
        assert!(duplicate_indices(&signed_zero, |p| p.x.is_sign_positive()).is_empty());
    }
}
