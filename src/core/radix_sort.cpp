// SPDX-License-Identifier: MIT
#include "core/radix_sort.h"

#include <algorithm>

#include "core/parallel.h"

namespace vorton::detail {

// Per-chunk histograms, offsets in (digit, chunk) order, per-chunk scatter: the unique stable order, for any
// thread count. A key above 2^bits (the treecode's kOutsideKey) takes the digits of 2^bits, so it sorts last,
// and is stored unchanged.
void RadixSortKeys(std::vector<std::uint64_t>& key, std::vector<std::uint32_t>& idx, std::vector<std::uint64_t>& keyTmp,
                   std::vector<std::uint32_t>& idxTmp, std::vector<std::uint32_t>& hist, int bits) {
    const std::size_t n = key.size();
    keyTmp.resize(n);
    idxTmp.resize(n);
    constexpr int kDigit = 11;
    constexpr std::size_t kBuckets = std::size_t(1) << kDigit, kChunk = 16384;
    const std::size_t chunks = (n + kChunk - 1) / kChunk;
    const std::uint64_t top = std::uint64_t(1) << bits, mask = kBuckets - 1;
    hist.resize(chunks * kBuckets);
    for (int shift = 0; shift <= bits; shift += kDigit) {
        ParallelChunks(chunks, 1, [&](std::size_t cb, std::size_t ce) {
            for (std::size_t c = cb; c < ce; ++c) {
                std::uint32_t* h = &hist[c * kBuckets];
                std::fill(h, h + kBuckets, 0u);
                for (std::size_t i = c * kChunk, e = std::min(n, i + kChunk); i < e; ++i)
                    ++h[(std::min(key[i], top) >> shift) & mask];
            }
        });
        std::uint32_t run = 0;
        for (std::size_t d = 0; d < kBuckets; ++d)
            for (std::size_t c = 0; c < chunks; ++c) {
                const std::uint32_t k = hist[c * kBuckets + d];
                hist[c * kBuckets + d] = run;
                run += k;
            }
        ParallelChunks(chunks, 1, [&](std::size_t cb, std::size_t ce) {
            for (std::size_t c = cb; c < ce; ++c) {
                std::uint32_t* h = &hist[c * kBuckets];
                for (std::size_t i = c * kChunk, e = std::min(n, i + kChunk); i < e; ++i) {
                    const std::uint32_t o = h[(std::min(key[i], top) >> shift) & mask]++;
                    keyTmp[o] = key[i];
                    idxTmp[o] = idx[i];
                }
            }
        });
        key.swap(keyTmp);
        idx.swap(idxTmp);
    }
}

}  // namespace vorton::detail
