use std::time::Instant;
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(1_000_000);
    let cloud = vitreous::synthetic::tabletop_cans(n, 1);
    vitreous::io::save_point_cloud(&cloud, "/tmp/prof/tabletop.ply").unwrap();
    for _ in 0..3 {
        let t = Instant::now();
        let e = cloud
            .normal_estimates(&vitreous::NormalEstimation::new())
            .unwrap();
        eprintln!("normals k=30 {:?} undetermined {}", t.elapsed(), e.undetermined());
    }
    let t = Instant::now();
    let e = cloud
        .normal_estimates(
            &vitreous::NormalEstimation::new()
                .orientation(vitreous::NormalOrientation::ConsistentTangentPlane { neighbors: 10 }),
        )
        .unwrap();
    eprintln!(
        "normals consistent {:?} undetermined {}",
        t.elapsed(),
        e.undetermined()
    );
}
