//! # vitreous
//!
//! Point-cloud processing for robotics perception, in pure Rust: the skills of
//! the Telekinesis `vitreous` Python SDK under the same names and argument
//! order, run locally, in parallel, with no cap on the number of points.
//! Every skill is an idiomatic method (on [`PointCloud`] or a type of its
//! own) and, under its SDK name, a free function that checks the SDK's
//! parameters and calls that method.
//!
//! ```
//! use vitreous::{OutlierRemoval, PlaneSegmentation, synthetic};
//!
//! let scan = synthetic::tabletop_cans(20_000, 1);
//! let clean = scan.remove_statistical_outliers(&OutlierRemoval::new(20, 2.0))?;
//! let table = clean.segment_plane(&PlaneSegmentation::new(4.0).confidence(0.999))?;
//! let flat = clean.project_onto_plane(&table.plane, None)?;
//! assert_eq!(flat.len(), clean.len());
//!
//! // The SDK's name and argument order for the same segmentation:
//! let (inliers, [a, b, c, d]) = vitreous::segment_point_cloud_using_plane(&clean, 4.0, 3, 1000, false)?;
//! assert!(inliers.len() > clean.len() / 3 && (a * a + b * b + c * c - 1.0).abs() < 1e-9 && d.is_finite());
//! # Ok::<(), vitreous::Error>(())
//! ```
//!
//! ## The skills by category
//!
//! | category | SDK name | idiomatic |
//! |---|---|---|
//! | plane | [`project_point_cloud_to_plane_defined_by_point_normal`], [`project_point_cloud_to_plane`] | [`PointCloud::project_onto_plane`], [`PointCloud::into_projected_onto_plane`] with [`Plane`] and [`WhiteNoise`] |
//! | plane | [`filter_point_cloud_using_plane_proximity`], [`filter_point_cloud_using_plane_defined_by_point_normal_proximity`] | [`PointCloud::filter_by_plane_distance`], [`PointCloud::plane_distance_indices`] |
//! | plane | [`filter_point_cloud_using_plane_splitting`] | [`PointCloud::filter_by_plane_side`], [`PointCloud::plane_side_indices`] |
//! | plane | [`segment_point_cloud_using_plane`] | [`PointCloud::segment_plane`] with [`PlaneSegmentation`], giving a [`PlaneFit`] |
//! | plane | [`calculate_plane_normal`] | [`Plane::normal`] |
//! | cloud | [`calculate_point_cloud_centroid`] | [`PointCloud::centroid`] |
//! | transforms | [`apply_transform_to_point_cloud`] | [`PointCloud::transformed`], [`PointCloud::transform_in_place`] with [`AffineTransform`] |
//! | transforms | [`scale_point_cloud`] | [`PointCloud::scaled`] |
//! | cloud | [`add_point_clouds`] | [`PointCloud::concatenated`], saying which [`DroppedAttributes`] |
//! | boxes | [`calculate_axis_aligned_bounding_box`] | [`PointCloud::axis_aligned_bounding_box`], giving an [`Aabb`] |
//! | boxes | [`calculate_oriented_bounding_box`] | [`PointCloud::oriented_bounding_box`] with [`OrientedBoxFit`], giving an [`Obb`] |
//! | axes | [`estimate_principal_axes`] | [`PointCloud::principal_axes`] with [`PrincipalAxesMethod`] |
//! | hull | (no SDK name: inside its box, visibility and mesh skills) | [`PointCloud::convex_hull`], giving a [`ConvexHull`] |
//! | crops | [`filter_point_cloud_using_oriented_bounding_box`] | [`PointCloud::filter_by_oriented_box`], [`PointCloud::oriented_box_indices`] |
//! | crops | [`filter_point_cloud_using_bounding_box`], [`filter_point_cloud_using_pass_through_filter`] | [`PointCloud::filter_by_box`], [`PointCloud::box_indices`] |
//! | cameras | [`convert_depth_image_to_point_cloud`] | [`DepthImage::to_point_cloud`], [`DepthImage::to_point_cloud_with_pixels`] with [`PinholeIntrinsics`]; 16-bit PNG by [`DepthImage::read_png`], [`DepthImage::write_png`] |
//! | visibility | [`filter_point_cloud_using_viewpoint_visibility`] | [`PointCloud::filter_by_visibility`], [`PointCloud::visible_indices`] |
//! | crops | [`filter_point_cloud_using_mask`] | [`PointCloud::filter_by_mask`], [`PointCloud::mask_indices`] with [`ImageMask`] |
//! | downsampling | [`filter_point_cloud_using_uniform_downsampling`] | [`PointCloud::every_nth`] |
//! | segmentation | [`segment_point_cloud_using_color`] | [`PointCloud::filter_by_color`], [`PointCloud::color_indices`] |
//! | segmentation | [`segment_point_cloud_using_vector_proximity`] | [`PointCloud::filter_by_line_distance`], [`PointCloud::line_distance_indices`] with [`Line`] |
//! | downsampling | [`filter_point_cloud_using_voxel_downsampling`] | [`PointCloud::voxel_downsample`] |
//! | neighbourhoods | (no SDK name: inside its feature and registration skills) | [`NeighborIndex`]: k nearest ([`NeighborIndex::k_nearest`], [`NeighborIndex::k_nearest_of_each`]), radius and hybrid ([`NeighborIndex::within_radius`], [`NeighborIndex::within_radius_of_each`]) |
//! | clusters | [`cluster_point_cloud_using_dbscan`] | [`PointCloud::dbscan_labels`], [`PointCloud::dbscan_clusters`] with [`Dbscan`] |
//! | clusters | [`cluster_point_cloud_based_on_density_jump`] | [`PointCloud::split_at_density_jump`], [`PointCloud::density_jump_split`] with [`DensityJump`] |
//! | features | [`extract_point_cloud_features_using_fpfh`] | [`PointCloud::fpfh_features`] with [`Fpfh`], giving [`Descriptors`] |
//! | features | [`match_features_using_kdtree`] | [`FeatureMatching::matches`] |
//! | normals | (no SDK name: inside its feature and registration skills) | [`PointCloud::estimate_normals`], [`PointCloud::normal_estimates`] with [`NormalEstimation`] and [`NormalOrientation`] |
//! | outliers | [`filter_point_cloud_using_radius_outlier_removal`] | [`PointCloud::remove_radius_outliers`], [`PointCloud::radius_inlier_indices`] with [`RadiusOutlierRemoval`] |
//! | clouds | [`subtract_point_clouds`] | [`PointCloud::subtracted`], [`PointCloud::indices_away_from`] |
//! | axes | [`estimate_principal_axis_within_radius`] | [`PointCloud::principal_axis_within_radius`] |
//! | outliers | [`filter_point_cloud_using_statistical_outlier_removal`] | [`PointCloud::remove_statistical_outliers`], [`PointCloud::statistical_inlier_indices`] with [`OutlierRemoval`] |
//! | registration | [`register_point_clouds_using_centroid_translation`] | [`PointCloud::centroid_translation_to`], giving a [`Motion`] |
//! | registration | [`register_point_clouds_using_point_to_point_icp`] | [`PointCloud::register_point_to_point`] with [`PointToPointIcp`], giving a [`Registration`] |
//! | registration | [`register_point_clouds_using_point_to_plane_icp`] | [`PointCloud::register_point_to_plane`] with [`PointToPlaneIcp`] and [`RobustKernel`] |
//! | registration | [`register_point_clouds_using_rotation_sampler_icp`] | [`PointCloud::register_by_rotation_sampling`] with [`RotationSampling`] |
//! | registration | [`register_point_clouds_using_cuboid_translation_sampler_icp`] | [`PointCloud::register_by_translation_sampling`] with [`TranslationSampling`] |
//! | registration | [`register_point_clouds_using_fast_global_registration`] | [`PointCloud::register_fast_global`] with [`FastGlobalRegistration`] |
//! | registration | [`register_point_clouds_using_teaserplusplus`] | [`PointCloud::register_teaser`] with [`TeaserPlusPlus`], giving a [`TeaserRegistration`]; [`TeaserPlusPlus::solve`] on given correspondences |
//! | meshes | [`create_cylinder_mesh`], [`create_plane_mesh`], [`create_sphere_mesh`], [`create_torus_mesh`] | [`TriangleMesh::cylinder`], [`TriangleMesh::cuboid`], [`TriangleMesh::sphere`], [`TriangleMesh::torus`], then [`TriangleMesh::transformed`] and [`TriangleMesh::compute_vertex_normals`] |
//! | meshes | [`convert_mesh_to_point_cloud`] | [`TriangleMesh::sample_points`] with [`MeshSampling`] and [`MeshSamplingMethod`] |
//! | meshes | [`filter_mesh_using_cylinder_base_removal`] | [`TriangleMesh::remove_base`] |
//! | meshes | [`reconstruct_mesh_using_convex_hull`] | [`PointCloud::convex_hull`], then [`ConvexHull::to_mesh`] |
//! | meshes | [`generate_grasps_using_antipodal_sampler`] | [`TriangleMesh::antipodal_grasps`] with [`AntipodalSampling`], giving [`Grasp`]s |
//! | meshes | [`reconstruct_mesh_using_poisson`] | [`PointCloud::poisson_surface`] with [`PoissonSurface`] |
//! | meshes | [`filter_point_cloud_using_mesh_convex_hull`] | [`TriangleMesh::convex_hull`], then [`PointCloud::filter_by_hulls`], [`PointCloud::hull_indices`] |
//! | files | `io.load_point_cloud`: [`io::load_point_cloud`], [`io::load_point_cloud_with_options`] | [`io::read_point_cloud`] (any `Read`), [`io::parse_point_cloud`] (bytes), with [`io::LoadOptions`] |
//! | files | (meshes) | [`io::load_mesh`], [`io::save_mesh`], [`io::read_mesh`], [`io::write_mesh`], [`io::parse_mesh`] |
//! | files | `io.save_point_cloud`: [`io::save_point_cloud`], [`io::save_point_cloud_with_options`] | [`io::write_point_cloud`] (any `Write`), with [`io::PlyFormat`] |
//!
//! Building blocks: [`PointCloud`] (positions, optional normals and colours,
//! always of one length), [`Plane`] (always a unit normal),
//! [`Partition`] (both sides of a filter), [`TriangleMesh`] (checked
//! triangles, area, volume, closedness), [`Error`] and [`Result`],
//! [`synthetic`] (the seeded scenes of the examples, tests and benches).
//!
//! ## Conventions
//!
//! - **Parameters**: options types take their required values in `new` and
//!   the rest by setters named as their public fields, which carry the SDK's
//!   parameter names; values are checked when the skill runs, and a bad one
//!   is an [`Error::InvalidParameter`] naming the SDK parameter.
//! - **Index forms** return the ascending indices of the kept points;
//!   [`Partition::from_kept`] gives both sides.
//! - **Units** are the cloud's own: thresholds, points and noise are in the
//!   same units.
//! - **Planes** are normalised on construction: `[a, b, c, d]` is divided by
//!   `|(a, b, c)|` and a point-normal plane takes the unit normal, so scaling
//!   the coefficients by any `k != 0` changes nothing (except, for splitting,
//!   which side is positive when `k < 0`). A zero, near-zero
//!   (< [`Plane::MIN_NORMAL_LENGTH`]) or non-finite normal is an error.
//! - **Numerics**: distances, projections, sums and fits are computed in f64
//!   from the f32 positions and rounded once to f32.
//! - **Proximity** is inclusive on both sides: `|n · p + d| <= distance_threshold`.
//!   **Splitting** keeps `n · p + d >= 0` (plane included) for the positive
//!   side and `< 0` for the other.
//! - **Attributes**: filters keep input order and carry normals and colours
//!   (the SDK drops them). Projection keeps colours and sets normals, where
//!   present, to the plane's unit normal.
//! - **NaN policy**: a cloud with a NaN or infinite position is rejected with
//!   [`Error::NonFinitePoint`] naming the first such index, found in the same
//!   pass as the work. An empty cloud gives an empty result; the centroid of
//!   an empty cloud is an error. Loading drops non-finite points by default.
//! - **Determinism**: work is split into fixed-size chunks, never by thread
//!   count, so results are the same bytes with one thread, many, or the
//!   `rayon` feature off. Seeded noise ([`WhiteNoise`]) draws chunk *k* from
//!   ChaCha8 stream *k*; the SDK-named projections draw a fresh seed per call,
//!   as the SDK does.
//! - **Hostile files**: a malformed PLY file is an [`Error::Ply`] whose
//!   [`io::PlyError`] says what kind of fault and where, never a panic and
//!   never an allocation the file's bytes cannot back.
//!
//! ## Interop
//! [`PointCloud::positions_flat`] (and `normals_flat`, `colors_flat`) view
//! the attributes as flat slices of length 3N without copying; `From`
//! converts between a `PointCloud` and a `Vec<[f32; 3]>` reusing the buffer.
//!
//! ## Features
//! - `rayon` (default): run the kernels on rayon's thread pool (or on the
//!   caller's pool when called inside `ThreadPool::install`). Without it
//!   everything runs serially with identical output.
//! - `render`: the `render` module draws before/after pictures of a skill as PNG.
//! - `rerun`: the `rerun_log` module logs a skill's input (with its plane) and
//!   output to the Rerun viewer in two views, with the official `rerun` SDK
//!   (which needs Rust 1.95; the default features need 1.93).
//! - `serde`: `Serialize` and `Deserialize` for [`PointCloud`] and [`Plane`];
//!   deserialising checks the same invariants as the constructors.

#![deny(unsafe_code)]
#![deny(missing_docs)]

mod boxes;
mod camera;
mod check;
mod cloud;
mod cluster;
mod error;
mod features;
mod hull;
pub mod io;
mod kernel;
mod mesh;
mod neighbors;
mod noise;
mod normals;
mod outliers;
mod plane;
mod registration;
mod sdk;
mod segment;
pub mod synthetic;
mod transform;
#[cfg(any(feature = "render", feature = "rerun"))]
mod view;
mod voxel;

#[cfg(feature = "render")]
pub use view::render;
#[cfg(feature = "rerun")]
pub use view::rerun_log;

pub use boxes::{Aabb, Obb, OrientedBoxFit, PrincipalAxesMethod};
pub use camera::{DepthImage, ImageMask, PinholeIntrinsics};
pub use cloud::{CloudParts, DroppedAttributes, Partition, PointCloud};
pub use cluster::dbscan::Dbscan;
pub use cluster::density_jump::{DensityJump, DensityJumpSplit};
pub use error::{Error, Result};
pub use features::descriptors::Descriptors;
pub use features::fpfh::Fpfh;
pub use features::matching::{DescribedPoints, FeatureMatching};
pub use hull::ConvexHull;
pub use mesh::TriangleMesh;
pub use mesh::grasp::{AntipodalSampling, Grasp};
pub use mesh::poisson::{MAX_POISSON_DEPTH, PoissonSurface};
pub use mesh::sampling::{MeshSampling, MeshSamplingMethod};
pub use neighbors::index::NeighborIndex;
pub use neighbors::lists::{Neighbor, NeighborLists, QuerySelf};
pub use noise::WhiteNoise;
pub use normals::{NormalEstimates, NormalEstimation, NormalOrientation};
pub use outliers::{OutlierRemoval, RadiusOutlierRemoval};
pub use plane::{Plane, PlaneFit, PlaneSegmentation};
pub use registration::Registration;
pub use registration::fgr::FastGlobalRegistration;
pub use registration::icp::PointToPointIcp;
pub use registration::motion::Motion;
pub use registration::plane_icp::{PointToPlaneIcp, RobustKernel};
pub use registration::sampling::{RotationSampling, TranslationSampling};
pub use registration::teaser::{
    CorrespondenceFit, MAX_TEASER_CORRESPONDENCES, TeaserPlusPlus, TeaserRegistration,
};
pub use sdk::{
    AntipodalGrasps, IDENTITY, PASS_THROUGH_SDK_DEFAULTS, SDK_POISSON_DENSITY_TRIM, add_point_clouds,
    apply_transform_to_point_cloud, calculate_axis_aligned_bounding_box, calculate_oriented_bounding_box,
    calculate_plane_normal, calculate_point_cloud_centroid, cluster_point_cloud_based_on_density_jump,
    cluster_point_cloud_using_dbscan, convert_depth_image_to_point_cloud, convert_mesh_to_point_cloud,
    create_cylinder_mesh, create_plane_mesh, create_sphere_mesh, create_torus_mesh, estimate_principal_axes,
    estimate_principal_axis_within_radius, extract_point_cloud_features_using_fpfh,
    filter_mesh_using_cylinder_base_removal, filter_point_cloud_using_bounding_box,
    filter_point_cloud_using_mask, filter_point_cloud_using_mesh_convex_hull,
    filter_point_cloud_using_oriented_bounding_box, filter_point_cloud_using_pass_through_filter,
    filter_point_cloud_using_plane_defined_by_point_normal_proximity,
    filter_point_cloud_using_plane_proximity, filter_point_cloud_using_plane_splitting,
    filter_point_cloud_using_radius_outlier_removal, filter_point_cloud_using_statistical_outlier_removal,
    filter_point_cloud_using_uniform_downsampling, filter_point_cloud_using_viewpoint_visibility,
    filter_point_cloud_using_voxel_downsampling, generate_grasps_using_antipodal_sampler,
    match_features_using_kdtree, project_point_cloud_to_plane,
    project_point_cloud_to_plane_defined_by_point_normal, reconstruct_mesh_using_convex_hull,
    reconstruct_mesh_using_poisson, register_point_clouds_using_centroid_translation,
    register_point_clouds_using_cuboid_translation_sampler_icp,
    register_point_clouds_using_fast_global_registration, register_point_clouds_using_point_to_plane_icp,
    register_point_clouds_using_point_to_point_icp, register_point_clouds_using_rotation_sampler_icp,
    register_point_clouds_using_teaserplusplus, scale_point_cloud, segment_point_cloud_using_color,
    segment_point_cloud_using_plane, segment_point_cloud_using_vector_proximity, subtract_point_clouds,
};
pub use segment::Line;
pub use transform::AffineTransform;
