//! Local shape descriptors: [`Descriptors`](crate::Descriptors), the FPFH that fills them
//! ([`PointCloud::fpfh_features`](crate::PointCloud::fpfh_features)) and the
//! matching that pairs two sets of them ([`FeatureMatching`](crate::FeatureMatching)).

mod descriptor_tree;
pub(crate) mod descriptors;
pub(crate) mod fpfh;
pub(crate) mod matching;
mod pair;
