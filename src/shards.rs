//! Hash sharding of points: a record of each point that takes part is
//! scattered, in parallel, into [`SHARDS`] shards by a 128-bit key's hash,
//! each shard holding its records in point order. Work per shard
//! (deduplication, voxel accumulation) then runs in parallel on small,
//! cache-resident hash tables, and gives the same answer for any thread count.

use std::hash::BuildHasher;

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

/// Records of items grouped by shard, each work unit's lists kept apart so
/// that no pass has to join them. A record carries what the work per shard
/// needs (an index, a key, a position), so that work reads its shard in
/// order instead of gathering from the whole cloud.
pub(crate) struct Shards<R> {
    /// `units[u][s]`: the records of work unit `u` that fall in shard `s`.
    units: Vec<Vec<Vec<R>>>,
}

impl<R: Copy + Send + Sync> Shards<R> {
    /// Scatters `record(index, item)` of the items for which it gives
    /// `Some((key, record))`, by the key's hash.
    pub(crate) fn scatter<T, F>(items: &[T], record: F) -> Self
    where
        T: Sync,
        F: Fn(usize, &T) -> Option<(u128, R)> + Sync + Send,
    {
        let hasher = foldhash::fast::FixedState::default();
        let shard_of = |key: u128| (hasher.hash_one(key) >> (64 - SHARD_BITS)) as u8;
        let units = parallel::map_chunks(items, |chunk_index, chunk| {
            let start = chunk_index * parallel::CHUNK_LEN;
            let mut histogram = vec![0usize; SHARDS];
            let keyed: Vec<Option<(R, u8)>> = chunk
                .iter()
                .enumerate()
                .map(|(offset, item)| {
                    let (key, record) = record(start + offset, item)?;
                    let shard = shard_of(key);
                    histogram[usize::from(shard)] += 1;
                    Some((record, shard))
                })
                .collect();
            let mut lists: Vec<Vec<R>> = histogram.iter().map(|&n| Vec::with_capacity(n)).collect();
            for (record, shard) in keyed.into_iter().flatten() {
                lists[usize::from(shard)].push(record);
            }
            lists
        });
        Shards { units }
    }

    /// Number of records in shard `shard`.
    pub(crate) fn len(&self, shard: usize) -> usize {
        self.units.iter().map(|lists| lists[shard].len()).sum()
    }

    /// The records of shard `shard`, in the order of their items.
    pub(crate) fn records(&self, shard: usize) -> impl Iterator<Item = &R> + '_ {
        self.units.iter().flat_map(move |lists| lists[shard].iter())
    }
}
