// SPDX-License-Identifier: MIT
// Counter-based random numbers: a pure function of (seed, step, particle id, stream), so emission and
// noise are identical for any thread count and any evaluation order (no generator state to share).
#pragma once

#include <cstdint>

namespace vorton::detail {

/// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
constexpr std::uint64_t Mix64(std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

constexpr std::uint64_t CounterHash(std::uint64_t seed, std::uint64_t step, std::uint64_t id, std::uint64_t stream) {
    return Mix64(Mix64(Mix64(Mix64(seed) ^ step) ^ id) ^ stream);
}

/// Uniform float in [0, 1) from 24 random bits (exactly representable).
constexpr float Uniform01(std::uint64_t seed, std::uint64_t step, std::uint64_t id, std::uint64_t stream) {
    return float(CounterHash(seed, step, id, stream) >> 40) * (1.0f / 16777216.0f);
}

/// Uniform float in [-1, 1).
constexpr float UniformSigned(std::uint64_t seed, std::uint64_t step, std::uint64_t id, std::uint64_t stream) {
    return 2.0f * Uniform01(seed, step, id, stream) - 1.0f;
}

}  // namespace vorton::detail
