//! Every file of `../shared/data/ply-corpus/` and `../shared/data/real/`
//! against what the independent reader plyfile made of it (`expected.json`).

mod common;

use std::collections::BTreeMap;

use serde_json::Value;
use vitreous::io::{LoadOptions, load_point_cloud_with_options};

/// Files where vitreous and plyfile part ways on purpose, and why.
const DISAGREEMENTS: &[(&str, &str)] = &[
    (
        "assimp/cube_binary_header_with_RN_newline.ply",
        "valid: 'end_header' ends with CRLF, which is one line ending; plyfile takes the LF as payload",
    ),
    (
        "pdal/simple_text.ply",
        "valid: trailing spaces after 'ply' and a property name are white space (PDAL reads it too)",
    ),
    (
        "ply-rs/empty_ok_ascii.ply",
        "valid: an obj_info line after a property; comments and obj_info may stand anywhere in the header",
    ),
    (
        "pdal/sized_dims.ply",
        "vitreous needs x, y and z to make a point; the file has no z (plyfile reads it as a table)",
    ),
    (
        "pdal/unsized_dims.ply",
        "vitreous needs x, y and z to make a point; the file has no z (plyfile reads it as a table)",
    ),
];

const RAW: LoadOptions = LoadOptions::new()
    .remove_nan_points(false)
    .remove_infinite_points(false)
    .remove_duplicated_points(false);

fn as_f32(value: &Value) -> f32 {
    match value {
        Value::String(text) => text.parse::<f32>().expect("nan, inf or -inf"),
        number => number.as_f64().expect("a number") as f32,
    }
}

fn same(a: f32, b: f32) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()) || a == b
}

fn check_corpus(folder: &str) {
    let Some(root) = common::shared_data(folder) else {
        return;
    };
    let expected: Value =
        serde_json::from_slice(&std::fs::read(root.join("expected.json")).unwrap()).unwrap();
    let disagreements: BTreeMap<_, _> = DISAGREEMENTS.iter().copied().collect();
    let mut failures = Vec::new();
    let mut checked = 0;
    for (name, facts) in expected["files"].as_object().unwrap() {
        checked += 1;
        let result = load_point_cloud_with_options(root.join(name), &RAW);
        let plyfile_reads = facts["ok"].as_bool().unwrap() && !facts["vertex_count"].is_null();
        let agreed = disagreements.contains_key(name.as_str());
        match (plyfile_reads, result) {
            (true, Ok(cloud)) => {
                let count = facts["vertex_count"].as_u64().unwrap() as usize;
                if cloud.len() != count {
                    failures.push(format!("{name}: {} points, plyfile {count}", cloud.len()));
                    continue;
                }
                if count == 0 {
                    continue;
                }
                let positions = cloud.positions();
                let xyz =
                    |key: &str| -> Vec<f32> { facts[key].as_array().unwrap().iter().map(as_f32).collect() };
                let mut min = [f32::INFINITY; 3];
                let mut max = [f32::NEG_INFINITY; 3];
                let finite_only = facts.get("bbox_finite_min").is_some();
                for p in positions
                    .iter()
                    .filter(|p| !finite_only || p.iter().all(|v| v.is_finite()))
                {
                    for axis in 0..3 {
                        min[axis] = min[axis].min(p[axis]);
                        max[axis] = max[axis].max(p[axis]);
                    }
                }
                let first = positions[0];
                let last = positions[count - 1];
                let checks = [
                    ("first_xyz", [first.x, first.y, first.z]),
                    ("last_xyz", [last.x, last.y, last.z]),
                    (
                        if finite_only {
                            "bbox_finite_min"
                        } else {
                            "bbox_min"
                        },
                        min,
                    ),
                    (
                        if finite_only {
                            "bbox_finite_max"
                        } else {
                            "bbox_max"
                        },
                        max,
                    ),
                ];
                for (key, ours) in checks {
                    let theirs = xyz(key);
                    if !(0..3).all(|axis| same(ours[axis], theirs[axis])) {
                        failures.push(format!("{name}: {key} {ours:?}, plyfile {theirs:?}"));
                    }
                }
            }
            (false, Err(_)) => {}
            (true, Err(error)) if agreed => {
                eprintln!("{name}: plyfile reads it, vitreous rejects it on purpose: {error}")
            }
            (false, Ok(cloud)) if agreed => {
                eprintln!(
                    "{name}: plyfile rejects it, vitreous reads {} points: the file is valid",
                    cloud.len()
                )
            }
            (true, Err(error)) => failures.push(format!("{name}: plyfile reads it, vitreous: {error}")),
            (false, Ok(cloud)) => failures.push(format!(
                "{name}: plyfile rejects it ({}), vitreous reads {} points",
                facts["error"],
                cloud.len()
            )),
        }
    }
    assert!(checked > 10, "only {checked} files in {folder}");
    assert!(
        failures.is_empty(),
        "{} mismatches:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn ply_corpus_matches_plyfile() {
    check_corpus("ply-corpus");
}

#[test]
fn real_scans_match_plyfile() {
    check_corpus("real");
}

#[test]
fn crlf_after_end_header_reads_the_same_cube_as_lf() {
    let Some(root) = common::shared_data("ply-corpus/assimp") else {
        return;
    };
    let crlf =
        load_point_cloud_with_options(root.join("cube_binary_header_with_RN_newline.ply"), &RAW).unwrap();
    let lf = load_point_cloud_with_options(root.join("cube_binary.ply"), &RAW).unwrap();
    assert_eq!(crlf, lf);
}

#[test]
fn ply_with_trailing_spaces_reads_its_three_points() {
    let Some(path) = common::shared_data("ply-corpus/pdal/simple_text.ply") else {
        return;
    };
    let cloud = load_point_cloud_with_options(path, &RAW).unwrap();
    let xs: Vec<[f32; 3]> = cloud.positions().iter().map(|p| [p.x, p.y, p.z]).collect();
    assert_eq!(xs, vec![[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]);
}
