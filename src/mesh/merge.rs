//! Merging of vertices closer than a tolerance.

use std::collections::HashMap;

use super::TriangleMesh;
use crate::error::Result;

impl TriangleMesh {
    /// The mesh with every vertex within `tolerance` (inclusive, Euclidean,
    /// in f64) of an earlier kept vertex merged into the earliest such one,
    /// which keeps its own normal and colour; triangles that come to repeat
    /// a vertex are dropped, and the kept vertices stay in their order.
    /// Deterministic: vertices are visited in index order. A tolerance of 0
    /// merges exact duplicates only.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming
    /// `vertex_tolerance` unless it is finite and `>= 0`.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// let doubled = vitreous::TriangleMesh::new(
    ///     vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0),
    ///          Point3::new(1.0, 1e-7, 0.0)],
    ///     vec![[0, 1, 2], [3, 2, 1]],
    /// )?;
    /// let merged = doubled.merge_close_vertices(1e-6)?;
    /// assert_eq!((merged.len(), merged.triangle_count()), (3, 1));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn merge_close_vertices(&self, vertex_tolerance: f64) -> Result<TriangleMesh> {
        crate::check::non_negative("vertex_tolerance", vertex_tolerance)?;
        let kept_of = self.representatives(vertex_tolerance);
        let mut new_index = vec![u32::MAX; self.vertices.len()];
        let mut kept = Vec::new();
        for (vertex, &representative) in kept_of.iter().enumerate() {
            if representative == vertex {
                new_index[vertex] = kept.len() as u32;
                kept.push(vertex);
            }
        }
        let remap = |corner: u32| new_index[kept_of[corner as usize]];
        let triangles = self
            .triangles
            .iter()
            .map(|triangle| triangle.map(remap))
            .filter(|&[a, b, c]| a != b && b != c && c != a)
            .collect();
        Ok(self.with_vertices(&kept, triangles))
    }

    /// For each vertex, the kept vertex it merges into (itself if kept):
    /// kept vertices are hashed in cells of the tolerance, so a vertex needs
    /// to look only in the 27 cells around its own.
    fn representatives(&self, tolerance: f64) -> Vec<usize> {
        let squared = tolerance * tolerance;
        // A cell no smaller than the tolerance (and than rounding at the
        // coordinates' scale), so that every vertex within it is in a
        // neighbouring cell.
        let scale = self
            .vertices
            .iter()
            .flat_map(|v| v.iter().map(|c| f64::from(c.abs())))
            .fold(0.0, f64::max);
        let cell = tolerance.max(scale * 1e-12).max(f64::MIN_POSITIVE);
        let key = |v: [f64; 3]| v.map(|c| (c / cell).floor() as i64);
        let mut cells: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
        let mut kept_of = Vec::with_capacity(self.vertices.len());
        for (index, vertex) in self.vertices.iter().enumerate() {
            let at = vertex.coords.cast::<f64>();
            let [x, y, z] = key([at.x, at.y, at.z]);
            let mut found: Option<usize> = None;
            for dz in -1..=1 {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let Some(near) = cells.get(&[x + dx, y + dy, z + dz]) else {
                            continue;
                        };
                        let first = near.iter().copied().find(|&other| {
                            (self.vertices[other].coords.cast::<f64>() - at).norm_squared() <= squared
                        });
                        found = match (found, first) {
                            (Some(known), Some(other)) => Some(known.min(other)),
                            (known, other) => known.or(other),
                        };
                    }
                }
            }
            match found {
                Some(representative) => kept_of.push(representative),
                None => {
                    cells.entry([x, y, z]).or_default().push(index);
                    kept_of.push(index);
                }
            }
        }
        kept_of
    }
}
