//! The base of a roughly cylindrical mesh (a can, a bottle, a pipe): its
//! axis from the principal axes of the surface, the end whose cap is the
//! flatter and larger, and the mesh without the vertices near that end.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::TriangleMesh;
use crate::error::{Error, Result};
use crate::plane::Plane;

/// The fraction of the mesh's length along its axis that a cap is measured
/// within: wide enough for a scanned cap, never exactly flat, and narrow
/// enough that a dome or a cone at the other end scores little. It does not
/// follow `distance_threshold`, which may take half the object.
const CAP_BAND: f64 = 0.02;

/// Caps whose areas differ by less than this fraction of the larger count
/// as equal (the two ends of a closed cylinder, up to rounding); the lower
/// end along the axis is then the base.
const CAP_TIE: f64 = 0.01;

impl TriangleMesh {
    /// The plane of the base of a roughly cylindrical mesh, its normal
    /// pointing along the axis into the object.
    ///
    /// The rule, which the SDK leaves unstated:
    /// - **Axis.** The principal axes of the surface (the second moments of
    ///   the triangles, weighted by area, so that a fine tessellation of
    ///   one part does not pull them). For a solid of revolution two of the
    ///   three variances are equal; the axis is the one whose variance
    ///   stands apart, the largest for a tall object and the smallest for a
    ///   squat one. It is signed so that its largest-magnitude component is
    ///   positive (`+z` for an upright can).
    /// - **Ends.** The planes across the axis through the outermost
    ///   vertices at each end.
    /// - **Base.** Each end's cap is the area, projected onto its plane, of
    ///   the triangles lying wholly within 2% of the mesh's length along
    ///   the axis of it: a flat, wide end scores its full disc, a bottle's
    ///   neck, a cone or a dome little. The end with the larger cap is the base; caps within 1% of
    ///   each other (a closed cylinder) make the lower end along the signed
    ///   axis the base, the bottom of an upright can.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `distance_threshold` unless finite
    /// and `>= 0`, or `mesh` when it has no vertices; [`Error::Degenerate`]
    /// when its triangles have no area to find an axis from.
    ///
    /// ```
    /// use vitreous::{AffineTransform, TriangleMesh};
    ///
    /// // A can lying along x, shifted: its base is still found.
    /// let lying = AffineTransform::from_rows([
    ///     [0.0, 0.0, 1.0, 5.0],
    ///     [0.0, 1.0, 0.0, 0.0],
    ///     [-1.0, 0.0, 0.0, 0.0],
    ///     [0.0, 0.0, 0.0, 1.0],
    /// ])?;
    /// let can = TriangleMesh::cylinder(1.0, 4.0, 32, 4, true)?.transformed(&lying);
    /// let base = can.cylinder_base(0.01)?;
    /// assert!((base.normal().x - 1.0).abs() < 1e-9);
    /// assert!(base.signed_distance([3.0, 0.0, 0.0]).abs() < 1e-6);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn cylinder_base(&self, distance_threshold: f64) -> Result<Plane> {
        crate::check::non_negative("distance_threshold", distance_threshold)?;
        let Some(first) = self.vertices.first() else {
            return Err(Error::parameter("mesh", "has no vertices"));
        };
        // Moments about a vertex, not the origin: a scan far from the
        // origin keeps its digits.
        let reference = first.coords.cast::<f64>();
        let axis = self.axis_of_revolution(reference)?;
        let along: Vec<f64> = self
            .vertices
            .iter()
            .map(|vertex| axis.dot(&(vertex.coords.cast::<f64>() - reference)))
            .collect();
        let (low, high) = along
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), &t| {
                (low.min(t), high.max(t))
            });
        let band = CAP_BAND * (high - low);
        let cap = |end: f64| {
            self.triangles
                .iter()
                .filter(|triangle| {
                    triangle
                        .iter()
                        .all(|&corner| (along[corner as usize] - end).abs() <= band)
                })
                .map(|&triangle| self.doubled_normal(triangle).dot(&axis).abs() / 2.0)
                .sum::<f64>()
        };
        let (low_cap, high_cap) = (cap(low), cap(high));
        let (end, inward) = if high_cap - low_cap > CAP_TIE * high_cap.max(low_cap) {
            (high, -axis)
        } else {
            (low, axis)
        };
        Plane::from_point_normal(reference + axis * end, inward)
    }

    /// The mesh without its base: every vertex within `distance_threshold`
    /// (inclusive, in f64) of the plane of [`TriangleMesh::cylinder_base`],
    /// and every triangle with a corner among them; the other vertices keep
    /// their order and attributes.
    ///
    /// # Errors
    /// As [`TriangleMesh::cylinder_base`].
    ///
    /// ```
    /// let can = vitreous::TriangleMesh::cylinder(1.0, 2.0, 16, 4, true)?;
    /// let open = can.remove_base(1e-6)?;
    /// assert_eq!(open.len(), can.len() - 16 - 1);
    /// assert!(open.vertices().iter().all(|v| v.z > -1.0));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn remove_base(&self, distance_threshold: f64) -> Result<TriangleMesh> {
        let base = self.cylinder_base(distance_threshold)?;
        let mut new_index = vec![u32::MAX; self.vertices.len()];
        let mut kept = Vec::new();
        for (vertex, position) in self.vertices.iter().enumerate() {
            if base.signed_distance(position.cast::<f64>()) > distance_threshold {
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

    /// The unit axis of revolution: of the surface's principal axes, the
    /// one whose variance stands apart from the other two, signed with its
    /// largest-magnitude component positive.
    fn axis_of_revolution(&self, reference: Vector3<f64>) -> Result<Vector3<f64>> {
        let mut area = 0.0;
        let mut first = Vector3::zeros();
        let mut second = Matrix3::zeros();
        for &triangle in &self.triangles {
            let [a, b, c] = self.corners(triangle).map(|corner| corner - reference);
            let triangle_area = (b - a).cross(&(c - a)).norm() / 2.0;
            let sum = a + b + c;
            // The exact moments of a uniform triangle: its mean is the
            // centroid, E[x x^T] = (a a^T + b b^T + c c^T + s s^T) / 12.
            area += triangle_area;
            first += sum * (triangle_area / 3.0);
            second += (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose())
                * (triangle_area / 12.0);
        }
        if area <= 0.0 {
            return Err(Error::Degenerate {
                operation: "cylinder base",
                reason: "the triangles have no area to find an axis from".into(),
            });
        }
        let mean = first / area;
        let covariance = second / area - mean * mean.transpose();
        let eigen = SymmetricEigen::new(covariance);
        let mut order = [0, 1, 2];
        order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
        let [smallest, middle, largest] = order.map(|i| eigen.eigenvalues[i]);
        let apart = if largest - middle > middle - smallest {
            order[2]
        } else {
            order[0]
        };
        let axis: Vector3<f64> = eigen.eigenvectors.column(apart).into();
        let largest_component = (0..3).fold(
            0,
            |best, i| if axis[i].abs() > axis[best].abs() { i } else { best },
        );
        Ok(if axis[largest_component] < 0.0 {
            -axis
        } else {
            axis
        })
    }
}
