//! A stable least-significant-digit radix sort of `u64` values by a range
//! of their bits, in parallel per work unit: each pass counts the digits of
//! every unit, splits the output into one slice per (digit, unit) in that
//! order, and lets every unit move its values into its own slices. Passes
//! whose digit is the same for every value are skipped.
//!
//! It sorts the neighbour grid's keys: 32 bits of cell and sub-cell above
//! the point index, so four 8-bit passes, where a comparison sort would
//! compare the whole `u64` (the `statistical_outliers` bench shows the
//! grid's share). Being stable, it leaves values with equal sorting bits in their input
//! order, whatever the thread count, which is what the grid needs of it:
//! `rdst`, the radix sort crate, is unstable.

use std::ops::Range;

use crate::kernel::parallel::{self, CHUNK_LEN};

/// Bits of one digit.
const DIGIT_BITS: u32 = 8;

/// Values a digit takes.
const DIGITS: usize = 1 << DIGIT_BITS;

/// `values` sorted stably by their bits in `bits` (each ignored bit above
/// them may be anything; those below keep the input order among equals).
pub(crate) fn sort_by_bits(values: Vec<u64>, bits: Range<u32>) -> Vec<u64> {
    let mut from = values;
    let mut to = vec![0u64; from.len()];
    for shift in bits.clone().step_by(DIGIT_BITS as usize) {
        let width = DIGIT_BITS.min(bits.end - shift);
        let mask = (1u64 << width) - 1;
        let digit = |value: u64| ((value >> shift) & mask) as usize;
        let counts = parallel::map_chunks(&from, |_, unit| {
            let mut counts = [0usize; DIGITS];
            for &value in unit {
                counts[digit(value)] += 1;
            }
            counts
        });
        let is_constant = (0..DIGITS).any(|d| counts.iter().map(|unit| unit[d]).sum::<usize>() == from.len());
        if is_constant {
            continue;
        }
        let mut rest = &mut to[..];
        let mut slices: Vec<Vec<&mut [u64]>> = counts.iter().map(|_| Vec::with_capacity(DIGITS)).collect();
        for d in 0..DIGITS {
            for (unit_slices, unit_counts) in slices.iter_mut().zip(&counts) {
                let (slice, after) = std::mem::take(&mut rest).split_at_mut(unit_counts[d]);
                unit_slices.push(slice);
                rest = after;
            }
        }
        let parts: Vec<_> = from.chunks(CHUNK_LEN).zip(slices).collect();
        parallel::map_parts(parts, |_, (unit, mut outputs)| {
            let mut filled = [0usize; DIGITS];
            for &value in unit {
                let d = digit(value);
                outputs[d][filled[d]] = value;
                filled[d] += 1;
            }
        });
        std::mem::swap(&mut from, &mut to);
    }
    from
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]

        #[test]
        fn sorts_stably_by_the_chosen_bits(
            seeds in prop::collection::vec(any::<u64>(), 1..600),
            repeat in 1usize..400,
            low in 0u32..24,
            width in 1u32..30,
        ) {
            // Enough values for several work units, with many equal keys.
            let values: Vec<u64> = (0..seeds.len() * repeat)
                .map(|i| seeds[i % seeds.len()] ^ (i as u64).wrapping_mul(0x9e37_79b9) << 40)
                .collect();
            let bits = low..low + width;
            let key = |value: &u64| (value >> low) & ((1u64 << width) - 1);
            let mut expected = values.clone();
            expected.sort_by_key(key);
            prop_assert_eq!(sort_by_bits(values, bits), expected);
        }
    }

    #[test]
    fn values_sharing_every_digit_keep_their_order() {
        let values: Vec<u64> = (0..200_000u64)
            .map(|i| 0xab << 16 | (199_999 - i) << 32)
            .collect();
        assert_eq!(sort_by_bits(values.clone(), 16..32), values);
    }
}
