//! The before/after picture shows what it should: both halves drawn, the
//! plane in green with its red normal on the input side, the asked-for size.
#![cfg(feature = "render")]

use vitreous::render::{View, render_before_after};
use vitreous::{Plane, synthetic};

fn count(
    picture: &vitreous::render::Picture,
    xs: std::ops::Range<usize>,
    test: impl Fn([u8; 3]) -> bool,
) -> usize {
    xs.flat_map(|x| (0..picture.height()).map(move |y| (x, y)))
        .filter(|&(x, y)| test(picture.pixel(x, y)))
        .count()
}

#[test]
fn picture_shows_both_clouds_the_plane_and_its_normal() {
    let scene = synthetic::tabletop_cans(20_000, 3);
    let table = Plane::from_coefficients(synthetic::TABLE_PLANE).unwrap();
    let near = scene.filter_by_plane_distance(&table, 4.0).unwrap();
    let picture = render_before_after(
        &View::new("Input", &scene).with_plane(table),
        &View::new("Output", &near),
        1000,
        500,
    );
    assert_eq!((picture.width(), picture.height()), (1000, 500));
    let background = [250, 250, 250];
    let drawn = |c: [u8; 3]| c != background;
    let green = |c: [u8; 3]| c == [30, 170, 60];
    let red = |c: [u8; 3]| c == [220, 30, 30];
    assert!(count(&picture, 0..500, drawn) > 10_000, "the input half is drawn");
    assert!(
        count(&picture, 500..1000, drawn) > 5_000,
        "the output half is drawn"
    );
    assert!(
        count(&picture, 0..500, green) > 300,
        "the plane's outline is on the input side"
    );
    assert!(
        count(&picture, 0..500, red) > 50,
        "the normal arrow is on the input side"
    );
    assert_eq!(
        count(&picture, 500..1000, green),
        0,
        "no plane on the output side"
    );
    let mut png = Vec::new();
    picture.write_png(&mut png).unwrap();
    assert_eq!(
        &png[16..24],
        &[0, 0, 3, 232, 0, 0, 1, 244],
        "PNG header holds 1000 x 500"
    );
}

#[test]
fn clouds_without_colours_are_coloured_by_height() {
    let (positions, _, _) = synthetic::engine_parts(5_000, 2).into_parts();
    let plain = vitreous::PointCloud::new(positions);
    let picture = render_before_after(&View::new("a", &plain), &View::new("b", &plain), 400, 300);
    let colours: std::collections::HashSet<[u8; 3]> = (0..400)
        .flat_map(|x| (60..300).map(move |y| (x, y)))
        .map(|(x, y)| picture.pixel(x, y))
        .collect();
    assert!(
        colours.len() > 20,
        "a height ramp has many colours, got {}",
        colours.len()
    );
}

#[test]
fn empty_clouds_render_blank_halves() {
    let empty = vitreous::PointCloud::default();
    let picture = render_before_after(
        &View::new("nothing", &empty),
        &View::new("still nothing", &empty),
        300,
        200,
    );
    assert_eq!(picture.pixel(150 / 2, 150), [250, 250, 250]);
}

#[test]
fn normal_lines_are_drawn_only_when_asked_and_only_with_normals() {
    let bare = vitreous::PointCloud::new(vitreous::synthetic::engine_parts(3_000, 2).positions().to_vec());
    let with_normals = bare
        .estimate_normals(&vitreous::NormalEstimation::new().max_neighbors(12))
        .unwrap();
    let red = |cloud: &vitreous::PointCloud, lines: bool| {
        let view = View::new("parts", cloud);
        let view = if lines { view.with_normal_lines() } else { view };
        let picture = render_before_after(&view, &view, 400, 200);
        count(&picture, 0..400, |p| p == [220, 30, 30])
    };
    // The scene has red parts of its own: count what the lines add.
    assert_eq!(red(&bare, true), red(&bare, false));
    assert!(red(&with_normals, true) > red(&with_normals, false) + 200);
}
