//! The SDK documentation's examples, in Rust:
//!
//! ```sh
//! cargo run --release --example vitreous_examples -- --example <skill_name> \
//!     [--input <file.ply>] [--output <file.ply>] [--render <file.png>] [--rerun <file.rrd> | --rerun-spawn]
//! ```
//!
//! Each entry loads a sample scene (or `--input`), runs one skill with the
//! docs' parameters, and logs point counts and times; `--output` saves the
//! resulting cloud. An unknown name lists the entries and suggests the closest.

use std::path::{Path, PathBuf};
use std::time::Instant;

use vitreous::{PointCloud, Result, synthetic::TABLE_PLANE};

/// What an entry produced: the result cloud, the plane it used or found,
/// and a line to log.
struct Outcome {
    cloud: Option<PointCloud>,
    plane: Option<[f64; 4]>,
    message: String,
}

/// One runnable entry: its name, the sample file it loads, and the skill call.
struct Entry {
    name: &'static str,
    sample: &'static str,
    run: fn(&PointCloud) -> Result<Outcome>,
}

const CANS: &str = "can_vertical_3_downsampled.ply";
const ENGINE: &str = "engine_parts_0.ply";

fn cloud_outcome(cloud: PointCloud, plane: [f64; 4], what: &str) -> Outcome {
    Outcome {
        message: format!("{what} {} points", cloud.len()),
        cloud: Some(cloud),
        plane: Some(plane),
    }
}

/// A point on the docs' table plane: its foot from the sensor at the origin.
fn table_point() -> [f64; 3] {
    let [a, b, c, d] = TABLE_PLANE;
    [-d * a, -d * b, -d * c]
}

const ENTRIES: &[Entry] = &[
    Entry {
        name: "project_point_cloud_to_plane_defined_by_point_normal",
        sample: ENGINE,
        run: |cloud| {
            let projected = vitreous::project_point_cloud_to_plane_defined_by_point_normal(
                cloud,
                [0.0, 0.0, 0.0],
                [0.0, 0.0, 1.0],
                false,
                0.0,
            )?;
            Ok(cloud_outcome(projected, [0.0, 0.0, 1.0, 0.0], "Projected"))
        },
    },
    Entry {
        name: "project_point_cloud_to_plane",
        sample: ENGINE,
        run: |cloud| {
            let projected = vitreous::project_point_cloud_to_plane(cloud, [0.0, 0.0, 1.0, 0.0], false, 0.0)?;
            Ok(cloud_outcome(projected, [0.0, 0.0, 1.0, 0.0], "Projected"))
        },
    },
    Entry {
        name: "filter_point_cloud_using_plane_proximity",
        sample: CANS,
        run: |cloud| {
            let filtered = vitreous::filter_point_cloud_using_plane_proximity(cloud, TABLE_PLANE, 50.0)?;
            Ok(cloud_outcome(filtered, TABLE_PLANE, "Kept"))
        },
    },
    Entry {
        name: "filter_point_cloud_using_plane_defined_by_point_normal_proximity",
        sample: CANS,
        run: |cloud| {
            let [a, b, c, _] = TABLE_PLANE;
            let filtered = vitreous::filter_point_cloud_using_plane_defined_by_point_normal_proximity(
                cloud,
                table_point(),
                [a, b, c],
                4.0,
            )?;
            Ok(cloud_outcome(filtered, TABLE_PLANE, "Kept"))
        },
    },
    Entry {
        name: "filter_point_cloud_using_plane_splitting",
        sample: CANS,
        run: |cloud| {
            let above = vitreous::filter_point_cloud_using_plane_splitting(cloud, TABLE_PLANE, true)?;
            Ok(cloud_outcome(above, TABLE_PLANE, "Kept (positive side)"))
        },
    },
    Entry {
        name: "calculate_plane_normal",
        sample: CANS,
        run: |_| {
            let normal = vitreous::calculate_plane_normal(TABLE_PLANE)?;
            Ok(Outcome {
                cloud: None,
                plane: Some(TABLE_PLANE),
                message: format!("Plane normal [{:.6}, {:.6}, {:.6}]", normal.x, normal.y, normal.z),
            })
        },
    },
    Entry {
        name: "calculate_point_cloud_centroid",
        sample: ENGINE,
        run: |cloud| {
            let centroid = vitreous::calculate_point_cloud_centroid(cloud)?;
            Ok(Outcome {
                cloud: None,
                plane: None,
                message: format!(
                    "Centroid [{:.3}, {:.3}, {:.3}]",
                    centroid.x, centroid.y, centroid.z
                ),
            })
        },
    },
    Entry {
        name: "segment_point_cloud_using_plane",
        sample: CANS,
        run: |cloud| {
            let (plane_points, [a, b, c, d]) =
                vitreous::segment_point_cloud_using_plane(cloud, 4.0, 3, 1000, false)?;
            let mut outcome = cloud_outcome(plane_points, [a, b, c, d], "Plane inliers:");
            outcome.message += &format!(", plane [{a:.6}, {b:.6}, {c:.6}, {d:.3}]");
            Ok(outcome)
        },
    },
    Entry {
        name: "filter_point_cloud_using_voxel_downsampling",
        sample: CANS,
        run: |cloud| {
            let down = vitreous::filter_point_cloud_using_voxel_downsampling(cloud, 5.0)?;
            Ok(Outcome {
                plane: None,
                ..cloud_outcome(down, TABLE_PLANE, "Downsampled to")
            })
        },
    },
    Entry {
        name: "filter_point_cloud_using_statistical_outlier_removal",
        sample: CANS,
        run: |cloud| {
            let clean = vitreous::filter_point_cloud_using_statistical_outlier_removal(cloud, 20, 2.0)?;
            Ok(Outcome {
                plane: None,
                ..cloud_outcome(clean, TABLE_PLANE, "Kept")
            })
        },
    },
    Entry {
        name: "pipeline_planar_surface_alignment",
        sample: CANS,
        run: |cloud| {
            let (down, (plane_points, coefficients)) = clean_and_segment(cloud)?;
            let centroid = vitreous::calculate_point_cloud_centroid(&plane_points)?;
            let normal = vitreous::calculate_plane_normal(coefficients)?;
            log(
                "INFO",
                &format!(
                    "  plane centroid [{:.3}, {:.3}, {:.3}], normal [{:.6}, {:.6}, {:.6}]",
                    centroid.x, centroid.y, centroid.z, normal.x, normal.y, normal.z
                ),
            );
            let projected = step("projection onto the plane", || {
                vitreous::project_point_cloud_to_plane_defined_by_point_normal(
                    &down, centroid, normal, false, 0.0,
                )
            })?;
            Ok(cloud_outcome(projected, coefficients, "Aligned"))
        },
    },
    Entry {
        name: "pipeline_planar_surface_extraction",
        sample: CANS,
        run: |cloud| {
            let (down, (_, coefficients)) = clean_and_segment(cloud)?;
            let surface = step("plane proximity filter", || {
                vitreous::filter_point_cloud_using_plane_proximity(&down, coefficients, 4.0)
            })?;
            Ok(cloud_outcome(surface, coefficients, "Extracted"))
        },
    },
];

/// The pipelines' shared start: outlier removal, voxel downsampling and plane
/// segmentation, each logged; returns the downsampled cloud and the segmentation.
fn clean_and_segment(cloud: &PointCloud) -> Result<(PointCloud, (PointCloud, [f64; 4]))> {
    let filtered = step("statistical outlier removal", || {
        vitreous::filter_point_cloud_using_statistical_outlier_removal(cloud, 20, 2.0)
    })?;
    let down = step("voxel downsampling", || {
        vitreous::filter_point_cloud_using_voxel_downsampling(&filtered, 2.0)
    })?;
    let segmented = step("plane segmentation", || {
        vitreous::segment_point_cloud_using_plane(&down, 4.0, 3, 1000, false)
    })?;
    Ok((down, segmented))
}

/// Something a pipeline step returns, with a point count to log.
trait StepOutput {
    fn points(&self) -> usize;
}

impl StepOutput for PointCloud {
    fn points(&self) -> usize {
        self.len()
    }
}

impl StepOutput for (PointCloud, [f64; 4]) {
    fn points(&self) -> usize {
        self.0.len()
    }
}

/// Runs one pipeline step, logging its point count and time.
fn step<T: StepOutput>(name: &str, run: impl FnOnce() -> Result<T>) -> Result<T> {
    let start = Instant::now();
    let output = run()?;
    log(
        "INFO",
        &format!("  {name}: {} points in {:.2?}", output.points(), start.elapsed()),
    );
    Ok(output)
}

/// The command line: `--example NAME [--input FILE] [--output FILE] [--render FILE.png]`.
struct Arguments {
    example: String,
    input: Option<PathBuf>,
    output: Option<PathBuf>,
    render: Option<PathBuf>,
    rerun: Option<RerunTarget>,
}

/// Where `--rerun FILE.rrd` or `--rerun-spawn` sends the recording.
#[derive(Clone)]
enum RerunTarget {
    File(PathBuf),
    Spawn,
}

fn parse_arguments() -> std::result::Result<Arguments, String> {
    let mut example = None;
    let mut input = None;
    let mut output = None;
    let mut render = None;
    let mut rerun = None;
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let mut value = || args.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--example" => example = Some(value()?),
            "--input" => input = Some(PathBuf::from(value()?)),
            "--output" => output = Some(PathBuf::from(value()?)),
            "--render" => render = Some(PathBuf::from(value()?)),
            "--rerun" => rerun = Some(RerunTarget::File(PathBuf::from(value()?))),
            "--rerun-spawn" => rerun = Some(RerunTarget::Spawn),
            other => return Err(format!("unknown argument '{other}'")),
        }
    }
    Ok(Arguments {
        example: example.ok_or("--example <skill_name> is required")?,
        input,
        output,
        render,
        rerun,
    })
}

fn log(level: &str, message: &str) {
    println!("{level:<7} | {message}");
}

fn list_entries(unknown: &str) {
    let closest = ENTRIES
        .iter()
        .min_by_key(|entry| strsim::levenshtein(entry.name, unknown))
        .expect("there are entries");
    log(
        "ERROR",
        &format!("unknown example '{unknown}'; did you mean '{}'?", closest.name),
    );
    println!("available examples:");
    for entry in ENTRIES {
        println!("  {}", entry.name);
    }
}

fn run(entry: &Entry, arguments: &Arguments) -> Result<()> {
    let input = arguments.input.clone().unwrap_or_else(|| {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("data")
            .join(entry.sample)
    });
    let start = Instant::now();
    let cloud = vitreous::io::load_point_cloud(&input)?;
    log(
        "SUCCESS",
        &format!(
            "Loaded point cloud with {} points from {} in {:.2?}",
            cloud.len(),
            input.display(),
            start.elapsed()
        ),
    );
    let start = Instant::now();
    let outcome = (entry.run)(&cloud)?;
    log(
        "SUCCESS",
        &format!("{}: {} in {:.2?}", entry.name, outcome.message, start.elapsed()),
    );
    if let (Some(path), Some(result)) = (&arguments.output, &outcome.cloud) {
        vitreous::io::save_point_cloud(result, path)?;
        log(
            "SUCCESS",
            &format!("Saved {} points to {}", result.len(), path.display()),
        );
    }
    if let Some(path) = &arguments.render {
        render(&cloud, &outcome, entry.name, path)?;
    }
    if let Some(target) = &arguments.rerun {
        log_to_rerun(&cloud, &outcome, entry.name, target)?;
    }
    Ok(())
}

/// Sends input, plane and output to the Rerun viewer (a file or a spawned viewer).
#[cfg(feature = "rerun")]
fn log_to_rerun(input: &PointCloud, outcome: &Outcome, name: &str, target: &RerunTarget) -> Result<()> {
    let builder = rerun::RecordingStreamBuilder::new("vitreous_examples");
    let recording = match target {
        RerunTarget::File(path) => builder.save(path),
        RerunTarget::Spawn => builder.spawn(),
    };
    fn rerun_error(error: impl std::error::Error + Send + Sync + 'static) -> vitreous::Error {
        vitreous::Error::Rerun {
            source: Box::new(error),
        }
    }
    let recording = recording.map_err(rerun_error)?;
    let plane = outcome
        .plane
        .map(vitreous::Plane::from_coefficients)
        .transpose()?;
    let output = outcome.cloud.as_ref().unwrap_or(input);
    vitreous::rerun_log::log_before_after(&recording, input, plane.as_ref(), output, name)?;
    recording.flush_blocking().map_err(rerun_error)?;
    log("SUCCESS", "Logged input and output to Rerun");
    Ok(())
}

/// Without the `rerun` feature there is no viewer to log to.
#[cfg(not(feature = "rerun"))]
fn log_to_rerun(_: &PointCloud, _: &Outcome, _: &str, target: &RerunTarget) -> Result<()> {
    let what = match target {
        RerunTarget::File(path) => path.display().to_string(),
        RerunTarget::Spawn => "a spawned viewer".into(),
    };
    log(
        "ERROR",
        &format!("cannot log to {what}: build with `--features rerun`"),
    );
    Ok(())
}

/// Saves the before/after picture of `outcome` as PNG.
#[cfg(feature = "render")]
fn render(input: &PointCloud, outcome: &Outcome, name: &str, path: &Path) -> Result<()> {
    use vitreous::render::{View, render_before_after};
    let start = Instant::now();
    let plane = outcome
        .plane
        .map(vitreous::Plane::from_coefficients)
        .transpose()?;
    let before = View::new("Input", input);
    let before = plane.map_or(before, |plane| before.with_plane(plane));
    let result = outcome.cloud.as_ref().unwrap_or(input);
    let after = View::new(name, result);
    let picture = render_before_after(&before, &after, 1600, 800);
    let io_error = |source| vitreous::Error::Io {
        path: path.into(),
        source,
    };
    let file = std::fs::File::create(path).map_err(io_error)?;
    picture.write_png(std::io::BufWriter::new(file))?;
    log(
        "SUCCESS",
        &format!("Rendered {} in {:.2?}", path.display(), start.elapsed()),
    );
    Ok(())
}

/// Without the `render` feature there is nothing to draw with.
#[cfg(not(feature = "render"))]
fn render(_: &PointCloud, outcome: &Outcome, _: &str, path: &Path) -> Result<()> {
    let _ = outcome.plane;
    log(
        "ERROR",
        &format!("cannot render {}: build with `--features render`", path.display()),
    );
    Ok(())
}

fn main() -> std::process::ExitCode {
    let arguments = match parse_arguments() {
        Ok(arguments) => arguments,
        Err(message) => {
            log("ERROR", &message);
            list_entries("");
            return std::process::ExitCode::FAILURE;
        }
    };
    let Some(entry) = ENTRIES.iter().find(|entry| entry.name == arguments.example) else {
        list_entries(&arguments.example);
        return std::process::ExitCode::FAILURE;
    };
    match run(entry, &arguments) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            log("ERROR", &error.to_string());
            std::process::ExitCode::FAILURE
        }
    }
}
