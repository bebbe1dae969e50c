//! The k-nearest search's inner loops (measuring, counting, packing and
//! summing roots), with AVX-512 where this CPU has it (found at run time,
//! called through `pulp`'s safe wrappers) and a scalar twin elsewhere. Each
//! pair does the same f32 and f64 operations in the same order, with no
//! fused multiply-add, so both give the same bytes; the tests compare them.

/// f32 lanes of a vector.
pub(crate) const LANES: usize = 16;

/// f64 lanes of a vector.
const WIDE_LANES: usize = 8;

/// Which version of the loops runs.
#[derive(Clone, Copy)]
pub(crate) struct Wide {
    #[cfg(target_arch = "x86_64")]
    avx512: Option<pulp::x86::V4>,
}

impl Wide {
    /// AVX-512 when `vectorised` and this CPU has it, else the scalar loops.
    pub(crate) fn new(vectorised: bool) -> Self {
        #[cfg(not(target_arch = "x86_64"))]
        let _ = vectorised;
        Wide {
            #[cfg(target_arch = "x86_64")]
            avx512: pulp::x86::V4::try_new().filter(|_| vectorised),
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
            return within_avx512(avx512, columns, count, query, threshold, near);
        }
        let [xs, ys, zs] = columns;
        let mut kept = 0;
        for at in 0..count {
            let dx = xs[at] - query[0];
            let dy = ys[at] - query[1];
            let dz = zs[at] - query[2];
            let squared = dx * dx + dy * dy + dz * dz;
            near[kept] = squared;
            kept += usize::from(squared <= threshold);
        }
        kept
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
            use std::arch::x86_64::__m512;
            let (low_limit, high_limit) = (avx512.splat_f32x16(lower), avx512.splat_f32x16(upper));
            let (mut low, mut between) = (0, 0);
            for at in (0..len).step_by(LANES) {
                let lanes: [f32; LANES] = values[at..at + LANES].try_into().expect("slack past len");
                let block = pulp::cast(lanes);
                let in_range = u16::MAX >> (LANES - (len - at).min(LANES));
                let below = avx512.cmp_le_f32x16(block, low_limit).0 & in_range;
                let above = avx512.cmp_le_f32x16(block, high_limit).0 & in_range & !below;
                let packed: __m512 = avx512.avx512f._mm512_maskz_compress_ps(below, pulp::cast(block));
                values[low..low + LANES].copy_from_slice(&pulp::cast::<_, [f32; LANES]>(packed));
                let packed: __m512 = avx512.avx512f._mm512_maskz_compress_ps(above, pulp::cast(block));
                edge[between..between + LANES].copy_from_slice(&pulp::cast::<_, [f32; LANES]>(packed));
                low += below.count_ones() as usize;
                between += above.count_ones() as usize;
            }
            return (low, between);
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

    /// How many of the first `len` of `values` are `<= threshold`. Fastest
    /// when `values` goes on [`LANES`] past `len`.
    #[inline(always)]
    pub(crate) fn count_within(self, values: &[f32], len: usize, threshold: f32) -> usize {
        #[cfg(target_arch = "x86_64")]
        if let Some(avx512) = self.avx512 {
            let limit = avx512.splat_f32x16(threshold);
            let mut count = 0;
            for at in (0..len).step_by(LANES) {
                let block = pulp::cast(lanes_at::<LANES>(values, at));
                let in_range = u16::MAX >> (LANES - (len - at).min(LANES));
                count += (avx512.cmp_le_f32x16(block, limit).0 & in_range).count_ones() as usize;
            }
            return count;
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
            use pulp::{f32x8, f64x8, u64x8};
            let scale = avx512.splat_f64x8(scale);
            let mut sums = [0u64; WIDE_LANES];
            for at in (0..len).step_by(WIDE_LANES) {
                let block = lanes_at::<WIDE_LANES>(values, at);
                let in_range = u8::MAX >> (WIDE_LANES - (len - at).min(WIDE_LANES));
                let wide: f64x8 = avx512.convert_f32x8_to_f64x8(pulp::cast::<_, f32x8>(block));
                let scaled = avx512.mul_f64x8(avx512.sqrt_f64x8(wide), scale);
                let terms: u64x8 = pulp::cast(
                    avx512
                        .avx512dq
                        ._mm512_maskz_cvttpd_epu64(in_range, pulp::cast(scaled)),
                );
                let terms: [u64; WIDE_LANES] = pulp::cast(terms);
                for (sum, term) in sums.iter_mut().zip(terms) {
                    *sum += term;
                }
            }
            return sums.iter().sum();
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
fn lanes_at<const N: usize>(values: &[f32], at: usize) -> [f32; N] {
    if let Some(lanes) = values.get(at..at + N) {
        return lanes.try_into().expect("N values");
    }
    let tail = &values[at..];
    let mut lanes = [0.0; N];
    lanes[..tail.len()].copy_from_slice(tail);
    lanes
}

/// [`Wide::within`] sixteen at a time: measures, compares and packs the
/// kept distances to the front of `near` (at least the candidate count plus
/// [`LANES`] long) with `vcompressps`; lanes past `count` are
/// masked off. Returns how many it kept.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn within_avx512(
    avx512: pulp::x86::V4,
    [xs, ys, zs]: [&[f32]; 3],
    count: usize,
    query: [f32; 3],
    threshold: f32,
    near: &mut [f32],
) -> usize {
    use pulp::f32x16;
    use std::arch::x86_64::__m512;

    let load = |column: &[f32], at: usize| -> f32x16 {
        let lanes: [f32; LANES] = column[at..at + LANES].try_into().expect("a padded column");
        pulp::cast(lanes)
    };
    let [qx, qy, qz] = query.map(|value| avx512.splat_f32x16(value));
    let limit = avx512.splat_f32x16(threshold);
    let mut kept = 0;
    for at in (0..count).step_by(LANES) {
        let dx = avx512.sub_f32x16(load(xs, at), qx);
        let dy = avx512.sub_f32x16(load(ys, at), qy);
        let dz = avx512.sub_f32x16(load(zs, at), qz);
        let squared = avx512.add_f32x16(
            avx512.add_f32x16(avx512.mul_f32x16(dx, dx), avx512.mul_f32x16(dy, dy)),
            avx512.mul_f32x16(dz, dz),
        );
        let in_range = u16::MAX >> (LANES - (count - at).min(LANES));
        let inside = avx512.cmp_le_f32x16(squared, limit).0 & in_range;
        let packed: __m512 = avx512
            .avx512f
            ._mm512_maskz_compress_ps(inside, pulp::cast(squared));
        let packed: [f32; LANES] = pulp::cast(packed);
        near[kept..kept + LANES].copy_from_slice(&packed);
        kept += inside.count_ones() as usize;
    }
    kept
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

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
            let (vector, scalar) = (Wide::new(true), Wide::new(false));
            let (mut near_vector, mut near_scalar) = (Vec::new(), Vec::new());
            let (mut kept_vector, mut kept_scalar) = (0, 0);
            for count in [xs.len() - LANES, xs.len() - LANES - 5] {
                kept_vector = vector.within([&xs, &ys, &zs], count, query, threshold, &mut near_vector);
                kept_scalar = scalar.within([&xs, &ys, &zs], count, query, threshold, &mut near_scalar);
            }
            let bits = |values: &[f32]| values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            prop_assert_eq!(bits(&near_vector[..kept_vector]), bits(&near_scalar[..kept_scalar]));
            let len = xs.len() - 3;
            let thresholds = [-50.0, -1.0, 0.0, 3.0, threshold / 200.0, 99.0, f32::INFINITY];
            for values in [&xs[..], &xs[..len]] {
                for threshold in thresholds {
                    prop_assert_eq!(vector.count_within(values, len, threshold), scalar.count_within(values, len, threshold));
                }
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
