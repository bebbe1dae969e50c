//! The SDK's load-time clean-up: dropping NaN, infinite and duplicated points.

use std::collections::HashSet;

use nalgebra::Point3;

use super::LoadOptions;
use crate::cloud::PointCloud;

/// Applies `options` to a freshly read cloud, keeping file order and, among
/// exact duplicates, the first occurrence. Returns the cloud untouched (no
/// copy) when nothing is to be dropped.
pub(crate) fn clean(cloud: PointCloud, options: &LoadOptions) -> PointCloud {
    let drop_nan = options.remove_nan_points;
    let drop_infinite = options.remove_infinite_points;
    let dropped_for_value = |p: &Point3<f32>| {
        let coordinates = [p.x, p.y, p.z];
        (drop_nan && coordinates.iter().any(|v| v.is_nan()))
            || (drop_infinite && coordinates.iter().any(|v| v.is_infinite()))
    };
    let mut seen = HashSet::with_capacity_and_hasher(
        if options.remove_duplicated_points {
            cloud.len()
        } else {
            0
        },
        foldhash::fast::FixedState::default(),
    );
    let keep: Vec<usize> = cloud
        .positions()
        .iter()
        .enumerate()
        .filter(|(_, p)| {
            if dropped_for_value(p) {
                return false;
            }
            // NaN never equals anything, so a NaN point is never a duplicate.
            !options.remove_duplicated_points || p.iter().any(|v| v.is_nan()) || seen.insert(key(p))
        })
        .map(|(index, _)| index)
        .collect();
    if keep.len() == cloud.len() {
        cloud
    } else {
        cloud.gather(&keep)
    }
}

/// The bit pattern of a position, with -0.0 and 0.0 made equal.
fn key(point: &Point3<f32>) -> [u32; 3] {
    [point.x, point.y, point.z].map(|v| (v + 0.0).to_bits())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options(nan: bool, infinite: bool, duplicated: bool) -> LoadOptions {
        LoadOptions {
            remove_nan_points: nan,
            remove_infinite_points: infinite,
            remove_duplicated_points: duplicated,
        }
    }

    #[test]
    fn drops_what_is_asked_and_keeps_file_order() {
        let p = |x: f32| Point3::new(x, 0.0, 0.0);
        let cloud = PointCloud::new(vec![
            p(3.0),
            p(f32::NAN),
            p(1.0),
            p(3.0),
            p(f32::INFINITY),
            p(-0.0),
            p(0.0),
        ])
        .with_colors((0..7).map(|i| [i, 0, 0]).collect())
        .unwrap();
        let all = clean(cloud.clone(), &options(true, true, true));
        assert_eq!(all.colors().unwrap(), &[[0, 0, 0], [2, 0, 0], [5, 0, 0]]);
        let untouched = clean(cloud.clone(), &options(false, false, false));
        assert_eq!(
            format!("{untouched:?}"),
            format!("{cloud:?}"),
            "NaN != NaN, so compare the text"
        );
        let keep_nan = clean(cloud.clone(), &options(false, true, true));
        assert_eq!(keep_nan.len(), 4);
        assert!(keep_nan.positions()[1].x.is_nan());
    }
}
