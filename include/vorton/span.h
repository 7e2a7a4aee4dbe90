// SPDX-License-Identifier: MIT
// A minimal read-only span (C++17 has no std::span). Valid until the next mutating call on its owner.
#pragma once

#include <cstddef>

#include "vorton/math.h"

namespace vorton {

template <class T>
class Span {
public:
    constexpr Span() = default;
    constexpr Span(T* data, std::size_t size) : mData(data), mSize(size) {}

    constexpr T* data() const { return mData; }
    constexpr std::size_t size() const { return mSize; }
    constexpr bool empty() const { return mSize == 0; }
    constexpr T& operator[](std::size_t i) const { return mData[i]; }
    constexpr T* begin() const { return mData; }
    constexpr T* end() const { return mData + mSize; }

private:
    T* mData = nullptr;
    std::size_t mSize = 0;
};

/// Three parallel arrays (structure of arrays) seen as a span of vectors.
struct Vec3Span {
    Span<const float> x, y, z;

    std::size_t size() const { return x.size(); }
    Vec3 operator[](std::size_t i) const { return {x[i], y[i], z[i]}; }
};

}  // namespace vorton
