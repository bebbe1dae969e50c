//! Voxel-grid downsampling: one point per occupied voxel, at the centroid of
//! its points, accumulated in f64 per hash shard.

use std::collections::HashMap;

use nalgebra::{Point3, Vector3};

use crate::cloud::{PointCloud, first_non_finite, is_finite};
use crate::error::{Error, Result};
use crate::parallel;
use crate::shards::{SHARDS, Shards, table_hasher};

/// Bits of a voxel index per axis: a key packs three into 126 bits, so a
/// grid may span 2^42 (about 4.4e12) voxels along each axis.
const INDEX_BITS: u32 = 42;

/// One occupied voxel's running sums.
#[derive(Clone, Copy)]
struct Voxel {
    first: usize,
    count: u32,
    position: Vector3<f64>,
    normal: Vector3<f64>,
    color: [u32; 3],
}

impl PointCloud {
    /// One point per occupied cubic voxel of edge `voxel_size`, at the
    /// centroid of the voxel's points; colours averaged (rounded to the
    /// nearest integer), normals averaged and re-normalised (a voxel whose
    /// normals cancel keeps its first point's normal).
    ///
    /// The grid starts at the cloud's minimum corner. Output order is
    /// deterministic: voxels in the order of their first point in the input.
    /// Sums are in f64, so centroids are exact to f32 rounding however many
    /// points a voxel holds.
    ///
    /// # Errors
    /// `voxel_size` not finite or `<= 0`, or so small that a voxel index
    /// along some axis exceeds 2^42; a non-finite position.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use vitreous::PointCloud;
    ///
    /// let cloud = PointCloud::new(vec![
    ///     Point3::new(0.1, 0.1, 0.1), Point3::new(5.0, 5.0, 5.0), Point3::new(0.3, 0.1, 0.1),
    /// ]);
    /// let down = cloud.voxel_downsample(1.0)?;
    /// assert_eq!(down.len(), 2);
    /// assert!((down.positions()[0].x - 0.2).abs() < 1e-6);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn voxel_downsample(&self, voxel_size: f64) -> Result<PointCloud> {
        if !(voxel_size.is_finite() && voxel_size > 0.0) {
            return Err(Error::parameter(
                "voxel_size",
                format!("must be finite and > 0, got {voxel_size}"),
            ));
        }
        let positions = self.positions();
        if positions.is_empty() {
            return Ok(self.clone());
        }
        let (origin, corner) = bounding_box(positions)?;
        let index_of = |v: f32, axis: usize| ((f64::from(v) - origin[axis]) / voxel_size).floor();
        if let Some(axis) =
            (0..3).find(|&axis| (corner[axis] - origin[axis]) / voxel_size >= (1u64 << INDEX_BITS) as f64)
        {
            return Err(Error::parameter(
                "voxel_size",
                format!(
                    "{voxel_size} is too small for the cloud's extent of {} along {}: more than 2^{INDEX_BITS} voxels",
                    corner[axis] - origin[axis],
                    ["x", "y", "z"][axis]
                ),
            ));
        }
        let key = |p: &Point3<f32>| {
            let [x, y, z] = [0, 1, 2].map(|axis| index_of(p[axis], axis) as u128);
            x | y << INDEX_BITS | z << (2 * INDEX_BITS)
        };
        let shards = Shards::scatter(positions, |p| Some(key(p)));
        let per_shard = parallel::map_parts((0..SHARDS).collect(), |_, shard| {
            let mut slots: HashMap<u128, usize, _> = HashMap::with_hasher(table_hasher());
            let mut voxels: Vec<Voxel> = Vec::new();
            for index in shards.indices(shard) {
                let slot = *slots.entry(key(&positions[index])).or_insert_with(|| {
                    voxels.push(Voxel {
                        first: index,
                        count: 0,
                        position: Vector3::zeros(),
                        normal: Vector3::zeros(),
                        color: [0; 3],
                    });
                    voxels.len() - 1
                });
                let voxel = &mut voxels[slot];
                voxel.count += 1;
                voxel.position += positions[index].coords.cast::<f64>();
                if let Some(normals) = self.normals() {
                    voxel.normal += normals[index].cast::<f64>();
                }
                if let Some(colors) = self.colors() {
                    for (sum, channel) in voxel.color.iter_mut().zip(colors[index]) {
                        *sum += u32::from(channel);
                    }
                }
            }
            voxels
        });
        let mut voxels: Vec<Voxel> = per_shard.into_iter().flatten().collect();
        voxels.sort_unstable_by_key(|voxel| voxel.first);
        Ok(self.voxel_centroids(&voxels))
    }

    /// The cloud of voxel centroids, with the attributes this cloud has.
    fn voxel_centroids(&self, voxels: &[Voxel]) -> PointCloud {
        let positions = parallel::map_collect(voxels, |v| {
            Point3::from(v.position / f64::from(v.count)).cast::<f32>()
        });
        let normals = self.normals().map(|normals| {
            parallel::map_collect(voxels, |v| match v.normal.try_normalize(0.0) {
                Some(unit) if unit.iter().all(|c| c.is_finite()) => unit.cast::<f32>(),
                _ => normals[v.first],
            })
        });
        let colors = self.colors().map(|_| {
            parallel::map_collect(voxels, |v| {
                v.color.map(|sum| ((sum + v.count / 2) / v.count) as u8)
            })
        });
        PointCloud::from_parts(positions, normals, colors).expect("one attribute per voxel")
    }
}

/// The per-axis minimum and maximum of the positions, in f64.
///
/// # Errors
/// [`Error::NonFinitePoint`] for the first non-finite position.
fn bounding_box(positions: &[Point3<f32>]) -> Result<([f64; 3], [f64; 3])> {
    let boxes = parallel::map_chunks(positions, |chunk_index, chunk| {
        let mut low = [f32::INFINITY; 3];
        let mut high = [f32::NEG_INFINITY; 3];
        for (offset, point) in chunk.iter().enumerate() {
            if !is_finite(point) {
                return Err(chunk_index * parallel::CHUNK_LEN + offset);
            }
            for axis in 0..3 {
                low[axis] = low[axis].min(point[axis]);
                high[axis] = high[axis].max(point[axis]);
            }
        }
        Ok((low, high))
    });
    let boxes = first_non_finite(positions, boxes)?;
    let low = [0, 1, 2].map(|axis| f64::from(boxes.iter().map(|b| b.0[axis]).fold(f32::INFINITY, f32::min)));
    let high =
        [0, 1, 2].map(|axis| f64::from(boxes.iter().map(|b| b.1[axis]).fold(f32::NEG_INFINITY, f32::max)));
    Ok((low, high))
}
