//! Voxel-grid downsampling: one point per occupied voxel, at the centroid of
//! its points. Points are scattered to the crate's shards by voxel (a run of
//! cells each where a box holding most of the points is dense enough to
//! number its cells, hashed voxels elsewhere); each shard sums its voxels in
//! f64 in a small cache-resident table, visiting its points in input order,
//! so every sum is added in input order whatever the thread count.

mod assembly;
mod grid;
mod sums;

use nalgebra::{Point3, Vector3};

use self::assembly::{FinishedShard, assemble};
use self::grid::{DenseCore, Grid, INDEX_BITS, SplitCore};
use self::sums::{CarriedNormal, Member, ShardSums, SumHashed, sum_dense};
use crate::check;
use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::kernel::bounds::bounding_box;
use crate::kernel::parallel;
use crate::kernel::shards::{SHARDS, ShardOf, Shards};
use crate::kernel::simd;

/// How the voxels are spread over the shards.
#[derive(Clone, Copy)]
enum Layout {
    /// By runs of the numbered cells of a box holding most of the points,
    /// by a hash of each voxel outside it.
    Dense(DenseCore),
    /// By a hash of each voxel.
    Hashed(Grid),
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
    /// points a voxel holds. Working memory beyond the cloud is a 20-byte
    /// record of each point (32 bytes with normals), then the voxels' sums.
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
        check::positive("voxel_size", voxel_size)?;
        let positions = self.positions();
        if positions.is_empty() {
            return Ok(self.clone());
        }
        let (grid, last) = grid_of(positions, voxel_size)?;
        if positions.len() > u32::MAX as usize {
            return Err(Error::parameter(
                "point_cloud",
                format!(
                    "has {} points; voxel downsampling takes at most 2^32",
                    positions.len()
                ),
            ));
        }
        let layout = DenseCore::of_cloud(grid, last, positions).map_or(Layout::Hashed(grid), Layout::Dense);
        Ok(assemble(&self.voxels(layout), positions.len()))
    }

    /// Every shard's voxels, finished.
    fn voxels(&self, layout: Layout) -> Vec<FinishedShard> {
        if self.normals().is_some() {
            self.voxels_carrying::<Vector3<f32>>(layout)
        } else {
            self.voxels_carrying::<()>(layout)
        }
    }

    /// Every shard's voxels, finished, their members carrying `N` of their
    /// normals.
    fn voxels_carrying<N: CarriedNormal>(&self, layout: Layout) -> Vec<FinishedShard> {
        let normals = self.normals();
        match layout {
            Layout::Dense(core) => {
                let sum = |members: &Shards<Member<N>>, shard: usize| {
                    if core.is_dense(shard) {
                        sum_dense(members, shard, &core, normals)
                    } else {
                        simd::dispatch(SumHashed {
                            grid: core.grid(),
                            members,
                            shard,
                            normals,
                        })
                    }
                };
                if core.is_whole() {
                    self.sum_shards::<N, _, _>(&core, sum)
                } else {
                    self.sum_shards::<N, _, _>(&SplitCore(core), sum)
                }
            }
            Layout::Hashed(grid) => self.sum_shards::<N, _, _>(&grid, |members, shard| {
                simd::dispatch(SumHashed {
                    grid: &grid,
                    members,
                    shard,
                    normals,
                })
            }),
        }
    }

    /// The points scattered to their shards by `layout`, and each shard's
    /// voxels summed by `sum` and finished, in parallel.
    fn sum_shards<'a, N, S, F>(&'a self, layout: &S, sum: F) -> Vec<FinishedShard>
    where
        N: CarriedNormal,
        S: ShardOf<Item = Point3<f32>>,
        F: Fn(&Shards<Member<N>>, usize) -> ShardSums<'a> + Sync + Send,
    {
        let (normals, colors) = (self.normals(), self.colors());
        let members = Shards::scatter(self.positions(), layout, |index, &position, cell| {
            let color = colors.map_or([0; 3], |colors| colors[index]);
            Member::new(index, position, N::of(normals, index), color, cell)
        });
        parallel::map_parts((0..SHARDS).collect(), |_, shard| {
            sum(&members, shard).finish(colors.is_some())
        })
    }
}

/// The grid of `voxel_size` from the minimum corner of `positions` (not
/// empty), and its highest voxel index along each axis.
///
/// # Errors
/// A non-finite position, or a voxel index along some axis past 2^32.
fn grid_of(positions: &[Point3<f32>], voxel_size: f64) -> Result<(Grid, [u32; 3])> {
    let (origin, corner) = bounding_box(positions)?;
    let grid = Grid::new(origin, voxel_size);
    let last = [0, 1, 2].map(|axis| grid.index(axis, corner[axis]));
    if let Some(axis) = (0..3).find(|&axis| last[axis] >= (1u64 << INDEX_BITS) as f64) {
        return Err(Error::parameter(
            "voxel_size",
            format!(
                "{voxel_size} is too small for the cloud's extent of {} along {}: more than 2^{INDEX_BITS} voxels",
                corner[axis] - origin[axis],
                ["x", "y", "z"][axis]
            ),
        ));
    }
    Ok((grid, last.map(|index| index as u32)))
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;
    use proptest::prelude::*;

    use super::*;

    /// A cloud of `positions` with normals (some voxels' cancelling) and
    /// colours.
    fn attributed(positions: Vec<[f32; 3]>) -> PointCloud {
        let n = positions.len();
        let normals = (0..n)
            .map(|i| Vector3::new(if i % 2 == 0 { 1.0 } else { -1.0 }, 0.0, (i % 3) as f32))
            .collect();
        let colors = (0..n).map(|i| [(i * 37) as u8, (i * 11) as u8, 255]).collect();
        PointCloud::from_parts(
            positions.into_iter().map(Point3::from).collect(),
            Some(normals),
            Some(colors),
        )
        .unwrap()
    }

    /// Both layouts of the same cloud and grid, when the dense one applies.
    fn both_layouts(cloud: &PointCloud, voxel_size: f64) -> Option<[PointCloud; 2]> {
        let (grid, last) = grid_of(cloud.positions(), voxel_size).unwrap();
        let dense = DenseCore::whole(grid, last, u64::MAX)?;
        Some(dense_and_hashed(cloud, grid, dense))
    }

    /// The cloud downsampled with `core` and with every voxel hashed.
    fn dense_and_hashed(cloud: &PointCloud, grid: Grid, core: DenseCore) -> [PointCloud; 2] {
        let len = cloud.len();
        [
            assemble(&cloud.voxels(Layout::Dense(core)), len),
            assemble(&cloud.voxels(Layout::Hashed(grid)), len),
        ]
    }

    /// The bits of every position, normal and colour.
    fn bits(cloud: &PointCloud) -> Vec<u32> {
        let positions = cloud
            .positions()
            .iter()
            .flat_map(|p| p.coords.iter().map(|v| v.to_bits()));
        let normals = cloud
            .normals()
            .unwrap()
            .iter()
            .flat_map(|n| n.iter().map(|v| v.to_bits()));
        let colors = cloud.colors().unwrap().iter().flat_map(|c| c.map(u32::from));
        positions.chain(normals).chain(colors).collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn dense_and_hashed_layouts_give_the_same_bytes(
            positions in prop::collection::vec(prop::array::uniform3(-20.0f32..20.0), 1..400),
            voxel_size in 0.3f64..8.0,
        ) {
            let cloud = attributed(positions);
            let [dense, hashed] = both_layouts(&cloud, voxel_size).expect("at most 134^3 cells");
            prop_assert_eq!(bits(&dense), bits(&hashed));
        }

        #[test]
        fn any_core_box_gives_the_bytes_of_hashing_every_voxel(
            positions in prop::collection::vec(prop::array::uniform3(-20.0f32..20.0), 1..400),
            voxel_size in 0.3f64..8.0,
            corners in prop::array::uniform3((0.0f64..1.0, 0.0f64..1.0)),
        ) {
            let cloud = attributed(positions);
            let (grid, last) = grid_of(cloud.positions(), voxel_size).unwrap();
            let ends = |axis: usize| {
                let (a, b) = corners[axis];
                let [a, b] = [a, b].map(|t| (t * f64::from(last[axis])).round() as u32);
                (a.min(b), a.max(b))
            };
            let [x, y, z] = [0, 1, 2].map(ends);
            let core = DenseCore::split(grid, [x.0, y.0, z.0], [x.1, y.1, z.1], u64::MAX)
                .expect("at most 134^3 cells");
            let [dense, hashed] = dense_and_hashed(&cloud, grid, core);
            prop_assert_eq!(bits(&dense), bits(&hashed));
        }
    }

    #[test]
    fn the_layouts_agree_across_work_units_and_shards() {
        let scene = crate::synthetic::tabletop_cans(3 * parallel::CHUNK_LEN + 99, 4);
        for voxel_size in [4.0, 25.0] {
            let [dense, hashed] = both_layouts(&scene, voxel_size).unwrap();
            assert_eq!(dense.positions(), hashed.positions());
            assert_eq!(dense.colors(), hashed.colors());
        }
    }

    #[test]
    fn a_dense_shard_with_as_many_voxels_as_a_u16_counts_keeps_them_apart() {
        // A grid of 64 x 256 x 256 unit cells: 2^22 cells in 64 shards of
        // 2^16, the first of them the slab x = 0, every cell of it holding
        // two points, so that the voxel in the shard's last slot is found
        // again.
        let slab = (0..2 << 16).map(|i| {
            let cell = i % (1 << 16);
            [
                0.25 + (i >> 16) as f32 * 0.5,
                (cell >> 8) as f32 + 0.5,
                (cell & 255) as f32 + 0.5,
            ]
        });
        let rest = (0..200_000).map(|i| {
            [
                (1 + i % 63) as f32 + 0.5,
                (i / 63 % 256) as f32 + 0.5,
                (i * 7 % 256) as f32 + 0.5,
            ]
        });
        let corner = std::iter::once([63.5, 255.5, 255.5]);
        let cloud = attributed(slab.chain(rest).chain(corner).collect());
        let [dense, hashed] = both_layouts(&cloud, 1.0).unwrap();
        assert!(dense.len() > 1 << 16);
        assert_eq!(bits(&dense), bits(&hashed));
    }

    #[test]
    fn colour_sums_do_not_overflow_in_a_voxel_of_billions_of_points() {
        let count = u32::MAX;
        let sums = sums::ShardSums {
            voxels: vec![sums::Voxel {
                first: 0,
                count,
                position: Vector3::from_element(f64::from(count)),
                color: [255 * u64::from(count), 0, 128 * u64::from(count)],
            }],
            normal_sums: Vec::new(),
            normals: None,
        };
        let finished = assemble(&[sums.finish(true)], 1);
        assert_eq!(finished.colors().unwrap(), &[[255, 0, 128]]);
        assert_eq!(finished.positions(), &[Point3::new(1.0, 1.0, 1.0)]);
    }
}
