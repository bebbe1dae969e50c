//! The AVX2 versions of [`super::Wide`]'s loops, eight f32 (four f64) lanes
//! at a time. AVX2 has no compress instruction, so kept lanes are packed
//! to the front by a permutation looked up from the comparison's mask.

use pulp::x86::V3;
use std::arch::x86_64::{__m256, __m256i, _CMP_LE_OQ};

use super::lanes_at;

/// f32 lanes of an AVX2 vector.
const HALF_LANES: usize = 8;

/// f64 lanes of an AVX2 vector.
const WIDE_LANES: usize = 4;

/// For each mask of eight lanes, the lanes that are set, in order, then
/// zeros: the permutation that packs them to the front.
const PACKING: [[u32; HALF_LANES]; 256] = packing_table();

const fn packing_table() -> [[u32; HALF_LANES]; 256] {
    let mut table = [[0u32; HALF_LANES]; 256];
    let mut mask = 0;
    while mask < 256 {
        let (mut lane, mut kept) = (0, 0);
        while lane < HALF_LANES {
            if mask & (1 << lane) != 0 {
                table[mask][kept] = lane as u32;
                kept += 1;
            }
            lane += 1;
        }
        mask += 1;
    }
    table
}

/// Eight values of `values` from `at`, which has them.
#[inline(always)]
fn load(values: &[f32], at: usize) -> __m256 {
    let lanes: [f32; HALF_LANES] = values[at..at + HALF_LANES].try_into().expect("padded values");
    pulp::cast(lanes)
}

/// Which of `block`'s lanes are `<= limit`, as bits, among the first
/// `live` (at most eight).
#[inline(always)]
fn lanes_within(avx2: V3, block: __m256, limit: __m256, live: usize) -> u32 {
    let in_range = 0xff_u32 >> (HALF_LANES - live.min(HALF_LANES));
    let compared = avx2.avx._mm256_cmp_ps::<_CMP_LE_OQ>(block, limit);
    avx2.avx._mm256_movemask_ps(compared).cast_unsigned() & in_range
}

/// Writes the lanes of `block` set in `mask` to the front of `out`.
#[inline(always)]
fn pack(avx2: V3, block: __m256, mask: u32, out: &mut [f32]) {
    let order: __m256i = pulp::cast(PACKING[mask as usize]);
    let packed = avx2.avx2._mm256_permutevar8x32_ps(block, order);
    out[..HALF_LANES].copy_from_slice(&pulp::cast::<_, [f32; HALF_LANES]>(packed));
}

/// The squared distances `(dx² + dy²) + dz²` from the broadcast `query`
/// to the eight points of the columns from `at` (which have them).
#[inline(always)]
fn squared_distances(avx2: V3, [xs, ys, zs]: [&[f32]; 3], at: usize, [qx, qy, qz]: [__m256; 3]) -> __m256 {
    let dx = avx2.avx._mm256_sub_ps(load(xs, at), qx);
    let dy = avx2.avx._mm256_sub_ps(load(ys, at), qy);
    let dz = avx2.avx._mm256_sub_ps(load(zs, at), qz);
    avx2.avx._mm256_add_ps(
        avx2.avx
            ._mm256_add_ps(avx2.avx._mm256_mul_ps(dx, dx), avx2.avx._mm256_mul_ps(dy, dy)),
        avx2.avx._mm256_mul_ps(dz, dz),
    )
}

/// [`super::Wide::within`].
#[inline(always)]
pub(super) fn within(
    avx2: V3,
    [xs, ys, zs]: [&[f32]; 3],
    count: usize,
    query: [f32; 3],
    threshold: f32,
    near: &mut [f32],
) -> usize {
    let query = query.map(|value| avx2.avx._mm256_set1_ps(value));
    let limit = avx2.avx._mm256_set1_ps(threshold);
    let mut kept = 0;
    for at in (0..count).step_by(HALF_LANES) {
        let squared = squared_distances(avx2, [xs, ys, zs], at, query);
        let inside = lanes_within(avx2, squared, limit, count - at);
        pack(avx2, squared, inside, &mut near[kept..]);
        kept += inside.count_ones() as usize;
    }
    kept
}

/// [`super::Wide::for_each_within`], compiled for AVX2 as one function
/// (the caller is not).
#[inline(always)]
pub(super) fn for_each_within(
    avx2: V3,
    [xs, ys, zs]: [&[f32]; 3],
    runs: &[std::ops::Range<usize>],
    query: [f32; 3],
    threshold: f32,
    mut kept: impl FnMut(usize, f32),
) {
    avx2.vectorize(
        #[inline(always)]
        || {
            let query = query.map(|value| avx2.avx._mm256_set1_ps(value));
            let limit = avx2.avx._mm256_set1_ps(threshold);
            for run in runs {
                for at in run.clone().step_by(HALF_LANES) {
                    let squared = squared_distances(avx2, [xs, ys, zs], at, query);
                    let mut inside = lanes_within(avx2, squared, limit, run.end - at);
                    if inside != 0 {
                        let lanes: [f32; HALF_LANES] = pulp::cast(squared);
                        while inside != 0 {
                            let lane = inside.trailing_zeros() as usize;
                            kept(at + lane, lanes[lane]);
                            inside &= inside - 1;
                        }
                    }
                }
            }
        },
    );
}

/// [`super::Wide::pack_within`], compiled for AVX2 as one function (the
/// caller is not): each vector's kept distances and ids packed to the front
/// by the same permutation, with no branch on which lanes were kept.
#[inline(always)]
pub(super) fn pack_within(
    avx2: V3,
    ([xs, ys, zs], ids): ([&[f32]; 3], &[u32]),
    count: usize,
    (query, threshold): ([f32; 3], f32),
    near: &mut [f32],
    near_ids: &mut [u32],
) -> usize {
    avx2.vectorize(
        #[inline(always)]
        || {
            let query = query.map(|value| avx2.avx._mm256_set1_ps(value));
            let limit = avx2.avx._mm256_set1_ps(threshold);
            let mut kept = 0;
            for at in (0..count).step_by(HALF_LANES) {
                let squared = squared_distances(avx2, [xs, ys, zs], at, query);
                let inside = lanes_within(avx2, squared, limit, count - at);
                let order: __m256i = pulp::cast(PACKING[inside as usize]);
                let packed = avx2.avx2._mm256_permutevar8x32_ps(squared, order);
                near[kept..kept + HALF_LANES].copy_from_slice(&pulp::cast::<_, [f32; HALF_LANES]>(packed));
                let lanes: [u32; HALF_LANES] = ids[at..at + HALF_LANES].try_into().expect("padded ids");
                let packed = avx2.avx2._mm256_permutevar8x32_epi32(pulp::cast(lanes), order);
                near_ids[kept..kept + HALF_LANES]
                    .copy_from_slice(&pulp::cast::<_, [u32; HALF_LANES]>(packed));
                kept += inside.count_ones() as usize;
            }
            kept
        },
    )
}

/// [`super::Wide::split_within`].
#[inline(always)]
pub(super) fn split_within(
    avx2: V3,
    values: &mut [f32],
    len: usize,
    (lower, upper): (f32, f32),
    edge: &mut [f32],
) -> (usize, usize) {
    let (low_limit, high_limit) = (avx2.avx._mm256_set1_ps(lower), avx2.avx._mm256_set1_ps(upper));
    let (mut low, mut between) = (0, 0);
    for at in (0..len).step_by(HALF_LANES) {
        let block = load(values, at);
        let below = lanes_within(avx2, block, low_limit, len - at);
        let above = lanes_within(avx2, block, high_limit, len - at) & !below;
        pack(avx2, block, below, &mut values[low..]);
        pack(avx2, block, above, &mut edge[between..]);
        low += below.count_ones() as usize;
        between += above.count_ones() as usize;
    }
    (low, between)
}

/// [`super::Wide::count_within`].
#[inline(always)]
pub(super) fn count_within(avx2: V3, values: &[f32], len: usize, threshold: f32) -> usize {
    let limit = avx2.avx._mm256_set1_ps(threshold);
    let mut count = 0;
    for at in (0..len).step_by(HALF_LANES) {
        let block = pulp::cast(lanes_at::<HALF_LANES>(values, at));
        count += lanes_within(avx2, block, limit, len - at).count_ones() as usize;
    }
    count
}

/// [`super::Wide::count_within_each`], compiled for AVX2 as one function
/// (the caller is not).
#[inline(always)]
pub(super) fn count_within_each<const N: usize>(
    avx2: V3,
    values: &[f32],
    len: usize,
    thresholds: [f32; N],
) -> [usize; N] {
    avx2.vectorize(
        #[inline(always)]
        || {
            let limits = thresholds.map(|threshold| avx2.avx._mm256_set1_ps(threshold));
            let mut counts = [0; N];
            for at in (0..len).step_by(HALF_LANES) {
                let block = pulp::cast(lanes_at::<HALF_LANES>(values, at));
                for (count, &limit) in counts.iter_mut().zip(&limits) {
                    *count += lanes_within(avx2, block, limit, len - at).count_ones() as usize;
                }
            }
            counts
        },
    )
}

/// [`super::Wide::sum_scaled_roots`]: the roots and products four at a
/// time; AVX2 has no conversion to u64, so each lane converts as the scalar
/// loop does.
#[inline(always)]
pub(super) fn sum_scaled_roots(avx2: V3, values: &[f32], len: usize, scale: f64) -> u64 {
    let scale = avx2.avx._mm256_set1_pd(scale);
    let mut sums = [0u64; WIDE_LANES];
    for at in (0..len).step_by(WIDE_LANES) {
        let block = lanes_at::<WIDE_LANES>(values, at);
        let wide = avx2.avx._mm256_cvtps_pd(pulp::cast(block));
        let scaled = avx2.avx._mm256_mul_pd(avx2.avx._mm256_sqrt_pd(wide), scale);
        let scaled: [f64; WIDE_LANES] = pulp::cast(scaled);
        let live = (len - at).min(WIDE_LANES);
        for (sum, term) in sums.iter_mut().zip(&scaled[..live]) {
            *sum += *term as u64;
        }
    }
    sums.iter().sum()
}
