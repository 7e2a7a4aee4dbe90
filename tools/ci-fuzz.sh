#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the libFuzzer targets with clang and runs each for FUZZ_SECONDS (default 60). Seed corpus for the
# scene parser: scenes/*.json and fuzz/corpus_scene/ (past findings). Crashes are saved under build-san/fuzz-run/crashes/ and fail the run.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-60}
VORTON_SETUP_EXTRA="clang libclang-rt-14-dev" bash tools/setup-debian.sh
# The sanitizer build tree (tools/ci-sanitize.sh) when it exists; configured the same way otherwise.
cmake -S . -B build-san -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DVORTON_SANITIZE=ON -DVORTON_FUZZ=ON -DVORTON_BUILD_BENCH=OFF
cmake --build build-san -j2 --target fuzz_scene fuzz_api
mkdir -p build-san/fuzz-run/crashes build-san/fuzz-run/corpus_scene build-san/fuzz-run/corpus_api
cp scenes/*.json fuzz/corpus_scene/* build-san/fuzz-run/corpus_scene/
cp fuzz/corpus_api/* build-san/fuzz-run/corpus_api/
for t in scene api; do
    echo "fuzz_$t: ${seconds}s"
    # A fixed seed (FUZZ_SEED, default 1) makes the CI run reproducible; vary it for longer local campaigns.
    ./build-san/fuzz/fuzz_$t -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=4096 \
        -artifact_prefix=build-san/fuzz-run/crashes/ -print_final_stats=1 build-san/fuzz-run/corpus_$t 2>&1 | tail -n 12
done
