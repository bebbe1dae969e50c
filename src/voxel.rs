//! Voxel-grid downsampling: one point per occupied voxel, at the centroid of
//! its points. Points are scattered to the crate's hash shards by voxel;
//! each shard sums its voxels in f64 in a small cache-resident table,
//! visiting its points in input order, so every sum is added in input order
//! whatever the thread count.

use hashbrown::HashTable;
use nalgebra::{Point3, Vector3};

use crate::bounds::bounding_box;
use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::parallel;
use crate::shards::{self, SHARDS, ShardOf, Shards, shard_of_words};
use crate::simd::{self, Kernel};

/// Bits of a voxel index per axis: a voxel is three `u32` indices, so a grid
/// may span 2^32 (about 4.3e9) voxels along each axis, 2^96 in all (PCL's
/// 32-bit grid holds 2^31 in all).
const INDEX_BITS: u32 = 32;

/// Members whose voxels a shard works out together: a fixed trip count the
/// compiler unrolls and vectorises.
const BLOCK_LEN: usize = 16;

/// A point as its shard sees it (20 bytes): what the shard needs to sum, so
/// that it gathers nothing back from the cloud but normals.
#[derive(Clone, Copy)]
struct Member {
    position: Point3<f32>,
    index: u32,
    color: [u8; 3],
}

/// One occupied voxel's running sums.
#[derive(Clone, Copy)]
struct Voxel {
    first: u32,
    count: u32,
    position: Vector3<f64>,
    normal: Vector3<f64>,
    color: [u32; 3],
}

impl Voxel {
    /// No points yet; the first will be the one at `first`.
    fn starting_at(first: u32) -> Self {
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
    /// points a voxel holds. Working memory peaks at about 30 bytes a point
    /// beyond the cloud (a 20-byte record of each point, then the voxels'
    /// sums; measured 30.7 at 1M points and 25.8 at 4M on the tabletop scene).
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
        let colors = self.colors();
        let shards = Shards::scatter(positions, &grid, |index, &position| Member {
            position,
            index: index as u32,
            color: colors.map_or([0; 3], |colors| colors[index]),
        });
        let per_shard = parallel::map_parts((0..SHARDS).collect(), |_, shard| {
            simd::dispatch(SumShard {
                grid: &grid,
                members: &shards,
                shard,
                normals: self.normals(),
            })
        });
        let order = first_point_order(&per_shard, positions.len());
        Ok(self.voxel_centroids(&per_shard, &order))
    }

    /// The cloud of voxel centroids, with the attributes this cloud has, in
    /// `order` (shard, place in shard).
    fn voxel_centroids(&self, per_shard: &[Vec<Voxel>], order: &[(u32, u32)]) -> PointCloud {
        let voxel = |&(shard, slot): &(u32, u32)| &per_shard[shard as usize][slot as usize];
        let positions = parallel::map_collect(order, |place| {
            let v = voxel(place);
            Point3::from(v.position / f64::from(v.count)).cast::<f32>()
        });
        let normals = self.normals().map(|normals| {
            parallel::map_collect(order, |place| {
                let v = voxel(place);
                match v.normal.try_normalize(0.0) {
                    Some(unit) if unit.iter().all(|c| c.is_finite()) => unit.cast::<f32>(),
                    _ => normals[v.first as usize],
                }
            })
        });
        let colors = self.colors().map(|_| {
            parallel::map_collect(order, |place| {
                let v = voxel(place);
                v.color.map(|sum| ((sum + v.count / 2) / v.count) as u8)
            })
        });
        PointCloud::from_parts(positions, normals, colors).expect("one attribute per voxel")
    }
}

/// Each voxel's place in the output, `(shard, place in shard)` in the order
/// of the voxels' first points: a voxel's rank among the first points, read
/// off a bitmap of them.
fn first_point_order(per_shard: &[Vec<Voxel>], len: usize) -> Vec<(u32, u32)> {
    let mut firsts = vec![0u64; len.div_ceil(64)];
    for voxel in per_shard.iter().flatten() {
        firsts[voxel.first as usize / 64] |= 1 << (voxel.first % 64);
    }
    let mut before = Vec::with_capacity(firsts.len());
    let mut total = 0u32;
    for word in &firsts {
        before.push(total);
        total += word.count_ones();
    }
    let mut order = vec![(0, 0); total as usize];
    for (shard, voxels) in per_shard.iter().enumerate() {
        for (slot, voxel) in voxels.iter().enumerate() {
            let (word, bit) = (voxel.first as usize / 64, voxel.first % 64);
            let rank = before[word] + (firsts[word] & ((1 << bit) - 1)).count_ones();
            order[rank as usize] = (shard as u32, slot as u32);
        }
    }
    order
}

/// The voxels of one shard, summed over its members in input order.
struct SumShard<'a> {
    grid: &'a Grid,
    members: &'a Shards<Member>,
    shard: usize,
    normals: Option<&'a [Vector3<f32>]>,
}

impl Kernel for SumShard<'_> {
    type Output = Vec<Voxel>;

    #[inline(always)]
    fn run(self) -> Vec<Voxel> {
        let mut sums = VoxelSums {
            slots: HashTable::with_capacity(self.members.len(self.shard) / 4),
            voxels: Vec::new(),
            normals: self.normals,
        };
        for list in self.members.lists(self.shard) {
            let (blocks, tail) = list.as_chunks::<BLOCK_LEN>();
            for block in blocks {
                let mut cells = [[0; 3]; BLOCK_LEN];
                let mut hashes = [0; BLOCK_LEN];
                for ((cell, hash), member) in cells.iter_mut().zip(&mut hashes).zip(block) {
                    *cell = self.grid.cell(&member.position);
                    *hash = table_hash(*cell);
                }
                for ((member, &cell), &hash) in block.iter().zip(&cells).zip(&hashes) {
                    sums.add(member, cell, hash);
                }
            }
            for member in tail {
                let cell = self.grid.cell(&member.position);
                sums.add(member, cell, table_hash(cell));
            }
        }
        sums.voxels
    }
}

/// The voxels of a shard so far, and where each one's cell finds it.
struct VoxelSums<'a> {
    slots: HashTable<([u32; 3], u32)>,
    voxels: Vec<Voxel>,
    normals: Option<&'a [Vector3<f32>]>,
}

impl VoxelSums<'_> {
    /// Adds `member`, of voxel `cell` whose [`table_hash`] is `hash`.
    #[inline(always)]
    fn add(&mut self, member: &Member, cell: [u32; 3], hash: u64) {
        let slot = match self.slots.find(hash, |&(known, _)| known == cell) {
            Some(&(_, slot)) => slot,
            None => {
                let slot = self.voxels.len() as u32;
                self.voxels.push(Voxel::starting_at(member.index));
                self.slots
                    .insert_unique(hash, (cell, slot), |&(known, _)| table_hash(known));
                slot
            }
        };
        let voxel = &mut self.voxels[slot as usize];
        voxel.count += 1;
        voxel.position += member.position.coords.cast::<f64>();
        if let Some(normals) = self.normals {
            voxel.normal += normals[member.index as usize].cast::<f64>();
        }
        for (sum, channel) in voxel.color.iter_mut().zip(member.color) {
            *sum += u32::from(channel);
        }
    }
}

/// The hash of a voxel in its shard's table: [`shard_of_words`]'s mix
/// folded and multiplied again, so that its top bits (the table's tags) and
/// low bits (its buckets) vary within a shard. Plain integer arithmetic, so
/// a block of them vectorises.
#[inline(always)]
fn table_hash(cell: [u32; 3]) -> u64 {
    let mixed = shards::mix_words(cell);
    (mixed ^ mixed >> 29).wrapping_mul(0xbf58_476d_1ce4_e5b9)
}

/// The voxel grid: cubes of edge `voxel_size` from the `origin` corner.
struct Grid {
    origin: [f64; 3],
    voxel_size: f64,
}

impl Grid {
    /// The voxel of a point at or beyond `origin` whose voxel index fits a
    /// `u32` (both checked by the caller).
    #[inline(always)]
    fn cell(&self, point: &Point3<f32>) -> [u32; 3] {
        [0, 1, 2]
            .map(|axis| simd::floor_to_u32((f64::from(point[axis]) - self.origin[axis]) / self.voxel_size))
    }
}

impl ShardOf for Grid {
    type Item = Point3<f32>;

    #[inline(always)]
    fn shard(&self, point: &Point3<f32>) -> u16 {
        shard_of_words(self.cell(point))
    }
}
