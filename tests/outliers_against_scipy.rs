//! Statistical outlier removal against scipy's k-d tree on the real scans in
//! `../shared/data/real/` (where, at 1M points, PCL and scipy agree).
//! `.ci/run` installs scipy, so under CI this test must run; elsewhere it
//! skips with a message when Python or scipy is missing.

mod common;

use vitreous::{OutlierRemoval, Partition, PointCloud};

fn scipy_available() -> bool {
    common::python_has("scipy.spatial, numpy")
}

/// scipy's mean distance of every point and its limit, for `cloud`.
fn scipy_means(cloud: &PointCloud, k: usize, ratio: f64) -> (Vec<f64>, f64) {
    let dir = tempfile::tempdir().unwrap();
    let points = dir.path().join("points.f32");
    let means = dir.path().join("means.f64");
    common::write_positions_f32(cloud, &points);
    let (k, ratio) = (k.to_string(), ratio.to_string());
    let printed = common::run_python_script(
        "scipy_outliers.py",
        &[points.as_os_str(), k.as_ref(), ratio.as_ref(), means.as_os_str()],
    );
    let limit: f64 = printed.trim().parse().unwrap();
    let means = std::fs::read(&means)
        .unwrap()
        .chunks_exact(8)
        .map(|bytes| f64::from_le_bytes(bytes.try_into().unwrap()))
        .collect();
    (means, limit)
}

/// Checks that vitreous keeps exactly the points scipy keeps, but for points
/// whose scipy mean is within 1e-5 of the limit (f32 against f64 distances).
fn assert_kept_as_scipy(name: &str, cloud: &PointCloud, k: usize, ratio: f64) {
    let split = Partition::from_kept(
        cloud
            .statistical_inlier_indices(&OutlierRemoval::new(k, ratio))
            .unwrap(),
        cloud.len(),
    );
    let (means, limit) = scipy_means(cloud, k, ratio);
    let mut kept = vec![false; cloud.len()];
    for &index in &split.kept {
        kept[index] = true;
    }
    let mut borderline = 0;
    for (index, &mean) in means.iter().enumerate() {
        if (mean - limit).abs() <= 1e-5 * limit {
            borderline += 1;
            continue;
        }
        assert_eq!(
            kept[index],
            mean <= limit,
            "{name}, k {k}: point {index} (scipy mean {mean}, limit {limit})"
        );
    }
    assert!(
        borderline * 1000 <= cloud.len(),
        "{name}: {borderline} points at the limit"
    );
    assert!(!split.removed.is_empty(), "{name}: outliers at ratio {ratio}");
}

#[test]
fn kept_sets_match_scipy_on_real_scans() {
    if !scipy_available() {
        return;
    }
    let scans = [
        "open3d/frag_115.ply",
        "stanford_bunny/bun000.ply",
        "lidar/small_gicp_source.ply",
    ];
    for scan in scans {
        let Some(path) = common::shared_data(&format!("real/{scan}")) else {
            return;
        };
        let cloud = vitreous::io::load_point_cloud(&path).unwrap();
        for (k, ratio) in [(20, 2.0), (8, 1.0)] {
            assert_kept_as_scipy(scan, &cloud, k, ratio);
        }
    }
}

#[test]
fn kept_set_matches_scipy_at_a_million_points() {
    if !scipy_available() {
        return;
    }
    let scene = vitreous::synthetic::tabletop_cans(1_000_000, 2);
    assert_kept_as_scipy("tabletop scene", &scene, 20, 2.0);
}
