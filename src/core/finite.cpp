// SPDX-License-Identifier: MIT
// Finiteness scans of particle arrays (see finite.h).
#include "core/finite.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/parallel.h"

namespace vorton::detail {

std::size_t FirstNonFinite(const std::vector<float>& a) {
    constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
    // Branch-free scan of the exponent bits (vectorises), in parallel chunks; the lowest bad index wins
    // (min is exact, so the answer does not depend on the thread count). Runs after every stage over every
    // particle, so it must cost next to nothing.
    const float* data = a.data();
    auto leaf = [data](std::size_t b, std::size_t e) {
        std::uint32_t bad = 0;
        for (std::size_t i = b; i < e; ++i) bad |= NonFiniteBit(data[i]);
        if (!bad) return kNone;
        for (std::size_t i = b; i < e; ++i)
            if (!std::isfinite(data[i])) return i;
        return kNone;
    };
    return ReduceHalving<std::size_t>(0, a.size(), 1 << 15, leaf,
                                      [](std::size_t l, std::size_t r) { return std::min(l, r); });
}

std::size_t FirstNonFinite(const Vec3Array& a) {
    return std::min({FirstNonFinite(a.x), FirstNonFinite(a.y), FirstNonFinite(a.z)});
}

}  // namespace vorton::detail
