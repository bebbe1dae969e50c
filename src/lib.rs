//! # vitreous
//!
//! Point-cloud processing for robotics perception, in pure Rust: the skills of
//! the Telekinesis `vitreous` Python SDK under the same names and argument
//! order, run locally, in parallel, with no cap on the number of points.
//!
//! ## Quick start
//!
//! ```
//! use nalgebra::Point3;
//! use vitreous::{PointCloud, filter_point_cloud_using_plane_proximity,
//!                project_point_cloud_to_plane_defined_by_point_normal};
//!
//! let cloud = PointCloud::new(vec![
//!     Point3::new(0.0, 0.0, 0.2),
//!     Point3::new(1.0, 0.0, 3.0),
//! ]);
//! let flat = project_point_cloud_to_plane_defined_by_point_normal(
//!     &cloud, [0.0, 0.0, 0.0], [0.0, 0.0, 1.0], false, 0.0)?;
//! assert!(flat.positions().iter().all(|p| p.z == 0.0));
//!
//! let near_floor = filter_point_cloud_using_plane_proximity(&cloud, [0.0, 0.0, 1.0, 0.0], 0.5)?;
//! assert_eq!(near_floor.len(), 1);
//! # Ok::<(), vitreous::Error>(())
//! ```
//!
//! ## Python name → Rust name
//!
//! | Python SDK | vitreous free function | idiomatic method |
//! |---|---|---|
//! | `project_point_cloud_to_plane_defined_by_point_normal` | [`project_point_cloud_to_plane_defined_by_point_normal`] | [`PointCloud::project_onto_plane`] with [`Plane::from_point_normal`] |
//! | `project_point_cloud_to_plane` | [`project_point_cloud_to_plane`] | [`PointCloud::project_onto_plane`] with [`Plane::from_coefficients`] |
//! | `filter_point_cloud_using_plane_proximity` | [`filter_point_cloud_using_plane_proximity`] | [`PointCloud::filter_by_plane_distance`], [`PointCloud::plane_distance_indices`] |
//! | `filter_point_cloud_using_plane_defined_by_point_normal_proximity` | [`filter_point_cloud_using_plane_defined_by_point_normal_proximity`] | [`PointCloud::filter_by_plane_distance`] |
//! | `filter_point_cloud_using_plane_splitting` | [`filter_point_cloud_using_plane_splitting`] | [`PointCloud::filter_by_plane_side`], [`PointCloud::plane_side_indices`] |
//! | `calculate_plane_normal` | [`calculate_plane_normal`] | [`Plane::normal`] |
//! | `calculate_point_cloud_centroid` | [`calculate_point_cloud_centroid`] | [`PointCloud::centroid`] |
//! | `segment_point_cloud_using_plane` | [`segment_point_cloud_using_plane`] | [`PointCloud::segment_plane`] with [`PlaneSegmentation`] |
//! | `filter_point_cloud_using_voxel_downsampling` | [`filter_point_cloud_using_voxel_downsampling`] | [`PointCloud::voxel_downsample`] |
//! | `filter_point_cloud_using_statistical_outlier_removal` | [`filter_point_cloud_using_statistical_outlier_removal`] | [`PointCloud::remove_statistical_outliers`], [`PointCloud::statistical_inlier_indices`] |
//! | `io.load_point_cloud` | [`io::load_point_cloud`], [`io::load_point_cloud_with_options`] | [`io::read_point_cloud`] for any reader |
//! | `io.save_point_cloud` | [`io::save_point_cloud`], [`io::save_point_cloud_with_options`] | [`io::write_point_cloud`] for any writer |
//!
//! ## Semantics
//!
//! - **Units**: whatever the cloud is in; thresholds, points and noise are in
//!   the same units.
//! - **Planes** are normalised on construction: `[a, b, c, d]` is divided by
//!   `|(a, b, c)|` and a point-normal plane takes the unit normal, so scaling
//!   the coefficients by any `k != 0` changes nothing (except, for splitting,
//!   which side is positive when `k < 0`). A zero, near-zero
//!   (< [`plane::MIN_NORMAL_LENGTH`]) or non-finite normal is an error.
//! - **Numerics**: distances and projections are computed in f64 from the f32
//!   positions and rounded once to f32.
//! - **Proximity** is inclusive on both sides: `|n · p + d| <= distance_threshold`.
//!   **Splitting** keeps `n · p + d >= 0` (plane included) for the positive
//!   side and `< 0` for the other.
//! - **Attributes**: filters keep input order and carry normals and colours
//!   (the SDK drops them). Projection keeps colours and sets normals, where
//!   present, to the plane's unit normal.
//! - **NaN policy**: a cloud with a NaN or infinite position is rejected with
//!   [`Error::NonFinitePoint`] naming the first such index, found in the same
//!   pass as the work. An empty cloud gives an empty result; the centroid of
//!   an empty cloud is an error.
//! - **Determinism**: work is split into fixed-size chunks, never by thread
//!   count, so results are the same bytes with one thread, many, or the
//!   `rayon` feature off. Seeded noise ([`WhiteNoise`]) draws chunk *k* from
//!   ChaCha8 stream *k*; the SDK-named projections draw a fresh seed per call,
//!   as the SDK does.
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
//!   output to the Rerun viewer in two views, with the official `rerun` SDK.
//! - `serde`: `Serialize` and `Deserialize` for [`PointCloud`] and [`Plane`];
//!   deserialising checks the same invariants as the constructors.

#![deny(unsafe_code)]
#![deny(missing_docs)]

mod check;
mod cloud;
mod error;
pub mod io;
mod kernel;
mod neighbors;
mod noise;
mod outliers;
mod plane;
mod sdk;
pub mod synthetic;
#[cfg(any(feature = "render", feature = "rerun"))]
mod view;
mod voxel;

#[cfg(feature = "render")]
pub use view::render;
#[cfg(feature = "rerun")]
pub use view::rerun_log;

pub use cloud::{CloudParts, Partition, PointCloud};
pub use error::{Error, Result};
pub use noise::WhiteNoise;
pub use outliers::OutlierRemoval;
pub use plane::{Plane, PlaneFit, PlaneSegmentation};
pub use sdk::{
    calculate_plane_normal, calculate_point_cloud_centroid,
    filter_point_cloud_using_plane_defined_by_point_normal_proximity,
    filter_point_cloud_using_plane_proximity, filter_point_cloud_using_plane_splitting,
    filter_point_cloud_using_statistical_outlier_removal, filter_point_cloud_using_voxel_downsampling,
    project_point_cloud_to_plane, project_point_cloud_to_plane_defined_by_point_normal,
    segment_point_cloud_using_plane,
};
