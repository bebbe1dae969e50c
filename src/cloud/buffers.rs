//! A cloud's attribute buffers, filled in parallel through disjoint views
//! of their rows (by the PLY readers, and by voxel downsampling's output).

use nalgebra::{Point3, Vector3};

use crate::cloud::PointCloud;
use crate::kernel::parallel::{self, CHUNK_LEN};

/// A cloud's attributes being filled in: positions, and normals and colours
/// if it has them, all of one length.
pub(crate) struct CloudBuffers {
    positions: Vec<Point3<f32>>,
    normals: Option<Vec<Vector3<f32>>>,
    colors: Option<Vec<[u8; 3]>>,
}

/// Mutable views of a run of rows of [`CloudBuffers`].
pub(crate) struct CloudSlots<'a> {
    pub(crate) positions: &'a mut [Point3<f32>],
    pub(crate) normals: Option<&'a mut [Vector3<f32>]>,
    pub(crate) colors: Option<&'a mut [[u8; 3]]>,
}

impl CloudSlots<'_> {
    /// Number of rows in this run.
    pub(crate) fn len(&self) -> usize {
        self.positions.len()
    }
}

impl CloudBuffers {
    /// Buffers of `count` rows (set to zero), with normals and colours if asked.
    pub(crate) fn new(count: usize, with_normals: bool, with_colors: bool) -> Self {
        CloudBuffers {
            positions: vec![Point3::origin(); count],
            normals: with_normals.then(|| vec![Vector3::zeros(); count]),
            colors: with_colors.then(|| vec![[0; 3]; count]),
        }
    }

    /// Views of consecutive work units of `CHUNK_LEN` rows each.
    pub(crate) fn chunks(&mut self) -> Vec<CloudSlots<'_>> {
        let lengths: Vec<usize> = parallel::ranges(self.positions.len(), CHUNK_LEN)
            .iter()
            .map(|unit| unit.len())
            .collect();
        self.split(&lengths)
    }

    /// Views of consecutive runs of rows of the given lengths (summing to the row count).
    pub(crate) fn split(&mut self, lengths: &[usize]) -> Vec<CloudSlots<'_>> {
        let mut positions = &mut self.positions[..];
        let mut normals = self.normals.as_deref_mut();
        let mut colors = self.colors.as_deref_mut();
        let mut views = Vec::with_capacity(lengths.len());
        for &length in lengths {
            let (head, tail) = std::mem::take(&mut positions).split_at_mut(length);
            positions = tail;
            views.push(CloudSlots {
                positions: head,
                normals: split_off(&mut normals, length),
                colors: split_off(&mut colors, length),
            });
        }
        views
    }

    /// A single view of every row.
    pub(crate) fn all(&mut self) -> CloudSlots<'_> {
        CloudSlots {
            positions: &mut self.positions,
            normals: self.normals.as_deref_mut(),
            colors: self.colors.as_deref_mut(),
        }
    }

    /// The cloud these buffers hold.
    pub(crate) fn into_cloud(self) -> PointCloud {
        PointCloud::from_parts(self.positions, self.normals, self.colors)
            .expect("the buffers are allocated with one length")
    }
}

/// The first `length` entries of an optional slice, leaving the rest in place.
fn split_off<'a, T>(rest: &mut Option<&'a mut [T]>, length: usize) -> Option<&'a mut [T]> {
    let (head, tail) = rest.take()?.split_at_mut(length);
    *rest = Some(tail);
    Some(head)
}
