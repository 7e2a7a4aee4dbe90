// SPDX-License-Identifier: MIT
// Stable parallel LSD radix sort of (key, index) pairs, shared by the treecode (Morton keys) and the PSE's
// cell partition: the unique stable order, for any thread count.
#pragma once

#include <cstdint>
#include <vector>

namespace vorton::detail {

/// Sorts (key[i], idx[i]) by key, stably (equal keys keep their order). Keys are < 2^bits; a larger key
/// (the treecode's kOutsideKey) sorts as 2^bits, i.e. last. keyTmp, idxTmp and hist are caller scratch.
void RadixSortKeys(std::vector<std::uint64_t>& key, std::vector<std::uint32_t>& idx, std::vector<std::uint64_t>& keyTmp,
                   std::vector<std::uint32_t>& idxTmp, std::vector<std::uint32_t>& hist, int bits);

}  // namespace vorton::detail
