#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the libFuzzer targets with clang and runs each for FUZZ_SECONDS (default 60). Seed corpus for the
# scene parser: scenes/*.json. Crashes are saved under build-fuzz/crashes/ and fail the run.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-60}
VORTON_SETUP_EXTRA="clang libclang-rt-14-dev" bash tools/setup-debian.sh
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DVORTON_FUZZ=ON -DVORTON_BUILD_TESTS=OFF -DVORTON_BUILD_BENCH=OFF -DVORTON_BUILD_DEMO=OFF -DVORTON_SANITIZE=ON
cmake --build build-fuzz -j2 --target fuzz_scene fuzz_api
mkdir -p build-fuzz/crashes build-fuzz/corpus_scene build-fuzz/corpus_api
cp scenes/*.json build-fuzz/corpus_scene/
cp fuzz/corpus_api/* build-fuzz/corpus_api/
for t in scene api; do
    echo "fuzz_$t: ${seconds}s"
    ./build-fuzz/fuzz/fuzz_$t -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=4096 \
        -artifact_prefix=build-fuzz/crashes/ -print_final_stats=1 build-fuzz/corpus_$t 2>&1 | tail -n 12
done
