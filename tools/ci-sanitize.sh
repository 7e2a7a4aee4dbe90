#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# ASan + UBSan (-fno-sanitize-recover=all) build with clang running the whole test suite. The same build
# tree holds the libFuzzer targets (tools/ci-fuzz.sh), so CI compiles the instrumented library once.
# TSan is not run: Debian's oneTBB is a prebuilt, uninstrumented library, so TSan reports false races
# inside TBB's scheduler (its synchronisation is invisible to TSan). Race freedom is instead shown by the
# determinism suite (bit-identical state for 1-16 threads, every step) and by construction (docs/determinism.md).
set -euo pipefail
cd "$(dirname "$0")/.."
VORTON_SETUP_EXTRA="clang libclang-rt-14-dev" bash tools/setup-debian.sh
cmake -S . -B build-san -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DVORTON_SANITIZE=ON -DVORTON_FUZZ=ON -DVORTON_BUILD_BENCH=OFF
cmake --build build-san -j2
# Leak checking is off: Mesa's llvmpipe (OSMesa, demo tests) keeps allocations alive until exit by design.
ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-san --output-on-failure -j2 ${VORTON_SANITIZE_CTEST_ARGS:-}
