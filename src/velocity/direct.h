// SPDX-License-Identifier: MIT
// Direct summation of the Biot-Savart kernel: every source acts on every target. O(N M).
// Vectorised across targets in blocks of 16 (target_clones AVX-512 / AVX2 / default); each lane sums the
// sources in the same order as the scalar loop, so the bits are identical on every ISA and thread count.
#pragma once

#include <cstddef>

#include "velocity/kernel.h"

namespace vorton::detail {

/// Velocity at `count` targets (SoA). Overwrites u. Parallel over fixed chunks of targets.
void DirectVelocity(const SourceSet& src, const float* tx, const float* ty, const float* tz, std::size_t count,
                    float* ux, float* uy, float* uz);
inline void DirectVelocity(const SourceSet& src, const Vec3Array& targets, Vec3Array* u) {
    u->resize(targets.size());
    DirectVelocity(src, targets.x.data(), targets.y.data(), targets.z.data(), targets.size(), u->x.data(),
                   u->y.data(), u->z.data());
}
/// Same sum over the source range [begin, end) only, accumulated into u (no parallelism; for callers that
/// already run in parallel, e.g. treecode leaves).
void DirectVelocityRangeSerial(const SourceSet& src, std::size_t begin, std::size_t end, const float* tx,
                               const float* ty, const float* tz, std::size_t count, float* ux, float* uy, float* uz);

}  // namespace vorton::detail
