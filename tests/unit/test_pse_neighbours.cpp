// SPDX-License-Identifier: MIT
// The PSE's neighbour search (src/physics/pse_partition.cpp) against a brute-force exchange: the cluster
// lists may leave out only pairs beyond the cut-off, on a jittered lattice, in a crowded cell (the shared
// list of a cell with more than 8 clusters) and for outliers outside the partition's robust box (clamped
// into its border cells).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "physics/pse.h"
#include "simulation/simulation_impl.h"
#include "test_util.h"

using namespace vorton;
using namespace vorton::detail;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Deterministic value in [-1, 1) from an index.
float Hash(std::uint32_t i, int salt) {
    const std::uint32_t k = (i * 2654435761u) ^ (std::uint32_t(salt) * 40503u);
    return float((k >> 8) & 0xffff) / 32768.0f - 1.0f;
}

TEST(PseNeighbours, ClusterListsMissNoPairInsideTheCutOff) {
    const float h = 0.1f, r = 0.62f * h;  // lattice spacing and the vortons' radius (V = h^3)
    std::vector<VortonDesc> v;
    auto add = [&](float x, float y, float z, float radius) {
        VortonDesc d;
        d.position = {x, y, z};
        d.radius = radius;
        const std::uint32_t i = std::uint32_t(v.size());
        d.vorticity = {Hash(i, 1), Hash(i, 2), 2.0f + Hash(i, 3)};
        v.push_back(d);
    };
    // A jittered 16^3 lattice.
    for (int k = 0; k < 16; ++k)
        for (int j = 0; j < 16; ++j)
            for (int i = 0; i < 16; ++i) {
                const std::uint32_t n = std::uint32_t(v.size());
                add(h * (i + 0.35f * Hash(n, 4)), h * (j + 0.35f * Hash(n, 5)), h * (k + 0.35f * Hash(n, 6)), r);
            }
    // 300 small vortons packed into one cell (volume 1e-3 of a lattice vorton each, so the PSE's crowding
    // check does not ask for sub-steps): more than 8 clusters, the shared-list path.
    for (int n = 0; n < 300; ++n)
        add(0.8f + 0.05f * Hash(n, 7), 0.8f + 0.05f * Hash(n, 8), 0.8f + 0.05f * Hash(n, 9), 0.1f * r);
    // Outliers far outside the robust box, close to each other (they exchange with each other only).
    for (int n = 0; n < 6; ++n) add(40.0f + 0.05f * n, -30.0f, 25.0f + 0.03f * n, r);

    Settings s = test::BasicSettings(VelocityMethod::TreeGrid);
    s.viscosity = 0.01f;
    auto sim = test::MakeSim(s, v);
    Simulation::Impl& impl = sim->GetImpl();
    const VortonSet before = impl.vortons;
    const float dt = 1.0f / 30.0f;
    impl.arena->execute([&] { DiffuseVorticity(impl.settings, impl.vortons, impl.physics, dt); });
    ASSERT_EQ(impl.physics.pseSubsteps, 1);
    const PsePartition& part = impl.physics.pse;
    std::uint32_t mostClusters = 0;
    for (std::size_t c = 0; c + 1 < part.cellCluster.size(); ++c)
        mostClusters = std::max(mostClusters, part.cellCluster[c + 1] - part.cellCluster[c]);
    ASSERT_GT(mostClusters, 8u);  // the crowded cell takes the shared-list path

    // The same exchange in double over all pairs: d omega_p = coef Sum_q V_q eta_t(x_p - x_q) (omega_q - omega_p),
    // eta_t = exp(-d^2 / 2 sigma^2) (1 - d^2 / cut^2)^2 on d < cut (pse.cpp).
    const double sigma = impl.physics.pseSigma, cut = kPseCutoff * sigma;
    const double coef = dt * (2.0 * s.viscosity / (sigma * sigma)) /
                        (PseSecondMoment(kPseCutoff) * sigma * sigma * sigma * 2.0 * kPi * std::sqrt(2.0 * kPi));
    const std::size_t n = before.pos.size();
    std::size_t checked = 0, outlierPairs = 0;
    double worst = 0.0;
    for (std::size_t p = 0; p < n; ++p) {
        const Vec3 xp = before.pos.get(p), wp = before.vort.get(p);
        double sum[3] = {0, 0, 0}, mag = 0.0;
        for (std::size_t q = 0; q < n; ++q) {
            const Vec3 xq = before.pos.get(q), wq = before.vort.get(q);
            const double dx = double(xp.x) - xq.x, dy = double(xp.y) - xq.y, dz = double(xp.z) - xq.z;
            const double d2 = dx * dx + dy * dy + dz * dz;
            if (d2 >= cut * cut) continue;
            if (p != q && xp.x > 30.0f) ++outlierPairs;
            const double t = 1.0 - d2 / (cut * cut);
            const double rq = before.radius[q];
            const double w = 4.0 / 3.0 * kPi * rq * rq * rq * std::exp(-d2 / (2.0 * sigma * sigma)) * t * t;
            const double f[3] = {double(wq.x) - wp.x, double(wq.y) - wp.y, double(wq.z) - wp.z};
            for (int c = 0; c < 3; ++c) sum[c] += w * f[c];
            mag += w * (std::fabs(f[0]) + std::fabs(f[1]) + std::fabs(f[2]));
        }
        const Vec3 got = impl.vortons.vort.get(p);
        const double g[3] = {double(got.x) - wp.x, double(got.y) - wp.y, double(got.z) - wp.z};
        const double ref[3] = {coef * sum[0], coef * sum[1], coef * sum[2]};
        const double w0[3] = {wp.x, wp.y, wp.z};
        for (int c = 0; c < 3; ++c) {
            // The float exchange: ExpNeg's 1e-6 and float sums of ~100 terms, measured at most 1.7e-6 of the
            // sum of |terms| (bound 1e-5: 6x margin), and the final rounding of omega + d omega (1 ulp of
            // omega). One missing pair at d < 2.5 sigma is > 4e-3 of its exchange's sum of |terms| here; the
            // lists shrunk by 0.2 sigma (pairs near the cut-off dropped) fail 27 checks.
            const double tol = 1e-5 * coef * mag + 2.0 * std::ldexp(std::fabs(w0[c]), -23);
            const double err = std::fabs(g[c] - ref[c]);
            worst = std::max(worst, err / tol);
            EXPECT_LE(err, tol) << "vorton " << p << " channel " << c << ": " << g[c] << " against " << ref[c];
        }
        ++checked;
    }
    EXPECT_EQ(checked, n);
    EXPECT_EQ(outlierPairs, 30u);  // the 6 outliers all see each other: they did exchange (checked above)
    RecordProperty("worst_error_over_tolerance", std::to_string(worst));
}

}  // namespace
