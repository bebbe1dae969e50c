//! The 3D convex hull of a cloud: [`ConvexHull`], built by quickhull on
//! exact predicates (see `quickhull.rs` for why exact).

mod inner_voxels;
mod predicate;
mod prefilter;
mod quickhull;
mod visibility;

use nalgebra::{Point3, Vector3};
use robust::{Coord3D, orient3d};

use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::kernel::bounds::bounding_box;
use crate::kernel::parallel;

/// The convex hull of a cloud's positions: its vertices (a subset of the
/// cloud, in f64, ascending by their index in the cloud) and its triangles,
/// counter-clockwise seen from outside.
///
/// Exact: every point of the cloud is on or inside every face's plane, and
/// points inside a face or an edge, or repeating a vertex, are not vertices
/// (except one on an edge or face that was a vertex before the rest of that
/// edge or face was found, which stays: the hull is right, one vertex more).
/// Coplanar neighbouring triangles are not merged.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::PointCloud;
///
/// let mut corners: Vec<Point3<f32>> = (0..8)
///     .map(|i| Point3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32))
///     .collect();
/// corners.push(Point3::new(0.5, 0.5, 0.5));
/// let hull = PointCloud::new(corners).convex_hull()?;
/// assert_eq!(hull.vertex_indices(), &[0, 1, 2, 3, 4, 5, 6, 7]);
/// assert_eq!(hull.triangles().len(), 12);
/// assert!((hull.volume() - 1.0).abs() < 1e-12);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexHull {
    indices: Vec<usize>,
    vertices: Vec<Point3<f64>>,
    triangles: Vec<[u32; 3]>,
}

impl ConvexHull {
    /// The index in the cloud of each vertex, ascending.
    ///
    /// ```
    /// # use nalgebra::Point3;
    /// let cloud = vitreous::synthetic::tabletop_cans(2_000, 3);
    /// let hull = cloud.convex_hull()?;
    /// assert!(hull.vertex_indices().windows(2).all(|pair| pair[0] < pair[1]));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn vertex_indices(&self) -> &[usize] {
        &self.indices
    }

    /// The vertices' positions, exactly the cloud's f32 positions in f64.
    ///
    /// ```
    /// let cloud = vitreous::synthetic::tabletop_cans(2_000, 3);
    /// let hull = cloud.convex_hull()?;
    /// let first = hull.vertex_indices()[0];
    /// assert_eq!(hull.vertices()[0], cloud.positions()[first].cast::<f64>());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn vertices(&self) -> &[Point3<f64>] {
        &self.vertices
    }

    /// The triangles as indices into [`ConvexHull::vertices`],
    /// counter-clockwise seen from outside (their normals point out).
    ///
    /// ```
    /// let hull = vitreous::synthetic::tabletop_cans(2_000, 3).convex_hull()?;
    /// // A closed surface: every edge is shared by two triangles, so 2V - 4 faces.
    /// assert_eq!(hull.triangles().len(), 2 * hull.vertices().len() - 4);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The enclosed volume, in f64.
    ///
    /// ```
    /// # use nalgebra::Point3;
    /// let tetrahedron = vec![
    ///     Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0),
    ///     Point3::new(0.0, 1.0, 0.0), Point3::new(0.0, 0.0, 1.0),
    /// ];
    /// let hull = vitreous::PointCloud::new(tetrahedron).convex_hull()?;
    /// assert!((hull.volume() - 1.0 / 6.0).abs() < 1e-15);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn volume(&self) -> f64 {
        let origin = self.vertices[0].coords;
        self.triangles
            .iter()
            .map(|&triangle| {
                let [a, b, c] = self.corners(triangle).map(|corner| corner.coords - origin);
                a.dot(&b.cross(&c))
            })
            .sum::<f64>()
            / 6.0
    }

    /// The surface area, in f64.
    ///
    /// ```
    /// # use nalgebra::Point3;
    /// let corners: Vec<Point3<f32>> = (0..8)
    ///     .map(|i| Point3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32))
    ///     .collect();
    /// let hull = vitreous::PointCloud::new(corners).convex_hull()?;
    /// assert!((hull.area() - 6.0).abs() < 1e-12);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn area(&self) -> f64 {
        self.triangles
            .iter()
            .map(|&triangle| {
                let [a, b, c] = self.corners(triangle);
                (b - a).cross(&(c - a)).norm() / 2.0
            })
            .sum()
    }

    /// Each triangle's outward normal, unit, in f64.
    ///
    /// ```
    /// let hull = vitreous::synthetic::tabletop_cans(2_000, 3).convex_hull()?;
    /// let centre = hull.vertices().iter().map(|v| v.coords).sum::<nalgebra::Vector3<f64>>()
    ///     / hull.vertices().len() as f64;
    /// for (normal, triangle) in hull.face_normals().iter().zip(hull.triangles()) {
    ///     let corner = hull.vertices()[triangle[0] as usize].coords;
    ///     assert!(normal.dot(&(corner - centre)) > 0.0);
    /// }
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn face_normals(&self) -> Vec<Vector3<f64>> {
        self.triangles
            .iter()
            .map(|&triangle| {
                let [a, b, c] = self.corners(triangle);
                (b - a).cross(&(c - a)).normalize()
            })
            .collect()
    }

    /// Whether `point` is inside the hull or on its surface, decided
    /// exactly (Shewchuk's predicates on the f64 coordinates).
    ///
    /// ```
    /// let hull = vitreous::synthetic::tabletop_cans(2_000, 3).convex_hull()?;
    /// assert!(hull.vertices().iter().all(|&vertex| hull.contains(vertex)));
    /// assert!(!hull.contains([1e6, 0.0, 0.0]));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn contains(&self, point: impl Into<Point3<f64>>) -> bool {
        let point = point.into();
        let coord = |p: Point3<f64>| Coord3D {
            x: p.x,
            y: p.y,
            z: p.z,
        };
        self.triangles.iter().all(|&triangle| {
            let [a, b, c] = self.corners(triangle).map(coord);
            orient3d(a, b, c, coord(point)) >= 0.0
        })
    }

    fn corners(&self, triangle: [u32; 3]) -> [Point3<f64>; 3] {
        triangle.map(|vertex| self.vertices[vertex as usize])
    }
}

impl PointCloud {
    /// The convex hull of the positions (normals and colours play no part).
    ///
    /// # Errors
    /// [`Error::EmptyCloud`] for an empty cloud, [`Error::NonFinitePoint`]
    /// for the first non-finite position, and [`Error::Degenerate`] when the
    /// points span no volume (fewer than four, or all coplanar, collinear or
    /// the same), since such a hull has no inside.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// let flat = vitreous::PointCloud::new((0..10).map(|i| Point3::new(i as f32, (i * i) as f32, 0.0)).collect());
    /// assert!(matches!(flat.convex_hull(), Err(vitreous::Error::Degenerate { .. })));
    /// ```
    pub fn convex_hull(&self) -> Result<ConvexHull> {
        if self.is_empty() {
            return Err(Error::EmptyCloud {
                operation: "convex hull",
            });
        }
        bounding_box(self.positions())?;
        ConvexHull::of(self.positions(), |point| point.cast::<f64>())
    }
}

impl ConvexHull {
    /// The hull of `points` (at most `u32::MAX`), each widened to f64 by
    /// `wide`, which must give finite coordinates. The points certainly
    /// inside are set aside first (see `prefilter.rs`).
    ///
    /// # Errors
    /// [`Error::Degenerate`] when they span no volume or are too many.
    pub(crate) fn of<P, W>(points: &[P], wide: W) -> Result<Self>
    where
        P: Sync,
        W: Fn(&P) -> Point3<f64> + Sync + Send,
    {
        let degenerate = |reason| Error::Degenerate {
            operation: "convex hull",
            reason,
        };
        if u32::try_from(points.len()).is_err() {
            return Err(degenerate(format!(
                "a convex hull takes at most {} points, got {}",
                u32::MAX,
                points.len()
            )));
        }
        let candidates = prefilter::candidates(points, &wide);
        let subset: Vec<Point3<f64>> = match &candidates {
            Some(indices) => indices
                .iter()
                .map(|&index| wide(&points[index as usize]))
                .collect(),
            None => parallel::map_collect(points, &wide),
        };
        let mut triangles = quickhull::triangles(&subset).map_err(degenerate)?;
        if let Some(indices) = &candidates {
            for triangle in &mut triangles {
                *triangle = triangle.map(|vertex| indices[vertex as usize]);
            }
        }
        Ok(ConvexHull::from_triangles(
            |index| wide(&points[index]),
            triangles,
        ))
    }

    /// The hull of the points `position(index)` given its triangles over
    /// their indices: the vertices renumbered in ascending order of index.
    fn from_triangles(position: impl Fn(usize) -> Point3<f64>, triangles: Vec<[u32; 3]>) -> Self {
        let mut indices: Vec<usize> = triangles.iter().flatten().map(|&i| i as usize).collect();
        indices.sort_unstable();
        indices.dedup();
        let renumber = |vertex: u32| {
            indices
                .binary_search(&(vertex as usize))
                .expect("every corner is a vertex") as u32
        };
        let triangles = triangles.iter().map(|triangle| triangle.map(renumber)).collect();
        let vertices = indices.iter().map(|&i| position(i)).collect();
        ConvexHull {
            indices,
            vertices,
            triangles,
        }
    }
}
