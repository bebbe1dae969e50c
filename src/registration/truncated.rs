//! Truncated least squares of one unknown by adaptive voting (Yang, Shi
//! and Carlone 2020): TEASER++'s scale and its translation, axis by axis.
//!
//! Each measurement `x_i` with bound `r_i` costs `min((x - x_i)^2 / r_i^2,
//! 1)`. The bounds' ends split the line into intervals on which the set of
//! measurements within their bound is fixed; on each, the cost is a convex
//! quadratic plus the count of the others, whose least value is the
//! weighted mean of the set clamped into the interval. The least over all
//! intervals is the exact minimiser, found in one sweep over the sorted
//! ends: `O(N log N)`.

/// The minimiser of the truncated cost of `values` with `bounds` (each
/// finite, `> 0`, as many as the values), and which values lie within
/// their bound of it (inclusive). `None` without values. Ties between
/// equal costs go to the smaller minimiser, so the answer depends only on
/// the inputs.
pub(crate) fn truncated_least_squares(values: &[f64], bounds: &[f64]) -> Option<(f64, Vec<bool>)> {
    debug_assert_eq!(values.len(), bounds.len());
    if values.is_empty() {
        return None;
    }
    // Sums are taken about the median so that values far from 0 (a
    // translation of 1e5) lose nothing to cancellation.
    let mut sorted = values.to_vec();
    sorted.sort_unstable_by(f64::total_cmp);
    let centre = sorted[sorted.len() / 2];
    // (position, entering, measurement): at equal positions entries come
    // first, so a closed bound counts where another one ends.
    let mut ends: Vec<(f64, bool, usize)> = values
        .iter()
        .zip(bounds)
        .enumerate()
        .flat_map(|(at, (&x, &r))| [(x - centre - r, true, at), (x - centre + r, false, at)])
        .collect();
    ends.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)).then(a.2.cmp(&b.2)));
    let count = values.len() as f64;
    let (mut members, mut weight, mut weighted, mut squares) = (0usize, 0.0, 0.0, 0.0);
    let mut best: Option<(f64, f64)> = None;
    for (at, &(position, entering, index)) in ends.iter().enumerate() {
        let x = values[index] - centre;
        let w = 1.0 / (bounds[index] * bounds[index]);
        if entering {
            members += 1;
            weight += w;
            weighted += w * x;
            squares += w * x * x;
        } else {
            members -= 1;
            if members == 0 {
                // Exactly empty: no rounding carried into the next group.
                (weight, weighted, squares) = (0.0, 0.0, 0.0);
            } else {
                weight -= w;
                weighted -= w * x;
                squares -= w * x * x;
            }
        }
        let Some(&(next, _, _)) = ends.get(at + 1) else {
            break;
        };
        if members == 0 {
            continue;
        }
        let estimate = (weighted / weight).clamp(position, next);
        let cost = (estimate * estimate * weight - 2.0 * estimate * weighted + squares).max(0.0)
            + (count - members as f64);
        if best.is_none_or(|(lowest, _)| cost < lowest) {
            best = Some((cost, estimate));
        }
    }
    let (_, estimate) = best.expect("the first end enters a measurement that a later end leaves");
    let estimate = estimate + centre;
    let inliers = values
        .iter()
        .zip(bounds)
        .map(|(&x, &r)| (x - estimate).abs() <= r)
        .collect();
    Some((estimate, inliers))
}

#[cfg(test)]
mod tests {
    use super::truncated_least_squares;

    /// The truncated cost at `x`.
    fn cost(values: &[f64], bounds: &[f64], x: f64) -> f64 {
        values
            .iter()
            .zip(bounds)
            .map(|(&v, &r)| ((x - v) * (x - v) / (r * r)).min(1.0))
            .sum()
    }

    #[test]
    fn the_minimiser_beats_a_fine_scan_of_the_line() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for trial in 0..200 {
            let n = 1 + trial % 15;
            let values: Vec<f64> = (0..n).map(|_| 1e5 + 10.0 * next()).collect();
            let bounds: Vec<f64> = (0..n).map(|_| 0.1 + 2.0 * next()).collect();
            let (estimate, inliers) = truncated_least_squares(&values, &bounds).unwrap();
            let found = cost(&values, &bounds, estimate);
            for step in 0..=20_000 {
                let x = 1e5 - 3.0 + 16.0 * step as f64 / 20_000.0;
                assert!(
                    found <= cost(&values, &bounds, x) + 1e-9,
                    "trial {trial}: {found} at {estimate}, less at {x}"
                );
            }
            for ((&v, &r), inside) in values.iter().zip(&bounds).zip(inliers) {
                assert_eq!(inside, (v - estimate).abs() <= r);
            }
        }
    }

    #[test]
    fn a_majority_outvotes_scattered_outliers() {
        let mut values = vec![2.0, 2.01, 1.99, 2.005, 1.995];
        values.extend([7.0, -3.0, 11.0, 40.0]);
        let bounds = vec![0.05; values.len()];
        let (estimate, inliers) = truncated_least_squares(&values, &bounds).unwrap();
        assert!((estimate - 2.0).abs() < 1e-9);
        assert_eq!(
            inliers,
            [true, true, true, true, true, false, false, false, false]
        );
        assert!(truncated_least_squares(&[], &[]).is_none());
    }
}
