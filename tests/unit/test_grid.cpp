// SPDX-License-Identifier: MIT
// Uniform grid (SPEC §2.1): fit rules, trilinear interpolation and central-difference Jacobian exact on
// linear fields (to float round-off), splatting conserves totals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/parallel.h"
#include "grid/uniform_grid.h"
#include "test_util.h"

using namespace vorton;
using namespace vorton::detail;

namespace {

Vec3Array RandomPoints(int n, float scale, std::uint64_t seed) {
    Vec3Array p;
    for (int i = 0; i < n; ++i) {
        const auto u = [&](int k) { return float(((seed + i * 7919ull + k * 104729ull) * 2654435761ull) % 10007) / 10007.0f; };
        p.push_back({scale * (u(0) - 0.5f), scale * 0.7f * (u(1) - 0.5f), scale * 0.4f * (u(2) - 0.5f)});
    }
    return p;
}

// u(x) = A x + b with a fixed non-symmetric A.
const float kA[3][3] = {{0.5f, -1.25f, 2.0f}, {0.75f, 0.25f, -0.5f}, {-1.5f, 1.0f, 0.125f}};
Vec3 Linear(Vec3 x) {
    return {kA[0][0] * x.x + kA[0][1] * x.y + kA[0][2] * x.z + 1.0f, kA[1][0] * x.x + kA[1][1] * x.y + kA[1][2] * x.z - 2.0f,
            kA[2][0] * x.x + kA[2][1] * x.y + kA[2][2] * x.z + 0.5f};
}

}  // namespace

TEST(Grid, FitHasPowerOfTwoCellsNearTheCount) {
    const Vec3Array p = RandomPoints(4000, 2.0f, 1);
    const UniformGrid g = FitGrid(p, nullptr, 4000, 0.05f);
    std::size_t cells = 1;
    for (int a = 0; a < 3; ++a) {
        const int c = g.nodes[a] - 1;
        EXPECT_EQ(c & (c - 1), 0) << "axis " << a << " has " << c << " cells";
        cells *= c;
    }
    // Reference rule: rounding up to powers of two and halving while >= 8N keeps cells in [N/8, 8N).
    EXPECT_GE(cells, 4000u / 8);
    EXPECT_LT(cells, 8u * 4000);
    for (std::size_t i = 0; i < p.size(); ++i) EXPECT_TRUE(g.Contains(p.get(i)));
}

TEST(Grid, FlatSceneCollapsesAnAxis) {
    Vec3Array p = RandomPoints(1000, 2.0f, 2);
    for (auto& z : p.z) z = 0.25f;
    const UniformGrid g = FitGrid(p, nullptr, 1000, 0.05f);
    EXPECT_EQ(g.nodes[2], 1);
    EXPECT_GT(g.nodes[0], 2);
    int active = 0;
    EXPECT_GT(g.CellMeasure(&active), 0.0);
    EXPECT_EQ(active, 2);
}

TEST(Grid, StrayParticleDoesNotStretchTheGrid) {
    Vec3Array p = RandomPoints(2000, 2.0f, 3);
    const UniformGrid g0 = FitGrid(p, nullptr, 2000, 0.05f);
    p.push_back({1e6f, 0.0f, 0.0f});
    const UniformGrid g1 = FitGrid(p, nullptr, 2000, 0.05f);
    EXPECT_FLOAT_EQ(g1.cell[0], g0.cell[0]);
    EXPECT_FALSE(g1.Contains({1e6f, 0.0f, 0.0f}));
}

TEST(Grid, InterpolationAndJacobianExactOnLinearFields) {
    const Vec3Array p = RandomPoints(3000, 3.0f, 4);
    const UniformGrid g = FitGrid(p, nullptr, 3000, 0.1f);
    Vec3Array nodes, field;
    g.NodePositions(&nodes);
    field.resize(nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) field.set(i, Linear(nodes.get(i)));
    std::vector<float> jac[9];
    tbb::task_arena arena(2);
    arena.execute([&] { NodeJacobian(g, field, jac); });
    for (std::size_t i = 0; i < p.size(); i += 7) {
        const Vec3 x = p.get(i), u = Interpolate(g, field, x), e = Linear(x);
        // Trilinear interpolation reproduces linear functions; float round-off of |u| ~ 5 gives ~1e-6.
        EXPECT_LT(Length(u - e), 1e-5f) << i;
        float j[9];
        InterpolateJacobian(g, jac, x, j);
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) EXPECT_NEAR(j[a * 3 + b], kA[a][b], 2e-5f) << a << b;
    }
}

TEST(Grid, SplattingConservesTotals) {
    const Vec3Array p = RandomPoints(5000, 2.0f, 5);
    const UniformGrid g = FitGrid(p, nullptr, 5000, 0.05f);
    Vec3Array values, field;
    std::vector<float> scalar(p.size()), sfield;
    double total[3] = {0, 0, 0}, stotal = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        values.push_back({1.0f + 0.001f * i, -0.5f, 0.25f * std::sin(float(i))});
        scalar[i] = 0.5f + 0.0001f * i;
        for (int a = 0; a < 3; ++a) total[a] += values.get(i)[a];
        stotal += scalar[i];
    }
    field.assign(g.NodeCount(), 0.0f);
    tbb::task_arena arena(4);
    SlabBins bins;
    arena.execute([&] { SplatVec3(g, p, values, &field, &bins); });
    SplatScalar(g, p, scalar, &sfield);
    double sum[3] = {0, 0, 0}, ssum = 0;
    for (std::size_t n = 0; n < g.NodeCount(); ++n) {
        sum[0] += field.x[n];
        sum[1] += field.y[n];
        sum[2] += field.z[n];
        ssum += sfield[n];
    }
    // Weights sum to one per point; float accumulation of ~5000 terms bounds the error at ~1e-5 relative.
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(sum[a], total[a], 1e-5 * (std::fabs(total[a]) + p.size()));
    EXPECT_NEAR(ssum, stotal, 1e-5 * stotal);
}

TEST(Grid, ParallelSplatIsDeterministic) {
    const Vec3Array p = RandomPoints(20000, 2.0f, 6);
    const UniformGrid g = FitGrid(p, nullptr, 20000, 0.05f);
    Vec3Array values;
    for (std::size_t i = 0; i < p.size(); ++i) values.push_back({std::cos(float(i)), 1.0f, std::sin(float(i))});
    Vec3Array ref;
    for (int threads : {1, 2, 3, 8}) {
        Vec3Array f;
        f.assign(g.NodeCount(), 0.0f);
        tbb::task_arena arena(threads);
        SlabBins bins;
        arena.execute([&] { SplatVec3(g, p, values, &f, &bins); });
        if (threads == 1) {
            ref = f;
            continue;
        }
        EXPECT_EQ(0, std::memcmp(f.x.data(), ref.x.data(), f.x.size() * 4)) << threads;
        EXPECT_EQ(0, std::memcmp(f.z.data(), ref.z.data(), f.z.size() * 4)) << threads;
    }
}

// The vectorised sampler (grid_sample.cpp) must give Interpolate's bits for every point, flag exactly the
// points Contains rejects, and handle a partial last block and a collapsed (2-D) axis.
TEST(Grid, VectorisedSamplingEqualsScalarInterpolationBitForBit) {
    for (const bool flat : {false, true}) {
        Vec3Array p = RandomPoints(1000 + 7, 2.0f, 3);
        if (flat)
            for (float& z : p.z) z = 0.25f;
        const UniformGrid g = FitGrid(p, nullptr, 500, 0.0f);
        ASSERT_EQ(g.Collapsed(2), flat);
        Vec3Array field;
        field.resize(g.NodeCount());
        for (std::size_t n = 0; n < g.NodeCount(); ++n)
            field.set(n, {std::sin(0.37f * float(n)), std::cos(0.11f * float(n)), 0.001f * float(n)});
        // Query points: the fitted ones, some beyond the box on each side, and the box corners exactly.
        Vec3Array q = RandomPoints(3000 + 5, 2.6f, 4);
        q.push_back(g.min);
        q.push_back(g.Max());
        Vec3Array out;
        out.assign(q.size(), -7.0f);
        std::vector<std::uint8_t> outside(q.size(), 9);
        PackedField packed;
        PackField(field, &packed);
        const SampleCount count = InterpolateRange(g, packed, q, 0, q.size(), &out, outside.data());
        EXPECT_FALSE(count.nonFinite);
        std::size_t in = 0;
        for (std::size_t i = 0; i < q.size(); ++i) {
            const Vec3 x = q.get(i);
            ASSERT_EQ(outside[i], g.Contains(x) ? 0 : 1) << "point " << i;
            if (outside[i]) {
                EXPECT_EQ(out.get(i).x, -7.0f) << "outside point " << i << " must not be written";
                continue;
            }
            ++in;
            const Vec3 ref = Interpolate(g, field, x), got = out.get(i);
            ASSERT_EQ(std::memcmp(&ref, &got, sizeof ref), 0) << "point " << i;
        }
        EXPECT_GT(in, q.size() / 4);  // both kinds are exercised
        EXPECT_LT(in, q.size());
        EXPECT_EQ(count.outside, q.size() - in);
        // The in-pass finiteness check: a NaN node reaches the points whose stencil holds it.
        std::size_t probe = 0;
        while (outside[probe]) ++probe;
        field.set(g.StencilAt(q.get(probe)).index[0], {std::nanf(""), 0.0f, 0.0f});
        PackField(field, &packed);
        EXPECT_TRUE(InterpolateRange(g, packed, q, 0, q.size(), &out, outside.data()).nonFinite);
        EXPECT_TRUE(std::isnan(out.x[probe]));
    }
}

// A known box of the extra points (the tracer box the advection pass takes) gives exactly the grid of a fit
// that reads them; with a stray extra point beyond the allowed range it is not used (the fit reads them).
TEST(Grid, KnownExtraBoxGivesTheSameFit) {
    const Vec3Array v = RandomPoints(2000, 1.0f, 11);
    for (const bool stray : {false, true}) {
        Vec3Array t = RandomPoints(50000, 1.5f, 12);
        if (stray) t.push_back({1e6f, 0.0f, 0.0f});
        float box[6] = {t.x[0], t.y[0], t.z[0], t.x[0], t.y[0], t.z[0]};
        for (std::size_t i = 0; i < t.size(); ++i) {
            const Vec3 p = t.get(i);
            for (int a = 0; a < 3; ++a) {
                box[a] = std::min(box[a], p[a]);
                box[3 + a] = std::max(box[3 + a], p[a]);
            }
        }
        const UniformGrid read = FitGrid(v, &t, v.size(), 0.05f);
        const UniformGrid known = FitGrid(v, &t, v.size(), 0.05f, box);
        for (int a = 0; a < 3; ++a) {
            EXPECT_EQ(read.min[a], known.min[a]) << "stray " << stray;
            EXPECT_EQ(read.cell[a], known.cell[a]);
            EXPECT_EQ(read.nodes[a], known.nodes[a]);
        }
        EXPECT_LT(read.Max().x, 10.0f);  // the stray point never stretches the grid
    }
}

// Cell indices from coordinates (SlabBins, the PSE cell list, the Poisson boundary's blocks): floor clamped
// to the cells for every finite value, and cell 0 for NaN, which a grid of infinite extent produces (inf / inf;
// the API fuzzer reached it with positions near the largest float). Converting NaN to int is undefined
// behaviour, so UBSan in CI is the other half of this test.
TEST(Grid, CellIndexClampsAndMapsNaNToTheFirstCell) {
    EXPECT_EQ(CellIndex(-3.5, 8), 0);
    EXPECT_EQ(CellIndex(0.0, 8), 0);
    EXPECT_EQ(CellIndex(0.999, 8), 0);
    EXPECT_EQ(CellIndex(1.0, 8), 1);
    EXPECT_EQ(CellIndex(6.999, 8), 6);
    EXPECT_EQ(CellIndex(7.0, 8), 7);
    EXPECT_EQ(CellIndex(1e30, 8), 7);
    EXPECT_EQ(CellIndex(std::numeric_limits<double>::infinity(), 8), 7);
    EXPECT_EQ(CellIndex(-std::numeric_limits<double>::infinity(), 8), 0);
    EXPECT_EQ(CellIndex(std::numeric_limits<double>::quiet_NaN(), 8), 0);
    for (double t = -2.0; t < 10.0; t += 0.37) EXPECT_EQ(CellIndex(t, 8), std::clamp(int(std::floor(t)), 0, 7)) << t;
    // A grid of infinite extent: every point lands in some slab.
    UniformGrid g;
    g.nodes[0] = g.nodes[1] = 2;
    g.nodes[2] = 5;
    g.min = {-std::numeric_limits<float>::infinity(), 0.0f, -std::numeric_limits<float>::infinity()};
    g.cell[0] = g.cell[1] = 1.0f;
    g.cell[2] = std::numeric_limits<float>::infinity();
    Vec3Array p;
    for (float z : {0.0f, 3e38f, -3e38f, std::numeric_limits<float>::infinity()}) p.push_back({0.0f, 0.0f, z});
    SlabBins bins;
    bins.Build(g, p);
    ASSERT_EQ(bins.start.size(), 5u);
    EXPECT_EQ(bins.start.back(), p.size());
}
