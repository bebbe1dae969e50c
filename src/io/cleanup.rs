//! The SDK's load-time clean-up: dropping NaN, infinite and duplicated points.

use nalgebra::Point3;

use super::LoadOptions;
use super::duplicates::duplicate_indices;
use crate::cloud::PointCloud;
use crate::kernel::parallel;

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
    let positions = cloud.positions();
    let any_dropped_for_value = (drop_nan || drop_infinite)
        && parallel::map_chunks(positions, |_, c| c.iter().any(dropped_for_value)).contains(&true);
    let duplicates = if options.remove_duplicated_points {
        // NaN never equals anything, so a NaN point is never a duplicate.
        duplicate_indices(positions, |p| {
            !dropped_for_value(p) && !p.iter().any(|v| v.is_nan())
        })
    } else {
        Vec::new()
    };
    if !any_dropped_for_value && duplicates.is_empty() {
        return cloud;
    }
    let mut next_duplicate = duplicates.iter().copied().peekable();
    let keep: Vec<usize> = (0..positions.len())
        .filter(|&index| {
            if next_duplicate.peek() == Some(&index) {
                next_duplicate.next();
                return false;
            }
            !dropped_for_value(&positions[index])
        })
        .collect();
    cloud.gather(&keep)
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
