// SPDX-License-Identifier: MIT
// Structure-of-arrays storage for 3-vectors (particles and grid fields).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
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

/// An axis-aligned box; empty (lo > hi) as initialised. Min and max are exact, so merging boxes in any order
/// gives the same bits.
struct Bounds {
    static constexpr float kInf = std::numeric_limits<float>::infinity();
    float lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
    bool Empty() const { return !(lo[0] <= hi[0]); }
    void Merge(const Bounds& b) {
        for (int a = 0; a < 3; ++a) {
            lo[a] = b.lo[a] < lo[a] ? b.lo[a] : lo[a];
            hi[a] = b.hi[a] > hi[a] ? b.hi[a] : hi[a];
        }
    }
};

/// 16 lanes of Bounds for a pass over particles: lane l takes particle l of each block of 16, so the loop
/// over the lanes vectorises (branch-free selects); Fold() is the box of every particle added.
struct LaneBounds16 {
    static constexpr int kLanes = 16;
    float lo[3][kLanes], hi[3][kLanes];
    LaneBounds16() {
        for (int a = 0; a < 3; ++a)
            for (int l = 0; l < kLanes; ++l) {
                lo[a][l] = Bounds::kInf;
                hi[a][l] = -Bounds::kInf;
            }
    }
    /// Adds (x, y, z) to lane l when `in` (& rather than a branch, so that callers' lane loops vectorise).
    void Add(int l, float x, float y, float z, bool in = true) {
        const float v[3] = {x, y, z};
        for (int a = 0; a < 3; ++a) {
            lo[a][l] = (in & (v[a] < lo[a][l])) ? v[a] : lo[a][l];
            hi[a][l] = (in & (v[a] > hi[a][l])) ? v[a] : hi[a][l];
        }
    }
    Bounds Fold() const {
        Bounds b;
        for (int l = 0; l < kLanes; ++l) {
            Bounds lane;
            for (int a = 0; a < 3; ++a) {
                lane.lo[a] = lo[a][l];
                lane.hi[a] = hi[a][l];
            }
            b.Merge(lane);
        }
        return b;
    }
};

/// The cell holding coordinate t (in cell units) among n >= 1 cells: floor(t) clamped to [0, n - 1], without
/// ever converting an out-of-range float to int (undefined behaviour): NaN, which a grid of infinite extent
/// gives (inf / inf; found by fuzzing), maps to cell 0. The same value as the clamp for every finite t.
inline int CellIndex(double t, int n) {
    if (!(t >= 1.0)) return 0;  // below the second cell, or NaN
    if (!(t < double(n))) return n - 1;
    return int(t);
}

/// v.resize(n), reserving a quarter more when the capacity must grow: buffers resized to an exact size that
/// drifts up from step to step (the treecode's cell arrays) then reallocate a few times instead of at every
/// small growth (a reallocation of the 64k-vorton tree's buffers costs ~40 ms of page faults and copying, a
/// frame hitch). push_back-grown lists already grow geometrically and need no such help.
template <class T>
void ResizeWithHeadroom(std::vector<T>& v, std::size_t n) {
    if (n > v.capacity()) v.reserve(n + n / 4);
    v.resize(n);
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
