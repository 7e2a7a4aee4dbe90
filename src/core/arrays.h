// SPDX-License-Identifier: MIT
// Structure-of-arrays storage for 3-vectors (particles and grid fields).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "vorton/math.h"
#include "vorton/span.h"

namespace vorton::detail {

/// 1 when x is inf or NaN (all exponent bits set), else 0: branch-free, so a loop that writes particle
/// values can check them as it goes (it vectorises, and needs no second pass over the arrays).
inline std::uint32_t NonFiniteBit(float x) {
    std::uint32_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    return std::uint32_t((bits & 0x7f800000u) == 0x7f800000u);
}

struct Vec3Array {
    std::vector<float> x, y, z;

    std::size_t size() const { return x.size(); }
    void resize(std::size_t n) { x.resize(n); y.resize(n); z.resize(n); }
    void assign(std::size_t n, float v) { x.assign(n, v); y.assign(n, v); z.assign(n, v); }
    void reserve(std::size_t n) { x.reserve(n); y.reserve(n); z.reserve(n); }
    void clear() { x.clear(); y.clear(); z.clear(); }
    void push_back(Vec3 v) { x.push_back(v.x); y.push_back(v.y); z.push_back(v.z); }
    Vec3 get(std::size_t i) const { return {x[i], y[i], z[i]}; }
    void set(std::size_t i, Vec3 v) { x[i] = v.x; y[i] = v.y; z[i] = v.z; }
    void add(std::size_t i, Vec3 v) { x[i] += v.x; y[i] += v.y; z[i] += v.z; }
    Vec3Span view() const {
        return {Span<const float>(x.data(), x.size()), Span<const float>(y.data(), y.size()),
                Span<const float>(z.data(), z.size())};
    }
    std::size_t bytes() const { return 3 * x.capacity() * sizeof(float); }
};

}  // namespace vorton::detail
