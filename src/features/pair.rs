//! The Simplified Point Feature Histogram of one point (Rusu, Blodow and
//! Beetz 2009): the three angles of the Darboux frame between the point
//! and each neighbour, binned 11 ways each. The definitions follow Open3D's
//! `ComputePairFeatures` and `ComputeSPFHFeature` (and so PCL's) to the
//! sign, the swap of the pair and the clamping of the bins, so that the
//! descriptors agree with theirs, not just in spirit.

use std::f64::consts::PI;

use nalgebra::Vector3;

/// Bins per angle feature.
pub(crate) const BINS: usize = 11;

/// Bins of a whole histogram: three features.
pub(crate) const LENGTH: usize = 3 * BINS;

/// What each sub-histogram of an SPFH (and of an FPFH's weighted part)
/// sums to: Open3D's and PCL's percentage scale.
pub(crate) const SUB_HISTOGRAM_SUM: f64 = 100.0;

/// One point's SPFH or FPFH: 33 bins, three sub-histograms of 11.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Histogram(pub(crate) [f32; LENGTH]);

impl Default for Histogram {
    fn default() -> Self {
        Histogram([0.0; LENGTH])
    }
}

/// A point with its normal, in f64.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Oriented {
    pub(crate) position: Vector3<f64>,
    pub(crate) normal: Vector3<f64>,
}

/// The pair features in Open3D's order `[theta, alpha, phi]`: the angle
/// of the second normal in the frame's `(w, u)` plane, the cosine of the
/// second normal with `v`, and the cosine of the first normal with the
/// line between the points. All zero for coincident points or a pair
/// along the first normal, where the frame is undefined.
///
/// The point whose normal makes the smaller angle with the line between
/// them is the frame's source, so the features do not depend on which of
/// the two asks.
fn pair_features(first: Oriented, second: Oriented) -> [f64; 3] {
    let mut line = second.position - first.position;
    let distance = line.norm();
    if distance == 0.0 {
        return [0.0; 3];
    }
    let first_cosine = first.normal.dot(&line) / distance;
    let second_cosine = second.normal.dot(&line) / distance;
    // Open3D compares the angles `acos(|cosine|)`; acos falls as the
    // cosine grows, so comparing the cosines is the same choice (and where
    // rounding would make the angles equal, either choice gives the same
    // features: they are symmetric in the pair).
    let (source, target, phi) = if first_cosine.abs() < second_cosine.abs() {
        line = -line;
        (second.normal, first.normal, -second_cosine)
    } else {
        (first.normal, second.normal, first_cosine)
    };
    let v = line.cross(&source);
    let v_norm = v.norm();
    if v_norm == 0.0 {
        return [0.0; 3];
    }
    let v = v / v_norm;
    let w = source.cross(&v);
    let alpha = v.dot(&target);
    let theta = w.dot(&target).atan2(source.dot(&target));
    [theta, alpha, phi]
}

/// The bin of `value` in `[low, low + width)` split into [`BINS`], the
/// ends clamped (Open3D's `floor` and clamp).
fn bin(value: f64, low: f64, width: f64) -> usize {
    let index = (BINS as f64 * (value - low) / width).floor();
    index.clamp(0.0, (BINS - 1) as f64) as usize
}

/// The SPFH of `point` against `neighbors` (the point itself not among
/// them): each sub-histogram sums to [`SUB_HISTOGRAM_SUM`], or all zero
/// without neighbours.
pub(crate) fn simplified_histogram(
    point: Oriented,
    neighbors: impl ExactSizeIterator<Item = Oriented>,
) -> Histogram {
    let mut bins = [0.0f64; LENGTH];
    if neighbors.len() == 0 {
        return Histogram::default();
    }
    let increment = SUB_HISTOGRAM_SUM / neighbors.len() as f64;
    for neighbor in neighbors {
        let [theta, alpha, phi] = pair_features(point, neighbor);
        bins[bin(theta, -PI, 2.0 * PI)] += increment;
        bins[BINS + bin(alpha, -1.0, 2.0)] += increment;
        bins[2 * BINS + bin(phi, -1.0, 2.0)] += increment;
    }
    Histogram(bins.map(|value| value as f32))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn oriented(position: [f64; 3], normal: [f64; 3]) -> Oriented {
        Oriented {
            position: position.into(),
            normal: Vector3::from(normal).normalize(),
        }
    }

    #[test]
    fn features_are_symmetric_in_the_pair() {
        let a = oriented([0.0, 0.0, 0.0], [0.1, 0.2, 1.0]);
        let b = oriented([1.0, 0.5, 0.2], [-0.3, 0.4, 0.8]);
        let ab = pair_features(a, b);
        let ba = pair_features(b, a);
        for (x, y) in ab.iter().zip(&ba) {
            assert!((x - y).abs() < 1e-12, "{ab:?} {ba:?}");
        }
    }

    #[test]
    fn coplanar_parallel_normals_give_the_middle_bins() {
        let a = oriented([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]);
        let b = oriented([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]);
        assert_eq!(pair_features(a, b), [0.0, 0.0, 0.0]);
        let histogram = simplified_histogram(a, [b, b].into_iter());
        for start in [0, BINS, 2 * BINS] {
            assert_eq!(histogram.0[start + 5], 100.0);
        }
    }

    #[test]
    fn bins_clamp_both_ends() {
        assert_eq!(bin(-PI, -PI, 2.0 * PI), 0);
        assert_eq!(bin(PI, -PI, 2.0 * PI), BINS - 1);
        assert_eq!(bin(1.0, -1.0, 2.0), BINS - 1);
        assert_eq!(bin(-1.5, -1.0, 2.0), 0);
    }

    #[test]
    fn each_sub_histogram_sums_to_one_hundred() {
        let a = oriented([0.0, 0.0, 0.0], [0.0, 0.3, 1.0]);
        let neighbors =
            (0..7).map(|i| oriented([i as f64, (i * i) as f64 * 0.1, 0.3], [0.2 * i as f64, 1.0, 0.5]));
        let histogram = simplified_histogram(a, neighbors);
        for start in [0, BINS, 2 * BINS] {
            let sum: f32 = histogram.0[start..start + BINS].iter().sum();
            assert!((sum - 100.0).abs() < 1e-4, "{sum}");
        }
    }
}
