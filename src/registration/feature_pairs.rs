//! Correspondences from features, the first step of both global
//! registrations: each cloud's FPFH descriptors, matched across.

use nalgebra::Point3;

use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::features::fpfh::Fpfh;
use crate::features::matching::FeatureMatching;
use crate::registration::motion::Motion;

/// The source moved by the initial motion, and its correspondences with the
/// target as `(source_index, target_index)`, ascending by source index.
pub(crate) struct FeaturePairs {
    /// The source cloud after the initial motion.
    pub(crate) moved: PointCloud,
    pub(crate) pairs: Vec<(usize, usize)>,
}

/// The FPFH of the global registrations' four SDK parameters.
pub(crate) fn fpfh_of(
    normal_radius: f64,
    normal_max_neighbors: usize,
    feature_radius: f64,
    feature_max_neighbors: usize,
) -> Fpfh {
    Fpfh::new()
        .normal_radius(normal_radius)
        .normal_max_neighbors(normal_max_neighbors)
        .feature_radius(feature_radius)
        .feature_max_neighbors(feature_max_neighbors)
}

impl FeaturePairs {
    /// Matches the FPFH descriptors of `source` after `initial` with those
    /// of `target`. The descriptors are taken on the moved source, so that
    /// normals estimated towards the origin face the way they would in the
    /// target's frame.
    ///
    /// # Errors
    /// [`Error::Registration`] naming `method` when either cloud has fewer
    /// than 3 points; the errors of [`PointCloud::fpfh_features`] and
    /// [`FeatureMatching::matches`].
    pub(crate) fn new(
        method: &'static str,
        source: &PointCloud,
        target: &PointCloud,
        initial: Motion,
        fpfh: &Fpfh,
        matching: &FeatureMatching,
    ) -> Result<Self> {
        for (name, cloud) in [("source", source), ("target", target)] {
            if cloud.len() < 3 {
                return Err(Error::Registration {
                    method,
                    reason: format!(
                        "the {name} cloud has {} points; at least 3 are needed",
                        cloud.len()
                    ),
                });
            }
        }
        let moved = source.transformed(&initial.affine())?;
        let source_features = moved.fpfh_features(fpfh)?;
        let target_features = target.fpfh_features(fpfh)?;
        let pairs = matching.matches(
            &source_features,
            &target_features,
            Some((moved.positions(), target.positions())),
        )?;
        Ok(FeaturePairs { moved, pairs })
    }

    /// The paired points in f64, source then target, in pair order.
    pub(crate) fn points(&self, target: &PointCloud) -> (Vec<Point3<f64>>, Vec<Point3<f64>>) {
        let source = self.moved.positions();
        let target = target.positions();
        self.pairs
            .iter()
            .map(|&(s, t)| (source[s].cast::<f64>(), target[t].cast::<f64>()))
            .unzip()
    }
}
