#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Regenerates the golden state hashes (tests/determinism/golden/golden_hashes.txt) after a change that
# alters bits on purpose: builds vorton-golden in BUILD_DIR (default build/, configured Release if it does
# not exist yet), reruns every case with --write, then checks the new table at 2 threads. Review the diff
# and say in the commit why the bits changed.
#
#   tools/update-golden-hashes.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
if [ ! -f "$build/CMakeCache.txt" ]; then
    cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" -j2 --target vorton-golden
golden="$build/tests/determinism/golden/vorton-golden"
"$golden" --threads 1 --write
"$golden" --threads 2
git --no-pager diff --stat -- tests/determinism/golden/golden_hashes.txt || true
