//! The committed `data/` files are exactly what the seeded generator makes,
//! and the sample mesh what the primitive makes (to within 1e-6: it is
//! built with `sin` and `cos`).

use vitreous::io::{self, PlyFormat};

#[test]
fn generator_reproduces_the_committed_sample_files() {
    for (name, cloud) in vitreous::synthetic::sample_scenes() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("data")
            .join(name);
        let committed = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut generated = Vec::new();
        io::write_point_cloud(&cloud, &mut generated, PlyFormat::BinaryLittleEndian).unwrap();
        assert!(
            generated == committed,
            "{name} differs: run `cargo run --release --example make_sample_data`"
        );
        assert_eq!(
            io::load_point_cloud(&path).unwrap(),
            cloud,
            "{name} loads back as generated"
        );
    }
}

#[test]
fn the_sample_mesh_is_the_can_primitive() {
    let (name, mesh) = vitreous::synthetic::sample_mesh();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data")
        .join(name);
    let committed = io::load_mesh(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(committed.triangles(), mesh.triangles());
    let close = |a: &[f32], b: &[f32]| a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-6);
    assert_eq!(committed.len(), mesh.len());
    for (a, b) in committed.vertices().iter().zip(mesh.vertices()) {
        assert!(
            close(a.coords.as_slice(), b.coords.as_slice()),
            "{name}: run make_sample_data"
        );
    }
    let normals = committed.vertex_normals().expect("the sample mesh has normals");
    for (a, b) in normals.iter().zip(mesh.vertex_normals().unwrap()) {
        assert!(close(a.as_slice(), b.as_slice()));
    }
    assert!(committed.is_watertight());
}
