//! Registration on known truth: every real scan of `../shared/data/real/`
//! and every shipped sample scene, registered to a copy of itself moved by
//! a known rigid motion (5 to 30 degrees, 5 to 20% of the extent), with
//! noise of 0.5% of the extent, 30% cropped away and 10% outliers (see
//! `common/registration_cases.rs`). From a start within ICP's basin (3
//! degrees and 2% of the extent off the truth), point-to-point and
//! point-to-plane ICP, coarse to fine, must recover the rotation within 0.5
//! degree (1 degree for point-to-plane on the lidar sweeps, whose noise
//! leaves no reliable local planes) and the translation within 1% of the
//! extent.

#[path = "common/registration_cases.rs"]
mod cases;
mod common;

use vitreous::{Motion, PointToPlaneIcp, PointToPointIcp};

#[test]
fn icp_recovers_known_motions_of_every_scan() {
    let mut failures = Vec::new();
    for (seed, (name, cloud)) in common::registration_scenes().into_iter().enumerate() {
        let case = cases::case(&cloud, &cases::STANDARD, seed as u64);
        let start = Motion::Rigid(cases::start_near(&case, 3.0, 0.02, seed as u64));
        // Coarse to fine, as ICP is used: pairs within 5% of the extent
        // first, then within 2% and 1% (about the noise's 3-D spread), each
        // stage from where the last one ended.
        let point = |distance: f64, from: Motion| {
            let icp = PointToPointIcp::new(distance * case.extent)
                .initial_transformation_matrix(from)
                .max_iterations(300);
            case.source.register_point_to_point(&case.target, &icp).unwrap()
        };
        let plane = |distance: f64, from: Motion| {
            let icp = PointToPlaneIcp::new(distance * case.extent)
                .normal_search_radius(0.05 * case.extent)
                .normal_max_neighbors(100)
                .initial_transformation_matrix(from)
                .max_iterations(300);
            case.source.register_point_to_plane(&case.target, &icp).unwrap()
        };
        let fits = [
            (
                "point-to-point",
                point(
                    0.01,
                    point(0.02, point(0.05, start).transformation).transformation,
                ),
            ),
            (
                "point-to-plane",
                plane(
                    0.01,
                    plane(0.02, plane(0.05, start).transformation).transformation,
                ),
            ),
        ];
        for (method, fit) in fits {
            let (degrees, shift) = cases::errors(&case, &fit.transformation.isometry());
            eprintln!(
                "{name:40} {method}: {degrees:.3} deg, {:.3}% of the extent, fitness {:.3}, {} iterations",
                shift * 100.0,
                fit.fitness,
                fit.iterations
            );
            // A lidar sweep with noise of 0.5% of its extent (about half a
            // metre) has no reliable local planes: point-to-plane is held to
            // one degree there, every other pairing to half a degree.
            let limit = if method == "point-to-plane" && name.starts_with("lidar/") {
                1.0
            } else {
                0.5
            };
            if degrees > limit || shift > 0.01 {
                failures.push(format!("{name} {method}: {degrees} deg, {shift} of the extent"));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
