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

mod camera;
mod features;
mod geometry;
mod meshes;
mod neighborhoods;
mod plane;
mod registration;

use vitreous::{PointCloud, Result, TriangleMesh};

/// What an entry produced: the result cloud, the plane it used or found,
/// and a line to log.
struct Outcome {
    cloud: Option<PointCloud>,
    plane: Option<[f64; 4]>,
    message: String,
    /// Whether `--render` draws the result's normals.
    #[cfg_attr(
        not(feature = "render"),
        allow(dead_code, reason = "only the render feature's pictures read it")
    )]
    normal_lines: bool,
    /// A mesh result, drawn as shaded triangles by `--render`.
    #[cfg_attr(
        not(feature = "render"),
        allow(dead_code, reason = "only the render feature's pictures read it")
    )]
    mesh: Option<TriangleMesh>,
    /// Whether the result depends on the input: when not (a primitive),
    /// `--render` sets the mesh's vertices beside it instead.
    #[cfg_attr(
        not(feature = "render"),
        allow(dead_code, reason = "only the render feature's pictures read it")
    )]
    from_input: bool,
}

/// One runnable entry: its name, the sample file it loads, and the skill call.
struct Entry {
    name: &'static str,
    sample: &'static str,
    run: fn(&PointCloud) -> Result<Outcome>,
}

const CANS: &str = "can_vertical_3_downsampled.ply";
const ENGINE: &str = "engine_parts_0.ply";

/// An outcome of a cloud and no plane, logged as `what` and its size.
fn cloud_only(cloud: PointCloud, what: &str) -> Outcome {
    cloud_with_message(format!("{what} {} points", cloud.len()), cloud)
}

/// An outcome of a cloud and no plane, logged as `message`.
fn cloud_with_message(message: String, cloud: PointCloud) -> Outcome {
    Outcome {
        message,
        cloud: Some(cloud),
        plane: None,
        normal_lines: false,
        mesh: None,
        from_input: true,
    }
}

/// An outcome of a mesh made from the input (`from_input`) or not, logged
/// as `message`: its vertices (with their normals) are the result cloud,
/// its triangles what `--render` draws.
fn mesh_with_message(message: String, mesh: TriangleMesh, from_input: bool) -> Result<Outcome> {
    let normals = mesh.vertex_normals().map(<[_]>::to_vec);
    let cloud = PointCloud::from_parts(mesh.vertices().to_vec(), normals, None)?;
    Ok(Outcome {
        mesh: Some(mesh),
        from_input,
        ..cloud_with_message(message, cloud)
    })
}

/// An outcome of a cloud with normals, drawn as lines by `--render`.
fn cloud_with_normal_lines(message: String, cloud: PointCloud) -> Outcome {
    Outcome {
        normal_lines: true,
        ..cloud_with_message(message, cloud)
    }
}

/// An outcome that is only a line to log (a box, an axis).
fn message_only(message: String) -> Outcome {
    Outcome {
        message,
        cloud: None,
        plane: None,
        normal_lines: false,
        mesh: None,
        from_input: true,
    }
}

fn cloud_outcome(cloud: PointCloud, plane: [f64; 4], what: &str) -> Outcome {
    Outcome {
        message: format!("{what} {} points", cloud.len()),
        cloud: Some(cloud),
        plane: Some(plane),
        normal_lines: false,
        mesh: None,
        from_input: true,
    }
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

/// Every entry, family by family.
fn entries() -> impl Iterator<Item = &'static Entry> {
    plane::ENTRIES
        .iter()
        .chain(geometry::ENTRIES)
        .chain(camera::ENTRIES)
        .chain(neighborhoods::ENTRIES)
        .chain(features::ENTRIES)
        .chain(registration::ENTRIES)
        .chain(meshes::ENTRIES)
}

fn list_entries(unknown: &str) {
    let closest = entries()
        .min_by_key(|entry| strsim::levenshtein(entry.name, unknown))
        .expect("there are entries");
    log(
        "ERROR",
        &format!("unknown example '{unknown}'; did you mean '{}'?", closest.name),
    );
    println!("available examples:");
    for entry in entries() {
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
    let result = outcome.cloud.as_ref().unwrap_or(input);
    let before = if outcome.from_input {
        View::new("Input", input)
    } else {
        View::new("Vertices", result)
    };
    let before = plane.map_or(before, |plane| before.with_plane(plane));
    let after = View::new(name, result);
    let after = if outcome.normal_lines {
        after.with_normal_lines()
    } else {
        after
    };
    let after = match &outcome.mesh {
        Some(mesh) => after.with_mesh(mesh),
        None => after,
    };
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
    let Some(entry) = entries().find(|entry| entry.name == arguments.example) else {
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
