//! The SDK's skills under their Python names and argument order, one file a
//! family. Each function checks the SDK parameters, builds the typed values
//! and calls the idiomatic method it names, so there is one kernel per
//! operation.

mod camera;
mod features;
mod geometry;
mod global_registration;
mod grasp;
mod mesh;
mod neighborhoods;
mod oriented;
mod pipeline;
mod plane;
mod registration;

pub use camera::{
    convert_depth_image_to_point_cloud, filter_point_cloud_using_mask,
    filter_point_cloud_using_viewpoint_visibility,
};
pub use features::{extract_point_cloud_features_using_fpfh, match_features_using_kdtree};
pub use geometry::{
    PASS_THROUGH_SDK_DEFAULTS, add_point_clouds, apply_transform_to_point_cloud,
    calculate_axis_aligned_bounding_box, filter_point_cloud_using_bounding_box,
    filter_point_cloud_using_pass_through_filter, filter_point_cloud_using_uniform_downsampling,
    scale_point_cloud, segment_point_cloud_using_color, segment_point_cloud_using_vector_proximity,
};
pub use global_registration::{
    register_point_clouds_using_fast_global_registration, register_point_clouds_using_teaserplusplus,
};
pub use grasp::{AntipodalGrasps, generate_grasps_using_antipodal_sampler};
pub use mesh::{
    IDENTITY, SDK_POISSON_DENSITY_TRIM, convert_mesh_to_point_cloud, create_cylinder_mesh, create_plane_mesh,
    create_sphere_mesh, create_torus_mesh, filter_mesh_using_cylinder_base_removal,
    filter_point_cloud_using_mesh_convex_hull, reconstruct_mesh_using_convex_hull,
    reconstruct_mesh_using_poisson,
};
pub use neighborhoods::{
    cluster_point_cloud_based_on_density_jump, cluster_point_cloud_using_dbscan,
    estimate_principal_axis_within_radius, filter_point_cloud_using_radius_outlier_removal,
    subtract_point_clouds,
};
pub use oriented::{
    calculate_oriented_bounding_box, estimate_principal_axes, filter_point_cloud_using_oriented_bounding_box,
};
pub use pipeline::{
    filter_point_cloud_using_statistical_outlier_removal, filter_point_cloud_using_voxel_downsampling,
};
pub use plane::{
    calculate_plane_normal, calculate_point_cloud_centroid,
    filter_point_cloud_using_plane_defined_by_point_normal_proximity,
    filter_point_cloud_using_plane_proximity, filter_point_cloud_using_plane_splitting,
    project_point_cloud_to_plane, project_point_cloud_to_plane_defined_by_point_normal,
    segment_point_cloud_using_plane,
};
pub use registration::{
    register_point_clouds_using_centroid_translation,
    register_point_clouds_using_cuboid_translation_sampler_icp,
    register_point_clouds_using_point_to_plane_icp, register_point_clouds_using_point_to_point_icp,
    register_point_clouds_using_rotation_sampler_icp,
};
