#[path = "../tests/common/registration_cases.rs"]
mod cases;
use vitreous::*;
fn main() -> Result<()> {
    let n: usize = std::env::args().nth(1).map_or(100_000, |a| a.parse().unwrap());
    let target = PointCloud::new(synthetic::tabletop_cans(n, 3).positions().to_vec());
    let case = cases::case(&target, &cases::STANDARD, 7);
    let start = Motion::Rigid(cases::start_near(&case, 3.0, 0.02, 7));
    let d = 0.02 * case.extent;
    vitreous::io::save_point_cloud(&case.source, "/tmp/prof/icp_source.ply")?;
    vitreous::io::save_point_cloud(&case.target, "/tmp/prof/icp_target.ply")?;
    let rows = start.rows();
    std::fs::write(
        "/tmp/prof/icp_init.txt",
        rows.iter()
            .map(|r| format!("{} {} {} {}\n", r[0], r[1], r[2], r[3]))
            .collect::<String>(),
    )
    .unwrap();
    println!("d = {d} extent {}", case.extent);
    for _ in 0..3 {
        let t = std::time::Instant::now();
        let fit = case.source.register_point_to_point(
            &case.target,
            &PointToPointIcp::new(d)
                .initial_transformation_matrix(start)
                .max_iterations(30)
                .relative_fitness(0.0)
                .relative_rmse(0.0),
        )?;
        println!(
            "p2p {:?} it {} fit {:.4} rmse {:.4} err {:?}",
            t.elapsed(),
            fit.iterations,
            fit.fitness,
            fit.inlier_rmse,
            cases::errors(&case, &fit.transformation.isometry())
        );
    }
    let with_normals = case.target.estimate_normals(
        &NormalEstimation::new()
            .max_neighbors(30)
            .search_radius(Some(0.01 * case.extent)),
    )?;
    for _ in 0..3 {
        let t = std::time::Instant::now();
        let fit = case.source.register_point_to_plane(
            &with_normals,
            &PointToPlaneIcp::new(d)
                .initial_transformation_matrix(start)
                .max_iterations(30)
                .relative_fitness(0.0)
                .relative_rmse(0.0),
        )?;
        println!(
            "p2l {:?} it {} fit {:.4} rmse {:.4} err {:?}",
            t.elapsed(),
            fit.iterations,
            fit.fitness,
            fit.inlier_rmse,
            cases::errors(&case, &fit.transformation.isometry())
        );
    }
    Ok(())
}
