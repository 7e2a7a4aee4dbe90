// SPDX-License-Identifier: MIT
// Scratch state of the physics stages (stretching, baroclinic, combustion, PSE), kept in
// Simulation::Impl across steps so that a step allocates nothing after warm-up. Buffers of a disabled
// stage are never touched and stay empty (pay for what you use).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/arrays.h"
#include "grid/uniform_grid.h"

namespace vorton::detail {

/// Neighbour partition of the vortons for PSE: cells of edge >= the PSE cut-off, vortons sorted by cell
/// with a stable radix (counting) sort, so every vorton finds all partners within the cut-off in the 27
/// cells around its own. Cell keys are linear indices i + nx (j + ny k) with i, j, k >= 1, so the three
/// cells i-1..i+1 of a row are one contiguous key range.
struct PsePartition {
    float cell = 0.0f;                  ///< Cell edge (m) = cut-off radius.
    std::uint64_t nx = 0, ny = 0, nz = 0;
    std::vector<std::uint64_t> key;     ///< Cell key per vorton (id order), then scratch of the sort.
    std::vector<std::uint64_t> keyTmp;
    std::vector<std::uint32_t> order;   ///< Sorted slot -> vorton id (stable: ids ascending within a cell).
    std::vector<std::uint32_t> orderTmp;
    std::vector<std::uint32_t> count;   ///< Radix histograms (RadixSortKeys).
    std::vector<std::uint64_t> cellKey;     ///< Occupied cells, ascending key.
    std::vector<std::uint32_t> cellStart;   ///< Slots of cell c: [cellStart[c], cellStart[c+1]).
    std::vector<std::uint32_t> rowRun;      ///< Per cell, the slots [b, e) of its 9 neighbour rows (18 values).
    // Target clusters (pse_partition.cpp): the targets of a cell in groups of at most kPseLanes, each with the
    // list of the sources of its 9 rows within the cut-off of the group's box, in row order.
    std::vector<std::uint32_t> cellCluster;   ///< First cluster of cell c (cells + 1 values).
    std::vector<std::uint32_t> clusterSlot;   ///< Target slots, grouped by cluster (cell c's from cellStart[c]).
    std::vector<std::uint32_t> clusterList;   ///< Source list of cluster k starts at listStart[k]...
    std::vector<std::uint32_t> listStart;     ///< ...(upper-bound layout: cell-level capacity per cluster)
    std::vector<std::uint32_t> listCount;     ///< ...and holds listCount[k] sorted slots.
    // Sorted snapshot (structure of arrays) read by the exchange; the result is written to the vortons.
    std::vector<float> x, y, z, vol;
    std::vector<float> f[3];
    std::vector<float> delta[3];        ///< Exchange sum per sorted slot (before the coefficient).
};

struct PhysicsScratch {
    // Stretching.
    Vec3Array stretchRate;                 ///< d omega / dt per vorton (1/s^2).
    std::vector<float> strength;           ///< r^3 / 3 per vorton (source strength / omega / 4 pi).
    std::vector<std::uint8_t> outsideFlag;
    std::vector<std::uint32_t> outside;    ///< Vortons outside the velocity grid (analytic Jacobian).
    Vec3Array outsidePos, outsideVort, outsideRate;
    std::size_t stretchCapped = 0;         ///< Vortons whose change hit Settings::stretchLimit last step.
    /// curl u at the vortons from the Jacobian the stretching pass interpolated (relaxation on), valid for
    /// the relaxation of the same sub-step, which consumes it (0 for vortons outside the grid: outsideFlag).
    Vec3Array curl;
    bool curlValid = false;
    // PSE.
    PsePartition pse;
    float pseSigma = 0.0f;                 ///< Core width sigma of the last PSE (m).
    int pseSubsteps = 0;                   ///< Sub-steps of the last PSE (explicit stability).
    // Baroclinic: density deviation rho' on the grid nodes and its gradient.
    std::vector<float> density, gradRho[3];
    std::vector<float> splatValue;
    SlabBins densityBins;  ///< Vortons by z-slab for the deterministic density splat.
};

}  // namespace vorton::detail
