//! The voxels' centroids, mean colours and normals, put in the order of
//! their first points.

use nalgebra::{Point3, Vector3};

use super::sums::ShardSums;
use crate::cloud::PointCloud;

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
                        let count = u64::from(voxel.count);
                        voxel.color.map(|sum| ((sum + count / 2) / count) as u8)
                    })
                    .collect()
            }),
        }
    }
}

/// The cloud of every shard's voxels, each at its rank among all the
/// voxels' first points (of a cloud of `len` points), read off a bitmap of
/// them.
pub(super) fn assemble(shards: &[FinishedShard], len: usize) -> PointCloud {
    let mut firsts = vec![0u64; len.div_ceil(64)];
    for &first in shards.iter().flat_map(|shard| &shard.firsts) {
        firsts[first as usize / 64] |= 1 << (first % 64);
    }
    let mut before = Vec::with_capacity(firsts.len());
    let mut total = 0;
    for word in &firsts {
        before.push(total);
        total += word.count_ones() as usize;
    }
    let has_normals = shards.iter().any(|shard| shard.normals.is_some());
    let has_colors = shards.iter().any(|shard| shard.colors.is_some());
    let mut positions = vec![Point3::origin(); total];
    let mut normals = vec![Vector3::zeros(); if has_normals { total } else { 0 }];
    let mut colors = vec![[0; 3]; if has_colors { total } else { 0 }];
    for shard in shards {
        for (voxel, &first) in shard.firsts.iter().enumerate() {
            let (word, bit) = (first as usize / 64, first % 64);
            let rank = before[word] + (firsts[word] & ((1 << bit) - 1)).count_ones() as usize;
            positions[rank] = shard.positions[voxel];
            if let Some(shard_normals) = &shard.normals {
                normals[rank] = shard_normals[voxel];
            }
            if let Some(shard_colors) = &shard.colors {
                colors[rank] = shard_colors[voxel];
            }
        }
    }
    PointCloud::from_parts(
        positions,
        has_normals.then_some(normals),
        has_colors.then_some(colors),
    )
    .expect("one attribute per voxel")
}
