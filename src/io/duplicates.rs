//! Exact-duplicate detection for clouds of millions of points: positions are
//! hashed in parallel, their indices scattered into 256 shards by hash (each
//! shard in index order, as every work unit keeps its own lists), and each shard deduplicated on its own with a small,
//! cache-resident set. The first occurrence of each position is the one kept,
//! whatever the thread count.

use std::collections::HashSet;
use std::hash::BuildHasher;

use nalgebra::Point3;

use crate::parallel;

/// log2 of the number of shards.
const SHARD_BITS: u32 = 8;
const SHARDS: usize = 1 << SHARD_BITS;

/// The sorted indices of the points (among those for which `considered`
/// holds) whose position equals that of an earlier considered point.
/// `-0.0` equals `0.0`.
pub(crate) fn duplicate_indices<C>(positions: &[Point3<f32>], considered: C) -> Vec<usize>
where
    C: Fn(&Point3<f32>) -> bool + Sync + Send,
{
    let hasher = foldhash::fast::FixedState::default();
    let shard_of = |key: u128| (hasher.hash_one(key) >> (64 - SHARD_BITS)) as usize;
    let histograms = parallel::map_chunks(positions, |_, chunk| {
        let mut histogram = vec![0usize; SHARDS];
        for point in chunk.iter().filter(|p| considered(p)) {
            histogram[shard_of(key(point))] += 1;
        }
        histogram
    });
    let scattered = parallel::map_chunks(positions, |chunk_index, chunk| {
        let start = chunk_index * parallel::CHUNK_LEN;
        let mut local: Vec<Vec<u32>> = histograms[chunk_index]
            .iter()
            .map(|&n| Vec::with_capacity(n))
            .collect();
        for (offset, point) in chunk.iter().enumerate().filter(|(_, p)| considered(p)) {
            local[shard_of(key(point))].push((start + offset) as u32);
        }
        local
    });
    let per_shard = parallel::map_parts((0..SHARDS).collect(), |_, shard| {
        let size = histograms.iter().map(|h| h[shard]).sum();
        // A second seed: within a shard the first hash's top bits are all equal,
        // and the set's control bytes are taken from exactly those bits.
        let mut seen = HashSet::with_capacity_and_hasher(size, foldhash::fast::FixedState::with_seed(0x5eed));
        scattered
            .iter()
            .flat_map(|local| &local[shard])
            .filter(|&&index| !seen.insert(key(&positions[index as usize])))
            .map(|&index| index as usize)
            .collect::<Vec<usize>>()
    });
    let mut duplicates: Vec<usize> = per_shard.into_iter().flatten().collect();
    duplicates.sort_unstable();
    duplicates
}

/// The bit pattern of a position as one integer, with `-0.0` made `0.0`.
fn key(point: &Point3<f32>) -> u128 {
    pack([point.x, point.y, point.z].map(|v| (v + 0.0).to_bits()))
}

/// Three 32-bit words as one integer (foldhash hashes it in one step).
fn pack([x, y, z]: [u32; 3]) -> u128 {
    u128::from(x) | u128::from(y) << 32 | u128::from(z) << 64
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
