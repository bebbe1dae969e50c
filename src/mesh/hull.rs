//! Meshes and convex hulls: a hull as a mesh, the hull of a posed mesh, and
//! the crop of a cloud by the (padded) hulls of meshes.

use nalgebra::{Point3, Vector3};

use super::TriangleMesh;
use crate::cloud::PointCloud;
use crate::cloud::compaction::{self, PointTest};
use crate::error::{Error, Result};
use crate::hull::ConvexHull;
use crate::transform::AffineTransform;

impl ConvexHull {
    /// The hull as a closed mesh, oriented outward: its vertices (rounded
    /// to f32, exact for a cloud's hull, whose vertices are its f32 points)
    /// and triangles.
    ///
    /// ```
    /// let hull = vitreous::synthetic::tabletop_cans(2_000, 3).convex_hull()?;
    /// let mesh = hull.to_mesh();
    /// assert!(mesh.is_watertight() && mesh.volume()? > 0.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn to_mesh(&self) -> TriangleMesh {
        TriangleMesh {
            vertices: self.vertices().iter().map(|v| v.cast::<f32>()).collect(),
            triangles: self.triangles().to_vec(),
            vertex_normals: None,
            vertex_colors: None,
        }
    }
}

impl TriangleMesh {
    /// The convex hull of the vertices moved by `transform`, computed in
    /// f64 on the moved vertices (not rounded to f32 first).
    ///
    /// # Errors
    /// [`Error::Degenerate`] when the vertices span no volume (fewer than
    /// four, or all coplanar).
    ///
    /// ```
    /// use vitreous::{AffineTransform, TriangleMesh};
    ///
    /// let hull = TriangleMesh::torus(2.0, 0.5, 20, 10)?.convex_hull(&AffineTransform::identity())?;
    /// assert!(hull.contains([0.0, 0.0, 0.0]), "the hole is inside the hull");
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn convex_hull(&self, transform: &AffineTransform) -> Result<ConvexHull> {
        ConvexHull::of(&self.vertices, |vertex| transform.apply(vertex.cast::<f64>()))
    }
}

impl PointCloud {
    /// The indices of the points inside any of `hulls`, each grown by
    /// `padding` (when `inside`), or of the points inside none (otherwise).
    /// Padding moves every face's plane outward along its normal (inward
    /// when negative), so a padded hull's corners stay sharp rather than
    /// rounded; a point is inside when it is within `padding + tolerance`
    /// of the inner side of every face plane, measured in f64.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `padding` unless finite, or
    /// `tolerance` unless finite and `>= 0`; [`Error::NonFinitePoint`] for
    /// the first non-finite position.
    ///
    /// ```
    /// use vitreous::{AffineTransform, PointCloud, TriangleMesh};
    ///
    /// let cloud = PointCloud::new(vec![[0.0, 0.0, 0.0].into(), [0.6, 0.0, 0.0].into(), [3.0, 0.0, 0.0].into()]);
    /// let hull = TriangleMesh::cuboid(1.0, 1.0, 1.0)?.convex_hull(&AffineTransform::identity())?;
    /// assert_eq!(cloud.hull_indices(&[hull.clone()], true, 0.0, 1e-9)?, vec![0]);
    /// assert_eq!(cloud.hull_indices(&[hull.clone()], true, 0.2, 1e-9)?, vec![0, 1]);
    /// assert_eq!(cloud.hull_indices(&[hull], false, 0.0, 1e-9)?, vec![1, 2]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn hull_indices(
        &self,
        hulls: &[ConvexHull],
        inside: bool,
        padding: f64,
        tolerance: f64,
    ) -> Result<Vec<usize>> {
        if !padding.is_finite() {
            return Err(Error::parameter(
                "padding",
                format!("must be finite, got {padding}"),
            ));
        }
        crate::check::non_negative("tolerance", tolerance)?;
        let test = InHulls {
            hulls: hulls
                .iter()
                .map(|hull| face_planes(hull, padding + tolerance))
                .collect(),
            inside,
        };
        compaction::kept_indices(self.positions(), &test)
    }

    /// The points [`PointCloud::hull_indices`] keeps, with their attributes.
    ///
    /// # Errors
    /// As [`PointCloud::hull_indices`].
    ///
    /// ```
    /// use vitreous::{AffineTransform, IDENTITY, TriangleMesh};
    ///
    /// let scene = vitreous::synthetic::tabletop_cans(20_000, 1);
    /// let centre = scene.centroid()?;
    /// let mut at_centre = IDENTITY;
    /// (0..3).for_each(|axis| at_centre[axis][3] = centre[axis]);
    /// let hull = TriangleMesh::sphere(100.0, 20)?.convex_hull(&AffineTransform::from_rows(at_centre)?)?;
    /// let outside = scene.filter_by_hulls(&[hull], false, 0.0, 1e-9)?;
    /// assert!(0 < outside.len() && outside.len() < scene.len());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn filter_by_hulls(
        &self,
        hulls: &[ConvexHull],
        inside: bool,
        padding: f64,
        tolerance: f64,
    ) -> Result<PointCloud> {
        Ok(self.gather(&self.hull_indices(hulls, inside, padding, tolerance)?))
    }
}

/// A face's plane: its unit outward normal and the offset a point's
/// projection on it may reach, the allowance included.
type FacePlane = (Vector3<f64>, f64);

/// The planes of `hull`'s faces, each moved outward by `allowance`.
fn face_planes(hull: &ConvexHull, allowance: f64) -> Vec<FacePlane> {
    hull.face_normals()
        .into_iter()
        .zip(hull.triangles())
        .map(|(normal, triangle)| {
            let corner: Point3<f64> = hull.vertices()[triangle[0] as usize];
            (normal, normal.dot(&corner.coords) + allowance)
        })
        .collect()
}

/// Keeps the points inside any hull, or inside none.
struct InHulls {
    hulls: Vec<Vec<FacePlane>>,
    inside: bool,
}

impl PointTest for InHulls {
    #[inline(always)]
    fn keep(&self, point: &Point3<f32>) -> bool {
        let at = point.coords.cast::<f64>();
        let in_any = self
            .hulls
            .iter()
            .any(|planes| planes.iter().all(|(normal, reach)| normal.dot(&at) <= *reach));
        in_any == self.inside
    }
}
