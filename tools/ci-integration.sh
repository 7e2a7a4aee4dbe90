#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Integration check (issue 8): the library as a game project consumes it.
#  1. install the built library to a temporary prefix (cmake --install);
#  2. configure + build examples/find_package_consumer against that prefix and run it (C++ and C API);
#  3. configure + build examples/add_subdirectory_consumer from the source tree and run it, then the same
#     project with FetchContent from a local archive of the sources (git archive HEAD: committed files).
# Usage: tools/ci-integration.sh [build dir, default build]   (the build dir must be built already)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
work="$(mktemp -d "${TMPDIR:-/tmp}/vorton-integration.XXXXXX")"
trap 'rm -rf "$work"' EXIT
jobs="${VORTON_JOBS:-2}"
start=$(date +%s)
step() { echo "--- integration: $1 ($(( $(date +%s) - start )) s)"; }

step "install $build to a temporary prefix"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/lib/cmake/vorton/vortonConfig.cmake" || test -f "$work/prefix/lib64/cmake/vorton/vortonConfig.cmake"
test -f "$work/prefix/include/vorton/vorton.h"

step "find_package consumer against the installed package"
cmake -S "$root/examples/find_package_consumer" -B "$work/find" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/find-configure.log" || { cat "$work/find-configure.log"; exit 1; }
grep "vorton " "$work/find-configure.log" || true
cmake --build "$work/find" -j"$jobs" > "$work/find-build.log" || { cat "$work/find-build.log"; exit 1; }
"$work/find/consumer" | tee "$work/find.out"
if [ -x "$work/find/consumer_c" ]; then
    "$work/find/consumer_c"
else
    echo "FAIL: the installed package has no C API (vorton::vorton_c)"
    exit 1
fi

step "add_subdirectory consumer (tests/bench/demo off)"
cmake -S "$root/examples/add_subdirectory_consumer" -B "$work/sub" -DCMAKE_BUILD_TYPE=Release \
    -DVORTON_SOURCE_DIR="$root" > "$work/sub-configure.log" || { cat "$work/sub-configure.log"; exit 1; }
cmake --build "$work/sub" -j"$jobs" > "$work/sub-build.log" || { cat "$work/sub-build.log"; exit 1; }
"$work/sub/game" | tee "$work/sub.out"
# Same sources, same flags: the installed library and the one built in the game's tree give the same bits.
hash_of() { grep -o 'state-hash [0-9a-f]*' "$1"; }
if [ "$(hash_of "$work/find.out")" != "$(hash_of "$work/sub.out")" ]; then
    echo "FAIL: installed package and add_subdirectory build give different state hashes"
    exit 1
fi

step "FetchContent consumer (local archive of the committed sources)"
git -C "$root" archive --format=tar.gz --prefix=vorton/ -o "$work/vorton-src.tar.gz" HEAD
cmake -S "$root/examples/add_subdirectory_consumer" -B "$work/fetch" -DCMAKE_BUILD_TYPE=Release \
    -DCONSUMER_USE_FETCHCONTENT=ON -DVORTON_FETCH_URL="file://$work/vorton-src.tar.gz" \
    > "$work/fetch-configure.log" || { cat "$work/fetch-configure.log"; exit 1; }
cmake --build "$work/fetch" -j"$jobs" > "$work/fetch-build.log" || { cat "$work/fetch-build.log"; exit 1; }
"$work/fetch/game" | tee "$work/fetch.out"
# The archive holds the committed sources: it must match when the work tree is clean (always in CI).
if [ -z "$(git -C "$root" status --porcelain)" ] && [ "$(hash_of "$work/fetch.out")" != "$(hash_of "$work/sub.out")" ]; then
    echo "FAIL: FetchContent build and add_subdirectory build give different state hashes"
    exit 1
fi

step "done"
