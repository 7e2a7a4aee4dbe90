// SPDX-License-Identifier: MIT
// Neighbour search of the PSE (stage 5, pse.cpp): vortons binned into cells of edge = the cut-off, sorted
// (stable radix sort), a sorted snapshot of their geometry, and per cell its targets in compact clusters
// of kPseLanes with the list of the sources within the cut-off of each cluster's box. See
// pse_partition.cpp.
#pragma once

#include "core/particle_sets.h"
#include "physics/physics_scratch.h"

namespace vorton::detail {

/// Targets per cluster = lanes of the exchange kernel (pse.cpp).
constexpr int kPseLanes = 16;

/// Bins positions into cells of edge `cell` (>= cut-off) with a stable radix sort; fills *p (keys, order,
/// occupied cells).
void BuildPsePartition(const Vec3Array& pos, float cell, PsePartition* p);

/// Everything the exchange reads for kernel width sigma (cut-off kPseCutoff sigma): the partition, the
/// sorted snapshot of positions and volumes, the 9 neighbour rows of every cell, the clusters and their
/// source lists.
void BuildPseNeighbours(const VortonSet& vs, float sigma, PsePartition* p);

}  // namespace vorton::detail
