//! The k + 1 smallest of a point's squared candidate distances, and their
//! mean root, without sorting.
//!
//! The candidates within a guessed reach are packed first (see
//! [`Candidates::within`]); they are counted against eight thresholds up to
//! that reach at once, the lowest holding k + 1 of them is kept, the few extra values
//! below it are dropped from the top, and the roots of the rest are summed
//! in fixed point, exactly, so the mean does not depend on the order the
//! candidates came in. Sorting a few dozen values per point took longer
//! than measuring all the distances.

use crate::near_candidates::Candidates;
use crate::wide::Wide;

/// The thresholds tried at once, as multiples of a guessed squared reach.
const RUNGS: [f32; 8] = [0.7, 0.8, 0.9, 1.0, 1.1, 1.25, 1.45, 1.7];

/// Extra values below the lowest threshold that are dropped one by one;
/// more than this makes the guess shrink.
const MAX_EXCESS: usize = 6;

/// Rounds of guessing before a full selection.
const MAX_ROUNDS: usize = 8;

/// Reusable buffer of [`nearest_mean`].
#[derive(Default)]
pub(crate) struct Selection {
    near: Vec<f32>,
}

/// The mean root of the `k + 1` smallest squared distances from `query` to
/// the `candidates` when all of them are `<= limit`, with the largest of them:
/// the query's mean distance to its `k` nearest other points (its own zero
/// is among the smallest) and its squared reach. `None` when fewer than
/// `k + 1` values are `<= limit`.
///
/// `guess` is a squared reach expected to be close, such as a neighbouring
/// query's; it only sets the speed.
#[inline(always)]
pub(crate) fn nearest_mean(
    candidates: &Candidates,
    query: [f32; 3],
    limit: f32,
    guess: Option<f32>,
    k: usize,
    selection: &mut Selection,
) -> Option<(f64, f32)> {
    let wanted = k + 1;
    let buffer = &mut selection.near;
    let mut base = guess.map_or(limit, |guess| guess.min(limit));
    let mut cut = (base * RUNGS[RUNGS.len() - 1]).min(limit);
    let mut len = candidates.within(query, cut, buffer);
    if len < wanted && cut < limit {
        cut = limit;
        base = limit / RUNGS[RUNGS.len() - 1];
        len = candidates.within(query, cut, buffer);
    }
    if len < wanted {
        return None;
    }
    for _ in 0..MAX_ROUNDS {
        let thresholds = RUNGS.map(|factor| (base * factor).min(cut));
        let counts = candidates.wide().counts_within(&buffer[..len], &thresholds);
        match counts.iter().position(|&count| count >= wanted) {
            Some(0) if counts[0] > wanted + MAX_EXCESS && base > 0.0 => base *= 0.5,
            Some(rung) => {
                len = candidates.wide().retain_within(buffer, len, thresholds[rung]);
                break;
            }
            None => break,
        }
    }
    if len - wanted > MAX_EXCESS {
        buffer[..len].select_nth_unstable_by(k, f32::total_cmp);
        len = wanted;
    }
    while len > wanted {
        let largest = largest_position(&buffer[..len]);
        buffer.swap(largest, len - 1);
        len -= 1;
    }
    Some(mean_and_reach(candidates.wide(), &buffer[..wanted], k))
}

/// The mean square root of `squared` over `k`: the mean distance when
/// `squared` holds a point's k + 1 nearest squared distances, its own zero
/// included. The roots are summed as fixed-point integers scaled to the
/// largest, so the sum is exact and the same in any order, and finer than
/// an f64 sum.
#[inline(always)]
pub(crate) fn mean_root(wide: Wide, squared: &[f32], k: usize) -> f64 {
    mean_and_reach(wide, squared, k).0
}

/// [`mean_root`], with the largest of `squared`.
#[inline(always)]
fn mean_and_reach(wide: Wide, squared: &[f32], k: usize) -> (f64, f32) {
    let largest = largest(squared);
    if largest == 0.0 {
        return (0.0, 0.0);
    }
    let largest_root = f64::from(largest).sqrt();
    let exponent = ((largest_root.to_bits() >> 52) & 0x7ff) as i64 - 1022;
    let headroom = 63 - i64::from(usize::BITS - squared.len().leading_zeros());
    let scale = f64::from_bits(((1023 + headroom - exponent) as u64) << 52);
    let sum = wide.sum_scaled_roots(squared, scale);
    (sum as f64 / scale / k as f64, largest)
}

/// The largest of `values` (non-negative; 0 when empty), compared as bits,
/// which order like the values and compare without branches.
#[inline(always)]
fn largest(values: &[f32]) -> f32 {
    f32::from_bits(values.iter().map(|value| value.to_bits()).max().unwrap_or(0))
}

/// The position of a largest value of `values` (not empty).
#[inline(always)]
fn largest_position(values: &[f32]) -> usize {
    let largest = largest(values).to_bits();
    values
        .iter()
        .position(|value| value.to_bits() == largest)
        .expect("a largest value")
}
