//! Voxel-grid downsampling: one point per occupied voxel, at the centroid of
//! its points. Points are scattered to the crate's hash shards by voxel;
//! each shard sums its voxels in f64 in a small cache-resident table,
//! visiting its points in input order, so every sum is added in input order
//! whatever the thread count.

use std::collections::HashMap;

use nalgebra::{Point3, Vector3};

use crate::cloud::{PointCloud, bounding_box};
use crate::error::{Error, Result};
use crate::fill::{self, ElementMap};
use crate::parallel;
use crate::shards::{SHARDS, Shards, table_hasher};

/// Bits of a voxel index per axis: a voxel key packs three, so a grid may
/// span 2^32 (about 4.3e9) voxels along each axis, 2^96 in all (PCL's
/// 32-bit grid holds 2^31 in all).
const INDEX_BITS: u32 = 32;

/// One occupied voxel's running sums.
#[derive(Clone, Copy)]
struct Voxel {
    first: usize,
    count: u32,
    position: Vector3<f64>,
    normal: Vector3<f64>,
    color: [u32; 3],
}

impl Voxel {
    /// No points yet; the first will be the one at `first`.
    fn starting_at(first: usize) -> Self {
        Voxel {
            first,
            count: 0,
            position: Vector3::zeros(),
            normal: Vector3::zeros(),
            color: [0; 3],
        }
    }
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
    /// points a voxel holds. Working memory is about 32 bytes a point besides
    /// the result.
    ///
    /// # Errors
    /// `voxel_size` not finite or `<= 0`, or so small that a voxel index
    /// along some axis exceeds 2^32; more than 2^32 points; a non-finite position.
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
        if positions.len() > u32::MAX as usize {
            return Err(Error::parameter(
                "point_cloud",
                format!(
                    "has {} points; voxel downsampling takes at most 2^32",
                    positions.len()
                ),
            ));
        }
        let grid = Grid { origin, voxel_size };
        // Cells in a pass of their own, where the divisions vectorise: 10%
        // faster overall than computing each one inside the scatter.
        let cells = fill::map_into_fresh(positions, &grid).expect("every position is finite");
        let colors = self.colors();
        let shards = Shards::scatter(&cells, |index, &cell| {
            let color = colors.map_or([0; 3], |colors| colors[index]);
            Some((cell_key(cell), (index as u32, cell, positions[index], color)))
        });
        // The records hold everything the shards need (32 bytes a point).
        drop(cells);
        let per_shard = parallel::map_parts((0..SHARDS).collect(), |_, shard| {
            let mut slots = HashMap::with_capacity_and_hasher(shards.len(shard) / 4, table_hasher());
            let mut voxels: Vec<Voxel> = Vec::new();
            for &(index, cell, position, color) in shards.records(shard) {
                let index = index as usize;
                let slot = *slots.entry(cell_key(cell)).or_insert_with(|| {
                    voxels.push(Voxel::starting_at(index));
                    voxels.len() - 1
                });
                let voxel = &mut voxels[slot];
                voxel.count += 1;
                voxel.position += position.coords.cast::<f64>();
                if let Some(normals) = self.normals() {
                    voxel.normal += normals[index].cast::<f64>();
                }
                for (sum, channel) in voxel.color.iter_mut().zip(color) {
                    *sum += u32::from(channel);
                }
            }
            voxels
        });
        let mut voxels: Vec<Voxel> = per_shard.into_iter().flatten().collect();
        parallel::sort_unstable_by_key(&mut voxels, |voxel| voxel.first);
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

/// The voxel grid: cubes of edge `voxel_size` from the `origin` corner.
struct Grid {
    origin: [f64; 3],
    voxel_size: f64,
}

impl ElementMap for Grid {
    type In = Point3<f32>;
    type Out = [u32; 3];

    /// The voxel of a point at or beyond `origin` whose voxel index fits a
    /// `u32` (both checked by the caller), so truncation is the floor.
    #[inline(always)]
    fn map(&self, point: &Point3<f32>) -> [u32; 3] {
        [0, 1, 2].map(|axis| ((f64::from(point[axis]) - self.origin[axis]) / self.voxel_size) as u32)
    }

    #[inline(always)]
    fn is_valid(&self, _point: &Point3<f32>) -> bool {
        true
    }
}

/// A voxel's three indices as one hash key.
#[inline]
fn cell_key([x, y, z]: [u32; 3]) -> u128 {
    u128::from(x) << 64 | u128::from(y) << 32 | u128::from(z)
}
