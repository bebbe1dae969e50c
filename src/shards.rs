//! Hash sharding of points: a record of each point that takes part is
//! scattered, in parallel, into [`SHARDS`] shards by a hash of its key, each
//! shard holding its records in point order. Work per shard (deduplication,
//! voxel accumulation) then runs in parallel on small, cache-resident hash
//! tables, and gives the same answer for any thread count.

use crate::parallel;
use crate::simd::{self, Kernel};

const SHARD_BITS: u32 = 8;

/// Number of shards.
pub(crate) const SHARDS: usize = 1 << SHARD_BITS;

/// The shard of an item that takes no part.
pub(crate) const SKIPPED: u16 = SHARDS as u16;

/// Items whose shards are worked out together: a fixed trip count the
/// compiler unrolls and vectorises.
const BLOCK_LEN: usize = 16;

/// The shard of each item: below [`SHARDS`], or [`SKIPPED`]. Cheap and
/// branch-free, so that a block of them vectorises; implementations mark
/// [`ShardOf::shard`] `#[inline(always)]`.
pub(crate) trait ShardOf: Sync {
    /// The item sharded.
    type Item: Sync;

    /// The shard of `item`, usually [`shard_of_words`] of its key.
    fn shard(&self, item: &Self::Item) -> u16;
}

/// The shard of a key of three 32-bit words: the top bits of a sum of
/// multiplicative (Fibonacci) hashes, in which every bit of every word takes
/// part. Plain integer arithmetic, so a block of keys vectorises.
#[inline(always)]
pub(crate) fn shard_of_words(words: [u32; 3]) -> u16 {
    (mix_words(words) >> (64 - SHARD_BITS)) as u16
}

/// The sum (by xor) of the words' multiplicative hashes, whose top bits
/// [`shard_of_words`] takes.
#[inline(always)]
pub(crate) fn mix_words(words: [u32; 3]) -> u64 {
    const MULTIPLIERS: [u64; 3] = [
        0x9e37_79b9_7f4a_7c15,
        0xc2b2_ae3d_27d4_eb4f,
        0x1656_67b1_9e37_79f9,
    ];
    (u64::from(words[0]).wrapping_mul(MULTIPLIERS[0]))
        ^ (u64::from(words[1]).wrapping_mul(MULTIPLIERS[1]))
        ^ (u64::from(words[2]).wrapping_mul(MULTIPLIERS[2]))
}

/// The hasher of per-shard tables: independent of [`shard_of_words`], whose
/// top bits are equal within a shard.
pub(crate) fn table_hasher() -> foldhash::fast::FixedState {
    foldhash::fast::FixedState::with_seed(0x5eed)
}

/// Records of items grouped by shard: per work unit, one list sorted by
/// shard (stable, so in item order within a shard). A record carries what the
/// work per shard needs (an index, a position), so that work reads its shard
/// in order instead of gathering from the whole cloud.
pub(crate) struct Shards<R> {
    units: Vec<Unit<R>>,
}

/// One work unit's records, shard `s` at `records[starts[s]..starts[s + 1]]`.
struct Unit<R> {
    records: Vec<R>,
    starts: Vec<usize>,
}

impl<R: Copy + Send + Sync> Shards<R> {
    /// Scatters `record(index, item)` of every item whose shard is not
    /// [`SKIPPED`]. Two passes over each work unit: the shards (vectorised)
    /// and their histogram, then each record written to its place in the
    /// unit's one list (a counting sort; one allocation per unit, which
    /// stays in cache while it fills, costs half as much as a list per shard).
    pub(crate) fn scatter<S, F>(items: &[S::Item], shard_of: &S, record: F) -> Self
    where
        S: ShardOf,
        F: Fn(usize, &S::Item) -> R + Sync + Send,
    {
        let units = parallel::map_chunks(items, |chunk_index, chunk| {
            let start = chunk_index * parallel::CHUNK_LEN;
            let shards = simd::dispatch(ChunkShards { shard_of, chunk });
            // Shard `s` is counted at `starts[s + 2]` (skipped items at the
            // very end), so that after the running sum `starts[s + 1]` is
            // where shard `s` begins.
            let mut starts = vec![0; SHARDS + 3];
            for &shard in &shards {
                starts[usize::from(shard) + 2] += 1;
            }
            for shard in 2..SHARDS + 2 {
                starts[shard] += starts[shard - 1];
            }
            // `starts[s + 1]` moves up to where shard `s` ends as its
            // records go in, which is where shard `s + 1` begins.
            let taken = starts[SHARDS + 1];
            let Some(first) = shards.iter().position(|&shard| shard != SKIPPED) else {
                return Unit {
                    records: Vec::new(),
                    starts: vec![0; SHARDS + 1],
                };
            };
            let mut records = vec![record(start + first, &chunk[first]); taken];
            for (offset, (item, &shard)) in chunk.iter().zip(&shards).enumerate().skip(first) {
                if shard != SKIPPED {
                    let next = &mut starts[usize::from(shard) + 1];
                    records[*next] = record(start + offset, item);
                    *next += 1;
                }
            }
            starts.truncate(SHARDS + 1);
            Unit { records, starts }
        });
        Shards { units }
    }

    /// Number of records in shard `shard`.
    pub(crate) fn len(&self, shard: usize) -> usize {
        self.lists(shard).map(<[R]>::len).sum()
    }

    /// The records of shard `shard` in the order of their items, one slice
    /// per work unit.
    pub(crate) fn lists(&self, shard: usize) -> impl Iterator<Item = &[R]> + '_ {
        self.units
            .iter()
            .map(move |unit| &unit.records[unit.starts[shard]..unit.starts[shard + 1]])
    }

    /// The records of shard `shard`, in the order of their items.
    pub(crate) fn records(&self, shard: usize) -> impl Iterator<Item = &R> + '_ {
        self.lists(shard).flatten()
    }
}

/// The shard of every item of one work unit.
struct ChunkShards<'a, S: ShardOf> {
    shard_of: &'a S,
    chunk: &'a [S::Item],
}

impl<S: ShardOf> Kernel for ChunkShards<'_, S> {
    type Output = Vec<u16>;

    #[inline(always)]
    fn run(self) -> Vec<u16> {
        let mut shards = Vec::with_capacity(self.chunk.len());
        let (blocks, tail) = self.chunk.as_chunks::<BLOCK_LEN>();
        for block in blocks {
            let mut block_shards = [0; BLOCK_LEN];
            for (shard, item) in block_shards.iter_mut().zip(block) {
                *shard = self.shard_of.shard(item);
            }
            shards.extend_from_slice(&block_shards);
        }
        shards.extend(tail.iter().map(|item| self.shard_of.shard(item)));
        shards
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Items sharded by value; zero takes no part.
    struct ByValue;

    impl ShardOf for ByValue {
        type Item = u32;

        #[inline(always)]
        fn shard(&self, item: &u32) -> u16 {
            if *item == 0 {
                SKIPPED
            } else {
                shard_of_words([*item, 0, 0])
            }
        }
    }

    #[test]
    fn every_record_but_the_skipped_lands_in_its_shard_in_item_order() {
        let items: Vec<u32> = (0..parallel::CHUNK_LEN as u32 * 2 + 37)
            .map(|i| i % 5000)
            .collect();
        let shards = Shards::scatter(&items, &ByValue, |index, &value| (index, value));
        let mut total = 0;
        for shard in 0..SHARDS {
            let records: Vec<_> = shards.records(shard).copied().collect();
            assert_eq!(records.len(), shards.len(shard));
            assert!(records.windows(2).all(|pair| pair[0].0 < pair[1].0));
            assert!(records.iter().all(|&(index, value)| {
                items[index] == value && usize::from(ByValue.shard(&value)) == shard
            }));
            total += records.len();
        }
        assert_eq!(total, items.iter().filter(|&&v| v != 0).count());
    }

    #[test]
    fn shards_spread_neighbouring_keys() {
        let mut histogram = [0usize; SHARDS];
        for x in 0..64 {
            for y in 0..64 {
                histogram[usize::from(shard_of_words([x, y, 7]))] += 1;
            }
        }
        let (fewest, most) = (histogram.iter().min().unwrap(), histogram.iter().max().unwrap());
        assert!(*fewest >= 4 && *most <= 32, "{fewest}..{most}");
    }
}
