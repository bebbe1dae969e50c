#!/usr/bin/env bash
# Runs every fuzz target for SECONDS each (default 60) under a 2 GiB memory
# limit, seeded from ../shared/data/ply-corpus (copied into the ignored
# fuzz/corpus/ at run time). Crashes land in fuzz/artifacts/<target>/; turn
# each into a regression file under tests/fuzz-regressions/.
#
#   fuzz/run.sh [seconds]
#
# Needs cargo-fuzz (installed from crates.io when missing). cargo-fuzz drives
# libFuzzer through rustc flags that stable rustc takes with RUSTC_BOOTSTRAP=1.
set -euo pipefail
cd "$(dirname "$0")"
seconds=${1:-60}
command -v cargo-fuzz >/dev/null || cargo install --locked cargo-fuzz
export RUSTC_BOOTSTRAP=1
seeds=../../shared/data/ply-corpus
for target in ply_header ply_binary ply_ascii ply_mesh; do
    mkdir -p "corpus/$target" "artifacts/$target"
    if [ -d "$seeds" ]; then
        find "$seeds" -type f ! -name '*.json' -size -200k -exec cp -n {} "corpus/$target/" \;
    fi
    echo "=== $target for ${seconds}s"
    cargo fuzz run --sanitizer none "$target" "corpus/$target" -- \
        -max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10 \
        -artifact_prefix="artifacts/$target/" -print_final_stats=1 2>&1 |
        grep -E '^#[0-9]+.*(DONE|cov:)|stat::|ERROR|SUMMARY|panicked|Test unit written' | tail -8
done
