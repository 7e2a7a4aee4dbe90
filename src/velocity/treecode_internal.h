// SPDX-License-Identifier: MIT
// Private layout of the treecode (treecode.cpp builds it, treecode_query.cpp walks it). See treecode.cpp
// for the method and its sources.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>


#include "core/radix_sort.h"
#include "velocity/treecode.h"

namespace vorton::detail {

constexpr std::uint64_t kOutsideKey = ~std::uint64_t(0);

/// One source as the kernel reads it (position, strength a = omega r^3 / 3, core rho^2 and 1/rho^3).
struct alignas(32) TreeSource {
    float x, y, z, ax, ay, az, rho2, inv;
};

/// A supervorton with its dipole correction: centroid, A, w = eps D, D (row-major), core.
struct TreeDipole {
    float cx, cy, cz, ax, ay, az, wx, wy, wz;
    float d[9];
    float rho2, inv;
};

/// One cell of the pyramid as the walk reads it (32 bytes, two per cache line).
struct alignas(32) TreeNode {
    float cx, cy, cz;     ///< Centroid c.
    float size2;          ///< (Longest side of the box of the cell's sources)^2.
    float bmax2;          ///< (Radius of that box about c)^2, rounded up.
    std::uint32_t first;  ///< First child (global index); unused for leaves.
    std::uint32_t sbeg;   ///< First source of the sorted set; the cell owns [sbeg, sbeg + count).
    std::uint32_t countKids;  ///< count << 4 | number of children (0 for a leaf).
    std::uint32_t Count() const { return countKids >> 4; }
    std::uint32_t Kids() const { return countKids & 15u; }
};

/// Geometry of the leaf layer: cells per axis and the Morton depth (2^depth >= cells on every axis).
struct LeafGeometry {
    float min[3] = {0, 0, 0};
    float invCell[3] = {0, 0, 0};
    int cells[3] = {1, 1, 1};
    bool collapsed[3] = {true, true, true};
    int depth = 0;

    void Set(const UniformGrid& g);
    /// Morton key of the leaf cell holding p; kOutsideKey beyond the grid by over half a cell (or NaN).
    std::uint64_t Key(float px, float py, float pz) const;
    /// key[i] = Key(x[i], y[i], z[i]) for i in [begin, end), vectorised.
    void Keys(const float* x, const float* y, const float* z, std::size_t begin, std::size_t end,
              std::uint64_t* key) const;
    /// Axis a's bits of Key for coordinate p (0 on a collapsed axis), or kOutsideKey.
    std::uint64_t AxisKey(int a, float p) const;
};


/// Build-time moments in double (reduced over children in fixed order).
struct TreeMoments {
    double w, c[3], a[3], d[9];
    float lo[3], hi[3];
};

/// Per-thread gather lists of one target block (capacity kept across blocks and calls).
struct TreeScratch {
    std::vector<TreeSource> mono;  ///< Supervortons and original vortons: the first monoCount entries.
    std::size_t monoCount = 0;
    std::vector<TreeDipole> dip;   ///< Dipole-corrected supervortons.
    std::vector<std::uint32_t> stack;
    std::uint64_t statMono = 0, statDip = 0, statOrig = 0;
};

class TreeCode {
public:
    LeafGeometry geom;
    LeafMode leaf = LeafMode::Super;
    bool dipole = false;  ///< Dipole correction of accepted cells (SetTreeDipole).
    std::size_t sourceCount = 0;      ///< Size of the set the tree was built from.
    std::size_t inside = 0;           ///< Sorted sources [0, inside) lie in the grid, the rest are outliers.
    std::vector<TreeSource> sorted;   ///< Sources in Morton order of their leaf cell, then outliers.
    std::vector<TreeNode> nodes;      ///< All layers, root first; children contiguous in the layer below.
    std::vector<TreeSource> payload;  ///< Supervorton of each node (the source itself for one-source cells).
    std::vector<TreeDipole> dipoles;  ///< Dipole form of each node (when `dipole`).
    /// nodes' cx, cy, cz, size2, bmax2 as five arrays (+ kGeometryPad zeros): the walk tests 8 siblings at once.
    std::vector<float> geometry[5];
    static constexpr std::size_t kGeometryPad = 8;
    int layers = 0;

    // Build scratch.
    std::vector<std::uint64_t> key, keyTmp;
    std::vector<std::uint32_t> idx, idxTmp, hist;
    std::vector<std::uint64_t> layerKey[2];
    std::vector<std::uint32_t> layerStart[64];  ///< Per layer: run starts in the layer below (or the sources).
    std::vector<std::size_t> layerOffset;
    std::vector<TreeMoments> mom;

    // Query scratch (TreeVelocity is not reentrant on one tree).
    mutable std::vector<std::uint64_t> tkey, tkeyTmp;
    mutable std::vector<std::uint32_t> tidx, tidxTmp, thist, blockStart;
    mutable std::vector<std::uint64_t> axisKey[3];  ///< Per-axis key bits of grid nodes (Query with nodesOf).
    /// One scratch per slot of the calling arena (this_task_arena::current_thread_index), created and
    /// reserved serially before the walk to the largest list any block needed so far: a warm query allocates
    /// nothing whichever thread happens to take the block that needs the most (the high-water mark is a
    /// property of the data, not of the schedule).
    mutable std::vector<TreeScratch> scratch;
    mutable std::size_t reserveMono = 0, reserveDip = 0, reserveStack = 0;
    mutable TreeStats stats;

    void Build(const SourceSet& src, const UniformGrid& grid, LeafMode mode);
    void Query(float theta, const Vec3Array& targets, const std::uint8_t* need, const UniformGrid* nodesOf,
               Vec3Array* u) const;

private:
    void ReduceLeaf(std::size_t g, std::uint32_t b, std::uint32_t e);
    void ReduceParent(std::size_t g);
    void Finish(std::size_t g);
    /// The interaction lists (s.mono, s.dip) of the block of m targets p*.
    void WalkBlock(TreeScratch& s, const float* px, const float* py, const float* pz, std::size_t m, float theta2,
                   bool original) const;
    /// acc[k] = 1 when cell g + k passes the opening criterion (size < theta d, bmax < d) for the box lo..hi.
    void Accepted8(std::uint32_t g, const float lo[3], const float hi[3], float theta2, std::int32_t* acc) const;
    /// WalkBlock for supervorton leaves without dipoles (the default), branch-free.
    void WalkSuper(TreeScratch& s, const float lo[3], const float hi[3], float theta2) const;
    /// The lists of s summed at the m targets p* (padded to whole SIMD blocks) into o*.
    void SumBlock(const TreeScratch& s, const float* px, const float* py, const float* pz, std::size_t m, float* ox,
                  float* oy, float* oz) const;
};

}  // namespace vorton::detail
