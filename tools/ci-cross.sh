#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Cross-platform determinism in CI (docs/determinism.md): the golden state hashes
# (tests/determinism/golden/golden_hashes.txt) must come out of
#   1. an ARM64 build (Debian's g++-aarch64-linux-gnu, oneTBB :arm64) run under qemu-aarch64,
#   2. a clang build on x86-64 (Debian's clang 14; the x86-64 clones pick AVX-512 or AVX2 here),
#   3. the native gcc build (BUILD_DIR, default build/, if it holds vorton-golden) run under qemu-x86_64
#      with a CPU model without AVX, so the baseline (SSE2) clones run instead of the AVX-512 ones.
# Emulated runs use ONE thread: under qemu-user oneTBB's worker threads hang (a parallel_for in a
# two-thread arena never returns); the thread-count sweep is the native ctest's job. Only the library and
# vorton-golden are built, so this stays within a few minutes on 2 cores.
#
#   tools/ci-cross.sh [BUILD_DIR]      (as root or with sudo; packages are installed only when missing)
set -euo pipefail
cd "$(dirname "$0")/.."
native=${1:-build}
start=$(date +%s)
step() { echo "--- ci-cross: $1 ($(($(date +%s) - start)) s)"; }
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"

step "packages"
updated=0
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
    $SUDO dpkg --add-architecture arm64
    $SUDO apt-get update -qq
    updated=1
fi
packages=(g++-aarch64-linux-gnu qemu-user libtbb-dev:arm64 clang libeigen3-dev nlohmann-json3-dev cmake)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    echo "ci-cross: installing ${missing[*]}"
    [ "$updated" = 1 ] || $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
    echo "ci-cross: all packages present"
fi

# The library and the golden-hash runner only: no tests, bench, demo, C API or examples.
only_golden=(-DCMAKE_BUILD_TYPE=Release -DVORTON_WERROR=ON -DVORTON_BUILD_TESTS=OFF -DVORTON_BUILD_BENCH=OFF
             -DVORTON_BUILD_DEMO=OFF -DVORTON_BUILD_C_API=OFF -DVORTON_BUILD_EXAMPLES=OFF -DVORTON_INSTALL=OFF
             -DVORTON_BUILD_GOLDEN=ON)

step "ARM64 cross build (aarch64-linux-gnu-g++ $(aarch64-linux-gnu-g++ -dumpversion))"
cmake -S . -B build-arm64 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-aarch64-linux-gnu.cmake "${only_golden[@]}" >/dev/null
cmake --build build-arm64 -j2 --target vorton-golden
file build-arm64/tests/determinism/golden/vorton-golden | sed 's/, BuildID.*//'

step "ARM64 golden hashes under qemu-aarch64, 1 thread"
# ctest runs it through CMAKE_CROSSCOMPILING_EMULATOR (qemu-aarch64 -L /usr/aarch64-linux-gnu).
ctest --test-dir build-arm64 -L determinism --output-on-failure --timeout 900 -V

step "clang build on x86-64 ($(clang++ --version | head -n 1))"
cmake -S . -B build-clang -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ "${only_golden[@]}" >/dev/null
cmake --build build-clang -j2 --target vorton-golden
step "clang golden hashes, 1 and 2 threads"
ctest --test-dir build-clang -L determinism --output-on-failure

golden="$native/tests/determinism/golden/vorton-golden"
if [ -x "$golden" ]; then
    step "gcc build ($golden) under qemu-x86_64 -cpu Westmere (no AVX: baseline SSE2 clones), 1 thread"
    timeout 900 qemu-x86_64 -cpu Westmere "$golden" --threads 1
else
    step "skipped the baseline-ISA run: $golden not built"
fi
step "done"
