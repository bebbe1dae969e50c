//! Local shape descriptors: [`Descriptors`] and the FPFH that fills them
//! ([`PointCloud::fpfh_features`](crate::PointCloud::fpfh_features)).

pub(crate) mod descriptors;
pub(crate) mod fpfh;
mod pair;
