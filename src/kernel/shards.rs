//! Sharding of points: a record of each point that takes part is scattered,
//! in parallel, into [`SHARDS`] shards (by a hash of its key, or by a run of
//! a dense grid's cells), each shard holding its records in point order. Work
//! per shard (deduplication, voxel accumulation) then runs in parallel on
//! small, cache-resident tables, and gives the same answer for any thread
//! count.

use bytemuck::Zeroable;

use crate::kernel::fill;
use crate::kernel::simd::{self, Kernel};

/// Bits of a shard number.
pub(crate) const SHARD_BITS: u32 = 8;

/// Number of shards.
pub(crate) const SHARDS: usize = 1 << SHARD_BITS;

/// The shard of an item that takes no part.
pub(crate) const SKIPPED: u16 = SHARDS as u16;

/// Items whose shards are worked out together: a fixed trip count the
/// compiler unrolls and vectorises.
const BLOCK_LEN: usize = 16;

/// Items per work unit of the scatter: few enough that a unit's items, their
/// places and their records (16k points: 192 + 64 + 320 KB for the voxels)
/// stay in a core's L2 cache while they are scattered; longer units outgrow
/// L2, shorter ones leave more, shorter runs for the work per shard.
/// Re-tune with the `voxel_downsample` bench.
pub(crate) const UNIT_LEN: usize = 1 << 14;

/// Where an item goes: its shard, below [`SHARDS`] or [`SKIPPED`], and a
/// key that the work on the shard may use (a voxel's cell among the shard's
/// run of a dense grid), handed to the record of the item.
#[derive(Clone, Copy, Default)]
pub(crate) struct Place {
    /// The item's shard.
    pub(crate) shard: u16,
    /// What the shard's work knows the item by, if anything.
    pub(crate) key: u16,
}

impl Place {
    /// Shard `shard`, no key.
    #[inline(always)]
    pub(crate) fn shard(shard: u16) -> Self {
        Place { shard, key: 0 }
    }
}

/// The place of each item. Cheap and branch-free, so that a block of them
/// vectorises; implementations mark [`ShardOf::place`] `#[inline(always)]`.
pub(crate) trait ShardOf: Sync {
    /// The item sharded.
    type Item: Sync;

    /// The place of `item`, usually in the shard [`shard_of_words`] of its key.
    fn place(&self, item: &Self::Item) -> Place;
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

/// Records of items grouped by shard: per work unit, one run of the
/// records sorted by shard (stable, so in item order within a shard). A
/// record carries what the work per shard needs (an index, a position), so
/// that work reads its shard in order instead of gathering from the whole
/// cloud.
pub(crate) struct Shards<R> {
    /// Every unit's run, one after the other, in a single allocation:
    /// freed and asked for again at the same size, glibc's allocator hands
    /// it back without having returned it to the system, so that calls after
    /// the first do not fault its pages in again (one allocation per unit
    /// was trimmed away and faulted in on every call).
    records: Vec<R>,
    /// Per work unit, where shard `s` is: `records[starts[s]..starts[s + 1]]`.
    units: Vec<Vec<usize>>,
}

impl<R: Copy + Send + Sync + Zeroable> Shards<R> {
    /// Scatters `record(index, item, key)` of every item whose shard is
    /// not [`SKIPPED`], `key` from its [`Place`]. Two passes over each work
    /// unit: the places (vectorised) and a histogram of their shards, then
    /// each record written to its place in the unit's run (a counting sort).
    pub(crate) fn scatter<S, F>(items: &[S::Item], shard_of: &S, record: F) -> Self
    where
        S: ShardOf,
        F: Fn(usize, &S::Item, u16) -> R + Sync + Send,
    {
        // One slot per item, skipped or not, so that each unit's run starts
        // at its first item; a unit's slots are zeroed by its own task just
        // before its records are scattered into them (see
        // `fill::zeroed_in_units`), and skipped items leave zeroes.
        let (records, units) = fill::zeroed_in_units(items.len(), UNIT_LEN, |unit, run| {
            let start = unit * UNIT_LEN;
            let chunk = &items[start..start + run.len()];
            let places = simd::dispatch(ChunkPlaces { shard_of, chunk });
            // Shard `s` is counted at `starts[s + 2]` (skipped items at the
            // very end), so that after the running sum `starts[s + 1]` is
            // where shard `s` begins.
            let mut starts = vec![0; SHARDS + 3];
            for place in &places {
                starts[usize::from(place.shard) + 2] += 1;
            }
            for shard in 2..SHARDS + 2 {
                starts[shard] += starts[shard - 1];
            }
            // `starts[s + 1]` moves up to where shard `s` ends as its
            // records go in, which is where shard `s + 1` begins.
            for (offset, (item, place)) in chunk.iter().zip(&places).enumerate() {
                if place.shard != SKIPPED {
                    let next = &mut starts[usize::from(place.shard) + 1];
                    run[*next] = record(start + offset, item, place.key);
                    *next += 1;
                }
            }
            starts.truncate(SHARDS + 1);
            starts.iter_mut().for_each(|place| *place += start);
            starts
        });
        Shards { records, units }
    }

    /// Number of records in shard `shard`.
    pub(crate) fn len(&self, shard: usize) -> usize {
        self.units
            .iter()
            .map(|starts| starts[shard + 1] - starts[shard])
            .sum()
    }

    /// The records of shard `shard` in the order of their items, one run per
    /// work unit, each with the index of the unit's first item
    /// (a multiple of [`UNIT_LEN`]).
    pub(crate) fn runs(&self, shard: usize) -> impl Iterator<Item = (usize, &[R])> + '_ {
        self.units
            .iter()
            .enumerate()
            .map(move |(unit, starts)| (unit * UNIT_LEN, &self.records[starts[shard]..starts[shard + 1]]))
    }

    /// The records of shard `shard`, in the order of their items.
    pub(crate) fn records(&self, shard: usize) -> impl Iterator<Item = &R> + '_ {
        self.runs(shard).flat_map(|(_, run)| run)
    }
}

/// The place of every item of one work unit.
struct ChunkPlaces<'a, S: ShardOf> {
    shard_of: &'a S,
    chunk: &'a [S::Item],
}

impl<S: ShardOf> Kernel for ChunkPlaces<'_, S> {
    type Output = Vec<Place>;

    #[inline(always)]
    fn run(self) -> Vec<Place> {
        let mut places = Vec::with_capacity(self.chunk.len());
        let (blocks, tail) = self.chunk.as_chunks::<BLOCK_LEN>();
        for block in blocks {
            let mut block_places = [Place::default(); BLOCK_LEN];
            for (place, item) in block_places.iter_mut().zip(block) {
                *place = self.shard_of.place(item);
            }
            places.extend_from_slice(&block_places);
        }
        places.extend(tail.iter().map(|item| self.shard_of.place(item)));
        places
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
        fn place(&self, item: &u32) -> Place {
            if *item == 0 {
                Place::shard(SKIPPED)
            } else {
                Place {
                    shard: shard_of_words([*item, 0, 0]),
                    key: (*item % 7) as u16,
                }
            }
        }
    }

    #[test]
    fn every_record_but_the_skipped_lands_in_its_shard_in_item_order() {
        let items: Vec<u32> = (0..UNIT_LEN as u32 * 2 + 37).map(|i| i % 5000).collect();
        let shards = Shards::scatter(&items, &ByValue, |index, &value, key| {
            [index as u32, value, u32::from(key)]
        });
        let mut total = 0;
        for shard in 0..SHARDS {
            let records: Vec<_> = shards.records(shard).copied().collect();
            assert_eq!(records.len(), shards.len(shard));
            assert!(records.windows(2).all(|pair| pair[0][0] < pair[1][0]));
            assert!(records.iter().all(|&[index, value, key]| {
                let place = ByValue.place(&value);
                items[index as usize] == value
                    && usize::from(place.shard) == shard
                    && u32::from(place.key) == key
            }));
            for (first, run) in shards.runs(shard) {
                let unit = first..first + UNIT_LEN;
                assert!(run.iter().all(|record| unit.contains(&(record[0] as usize))));
            }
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
