//! DBSCAN against scikit-learn's on the real scans in `../shared/data/real/`:
//! the same core points and noise, and the same partition of the core points
//! into clusters (scikit-learn numbers clusters in its scan order and gives
//! a border point to whichever cluster reached it first, so only the
//! partition is compared, and border points by whether they are noise).
//! Points whose neighbour count could differ between f32 and f64 distances
//! are left out, and must be few. `.ci/run` installs scikit-learn, so under
//! CI this test must run; elsewhere it skips when Python or it is missing.

use std::collections::HashMap;

mod common;

use vitreous::{Dbscan, PointCloud};

/// scikit-learn's (label, core, own count in doubt, noise in doubt) for
/// every point of `cloud`.
fn sklearn_dbscan(cloud: &PointCloud, eps: f64, min_samples: usize) -> Vec<[i32; 4]> {
    let dir = tempfile::tempdir().unwrap();
    let points = dir.path().join("points.f32");
    let answers = dir.path().join("answers.i32");
    common::write_positions_f32(cloud, &points);
    let (eps, min_samples) = (eps.to_string(), min_samples.to_string());
    common::run_python_script(
        "sklearn_dbscan.py",
        &[
            points.as_os_str(),
            eps.as_ref(),
            min_samples.as_ref(),
            answers.as_os_str(),
        ],
    );
    std::fs::read(&answers)
        .unwrap()
        .chunks_exact(16)
        .map(|bytes| [0, 1, 2, 3].map(|i| i32::from_le_bytes(bytes[4 * i..4 * i + 4].try_into().unwrap())))
        .collect()
}

fn assert_as_sklearn(name: &str, cloud: &PointCloud, eps: f64, min_samples: usize, clusters: usize) {
    let labels = cloud.dbscan_labels(&Dbscan::new(eps, min_samples)).unwrap();
    let reference = sklearn_dbscan(cloud, eps, min_samples);
    let core = cloud_core(cloud, eps, min_samples);
    let mut doubtful = 0;
    let mut ours_to_theirs: HashMap<usize, i32> = HashMap::new();
    let mut theirs_to_ours: HashMap<i32, usize> = HashMap::new();
    for (point, (&label, &[their_label, their_core, count_doubt, noise_doubt])) in
        labels.iter().zip(&reference).enumerate()
    {
        if noise_doubt == 0 {
            assert_eq!(label.is_none(), their_label == -1, "{name}: point {point} noise");
        }
        if count_doubt == 1 {
            doubtful += 1;
            continue;
        }
        assert_eq!(core[point], their_core == 1, "{name}: point {point} core");
        if let (Some(ours), true) = (label, core[point]) {
            assert_eq!(
                *ours_to_theirs.entry(ours).or_insert(their_label),
                their_label,
                "{name}: {point}"
            );
            assert_eq!(
                *theirs_to_ours.entry(their_label).or_insert(ours),
                ours,
                "{name}: {point}"
            );
        }
    }
    assert!(
        doubtful * 100 <= cloud.len(),
        "{name}: {doubtful} points in doubt"
    );
    assert!(
        ours_to_theirs.len() >= clusters,
        "{name}: at least {clusters} clusters"
    );
}

/// Which points are core, by the index's own radius counts.
fn cloud_core(cloud: &PointCloud, eps: f64, min_samples: usize) -> Vec<bool> {
    let index = vitreous::NeighborIndex::new(cloud).unwrap();
    let lists = index
        .within_radius_of_each(eps, None, vitreous::QuerySelf::Included)
        .unwrap();
    (0..cloud.len())
        .map(|i| lists.of(i).len() >= min_samples)
        .collect()
}

#[test]
fn clusters_match_scikit_learn_on_real_scans() {
    if !common::python_has("sklearn.cluster, scipy.spatial, numpy") {
        return;
    }
    // (scan, eps, min_samples, clusters at least): the fragment is one
    // connected surface at any radius that joins its rows.
    let scans = [
        ("open3d/frag_115.ply", 0.013, 10, 1),
        ("lidar/small_gicp_source.ply", 0.37, 10, 20),
        ("stanford_bunny/bun000.ply", 0.0012, 10, 10),
    ];
    for (scan, eps, min_samples, clusters) in scans {
        let Some(path) = common::shared_data(&format!("real/{scan}")) else {
            return;
        };
        let cloud = vitreous::io::load_point_cloud(&path).unwrap();
        assert_as_sklearn(scan, &cloud, eps, min_samples, clusters);
    }
}
