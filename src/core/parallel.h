// SPDX-License-Identifier: MIT
// Deterministic parallel helpers (SPEC §12, STYLE "Determinism rules").
//  * ParallelChunks: a loop over fixed-size chunks; the chunking never depends on the thread count, and
//    each chunk writes only its own items.
//  * ReduceHalving: the seed's recursive halving with tbb::parallel_invoke; the split points depend only
//    on the range, and the two halves are combined in fixed order, so the bits never depend on threads.
// All helpers must be called from inside the simulation's task_arena (Simulation::Step does that).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_invoke.h>
#include <oneapi/tbb/partitioner.h>

namespace vorton::detail {

/// Default chunk of particles per task: large enough to amortise scheduling, small enough to balance.
constexpr std::size_t kParticleChunk = 512;

/// Calls body(begin, end) for consecutive chunks [c*chunk, min(n, (c+1)*chunk)) in parallel.
template <class Body>
void ParallelChunks(std::size_t n, std::size_t chunk, const Body& body) {
    if (n == 0) return;
    const std::size_t chunks = (n + chunk - 1) / chunk;
    if (chunks == 1) {
        body(std::size_t(0), n);
        return;
    }
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, chunks, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t c = r.begin(); c != r.end(); ++c) body(c * chunk, std::min(n, (c + 1) * chunk));
        },
        tbb::simple_partitioner());
}

/// The indices i in [0, n) with pred(i), ascending, into *out: counted per fixed chunk in parallel, then
/// written in parallel at each chunk's offset (no serial scan; the result does not depend on threads).
/// `counts` is caller scratch (reused across calls).
template <class Pred>
void CompactIndices(std::size_t n, std::size_t chunk, const Pred& pred, std::vector<std::uint32_t>* out,
                    std::vector<std::uint32_t>* counts) {
    const std::size_t chunks = (n + chunk - 1) / chunk;
    counts->assign(chunks + 1, 0);
    ParallelChunks(n, chunk, [&](std::size_t b, std::size_t e) {
        std::uint32_t c = 0;
        for (std::size_t i = b; i < e; ++i) c += pred(i) ? 1u : 0u;
        (*counts)[b / chunk + 1] = c;
    });
    for (std::size_t c = 0; c < chunks; ++c) (*counts)[c + 1] += (*counts)[c];
    out->resize((*counts)[chunks]);
    ParallelChunks(n, chunk, [&](std::size_t b, std::size_t e) {
        std::uint32_t at = (*counts)[b / chunk];
        if (at == (*counts)[b / chunk + 1]) return;
        for (std::size_t i = b; i < e; ++i)
            if (pred(i)) (*out)[at++] = std::uint32_t(i);
    });
}

/// Deterministic reduction over [begin, end): leaf(b, e) -> T on ranges of at most `grain` items,
/// combine(left, right) -> T in fixed order.
template <class T, class Leaf, class Combine>
T ReduceHalving(std::size_t begin, std::size_t end, std::size_t grain, const Leaf& leaf, const Combine& combine) {
    const std::size_t span = end - begin;
    if (span <= grain) return leaf(begin, end);
    const std::size_t middle = begin + span / 2;
    T left{}, right{};
    tbb::parallel_invoke([&] { left = ReduceHalving<T>(begin, middle, grain, leaf, combine); },
                         [&] { right = ReduceHalving<T>(middle, end, grain, leaf, combine); });
    return combine(left, right);
}

}  // namespace vorton::detail
