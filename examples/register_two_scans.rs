//! Registration from end to end, as the SDK's documentation chains it:
//! load two scans, voxel-downsample them, estimate normals, register them
//! globally (FPFH features, matching and Fast Global Registration, or
//! TEASER++), refine by point-to-plane ICP on the full clouds, and draw
//! the two scans overlaid before and after.
//!
//! ```text
//! cargo run --release --features render --example register_two_scans -- \
//!     [--source a.ply --target b.ply] [--teaser] [--render before_after.png]
//! ```
//!
//! Without `--source` and `--target`, the shipped engine parts are the
//! target and the source is a second view made from them: turned 40
//! degrees and shifted, with noise, a part cropped away and outliers, so
//! the result can be checked against the known motion.

use std::path::PathBuf;
use std::time::Instant;

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vitreous::{Motion, NormalEstimation, PointCloud, Result};

const EYE: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// The command line.
struct Arguments {
    source: Option<PathBuf>,
    target: Option<PathBuf>,
    teaser: bool,
    render: Option<PathBuf>,
}

fn arguments() -> std::result::Result<Arguments, String> {
    let mut parsed = Arguments {
        source: None,
        target: None,
        teaser: false,
        render: None,
    };
    let mut words = std::env::args().skip(1);
    while let Some(word) = words.next() {
        let mut value = || {
            words
                .next()
                .map(PathBuf::from)
                .ok_or(format!("{word} needs a value"))
        };
        match word.as_str() {
            "--source" => parsed.source = Some(value()?),
            "--target" => parsed.target = Some(value()?),
            "--render" => parsed.render = Some(value()?),
            "--teaser" => parsed.teaser = true,
            other => return Err(format!("unknown argument '{other}'")),
        }
    }
    if parsed.source.is_some() != parsed.target.is_some() {
        return Err("--source and --target go together".into());
    }
    Ok(parsed)
}

/// The diagonal of the cloud's bounding box.
fn extent(cloud: &PointCloud) -> f64 {
    let (low, high) = cloud.positions().iter().fold(
        (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)),
        |(low, high), p| {
            let p = p.coords.cast::<f64>();
            (low.inf(&p), high.sup(&p))
        },
    );
    (high - low).norm()
}

/// A second view of `scene`, and the motion carrying it back: turned 40
/// degrees about a tilted axis through the centroid and shifted by a tenth
/// of the extent, noise of 0.3% of the extent, the quarter farthest along
/// x cropped away, 5% outliers.
fn second_view(scene: &PointCloud) -> Result<(PointCloud, Isometry3<f64>)> {
    let size = extent(scene);
    let centre = scene.centroid()?.coords.cast::<f64>();
    let turn =
        UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.4, 1.0).normalize() * 40f64.to_radians());
    let shift = Vector3::new(0.06, -0.05, 0.05) * size;
    let truth = Isometry3::from_parts((centre + shift - turn * centre).into(), turn);
    let mut xs: Vec<f32> = scene.positions().iter().map(|p| p.x).collect();
    xs.sort_by(f32::total_cmp);
    let cut = xs[xs.len() * 3 / 4];
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let sigma = 0.003 * size;
    let back = truth.inverse();
    let mut points: Vec<Point3<f32>> = scene
        .positions()
        .iter()
        .filter(|p| p.x <= cut)
        .map(|p| {
            let jitter = Vector3::from_fn(|_, _| (rng.random::<f64>() - 0.5) * 2.0 * sigma);
            (back * (p.cast::<f64>() + jitter)).cast::<f32>()
        })
        .collect();
    for _ in 0..points.len() / 20 {
        let inside = Vector3::from_fn(|_, _| (rng.random::<f64>() - 0.5) * size * 0.6) + centre;
        points.push((back * Point3::from(inside)).cast::<f32>());
    }
    Ok((PointCloud::new(points), truth))
}

/// Logs one step with its time.
fn step<T>(what: &str, run: impl FnOnce() -> Result<T>) -> Result<T> {
    let start = Instant::now();
    let result = run()?;
    println!("{what:<44} {:>10.2?}", start.elapsed());
    Ok(result)
}

/// The target in blue and the source moved by `motion` in orange, as one
/// cloud.
fn overlaid(target: &PointCloud, source: &PointCloud, motion: &Motion) -> Result<PointCloud> {
    let moved = source.transformed(&motion.affine())?;
    let positions: Vec<Point3<f32>> = target
        .positions()
        .iter()
        .chain(moved.positions())
        .copied()
        .collect();
    let colors = (0..positions.len())
        .map(|i| {
            if i < target.len() {
                [60, 120, 230]
            } else {
                [250, 140, 30]
            }
        })
        .collect();
    PointCloud::new(positions).with_colors(colors)
}

#[cfg(feature = "render")]
fn render(before: &PointCloud, after: &PointCloud, path: &std::path::Path) -> Result<()> {
    use vitreous::render::{View, render_before_after};
    let picture = render_before_after(
        &View::new("before registration", before),
        &View::new("after registration", after),
        1600,
        800,
    );
    let file = std::fs::File::create(path).map_err(|source| vitreous::Error::Io {
        path: path.into(),
        source,
    })?;
    picture.write_png(std::io::BufWriter::new(file))?;
    println!("rendered {}", path.display());
    Ok(())
}

#[cfg(not(feature = "render"))]
fn render(_: &PointCloud, _: &PointCloud, path: &std::path::Path) -> Result<()> {
    println!("cannot render {}: build with `--features render`", path.display());
    Ok(())
}

fn main() -> std::process::ExitCode {
    let outcome = match arguments() {
        Ok(arguments) => run(&arguments).map_err(|error| error.to_string()),
        Err(message) => Err(format!(
            "{message}\nusage: register_two_scans [--source a.ply --target b.ply] [--teaser] [--render out.png]"
        )),
    };
    match outcome {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("{message}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run(arguments: &Arguments) -> Result<()> {
    let (source, target, truth) = match (&arguments.source, &arguments.target) {
        (Some(source), Some(target)) => step("load both scans", || {
            Ok((
                vitreous::io::load_point_cloud(source)?,
                vitreous::io::load_point_cloud(target)?,
                None,
            ))
        })?,
        _ => step("load the engine parts, make a second view", || {
            let target = vitreous::io::load_point_cloud(
                std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/engine_parts_0.ply"),
            )?;
            let target = PointCloud::new(target.positions().to_vec());
            let (source, truth) = second_view(&target)?;
            Ok((source, target, Some(truth)))
        })?,
    };
    println!("source {} points, target {} points", source.len(), target.len());
    // Every size follows the voxel, 1.5% of the target's extent, as in
    // Open3D's registration tutorial.
    let voxel = 0.015 * extent(&target);
    let (source_down, target_down) = step("voxel downsample both", || {
        Ok((
            vitreous::filter_point_cloud_using_voxel_downsampling(&source, voxel)?,
            vitreous::filter_point_cloud_using_voxel_downsampling(&target, voxel)?,
        ))
    })?;
    println!(
        "downsampled to {} and {} points",
        source_down.len(),
        target_down.len()
    );
    let normals = NormalEstimation::new()
        .max_neighbors(30)
        .search_radius(Some(2.0 * voxel));
    let (source_down, target_down) = step("estimate normals of both", || {
        Ok((
            source_down.estimate_normals(&normals)?,
            target_down.estimate_normals(&normals)?,
        ))
    })?;
    let global = step(
        if arguments.teaser {
            "FPFH, matching, TEASER++"
        } else {
            "FPFH, matching, fast global registration"
        },
        || {
            if arguments.teaser {
                vitreous::register_point_clouds_using_teaserplusplus(
                    &source_down,
                    &target_down,
                    EYE,
                    2.0 * voxel,
                    30,
                    5.0 * voxel,
                    100,
                    false,
                    true,
                    true,
                    0.95,
                    1000,
                    0.75 * voxel,
                    1.0,
                    false,
                    1.4,
                    100,
                    1e-12,
                )
            } else {
                vitreous::register_point_clouds_using_fast_global_registration(
                    &source_down,
                    &target_down,
                    EYE,
                    2.0 * voxel,
                    30,
                    5.0 * voxel,
                    100,
                    0.3,
                    voxel,
                )
            }
        },
    )?;
    let refined = step("point-to-plane ICP on the full clouds", || {
        vitreous::register_point_clouds_using_point_to_plane_icp(
            &source,
            &target,
            global,
            50,
            voxel,
            30,
            2.0 * voxel,
            false,
            "tukey_loss",
            0.0,
        )
    })?;
    for (what, rows) in [("global", global), ("refined", refined)] {
        let motion = Motion::from_rows(rows)?;
        match &truth {
            Some(truth) => {
                let error = motion.isometry().inverse() * truth;
                println!(
                    "{what:<8} off the true motion by {:.3} degrees and {:.3}% of the extent",
                    error.rotation.angle().to_degrees(),
                    100.0 * error.translation.vector.norm() / extent(&target)
                );
            }
            None => println!("{what:<8} {rows:?}"),
        }
    }
    if let Some(path) = &arguments.render {
        let before = overlaid(&target, &source, &Motion::identity())?;
        let after = overlaid(&target, &source, &Motion::from_rows(refined)?)?;
        render(&before, &after, path)?;
    }
    Ok(())
}
