//! Voxel-grid downsampling: one point per occupied voxel, at the centroid of
//! its points: (voxel, point) keys sorted in parallel, each voxel's run of
//! points summed in f64.

use nalgebra::{Point3, Vector3};

use crate::cloud::{PointCloud, first_non_finite, is_finite};
use crate::error::{Error, Result};
use crate::parallel;

/// Bits of a voxel index per axis: a sort key packs three above a 32-bit
/// point index, so a grid may span 2^32 (about 4.3e9) voxels along each
/// axis, 2^96 in all (PCL's 32-bit grid holds 2^31 in all).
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
        // Non-negative, so truncation is the floor.
        let cell =
            |p: &Point3<f32>| [0, 1, 2].map(|axis| ((f64::from(p[axis]) - origin[axis]) / voxel_size) as u64);
        let dims = [0, 1, 2].map(|axis| ((corner[axis] - origin[axis]) / voxel_size) as u64 + 1);
        let mut voxels = match dims[0]
            .checked_mul(dims[1])
            .and_then(|xy| xy.checked_mul(dims[2]))
        {
            // The common case: the voxel's linear index and the point index share a u64.
            Some(cells) if cells <= u64::from(u32::MAX) => {
                let keys = parallel::map_collect_enumerated(positions, |index, p| {
                    let [x, y, z] = cell(p);
                    (x + dims[0] * (y + dims[1] * z)) << 32 | index as u64
                });
                self.sum_voxels(keys, |key| key >> 32, |key| key as u32 as usize)
            }
            _ => {
                let keys = parallel::map_collect_enumerated(positions, |index, p| {
                    let [x, y, z] = cell(p).map(u128::from);
                    x << 96 | y << 64 | z << 32 | index as u128
                });
                self.sum_voxels(keys, |key| key >> 32, |key| key as u32 as usize)
            }
        };
        voxels.sort_unstable_by_key(|voxel| voxel.first);
        Ok(self.voxel_centroids(&voxels))
    }

    /// Sorts `keys` (voxel above point index) and sums each voxel's run, in
    /// parallel pieces that end where a voxel ends.
    fn sum_voxels<K, V, I>(&self, mut keys: Vec<K>, voxel_of: V, index_of: I) -> Vec<Voxel>
    where
        K: Ord + Copy + Send + Sync,
        V: Fn(K) -> K + Sync + Send,
        I: Fn(K) -> usize + Sync + Send,
    {
        parallel::sort_unstable(&mut keys);
        let mut pieces = Vec::new();
        let mut start = 0;
        while start < keys.len() {
            let mut end = (start + parallel::CHUNK_LEN).min(keys.len());
            let voxel = voxel_of(keys[end - 1]);
            end += keys[end..].partition_point(|&k| voxel_of(k) == voxel);
            pieces.push((start, end));
            start = end;
        }
        parallel::map_parts(pieces, |_, (start, end)| {
            let mut voxels = Vec::new();
            let mut run_start = start;
            while run_start < end {
                let voxel = voxel_of(keys[run_start]);
                let run_end = run_start + keys[run_start..end].partition_point(|&k| voxel_of(k) == voxel);
                voxels.push(self.accumulate(keys[run_start..run_end].iter().map(|&k| index_of(k))));
                run_start = run_end;
            }
            voxels
        })
        .into_iter()
        .flatten()
        .collect()
    }

    /// The sums of one voxel's points (`indices`, ascending).
    fn accumulate(&self, indices: impl Iterator<Item = usize>) -> Voxel {
        let mut voxel = Voxel {
            first: usize::MAX,
            count: 0,
            position: Vector3::zeros(),
            normal: Vector3::zeros(),
            color: [0; 3],
        };
        for index in indices {
            voxel.first = voxel.first.min(index);
            voxel.count += 1;
            voxel.position += self.positions()[index].coords.cast::<f64>();
            if let Some(normals) = self.normals() {
                voxel.normal += normals[index].cast::<f64>();
            }
            if let Some(colors) = self.colors() {
                for (sum, channel) in voxel.color.iter_mut().zip(colors[index]) {
                    *sum += u32::from(channel);
                }
            }
        }
        voxel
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
