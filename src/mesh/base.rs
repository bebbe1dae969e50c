//! The removal of a standing object's base: its vertices near the lowest
//! plane along z, and the triangles on them.

use super::TriangleMesh;
use crate::error::{Error, Result};

impl TriangleMesh {
    /// The mesh without its base: every vertex within `distance_threshold`
    /// (inclusive, in f64) of the plane `z = min z` of the vertices, and
    /// every triangle with a corner among them; the other vertices keep
    /// their order and attributes. The base is sought along the mesh's own
    /// z axis, the axis [`TriangleMesh::cylinder`] builds along and CAD
    /// models stand on; move a mesh lying another way first
    /// ([`TriangleMesh::transformed`]).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `distance_threshold` unless finite
    /// and `>= 0`, or `mesh` when it has no vertices.
    ///
    /// ```
    /// let can = vitreous::TriangleMesh::cylinder(1.0, 2.0, 16, 4, true)?;
    /// let open = can.remove_base(1e-6)?;
    /// assert_eq!(open.len(), can.len() - 16 - 1);
    /// assert!(open.vertices().iter().all(|v| v.z > -1.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn remove_base(&self, distance_threshold: f64) -> Result<TriangleMesh> {
        crate::check::non_negative("distance_threshold", distance_threshold)?;
        let Some(lowest) = self.vertices.iter().map(|v| f64::from(v.z)).reduce(f64::min) else {
            return Err(Error::parameter("mesh", "has no vertices"));
        };
        let mut new_index = vec![u32::MAX; self.vertices.len()];
        let mut kept = Vec::new();
        for (vertex, position) in self.vertices.iter().enumerate() {
            if f64::from(position.z) - lowest > distance_threshold {
                new_index[vertex] = kept.len() as u32;
                kept.push(vertex);
            }
        }
        let triangles = self
            .triangles
            .iter()
            .filter(|triangle| {
                triangle
                    .iter()
                    .all(|&corner| new_index[corner as usize] != u32::MAX)
            })
            .map(|triangle| triangle.map(|corner| new_index[corner as usize]))
            .collect();
        Ok(self.with_vertices(&kept, triangles))
    }
}
