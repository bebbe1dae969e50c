//! Areas, volume and normals of a mesh, summed in f64.

use nalgebra::Vector3;

use super::TriangleMesh;
use crate::error::{Error, Result};

impl TriangleMesh {
    /// The corners of `triangle` in f64.
    pub(crate) fn corners(&self, [a, b, c]: [u32; 3]) -> [Vector3<f64>; 3] {
        [a, b, c].map(|corner| self.vertices[corner as usize].coords.cast::<f64>())
    }

    /// Twice the triangle's area along its normal: the cross product of two
    /// edges, in f64.
    pub(crate) fn doubled_normal(&self, triangle: [u32; 3]) -> Vector3<f64> {
        let [a, b, c] = self.corners(triangle);
        (b - a).cross(&(c - a))
    }

    /// [`TriangleMesh::doubled_normal`] of each triangle.
    pub(super) fn doubled_normals(&self) -> impl Iterator<Item = Vector3<f64>> + '_ {
        self.triangles
            .iter()
            .map(|&triangle| self.doubled_normal(triangle))
    }

    /// The total area of the triangles, in f64.
    ///
    /// ```
    /// let plane = vitreous::create_plane_mesh(vitreous::IDENTITY, 2.0, 3.0, 0.5, false)?;
    /// assert!((plane.surface_area() - 2.0 * (6.0 + 1.0 + 1.5)).abs() < 1e-6);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn surface_area(&self) -> f64 {
        self.doubled_normals().map(|doubled| doubled.norm()).sum::<f64>() / 2.0
    }

    /// The enclosed volume, in f64: the sum of the signed tetrahedra from
    /// the first vertex to each triangle (the divergence theorem), positive
    /// for a mesh oriented outward and negative for one oriented inward.
    ///
    /// # Errors
    /// [`Error::Degenerate`] unless the mesh is watertight and its triangles
    /// are consistently oriented (every edge run once each way), as a volume
    /// means nothing otherwise.
    ///
    /// ```
    /// let cube = vitreous::create_plane_mesh(vitreous::IDENTITY, 1.0, 2.0, 3.0, false)?;
    /// assert!((cube.volume()? - 6.0).abs() < 1e-6);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn volume(&self) -> Result<f64> {
        if let Some(reason) = self.why_not_closed() {
            return Err(Error::Degenerate {
                operation: "volume",
                reason,
            });
        }
        let origin = self.vertices[0].coords.cast::<f64>();
        let six_times: f64 = self
            .triangles
            .iter()
            .map(|&triangle| {
                let [a, b, c] = self.corners(triangle).map(|corner| corner - origin);
                a.dot(&b.cross(&c))
            })
            .sum();
        Ok(six_times / 6.0)
    }

    /// Each triangle's unit normal by the right-hand rule (counter-clockwise
    /// corners face the viewer); the zero vector for a triangle of no area.
    ///
    /// ```
    /// let plane = vitreous::create_plane_mesh(vitreous::IDENTITY, 1.0, 1.0, 0.1, false)?;
    /// for (normal, &[a, _, _]) in plane.face_normals().iter().zip(plane.triangles()) {
    ///     assert!(normal.dot(&plane.vertices()[a as usize].coords) > 0.0);
    /// }
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn face_normals(&self) -> Vec<Vector3<f32>> {
        self.doubled_normals()
            .map(|doubled| doubled.try_normalize(0.0).unwrap_or_default().cast::<f32>())
            .collect()
    }

    /// Sets each vertex's normal to the area-weighted mean of its
    /// triangles' normals, made unit (summed in f64); a vertex on no
    /// triangle, or whose triangles' normals cancel, gets the zero vector.
    ///
    /// ```
    /// let mut sphere = vitreous::create_sphere_mesh(vitreous::IDENTITY, 1.0, 20, false)?;
    /// sphere.compute_vertex_normals();
    /// for (normal, vertex) in sphere.vertex_normals().unwrap().iter().zip(sphere.vertices()) {
    ///     assert!(normal.dot(&vertex.coords) > 0.99);
    /// }
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn compute_vertex_normals(&mut self) {
        let mut sums = vec![Vector3::<f64>::zeros(); self.vertices.len()];
        for (doubled, triangle) in self.doubled_normals().zip(&self.triangles) {
            for &corner in triangle {
                sums[corner as usize] += doubled;
            }
        }
        self.vertex_normals = Some(
            sums.into_iter()
                .map(|sum| sum.try_normalize(0.0).unwrap_or_default().cast::<f32>())
                .collect(),
        );
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;

    use super::*;

    #[test]
    fn an_open_or_inconsistent_mesh_has_no_volume() {
        let vertices = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
            Point3::new(0.0, 0.0, 1.0),
        ];
        let open = TriangleMesh::new(vertices.clone(), vec![[0, 2, 1], [0, 1, 3], [0, 3, 2]]).unwrap();
        assert!(matches!(open.volume(), Err(Error::Degenerate { .. })));
        let flipped =
            TriangleMesh::new(vertices.clone(), vec![[0, 1, 2], [0, 1, 3], [0, 3, 2], [1, 2, 3]]).unwrap();
        assert!(flipped.volume().is_err());
        let inward = TriangleMesh::new(vertices, vec![[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]]).unwrap();
        assert!((inward.volume().unwrap() + 1.0 / 6.0).abs() < 1e-12);
    }
}
