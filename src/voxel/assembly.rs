//! The voxels' centroids, mean colours and normals, put in the order of
//! their first points.

use nalgebra::{Point3, Vector3};

use super::sums::ShardSums;
use crate::cloud::PointCloud;
use crate::cloud::buffers::{CloudBuffers, CloudSlots};
use crate::kernel::parallel;

/// One shard's voxels, finished: their first points and output attributes,
/// in the order of their first points.
pub(super) struct FinishedShard {
    firsts: Vec<u32>,
    positions: Vec<Point3<f32>>,
    normals: Option<Vec<Vector3<f32>>>,
    colors: Option<Vec<[u8; 3]>>,
}

impl ShardSums<'_> {
    /// The centroid of each voxel, its colour averaged (rounded to the
    /// nearest integer) if `with_colors`, and its normal averaged and
    /// re-normalised if the cloud has normals (the first point's normal where
    /// they cancel). Done by the shard's task while its sums are in cache.
    pub(super) fn finish(self, with_colors: bool) -> FinishedShard {
        let voxels = &self.voxels;
        FinishedShard {
            firsts: voxels.iter().map(|voxel| voxel.first).collect(),
            positions: voxels
                .iter()
                .map(|voxel| Point3::from(voxel.position / f64::from(voxel.count)).cast::<f32>())
                .collect(),
            normals: self.normals.map(|normals| {
                voxels
                    .iter()
                    .zip(&self.normal_sums)
                    .map(|(voxel, sum)| match sum.try_normalize(0.0) {
                        Some(unit) if unit.iter().all(|c| c.is_finite()) => unit.cast::<f32>(),
                        _ => normals[voxel.first as usize],
                    })
                    .collect()
            }),
            colors: with_colors.then(|| {
                voxels
                    .iter()
                    .map(|voxel| {
                        // Exact in f64: the sums stay below 2^40, and a mean
                        // that is not whole is at least 1 / count (2^-32)
                        // from the next whole number, far more than the
                        // division's rounding.
                        let count = f64::from(voxel.count);
                        voxel
                            .color
                            .map(|sum| ((sum as f64 + (count / 2.0).floor()) / count) as u8)
                    })
                    .collect()
            }),
        }
    }
}

/// The cloud of every shard's voxels, each at its rank among all the
/// voxels' first points (of a cloud of `len` points). The first points are
/// split by work unit of the input: a unit's voxels take a run of the
/// output, and are ranked, in parallel, in a bitmap of the unit's points.
pub(super) fn assemble(shards: &[FinishedShard], len: usize) -> PointCloud {
    let units = parallel::ranges(len, parallel::CHUNK_LEN);
    // `cuts[shard][unit]`: where the shard's voxels whose first point is in
    // the unit begin; the last one is the shard's number of voxels.
    let cuts: Vec<Vec<usize>> = parallel::map_collect(shards, |shard| {
        let mut cuts: Vec<usize> = units
            .iter()
            .map(|unit| {
                shard
                    .firsts
                    .partition_point(|&first| (first as usize) < unit.start)
            })
            .collect();
        cuts.push(shard.firsts.len());
        cuts
    });
    let lens: Vec<usize> = (0..units.len())
        .map(|unit| cuts.iter().map(|cuts| cuts[unit + 1] - cuts[unit]).sum())
        .collect();
    let with_normals = shards.iter().any(|shard| shard.normals.is_some());
    let with_colors = shards.iter().any(|shard| shard.colors.is_some());
    let mut buffers = CloudBuffers::new(lens.iter().sum(), with_normals, with_colors);
    let runs = buffers.split(&lens);
    parallel::map_parts(runs, |unit, mut run| {
        place_unit(&mut run, shards, &cuts, unit, units[unit].start);
    });
    buffers.into_cloud()
}

/// Places every shard's voxels whose first point is in unit `unit` (its
/// first point at `start`) in `run`, at their rank among those first points.
fn place_unit(
    run: &mut CloudSlots,
    shards: &[FinishedShard],
    cuts: &[Vec<usize>],
    unit: usize,
    start: usize,
) {
    let in_unit = |shard: usize| cuts[shard][unit]..cuts[shard][unit + 1];
    let mut firsts = vec![0u64; parallel::CHUNK_LEN / 64];
    for (index, shard) in shards.iter().enumerate() {
        for &first in &shard.firsts[in_unit(index)] {
            let offset = first as usize - start;
            firsts[offset / 64] |= 1 << (offset % 64);
        }
    }
    let mut before = Vec::with_capacity(firsts.len());
    let mut total = 0;
    for word in &firsts {
        before.push(total);
        total += word.count_ones() as usize;
    }
    for (index, shard) in shards.iter().enumerate() {
        for voxel in in_unit(index) {
            let offset = shard.firsts[voxel] as usize - start;
            let (word, bit) = (offset / 64, offset % 64);
            let rank = before[word] + (firsts[word] & ((1 << bit) - 1)).count_ones() as usize;
            run.positions[rank] = shard.positions[voxel];
            if let (Some(normals), Some(shard_normals)) = (&mut run.normals, &shard.normals) {
                normals[rank] = shard_normals[voxel];
            }
            if let (Some(colors), Some(shard_colors)) = (&mut run.colors, &shard.colors) {
                colors[rank] = shard_colors[voxel];
            }
        }
    }
}
