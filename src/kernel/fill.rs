//! Large outputs filled in parallel: element-wise maps run block by block in
//! vectorised kernels ([`crate::kernel::simd`]) across rayon's pool in fixed chunks,
//! vectors assembled from pieces of known length, and vectors zeroed unit by
//! unit just before each unit is written.
//!
//! All write straight into the spare capacity of a new vector, so a 12 MB
//! result is written once, with no zeroing pass ahead of the work. That is
//! the crate's only `unsafe`: a `set_len` once every slot is known written,
//! by this module's own loops ([`map_into_fresh`], [`zeroed_in_units`]) or
//! through [`Piece`], whose only way in is a checked, in-order copy
//! ([`fill_pieces`]); and, in [`zeroed_in_units`], a unit's slots taken as
//! initialised once they are zeroed.

use std::mem::MaybeUninit;

use bytemuck::Zeroable;

use crate::kernel::parallel::{self, CHUNK_LEN};
use crate::kernel::simd::{self, Kernel};

/// Items per vectorised block: a fixed trip count the compiler unrolls.
const BLOCK_LEN: usize = 16;

/// An element-wise map with a validity test, both cheap and branch-free so
/// that a block of them vectorises. Implementations mark both methods
/// `#[inline(always)]`.
pub(crate) trait ElementMap: Sync {
    /// The input element.
    type In: Copy + Sync;
    /// The output element.
    type Out: Copy + Send;

    /// The image of one element (any value for an invalid one).
    fn map(&self, item: &Self::In) -> Self::Out;

    /// Whether `item` is acceptable input.
    fn is_valid(&self, item: &Self::In) -> bool;
}

/// `map` of every item, in order, in a new vector; or `Err` with the lowest
/// index whose item is not valid. One pass over the input.
pub(crate) fn map_into_fresh<M: ElementMap>(items: &[M::In], map: &M) -> Result<Vec<M::Out>, usize> {
    let mut out: Vec<M::Out> = Vec::with_capacity(items.len());
    let results = parallel::map_chunks_mut(&mut out.spare_capacity_mut()[..items.len()], |index, slots| {
        let start = index * CHUNK_LEN;
        let chunk = &items[start..start + slots.len()];
        let all_valid = simd::dispatch(WriteChunk { map, chunk, slots });
        first_invalid(map, start, chunk, all_valid)
    });
    // SAFETY: `map_chunks_mut` hands every chunk of the first `items.len()`
    // spare slots to the closure above exactly once, and `WriteChunk::run`
    // writes every slot of its chunk (whole blocks, then the tail) before it
    // returns; a panic in between leaves the length at zero.
    #[allow(unsafe_code)]
    unsafe {
        out.set_len(items.len());
    }
    results.into_iter().collect::<Result<(), usize>>()?;
    Ok(out)
}

/// A vector of `piece_lens.iter().sum()` values, made of consecutive pieces:
/// `fill(k, piece)` fills piece `k` (of `piece_lens[k]` slots), in parallel.
///
/// # Panics
/// When some `fill` leaves its piece short: a bug in the caller, never a
/// property of the input.
pub(crate) fn fill_pieces<T, F>(piece_lens: &[usize], fill: F) -> Vec<T>
where
    T: Copy + Send,
    F: Fn(usize, &mut Piece<'_, T>) + Sync + Send,
{
    let total = piece_lens.iter().sum();
    let mut out: Vec<T> = Vec::with_capacity(total);
    let mut rest = &mut out.spare_capacity_mut()[..total];
    let mut pieces = Vec::with_capacity(piece_lens.len());
    for &len in piece_lens {
        let (slots, after) = rest.split_at_mut(len);
        pieces.push(Piece { slots, filled: 0 });
        rest = after;
    }
    let full = parallel::map_parts(pieces, |index, mut piece| {
        fill(index, &mut piece);
        piece.filled == piece.slots.len()
    });
    assert!(full.iter().all(|&full| full), "a piece was left short");
    // SAFETY: the pieces tile the first `total` spare slots, each piece was
    // filled to its end, and `Piece::extend_from_slice` (its only write)
    // initialises the slots it counts, in order from the start.
    #[allow(unsafe_code)]
    unsafe {
        out.set_len(total);
    }
    out
}

/// A vector of `len` values made in parallel, `unit_len` (> 0) at a time:
/// each unit's task zeroes its slots, then `fill(unit_index, slots)` writes
/// over them; `fill`'s results in unit order.
///
/// Zeroing a unit just before it is filled brings its lines into the core's
/// cache in one sequential pass, so that scattered writes to the unit (a
/// counting sort's) then hit the cache. A vector zeroed up front (`calloc`)
/// has had its lines evicted again by the time they are written, and each
/// scattered write to a line not yet fetched waits for it.
pub(crate) fn zeroed_in_units<T, R, F>(len: usize, unit_len: usize, fill: F) -> (Vec<T>, Vec<R>)
where
    T: Zeroable + Send,
    R: Send,
    F: Fn(usize, &mut [T]) -> R + Sync + Send,
{
    let mut out: Vec<T> = Vec::with_capacity(len);
    let results = parallel::map_units_mut(&mut out.spare_capacity_mut()[..len], unit_len, |index, slots| {
        for slot in slots.iter_mut() {
            slot.write(T::zeroed());
        }
        // SAFETY: every slot of the unit was written just above.
        #[allow(unsafe_code)]
        let slots = unsafe { slots.assume_init_mut() };
        fill(index, slots)
    });
    // SAFETY: `map_units_mut` hands every unit of the first `len` spare slots
    // to the closure above exactly once, which zeroes each of its slots
    // before `fill` may write over them (with values of `T`, through a
    // `&mut [T]`); a panic in between leaves the length at zero.
    #[allow(unsafe_code)]
    unsafe {
        out.set_len(len);
    }
    (out, results)
}

/// The `parts` one after another in a new vector, copied in parallel.
pub(crate) fn concat<T: Copy + Send + Sync>(parts: &[&[T]]) -> Vec<T> {
    let lens: Vec<usize> = parts.iter().map(|part| part.len()).collect();
    fill_pieces(&lens, |part, piece| piece.extend_from_slice(parts[part]))
}

/// Uninitialised slots of a vector being filled by [`fill_pieces`], written
/// in order from the start.
pub(crate) struct Piece<'a, T> {
    slots: &'a mut [MaybeUninit<T>],
    filled: usize,
}

impl<T: Copy> Piece<'_, T> {
    /// Appends `values` after those already written.
    ///
    /// # Panics
    /// When they do not fit.
    pub(crate) fn extend_from_slice(&mut self, values: &[T]) {
        let end = self.filled + values.len();
        self.slots[self.filled..end].write_copy_of_slice(values);
        self.filled = end;
    }

    /// Appends `values` after those already written, one by one.
    ///
    /// # Panics
    /// When they do not fit.
    pub(crate) fn extend(&mut self, values: impl IntoIterator<Item = T>) {
        for value in values {
            self.slots[self.filled].write(value);
            self.filled += 1;
        }
    }
}

/// `map` of every item, written back in place; or `Err` with the lowest index
/// whose item is not valid (the slice is then partly mapped).
pub(crate) fn map_in_place<T, M>(items: &mut [T], map: &M) -> Result<(), usize>
where
    T: Copy + Send + Sync,
    M: ElementMap<In = T, Out = T>,
{
    parallel::map_chunks_mut(items, |index, chunk| {
        let all_valid = simd::dispatch(MapChunkInPlace {
            map,
            chunk: &mut *chunk,
        });
        first_invalid(map, index * CHUNK_LEN, chunk, all_valid)
    })
    .into_iter()
    .collect()
}

/// `Ok` when the chunk was all valid, else the index of its first invalid
/// item (found by a second look at this chunk only, on the error path).
fn first_invalid<M: ElementMap>(
    map: &M,
    start: usize,
    chunk: &[M::In],
    all_valid: bool,
) -> Result<(), usize> {
    if all_valid {
        return Ok(());
    }
    let offset = chunk.iter().position(|item| !map.is_valid(item));
    Err(start + offset.expect("a chunk reported an invalid item"))
}

/// Writes `map` of `chunk` into `slots` (of the same length).
struct WriteChunk<'a, M: ElementMap> {
    map: &'a M,
    chunk: &'a [M::In],
    slots: &'a mut [MaybeUninit<M::Out>],
}

impl<M: ElementMap> Kernel for WriteChunk<'_, M> {
    type Output = bool;

    #[inline(always)]
    fn run(self) -> bool {
        let (blocks, tail) = self.chunk.as_chunks::<BLOCK_LEN>();
        let (slot_blocks, slot_tail) = self.slots.as_chunks_mut::<BLOCK_LEN>();
        let mut all_valid = true;
        for (block, slots) in blocks.iter().zip(slot_blocks) {
            for (item, slot) in block.iter().zip(slots) {
                all_valid &= self.map.is_valid(item);
                slot.write(self.map.map(item));
            }
        }
        for (item, slot) in tail.iter().zip(slot_tail) {
            all_valid &= self.map.is_valid(item);
            slot.write(self.map.map(item));
        }
        all_valid
    }
}

/// Replaces every item of `chunk` by its image under `map`.
struct MapChunkInPlace<'a, T, M> {
    map: &'a M,
    chunk: &'a mut [T],
}

impl<T: Copy, M: ElementMap<In = T, Out = T>> Kernel for MapChunkInPlace<'_, T, M> {
    type Output = bool;

    #[inline(always)]
    fn run(self) -> bool {
        let mut all_valid = true;
        let (blocks, tail) = self.chunk.as_chunks_mut::<BLOCK_LEN>();
        for block in blocks {
            for item in block {
                all_valid &= self.map.is_valid(item);
                *item = self.map.map(item);
            }
        }
        for item in tail {
            all_valid &= self.map.is_valid(item);
            *item = self.map.map(item);
        }
        all_valid
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Doubles odd numbers; zero is invalid.
    struct DoubleNonZero;

    impl ElementMap for DoubleNonZero {
        type In = u32;
        type Out = u64;

        #[inline(always)]
        fn map(&self, item: &u32) -> u64 {
            u64::from(*item) * 2
        }

        #[inline(always)]
        fn is_valid(&self, item: &u32) -> bool {
            *item != 0
        }
    }

    #[test]
    fn fresh_map_covers_every_chunk_block_and_tail() {
        for len in [
            0,
            1,
            BLOCK_LEN - 1,
            BLOCK_LEN,
            CHUNK_LEN + 3,
            3 * CHUNK_LEN + BLOCK_LEN + 5,
        ] {
            let items: Vec<u32> = (1..=len as u32).collect();
            let mapped = map_into_fresh(&items, &DoubleNonZero).unwrap();
            assert_eq!(
                mapped,
                items.iter().map(|&v| u64::from(v) * 2).collect::<Vec<_>>()
            );
        }
    }

    #[test]
    fn first_invalid_index_is_reported_whatever_its_chunk() {
        let mut items: Vec<u32> = vec![1; 3 * CHUNK_LEN];
        items[2 * CHUNK_LEN + 7] = 0;
        items[CHUNK_LEN + 5] = 0;
        assert_eq!(map_into_fresh(&items, &DoubleNonZero), Err(CHUNK_LEN + 5));
    }

    #[test]
    fn pieces_are_joined_in_order() {
        let lens = [3, 0, CHUNK_LEN, 1];
        let joined = fill_pieces(&lens, |index, piece| {
            for _ in 0..lens[index] {
                piece.extend_from_slice(&[index]);
            }
        });
        let expected: Vec<usize> = lens.iter().enumerate().flat_map(|(i, &n)| vec![i; n]).collect();
        assert_eq!(joined, expected);
    }

    #[test]
    fn parts_are_concatenated_in_order() {
        let parts: [&[u32]; 4] = [&[1, 2], &[], &[3], &[4, 5, 6]];
        assert_eq!(concat(&parts), vec![1, 2, 3, 4, 5, 6]);
    }

    #[test]
    fn zeroed_units_are_zero_where_their_fill_does_not_write() {
        for len in [0, 1, 5, 15, 16, 47] {
            let (values, results) = zeroed_in_units(len, 5, |unit, slots| {
                assert!(slots.iter().all(|&value| value == 0u64));
                slots[0] = unit as u64 + 1;
                (unit, slots.len())
            });
            let units = len.div_ceil(5);
            let expected: Vec<u64> = (0..len)
                .map(|i| if i % 5 == 0 { (i / 5) as u64 + 1 } else { 0 })
                .collect();
            assert_eq!(values, expected);
            let lens: Vec<(usize, usize)> = (0..units).map(|unit| (unit, 5.min(len - unit * 5))).collect();
            assert_eq!(results, lens);
        }
    }

    #[test]
    #[should_panic(expected = "a piece was left short")]
    fn a_short_piece_is_a_panic_not_uninitialised_memory() {
        fill_pieces::<u8, _>(&[2, 2], |index, piece| {
            piece.extend_from_slice(&[0; 2][..index + 1])
        });
    }

    #[test]
    #[should_panic]
    fn an_overfull_piece_is_a_panic() {
        fill_pieces::<u8, _>(&[1], |_, piece| piece.extend_from_slice(&[0; 2]));
    }

    /// Squares, in place; zero is invalid.
    struct Square;

    impl ElementMap for Square {
        type In = u64;
        type Out = u64;

        #[inline(always)]
        fn map(&self, item: &u64) -> u64 {
            item * item
        }

        #[inline(always)]
        fn is_valid(&self, item: &u64) -> bool {
            *item != 0
        }
    }

    #[test]
    fn in_place_map_covers_every_item_and_reports_the_first_invalid() {
        let mut items: Vec<u64> = (1..=(CHUNK_LEN as u64 + 19)).collect();
        map_in_place(&mut items, &Square).unwrap();
        assert!(items.iter().zip(1..).all(|(&v, i)| v == i * i));
        let mut items: Vec<u64> = vec![1; CHUNK_LEN + 19];
        items[CHUNK_LEN + 2] = 0;
        assert_eq!(map_in_place(&mut items, &Square), Err(CHUNK_LEN + 2));
    }
}
