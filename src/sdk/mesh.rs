//! The SDK's mesh skills. The primitives are each built at the origin by
//! their idiomatic constructor, then moved by `transformation_matrix`, then
//! given vertex normals when asked (computed after the move, so they are
//! exact for the moved mesh); then the convex-hull mesh and crop.

use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::mesh::TriangleMesh;
use crate::mesh::poisson::PoissonSurface;
use crate::mesh::sampling::{MeshSampling, MeshSamplingMethod};
use crate::transform::AffineTransform;

/// The 4x4 identity, row-major: the SDK's default `transformation_matrix`
/// (`np.eye(4)`).
///
/// ```
/// assert_eq!(vitreous::IDENTITY[3], [0.0, 0.0, 0.0, 1.0]);
/// ```
pub const IDENTITY: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// `mesh` moved by the row-major `transformation_matrix`, with vertex
/// normals if `compute_vertex_normals`.
fn posed(
    mesh: TriangleMesh,
    transformation_matrix: [[f64; 4]; 4],
    compute_vertex_normals: bool,
) -> Result<TriangleMesh> {
    let mut mesh = mesh.transformed(&AffineTransform::from_rows(transformation_matrix)?);
    if compute_vertex_normals {
        mesh.compute_vertex_normals();
    }
    Ok(mesh)
}

/// The SDK's `create_cylinder_mesh`: [`TriangleMesh::cylinder`], both ends
/// capped when `retain_base` (the SDK names only the bottom; vitreous caps
/// both, so the solid is closed, and leaves an open tube otherwise), then
/// vertices within `vertex_tolerance` merged
/// ([`TriangleMesh::merge_close_vertices`]; the tessellation has none
/// closer than its shortest edge) and `transformation_matrix` applied.
/// The SDK's defaults: radius 0.01, height 0.02, resolutions 20 and 4, no
/// base, tolerance 1e-6, identity, normals computed.
///
/// # Errors
/// As [`TriangleMesh::cylinder`]; `vertex_tolerance` not finite and
/// `>= 0` (the SDK's server refuses 0; vitreous merges exact duplicates
/// only then); `transformation_matrix` not an invertible affine matrix.
///
/// ```
/// let can = vitreous::create_cylinder_mesh(0.01, 0.02, 20, 4, true, 1e-6, vitreous::IDENTITY, true)?;
/// assert!(can.is_watertight());
/// assert!(vitreous::create_cylinder_mesh(0.01, 0.02, 2, 4, true, 1e-6, vitreous::IDENTITY, true).is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
#[allow(clippy::too_many_arguments)]
pub fn create_cylinder_mesh(
    radius: f64,
    height: f64,
    radial_resolution: usize,
    height_resolution: usize,
    retain_base: bool,
    vertex_tolerance: f64,
    transformation_matrix: [[f64; 4]; 4],
    compute_vertex_normals: bool,
) -> Result<TriangleMesh> {
    let cylinder = TriangleMesh::cylinder(radius, height, radial_resolution, height_resolution, retain_base)?
        .merge_close_vertices(vertex_tolerance)?;
    posed(cylinder, transformation_matrix, compute_vertex_normals)
}

/// The SDK's `create_plane_mesh`: a thin box ([`TriangleMesh::cuboid`])
/// centred at the origin, then `transformation_matrix` applied. The SDK's
/// defaults: identity, 1 x 1 x 0.01, normals computed.
///
/// # Errors
/// As [`TriangleMesh::cuboid`]; `transformation_matrix` not an invertible
/// affine matrix.
///
/// ```
/// let mut rows = vitreous::IDENTITY;
/// rows[2][3] = 5.0;
/// let plane = vitreous::create_plane_mesh(rows, 1.0, 1.0, 0.01, true)?;
/// assert!(plane.vertices().iter().all(|v| (v.z - 5.0).abs() <= 0.005 + 1e-6));
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn create_plane_mesh(
    transformation_matrix: [[f64; 4]; 4],
    x_dimension: f64,
    y_dimension: f64,
    z_dimension: f64,
    compute_vertex_normals: bool,
) -> Result<TriangleMesh> {
    let cuboid = TriangleMesh::cuboid(x_dimension, y_dimension, z_dimension)?;
    posed(cuboid, transformation_matrix, compute_vertex_normals)
}

/// The SDK's `create_sphere_mesh`: [`TriangleMesh::sphere`] (a UV sphere;
/// the SDK's "vertices around the sphere" is the number of edges from pole
/// to pole, half the vertices around the equator, as in Open3D), then
/// `transformation_matrix` applied. The SDK's defaults: identity, radius
/// 0.01, resolution 20, normals computed.
///
/// # Errors
/// As [`TriangleMesh::sphere`]; `transformation_matrix` not an invertible
/// affine matrix.
///
/// ```
/// let ball = vitreous::create_sphere_mesh(vitreous::IDENTITY, 0.01, 20, true)?;
/// assert!(ball.is_watertight());
/// assert!(vitreous::create_sphere_mesh(vitreous::IDENTITY, 0.01, 2, true).is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn create_sphere_mesh(
    transformation_matrix: [[f64; 4]; 4],
    radius: f64,
    resolution: usize,
    compute_vertex_normals: bool,
) -> Result<TriangleMesh> {
    posed(
        TriangleMesh::sphere(radius, resolution)?,
        transformation_matrix,
        compute_vertex_normals,
    )
}

/// The SDK's `create_torus_mesh`: [`TriangleMesh::torus`], then
/// `transformation_matrix` applied. The SDK's defaults: identity, radii
/// 0.01 and 0.005, resolutions 20 and 10, normals computed.
///
/// # Errors
/// As [`TriangleMesh::torus`]; `transformation_matrix` not an invertible
/// affine matrix.
///
/// ```
/// let ring = vitreous::create_torus_mesh(vitreous::IDENTITY, 0.01, 0.005, 20, 10, true)?;
/// assert!(ring.is_watertight());
/// assert!(vitreous::create_torus_mesh(vitreous::IDENTITY, 0.01, 0.01, 20, 10, true).is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn create_torus_mesh(
    transformation_matrix: [[f64; 4]; 4],
    torus_radius: f64,
    tube_radius: f64,
    radial_resolution: usize,
    tubular_resolution: usize,
    compute_vertex_normals: bool,
) -> Result<TriangleMesh> {
    let torus = TriangleMesh::torus(torus_radius, tube_radius, radial_resolution, tubular_resolution)?;
    posed(torus, transformation_matrix, compute_vertex_normals)
}

/// The SDK's `reconstruct_mesh_using_convex_hull`: the convex hull of the
/// positions ([`PointCloud::convex_hull`]) as a closed mesh oriented
/// outward ([`ConvexHull::to_mesh`](crate::ConvexHull::to_mesh)).
/// `joggle_inputs` changes nothing: the hull is built on exact predicates,
/// so duplicate and coplanar points need no random perturbation (which
/// would move the vertices off the input points); points spanning no
/// volume are an error either way, as their hull has no inside.
///
/// # Errors
/// As [`PointCloud::convex_hull`]: an empty cloud, a non-finite position,
/// fewer than four points or all coplanar.
///
/// ```
/// let scene = vitreous::synthetic::tabletop_cans(5_000, 1);
/// let hull = vitreous::reconstruct_mesh_using_convex_hull(&scene, false)?;
/// assert!(hull.is_watertight());
/// assert_eq!(hull, vitreous::reconstruct_mesh_using_convex_hull(&scene, true)?);
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn reconstruct_mesh_using_convex_hull(
    point_cloud: &PointCloud,
    joggle_inputs: bool,
) -> Result<TriangleMesh> {
    let _ = joggle_inputs;
    Ok(point_cloud.convex_hull()?.to_mesh())
}

/// The density trimming of [`reconstruct_mesh_using_poisson`], which the
/// SDK applies without saying how much: vertices with under a tenth of the
/// median sample's density go (see [`PoissonSurface::density_trim`]).
pub const SDK_POISSON_DENSITY_TRIM: f64 = 0.1;

/// The SDK's `reconstruct_mesh_using_poisson`: [`PointCloud::poisson_surface`]
/// with the SDK's parameters (defaults depth 8, width 0, scale 1.05), the
/// screening weight 4 and [`SDK_POISSON_DENSITY_TRIM`], so the surface it
/// invents far from the samples is cut away. `octree_width`, an integer in
/// the SDK, is the cube's side in the cloud's units; 0 sizes it from the
/// points.
///
/// # Errors
/// As [`PointCloud::poisson_surface`]: no normals, `octree_depth` outside
/// 3..=8, `scale_factor` not > 0, a width too small for the points, an
/// empty, non-finite or single-point cloud.
///
/// ```
/// use vitreous::{MeshSampling, TriangleMesh};
///
/// let samples = TriangleMesh::sphere(1.0, 40)?.sample_points(&MeshSampling::new(10_000))?;
/// let surface = vitreous::reconstruct_mesh_using_poisson(&samples, 5, 0, 1.05)?;
/// assert!(surface.is_watertight(), "a closed sample leaves nothing to trim");
/// let bare = vitreous::PointCloud::new(samples.positions().to_vec());
/// assert!(vitreous::reconstruct_mesh_using_poisson(&bare, 5, 0, 1.05).is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn reconstruct_mesh_using_poisson(
    point_cloud: &PointCloud,
    octree_depth: u32,
    octree_width: u32,
    scale_factor: f64,
) -> Result<TriangleMesh> {
    let params = PoissonSurface::new()
        .octree_depth(octree_depth)
        .octree_width(f64::from(octree_width))
        .scale_factor(scale_factor)
        .density_trim(SDK_POISSON_DENSITY_TRIM);
    point_cloud.poisson_surface(&params)
}

/// The SDK's `filter_point_cloud_using_mesh_convex_hull`: the points inside
/// (`mode` `"include"`) or outside (`"exclude"`, the SDK's default) the
/// convex hull of every mesh, each mesh posed by its matrix of
/// `transformations` (`point_cloud_T_mesh`, row-major; `None` for the
/// identity), each hull grown by `padding` (negative shrinks; see
/// [`PointCloud::hull_indices`] for how) and judged within `tolerance`.
/// The SDK's defaults: no transformations, `"exclude"`, padding 0,
/// tolerance 1e-9.
///
/// # Errors
/// `mode` other than `"exclude"` or `"include"`; `transformations` of a
/// length other than the meshes' or holding a matrix that is not an
/// invertible affine transform; `padding` not finite; `tolerance` not
/// finite and `>= 0`; a mesh whose vertices span no volume (named by its
/// position in `meshes`); a non-finite position.
///
/// ```
/// let scene = vitreous::synthetic::tabletop_cans(20_000, 1);
/// let centre = scene.centroid()?;
/// let mut at_centre = vitreous::IDENTITY;
/// (0..3).for_each(|axis| at_centre[axis][3] = centre[axis]);
/// let can = vitreous::create_cylinder_mesh(100.0, 100.0, 20, 1, true, 1e-6, vitreous::IDENTITY, false)?;
/// let poses = [at_centre];
/// let kept = vitreous::filter_point_cloud_using_mesh_convex_hull(&scene, &[can], Some(&poses), "exclude", 5.0, 1e-9)?;
/// assert!(0 < kept.len() && kept.len() < scene.len());
/// assert!(vitreous::filter_point_cloud_using_mesh_convex_hull(&scene, &[], None, "remove", 0.0, 1e-9).is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn filter_point_cloud_using_mesh_convex_hull(
    point_cloud: &PointCloud,
    meshes: &[TriangleMesh],
    transformations: Option<&[[[f64; 4]; 4]]>,
    mode: &str,
    padding: f64,
    tolerance: f64,
) -> Result<PointCloud> {
    let inside = match mode {
        "include" => true,
        "exclude" => false,
        other => {
            return Err(Error::parameter(
                "mode",
                format!("must be \"exclude\" or \"include\", got {other:?}"),
            ));
        }
    };
    let poses = match transformations {
        None => vec![AffineTransform::identity(); meshes.len()],
        Some(rows) if rows.len() == meshes.len() => rows
            .iter()
            .map(|&rows| AffineTransform::from_rows(rows))
            .collect::<Result<_>>()?,
        Some(rows) => {
            return Err(Error::parameter(
                "transformations",
                format!("has {} matrices for {} meshes", rows.len(), meshes.len()),
            ));
        }
    };
    let hulls = meshes
        .iter()
        .zip(&poses)
        .enumerate()
        .map(|(index, (mesh, pose))| {
            mesh.convex_hull(pose)
                .map_err(|error| Error::parameter("meshes", format!("mesh {index}: {error}")))
        })
        .collect::<Result<Vec<_>>>()?;
    point_cloud.filter_by_hulls(&hulls, inside, padding, tolerance)
}

/// The SDK's `convert_mesh_to_point_cloud`: [`TriangleMesh::sample_points`]
/// with [`MeshSampling`]'s seed [`MeshSampling::SDK_SEED`]. The output has
/// normals always (the triangle's where the mesh has no vertex normals),
/// and colours when the mesh has vertex colours. The SDK's defaults: 1000
/// points, `"uniform"`, factor 1 (which `"poisson_disk"` refuses, as the
/// SDK's server does), no initial cloud, vertex normals interpolated.
///
/// # Errors
/// `sampling_method` other than `"uniform"` or `"poisson_disk"`;
/// `initial_sampling_factor` of 0 (as the SDK's client checks, whatever the
/// method); as [`TriangleMesh::sample_points`].
///
/// ```
/// let ball = vitreous::create_sphere_mesh(vitreous::IDENTITY, 0.01, 20, true)?;
/// let points = vitreous::convert_mesh_to_point_cloud(&ball, 1000, "uniform", 1, None, false)?;
/// assert_eq!(points.len(), 1000);
/// assert!(vitreous::convert_mesh_to_point_cloud(&ball, 1000, "poisson_disk", 1, None, false).is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn convert_mesh_to_point_cloud(
    mesh: &TriangleMesh,
    num_points: usize,
    sampling_method: &str,
    initial_sampling_factor: usize,
    initial_point_cloud: Option<&PointCloud>,
    use_triangle_normal: bool,
) -> Result<PointCloud> {
    if initial_sampling_factor == 0 {
        return Err(Error::parameter("initial_sampling_factor", "must be > 0, got 0"));
    }
    let sampling = MeshSampling::new(num_points)
        .sampling_method(MeshSamplingMethod::from_name(sampling_method)?)
        .initial_sampling_factor(initial_sampling_factor)
        .initial_point_cloud(initial_point_cloud.cloned())
        .use_triangle_normal(use_triangle_normal);
    mesh.sample_points(&sampling)
}

/// The SDK's `filter_mesh_using_cylinder_base_removal`:
/// [`TriangleMesh::remove_base`] (the axis from the surface's principal
/// axes, the base the end with the flatter, larger cap: the rule, which the
/// SDK leaves unstated, is on [`TriangleMesh::cylinder_base`]), then vertex
/// normals recomputed when `compute_vertex_normals`. The SDK's defaults: threshold
/// 0.01, normals computed.
///
/// # Errors
/// As [`TriangleMesh::remove_base`].
///
/// ```
/// let can = vitreous::create_cylinder_mesh(0.01, 0.02, 20, 4, true, 1e-6, vitreous::IDENTITY, false)?;
/// let open = vitreous::filter_mesh_using_cylinder_base_removal(&can, 0.001, true)?;
/// assert!(!open.is_watertight() && open.vertex_normals().is_some());
/// # Ok::<(), vitreous::Error>(())
/// ```
pub fn filter_mesh_using_cylinder_base_removal(
    mesh: &TriangleMesh,
    distance_threshold: f64,
    compute_vertex_normals: bool,
) -> Result<TriangleMesh> {
    let mut open = mesh.remove_base(distance_threshold)?;
    if compute_vertex_normals {
        open.compute_vertex_normals();
    }
    Ok(open)
}
