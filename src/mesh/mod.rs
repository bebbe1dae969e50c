//! [`TriangleMesh`]: f32 vertices, `[u32; 3]` triangles and optional
//! per-vertex normals and colours, checked on construction as
//! [`PointCloud`](crate::PointCloud) is.

mod base;
pub(crate) mod grasp;
mod hull;
mod measures;
mod merge;
pub(crate) mod poisson;
pub(crate) mod primitives;
pub(crate) mod sampling;
mod topology;

use nalgebra::{Point3, Vector3};

use crate::error::{Error, Result};
use crate::kernel::finite::check_finite_normals;
use crate::transform::AffineTransform;

/// A triangle mesh: vertex positions in f32, triangles as three vertex
/// indices each, counter-clockwise seen from outside by convention, and
/// optional per-vertex normals and RGB colours (one per vertex).
///
/// Every constructor checks what the rest of the crate relies on: finite
/// vertices and normals, triangle indices below the vertex count, attribute
/// lengths equal to the vertex count. A triangle that repeats a vertex is
/// accepted (files hold them): it has no area, and a mesh holding one is not
/// watertight.
///
/// ```
/// use nalgebra::Point3;
/// use vitreous::TriangleMesh;
///
/// let tetrahedron = TriangleMesh::new(
///     vec![
///         Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0),
///         Point3::new(0.0, 1.0, 0.0), Point3::new(0.0, 0.0, 1.0),
///     ],
///     vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
/// )?;
/// assert_eq!((tetrahedron.len(), tetrahedron.triangle_count()), (4, 4));
/// assert!(tetrahedron.is_watertight());
/// assert!((tetrahedron.volume()? - 1.0 / 6.0).abs() < 1e-7);
/// assert!(TriangleMesh::new(vec![Point3::origin()], vec![[0, 0, 1]]).is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TriangleMesh {
    vertices: Vec<Point3<f32>>,
    triangles: Vec<[u32; 3]>,
    vertex_normals: Option<Vec<Vector3<f32>>>,
    vertex_colors: Option<Vec<[u8; 3]>>,
}

impl TriangleMesh {
    /// A mesh of vertices and triangles, without normals or colours.
    ///
    /// # Errors
    /// [`Error::InvalidMesh`] naming the first non-finite vertex or the first
    /// triangle with an index past the vertices; [`Error::InvalidParameter`]
    /// naming `vertices` for more than 2^32 - 1 of them.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// let square = vitreous::TriangleMesh::new(
    ///     vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0),
    ///          Point3::new(1.0, 1.0, 0.0), Point3::new(0.0, 1.0, 0.0)],
    ///     vec![[0, 1, 2], [0, 2, 3]],
    /// )?;
    /// assert!((square.surface_area() - 1.0).abs() < 1e-12);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn new(vertices: Vec<Point3<f32>>, triangles: Vec<[u32; 3]>) -> Result<Self> {
        Self::from_parts(vertices, triangles, None, None)
    }

    /// A mesh from all its parts.
    ///
    /// # Errors
    /// As [`TriangleMesh::new`], and [`Error::InvalidParameter`] naming
    /// `vertex_normals` or `vertex_colors` when its length is not the vertex
    /// count, or `vertex_normals` when one is not finite.
    ///
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// use vitreous::TriangleMesh;
    ///
    /// let vertices = vec![Point3::origin(), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)];
    /// let normals = Some(vec![Vector3::z(); 3]);
    /// let mesh = TriangleMesh::from_parts(vertices.clone(), vec![[0, 1, 2]], normals, None)?;
    /// assert_eq!(mesh.vertex_normals().unwrap().len(), 3);
    /// assert!(TriangleMesh::from_parts(vertices, vec![], None, Some(vec![[0; 3]])).is_err());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn from_parts(
        vertices: Vec<Point3<f32>>,
        triangles: Vec<[u32; 3]>,
        vertex_normals: Option<Vec<Vector3<f32>>>,
        vertex_colors: Option<Vec<[u8; 3]>>,
    ) -> Result<Self> {
        if u32::try_from(vertices.len()).is_err() {
            return Err(Error::parameter(
                "vertices",
                format!(
                    "holds {} vertices; a mesh indexes at most 2^32 - 1",
                    vertices.len()
                ),
            ));
        }
        if let Some(index) = vertices.iter().position(|v| !v.iter().all(|c| c.is_finite())) {
            return Err(Error::mesh(
                "vertex",
                index,
                format!("is not finite: {:?}", vertices[index].coords.as_slice()),
            ));
        }
        let len = vertices.len();
        if let Some((index, triangle)) = triangles
            .iter()
            .enumerate()
            .find(|(_, triangle)| triangle.iter().any(|&corner| corner as usize >= len))
        {
            return Err(Error::mesh(
                "triangle",
                index,
                format!("{triangle:?} refers to a vertex past the mesh's {len}"),
            ));
        }
        check_length("vertex_normals", len, vertex_normals.as_ref().map(Vec::len))?;
        check_length("vertex_colors", len, vertex_colors.as_ref().map(Vec::len))?;
        if let Some(normals) = &vertex_normals {
            check_finite_normals("vertex_normals", normals)?;
        }
        Ok(TriangleMesh {
            vertices,
            triangles,
            vertex_normals,
            vertex_colors,
        })
    }

    /// The vertex positions.
    ///
    /// ```
    /// let sphere = vitreous::create_sphere_mesh(vitreous::IDENTITY, 1.0, 20, false)?;
    /// assert!(sphere.vertices().iter().all(|v| (v.coords.norm() - 1.0).abs() < 1e-6));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn vertices(&self) -> &[Point3<f32>] {
        &self.vertices
    }

    /// The triangles, three vertex indices each.
    ///
    /// ```
    /// let plane = vitreous::create_plane_mesh(vitreous::IDENTITY, 1.0, 1.0, 0.01, false)?;
    /// assert_eq!(plane.triangles().len(), 12);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The per-vertex normals, if the mesh has them.
    ///
    /// ```
    /// let sphere = vitreous::create_sphere_mesh(vitreous::IDENTITY, 1.0, 20, true)?;
    /// assert_eq!(sphere.vertex_normals().map(<[_]>::len), Some(sphere.len()));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn vertex_normals(&self) -> Option<&[Vector3<f32>]> {
        self.vertex_normals.as_deref()
    }

    /// The per-vertex colours, if the mesh has them.
    ///
    /// ```
    /// let sphere = vitreous::create_sphere_mesh(vitreous::IDENTITY, 1.0, 20, true)?;
    /// assert!(sphere.vertex_colors().is_none());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn vertex_colors(&self) -> Option<&[[u8; 3]]> {
        self.vertex_colors.as_deref()
    }

    /// The number of vertices.
    ///
    /// ```
    /// let plane = vitreous::create_plane_mesh(vitreous::IDENTITY, 1.0, 1.0, 0.01, false)?;
    /// assert_eq!(plane.len(), 8);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// Whether the mesh has no vertices.
    ///
    /// ```
    /// assert!(vitreous::TriangleMesh::default().is_empty());
    /// ```
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// The number of triangles.
    ///
    /// ```
    /// let sphere = vitreous::create_sphere_mesh(vitreous::IDENTITY, 1.0, 20, false)?;
    /// assert_eq!(sphere.triangle_count(), 2 * 40 * 19);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The mesh moved by `transform`: vertices in f64, rounded to f32;
    /// normals by the inverse transpose, made unit again. A transform that
    /// mirrors (negative determinant) reverses every triangle's corners, so
    /// that a mesh oriented outward stays oriented outward.
    ///
    /// ```
    /// use vitreous::{AffineTransform, IDENTITY};
    ///
    /// let mut rows = IDENTITY;
    /// rows[0][0] = -1.0;
    /// let mirrored = vitreous::create_sphere_mesh(IDENTITY, 1.0, 10, false)?
    ///     .transformed(&AffineTransform::from_rows(rows)?);
    /// assert!(mirrored.volume()? > 3.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn transformed(&self, transform: &AffineTransform) -> TriangleMesh {
        let vertices = self
            .vertices
            .iter()
            .map(|v| transform.apply(v.cast::<f64>()).cast::<f32>())
            .collect();
        let vertex_normals = self.vertex_normals.as_ref().map(|normals| {
            normals
                .iter()
                .map(|n| transform.apply_to_normal(n.cast::<f64>()).cast::<f32>())
                .collect()
        });
        let mirrors = transform.matrix().fixed_view::<3, 3>(0, 0).determinant() < 0.0;
        let triangles = if mirrors {
            self.triangles.iter().map(|&[a, b, c]| [a, c, b]).collect()
        } else {
            self.triangles.clone()
        };
        TriangleMesh {
            vertices,
            triangles,
            vertex_normals,
            vertex_colors: self.vertex_colors.clone(),
        }
    }
}

impl TriangleMesh {
    /// The vertices at `kept` (with their attributes), in that order, and
    /// `triangles`, which index into `kept`.
    fn with_vertices(&self, kept: &[usize], triangles: Vec<[u32; 3]>) -> TriangleMesh {
        TriangleMesh {
            vertices: kept.iter().map(|&v| self.vertices[v]).collect(),
            triangles,
            vertex_normals: self
                .vertex_normals
                .as_ref()
                .map(|normals| kept.iter().map(|&v| normals[v]).collect()),
            vertex_colors: self
                .vertex_colors
                .as_ref()
                .map(|colors| kept.iter().map(|&v| colors[v]).collect()),
        }
    }
}

/// `got` (if given) must equal `expected`, the vertex count.
fn check_length(attribute: &'static str, expected: usize, got: Option<usize>) -> Result<()> {
    match got {
        Some(got) if got != expected => Err(Error::parameter(
            attribute,
            format!("has {got} entries but the mesh has {expected} vertices"),
        )),
        _ => Ok(()),
    }
}
