//! Hash sharding of point indices: the indices of the points that take part
//! are scattered, in parallel, into [`SHARDS`] shards by a 128-bit key's
//! hash, each shard holding its indices in increasing order. Work per shard
//! (deduplication, voxel accumulation) then runs in parallel on small,
//! cache-resident hash tables, and gives the same answer for any thread count.

use std::hash::BuildHasher;

use nalgebra::Point3;

use crate::parallel;

const SHARD_BITS: u32 = 8;

/// Number of shards.
pub(crate) const SHARDS: usize = 1 << SHARD_BITS;

/// The hasher of per-shard tables: seeded apart from the sharding hash,
/// whose top bits are equal within a shard (and a table's control bytes come
/// from exactly those bits).
pub(crate) fn table_hasher() -> foldhash::fast::FixedState {
    foldhash::fast::FixedState::with_seed(0x5eed)
}

/// Point indices grouped by shard, each work unit's lists kept apart so that
/// no pass has to join them.
pub(crate) struct Shards {
    /// `units[u][s]`: the indices of work unit `u` that fall in shard `s`.
    units: Vec<Vec<Vec<u32>>>,
}

impl Shards {
    /// Scatters the points for which `key` gives `Some` by that key.
    pub(crate) fn scatter<K>(positions: &[Point3<f32>], key: K) -> Shards
    where
        K: Fn(&Point3<f32>) -> Option<u128> + Sync + Send,
    {
        let hasher = foldhash::fast::FixedState::default();
        let shard_of = |key: u128| (hasher.hash_one(key) >> (64 - SHARD_BITS)) as usize;
        let units = parallel::map_chunks(positions, |chunk_index, chunk| {
            let start = chunk_index * parallel::CHUNK_LEN;
            let mut histogram = vec![0usize; SHARDS];
            let keyed: Vec<(u32, usize)> = chunk
                .iter()
                .enumerate()
                .filter_map(|(offset, point)| {
                    let shard = shard_of(key(point)?);
                    histogram[shard] += 1;
                    Some(((start + offset) as u32, shard))
                })
                .collect();
            let mut lists: Vec<Vec<u32>> = histogram.iter().map(|&n| Vec::with_capacity(n)).collect();
            for (index, shard) in keyed {
                lists[shard].push(index);
            }
            lists
        });
        Shards { units }
    }

    /// Number of indices in shard `shard`.
    pub(crate) fn len(&self, shard: usize) -> usize {
        self.units.iter().map(|lists| lists[shard].len()).sum()
    }

    /// The indices of shard `shard`, in increasing order.
    pub(crate) fn indices(&self, shard: usize) -> impl Iterator<Item = usize> + '_ {
        self.units
            .iter()
            .flat_map(move |lists| lists[shard].iter().map(|&i| i as usize))
    }
}
