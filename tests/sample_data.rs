//! The committed `data/` files are exactly what the seeded generator makes.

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
