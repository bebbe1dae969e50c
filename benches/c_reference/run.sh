#!/usr/bin/env bash
# The C reference kernels beside vitreous's plane benches, in one run:
# builds them with gcc -O3 (baseline and -march=native), runs them on the
# benches' own 1M-point scene, then runs the matching criterion benches.
#
# benches/c_reference/run.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cargo run --quiet --release --example bench_cloud -- "$work/scene.ply"
gcc -O3 -fopenmp benches/c_reference/plane_kernels.c -o "$work/baseline" -lm
gcc -O3 -march=native -fopenmp benches/c_reference/plane_kernels.c -o "$work/native" -lm
echo "-- gcc -O3"
OMP_NUM_THREADS=2 "$work/baseline" "$work/scene.ply"
echo "-- gcc -O3 -march=native"
OMP_NUM_THREADS=2 "$work/native" "$work/scene.ply"
echo "-- vitreous"
cargo bench --bench plane_skills -- 'project_onto_plane/1000000|filter_by_plane_distance/1000000' 2>&1 |
    grep -E '^[a-z_]+/|time:' | grep -v '%'
