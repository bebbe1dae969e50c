//! One shard's voxels summed in f64 over its members, visited in input
//! order: found by number in a small table when the grid is dense, by a hash
//! table otherwise.

use bytemuck::Zeroable;
use hashbrown::HashTable;
use nalgebra::{Point3, Vector3};

use super::grid::{DenseCore, Grid};
use crate::kernel::shards::{self, Shards};
use crate::kernel::simd::Kernel;

/// Members whose voxels a shard works out together: a fixed trip count the
/// compiler unrolls and vectorises.
const BLOCK_LEN: usize = 16;

/// A member's index is its offset within its work unit.
const _: () = assert!(shards::UNIT_LEN <= 1 << 16);

/// A point as its shard sees it (20 bytes, 32 with a normal): what the
/// shard needs to sum, so that it gathers nothing back from the cloud.
#[derive(Clone, Copy, Zeroable)]
pub(super) struct Member<N> {
    position: Point3<f32>,
    normal: N,
    color: [u8; 3],
    /// The point's index less that of its work unit's first point.
    offset: u16,
    /// The point's cell in its shard's run of a [`DenseCore`].
    cell: u16,
}

impl<N: CarriedNormal> Member<N> {
    /// The point at `index`, in cell `cell` of its shard's run if the grid is
    /// dense.
    #[inline(always)]
    pub(super) fn new(index: usize, position: Point3<f32>, normal: N, color: [u8; 3], cell: u16) -> Self {
        Member {
            position,
            normal,
            color,
            offset: (index % shards::UNIT_LEN) as u16,
            cell,
        }
    }
}

/// What a [`Member`] carries of its point's normal: nothing for a cloud
/// without normals, the normal itself otherwise. A shard reads its members
/// in order; gathering each normal back from the cloud instead missed the
/// cache on nearly every point.
pub(super) trait CarriedNormal: Copy + Zeroable + Send + Sync {
    /// The normal of the point at `index` of a cloud with `normals` (those
    /// of a cloud that has them, for [`Vector3`]).
    fn of(normals: Option<&[Vector3<f32>]>, index: usize) -> Self;

    /// Adds the normal to `sums[slot]`.
    fn add_to(self, sums: &mut [Vector3<f64>], slot: usize);
}

impl CarriedNormal for () {
    #[inline(always)]
    fn of(_: Option<&[Vector3<f32>]>, _: usize) {}

    #[inline(always)]
    fn add_to(self, _: &mut [Vector3<f64>], _: usize) {}
}

impl CarriedNormal for Vector3<f32> {
    #[inline(always)]
    fn of(normals: Option<&[Vector3<f32>]>, index: usize) -> Self {
        normals.map_or_else(Vector3::zeros, |normals| normals[index])
    }

    #[inline(always)]
    fn add_to(self, sums: &mut [Vector3<f64>], slot: usize) {
        sums[slot] += self.cast::<f64>();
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

    /// Adds `member` to the voxel in `slot`.
    #[inline(always)]
    fn add<N: CarriedNormal>(&mut self, slot: usize, member: &Member<N>) {
        let voxel = &mut self.voxels[slot];
        voxel.count += 1;
        voxel.position += member.position.coords.cast::<f64>();
        for (sum, channel) in voxel.color.iter_mut().zip(member.color) {
            *sum += u64::from(channel);
        }
        member.normal.add_to(&mut self.normal_sums, slot);
    }
}

/// The voxels of dense shard `shard` of a [`DenseCore`]: each member's
/// cell number looks its voxel up in a table of the shard's run of cells,
/// of `u16` slots unless the shard has as many members as a `u16` counts.
pub(super) fn sum_dense<'a, N: CarriedNormal>(
    members: &Shards<Member<N>>,
    shard: usize,
    core: &DenseCore,
    normals: Option<&'a [Vector3<f32>]>,
) -> ShardSums<'a> {
    let mut sums = ShardSums::new(normals);
    match members.len(shard) {
        0 => {}
        len if len < usize::from(u16::MAX) => sum_dense_in::<u16, N>(&mut sums, members, shard, core),
        _ => sum_dense_in::<u32, N>(&mut sums, members, shard, core),
    }
    sums
}

/// A dense shard's table entry: the slot of a cell's voxel among the
/// shard's sums, [`DenseSlot::EMPTY`] for a cell without one.
trait DenseSlot: Copy + Eq {
    /// The entry of a cell without a voxel.
    const EMPTY: Self;

    /// The entry of slot `slot`, below `EMPTY`.
    fn of(slot: usize) -> Self;

    /// The slot.
    fn slot(self) -> usize;
}

impl DenseSlot for u16 {
    const EMPTY: Self = u16::MAX;

    #[inline(always)]
    fn of(slot: usize) -> Self {
        slot as u16
    }

    #[inline(always)]
    fn slot(self) -> usize {
        usize::from(self)
    }
}

impl DenseSlot for u32 {
    const EMPTY: Self = u32::MAX;

    #[inline(always)]
    fn of(slot: usize) -> Self {
        slot as u32
    }

    #[inline(always)]
    fn slot(self) -> usize {
        self as usize
    }
}

/// Adds the members of dense shard `shard` to `sums`, through a table of
/// `S` slots (each below `S::EMPTY`, the shard having fewer members).
fn sum_dense_in<S: DenseSlot, N: CarriedNormal>(
    sums: &mut ShardSums,
    members: &Shards<Member<N>>,
    shard: usize,
    core: &DenseCore,
) {
    let mut slots = vec![S::EMPTY; core.cells_per_shard()];
    for (first, run) in members.runs(shard) {
        for member in run {
            let index = first + usize::from(member.offset);
            let slot = &mut slots[usize::from(member.cell)];
            if *slot == S::EMPTY {
                *slot = S::of(sums.open(index));
            }
            sums.add(slot.slot(), member);
        }
    }
}

/// The voxels of one shard of hashed voxels, found in a hash table by their
/// cells, worked out again a block of members at a time.
pub(super) struct SumHashed<'a, 'b, N: CarriedNormal> {
    pub(super) grid: &'b Grid,
    pub(super) members: &'b Shards<Member<N>>,
    pub(super) shard: usize,
    /// The cloud's normals, which the sums keep.
    pub(super) normals: Option<&'a [Vector3<f32>]>,
}

impl<'a, N: CarriedNormal> Kernel for SumHashed<'a, '_, N> {
    type Output = ShardSums<'a>;

    #[inline(always)]
    fn run(self) -> ShardSums<'a> {
        let mut sums = ShardSums::new(self.normals);
        let mut slots = HashedSlots {
            table: HashTable::with_capacity(self.members.len(self.shard) / 4),
            last: None,
        };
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
                    slots.add(&mut sums, member, first, cell, hash);
                }
            }
            for member in tail {
                let cell = self.grid.cell(&member.position);
                slots.add(&mut sums, member, first, cell, table_hash(cell));
            }
        }
        sums
    }
}

/// Where a shard's hashed voxels are among its sums.
struct HashedSlots {
    /// Each voxel's cell and slot.
    table: HashTable<([u32; 3], u32)>,
    /// The cell and slot of the last member's voxel: in a cloud in scan
    /// order (depth cameras, lidar rings) most members of a shard fall in
    /// the voxel of the member before them, and a comparison costs less
    /// than a probe of the table.
    last: Option<([u32; 3], u32)>,
}

impl HashedSlots {
    /// Adds `member` of the unit starting at `first` to the voxel of `cell`
    /// (whose [`table_hash`] is `hash`), opening it if it is new.
    #[inline(always)]
    fn add<N: CarriedNormal>(
        &mut self,
        sums: &mut ShardSums,
        member: &Member<N>,
        first: usize,
        cell: [u32; 3],
        hash: u64,
    ) {
        let slot = match self.last {
            Some((last, slot)) if last == cell => slot,
            _ => {
                let slot = match self.table.find(hash, |&(known, _)| known == cell) {
                    Some(&(_, slot)) => slot,
                    None => {
                        let slot = sums.open(first + usize::from(member.offset)) as u32;
                        self.table
                            .insert_unique(hash, (cell, slot), |&(known, _)| table_hash(known));
                        slot
                    }
                };
                self.last = Some((cell, slot));
                slot
            }
        };
        sums.add(slot as usize, member);
    }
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
