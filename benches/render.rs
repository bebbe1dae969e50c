//! Rendering a before/after picture of a 1M-point scene (1600 x 800), beside
//! the proximity filter on the same cloud as a reference from the same run.
//!
//! `cargo bench --features render --bench render`

use criterion::{Criterion, criterion_group, criterion_main};
use vitreous::render::{View, render_before_after};
use vitreous::{Plane, synthetic};

fn render(c: &mut Criterion) {
    let scene = synthetic::tabletop_cans(1_000_000, 4);
    let table = Plane::from_coefficients(synthetic::TABLE_PLANE).unwrap();
    let near = scene.filter_by_plane_distance(&table, 4.0).unwrap();
    let mut group = c.benchmark_group("render");
    group.sample_size(10);
    group.bench_function("before/after 1M + 0.55M points", |b| {
        b.iter(|| {
            render_before_after(
                &View::new("Input", &scene).with_plane(table),
                &View::new("Output", &near),
                1600,
                800,
            )
        })
    });
    group.bench_function("reference: proximity filter of the 1M points", |b| {
        b.iter(|| scene.filter_by_plane_distance(&table, 4.0).unwrap())
    });
    group.finish();
}

criterion_group!(benches, render);
criterion_main!(benches);
