//! One shard's voxels summed in f64 over its members, visited in input
//! order: found by number in a small table when the grid is dense, by a hash
//! table otherwise.

use bytemuck::Zeroable;
use hashbrown::HashTable;
use nalgebra::{Point3, Vector3};

use super::grid::{DenseGrid, Grid};
use crate::kernel::shards::{self, Shards};
use crate::kernel::simd::Kernel;

/// Members whose voxels a shard works out together: a fixed trip count the
/// compiler unrolls and vectorises.
const BLOCK_LEN: usize = 16;

/// A member's index is its offset within its work unit.
const _: () = assert!(shards::UNIT_LEN <= 1 << 16);

/// A point as its shard sees it (20 bytes): what the shard needs to sum, so
/// that it gathers nothing back from the cloud but normals.
#[derive(Clone, Copy, Zeroable)]
pub(super) struct Member {
    position: Point3<f32>,
    color: [u8; 3],
    /// The point's index less that of its work unit's first point.
    offset: u16,
    /// The point's cell in its shard's run of a [`DenseGrid`].
    cell: u16,
}

impl Member {
    /// The point at `index`, in cell `cell` of its shard's run if the grid is
    /// dense.
    #[inline(always)]
    pub(super) fn new(index: usize, position: Point3<f32>, color: [u8; 3], cell: u16) -> Self {
        Member {
            position,
            color,
            offset: (index % shards::UNIT_LEN) as u16,
            cell,
        }
    }
}

/// One occupied voxel's running sums (the normals' apart, for the clouds
/// that have them).
#[derive(Clone, Copy)]
pub(super) struct Voxel {
    pub(super) first: u32,
    pub(super) count: u32,
    pub(super) position: Vector3<f64>,
    pub(super) color: [u64; 3],
}

/// A shard's voxels, in the order of their first points.
pub(super) struct ShardSums<'a> {
    pub(super) voxels: Vec<Voxel>,
    /// The sums of each voxel's normals, if the cloud has normals.
    pub(super) normal_sums: Vec<Vector3<f64>>,
    pub(super) normals: Option<&'a [Vector3<f32>]>,
}

impl<'a> ShardSums<'a> {
    fn new(normals: Option<&'a [Vector3<f32>]>) -> Self {
        ShardSums {
            voxels: Vec::new(),
            normal_sums: Vec::new(),
            normals,
        }
    }

    /// A new voxel whose first point is at `first`; its slot.
    fn open(&mut self, first: usize) -> usize {
        self.voxels.push(Voxel {
            first: first as u32,
            count: 0,
            position: Vector3::zeros(),
            color: [0; 3],
        });
        if self.normals.is_some() {
            self.normal_sums.push(Vector3::zeros());
        }
        self.voxels.len() - 1
    }

    /// Adds `member`, the point at `index`, to the voxel in `slot`.
    #[inline(always)]
    fn add(&mut self, slot: usize, member: &Member, index: usize) {
        let voxel = &mut self.voxels[slot];
        voxel.count += 1;
        voxel.position += member.position.coords.cast::<f64>();
        for (sum, channel) in voxel.color.iter_mut().zip(member.color) {
            *sum += u64::from(channel);
        }
        if let Some(normals) = self.normals {
            self.normal_sums[slot] += normals[index].cast::<f64>();
        }
    }
}

/// The voxels of shard `shard` of a [`DenseGrid`]: each member's cell number
/// looks its voxel up in a table of the shard's run of cells.
pub(super) fn sum_dense<'a>(
    members: &Shards<Member>,
    shard: usize,
    grid: &DenseGrid,
    normals: Option<&'a [Vector3<f32>]>,
) -> ShardSums<'a> {
    let mut sums = ShardSums::new(normals);
    if members.len(shard) == 0 {
        return sums;
    }
    let mut slots = vec![u16::MAX; grid.cells_per_shard()];
    for (first, run) in members.runs(shard) {
        for member in run {
            let index = first + usize::from(member.offset);
            let slot = &mut slots[usize::from(member.cell)];
            if *slot == u16::MAX {
                *slot = sums.open(index) as u16;
            }
            sums.add(usize::from(*slot), member, index);
        }
    }
    sums
}

/// The voxels of one shard of hashed voxels, found in a hash table by their
/// cells, worked out again a block of members at a time.
pub(super) struct SumHashed<'a, 'b> {
    pub(super) grid: &'b Grid,
    pub(super) members: &'b Shards<Member>,
    pub(super) shard: usize,
    /// The cloud's normals, which the sums keep.
    pub(super) normals: Option<&'a [Vector3<f32>]>,
}

impl<'a> Kernel for SumHashed<'a, '_> {
    type Output = ShardSums<'a>;

    #[inline(always)]
    fn run(self) -> ShardSums<'a> {
        let mut sums = ShardSums::new(self.normals);
        let mut slots = HashTable::with_capacity(self.members.len(self.shard) / 4);
        for (first, run) in self.members.runs(self.shard) {
            let (blocks, tail) = run.as_chunks::<BLOCK_LEN>();
            for block in blocks {
                let mut cells = [[0; 3]; BLOCK_LEN];
                let mut hashes = [0; BLOCK_LEN];
                for ((cell, hash), member) in cells.iter_mut().zip(&mut hashes).zip(block) {
                    *cell = self.grid.cell(&member.position);
                    *hash = table_hash(*cell);
                }
                for ((member, &cell), &hash) in block.iter().zip(&cells).zip(&hashes) {
                    add_hashed(&mut sums, &mut slots, member, first, cell, hash);
                }
            }
            for member in tail {
                let cell = self.grid.cell(&member.position);
                add_hashed(&mut sums, &mut slots, member, first, cell, table_hash(cell));
            }
        }
        sums
    }
}

/// Adds `member` of the unit starting at `first` to the voxel of `cell`
/// (whose [`table_hash`] is `hash`), which `slots` finds.
#[inline(always)]
fn add_hashed(
    sums: &mut ShardSums,
    slots: &mut HashTable<([u32; 3], u32)>,
    member: &Member,
    first: usize,
    cell: [u32; 3],
    hash: u64,
) {
    let index = first + usize::from(member.offset);
    let slot = match slots.find(hash, |&(known, _)| known == cell) {
        Some(&(_, slot)) => slot as usize,
        None => {
            let slot = sums.open(index);
            slots.insert_unique(hash, (cell, slot as u32), |&(known, _)| table_hash(known));
            slot
        }
    };
    sums.add(slot, member, index);
}

/// The hash of a voxel in its shard's table: [`shards::shard_of_words`]'s
/// mix folded and multiplied again, so that its top bits (the table's tags)
/// and low bits (its buckets) vary within a shard. Plain integer arithmetic,
/// so a block of them vectorises.
#[inline(always)]
fn table_hash(cell: [u32; 3]) -> u64 {
    let mixed = shards::mix_words(cell);
    (mixed ^ mixed >> 29).wrapping_mul(0xbf58_476d_1ce4_e5b9)
}
