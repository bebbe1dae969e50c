//! The k-nearest search's inner loops (measuring, counting, packing and
//! summing roots), with AVX-512 ([`avx512`]) or AVX2 ([`avx2`]) where this
//! CPU has it (found at run time, called through `pulp`'s safe wrappers)
//! and a scalar twin elsewhere. Each version does the same f32 and f64
//! operations in the same order, with no fused multiply-add, so all give
//! the same bytes; the tests compare them.

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;

/// f32 lanes of a vector.
pub(crate) const LANES: usize = 16;

/// Which version of the loops runs.
#[derive(Clone, Copy)]
pub(crate) struct Wide {
    #[cfg(target_arch = "x86_64")]
    avx512: Option<pulp::x86::V4>,
    /// Used only where AVX-512 is not.
    #[cfg(target_arch = "x86_64")]
    avx2: Option<pulp::x86::V3>,
}

impl Wide {
    /// AVX-512, else AVX2, when `vectorised` and this CPU has it, else the
    /// scalar loops.
    pub(crate) fn new(vectorised: bool) -> Self {
        #[cfg(not(target_arch = "x86_64"))]
        let _ = vectorised;
        Wide {
            #[cfg(target_arch = "x86_64")]
            avx512: pulp::x86::V4::try_new().filter(|_| vectorised),
            #[cfg(target_arch = "x86_64")]
            avx2: pulp::x86::V3::try_new().filter(|_| vectorised),
        }
    }

    /// AVX2 even where AVX-512 is available, so that its loops are tested on
    /// every machine that has AVX2.
    #[cfg(all(test, target_arch = "x86_64"))]
    fn avx2_only() -> Self {
        Wide {
            avx512: None,
            avx2: pulp::x86::V3::try_new(),
        }
    }

    /// The squared distances `(dx² + dy²) + dz²` from `query` to the first
    /// `count` points of the columns `xs`, `ys`, `zs` (which go on at least
    /// [`LANES`] values further) that are `<= threshold`, in order, at the
    /// front of `near` (grown as needed, never shrunk, so it is not cleared
    /// for every query); returns how many.
    #[inline(always)]
    pub(crate) fn within(
        self,
        columns: [&[f32]; 3],
        count: usize,
        query: [f32; 3],
        threshold: f32,
        near: &mut Vec<f32>,
    ) -> usize {
        if near.len() < count + LANES {
            near.resize(count + LANES, 0.0);
        }
        #[cfg(target_arch = "x86_64")]
        if let Some(avx512) = self.avx512 {
            return avx512::within(avx512, columns, count, query, threshold, near);
        }
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = self.avx2 {
            return avx2::within(avx2, columns, count, query, threshold, near);
        }
        let mut kept = 0;
        for at in 0..count {
            let squared = squared_at(columns, at, query);
            near[kept] = squared;
            kept += usize::from(squared <= threshold);
        }
        kept
    }

    /// The squared distances from `query` to the first `count` points of
    /// `columns` (which, with `ids`, go on to a whole number of [`LANES`])
    /// that are `<= threshold`, at the front of `near`, and their `ids` at
    /// the front of `near_ids`, in the points' order; returns how many. The
    /// same squared distances as [`Wide::within`]. AVX2 wherever this CPU
    /// has it (an AVX-512 machine too).
    #[inline(always)]
    pub(crate) fn pack_within(
        self,
        (columns, ids): ([&[f32]; 3], &[u32]),
        count: usize,
        (query, threshold): ([f32; 3], f32),
        near: &mut Vec<f32>,
        near_ids: &mut Vec<u32>,
    ) -> usize {
        if near.len() < count + LANES {
            near.resize(count + LANES, 0.0);
        }
        if near_ids.len() < count + LANES {
            near_ids.resize(count + LANES, 0);
        }
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = self.avx2 {
            return avx2::pack_within(avx2, (columns, ids), count, (query, threshold), near, near_ids);
        }
        let mut kept = 0;
        for (at, &id) in ids[..count].iter().enumerate() {
            let squared = squared_at(columns, at, query);
            near[kept] = squared;
            near_ids[kept] = id;
            kept += usize::from(squared <= threshold);
        }
        kept
    }

    /// Calls `kept(position, squared)`, in order, for each position of the
    /// `runs` whose point of the columns `xs`, `ys`, `zs` (which go on at
    /// least [`LANES`] values past every run) is within `threshold` of
    /// `query`: the same squared distances as [`Wide::within`], for callers
    /// that need to know which points they are. AVX2 wherever this CPU has
    /// it (an AVX-512 machine too: the kept lanes are visited one by one, so
    /// the wider compare would gain little), entered once for all the runs.
    #[inline(always)]
    pub(crate) fn for_each_within(
        self,
        columns: [&[f32]; 3],
        runs: &[std::ops::Range<usize>],
        query: [f32; 3],
        threshold: f32,
        kept: impl FnMut(usize, f32),
    ) {
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = self.avx2 {
            return avx2::for_each_within(avx2, columns, runs, query, threshold, kept);
        }
        let mut kept = kept;
        for at in runs.iter().flat_map(Clone::clone) {
            let squared = squared_at(columns, at, query);
            if squared <= threshold {
                kept(at, squared);
            }
        }
    }

    /// Moves the first `len` values of `values` that are `<= lower` to its
    /// front and appends those above `lower` and `<= upper` to the front of
    /// `edge`, both in order; returns how many of each. `values` goes on at
    /// least [`LANES`] past `len`.
    #[inline(always)]
    pub(crate) fn split_within(
        self,
        values: &mut [f32],
        len: usize,
        (lower, upper): (f32, f32),
        edge: &mut Vec<f32>,
    ) -> (usize, usize) {
        if edge.len() < len + LANES {
            edge.resize(len + LANES, 0.0);
        }
        #[cfg(target_arch = "x86_64")]
        if let Some(avx512) = self.avx512 {
            return avx512::split_within(avx512, values, len, (lower, upper), edge);
        }
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = self.avx2 {
            return avx2::split_within(avx2, values, len, (lower, upper), edge);
        }
        let (mut low, mut between) = (0, 0);
        for position in 0..len {
            let value = values[position];
            values[low] = value;
            edge[between] = value;
            low += usize::from(value <= lower);
            between += usize::from(value > lower && value <= upper);
        }
        (low, between)
    }

    /// How many of the first `len` of `values` are `<= ` each of
    /// `thresholds`, in one pass. Fastest when `values` goes on [`LANES`]
    /// past `len`. AVX2 wherever this CPU has it.
    #[inline(always)]
    pub(crate) fn count_within_each<const N: usize>(
        self,
        values: &[f32],
        len: usize,
        thresholds: [f32; N],
    ) -> [usize; N] {
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = self.avx2 {
            return avx2::count_within_each(avx2, values, len, thresholds);
        }
        thresholds.map(|threshold| values[..len].iter().filter(|&&value| value <= threshold).count())
    }

    /// How many of the first `len` of `values` are `<= threshold`. Fastest
    /// when `values` goes on [`LANES`] past `len`.
    #[inline(always)]
    pub(crate) fn count_within(self, values: &[f32], len: usize, threshold: f32) -> usize {
        #[cfg(target_arch = "x86_64")]
        if let Some(avx512) = self.avx512 {
            return avx512::count_within(avx512, values, len, threshold);
        }
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = self.avx2 {
            return avx2::count_within(avx2, values, len, threshold);
        }
        values[..len].iter().filter(|&&value| value <= threshold).count()
    }

    /// The sum of `(sqrt(value as f64) * scale) as u64` over the first `len`
    /// of `values` (each term below 2^63, their sum too). Fastest when
    /// `values` goes on [`LANES`] past `len`.
    #[inline(always)]
    pub(crate) fn sum_scaled_roots(self, values: &[f32], len: usize, scale: f64) -> u64 {
        #[cfg(target_arch = "x86_64")]
        if let Some(avx512) = self.avx512 {
            return avx512::sum_scaled_roots(avx512, values, len, scale);
        }
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = self.avx2 {
            return avx2::sum_scaled_roots(avx2, values, len, scale);
        }
        values[..len]
            .iter()
            .map(|&value| (f64::from(value).sqrt() * scale) as u64)
            .sum()
    }
}

/// The `N` values of `values` from `at` (`< values.len()`): read in place
/// where `values` goes on that far, else copied and filled up with zeros.
#[inline(always)]
pub(super) fn lanes_at<const N: usize>(values: &[f32], at: usize) -> [f32; N] {
    if let Some(lanes) = values.get(at..at + N) {
        return lanes.try_into().expect("N values");
    }
    let tail = &values[at..];
    let mut lanes = [0.0; N];
    lanes[..tail.len()].copy_from_slice(tail);
    lanes
}

/// The squared distance `(dx² + dy²) + dz²` from `query` to the point at
/// `at` of `columns`: the scalar loops' measure, the vector lanes' too.
#[inline(always)]
fn squared_at([xs, ys, zs]: [&[f32]; 3], at: usize, query: [f32; 3]) -> f32 {
    let dx = xs[at] - query[0];
    let dy = ys[at] - query[1];
    let dz = zs[at] - query[2];
    dx * dx + dy * dy + dz * dz
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    /// Every vectorised version this machine runs: the widest, and AVX2.
    fn vectorised() -> Vec<Wide> {
        let mut versions = vec![Wide::new(true)];
        #[cfg(target_arch = "x86_64")]
        versions.push(Wide::avx2_only());
        versions
    }

    fn column(len: usize) -> impl Strategy<Value = Vec<f32>> {
        prop::collection::vec(-100.0f32..100.0, len)
    }

    proptest! {
        #[test]
        fn vectorised_loops_give_the_scalar_bytes(
            (xs, ys, zs) in (1usize..6).prop_flat_map(|b| (column(16 * b + 16), column(16 * b + 16), column(16 * b + 16))),
            query in prop::array::uniform3(-100.0f32..100.0),
            threshold in 0.0f32..20_000.0,
            scale in 1.0f64..1e12,
        ) {
            let scalar = Wide::new(false);
            for vector in vectorised() {
                let (mut near_vector, mut near_scalar) = (Vec::new(), Vec::new());
                let (mut kept_vector, mut kept_scalar) = (0, 0);
                for count in [xs.len() - LANES, xs.len() - LANES - 5] {
                    kept_vector = vector.within([&xs, &ys, &zs], count, query, threshold, &mut near_vector);
                    kept_scalar = scalar.within([&xs, &ys, &zs], count, query, threshold, &mut near_scalar);
                }
                let bits = |values: &[f32]| values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                prop_assert_eq!(bits(&near_vector[..kept_vector]), bits(&near_scalar[..kept_scalar]));
                // Runs that start and end anywhere, as a block's rows do.
                let runs = [0..1, 3..xs.len() - LANES - 3, 5..5, 7..xs.len() - LANES];
                let visited = |wide: Wide| {
                    let mut kept = Vec::new();
                    wide.for_each_within([&xs, &ys, &zs], &runs, query, threshold, |at, squared| kept.push((at, squared.to_bits())));
                    kept
                };
                prop_assert_eq!(visited(vector), visited(scalar));
                // Packed with ids, up to a count inside the padding, the
                // padding infinitely far and within an infinite threshold.
                let ids: Vec<u32> = (0..xs.len() as u32).rev().collect();
                let padded = |column: &[f32], count: usize| {
                    let mut column = column[..count].to_vec();
                    column.resize(count.next_multiple_of(LANES), f32::INFINITY);
                    column
                };
                for count in [xs.len() - LANES, xs.len() - LANES - 5] {
                    let columns = [padded(&xs, count), padded(&ys, count), padded(&zs, count)];
                    let columns = [&columns[0][..], &columns[1][..], &columns[2][..]];
                    for threshold in [threshold, f32::INFINITY] {
                        let packed = |wide: Wide| {
                            let (mut near, mut near_ids) = (Vec::new(), Vec::new());
                            let kept = wide.pack_within((columns, &ids), count, (query, threshold), &mut near, &mut near_ids);
                            (bits(&near[..kept]), near_ids[..kept].to_vec())
                        };
                        prop_assert_eq!(packed(vector), packed(scalar));
                    }
                }
                let len = xs.len() - 3;
                let thresholds = [-50.0, -1.0, 0.0, 3.0, threshold / 200.0, 99.0, f32::INFINITY];
                for values in [&xs[..], &xs[..len]] {
                    for threshold in thresholds {
                        prop_assert_eq!(vector.count_within(values, len, threshold), scalar.count_within(values, len, threshold));
                    }
                    prop_assert_eq!(vector.count_within_each(values, len, thresholds), scalar.count_within_each(values, len, thresholds));
                }
                // Two rungs, and one (nothing between): the values up to it kept.
                for rungs in [(threshold / 400.0, threshold / 200.0), (threshold / 200.0, threshold / 200.0)] {
                    let (mut split_vector, mut split_scalar) = (xs.clone(), xs.clone());
                    let (mut edge_vector, mut edge_scalar) = (Vec::new(), Vec::new());
                    let counts = vector.split_within(&mut split_vector, len, rungs, &mut edge_vector);
                    prop_assert_eq!(counts, scalar.split_within(&mut split_scalar, len, rungs, &mut edge_scalar));
                    prop_assert_eq!(bits(&split_vector[..counts.0]), bits(&split_scalar[..counts.0]));
                    prop_assert_eq!(bits(&edge_vector[..counts.1]), bits(&edge_scalar[..counts.1]));
                }
                let positive: Vec<f32> = xs.iter().map(|x| x.abs()).collect();
                for values in [&positive[..], &positive[..len]] {
                    prop_assert_eq!(vector.sum_scaled_roots(values, len, scale), scalar.sum_scaled_roots(values, len, scale));
                }
            }
        }
    }
}
