// SPDX-License-Identifier: MIT
// Free-space Dirichlet values for the Poisson path (SPEC §3): the vector potential of the vortons,
//
//   A(x) = 1/(4 pi) Sum_p alpha_p G(|x - x_p|),   alpha = omega V,
//
// with the core consistent with the mollified velocity kernel of kernel.h (u = curl A reproduces
// K = 1/rho^3 inside the core): G = 1/d for d >= rho, (3 - d^2/rho^2) / (2 rho) inside (a uniform ball of
// vorticity of radius rho). Collapsed grids use the 2-D (-ln d / (2 pi), per unit depth) or 1-D (-|d|/2)
// Green's function with d -> sqrt(d^2 + rho^2).
//
// The sum runs over O(M^(2/3)) boundary nodes; at 64k vortons the direct O(N M^(2/3)) sum costs ~1e9
// interactions, so far sources are aggregated in a pyramid of blocks over the grid (a Barnes-Hut treecode,
// J. Barnes & P. Hut, Nature 324, 1986) with monopole, dipole and quadrupole moments of each component:
//
//   A ~ M / R + D.R / R^3 + (3 R.Q.R - R^2 tr Q) / (2 R^5),   R = x - c,
//
// accepted when block radius / R < theta and R clears the radius plus the largest core in the block
// (there G = 1/d exactly). theta = 0 is the exact direct sum. Independent of the treecode module.
#pragma once

#include <cstdint>
#include <vector>

#include "core/arrays.h"
#include "grid/uniform_grid.h"
#include "velocity/kernel.h"

namespace vorton::detail {

class FreeSpacePotential {
public:
    static constexpr int kTile = 64;  ///< Max targets per tile (four SIMD blocks of 16).

    /// Bins the sources into blocks over `grid` and computes the moments (deterministic, parallel).
    void Build(const SourceSet& src, const UniformGrid& grid);
    /// A at targets grouped in tiles: tile t holds targets tileStart[t] .. tileStart[t+1] (at most kTile,
    /// spatially compact for efficiency). Overwrites a{x,y,z}[target]. Parallel over fixed chunks of tiles;
    /// each tile's sum order depends only on the tile, so the bits never depend on the thread count.
    void Evaluate(const float* tx, const float* ty, const float* tz, const std::vector<std::uint32_t>& tileStart,
                  double theta, double* ax, double* ay, double* az) const;

private:
    struct Block {
        double c[3];      ///< Expansion centre (geometric block centre).
        double radius;    ///< max |y| over members (bounds clamped outliers too).
        double rhoMax;    ///< Largest core radius of the members.
        std::uint32_t count;
        double m[3];      ///< Monopole per component: Sum a_c.
        double d[3][3];   ///< Dipole d[c][i] = Sum a_c y_i, y = x_p - centre.
        double q[3][6];   ///< Quadrupole Sum a_c y_i y_j (xx, yy, zz, xy, xz, yz).
    };
    static constexpr int kRecord = 40;  ///< Floats per far-field record (36 used; see Far16).
    struct Level {
        int n[3];
        std::vector<Block> blocks;
        std::vector<float> records;  ///< kRecord floats per block, the form Far16 evaluates.
    };

    void DirectScalar(std::size_t b, std::size_t e, const double x[3], double acc[3]) const;
    void Tile(const float* tx, const float* ty, const float* tz, std::uint32_t b, std::uint32_t e, double theta,
              double* ax, double* ay, double* az) const;

    UniformGrid mGrid;
    int mActive = 0;
    double mBlockSize[3] = {0, 0, 0};
    std::vector<Level> mLevels;              ///< [0] = leaves; [0, mLevelCount) in use.
    std::size_t mLevelCount = 0;
    std::vector<std::uint32_t> mStart;       ///< Leaf l holds sorted sources mStart[l] .. mStart[l+1].
    std::vector<std::uint32_t> mOrder;       ///< Sorted source index.
    std::vector<std::uint32_t> mLeafOf, mFill;
    // Sources in leaf order (contiguous per leaf), float SoA for the vectorised near field:
    // position, a = alpha / 4 pi, rho^2, 1 / rho^2 and 1 / (2 rho) of the core.
    std::vector<float> mX, mY, mZ, mAx, mAy, mAz, mRho2, mInvRho2, mHalfInvRho;
};

}  // namespace vorton::detail
