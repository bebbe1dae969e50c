#!/usr/bin/env bash
# Regenerates the README's pictures from the shipped sample data.
set -euo pipefail
cd "$(dirname "$0")/../.."
for example in project_point_cloud_to_plane_defined_by_point_normal filter_point_cloud_using_plane_proximity \
    pipeline_planar_surface_alignment pipeline_planar_surface_extraction; do
    cargo run --release --features render --example vitreous_examples -- --example "$example" --render "docs/images/$example.png"
done
