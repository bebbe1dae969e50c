//! The k + 1 smallest of a point's squared candidate distances, and their
//! mean root, without sorting.
//!
//! The candidates within a guessed reach are packed first (see
//! [`Candidates::within`]); the lowest of eight thresholds up to that reach
//! holding k + 1 of them is found by bisection. The one below it holds
//! fewer, so every value up to it is among the k + 1 nearest and only the
//! few between the two are selected from. The roots are summed in fixed
//! point, exactly, so the mean does not depend on the order the candidates
//! came in. Sorting a few dozen values per point took longer than measuring
//! all the distances.

use crate::neighbors::candidates::Candidates;
use crate::neighbors::wide::Wide;

/// The thresholds tried at once, as multiples of a guessed squared reach.
const RUNGS: [f32; 8] = [0.7, 0.8, 0.9, 1.0, 1.1, 1.25, 1.45, 1.7];

/// Extra values below the lowest threshold beyond which the guess shrinks
/// rather than selecting among them all.
const MAX_EXCESS: usize = 6;

/// Rounds of guessing before a full selection.
const MAX_ROUNDS: usize = 8;

/// Reusable buffer of [`nearest_mean`].
#[derive(Default)]
pub(crate) struct Selection {
    near: Vec<f32>,
    edge: Vec<f32>,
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
    let wide = candidates.wide();
    for _ in 0..MAX_ROUNDS {
        let thresholds = RUNGS.map(|factor| (base * factor).min(cut));
        match lowest_rung(wide, &buffer[..], len, &thresholds, wanted) {
            Some((0, count)) if count > wanted + MAX_EXCESS && base > 0.0 => base *= 0.5,
            Some((0, _)) => {
                let rung = (thresholds[0], thresholds[0]);
                len = wide.split_within(buffer, len, rung, &mut selection.edge).0;
                break;
            }
            Some((rung, _)) => {
                let rungs = (thresholds[rung - 1], thresholds[rung]);
                let (low, between) = wide.split_within(buffer, len, rungs, &mut selection.edge);
                // All `low` values are among the k + 1 nearest (fewer than
                // k + 1 reach the lower rung); the rest are the smallest of
                // the few between the rungs.
                let picked = wanted - low;
                let edge = &mut selection.edge[..between];
                edge.select_nth_unstable_by(picked - 1, f32::total_cmp);
                let largest = edge[picked - 1];
                return Some(mean_of_roots(
                    wide,
                    [&buffer[..], &selection.edge[..]],
                    [low, picked],
                    largest,
                    k,
                ));
            }
            None => break,
        }
    }
    buffer[..len].select_nth_unstable_by(k, f32::total_cmp);
    let largest = buffer[k];
    Some(mean_of_roots(wide, [&buffer[..], &[]], [wanted, 0], largest, k))
}

/// The lowest of the ascending `thresholds` that at least `wanted` of the
/// first `len` of `values` are `<=`, with how many are, found by bisection:
/// three or four counting passes rather than one per threshold.
#[inline(always)]
fn lowest_rung(
    wide: Wide,
    values: &[f32],
    len: usize,
    thresholds: &[f32; RUNGS.len()],
    wanted: usize,
) -> Option<(usize, usize)> {
    let (mut low, mut high) = (0, thresholds.len());
    let mut count_at_high = 0;
    while low < high {
        let middle = (low + high) / 2;
        let count = wide.count_within(values, len, thresholds[middle]);
        if count >= wanted {
            high = middle;
            count_at_high = count;
        } else {
            low = middle + 1;
        }
    }
    (high < thresholds.len()).then_some((high, count_at_high))
}

/// The mean square root of `squared` over `k`: the mean distance when
/// `squared` holds a point's k + 1 nearest squared distances, its own zero
/// included. The roots are summed as fixed-point integers scaled to the
/// largest, so the sum is exact and the same in any order, and finer than
/// an f64 sum.
#[inline(always)]
pub(crate) fn mean_root(wide: Wide, squared: &[f32], k: usize) -> f64 {
    let largest = f32::from_bits(squared.iter().map(|value| value.to_bits()).max().unwrap_or(0));
    mean_of_roots(wide, [squared, &[]], [squared.len(), 0], largest, k).0
}

/// [`mean_root`] of the first `lens[0]` of `parts[0]` and the first
/// `lens[1]` of `parts[1]` together, whose largest is `largest`; with
/// `largest`, the squared reach.
#[inline(always)]
fn mean_of_roots(wide: Wide, parts: [&[f32]; 2], lens: [usize; 2], largest: f32, k: usize) -> (f64, f32) {
    if largest == 0.0 {
        return (0.0, 0.0);
    }
    let largest_root = f64::from(largest).sqrt();
    let exponent = ((largest_root.to_bits() >> 52) & 0x7ff) as i64 - 1022;
    let headroom = 63 - i64::from(usize::BITS - (lens[0] + lens[1]).leading_zeros());
    let scale = f64::from_bits(((1023 + headroom - exponent) as u64) << 52);
    let sum =
        wide.sum_scaled_roots(parts[0], lens[0], scale) + wide.sum_scaled_roots(parts[1], lens[1], scale);
    (sum as f64 / scale / k as f64, largest)
}
