//! The AVX-512 versions of [`super::Wide`]'s loops, sixteen f32 (eight f64)
//! lanes at a time, packing with `vcompressps`.

use pulp::x86::V4;
use pulp::{f32x8, f32x16, f64x8, u64x8};
use std::arch::x86_64::__m512;

use super::{LANES, lanes_at};

/// f64 lanes of a vector.
const WIDE_LANES: usize = 8;

/// [`super::Wide::within`]: measures, compares and packs the kept distances
/// to the front of `near` (at least the candidate count plus [`LANES`]
/// long); lanes past `count` are masked off. Returns how many it kept.
#[inline(always)]
pub(super) fn within(
    avx512: V4,
    [xs, ys, zs]: [&[f32]; 3],
    count: usize,
    query: [f32; 3],
    threshold: f32,
    near: &mut [f32],
) -> usize {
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

/// [`super::Wide::split_within`].
#[inline(always)]
pub(super) fn split_within(
    avx512: V4,
    values: &mut [f32],
    len: usize,
    (lower, upper): (f32, f32),
    edge: &mut [f32],
) -> (usize, usize) {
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
    (low, between)
}

/// [`super::Wide::count_within`].
#[inline(always)]
pub(super) fn count_within(avx512: V4, values: &[f32], len: usize, threshold: f32) -> usize {
    let limit = avx512.splat_f32x16(threshold);
    let mut count = 0;
    for at in (0..len).step_by(LANES) {
        let block = pulp::cast(lanes_at::<LANES>(values, at));
        let in_range = u16::MAX >> (LANES - (len - at).min(LANES));
        count += (avx512.cmp_le_f32x16(block, limit).0 & in_range).count_ones() as usize;
    }
    count
}

/// [`super::Wide::sum_scaled_roots`].
#[inline(always)]
pub(super) fn sum_scaled_roots(avx512: V4, values: &[f32], len: usize, scale: f64) -> u64 {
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
    sums.iter().sum()
}
